//! What a trial records: one row per tick and one per trial, with stable CSV headers (a column
//! is added at the end, never renamed).

use std::io::Write;

use serde::{Deserialize, Serialize};

use super::trial::TrialLabels;
use crate::intent::{Recognition, RecognizerKind};
use crate::kinematics::Pose;
use crate::scene::Target;
use crate::teleop::IncrementTrace;

/// One tick of a trial (the `ticks.csv` row).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TickRecord {
    /// The trial.
    pub trial_id: u64,
    /// Tick number from 0.
    pub tick: u64,
    /// Time since the trial began, s.
    pub t_s: f64,
    /// Clutch (button 2) held.
    pub clutch: bool,
    /// Tool position in the arm's base frame, m.
    pub tool_xyz_m: [f64; 3],
    /// Tool orientation, unit quaternion `x, y, z, w` with `w >= 0`.
    pub tool_quat: [f64; 4],
    /// Measured joint positions, rad.
    pub q_rad: Vec<f64>,
    /// Distance to the true target's preshape, m.
    pub position_error_m: f64,
    /// Angle to the true target's preshape orientation, rad.
    pub orientation_error_rad: f64,
    /// The HMM recogniser's answer (`C2/top`, or empty).
    pub hmm_target: String,
    /// Its posterior probability of that answer.
    pub hmm_probability: f64,
    /// Whether it was confident enough to act on.
    pub hmm_confident: bool,
    /// The maximum-projection recogniser's answer (or empty).
    pub max_projection_target: String,
    /// The target assistance scaled towards this tick (or empty: no assistance).
    pub assist_target: String,
    /// The arm or gripper touched an object or the table at the end of the tick (contacts are
    /// read once per tick, at its last physics step).
    pub contact: bool,
    /// The HMM posterior over every target, in the manifest's target order, `;`-separated.
    pub hmm_posterior: Vec<f64>,
    /// The maximum-projection score of its answer (translation cosine + rotation cosine).
    pub max_projection_score: f64,
    /// The goal-inference recogniser's answer (or empty).
    pub goal_target: String,
    /// Its posterior probability of that answer.
    pub goal_probability: f64,
    /// Whether it was confident enough to act on.
    pub goal_confident: bool,
}

