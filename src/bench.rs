//! Seeded workloads of the program's hot paths, shared by the criterion benchmarks
//! (`benches/`) and `intent-teleop bench`, so both measure the same thing.

use std::hint::black_box;
use std::time::{Duration, Instant};

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use crate::kinematics::{Chain, ControlFrame, DhTable, IkConfig, Pose, Twist, VelocityIk};
use crate::teleop::{TeleopConfig, TeleopPipeline};

/// One benchmarked hot path.
pub trait Workload {
    /// The name reported by `intent-teleop bench` (`ik_tick`, ...).
    fn name(&self) -> &'static str;
    /// The target median time of one operation, nanoseconds.
    fn target_ns(&self) -> f64;
    /// Runs one operation.
    fn run_once(&mut self);
    /// Simulated seconds one operation covers, for a real-time factor (None: not a simulation).
    fn simulated_s(&self) -> Option<f64> {
        None
    }
    /// A figure of how well the operation does its job, measured apart from the timing (None:
    /// none).
    fn quality(&self) -> Option<Quality> {
        None
    }
}

/// How well a timed operation does its job: what a faster version must keep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quality {
    /// Its name in `intent-teleop bench` (`physics_step_tracking`).
    pub name: &'static str,
    /// The figure.
    pub value: f64,
    /// The most it may be.
    pub at_most: f64,
    /// Its unit (`mrad`).
    pub unit: &'static str,
}

/// The most a joint of [`PhysicsStep`]'s arm lags its moving target, rad: `max |q(t) - q*(t)|`
/// over every joint and step from 0.5 s to `duration_s`, the joints at the end of a step
/// against the target at that time (as the MuJoCo peer script, `physics_mujoco.py`, measures
/// MuJoCo on the same workload).
pub fn physics_tracking_rad(duration_s: f64) -> f64 {
    let mut w = PhysicsStep::new();
    let steps = (duration_s * 1e3).round() as usize;
    let mut worst: f64 = 0.0;
    for k in 0..steps {
        let q_target = w.target(k + 1);
        w.run_once();
        if k >= 500 {
            for (q, t) in w.world.joint_positions().iter().zip(&q_target) {
                worst = worst.max((q - t).abs());
            }
        }
    }
    worst
}

/// One IK tick of the 7-DOF arm: FK, Jacobian, manipulability, Chan-Dubey weights and the
/// WLN + SR solve, on a seeded stream of joint states and commanded increments.
pub struct IkTick {
    chain: Chain,
    ik: VelocityIk,
    qs: Vec<[f64; 7]>,
    vs: Vec<Twist>,
    dq: [f64; 7],
    i: usize,
}

impl IkTick {
    /// The workload, from `seed`.
    pub fn new(seed: u64) -> Self {
        let dh = DhTable::wmra7();
        let chain = dh.to_chain();
        let ik =
            VelocityIk::new(&chain, IkConfig::default()).expect("default IK settings are valid");
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let qs = (0..256)
            .map(|_| {
                let mut q = [0.0; 7];
                for (j, lim) in dh.limits.iter().enumerate() {
                    let margin = 0.05 * (lim.upper - lim.lower);
                    q[j] = rng.random_range(lim.lower + margin..lim.upper - margin);
                }
                q
            })
            .collect();
        let vs = (0..256)
            .map(|_| {
                Twist::from_fn(|r, _| if r < 3 { 1e-3 } else { 5e-3 } * rng.random_range(-1.0..1.0))
            })
            .collect();
        Self {
            chain,
            ik,
            qs,
            vs,
            dq: [0.0; 7],
            i: 0,
        }
    }
}

impl Workload for IkTick {
    fn name(&self) -> &'static str {
        "ik_tick"
    }
    fn target_ns(&self) -> f64 {
        1000.0
    }
    #[inline]
    fn run_once(&mut self) {
        let k = self.i & 255;
        self.i = self.i.wrapping_add(1);
        let report = self.ik.solve(
            &self.chain,
            black_box(&self.qs[k]),
            black_box(&self.vs[k]),
            ControlFrame::Base,
            &mut self.dq,
        );
        black_box((&report, &self.dq));
    }
}

