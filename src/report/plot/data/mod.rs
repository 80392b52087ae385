//! The numbers each figure draws, computed apart from the drawing so that tests can check them.
//!
//! Figures that need ticks (the recognition timeline, the accuracy curve, the tool paths) are
//! fed by accumulators that each see one trial's ticks at a time, so `plot_all` reads
//! `ticks.csv` once for all of them; the public functions here run a pass of their own.
//!
//! # Files
//! - `mod.rs`: the orders of subjects, skills, modes and recognisers, [`object_of`] and
//!   [`unknown_trial`];
//! - `timeline.rs`: figure 1, the recognised target over time;
//! - `completion.rs`: figure 2, completion time;
//! - `fluctuations.rs`: figure 3, recognition fluctuations;
//! - `accuracy.rs`: figure 4, accuracy against normalised time;
//! - `tool_path.rs`: figure 5, the tool paths.

mod accuracy;
mod completion;
mod fluctuations;
mod timeline;
mod tool_path;

use crate::report::Results;

use super::PlotError;
use crate::intent::RecognizerKind;
use crate::operator::subject::Skill;
use crate::study::Mode;

pub(crate) use accuracy::AccuracyAccumulator;
pub use accuracy::{
    accuracy_curve, time_bin, trial_accuracy_bins, AccuracyCurve, Bins, RecognizerAccuracy,
    TrialAccuracyBins,
};
pub use completion::{completion_summary, CompletionGroup, CompletionPoint};
pub use fluctuations::{fluctuation_summary, FluctuationGroup, RecognizerFluctuations};
pub(crate) use timeline::TimelineAccumulator;
pub use timeline::{default_timeline_trials, timeline_of, timelines, AnswerRun, Timeline};
pub(crate) use tool_path::PathAccumulator;
pub use tool_path::{thin_path, tool_paths, PathSelection, PathSet, ToolPath, PATH_STEP_M};

/// The object part of a target label (`C2` of `C2/top`).
pub fn object_of(label: &str) -> &str {
    label.split('/').next().unwrap_or(label)
}

/// The subjects in the manifest's order, then any others in `trials.csv` order.
pub fn subject_order(results: &Results) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = results
        .manifest
        .subjects
        .iter()
        .filter(|s| results.trials.iter().any(|t| t.subject == s.id))
        .map(|s| (s.id.clone(), s.skill.name().to_string()))
        .collect();
    for t in &results.trials {
        if !out.iter().any(|(id, _)| *id == t.subject) {
            out.push((t.subject.clone(), t.skill.name().to_string()));
        }
    }
    out
}

/// The skill levels present: `skilled`, then `unskilled`, then `recorded`.
pub fn skill_order(results: &Results) -> Vec<String> {
    Skill::LABELS
        .into_iter()
        .filter(|s| results.trials.iter().any(|t| t.skill == *s))
        .map(|s| s.name().to_string())
        .collect()
}

/// The modes present, in `Mode::ALL` order.
pub fn mode_order(results: &Results) -> Vec<Mode> {
    Mode::ALL
        .into_iter()
        .filter(|m| results.trials.iter().any(|t| t.mode == *m))
        .collect()
}

/// The recognisers whose answers the results hold, in [`RecognizerKind::ALL`] order: goal
/// inference only when every trial has its columns (results written before it ran have not).
pub fn recognizer_order(results: &Results) -> Vec<RecognizerKind> {
    RecognizerKind::ALL
        .into_iter()
        .filter(|k| results.trials.iter().all(|t| t.recognizer(*k).is_some()))
        .collect()
}

/// The error for a `--trial` id that `trials.csv` lacks.
pub fn unknown_trial(results: &Results, id: u64) -> PlotError {
    PlotError::UnknownTrial {
        id,
        trials: results.dir.join("trials.csv"),
        first: results.trials.first().map_or(0, |t| t.trial_id),
        last: results.trials.last().map_or(0, |t| t.trial_id),
    }
}
