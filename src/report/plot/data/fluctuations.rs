//! Figure 3, recognition fluctuations: each recogniser's changes of answer per skill level and
//! mode.

use crate::report::stats::MeanInterval;
use crate::report::{Results, TrialRecord};

use super::{recognizer_order, skill_order};
use crate::intent::RecognizerKind;
use crate::study::Mode;

/// One recogniser's changes of answer over a group of trials.
#[derive(Debug, Clone, PartialEq)]
pub struct RecognizerFluctuations {
    /// The recogniser.
    pub kind: RecognizerKind,
    /// Changes of answer per trial: mean and 95% interval.
    pub mean: MeanInterval,
    /// Changes of answer of each trial, in `trials.csv` order.
    pub values: Vec<f64>,
}

/// Recognition fluctuations of every recogniser in one mode at one skill level.
#[derive(Debug, Clone, PartialEq)]
pub struct FluctuationGroup {
    /// Skill level.
    pub skill: String,
    /// The mode.
    pub mode: Mode,
    /// Each recogniser's, in [`recognizer_order`].
    pub recognizers: Vec<RecognizerFluctuations>,
}

impl FluctuationGroup {
    /// One recogniser's, if the group has it.
    pub fn of(&self, kind: RecognizerKind) -> Option<&RecognizerFluctuations> {
        self.recognizers.iter().find(|r| r.kind == kind)
    }

    /// The number of trials in the group.
    pub fn trials(&self) -> usize {
        self.recognizers.first().map_or(0, |r| r.values.len())
    }
}

/// Fluctuations (changes of the recognised target per trial) per skill level and mode.
pub fn fluctuation_summary(results: &Results) -> Vec<FluctuationGroup> {
    let kinds = recognizer_order(results);
    let mut out = Vec::new();
    for skill in skill_order(results) {
        for mode in Mode::ALL {
            let rows: Vec<&TrialRecord> = results
                .trials
                .iter()
                .filter(|t| t.skill.name() == skill && t.mode == mode)
                .collect();
            if rows.is_empty() {
                continue;
            }
            let recognizers = kinds
                .iter()
                .map(|&kind| {
                    let values: Vec<f64> = rows
                        .iter()
                        .filter_map(|t| t.recognizer(kind))
                        .map(|s| s.fluctuations as f64)
                        .collect();
                    RecognizerFluctuations {
                        kind,
                        mean: MeanInterval::of(&values),
                        values,
                    }
                })
                .collect();
            out.push(FluctuationGroup {
                skill: skill.clone(),
                mode,
                recognizers,
            });
        }
    }
    out
}
