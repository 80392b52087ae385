//! Each trial's recognition split into the coarse approach and fine positioning, from its
//! ticks.

use std::collections::BTreeMap;

use crate::intent::RecognizerKind;
use crate::report::{Results, TickRecord, TrialRecord};

/// Distance to the true target below which a tick counts as fine positioning and orienting, m.
/// The excerpt separates a coarse approach from fine positioning without a number; 5 cm is
/// about one object's width in the default scene.
pub const FINE_PHASE_M: f64 = 0.05;

/// Each trial's recognition split into the coarse approach and fine positioning (from ticks).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PhaseCounts {
    /// Time spent farther than [`FINE_PHASE_M`] from the target, s.
    pub coarse_s: f64,
    /// Time spent within it, s.
    pub fine_s: f64,
    /// Every recogniser's changes of answer in the coarse phase, in [`RecognizerKind::ALL`]
    /// order.
    pub coarse: [u64; RecognizerKind::ALL.len()],
    /// ... and in the fine phase.
    pub fine: [u64; RecognizerKind::ALL.len()],
    /// Every recogniser's answered ticks in the coarse phase, then how many of them were on the
    /// true target, in [`RecognizerKind::ALL`] order.
    pub coarse_answers: [(u64, u64); RecognizerKind::ALL.len()],
    /// ... and in the fine phase.
    pub fine_answers: [(u64, u64); RecognizerKind::ALL.len()],
}

impl PhaseCounts {
    /// One recogniser's changes of answer in the coarse phase.
    pub fn coarse_changes(&self, kind: RecognizerKind) -> u64 {
        self.coarse[kind.index()]
    }

    /// One recogniser's changes of answer in the fine phase.
    pub fn fine_changes(&self, kind: RecognizerKind) -> u64 {
        self.fine[kind.index()]
    }

    /// One recogniser's accuracy over its answered ticks of the coarse phase (None: it
    /// answered none there).
    pub fn coarse_accuracy(&self, kind: RecognizerKind) -> Option<f64> {
        let (n, right) = self.coarse_answers[kind.index()];
        (n > 0).then(|| right as f64 / n as f64)
    }

    /// ... and of the fine phase.
    pub fn fine_accuracy(&self, kind: RecognizerKind) -> Option<f64> {
        let (n, right) = self.fine_answers[kind.index()];
        (n > 0).then(|| right as f64 / n as f64)
    }
}

/// Counts one recogniser's changes of answer tick by tick: a change is a new answer that
/// differs from the last non-empty one (SPEC.md section 11: an empty answer neither counts nor
/// breaks a run). Returns whether this tick's answer is a change.
fn is_change<'a>(last: &mut Option<&'a str>, answer: &'a str) -> bool {
    if answer.is_empty() {
        return false;
    }
    let changed = last.is_some_and(|l| l != answer);
    *last = Some(answer);
    changed
}

/// Splits a trial's ticks into phases and counts each recogniser's changes, answered ticks and
/// ticks on the true target `truth` in each.
pub fn phase_counts(ticks: &[TickRecord], truth: &str) -> PhaseCounts {
    let mut c = PhaseCounts::default();
    let mut last: [Option<&str>; RecognizerKind::ALL.len()] = [None; RecognizerKind::ALL.len()];
    let mut t_prev = 0.0;
    for t in ticks {
        let fine = t.position_error_m < FINE_PHASE_M;
        let dt = (t.t_s - t_prev).max(0.0);
        t_prev = t.t_s;
        let (time, counts, answers) = if fine {
            (&mut c.fine_s, &mut c.fine, &mut c.fine_answers)
        } else {
            (&mut c.coarse_s, &mut c.coarse, &mut c.coarse_answers)
        };
        *time += dt;
        for kind in RecognizerKind::ALL {
            let i = kind.index();
            let a = t.answer(kind).target.as_str();
            counts[i] += is_change(&mut last[i], a) as u64;
            if !a.is_empty() {
                answers[i].0 += 1;
                answers[i].1 += u64::from(a == truth);
            }
        }
    }
    c
}

/// Gathers every trial's [`PhaseCounts`] from a pass over `ticks.csv` (its own, or one shared
/// with the figures).
pub struct PhaseCollector {
    index: BTreeMap<u64, usize>,
    phases: Vec<PhaseCounts>,
}

impl PhaseCollector {
    /// For the trials of `results`.
    pub fn new(results: &Results) -> Self {
        Self {
            index: results
                .trials
                .iter()
                .enumerate()
                .map(|(i, t)| (t.trial_id, i))
                .collect(),
            phases: vec![PhaseCounts::default(); results.trials.len()],
        }
    }

    /// Takes one trial's ticks.
    pub fn visit(&mut self, trial: &TrialRecord, ticks: &[TickRecord]) {
        if let Some(&i) = self.index.get(&trial.trial_id) {
            self.phases[i] = phase_counts(ticks, &trial.target);
        }
    }

    /// The phase counts, in `results.trials` order.
    pub fn finish(self) -> Vec<PhaseCounts> {
        self.phases
    }
}