/// One trial's outcome (the `trials.csv` row).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    /// Position in the plan.
    pub trial_id: u64,
    /// Scene name.
    pub scene: String,
    /// Subject id.
    pub subject: String,
    /// Subject's skill (`skilled`, `unskilled`).
    pub skill: String,
    /// True target label.
    pub target: String,
    /// Mode.
    pub mode: String,
    /// Repetition from 0.
    pub repetition: u32,
    /// The trial's seed.
    pub seed: u64,
    /// The task criterion was met.
    pub success: bool,
    /// Time to success (or the timeout), s.
    pub completion_time_s: f64,
    /// Stylus path length while clutched, m.
    pub master_path_m: f64,
    /// Stylus rotation travelled while clutched, rad.
    pub master_rotation_rad: f64,
    /// Tool path length, m.
    pub slave_path_m: f64,
    /// Tool rotation travelled, rad.
    pub slave_rotation_rad: f64,
    /// Times the clutch was opened.
    pub clutches: u32,
    /// Changes of the HMM's recognised target.
    pub hmm_fluctuations: u32,
    /// Changes of the maximum-projection recognised target.
    pub max_projection_fluctuations: u32,
    /// Fraction of the ticks the HMM answered on which it named the true target (NaN: it never
    /// answered).
    pub hmm_accuracy: f64,
    /// Fraction of the ticks the HMM answered on which it named the true object.
    pub hmm_object_accuracy: f64,
    /// Fraction of the ticks maximum projection answered on which it named the true target.
    pub max_projection_accuracy: f64,
    /// Fraction of the ticks maximum projection answered on which it named the true object.
    pub max_projection_object_accuracy: f64,
    /// Time from which the HMM stayed on the true target to the end, s (NaN: never).
    pub hmm_time_to_stable_s: f64,
    /// The same for maximum projection, s.
    pub max_projection_time_to_stable_s: f64,
    /// Final distance to the target preshape, m.
    pub final_position_error_m: f64,
    /// Final angle to its orientation, rad.
    pub final_orientation_error_rad: f64,
    /// Ticks with the arm touching an object or the table.
    pub contact_ticks: u64,
    /// Largest displacement of any object from where it started, m.
    pub max_object_displacement_m: f64,
    /// Objects moved more than 5 mm.
    pub objects_knocked: u32,
    /// How far the true target's object moved from where it started, m (its grasps move with
    /// it).
    pub target_object_displacement_m: f64,
    /// Fraction of ticks on which the HMM gave an answer.
    pub hmm_coverage: f64,
    /// Fraction of ticks on which maximum projection gave an answer.
    pub max_projection_coverage: f64,
    /// `hmm_accuracy` over the second half of the trial's ticks.
    pub hmm_late_accuracy: f64,
    /// `hmm_object_accuracy` over the second half of the trial's ticks.
    pub hmm_late_object_accuracy: f64,
    /// `max_projection_accuracy` over the second half of the trial's ticks.
    pub max_projection_late_accuracy: f64,
    /// `max_projection_object_accuracy` over the second half of the trial's ticks.
    pub max_projection_late_object_accuracy: f64,
    /// The fraction of the trial's ticks on which assistance had a target to scale towards
    /// (with `s_u = s_d = 1` the scaling then changes nothing).
    pub assisted_fraction: f64,
    /// Of the assisted ticks, the fraction whose target was the HMM's confident answer (NaN
    /// without an assisted tick).
    pub assist_follows_hmm: f64,
    /// The same for maximum projection's.
    pub assist_follows_max_projection: f64,
    /// Changes of the goal-inference recogniser's answer.
    pub goal_fluctuations: u32,
    /// Fraction of the ticks goal inference answered on which it named the true target.
    pub goal_accuracy: f64,
    /// Fraction of the ticks goal inference answered on which it named the true object.
    pub goal_object_accuracy: f64,
    /// Time from which goal inference stayed on the true target to the end, s (NaN: never).
    pub goal_time_to_stable_s: f64,
    /// Fraction of ticks on which goal inference gave an answer.
    pub goal_coverage: f64,
    /// `goal_accuracy` over the second half of the trial's ticks.
    pub goal_late_accuracy: f64,
    /// `goal_object_accuracy` over the second half of the trial's ticks.
    pub goal_late_object_accuracy: f64,
    /// Of the assisted ticks, the fraction whose target was goal inference's confident answer.
    pub assist_follows_goal: f64,
    /// In a trial with a change of mind, the target the person headed for first (empty: none).
    pub first_target: String,
    /// When the person changed their mind, s (NaN: no change).
    pub change_at_s: f64,
    /// From the change of mind to the HMM's first answer on the new target's object, s (NaN: no
    /// change, or it never named it).
    pub hmm_switch_time_s: f64,
    /// The same for maximum projection, s.
    pub max_projection_switch_time_s: f64,
    /// The same for goal inference, s.
    pub goal_switch_time_s: f64,
}

/// The `ticks.csv` header.
pub fn tick_header(n_joints: usize) -> String {
    let mut h = String::from("trial_id,tick,t_s,clutch,x_m,y_m,z_m,qx,qy,qz,qw");
    for j in 1..=n_joints {
        h.push_str(&format!(",q{j}_rad"));
    }
    h.push_str(",position_error_m,orientation_error_rad,hmm_target,hmm_probability,hmm_confident,max_projection_target,assist_target,contact,hmm_posterior,max_projection_score,goal_target,goal_probability,goal_confident");
    h
}

/// The `trials.csv` header.
pub const TRIAL_HEADER: &str = "trial_id,scene,subject,skill,target,mode,repetition,seed,success,completion_time_s,master_path_m,master_rotation_rad,slave_path_m,slave_rotation_rad,clutches,hmm_fluctuations,max_projection_fluctuations,hmm_accuracy,hmm_object_accuracy,max_projection_accuracy,max_projection_object_accuracy,hmm_time_to_stable_s,max_projection_time_to_stable_s,final_position_error_m,final_orientation_error_rad,contact_ticks,max_object_displacement_m,objects_knocked,target_object_displacement_m,hmm_coverage,max_projection_coverage,hmm_late_accuracy,hmm_late_object_accuracy,max_projection_late_accuracy,max_projection_late_object_accuracy,assisted_fraction,assist_follows_hmm,assist_follows_max_projection,goal_fluctuations,goal_accuracy,goal_object_accuracy,goal_time_to_stable_s,goal_coverage,goal_late_accuracy,goal_late_object_accuracy,assist_follows_goal,first_target,change_at_s,hmm_switch_time_s,max_projection_switch_time_s,goal_switch_time_s";

