//! Training the HMM bank end to end, as the excerpt's training: a skilled (synthetic) operator
//! repeatedly preshapes to every grasp of every object from random starts, and each shape
//! class's HMM is fitted on those demonstrations.
//!
//! The demonstrations run on the kinematic arm (the joint targets are taken as reached) rather
//! than in the physics world **(assumed)**: the features depend on the operator's motion and
//! the tool pose only, and the kinematic loop is about a hundred times faster.

use std::collections::BTreeMap;

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::intent::{
    fit_goal_inference, own_grasp_approach, refine_shape_model, train_shape_model, Demonstration,
    FeatureConfig, FeatureExtractor, GoalInferenceConfig, GoalTrace, IntentError, ModelBank,
    Observation, SelfTransition, ShapeFit,
};
use crate::kinematics::{orientation_error_rad, position_error_m, ArmState, Chain};
use crate::operator::{
    InputSource, OperatorView, SubjectError, SubjectProfile, Surroundings, SyntheticOperator,
};
use crate::scene::{Scene, ShapeClass};
use crate::study::HoldTimer;
use crate::teleop::{FrameMapping, TeleopConfig, TeleopError, TeleopPipeline};

/// How the demonstrations are made.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainingSettings {
    /// Demonstrations of each grasp of each object.
    pub repetitions: usize,
    /// Each joint of the start pose is home plus a uniform draw in +/- this, rad.
    pub start_jitter_rad: f64,
    /// A demonstration ends here if it has not reached the preshape, s.
    pub timeout_s: f64,
    /// A demonstration ends once the tool has been within the subject's task tolerances for
    /// this long, s (default 0.5, a study's default hold).
    pub hold_s: f64,
    /// A demonstration with fewer ticks of motion above the noise thresholds is dropped.
    pub min_informative_ticks: usize,
    /// Whether each grasp has a second set of rates for the fine phase of a reach (default
    /// true): there the operator corrects errors of a few millimetres and the directions to the
    /// object's other grasps, and to the objects beyond, are mostly those corrections, which one
    /// set of rates per grasp, learnt mostly on the approach, reads as heading there.
    pub fine_phase: bool,
    /// Whether, with a fine phase, each grasp's approach state emits only its own grasp's
    /// features, the other grasps' at the uniform density (default true;
    /// [`crate::intent::own_grasp_approach`]): rates fitted to every feature read the agreement
    /// of an object's grasps in one direction, which every far object shows, as evidence for
    /// it. A model without a fine phase keeps every rate: its one set also serves near the goal,
    /// where the target's own features are missing and only the other grasps' are left.
    pub own_grasp_approach: bool,
    /// The fine phase's radius around a grasp's target, mm; none (the default): the
    /// demonstrator's own `planning.coarse_radius_mm`, inside which the simulated person stops
    /// the coarse approach and positions and orients in turn **(assumed the same for the
    /// recogniser)**.
    pub fine_radius_mm: Option<f64>,
    /// Where the HMMs' self-transition probability comes from (the label fit, and the start of
    /// a Baum-Welch fit).
    pub self_transition: SelfTransition,
    /// How the shape models are fitted: from the labels (the default), or refined from there by
    /// Baum-Welch. Written only when it is not the default, so label-trained model files are
    /// the same bytes as before this setting existed.
    #[serde(skip_serializing_if = "ShapeFit::is_labels")]
    pub fit: ShapeFit,
    /// Whether to fit goal inference's `beta` and `rho` on the same demonstrations and record
    /// them in the model file (default false; written only when true).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub fit_goal_inference: bool,
    /// The seed.
    pub seed: u64,
}

impl Default for TrainingSettings {
    fn default() -> Self {
        Self {
            repetitions: 4,
            start_jitter_rad: 0.25,
            timeout_s: 30.0,
            hold_s: 0.5,
            min_informative_ticks: 100,
            fine_phase: true,
            own_grasp_approach: true,
            fine_radius_mm: None,
            self_transition: SelfTransition::default(),
            fit: ShapeFit::Labels,
            fit_goal_inference: false,
            seed: 2013,
        }
    }
}

impl TrainingSettings {
    /// The shape models' fine radius for a demonstrator, mm: none without
    /// [`TrainingSettings::fine_phase`], else [`TrainingSettings::fine_radius_mm`] or the
    /// demonstrator's coarse radius.
    pub fn fine_radius_for(&self, subject: &SubjectProfile) -> Option<f64> {
        self.fine_phase.then(|| {
            self.fine_radius_mm
                .unwrap_or(subject.planning.coarse_radius_mm)
        })
    }
}