/// One teleoperation tick: clutched increment (Eqs. 8-14), mapping (Eq. 16), directions to the
/// target and scaling (Eqs. 18-39), and the IK step, on a seeded stylus random walk.
pub struct PipelineTick {
    pipeline: TeleopPipeline,
    qs: Vec<[f64; 7]>,
    stylus: Vec<Pose>,
    goal: Pose,
    i: usize,
}

impl PipelineTick {
    /// The workload, from `seed`.
    pub fn new(seed: u64) -> Self {
        let dh = DhTable::wmra7();
        let chain = dh.to_chain();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let qs: Vec<[f64; 7]> = (0..256)
            .map(|_| {
                let mut q = [0.0; 7];
                for (j, lim) in dh.limits.iter().enumerate() {
                    let margin = 0.05 * (lim.upper - lim.lower);
                    q[j] = rng.random_range(lim.lower + margin..lim.upper - margin);
                }
                q
            })
            .collect();
        let mut p = nalgebra::Vector3::zeros();
        let mut r = nalgebra::Rotation3::identity();
        let stylus = (0..256)
            .map(|_| {
                p += nalgebra::Vector3::from_fn(|_, _| rng.random_range(-1e-3..1e-3));
                r = nalgebra::Rotation3::from_scaled_axis(nalgebra::Vector3::from_fn(|_, _| {
                    rng.random_range(-5e-3..5e-3)
                })) * r;
                Pose::new(r, p)
            })
            .collect();
        let goal = chain
            .fk(&[1.2, 0.6, 0.1, 1.4, 0.2, 0.7, 0.1])
            .expect("seven joints");
        let pipeline = TeleopPipeline::new(chain, TeleopConfig::default())
            .expect("default teleoperation settings are valid");
        Self {
            pipeline,
            qs,
            stylus,
            goal,
            i: 0,
        }
    }
}

impl Workload for PipelineTick {
    fn name(&self) -> &'static str {
        "pipeline_tick"
    }
    fn target_ns(&self) -> f64 {
        1500.0
    }
    #[inline]
    fn run_once(&mut self) {
        let k = self.i & 255;
        self.i = self.i.wrapping_add(1);
        let trace = self.pipeline.tick(
            black_box(&self.stylus[k]),
            true,
            black_box(&self.qs[k]),
            Some(&self.goal),
        );
        let _ = black_box(trace.map(|t| t.command.dq[0]));
    }
}

/// One physics step of the default scene (arm, gripper, table, six objects) at 1 kHz, the arm's
/// motors following home plus slow sinusoids.
pub struct PhysicsStep {
    world: crate::sim::SimWorld,
    home: Vec<f64>,
    k: usize,
}

/// The default scene and the arm, for workloads and tests that need a whole world.
pub const DEFAULT_SCENE_TOML: &str = include_str!("../scenes/default.toml");
/// The remote arm's URDF as shipped.
pub const WMRA7_URDF: &str = include_str!("../scenes/robots/wmra7.urdf");

impl PhysicsStep {
    /// The workload (deterministic: no random inputs).
    pub fn new() -> Self {
        let scene = crate::scene::Scene::from_toml_str(DEFAULT_SCENE_TOML)
            .expect("the shipped default scene parses");
        let chain = Chain::from_urdf_str(WMRA7_URDF, &scene.arm.base_link, &scene.arm.tip_link)
            .expect("the shipped arm loads");
        let world =
            crate::sim::SimWorld::new(&scene, WMRA7_URDF, &chain, crate::sim::SimConfig::default())
                .expect("the shipped scene builds");
        Self {
            world,
            home: scene.arm.home_q.clone(),
            k: 0,
        }
    }
}

impl Default for PhysicsStep {
    fn default() -> Self {
        Self::new()
    }
}

impl Workload for PhysicsStep {
    fn name(&self) -> &'static str {
        "physics_step"
    }
    fn target_ns(&self) -> f64 {
        // Ahead of MuJoCo on the same workload (its C rollout measured 6.6-9.7 us a step here).
        8_000.0
    }
    fn run_once(&mut self) {
        // A slow 4-second cycle, so the arm keeps moving but stays near home.
        let t = (self.k % 4000) as f64 * 1e-3;
        self.k += 1;
        let w = 2.0 * std::f64::consts::PI / 4.0;
        let q: Vec<f64> = self.home.iter().map(|h| h + 0.1 * (w * t).sin()).collect();
        let qd: Vec<f64> = self.home.iter().map(|_| 0.1 * w * (w * t).cos()).collect();
        let _ = self.world.set_joint_targets(&q, &qd);
        self.world.step();
        black_box(self.world.contacts());
    }
    fn quality(&self) -> Option<Quality> {
        Some(Quality {
            name: "physics_step_tracking",
            value: physics_tracking_rad(8.0) * 1e3,
            at_most: 0.4,
            unit: "mrad",
        })
    }
}

