//! The regression guard: a baseline file (TOML) names floors, ceilings and tolerances on a
//! study's results; [`check`] measures each and says which hold.
//!
//! ```toml
//! study = "guard"        # the manifest's study name must match
//! seed = 7               # and, if given, its seed
//! trials = 24            # and its number of trials
//!
//! [[check]]
//! metric = "hmm_accuracy"        # a trials.csv column, `success_rate` or `successful_time_s`
//! mode = "hmm"                   # optional: only this mode's trials (default: every trial)
//! skill = "skilled"              # optional: only this skill's trials
//! trials = "direct"              # optional: only trials without ("change-of-mind": with) a
//!                                # change of mind
//! at_least = 0.40                # or at_most, or near + tolerance, or below = "other metric"
//!
//! [[check]]                      # paired: per simulated person, this mode minus another
//! metric = "completion_time_s"
//! mode = "hmm"
//! paired_with = "unassisted"
//! statistic = "median"           # of the per-pair values (default: mean)
//! at_most = -1.0
//!
//! [[check]]                      # per trial: one metric over another of the same trial
//! metric = "hmm_fluctuations"
//! ratio_to = "max_projection_fluctuations"
//! statistic = "median"
//! at_most = 0.25
//! ```
//!
//! A floor at or below the lowest value the checked quantity can take, or a ceiling at or
//! above its highest, is refused: such a check could not fail.

mod baseline;
mod metrics;

pub use baseline::{Baseline, Bound, Check, Comparison, Statistic, TrialKind};
pub use metrics::{find_metric, metrics, Metric};

use super::results::Results;
use super::stats::{mean, median};
use super::ReportError;
use super::TrialRecord;
use crate::study::Mode;
use crate::toml_error::TomlError;

/// One check's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The check.
    pub check: Check,
    /// The measured mean (NaN: no trial has a value).
    pub measured: f64,
    /// For `below`: the other metric's mean.
    pub other: Option<f64>,
    /// Trials the check selects.
    pub trials: usize,
    /// Of those, the trials with a value of the metric (a trial that never reached a stable
    /// answer has no time to it).
    pub values: usize,
    /// Whether it holds.
    pub passed: bool,
}

impl Outcome {
    /// The requirement as text (`>= 0.400`, `median <= 0.25`).
    pub fn requirement(&self) -> String {
        let statistic = match self.check.statistic {
            Statistic::Mean => "",
            Statistic::Median => "median ",
        };
        let bound = match &self.check.bound {
            Bound::AtLeast(v) => format!(">= {v}"),
            Bound::AtMost(v) => format!("<= {v}"),
            Bound::Near { value, tolerance } => format!("{value} +- {tolerance}"),
            Bound::Below(o) => format!(
                "< {o} ({})",
                self.other.map_or("–".into(), |v| format!("{v:.4}"))
            ),
        };
        format!("{statistic}{bound}")
    }

    /// What the values are: `trials` or `pairs`.
    pub fn unit(&self) -> &'static str {
        match self.check.comparison {
            Comparison::PairedWith(_) => "pairs",
            _ => "trials",
        }
    }
}

