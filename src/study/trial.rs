//! One trial, closed loop: operator, device, mapping, both recognisers, the mode's choice of
//! target, scaling, IK, physics substeps, FK of the measured joints, and back to what the
//! operator sees. Both recognisers run every tick in every mode, on the same motion.

use crate::kinematics::{orientation_error_rad, position_error_m, Chain, Pose, Twist};
use crate::operator::{InputSource, OperatorView};
use crate::scene::{Scene, Target};
use crate::sim::{SimConfig, SimError, SimWorld};
use crate::teleop::{TeleopConfig, TeleopError, TeleopPipeline};

use super::plan::{Mode, TaskCriterion};
use super::record::{TickRecord, TrialObserver, TrialRecord};

/// What a recogniser said this tick, for the trial.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Answer {
    /// The recognised target (index into the scene's targets), if any.
    pub target: Option<usize>,
    /// Its probability or score.
    pub probability: f64,
    /// Confident enough to act on.
    pub confident: bool,
}

/// A recogniser as the trial uses it: given the tool pose and the mapped master increment (arm
/// base frame) each tick, it names a target of the scene.
pub trait TargetRecognizer {
    /// Forgets everything (a new trial).
    fn reset(&mut self);
    /// One tick.
    fn update(&mut self, tool: &Pose, increment: &Twist) -> Answer;
    /// The posterior (or normalised scores) over every target, in the scene's target order,
    /// after the last update.
    fn posterior(&self) -> &[f64];
}

impl<R: crate::intent::Recognizer> TargetRecognizer for R {
    fn reset(&mut self) {
        crate::intent::Recognizer::reset(self);
    }
    fn update(&mut self, tool: &Pose, increment: &Twist) -> Answer {
        let r = crate::intent::Recognizer::update(self, tool, increment);
        Answer {
            target: r.target_position,
            probability: r
                .target_position
                .and_then(|i| r.scores.get(i).copied())
                .unwrap_or(0.0),
            confident: r.confident,
        }
    }
    fn posterior(&self) -> &[f64] {
        &self.recognition().scores
    }
}

/// Errors of a trial.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TrialError {
    /// The physics world could not be built or driven.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The teleoperation pipeline refused a tick.
    #[error(transparent)]
    Teleop(#[from] TeleopError),
    /// The target is not one of the scene's.
    #[error("the scene has no target `{0}`")]
    UnknownTarget(String),
    /// An observer failed to write.
    #[error("writing the results: {0}")]
    Io(#[from] std::io::Error),
}

/// Everything a trial needs that is the same for many trials.
pub struct TrialSetup<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// Its arm's URDF text.
    pub urdf: &'a str,
    /// The arm's chain.
    pub chain: &'a Chain,
    /// The scene's targets, in order.
    pub targets: &'a [Target],
    /// Teleoperation settings.
    pub teleop: TeleopConfig,
    /// Physics settings.
    pub physics: SimConfig,
    /// When the task is done.
    pub task: TaskCriterion,
}

/// Who the trial is for and what it is.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialLabels {
    /// Trial id.
    pub trial_id: u64,
    /// Subject id.
    pub subject: String,
    /// Subject skill.
    pub skill: String,
    /// True target label.
    pub target: String,
    /// The mode.
    pub mode: Mode,
    /// Repetition.
    pub repetition: u32,
    /// Seed.
    pub seed: u64,
}

/// Counts changes of the recognised target and where the last stable correct run began.
#[derive(Debug, Default)]
struct AnswerStats {
    last: Option<usize>,
    fluctuations: u32,
    correct: u64,
    object_correct: u64,
    stable_since: Option<f64>,
}

impl AnswerStats {
    fn add(&mut self, a: Option<usize>, truth: usize, targets: &[Target], t_s: f64) {
        if let Some(x) = a {
            if self.last.is_some_and(|l| l != x) {
                self.fluctuations += 1;
            }
            self.last = Some(x);
        }
        if a == Some(truth) {
            self.correct += 1;
            if self.stable_since.is_none() {
                self.stable_since = Some(t_s);
            }
        } else {
            self.stable_since = None;
        }
        if a.is_some_and(|x| targets[x].object == targets[truth].object) {
            self.object_correct += 1;
        }
    }
}