impl PhysicsStep {
    /// The joint targets of step `k`, as `run_once` commands them.
    fn target(&self, k: usize) -> Vec<f64> {
        let t = (k % 4000) as f64 * 1e-3;
        let w = 2.0 * std::f64::consts::PI / 4.0;
        self.home.iter().map(|h| h + 0.1 * (w * t).sin()).collect()
    }
}

/// One tick of the synthetic operator (default subject) in closed loop with a kinematic arm
/// moving towards a fixed goal: delayed view, perception and motor noise, submovement
/// planning and clutching. The arm's poses are precomputed, so only the operator is timed.
pub struct OperatorTick {
    operator: crate::operator::SyntheticOperator,
    tools: Vec<Pose>,
    goal: Pose,
    seed: u64,
    i: usize,
}

impl OperatorTick {
    /// The workload, from `seed`.
    pub fn new(seed: u64) -> Self {
        let chain = DhTable::wmra7().to_chain();
        let start = chain
            .fk(&[1.2, 0.6, 0.1, 1.4, 0.2, 0.7, 0.1])
            .expect("seven joints");
        let goal = chain
            .fk(&[1.0, 0.7, 0.2, 1.2, 0.1, 0.9, 0.3])
            .expect("seven joints");
        // A tool sliding from start towards the goal and back, 1000 ticks each way.
        let tools = (0..2000)
            .map(|k| {
                let s = if k < 1000 { k } else { 2000 - k } as f64 / 1000.0;
                let rot = start.rotation
                    * nalgebra::Rotation3::from_scaled_axis(
                        (start.rotation.inverse() * goal.rotation).scaled_axis() * s,
                    );
                Pose::new(rot, start.translation.lerp(&goal.translation, s))
            })
            .collect();
        Self {
            operator: Self::operator(seed),
            tools,
            goal,
            seed,
            i: 0,
        }
    }

    fn operator(seed: u64) -> crate::operator::SyntheticOperator {
        crate::operator::SyntheticOperator::new(
            &crate::operator::SubjectProfile::default(),
            &crate::teleop::FrameMapping::new(ControlFrame::Base),
            &crate::teleop::OmniConfig::default(),
            seed,
        )
        .expect("the default subject is valid")
    }
}

impl Workload for OperatorTick {
    fn name(&self) -> &'static str {
        "operator_tick"
    }
    fn target_ns(&self) -> f64 {
        2000.0
    }
    #[inline]
    fn run_once(&mut self) {
        use crate::operator::InputSource;
        let k = self.i % self.tools.len();
        self.i = self.i.wrapping_add(1);
        let view = crate::operator::OperatorView {
            t_s: self.i as f64 * 0.01,
            tool: self.tools[k],
            target: Some(self.goal),
            surroundings: None,
            changes_of_mind: 0,
        };
        if self.operator.next_sample(black_box(&view)).is_none() {
            // Gave up at the timeout: start a new trial.
            self.operator = Self::operator(self.seed);
        }
    }
}

/// Six objects with four grasps each (three cylinders: top and three sides; three boxes: top,
/// front, left and right), for the recogniser workload.
pub const SIX_BY_FOUR_SCENE_TOML: &str = include_str!("../scenes/six-by-four.toml");

