//! Whole trials: one 30-simulated-second trial, and its export to MCAP.

use std::hint::black_box;
use std::io::Sink;

use intent_teleop::intent::ModelBank;
use intent_teleop::operator::SubjectProfile;
use intent_teleop::study::{
    LoadedScene, LoadedStudy, Mode, StudyBuilder, TargetSelection, TaskCriterion,
};

use super::*;

/// A 30-simulated-second closed-loop trial on the default scene: the default skilled subject
/// reaching for `C1/top` unassisted (the criterion made unreachable so every trial lasts the full
/// 30 s), every recogniser every tick, physics at 1 kHz. Target: 0.5 s (60 times real time).
pub struct Trial30s {
    study: LoadedStudy,
    seed: u64,
}

/// The shipped default model.
pub const DEFAULT_MODEL_JSON: &str = include_str!("../../../../results/models/default.json");

/// A study of the bundled default scene, the default subject and the shipped model: every
/// target, every mode, one repetition (what the trial workloads run trials of).
pub fn default_study(seed: u64) -> LoadedStudy {
    bench_study(seed, 1, TaskCriterion::default())
}

/// [`default_study`] with `repetitions` of each trial, done when `task` says.
pub fn bench_study(seed: u64, repetitions: u32, task: TaskCriterion) -> LoadedStudy {
    let scene = LoadedScene::from_strs(DEFAULT_SCENE_TOML, WMRA7_URDF)
        .expect("the shipped default scene and arm load");
    let bank = ModelBank::from_json_str_for_scene(DEFAULT_MODEL_JSON, &scene.scene)
        .expect("the shipped model fits the shipped scene");
    let study = StudyBuilder::new("bench", seed)
        .scene("default")
        .subject("default")
        .targets(TargetSelection::All)
        .mode(Mode::Unassisted)
        .mode(Mode::MaxProjection)
        .mode(Mode::Hmm)
        .mode(Mode::Oracle)
        .repetitions(repetitions)
        .task(task)
        .build()
        .expect("the benchmark study is valid");
    LoadedStudy::new(
        study,
        std::path::Path::new("bench"),
        vec![scene],
        vec![SubjectProfile::default()],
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

    pub(super) fn targets(&self) -> Vec<String> {
        self.study
            .target_labels()
            .into_iter()
            .next()
            .unwrap_or_default()
    }

    fn run(&mut self) -> f64 {
        self.seed = self.seed.wrapping_add(1);
        self.whole_30s(self.seed, &mut discarding())
    }

    /// The trial both workloads time: `C1/top` unassisted, with a tolerance no trial meets, so
    /// always the whole 30 s.
    fn whole_30s(&self, seed: u64, sink: &mut dyn intent_teleop::study::TrialObserver) -> f64 {
        self.trial(
            seed,
            "C1/top",
            intent_teleop::study::Mode::Unassisted,
            30.0,
            1e-9,
            sink,
        )
    }

    /// One trial of the default subject into `sink`: `timeout_s` long, or until within
    /// `tolerance` (mm and degrees) of `target` for 0.5 s. Returns the simulated seconds it
    /// covered.
    pub(super) fn trial(
        &self,
        seed: u64,
        target: &str,
        mode: intent_teleop::study::Mode,
        timeout_s: f64,
        tolerance: f64,
        sink: &mut dyn intent_teleop::study::TrialObserver,
    ) -> f64 {
        // The workload is built from the bundled scene, subject and model: a failure here is a
        // bug, and timing an empty run instead would report it as fast.
        let mut setup = self
            .study
            .setup(0)
            .expect("the benchmark study has its scene");
        setup.task = intent_teleop::study::TaskCriterion {
            position_tolerance_mm: tolerance,
            orientation_tolerance_deg: tolerance,
            hold_s: 0.5f64.min(timeout_s / 2.0),
            timeout_s,
        };
        let spec = intent_teleop::study::TrialSpec {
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

/// A sink that writes a trial's rows nowhere.
pub(super) fn discarding() -> intent_teleop::study::CsvObserver<Sink, Sink, Sink> {
    intent_teleop::study::CsvObserver::new(std::io::sink(), std::io::sink(), None::<Sink>)
}

impl Workload for Trial30s {
    fn target(&self) -> Target {
        // 100 times real time; unassisted with a tolerance no trial meets: always the whole
        // 30 s.
        Target::new("trial_30s", 0.3e9).simulating(30.0)
    }
    fn run_once(&mut self) {
        black_box(self.run());
    }
}

/// Exporting one 30-simulated-second trial to MCAP as `intent-teleop export` does: the trial run
/// again with every tick recorded (as [`Trial30s`]: `C1/top` unassisted, the whole 30 s), then
/// written with every topic into memory. Target: 2 s.
pub struct ExportMcap30s {
    trials: Trial30s,
    arm: intent_teleop::viz::ArmGeometry,
    seed: u64,
}

impl ExportMcap30s {
    /// The workload.
    pub fn new(seed: u64) -> Self {
        let trials = Trial30s::new(seed);
        let scene = &trials.study.scenes[0];
        let arm = intent_teleop::viz::ArmGeometry::from_urdf_str(&scene.urdf_text, &scene.chain)
            .expect("the shipped arm's URDF has its geometry");
        Self { trials, arm, seed }
    }

    /// One export; returns the file's size in bytes.
    pub fn export(&mut self) -> usize {
        self.seed = self.seed.wrapping_add(1);
        let mut recorder = intent_teleop::viz::FrameRecorder::default();
        self.trials.whole_30s(self.seed, &mut recorder);
        let scene = &self.trials.study.scenes[0];
        let truth = scene
            .targets
            .iter()
            .position(|t| t.label == "C1/top")
            .unwrap_or(0);
        let trial = intent_teleop::viz::TrialScene {
            scene: &scene.scene,
            targets: &scene.targets,
            truth,
            chain: &scene.chain,
            arm: &self.arm,
            labels: [("trial_id".to_string(), "0".to_string())].into(),
        };
        intent_teleop::viz::write_mcap(&trial, &recorder.ticks, std::io::Cursor::new(Vec::new()))
            .expect("a recorded trial writes")
            .into_inner()
            .len()
    }
}

impl Workload for ExportMcap30s {
    fn target(&self) -> Target {
        Target::new("export_mcap_30s", 2e9).simulating(30.0)
    }
    fn run_once(&mut self) {
        black_box(self.export());
    }
}
