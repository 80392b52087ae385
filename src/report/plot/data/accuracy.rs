//! Figure 4, accuracy against normalised time: each trial's accuracy per time bin, and the
//! curves over the trials.

use std::collections::{HashMap, HashSet};

use crate::report::stats::MeanInterval;
use crate::report::{Results, TickRecord, TrialRecord};

use super::{object_of, recognizer_order};
use crate::intent::RecognizerKind;
use crate::report::plot::PlotError;

/// One trial's accuracy per normalised-time bin: the fraction of the bin's answered ticks whose
/// answer is the true target or on the true object, as in `trials.csv`; `None` for a bin in
/// which the recogniser never answered.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialAccuracyBins {
    /// Per recogniser (in the order asked for): the true target's bins, then the true object's.
    pub recognizers: Vec<(RecognizerKind, Bins, Bins)>,
}

/// One value per bin of normalised time; `None` where the bin has none.
pub type Bins = Vec<Option<f64>>;

/// The bin of a tick at `t_s` in a trial lasting `duration_s`: `floor(bins t / duration)`,
/// the end of the trial falling in the last bin.
pub fn time_bin(t_s: f64, duration_s: f64, bins: usize) -> usize {
    if duration_s.is_nan() || duration_s <= 0.0 || !t_s.is_finite() || bins == 0 {
        return 0;
    }
    let b = (t_s / duration_s * bins as f64).floor();
    if b < 0.0 {
        0
    } else {
        (b as usize).min(bins - 1)
    }
}

/// `trial`'s accuracy in `bins` bins of normalised time `t / completion_time_s`, for each of
/// `kinds`.
pub fn trial_accuracy_bins(
    trial: &TrialRecord,
    ticks: &[TickRecord],
    bins: usize,
    kinds: &[RecognizerKind],
) -> TrialAccuracyBins {
    let duration = if trial.completion_time_s > 0.0 {
        trial.completion_time_s
    } else {
        ticks.last().map_or(0.0, |t| t.t_s)
    };
    let truth_object = object_of(&trial.target);
    let recognizers = kinds
        .iter()
        .map(|&kind| {
            // Per bin: answered ticks, right on the target, right on the object (a tick
            // without an answer is left out).
            let mut n = vec![[0u64; 3]; bins];
            for tick in ticks {
                let answer = tick.answer(kind).target.as_str();
                if answer.is_empty() {
                    continue;
                }
                let b = &mut n[time_bin(tick.t_s, duration, bins)];
                b[0] += 1;
                b[1] += u64::from(answer == trial.target);
                b[2] += u64::from(object_of(answer) == truth_object);
            }
            let column = |k: usize| -> Vec<Option<f64>> {
                n.iter()
                    .map(|c| (c[0] > 0).then(|| c[k] as f64 / c[0] as f64))
                    .collect()
            };
            (kind, column(1), column(2))
        })
        .collect();
    TrialAccuracyBins { recognizers }
}

/// Accuracy against normalised trial time: per bin, the mean over trials of each trial's
/// accuracy in that bin, with its 95% interval (trials without ticks in a bin leave it out).
#[derive(Debug, Clone, PartialEq)]
pub struct AccuracyCurve {
    /// Number of bins of `t / trial duration` over [0, 1].
    pub bins: usize,
    /// Trials averaged.
    pub trials: usize,
    /// Each recogniser's curves, in [`recognizer_order`].
    pub recognizers: Vec<RecognizerAccuracy>,
}

/// One recogniser's accuracy per bin.
#[derive(Debug, Clone, PartialEq)]
pub struct RecognizerAccuracy {
    /// The recogniser.
    pub kind: RecognizerKind,
    /// True target, per bin.
    pub target: Vec<MeanInterval>,
    /// True object, per bin.
    pub object: Vec<MeanInterval>,
}

impl AccuracyCurve {
    /// One recogniser's curves, if the curve has them.
    pub fn of(&self, kind: RecognizerKind) -> Option<&RecognizerAccuracy> {
        self.recognizers.iter().find(|r| r.kind == kind)
    }