fn b(v: bool) -> u8 {
    v as u8
}

impl TickRecord {
    /// Writes the CSV row (shortest round-trip decimals: the same value gives the same bytes).
    pub fn write_csv(&self, out: &mut dyn Write) -> std::io::Result<()> {
        write!(
            out,
            "{},{},{},{}",
            self.trial_id,
            self.tick,
            self.t_s,
            b(self.clutch)
        )?;
        for v in self
            .tool_xyz_m
            .iter()
            .chain(&self.tool_quat)
            .chain(&self.q_rad)
        {
            write!(out, ",{v}")?;
        }
        write!(
            out,
            ",{},{},{},{},{},{},{},{},",
            self.position_error_m,
            self.orientation_error_rad,
            self.hmm_target,
            self.hmm_probability,
            b(self.hmm_confident),
            self.max_projection_target,
            self.assist_target,
            b(self.contact)
        )?;
        for (i, p) in self.hmm_posterior.iter().enumerate() {
            if i > 0 {
                write!(out, ";")?;
            }
            write!(out, "{p:.4}")?;
        }
        writeln!(
            out,
            ",{:.4},{},{:.4},{}",
            self.max_projection_score,
            self.goal_target,
            self.goal_probability,
            b(self.goal_confident)
        )
    }
}

impl TrialRecord {
    /// Writes the CSV row.
    pub fn write_csv(&self, out: &mut dyn Write) -> std::io::Result<()> {
        writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{:.3},{:.6},{:.6},{:.6},{:.6},{},{},{},{:.4},{:.4},{:.4},{:.4},{:.3},{:.3},{:.6},{:.6},{},{:.6},{},{:.6},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{},{:.4},{:.4},{:.3},{:.4},{:.4},{:.4},{:.4},{},{:.3},{:.3},{:.3},{:.3}",
            self.trial_id,
            self.scene,
            self.subject,
            self.skill,
            self.target,
            self.mode,
            self.repetition,
            self.seed,
            b(self.success),
            self.completion_time_s,
            self.master_path_m,
            self.master_rotation_rad,
            self.slave_path_m,
            self.slave_rotation_rad,
            self.clutches,
            self.hmm_fluctuations,
            self.max_projection_fluctuations,
            self.hmm_accuracy,
            self.hmm_object_accuracy,
            self.max_projection_accuracy,
            self.max_projection_object_accuracy,
            self.hmm_time_to_stable_s,
            self.max_projection_time_to_stable_s,
            self.final_position_error_m,
            self.final_orientation_error_rad,
            self.contact_ticks,
            self.max_object_displacement_m,
            self.objects_knocked,
            self.target_object_displacement_m,
            self.hmm_coverage,
            self.max_projection_coverage,
            self.hmm_late_accuracy,
            self.hmm_late_object_accuracy,
            self.max_projection_late_accuracy,
            self.max_projection_late_object_accuracy,
            self.assisted_fraction,
            self.assist_follows_hmm,
            self.assist_follows_max_projection,
            self.goal_fluctuations,
            self.goal_accuracy,
            self.goal_object_accuracy,
            self.goal_time_to_stable_s,
            self.goal_coverage,
            self.goal_late_accuracy,
            self.goal_late_object_accuracy,
            self.assist_follows_goal,
            self.first_target,
            self.change_at_s,
            self.hmm_switch_time_s,
            self.max_projection_switch_time_s,
            self.goal_switch_time_s
        )
    }
}

