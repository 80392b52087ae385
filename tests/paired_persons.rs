//! The modes of a (scene, subject, target, repetition) meet the same simulated person: one seed
//! for all of them in the plan, the same stylus samples in every mode until the first tick where
//! assistance acts, and the same per-tick perception and motor noise after it, however
//! differently the arms then move.

mod common;

use intent_teleop::operator::{
    InputSource, MasterSample, NoiseState, OperatorView, SyntheticOperator,
};
use intent_teleop::study::{LoadedStudy, Mode, Tick, TrialObserver, TrialRecord};
use intent_teleop::teleop::FrameMapping;

/// The synthetic operator, with what it gave and what its noise was after every sample.
struct Recorded {
    operator: SyntheticOperator,
    samples: Vec<MasterSample>,
    noise: Vec<NoiseState>,
}

impl InputSource for Recorded {
    fn next_sample(&mut self, view: &OperatorView<'_>) -> Option<MasterSample> {
        let s = self.operator.next_sample(view)?;
        self.samples.push(s);
        self.noise.push(self.operator.noise_state());
        Some(s)
    }
    fn sample_period_s(&self) -> f64 {
        self.operator.sample_period_s()
    }
}

#[derive(Default)]
struct Assisted {
    ticks: Vec<bool>,
    tool: Vec<[f64; 3]>,
}

impl TrialObserver for Assisted {
    fn observe_tick(&mut self, tick: &Tick) -> std::io::Result<()> {
        self.ticks.push(tick.assist_target.is_some());
        let p = tick.tool.translation;
        self.tool.push([p.x, p.y, p.z]);
        Ok(())
    }
    fn observe_trial(&mut self, _: &TrialRecord) -> std::io::Result<()> {
        Ok(())
    }
}

struct Run {
    mode: Mode,
    input: Recorded,
    seen: Assisted,
}

#[test]
fn every_mode_meets_the_same_person() {
    let study = LoadedStudy::load(&common::path("tests/fixtures/studies/paired.toml")).unwrap();
    let plan = study.plan().unwrap();
    assert_eq!(plan.len(), 4);
    assert!(
        plan.iter().all(|t| t.seed == plan[0].seed),
        "the modes of one person have one seed"
    );
    let teleop = &study.study.teleop;
    let mapping =
        FrameMapping::new(teleop.frame).with_scale(teleop.translation_scale, teleop.rotation_scale);
    let runs: Vec<Run> = plan
        .iter()
        .map(|spec| {
            let operator = SyntheticOperator::new(
                &study.subjects[spec.subject],
                &mapping,
                &teleop.omni,
                spec.seed,
            )
            .unwrap();
            let mut input = Recorded {
                operator,
                samples: Vec::new(),
                noise: Vec::new(),
            };
            let mut seen = Assisted::default();
            study
                .run_input(spec, &study.labels(spec), &mut input, &mut seen)
                .unwrap();
            Run {
                mode: spec.mode,
                input,
                seen,
            }
        })
        .collect();
    let base = &runs[0];
    assert_eq!(base.mode, Mode::Unassisted);
    assert!(base.seen.ticks.iter().all(|a| !a));
    for run in &runs[1..] {
        let first = run
            .seen
            .ticks
            .iter()
            .position(|a| *a)
            .unwrap_or_else(|| panic!("{}: assistance never acted", run.mode));
        // Up to the tick where assistance first acts, the arm and so the person's samples are
        // the same; it acts on that tick's command, so the next sample may differ.
        for k in 0..=first {
            assert_eq!(
                run.input.samples[k], base.input.samples[k],
                "{}: sample {k} differs before assistance acted (tick {first})",
                run.mode
            );
        }
        // The arms went different ways ...
        let n = run.seen.tool.len().min(base.seen.tool.len());
        let apart = (0..n)
            .map(|k| {
                let (a, b) = (run.seen.tool[k], base.seen.tool[k]);
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
            })
            .fold(0.0, f64::max);
        assert!(
            apart > 1e-3,
            "{}: the tool paths never parted ({apart} m)",
            run.mode
        );
        // ... and the person's perception and motor noise stayed the same, tick by tick.
        let n = run.input.noise.len().min(base.input.noise.len());
        assert!(n > first + 100, "{}: too short a comparison", run.mode);
        for k in 0..n {
            assert_eq!(
                run.input.noise[k], base.input.noise[k],
                "{}: noise differs at tick {k}",
                run.mode
            );
        }
        // The samples themselves did part once the arms had.
        assert!(
            (0..n).any(|k| run.input.samples[k] != base.input.samples[k]),
            "{}: assistance changed none of the person's samples",
            run.mode
        );
    }
}
