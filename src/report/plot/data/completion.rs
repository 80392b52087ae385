//! Figure 2, completion time: each trial's, and their means per subject and mode.

use crate::report::stats::MeanInterval;
use crate::report::Results;

use super::subject_order;
use crate::study::Mode;

/// One trial's completion time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompletionPoint {
    /// The trial.
    pub trial_id: u64,
    /// Time to success, or the timeout, s.
    pub time_s: f64,
    /// Whether the task criterion was met.
    pub success: bool,
}

/// Completion times of one subject in one mode.
#[derive(Debug, Clone, PartialEq)]
pub struct CompletionGroup {
    /// Subject id.
    pub subject: String,
    /// Subject's skill.
    pub skill: String,
    /// The mode.
    pub mode: Mode,
    /// Mean and 95% interval over every trial, a timed-out trial counting at the timeout (so
    /// the mean is a lower bound when any timed out). This is what the figure draws.
    pub all: MeanInterval,
    /// Mean and 95% interval over the successful trials alone.
    pub successful: MeanInterval,
    /// Every trial, in `trials.csv` order.
    pub trials: Vec<CompletionPoint>,
}

/// Completion time per subject (manifest order) and mode (`Mode::ALL` order); groups without
/// trials are left out.
pub fn completion_summary(results: &Results) -> Vec<CompletionGroup> {
    let mut out = Vec::new();
    for (subject, skill) in subject_order(results) {
        for mode in Mode::ALL {
            let trials: Vec<CompletionPoint> = results
                .trials
                .iter()
                .filter(|t| t.subject == subject && t.mode == mode)
                .map(|t| CompletionPoint {
                    trial_id: t.trial_id,
                    time_s: t.completion_time_s,
                    success: t.success,
                })
                .collect();
            if trials.is_empty() {
                continue;
            }
            let all: Vec<f64> = trials.iter().map(|p| p.time_s).collect();
            let ok: Vec<f64> = trials
                .iter()
                .filter(|p| p.success)
                .map(|p| p.time_s)
                .collect();
            out.push(CompletionGroup {
                subject: subject.clone(),
                skill: skill.clone(),
                mode,
                all: MeanInterval::of(&all),
                successful: MeanInterval::of(&ok),
                trials,
            });
        }
    }
    out
}