/// Errors of training.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TrainingError {
    /// The subject cannot drive.
    #[error(transparent)]
    Subject(#[from] SubjectError),
    /// The pipeline refused a tick.
    #[error(transparent)]
    Teleop(#[from] TeleopError),
    /// Fitting failed.
    #[error(transparent)]
    Intent(#[from] IntentError),
    /// No usable demonstration of a grasp.
    #[error("no demonstration of {class} grasp `{grasp}` had enough motion in {attempts} attempts: more repetitions or a longer timeout")]
    NoDemonstration {
        /// The shape class.
        class: &'static str,
        /// The grasp.
        grasp: String,
        /// How many were tried.
        attempts: usize,
    },
}

/// What training did, for the model's provenance and the user.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TrainingReport {
    /// Demonstrations attempted.
    pub attempted: usize,
    /// Demonstrations used (enough informative ticks).
    pub used: usize,
    /// Demonstrations that reached the preshape and held it within the timeout.
    pub reached: usize,
    /// Ticks used.
    pub ticks: usize,
}

/// The demonstrations of every shape class, with each one's grasp.
pub type Demonstrations = BTreeMap<ShapeClass, Vec<Demonstration>>;

/// What the demonstrations give: the HMMs' per-class demonstrations, and every used
/// demonstration as goal inference reads it.
#[derive(Debug, Clone, Default)]
pub struct DemonstrationSet {
    /// Per shape class, for the HMMs.
    pub shapes: Demonstrations,
    /// Every used demonstration, for goal inference, in target order.
    pub goal: Vec<GoalTrace>,
}

/// Makes the demonstrations and fits one HMM per shape class of `scene`: from the labels, then,
/// with [`ShapeFit::BaumWelch`], refined by Baum-Welch without them. The model's provenance
/// records the scene, the subject, the settings, the report and, for Baum-Welch, each class's
/// iterations and log-likelihoods under `fit`.
pub fn train_bank(
    scene: &Scene,
    chain: &Chain,
    subject: &SubjectProfile,
    teleop: &TeleopConfig,
    features: FeatureConfig,
    settings: &TrainingSettings,
) -> Result<(ModelBank, TrainingReport), TrainingError> {
    let (set, report) = demonstrations(scene, chain, subject, teleop, features, settings)?;
    let demos = set.shapes;
    let mut shapes = BTreeMap::new();
    let mut fits = serde_json::Map::new();
    for (class, list) in &demos {
        let Some(first) = scene.objects.iter().find(|o| o.shape.class() == *class) else {
            continue;
        };
        let grasps: Vec<String> = first.grasps.iter().map(|g| g.name.clone()).collect();
        let model = train_shape_model(
            *class,
            grasps,
            settings.fine_radius_for(subject),
            list,
            features.map,
            settings.self_transition,
        )?;
        let model = if settings.own_grasp_approach && model.n_phases() > 1 {
            own_grasp_approach(*class, &model)?
        } else {
            model
        };
        let model = match settings.fit {
            ShapeFit::Labels => model,
            ShapeFit::BaumWelch { max_iter, tol } => {
                let (refined, fit) = refine_shape_model(*class, &model, list, max_iter, tol)?;
                fits.insert(class.name().into(), serde_json::json!(fit));
                refined
            }
        };
        shapes.insert(*class, model);
    }
    let mut provenance = serde_json::json!({
        "trained_on": "synthetic-operator demonstrations on the kinematic arm",
        "scene": scene.name,
        "subject": subject.id,
        "settings": settings,
        "report": report,
    });
    if !settings.fit.is_labels() {
        provenance["fit"] = serde_json::json!({
            "method": settings.fit.name(),
            "shapes": fits,
        });
    }
    let bank = ModelBank::new(features, shapes, provenance)?;
    let bank = if settings.fit_goal_inference {
        let fit = fit_goal_inference(features, scene, GoalInferenceConfig::default(), &set.goal)?;
        bank.with_goal_fit(fit)?
    } else {
        bank
    };
    Ok((bank, report))
}

/// The demonstrations [`train_bank`] fits: for every target of `scene`, `settings.repetitions`
/// runs of the subject from a jittered home pose, each ending once the tool has been held
/// within the subject's task tolerances for `settings.hold_s` (as a trial ends) or at the timeout,
/// and kept if it has at least `settings.min_informative_ticks` ticks with a feature present.
/// With [`TrainingSettings::fine_phase`], each tick records the phase the tool is in for each
/// grasp of the object ([`FeatureExtractor::object_phases`]). Each used demonstration is also
/// kept whole, as goal inference reads it.
pub fn demonstrations(
    scene: &Scene,
    chain: &Chain,
    subject: &SubjectProfile,
    teleop: &TeleopConfig,
    features: FeatureConfig,
    settings: &TrainingSettings,
) -> Result<(DemonstrationSet, TrainingReport), TrainingError> {
    let targets = scene.targets();
    let extractor = FeatureExtractor::new(features, &targets)?;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut demos = Demonstrations::new();
    let mut goal = Vec::new();
    let mut report = TrainingReport::default();
    let fine_radius_mm = settings.fine_radius_for(subject);
    let mut labels = Vec::new();
    let mut obs = Vec::new();
    for (ti, target) in targets.iter().enumerate() {
        let object = &scene.objects[target.object];
        let class = object.shape.class();
        let mut got = 0;
        for _ in 0..settings.repetitions {
            report.attempted += 1;
            let q0: Vec<f64> = scene
                .arm
                .home_q
                .iter()
                .zip(&chain.joints)
                .map(|(h, j)| {
                    let d =
                        rng.random_range(-settings.start_jitter_rad..=settings.start_jitter_rad);
                    (h + d).clamp(j.limits.lower, j.limits.upper)
                })
                .collect();
            let seed = rng.random::<u64>();
            let mut observations = Vec::new();
            let mut phases = Vec::new();
            let mut trace = GoalTrace::new(ti, targets.len());
            let reach = Reach {
                scene,
                chain,
                subject,
                teleop,
                target_index: ti,
                q0,
                seed,
                hold_s: settings.hold_s,
                timeout_s: settings.timeout_s,
            };
            let reached = kinematic_reach(&reach, &extractor, |observation| {
                extractor.hmm_object_features(observation, target.object, &mut obs);
                observations.push(obs.clone());
                extractor.object_phases(observation, target.object, fine_radius_mm, &mut labels);
                phases.push(labels.clone());
                trace.push(observation);
            })?;
            // The demonstrator heads for this grasp throughout, whether or not the arm gets
            // there in time: every demonstration with enough motion counts.
            report.reached += reached as usize;
            let informative = observations
                .iter()
                .filter(|o| o.iter().any(|x| x.is_finite()))
                .count();
            if informative >= settings.min_informative_ticks {
                got += 1;
                report.used += 1;
                report.ticks += observations.len();
                demos.entry(class).or_default().push(Demonstration {
                    grasp: target.grasp,
                    observations,
                    phases,
                });
                goal.push(trace);
            }
        }
        if got == 0 {
            return Err(TrainingError::NoDemonstration {
                class: class.name(),
                grasp: target.label.clone(),
                attempts: settings.repetitions,
            });
        }
    }
    Ok((
        DemonstrationSet {
            shapes: demos,
            goal,
        },
        report,
    ))
}

/// One reach of a synthetic operator on the kinematic arm (the joint targets taken as
/// reached), as training makes its demonstrations.
#[derive(Debug, Clone)]
pub struct Reach<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// The arm.
    pub chain: &'a Chain,
    /// The operator.
    pub subject: &'a SubjectProfile,
    /// The teleoperation settings.
    pub teleop: &'a TeleopConfig,
    /// The target's position in [`Scene::targets`].
    pub target_index: usize,
    /// The start pose, rad.
    pub q0: Vec<f64>,
    /// The operator's seed.
    pub seed: u64,
    /// The reach ends once the tool has been within the subject's task tolerances this long, s.
    pub hold_s: f64,
    /// ... or after this long, s.
    pub timeout_s: f64,
}