/// A model bank for `scene` in which every state `s` of a shape with `K` grasps has, on its
/// approach, rate 6 on every translation dimension and on its own rotation dimension and rate 1
/// on the other rotation dimensions, and rate 1 everywhere in its fine phase (within 40 mm, as
/// the trained models have): a stand-in for trained models, for timing.
pub fn synthetic_model_bank(
    scene: &crate::scene::Scene,
) -> Result<crate::intent::ModelBank, crate::intent::IntentError> {
    use crate::intent::{sticky_transmat, FeatureConfig, ModelBank, ShapeModel};
    let features = FeatureConfig::default();
    let mut shapes = std::collections::BTreeMap::new();
    for o in &scene.objects {
        let class = o.shape.class();
        if shapes.contains_key(&class) {
            continue;
        }
        let k = o.grasps.len();
        let rates: Vec<Vec<f64>> = (0..2 * k)
            .map(|row| {
                (0..2 * k)
                    .map(|d| {
                        if row < k && (d < k || d == k + row) {
                            6.0
                        } else {
                            1.0
                        }
                    })
                    .collect()
            })
            .collect();
        let transmat = sticky_transmat(k, 0.95).map_err(|error| {
            crate::intent::IntentError::TrainParameter {
                class: class.name(),
                error,
            }
        })?;
        let model = ShapeModel::with_phases(
            class,
            o.grasps.iter().map(|g| g.name.clone()).collect(),
            Some(40.0),
            &vec![1.0 / k.max(1) as f64; k],
            &transmat,
            &rates,
            features.map,
        )?;
        shapes.insert(class, model);
    }
    ModelBank::new(features, shapes, serde_json::json!({"synthetic": true}))
}

/// One recognition tick of the three recognisers (the HMM bank, maximum projection and goal
/// inference) for six objects with four grasps each: features to all 24 targets, six online
/// forward and Viterbi updates, the posteriors; on a seeded stream of tool poses and increments.
pub struct RecognizerUpdate {
    features: crate::intent::FeatureExtractor,
    observation: crate::intent::Observation,
    hmm: crate::intent::HmmRecognizer,
    max_projection: crate::intent::MaxProjection,
    goal: crate::intent::GoalInference,
    tools: Vec<Pose>,
    increments: Vec<Twist>,
    i: usize,
}

impl RecognizerUpdate {
    /// The workload, from `seed`.
    pub fn new(seed: u64) -> Self {
        use crate::intent::{HmmRecognizer, HmmRecognizerConfig, MaxProjection};
        let scene = crate::scene::Scene::from_toml_str(SIX_BY_FOUR_SCENE_TOML)
            .expect("the benchmark scene parses");
        let bank = synthetic_model_bank(&scene).expect("the synthetic models are valid");
        let hmm = HmmRecognizer::new(&bank, &scene, HmmRecognizerConfig::default())
            .expect("the synthetic models fit the scene");
        let max_projection =
            MaxProjection::new(*bank.features(), &scene).expect("the scene has targets");
        let goal = crate::intent::GoalInference::new(
            *bank.features(),
            &scene,
            crate::intent::GoalInferenceConfig::default(),
        )
        .expect("the default settings are valid");
        let targets = scene.targets();
        let features = crate::intent::FeatureExtractor::new(*bank.features(), &targets)
            .expect("the scene has targets");
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let tools = (0..256)
            .map(|_| {
                let p = nalgebra::Vector3::new(
                    rng.random_range(0.35..0.6),
                    rng.random_range(0.2..0.7),
                    rng.random_range(-0.25..0.0),
                );
                let r =
                    nalgebra::Rotation3::from_scaled_axis(nalgebra::Vector3::from_fn(|_, _| {
                        rng.random_range(-3.0..3.0)
                    }));
                Pose::new(r, p)
            })
            .collect();
        let increments = (0..256)
            .map(|_| {
                Twist::from_fn(|r, _| if r < 3 { 1e-3 } else { 5e-3 } * rng.random_range(-1.0..1.0))
            })
            .collect();
        Self {
            observation: crate::intent::Observation::missing(targets.len()),
            features,
            hmm,
            max_projection,
            goal,
            tools,
            increments,
            i: 0,
        }
    }
}

impl Workload for RecognizerUpdate {
    fn name(&self) -> &'static str {
        "recognizer_update"
    }
    fn target_ns(&self) -> f64 {
        3000.0
    }
    #[inline]
    fn run_once(&mut self) {
        use crate::intent::Recognizer;
        let k = self.i & 255;
        self.i = self.i.wrapping_add(1);
        let tool = black_box(&self.tools[k]);
        let inc = black_box(&self.increments[k]);
        self.features.observe(tool, inc, &mut self.observation);
        black_box(self.hmm.observe(&self.observation).target);
        black_box(self.max_projection.observe(&self.observation).target);
        black_box(self.goal.observe(&self.observation).target);
    }
}

