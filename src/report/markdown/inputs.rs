//! What the report is drawn from, and the orderings and columns of trials it reads.

use crate::report::ReportError;
use crate::report::{Results, TrialRecord};
use crate::study::Mode;

use super::{PhaseCollector, PhaseCounts};

/// The modes present, in the results' standard order.
pub fn modes_present(trials: &[TrialRecord]) -> Vec<Mode> {
    Mode::ALL
        .iter()
        .copied()
        .filter(|m| trials.iter().any(|t| t.mode == *m))
        .collect()
}

/// The distinct items, in the order they first come.
pub(super) fn ordered_unique<'a>(items: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut out: Vec<&str> = Vec::new();
    for i in items {
        if !out.contains(&i) {
            out.push(i);
        }
    }
    out
}

/// `f` of every trial, in order.
pub(super) fn column(trials: &[&TrialRecord], f: impl Fn(&TrialRecord) -> f64) -> Vec<f64> {
    trials.iter().map(|t| f(t)).collect()
}

/// A figure to embed: its path relative to the report, and a caption.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Path relative to `report.md`'s folder.
    pub path: String,
    /// Caption.
    pub caption: String,
}

/// Everything the report is drawn from.
pub struct ReportInputs<'a> {
    /// The results.
    pub results: &'a Results,
    /// Per-trial phase counts, in `results.trials` order.
    pub phases: Vec<PhaseCounts>,
    /// Figures to embed.
    pub figures: Vec<Figure>,
    /// Figures that could not be drawn, with the reason.
    pub skipped: Vec<(String, String)>,
    /// Trials in which the simulated person changes their mind, kept out of `results` when it
    /// has others ([`Results::split_changes_of_mind`]): they have a section of their own.
    pub changes_of_mind: Vec<TrialRecord>,
}

impl<'a> ReportInputs<'a> {
    /// Reads the ticks once to split every trial's recognition into phases.
    pub fn new(results: &'a Results, figures: Vec<Figure>) -> Result<Self, ReportError> {
        let mut phases = PhaseCollector::new(results);
        results.for_each_trial_ticks(
            |_| true,
            |trial, ticks| {
                phases.visit(trial, ticks);
                Ok::<(), ReportError>(())
            },
        )?;
        Ok(Self::with_phases(results, phases.finish(), figures))
    }

    /// From phase counts already gathered (by a [`PhaseCollector`] in another pass).
    pub fn with_phases(
        results: &'a Results,
        phases: Vec<PhaseCounts>,
        figures: Vec<Figure>,
    ) -> Self {
        Self {
            results,
            phases,
            figures,
            skipped: Vec::new(),
            changes_of_mind: Vec::new(),
        }
    }
}