/// One tick of a trial as it happens, for every [`TrialObserver`]: what the operator did, where
/// the arm went and what every recogniser said.
#[derive(Debug, Clone, Copy)]
pub struct Tick<'a> {
    /// Who the trial is for and what it is.
    pub labels: &'a TrialLabels,
    /// The scene's targets, in order (answers index into them).
    pub targets: &'a [Target],
    /// The index of the target the person heads for on this tick: the true target, or before a
    /// change of mind the first one.
    pub truth: usize,
    /// Tick number from 0.
    pub tick: u64,
    /// When the tick began, s since the trial began.
    pub start_s: f64,
    /// When it ended (the arm's state below is at that time), s.
    pub end_s: f64,
    /// The increment stage: clutch, `V_m`, `V_s`.
    pub increment: &'a IncrementTrace,
    /// The tool pose at the end of the tick, arm base frame.
    pub tool: &'a Pose,
    /// The measured joint positions at the end of the tick, rad.
    pub q_rad: &'a [f64],
    /// Distance from the tool to the true target's preshape at the end of the tick, m.
    pub position_error_m: f64,
    /// Angle from the tool to the true target's preshape orientation, rad.
    pub orientation_error_rad: f64,
    /// Every recogniser's answer, in [`crate::intent::RecognizerKind::ALL`] order.
    pub answers: &'a [Recognition],
    /// The target assistance scaled towards, if any.
    pub assist_target: Option<usize>,
    /// The arm or gripper touched an object or the table at the tick's last physics step.
    pub contact: bool,
    /// The stylus pose the tick began with, in the device's frame.
    pub stylus: &'a Pose,
    /// Every object's world pose at the end of the tick (empty where not known).
    pub objects_world: &'a [Pose],
}

impl Tick<'_> {
    /// One recogniser's answer.
    pub fn answer(&self, kind: RecognizerKind) -> Option<&Recognition> {
        self.answers.get(kind.index())
    }

    fn label(&self, target: Option<usize>) -> String {
        target
            .and_then(|i| self.targets.get(i))
            .map_or(String::new(), |t| t.label.clone())
    }
}

impl TickRecord {
    /// The `ticks.csv` row of a tick.
    pub fn of(tick: &Tick) -> Self {
        let tool = tick.tool;
        let q4 = tool.quaternion();
        let s = if q4.w < 0.0 { -1.0 } else { 1.0 };
        let none = Recognition {
            target: None,
            target_position: None,
            scores: Vec::new(),
            confident: false,
        };
        let hmm = tick.answer(RecognizerKind::Hmm).unwrap_or(&none);
        let mp = tick.answer(RecognizerKind::MaxProjection).unwrap_or(&none);
        let goal = tick.answer(RecognizerKind::Goal).unwrap_or(&none);
        TickRecord {
            trial_id: tick.labels.trial_id,
            tick: tick.tick,
            t_s: tick.end_s,
            clutch: tick.increment.clutch,
            tool_xyz_m: [tool.translation.x, tool.translation.y, tool.translation.z],
            tool_quat: [s * q4.i, s * q4.j, s * q4.k, s * q4.w],
            q_rad: tick.q_rad.to_vec(),
            position_error_m: tick.position_error_m,
            orientation_error_rad: tick.orientation_error_rad,
            hmm_target: tick.label(hmm.target_position),
            hmm_probability: hmm.probability(),
            hmm_confident: hmm.confident,
            max_projection_target: tick.label(mp.target_position),
            assist_target: tick.label(tick.assist_target),
            contact: tick.contact,
            hmm_posterior: if hmm.scores.len() == tick.targets.len() {
                hmm.scores.clone()
            } else {
                Vec::new()
            },
            max_projection_score: mp.probability(),
            goal_target: tick.label(goal.target_position),
            goal_probability: goal.probability(),
            goal_confident: goal.confident,
        }
    }
}

/// The `scores.csv` header: one row per tick, recogniser and target (long form).
pub const SCORES_HEADER: &str = "trial_id,tick,recognizer,target,score";

/// Writes one tick's `scores.csv` rows: every recogniser's score over every target, in
/// [`RecognizerKind::ALL`] and target order (the HMM's and goal inference's posterior
/// probability; maximum projection's translation cosine + rotation cosine, all 0 on a tick it
/// does not answer).
pub fn write_scores(tick: &Tick, out: &mut dyn Write) -> std::io::Result<()> {
    for (kind, answer) in RecognizerKind::ALL.iter().zip(tick.answers) {
        for (target, score) in tick.targets.iter().zip(&answer.scores) {
            writeln!(
                out,
                "{},{},{},{},{score:.6}",
                tick.labels.trial_id,
                tick.tick,
                kind.name(),
                target.label
            )?;
        }
    }
    Ok(())
}

/// Receives what a trial produces, as it happens: CSV writers, the trial's own metrics,
/// progress bars and viewers implement it; the trial only calls it.
pub trait TrialObserver {
    /// Called once per tick.
    fn observe_tick(&mut self, tick: &Tick) -> std::io::Result<()>;
    /// Called once at the end.
    fn observe_trial(&mut self, trial: &TrialRecord) -> std::io::Result<()>;
}