/// A 30-simulated-second closed-loop trial on the default scene: the default skilled subject
/// reaching for `C1/top` unassisted (the criterion made unreachable so every trial lasts the full
/// 30 s), every recogniser every tick, physics at 1 kHz. Target: 0.5 s (60 times real time).
pub struct Trial30s {
    study: crate::study::LoadedStudy,
    seed: u64,
}

/// The shipped default model.
pub const DEFAULT_MODEL_JSON: &str = include_str!("../results/models/default.json");

/// A study of the bundled default scene, the default subject and the shipped model: every
/// target, every mode, one repetition (what the trial workloads run trials of).
pub fn default_study(seed: u64) -> crate::study::LoadedStudy {
    let scene = crate::study::LoadedScene::from_strs(DEFAULT_SCENE_TOML, WMRA7_URDF)
        .expect("the shipped default scene and arm load");
    let bank = crate::intent::ModelBank::from_json_str_for_scene(DEFAULT_MODEL_JSON, &scene.scene)
        .expect("the shipped model fits the shipped scene");
    let study = crate::study::Study::from_toml_str(&format!(
        "name = \"bench\"\nseed = {seed}\nscenes = [\"default\"]\nsubjects = [\"default\"]\n\
         targets = \"all\"\nmodes = [\"unassisted\", \"max-projection\", \"hmm\", \"oracle\"]\n"
    ))
    .expect("the benchmark study parses");
    crate::study::LoadedStudy::new(
        study,
        std::path::Path::new("bench"),
        vec![scene],
        vec![crate::operator::SubjectProfile::default()],
        vec![bank],
        0,
    )
    .expect("the benchmark study plans")
}

impl Trial30s {
    /// The workload.
    pub fn new(seed: u64) -> Self {
        Self {
            study: default_study(seed),
            seed,
        }
    }

    fn targets(&self) -> Vec<String> {
        self.study
            .target_labels()
            .into_iter()
            .next()
            .unwrap_or_default()
    }

    fn run(&mut self) -> f64 {
        self.seed = self.seed.wrapping_add(1);
        self.trial(
            self.seed,
            "C1/top",
            crate::study::Mode::Unassisted,
            30.0,
            1e-9,
        )
    }

    /// One trial's CSV rows (ticks and trial), `timeout_s` long at most.
    fn trial_rows(
        &self,
        seed: u64,
        target: &str,
        mode: crate::study::Mode,
        timeout_s: f64,
    ) -> Vec<u8> {
        let mut sink = crate::study::CsvObserver::new(Vec::new(), Vec::new(), None::<Vec<u8>>);
        self.trial_into(seed, target, mode, timeout_s, 10.0, &mut sink);
        let mut out = sink.ticks;
        out.extend(sink.trials);
        out
    }

    /// One trial of the default subject: `timeout_s` long, or until within `tolerance` (mm and
    /// degrees) of `target` for 0.5 s. Returns the simulated seconds it covered.
    fn trial(
        &self,
        seed: u64,
        target: &str,
        mode: crate::study::Mode,
        timeout_s: f64,
        tolerance: f64,
    ) -> f64 {
        let mut sink =
            crate::study::CsvObserver::new(std::io::sink(), std::io::sink(), None::<std::io::Sink>);
        self.trial_into(seed, target, mode, timeout_s, tolerance, &mut sink)
    }

    fn trial_into(
        &self,
        seed: u64,
        target: &str,
        mode: crate::study::Mode,
        timeout_s: f64,
        tolerance: f64,
        sink: &mut dyn crate::study::TrialObserver,
    ) -> f64 {
        // The workload is built from the bundled scene, subject and model: a failure here is a
        // bug, and timing an empty run instead would report it as fast.
        let mut setup = self
            .study
            .setup(0)
            .expect("the benchmark study has its scene");
        setup.task = crate::study::TaskCriterion {
            position_tolerance_mm: tolerance,
            orientation_tolerance_deg: tolerance,
            hold_s: 0.5f64.min(timeout_s / 2.0),
            timeout_s,
        };
        let spec = crate::study::TrialSpec {
            id: 0,
            scene: 0,
            subject: 0,
            target: target.into(),
            mode,
            repetition: 0,
            seed,
            first_target: None,
        };
        let record = self
            .study
            .run_trial_in(&setup, &spec, sink)
            .expect("a bundled-scene trial runs");
        record.completion_time_s
    }
}