/// Runs `reach`, calling `on_tick` with every tick's observation ([`FeatureExtractor::observe`]
/// of the tool pose and the slave increment) while the clutch is engaged. Returns whether the
/// tool reached and held the target.
pub fn kinematic_reach(
    reach: &Reach<'_>,
    extractor: &FeatureExtractor,
    mut on_tick: impl FnMut(&Observation),
) -> Result<bool, TrainingError> {
    let Reach {
        scene,
        chain,
        subject,
        teleop,
        ..
    } = *reach;
    let targets = scene.targets();
    let Some(target) = targets.get(reach.target_index) else {
        return Ok(false);
    };
    let surroundings = Surroundings::of_scene(scene, Some(target.object));
    let mapping =
        FrameMapping::new(teleop.frame).with_scale(teleop.translation_scale, teleop.rotation_scale);
    let dt = teleop.omni.increment_period_s;
    let max_ticks = (reach.timeout_s / dt).ceil() as usize;
    let mut op = SyntheticOperator::new(subject, &mapping, &teleop.omni, reach.seed)?;
    let mut pipeline = TeleopPipeline::new(chain.clone(), *teleop)?;
    let mut arm = ArmState::new(chain, &reach.q0).map_err(TeleopError::from)?;
    let mut observation = Observation::missing(targets.len());
    let mut hold = HoldTimer::new(reach.hold_s);
    for k in 0..max_ticks {
        let view = OperatorView {
            t_s: k as f64 * dt,
            tool: *arm.tool(),
            target: Some(target.pose_arm),
            surroundings: Some(&surroundings),
            changes_of_mind: 0,
        };
        let Some(sample) = op.next_sample(&view) else {
            break;
        };
        let increment = pipeline.increment(&sample.pose, sample.buttons.clutch(), arm.tool())?;
        if increment.clutch {
            extractor.observe(arm.tool(), &increment.v_s_base, &mut observation);
            on_tick(&observation);
        }
        let q = pipeline.command(&increment, &arm, None)?.q_target.clone();
        arm.update(chain, &q).map_err(TeleopError::from)?;
        let tool = *arm.tool();
        let within = position_error_m(&tool, &target.pose_arm)
            <= subject.task.position_tolerance_mm * 1e-3
            && orientation_error_rad(&tool, &target.pose_arm)
                <= subject.task.orientation_tolerance_deg.to_radians();
        if hold.update((k + 1) as f64 * dt, within) {
            return Ok(true);
        }
    }
    Ok(false)
}