/// Writes ticks and trials as CSV rows, and the scores when asked for (headers are the
/// caller's).
pub struct CsvObserver<W1: Write, W2: Write, W3: Write = Vec<u8>> {
    /// Where tick rows go.
    pub ticks: W1,
    /// Where the trial row goes.
    pub trials: W2,
    /// Where `scores.csv` rows go, if they are kept.
    pub scores: Option<W3>,
}

/// Two observers as one: every tick and the trial's record go to the first, then the second.
pub struct Tee<'a>(pub &'a mut dyn TrialObserver, pub &'a mut dyn TrialObserver);

impl TrialObserver for Tee<'_> {
    fn observe_tick(&mut self, tick: &Tick) -> std::io::Result<()> {
        self.0.observe_tick(tick)?;
        self.1.observe_tick(tick)
    }
    fn observe_trial(&mut self, trial: &TrialRecord) -> std::io::Result<()> {
        self.0.observe_trial(trial)?;
        self.1.observe_trial(trial)
    }
}

impl<W1: Write, W2: Write, W3: Write> TrialObserver for CsvObserver<W1, W2, W3> {
    fn observe_tick(&mut self, tick: &Tick) -> std::io::Result<()> {
        if let Some(scores) = &mut self.scores {
            write_scores(tick, scores)?;
        }
        TickRecord::of(tick).write_csv(&mut self.ticks)
    }
    fn observe_trial(&mut self, trial: &TrialRecord) -> std::io::Result<()> {
        trial.write_csv(&mut self.trials)
    }
}

/// Where a scene's table, objects and targets are, in the arm's base frame (the frame of the
/// tool poses in `ticks.csv`): written into the manifest so that figures need no scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneLayout {
    /// Scene name (the `scene` column of `trials.csv`).
    pub scene: String,
    /// The table: centre of its top face and its size, m.
    pub table: TableLayout,
    /// The objects, in scene-file order.
    pub objects: Vec<ObjectLayout>,
    /// Every target, in the manifest's target order.
    pub targets: Vec<TargetLayout>,
}

/// The table in the arm's base frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableLayout {
    /// Centre of the top face, m.
    pub top_centre_m: [f64; 3],
    /// Size along the world axes, m.
    pub size_m: [f64; 3],
}

/// One object in the arm's base frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectLayout {
    /// Object id (`C1`).
    pub id: String,
    /// Shape and dimensions.
    #[serde(flatten)]
    pub shape: crate::scene::Shape,
    /// Centre, m.
    pub position_m: [f64; 3],
    /// Orientation, unit quaternion `x, y, z, w`.
    pub quaternion_xyzw: [f64; 4],
}

/// One target preshape in the arm's base frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetLayout {
    /// Label (`C1/top`).
    pub label: String,
    /// Tool position at the preshape, m.
    pub position_m: [f64; 3],
    /// Approach direction (the tool's z axis) at the preshape.
    pub approach: [f64; 3],
}

impl SceneLayout {
    /// The layout of `scene`.
    pub fn of(scene: &crate::scene::Scene) -> Self {
        let arm = |p: &crate::kinematics::Pose| scene.world_to_arm(p);
        let v3 = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
        let table_top = arm(&crate::kinematics::Pose::from_translation(
            scene.table.top_centre_m,
        ))
        .translation;
        SceneLayout {
            scene: scene.name.clone(),
            table: TableLayout {
                top_centre_m: v3(&table_top),
                size_m: scene.table.size_m,
            },
            objects: scene
                .objects
                .iter()
                .map(|o| {
                    let p = arm(&o.pose);
                    let q = p.quaternion();
                    ObjectLayout {
                        id: o.id.clone(),
                        shape: o.shape,
                        position_m: v3(&p.translation),
                        quaternion_xyzw: [q.i, q.j, q.k, q.w],
                    }
                })
                .collect(),
            targets: scene
                .targets()
                .into_iter()
                .map(|t| TargetLayout {
                    label: t.label,
                    position_m: v3(&t.pose_arm.translation),
                    approach: v3(&t.pose_arm.rotation.matrix().column(2).into_owned()),
                })
                .collect(),
        }
    }
}