/// Runs one trial; the observer receives every tick and the trial's record.
#[allow(clippy::too_many_arguments)]
pub fn run_trial(
    setup: &TrialSetup,
    labels: &TrialLabels,
    operator: &mut dyn InputSource,
    hmm: &mut dyn TargetRecognizer,
    max_projection: &mut dyn TargetRecognizer,
    observer: &mut dyn TrialObserver,
) -> Result<TrialRecord, TrialError> {
    let truth = setup
        .targets
        .iter()
        .position(|t| t.label == labels.target)
        .ok_or_else(|| TrialError::UnknownTarget(labels.target.clone()))?;
    let goal = setup.targets[truth].pose_arm;
    let mut world = SimWorld::new(setup.scene, setup.urdf, setup.chain, setup.physics)?;
    let mut pipeline = TeleopPipeline::new(setup.chain.clone(), setup.teleop)?;
    hmm.reset();
    max_projection.reset();
    let dt = setup.teleop.omni.increment_period_s;
    let substeps = ((dt * setup.physics.physics_rate_hz).round() as usize).max(1);
    let mut q = setup.scene.arm.home_q.clone();
    let mut q_cmd = q.clone();
    let mut tool = setup.chain.fk(&q).map_err(TeleopError::from)?;
    let n_targets = setup.targets.len();
    let tol_m = setup.task.position_tolerance_mm * 1e-3;
    let tol_rad = setup.task.orientation_tolerance_deg.to_radians();
    let max_ticks = (setup.task.timeout_s / dt).ceil() as u64;

    let mut hmm_stats = AnswerStats::default();
    let mut mp_stats = AnswerStats::default();
    let (mut master_path, mut master_rot, mut slave_path, mut slave_rot) = (0.0, 0.0, 0.0, 0.0);
    let mut clutches = 0u32;
    let mut was_clutched = false;
    let mut contact_ticks = 0u64;
    let mut within_since: Option<f64> = None;
    let mut success = false;
    let mut t_end = 0.0;
    let mut ticks = 0u64;
    let mut qd = vec![0.0; q.len()];
    let mut step_target = vec![0.0; q.len()];

    for tick in 0..max_ticks {
        let t_s = tick as f64 * dt;
        let view = OperatorView {
            t_s,
            tool,
            target: Some(goal),
        };
        let Some(sample) = operator.next_sample(&view) else {
            break;
        };
        let clutch = sample.buttons.clutch();
        if was_clutched && !clutch {
            clutches += 1;
        }
        was_clutched = clutch;
        let mut hmm_answer = Answer::default();
        let mut mp_answer = Answer::default();
        let mode = labels.mode;
        let mut chosen = None;
        let trace = pipeline.tick_with(&sample.pose, clutch, &q, |tool, v_s| {
            hmm_answer = hmm.update(tool, v_s);
            mp_answer = max_projection.update(tool, v_s);
            chosen = match mode {
                Mode::Unassisted => None,
                Mode::MaxProjection => mp_answer.target,
                Mode::Hmm => hmm_answer.target.filter(|_| hmm_answer.confident),
                Mode::Oracle => Some(truth),
            };
            chosen.map(|i| setup.targets[i].pose_arm)
        })?;
        let assist_target = chosen.filter(|_| trace.assisted);
        master_path += trace.v_m.fixed_rows::<3>(0).norm();
        master_rot += trace.v_m.fixed_rows::<3>(3).norm();

        // Physics: the motors follow the new joint targets, interpolated over the interval.
        for (v, (t, c)) in qd.iter_mut().zip(trace.q_target.iter().zip(&q_cmd)) {
            *v = (t - c) / dt;
        }
        let mut contact = false;
        for s in 1..=substeps {
            let f = s as f64 / substeps as f64;
            for ((st, t), c) in step_target.iter_mut().zip(&trace.q_target).zip(&q_cmd) {
                *st = c + (t - c) * f;
            }
            world.set_joint_targets(&step_target, &qd)?;
            if s < substeps {
                world.step_without_contacts();
            } else {
                world.step();
                let c = world.contacts();
                contact = c.arm_object || c.arm_table;
            }
        }
        q_cmd.clone_from(&trace.q_target);
        q = world.joint_positions();
        let new_tool = setup.chain.fk(&q).map_err(TeleopError::from)?;
        slave_path += position_error_m(&tool, &new_tool);
        slave_rot += orientation_error_rad(&tool, &new_tool);
        tool = new_tool;
        contact_ticks += contact as u64;

        let t_after = (tick + 1) as f64 * dt;
        hmm_stats.add(hmm_answer.target, truth, setup.targets, t_s);
        mp_stats.add(mp_answer.target, truth, setup.targets, t_s);
        let pe = position_error_m(&tool, &goal);
        let oe = orientation_error_rad(&tool, &goal);
        let q4 = tool.quaternion();
        let s = if q4.w < 0.0 { -1.0 } else { 1.0 };
        let label = |a: Option<usize>| a.map_or(String::new(), |i| setup.targets[i].label.clone());
        let posterior = hmm.posterior();
        observer.observe_tick(&TickRecord {
            trial_id: labels.trial_id,
            tick,
            t_s: t_after,
            clutch,
            tool_xyz_m: [tool.translation.x, tool.translation.y, tool.translation.z],
            tool_quat: [s * q4.i, s * q4.j, s * q4.k, s * q4.w],
            q_rad: q.clone(),
            position_error_m: pe,
            orientation_error_rad: oe,
            hmm_target: label(hmm_answer.target),
            hmm_probability: hmm_answer.probability,
            hmm_confident: hmm_answer.confident,
            max_projection_target: label(mp_answer.target),
            assist_target: label(assist_target),
            contact,
            hmm_posterior: if posterior.len() == n_targets {
                posterior.to_vec()
            } else {
                Vec::new()
            },
            max_projection_score: mp_answer.probability,
        })?;
        ticks = tick + 1;
        t_end = t_after;
        if pe <= tol_m && oe <= tol_rad {
            let since = *within_since.get_or_insert(t_after);
            if t_after - since + 1e-9 >= setup.task.hold_s {
                success = true;
                break;
            }
        } else {
            within_since = None;
        }
    }

    let displacements = world.object_displacements_m();
    let n = ticks.max(1) as f64;
    let stable = |s: &AnswerStats| s.stable_since.unwrap_or(f64::NAN);
    let record = TrialRecord {
        trial_id: labels.trial_id,
        scene: setup.scene.name.clone(),
        subject: labels.subject.clone(),
        skill: labels.skill.clone(),
        target: labels.target.clone(),
        mode: labels.mode.name().to_string(),
        repetition: labels.repetition,
        seed: labels.seed,
        success,
        completion_time_s: t_end,
        master_path_m: master_path,
        master_rotation_rad: master_rot,
        slave_path_m: slave_path,
        slave_rotation_rad: slave_rot,
        clutches,
        hmm_fluctuations: hmm_stats.fluctuations,
        max_projection_fluctuations: mp_stats.fluctuations,
        hmm_accuracy: hmm_stats.correct as f64 / n,
        hmm_object_accuracy: hmm_stats.object_correct as f64 / n,
        max_projection_accuracy: mp_stats.correct as f64 / n,
        max_projection_object_accuracy: mp_stats.object_correct as f64 / n,
        hmm_time_to_stable_s: stable(&hmm_stats),
        max_projection_time_to_stable_s: stable(&mp_stats),
        final_position_error_m: position_error_m(&tool, &goal),
        final_orientation_error_rad: orientation_error_rad(&tool, &goal),
        contact_ticks,
        max_object_displacement_m: displacements.iter().copied().fold(0.0, f64::max),
        objects_knocked: displacements.iter().filter(|d| **d > 0.005).count() as u32,
    };
    observer.observe_trial(&record)?;
    Ok(record)
}
