//! A simulated person who changes their mind: they head for the first target until the change,
//! then for the trial's target, which the trial must reach; the oracle assists towards what they
//! head for on each tick, the recognisers are judged against it, and the record says when the
//! change came and how soon each recogniser followed.

mod common;

use intent_teleop::intent::RecognizerKind;
use intent_teleop::kinematics::position_error_m;
use intent_teleop::operator::{InputSource, MasterSample, OperatorView, SyntheticOperator};
use intent_teleop::study::{LoadedStudy, Mode, Tick, TrialObserver, TrialRecord};
use intent_teleop::teleop::FrameMapping;

/// The synthetic operator, with the targets it was shown.
struct Watched {
    operator: SyntheticOperator,
    shown: Vec<(f64, u32, [f64; 3])>,
}

impl InputSource for Watched {
    fn next_sample(&mut self, view: &OperatorView<'_>) -> Option<MasterSample> {
        let p = view.target.map(|t| t.translation).unwrap_or_default();
        self.shown
            .push((view.t_s, view.changes_of_mind, [p.x, p.y, p.z]));
        self.operator.next_sample(view)
    }
    fn sample_period_s(&self) -> f64 {
        self.operator.sample_period_s()
    }
}

/// Per tick: when it began, what the person headed for, where assistance pointed, and the
/// tool's distance to the first target.
#[derive(Default)]
struct Seen {
    ticks: Vec<(f64, usize, Option<usize>, f64)>,
    first: Option<usize>,
    targets: Vec<intent_teleop::kinematics::Pose>,
}

impl TrialObserver for Seen {
    fn observe_tick(&mut self, tick: &Tick) -> std::io::Result<()> {
        if self.targets.is_empty() {
            self.targets = tick.targets.iter().map(|t| t.pose_arm).collect();
        }
        let first = self
            .first
            .map_or(f64::NAN, |i| position_error_m(tick.tool, &self.targets[i]));
        self.ticks
            .push((tick.start_s, tick.truth, tick.assist_target, first));
        Ok(())
    }
    fn observe_trial(&mut self, _: &TrialRecord) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn the_person_heads_for_the_first_target_then_reaches_the_trials_own() {
    let study = LoadedStudy::load(&common::path("tests/fixtures/studies/change.toml")).unwrap();
    let plan = study.plan().unwrap();
    // Two targets in two modes, then the two targets again with a change of mind, oracle only.
    assert_eq!(plan.len(), 6);
    assert!(plan[..4].iter().all(|t| t.first_target.is_none()));
    let change = &plan[4];
    assert_eq!(
        (change.target.as_str(), change.first_target.as_deref()),
        ("C1/top", Some("P2/top"))
    );
    assert_eq!(change.mode, Mode::Oracle);
    let targets = &study.scenes[0].targets;
    let index = |label: &str| targets.iter().position(|t| t.label == label).unwrap();
    let (truth, first) = (index("C1/top"), index("P2/top"));

    let teleop = &study.study.teleop;
    let mapping =
        FrameMapping::new(teleop.frame).with_scale(teleop.translation_scale, teleop.rotation_scale);
    let operator =
        SyntheticOperator::new(&study.subjects[0], &mapping, &teleop.omni, change.seed).unwrap();
    let mut input = Watched {
        operator,
        shown: Vec::new(),
    };
    let mut seen = Seen {
        first: Some(first),
        ..Seen::default()
    };
    let labels = study.labels(change);
    assert_eq!(labels.change_of_mind.as_ref().map(|c| c.at_s), Some(2.0));
    let record = study
        .run_input(change, &labels, &mut input, &mut seen)
        .unwrap();

    // The operator is shown the first target until 2 s, then the trial's, once.
    let (p_first, p_truth) = (
        targets[first].pose_arm.translation,
        targets[truth].pose_arm.translation,
    );
    for &(t, changes, p) in &input.shown {
        let want = if t < 2.0 { p_first } else { p_truth };
        assert_eq!(changes, u32::from(t >= 2.0), "at {t} s");
        assert_eq!(p, [want.x, want.y, want.z], "the target shown at {t} s");
    }
    assert_eq!(input.operator.stats().changes_of_mind, 1);
    // What the person heads for, and where the oracle points, follow the change.
    for &(t, intent, assist, _) in &seen.ticks {
        let want = if t < 2.0 { first } else { truth };
        assert_eq!(intent, want, "the person's target at {t} s");
        if let Some(a) = assist {
            assert_eq!(a, want, "the oracle's target at {t} s");
        }
    }
    assert!(seen.ticks.iter().any(|s| s.0 < 2.0 && s.2.is_some()));
    // Before the change the tool went towards the first target: at 2 s it is at least 5 cm
    // nearer to it than it started.
    let start = seen.ticks[0].3;
    let at_change = seen.ticks.iter().find(|s| s.0 >= 2.0).unwrap().3;
    assert!(
        at_change < start - 0.05,
        "from {start} m to {at_change} m of the first target"
    );
    // The trial ends at its own target.
    assert!(
        record.success,
        "the trial timed out at {} s",
        record.completion_time_s
    );
    assert!(record.final_position_error_m <= 0.010);
    assert_eq!(record.first_target, "P2/top");
    assert_eq!(record.change_at_s, 2.0);
    // Every recogniser named C1 some time after the change.
    for (name, s) in [
        ("hmm", record.stats(RecognizerKind::Hmm).switch_time_s),
        (
            "max-projection",
            record.stats(RecognizerKind::MaxProjection).switch_time_s,
        ),
        ("goal", record.stats(RecognizerKind::Goal).switch_time_s),
    ] {
        assert!(
            s >= 0.0 && s < record.completion_time_s - 2.0,
            "{name}: switch time {s}"
        );
    }
}

#[test]
fn a_change_of_mind_that_cannot_be_run_is_refused() {
    // A first target in a study without [change_of_mind]: no time to change at.
    let study = LoadedStudy::load(&common::path("tests/fixtures/studies/paired.toml")).unwrap();
    let mut spec = study.plan().unwrap()[0].clone();
    spec.first_target = Some("P2/top".into());
    let mut seen = Seen::default();
    let e = study
        .run_trial(&spec, &mut seen)
        .expect_err("no change time")
        .to_string();
    assert!(
        e.contains("P2/top") && e.contains("[change_of_mind]"),
        "{e}"
    );
    // `trial --first-target` on the trial's own object, or not in the scene.
    for (first, says) in [
        ("C1/side0", "is on the object of --target C1/top"),
        ("C9/top", "--first-target C9/top: the scene"),
    ] {
        let (code, stdout, stderr) = common::run_cli(&[
            "trial",
            "--subject",
            "subjects/s1-skilled.toml",
            "--target",
            "C1/top",
            "--first-target",
            first,
            "--out",
            "/tmp/intent-teleop-never-written",
        ]);
        assert_ne!(code, 0, "{stdout}");
        assert!(stderr.contains(says), "{stderr}");
    }
}