impl Workload for Trial30s {
    fn name(&self) -> &'static str {
        "trial_30s"
    }
    fn target_ns(&self) -> f64 {
        // 100 times real time.
        0.3e9
    }
    fn run_once(&mut self) {
        black_box(self.run());
    }
    fn simulated_s(&self) -> Option<f64> {
        // Unassisted with a tolerance no trial meets: always the whole 30 s.
        Some(30.0)
    }
}

/// Exporting one 30-simulated-second trial to MCAP as `intent-teleop export` does: the trial run
/// again with every tick recorded (as [`Trial30s`]: `C1/top` unassisted, the whole 30 s), then
/// written with every topic into memory. Target: 2 s.
pub struct ExportMcap30s {
    trials: Trial30s,
    arm: crate::viz::ArmGeometry,
    seed: u64,
}

impl ExportMcap30s {
    /// The workload.
    pub fn new(seed: u64) -> Self {
        let trials = Trial30s::new(seed);
        let scene = &trials.study.scenes[0];
        let arm = crate::viz::ArmGeometry::from_urdf_str(&scene.urdf_text, &scene.chain)
            .expect("the shipped arm's URDF has its geometry");
        Self { trials, arm, seed }
    }

    /// One export; returns the file's size in bytes.
    pub fn export(&mut self) -> usize {
        self.seed = self.seed.wrapping_add(1);
        let mut recorder = crate::viz::FrameRecorder::default();
        self.trials.trial_into(
            self.seed,
            "C1/top",
            crate::study::Mode::Unassisted,
            30.0,
            1e-9,
            &mut recorder,
        );
        let scene = &self.trials.study.scenes[0];
        let truth = scene
            .targets
            .iter()
            .position(|t| t.label == "C1/top")
            .unwrap_or(0);
        let trial = crate::viz::TrialScene {
            scene: &scene.scene,
            targets: &scene.targets,
            truth,
            chain: &scene.chain,
            arm: &self.arm,
            labels: [("trial_id".to_string(), "0".to_string())].into(),
        };
        crate::viz::write_mcap(&trial, &recorder.ticks, std::io::Cursor::new(Vec::new()))
            .expect("a recorded trial writes")
            .into_inner()
            .len()
    }
}

impl Workload for ExportMcap30s {
    fn name(&self) -> &'static str {
        "export_mcap_30s"
    }
    fn target_ns(&self) -> f64 {
        2e9
    }
    fn run_once(&mut self) {
        black_box(self.export());
    }
    fn simulated_s(&self) -> Option<f64> {
        Some(30.0)
    }
}

/// A study of 100 trials (the default subject, cycling through every target of the default
/// scene and the five modes, 5 simulated seconds at most each) on a pool of `threads` threads.
/// Targets: 100 trials at 60 times real time on one thread, and 1.8 times that throughput on two.
pub struct StudyThroughput {
    trials: Trial30s,
    pool: rayon::ThreadPool,
    threads: usize,
    seed: u64,
    /// Simulated seconds of the last run (500 before any: 100 trials of 5 s at most).
    simulated_s: f64,
}

impl StudyThroughput {
    /// The workload on `threads` threads.
    pub fn new(seed: u64, threads: usize) -> Self {
        Self {
            trials: Trial30s::new(seed),
            pool: rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool of the benchmark's size"),
            threads,
            seed,
            simulated_s: 500.0,
        }
    }
}