    /// The centre of bin `b` in normalised time.
    pub fn bin_centre(&self, b: usize) -> f64 {
        (b as f64 + 0.5) / self.bins as f64
    }
}

/// The accuracy curve of every trial (one pass over `ticks.csv`).
pub fn accuracy_curve(results: &Results, bins: usize) -> Result<AccuracyCurve, PlotError> {
    let mut acc = AccuracyAccumulator::new(bins, recognizer_order(results))?;
    results.for_each_trial_ticks(|_| true, |t, ticks| acc.visit(results, t, ticks))?;
    acc.finish()
}

/// Collects per-trial bins during a pass over the ticks, checking that every answer is one
/// of the manifest's targets.
#[derive(Debug)]
pub(crate) struct AccuracyAccumulator {
    bins: usize,
    kinds: Vec<RecognizerKind>,
    trials: Vec<TrialAccuracyBins>,
    known: HashMap<String, HashSet<String>>,
}

impl AccuracyAccumulator {
    pub(crate) fn new(bins: usize, kinds: Vec<RecognizerKind>) -> Result<Self, PlotError> {
        if bins == 0 {
            return Err(PlotError::NoTimeBins);
        }
        Ok(Self {
            bins,
            kinds,
            trials: Vec::new(),
            known: HashMap::new(),
        })
    }
    pub(crate) fn visit(
        &mut self,
        results: &Results,
        t: &TrialRecord,
        ticks: &[TickRecord],
    ) -> Result<(), PlotError> {
        if !self.known.contains_key(&t.scene) {
            let labels = results.scene_targets(&t.scene)?.iter().cloned().collect();
            self.known.insert(t.scene.clone(), labels);
        }
        if let Some(known) = self.known.get(&t.scene) {
            for tick in ticks {
                for label in self.kinds.iter().map(|k| tick.answer(*k).target.as_str()) {
                    if !label.is_empty() && !known.contains(label) {
                        return Err(PlotError::UnknownAnswer {
                            ticks: results.ticks_path(),
                            trial: t.trial_id,
                            tick: tick.tick,
                            scene: t.scene.clone(),
                            label: label.to_string(),
                        });
                    }
                }
            }
        }
        if !ticks.is_empty() {
            self.trials
                .push(trial_accuracy_bins(t, ticks, self.bins, &self.kinds));
        }
        Ok(())
    }
    pub(crate) fn finish(self) -> Result<AccuracyCurve, PlotError> {
        if self.trials.is_empty() {
            return Err(PlotError::NoAccuracyData);
        }
        let per_bin = |pick: &dyn Fn(&TrialAccuracyBins) -> Option<&Vec<Option<f64>>>| {
            (0..self.bins)
                .map(|b| {
                    let v: Vec<f64> = self
                        .trials
                        .iter()
                        .filter_map(|t| pick(t).and_then(|c| c.get(b).copied().flatten()))
                        .collect();
                    MeanInterval::of(&v)
                })
                .collect::<Vec<MeanInterval>>()
        };
        let recognizers = self
            .kinds
            .iter()
            .enumerate()
            .map(|(i, &kind)| RecognizerAccuracy {
                kind,
                target: per_bin(&|t| t.recognizers.get(i).map(|r| &r.1)),
                object: per_bin(&|t| t.recognizers.get(i).map(|r| &r.2)),
            })
            .collect();
        Ok(AccuracyCurve {
            bins: self.bins,
            trials: self.trials.len(),
            recognizers,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_bins_put_the_end_in_the_last_bin() {
        assert_eq!(time_bin(0.01, 1.0, 20), 0);
        assert_eq!(time_bin(0.05, 1.0, 20), 1);
        assert_eq!(time_bin(0.5, 1.0, 20), 10);
        assert_eq!(time_bin(1.0, 1.0, 20), 19);
        assert_eq!(time_bin(1.2, 1.0, 20), 19);
        assert_eq!(time_bin(0.3, 0.0, 20), 0);
    }
}
