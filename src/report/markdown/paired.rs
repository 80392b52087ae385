//! Paired comparisons: trials of two modes matched on their design, and the mean difference
//! with its interval and signed-rank test.

use std::collections::BTreeMap;

use crate::report::stats::{mean, wilcoxon_signed_rank, MeanInterval, Wilcoxon};
use crate::report::TrialRecord;
use crate::study::Mode;

/// A paired comparison of one metric between two conditions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Paired {
    /// Mean of `a - b` with its 95% interval.
    pub difference: MeanInterval,
    /// Mean of `a`.
    pub mean_a: f64,
    /// Mean of `b`.
    pub mean_b: f64,
    /// The signed-rank test of the differences.
    pub wilcoxon: Wilcoxon,
}

impl Paired {
    /// Compares paired values.
    pub fn of(a: &[f64], b: &[f64]) -> Self {
        let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
        Self {
            difference: MeanInterval::of(&d),
            mean_a: mean(a),
            mean_b: mean(b),
            wilcoxon: wilcoxon_signed_rank(&d),
        }
    }
}

/// Trials of two modes matched on the simulated person (scene, subject, target, first target,
/// repetition: [`TrialRecord::same_person`]), in the order of the first mode's trials.
pub fn pairs<'r>(
    trials: &'r [TrialRecord],
    a: Mode,
    b: Mode,
) -> Vec<(&'r TrialRecord, &'r TrialRecord)> {
    type Key<'k> = (&'k str, &'k str, &'k str, &'k str, u32);
    let key = |t: &'r TrialRecord| -> Key<'r> {
        (
            t.scene.as_str(),
            t.subject.as_str(),
            t.target.as_str(),
            t.first_target.as_str(),
            t.repetition,
        )
    };
    let of_b: BTreeMap<Key<'r>, &'r TrialRecord> = trials
        .iter()
        .filter(|t| t.mode == b)
        .map(|t| (key(t), t))
        .collect();
    trials
        .iter()
        .filter(|t| t.mode == a)
        .filter_map(|t| of_b.get(&key(t)).map(|u| (t, *u)))
        .collect()
}
