//! Runs the synthetic operator in closed loop with the teleoperation pipeline and a purely
//! kinematic arm (`q = q_target` each tick), on the default scene, from home.
#![allow(dead_code)]

const DEFAULT_SCENE_TOML: &str = include_str!("../../scenes/default.toml");
const WMRA7_URDF: &str = include_str!("../../scenes/robots/wmra7.urdf");
use intent_teleop::kinematics::{
    orientation_error_rad, position_error_m, ArmState, Chain, ControlFrame, Pose,
};
use intent_teleop::operator::{
    InputSource, MasterSample, OperatorStats, OperatorView, SubjectProfile, Surroundings,
    SyntheticOperator,
};
use intent_teleop::scene::Scene;
use intent_teleop::study::HoldTimer;
use intent_teleop::teleop::{FrameMapping, OmniConfig, TeleopConfig, TeleopPipeline};

/// The trial's criterion (SPEC section 11): within 10 mm and 5 degrees for 0.5 s.
pub const DONE_MM: f64 = 10.0;
pub const DONE_DEG: f64 = 5.0;
pub const DONE_HOLD_S: f64 = 0.5;

/// A subject profile shipped in `subjects/`.
pub fn subject(name: &str) -> SubjectProfile {
    let text = std::fs::read_to_string(super::path(&format!("subjects/{name}.toml")))
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    SubjectProfile::from_toml_str(&text).unwrap_or_else(|e| panic!("{name}: {e}"))
}

pub struct Setup {
    pub chain: Chain,
    pub home: Vec<f64>,
    pub scene: Scene,
}

pub fn setup() -> Setup {
    let scene = Scene::from_toml_str(DEFAULT_SCENE_TOML).unwrap();
    let chain =
        Chain::from_urdf_str(WMRA7_URDF, &scene.arm.base_link, &scene.arm.tip_link).unwrap();
    Setup {
        home: scene.arm.home_q.clone(),
        chain,
        scene,
    }
}

/// A goal `distance_m` from the home tool along the line towards P1 (the middle of the
/// objects), the home orientation turned by `turn`.
pub fn goal_from_home(distance_m: f64, turn: nalgebra::Rotation3<f64>) -> Pose {
    let s = setup();
    let home = s.chain.fk(&s.home).unwrap();
    let centre = s.scene.target("P1/top").unwrap().pose_arm.translation;
    let dir = (centre - home.translation).normalize();
    Pose::new(turn * home.rotation, home.translation + dir * distance_m)
}

#[derive(Debug, Clone)]
pub struct Run {
    pub samples: Vec<MasterSample>,
    pub tools: Vec<Pose>,
    /// When the criterion had held for 0.5 s, s.
    pub completion_s: Option<f64>,
    pub stats: OperatorStats,
    pub final_error_mm: f64,
    pub final_error_deg: f64,
}

pub struct Trial<'a> {
    pub profile: &'a SubjectProfile,
    pub target: &'a str,
    pub assisted: bool,
    pub seed: u64,
    pub omni: OmniConfig,
    pub frame: ControlFrame,
    /// Stop this long after completion (0: at completion), s.
    pub run_on_s: f64,
    pub max_s: f64,
    /// A goal pose instead of the target's (arm base frame); the surroundings are then left out.
    pub goal: Option<Pose>,
    /// The task criterion, mm and degrees (the subject's own tolerances should match).
    pub done_mm: f64,
    pub done_deg: f64,
    /// Another scene for the same arm instead of the default one.
    pub scene: Option<Scene>,
}

impl<'a> Trial<'a> {
    pub fn new(profile: &'a SubjectProfile, target: &'a str, seed: u64) -> Self {
        Self {
            profile,
            target,
            assisted: false,
            seed,
            omni: OmniConfig::default(),
            frame: ControlFrame::Base,
            run_on_s: 0.0,
            max_s: 120.0,
            goal: None,
            done_mm: DONE_MM,
            done_deg: DONE_DEG,
            scene: None,
        }
    }

    pub fn run(&self) -> Run {
        let mut s = setup();
        if let Some(scene) = &self.scene {
            s.scene = scene.clone();
        }
        let grasp = s.scene.target(self.target).unwrap();
        let target = self.goal.unwrap_or(grasp.pose_arm);
        let surroundings = Surroundings::of_scene(&s.scene, Some(grasp.object));
        let surroundings = self.goal.is_none().then_some(&surroundings);
        let config = TeleopConfig {
            frame: self.frame,
            omni: self.omni,
            ..TeleopConfig::default()
        };
        let mut pipeline = TeleopPipeline::new(s.chain.clone(), config).unwrap();
        let mapping = FrameMapping::new(self.frame);
        let mut op = SyntheticOperator::new(self.profile, &mapping, &self.omni, self.seed).unwrap();
        let dt = op.sample_period_s();
        let mut q = s.home.clone();
        let mut run = Run {
            samples: Vec::new(),
            tools: Vec::new(),
            completion_s: None,
            stats: OperatorStats::default(),
            final_error_mm: f64::NAN,
            final_error_deg: f64::NAN,
        };
        let mut hold = HoldTimer::new(DONE_HOLD_S);
        let mut k = 0u64;
        loop {
            let t = k as f64 * dt;
            if t > self.max_s {
                break;
            }
            let tool = s.chain.fk(&q).unwrap();
            let e_mm = position_error_m(&tool, &target) * 1e3;
            let e_deg = orientation_error_rad(&tool, &target).to_degrees();
            run.final_error_mm = e_mm;
            run.final_error_deg = e_deg;
            let held = hold.update(t, e_mm <= self.done_mm && e_deg <= self.done_deg);
            if held && run.completion_s.is_none() {
                run.completion_s = Some(t);
            }
            if let Some(c) = run.completion_s {
                if t - c >= self.run_on_s {
                    break;
                }
            }
            let view = OperatorView {
                t_s: t,
                tool,
                target: Some(target),
                surroundings,
                changes_of_mind: 0,
            };
            let Some(sample) = op.next_sample(&view) else {
                break;
            };
            let arm = ArmState::new(&s.chain, &q).unwrap();
            let increment = pipeline
                .increment(&sample.pose, sample.buttons.clutch(), arm.tool())
                .unwrap();
            let command = pipeline
                .command(&increment, &arm, self.assisted.then_some(&target))
                .unwrap();
            q.clone_from(&command.q_target);
            run.samples.push(sample);
            run.tools.push(tool);
            k += 1;
        }
        run.stats = op.stats();
        run
    }
}