impl Workload for StudyThroughput {
    fn name(&self) -> &'static str {
        if self.threads == 1 {
            "study_100_trials_1_thread"
        } else {
            "study_100_trials_2_threads"
        }
    }
    fn target_ns(&self) -> f64 {
        // 60 times real time over the simulated seconds the trials cover (those that succeed
        // end before their 5 s), and on two threads 1.8 times that throughput.
        let one = self.simulated_s / 60.0 * 1e9;
        if self.threads == 1 {
            one
        } else {
            one / 1.8
        }
    }
    fn simulated_s(&self) -> Option<f64> {
        Some(self.simulated_s)
    }
    fn run_once(&mut self) {
        use rayon::prelude::*;
        let targets = self.trials.targets();
        // The same 100 trials every time, on one thread or two: the medians compare equal work.
        let seed = self.seed;
        let trials = &self.trials;
        let work = || {
            (0..100u64)
                .into_par_iter()
                .map(|i| {
                    let mode = crate::study::Mode::ALL[i as usize % crate::study::Mode::ALL.len()];
                    let target =
                        &targets[(i as usize / crate::study::Mode::ALL.len()) % targets.len()];
                    trials.trial(crate::study::splitmix64(seed ^ i), target, mode, 5.0, 10.0)
                })
                .sum::<f64>()
        };
        self.simulated_s = black_box(self.pool.install(work));
    }
}

/// Peak memory of a study of `trials` short (1 s) trials run as the study runner does (chunks of
/// 16 trials in parallel on `threads` threads, each trial's rows held until its chunk is
/// written): this process's resident-set high-water mark afterwards, bytes (`None` where the
/// system does not report it). Run it before anything else in the process.
pub fn study_peak_memory_bytes(trials: usize, threads: usize, seed: u64) -> Option<u64> {
    use rayon::prelude::*;
    let w = Trial30s::new(seed);
    let targets = w.targets();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .ok()?;
    let ids: Vec<u64> = (0..trials as u64).collect();
    let mut written = 0usize;
    for chunk in ids.chunks(16) {
        let rows: Vec<Vec<u8>> = pool.install(|| {
            chunk
                .par_iter()
                .map(|&i| {
                    let mode = crate::study::Mode::ALL[i as usize % crate::study::Mode::ALL.len()];
                    let target =
                        &targets[(i as usize / crate::study::Mode::ALL.len()) % targets.len()];
                    w.trial_rows(crate::study::splitmix64(seed ^ i), target, mode, 1.0)
                })
                .collect()
        });
        written += rows.iter().map(|r| r.len()).sum::<usize>();
    }
    black_box(written);
    peak_rss_bytes()
}

/// This process's resident-set high-water mark, bytes (Linux `/proc/self/status` `VmHWM`).
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The median time of one operation of `w`, nanoseconds: batches of operations are timed for
/// about `budget`, and the median over batches is taken.
pub fn measure(w: &mut dyn Workload, budget: Duration) -> f64 {
    // Warm up and size a batch to about 1 ms.
    let start = Instant::now();
    let mut n = 0u64;
    while start.elapsed() < Duration::from_millis(20) {
        w.run_once();
        n += 1;
    }
    let per_op = start.elapsed().as_secs_f64() / n.max(1) as f64;
    let batch = ((1e-3 / per_op).ceil() as u64).max(1);
    let mut samples = Vec::new();
    // A slow operation (a whole trial or study) counts its warm-up run and takes three samples.
    let min_samples = if per_op > 0.1 {
        samples.push(per_op * 1e9);
        3
    } else {
        5
    };
    let start = Instant::now();
    while start.elapsed() < budget || samples.len() < min_samples {
        let t = Instant::now();
        for _ in 0..batch {
            w.run_once();
        }
        samples.push(t.elapsed().as_secs_f64() * 1e9 / batch as f64);
    }
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// Every workload, seeded.
pub fn all_workloads(seed: u64) -> Vec<Box<dyn Workload>> {
    vec![
        Box::new(IkTick::new(seed)),
        Box::new(PipelineTick::new(seed)),
        Box::new(OperatorTick::new(seed)),
        Box::new(PhysicsStep::new()),
        Box::new(RecognizerUpdate::new(seed)),
        Box::new(Trial30s::new(seed)),
        Box::new(ExportMcap30s::new(seed)),
        Box::new(StudyThroughput::new(seed, 1)),
        Box::new(StudyThroughput::new(seed, 2)),
    ]
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_bench_names_are_the_ones_results_and_ci_read() {
        let names: Vec<&str> = super::all_workloads(1).iter().map(|w| w.name()).collect();
        assert_eq!(
            names,
            [
                "ik_tick",
                "pipeline_tick",
                "operator_tick",
                "physics_step",
                "recognizer_update",
                "trial_30s",
                "export_mcap_30s",
                "study_100_trials_1_thread",
                "study_100_trials_2_threads",
            ]
        );
    }
}