/// Measures every check of `baseline` on `results`. Errors when the results are for another
/// study (name, seed or trial count); a check that selects no trials, or trials without a
/// value, fails.
pub fn check(results: &Results, baseline: &Baseline) -> Result<Vec<Outcome>, ReportError> {
    let name = results.manifest.name();
    if name != baseline.study {
        return Err(ReportError::Insufficient(format!(
            "{} is for study `{}`, but {} holds study `{name}`",
            baseline.path.display(),
            baseline.study,
            results.dir.display()
        )));
    }
    if let (Some(want), Some(got)) = (baseline.seed, results.manifest.seed()) {
        if want != got {
            return Err(ReportError::Insufficient(format!(
                "{} is for seed {want}, but {} was run with seed {got}",
                baseline.path.display(),
                results.dir.display()
            )));
        }
    }
    if let Some(n) = baseline.trials {
        if n != results.trials.len() as u64 {
            return Err(ReportError::Insufficient(format!(
                "{} expects {n} trials, {} has {}",
                baseline.path.display(),
                results.dir.display(),
                results.trials.len()
            )));
        }
    }
    // A time ceiling at or above the study's timeout cannot fail: every trial ends by then; a
    // switch time ends by the timeout less the earliest change of mind.
    let timeout = results.manifest.study.task.timeout_s;
    let earliest_change = results
        .trials
        .iter()
        .map(|t| t.change_at_s)
        .filter(|t| t.is_finite())
        .fold(f64::INFINITY, f64::min);
    for c in &baseline.checks {
        let is_switch = c.metric.ends_with("_switch_time_s");
        if let (true, Comparison::Each, Bound::AtMost(v)) = (is_switch, &c.comparison, &c.bound) {
            let limit = timeout - earliest_change;
            if earliest_change.is_finite() && *v >= limit {
                return Err(ReportError::Baseline(
                    TomlError::at_line(c.line, format!(
                        "a ceiling of {v} s on `{}` cannot fail: a switch comes by the {timeout} s timeout less the earliest change of mind ({earliest_change} s), {limit} s",
                        c.metric
                    )).in_file(&baseline.path),
                ));
            }
        }
        let is_time = find_metric(&c.metric).is_some_and(Metric::is_time);
        if let (true, Comparison::Each, Bound::AtMost(v)) = (is_time, &c.comparison, &c.bound) {
            if *v >= timeout {
                return Err(ReportError::Baseline(
                    TomlError::at_line(c.line, format!(
                        "a ceiling of {v} s on `{}` cannot fail: the study's trials end by its {timeout} s timeout",
                        c.metric
                    )).in_file(&baseline.path),
                ));
            }
        }
    }
    let mut out = Vec::new();
    for c in &baseline.checks {
        let sel: Vec<&TrialRecord> = results
            .trials
            .iter()
            .filter(|t| c.mode.is_none_or(|m| t.mode == m))
            .filter(|t| c.skill.as_ref().is_none_or(|s| t.skill.name() == s))
            .filter(|t| c.trials.is_none_or(|k| k.matches(t)))
            .collect();
        // Names were checked when the baseline was read.
        let values_of = |name: &str| -> Vec<f64> {
            let Some(m) = find_metric(name) else {
                return Vec::new();
            };
            sel.iter()
                .map(|t| m.value(t))
                .filter(|v| !v.is_nan())
                .collect()
        };
        let mean_of = |name: &str| mean(&values_of(name));
        let own = match &c.comparison {
            Comparison::Each => values_of(&c.metric),
            Comparison::PairedWith(b) => paired_differences(results, &sel, &c.metric, *b),
            Comparison::RatioTo(o) => ratios(&sel, &c.metric, o),
        };
        let values = own.len();
        let measured = match c.statistic {
            Statistic::Mean => mean(&own),
            Statistic::Median => median(&own),
        };
        let (passed, other) = match &c.bound {
            Bound::AtLeast(v) => (measured >= *v, None),
            Bound::AtMost(v) => (measured <= *v, None),
            Bound::Near { value, tolerance } => ((measured - value).abs() <= *tolerance, None),
            Bound::Below(o) => {
                let other = mean_of(o);
                (measured < other, Some(other))
            }
        };
        out.push(Outcome {
            check: c.clone(),
            measured,
            other,
            trials: sel.len(),
            values,
            passed: passed && values > 0,
        });
    }
    Ok(out)
}

/// Per selected trial (of mode A), its metric minus the metric of the trial of mode `b` for the
/// same simulated person (scene, subject, target, first target, repetition); pairs where either
/// is NaN are left out.
fn paired_differences(results: &Results, sel: &[&TrialRecord], metric: &str, b: Mode) -> Vec<f64> {
    let Some(m) = find_metric(metric) else {
        return Vec::new();
    };
    sel.iter()
        .filter_map(|a| {
            let other = results
                .trials
                .iter()
                .find(|t| t.mode == b && t.same_person(a))?;
            let d = m.value(a) - m.value(other);
            (!d.is_nan()).then_some(d)
        })
        .collect()
}

/// Per selected trial, `metric / other`: a trial where either is NaN, or both are 0, is left
/// out; one where only `other` is 0 counts as infinite (the HMM changing its answer where
/// maximum projection never does is the worst ratio, not no ratio; a median takes it in its
/// place).
fn ratios(sel: &[&TrialRecord], metric: &str, other: &str) -> Vec<f64> {
    let (Some(m), Some(o)) = (find_metric(metric), find_metric(other)) else {
        return Vec::new();
    };
    sel.iter()
        .filter_map(|t| {
            let (x, y) = (m.value(t), o.value(t));
            if x.is_nan() || y.is_nan() || (x == 0.0 && y == 0.0) {
                None
            } else if y == 0.0 {
                Some(f64::INFINITY)
            } else {
                Some(x / y)
            }
        })
        .collect()
}
