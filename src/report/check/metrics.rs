//! The metrics a check can name: every numeric column of `trials.csv` (from its table, with the
//! column's meaning and range), and a few measures made from them.

use std::sync::LazyLock;

use super::baseline::Comparison;
use crate::intent::RecognizerKind;
use crate::report::TrialRecord;
use crate::study::schema::{trial_table, Column, Domain};

/// A metric a check can name: its name, what it means, the range of its per-trial values, and
/// its value for one trial (NaN: the trial has none, as a trial that never reached a stable
/// answer has no time to it).
pub struct Metric {
    /// The name baselines use.
    pub name: String,
    /// What it means.
    pub meaning: String,
    /// The smallest and largest value a trial can have (a floor at or below the first, or a
    /// ceiling at or above the second, cannot fail).
    pub range: (f64, f64),
    value: Measure,
}

enum Measure {
    /// A column's value (NaN in a trial whose file lacks its recogniser's columns).
    Column(&'static Column<TrialRecord>),
    /// Made from a trial's columns.
    Derived(Box<dyn Fn(&TrialRecord) -> f64 + Send + Sync>),
}

impl Metric {
    /// Its value for one trial; a check takes the mean over the trials it selects.
    pub fn value(&self, t: &TrialRecord) -> f64 {
        match &self.value {
            Measure::Column(c) => {
                if c.recognizer.is_some_and(|k| t.recognizer(k).is_none()) {
                    return f64::NAN;
                }
                c.value(t).as_f64().unwrap_or(f64::NAN)
            }
            Measure::Derived(f) => f(t),
        }
    }

    /// Whether its values are times, s (which end by a study's timeout).
    pub fn is_time(&self) -> bool {
        self.name.ends_with("_s")
    }
}

fn derived(
    name: impl Into<String>,
    meaning: impl Into<String>,
    range: (f64, f64),
    value: impl Fn(&TrialRecord) -> f64 + Send + Sync + 'static,
) -> Metric {
    Metric {
        name: name.into(),
        meaning: meaning.into(),
        range,
        value: Measure::Derived(Box::new(value)),
    }
}

fn build_metrics() -> Vec<Metric> {
    let mut all = vec![
        derived(
            "success_rate",
            "fraction of trials meeting the task criterion",
            (0.0, 1.0),
            |t| f64::from(u8::from(t.success)),
        ),
        derived(
            "successful_time_s",
            "mean completion time of the successful trials, s",
            (0.0, f64::INFINITY),
            |t| {
                if t.success {
                    t.completion_time_s
                } else {
                    f64::NAN
                }
            },
        ),
    ];
    for c in trial_table().columns() {
        if matches!(c.domain, Domain::Label | Domain::Flag) {
            continue;
        }
        if let Some(range) = c.domain.range() {
            all.push(Metric {
                name: c.name.clone(),
                meaning: c.meaning.clone(),
                range,
                value: Measure::Column(c),
            });
        }
    }
    for kind in RecognizerKind::ALL {
        all.push(derived(
            format!("{}_final_right", kind.column_prefix()),
            format!(
                "fraction of trials whose last {} answer is the true target (those with a time \
                 to stable recognition)",
                kind.adjective()
            ),
            (0.0, 1.0),
            move |t| {
                t.recognizer(kind).map_or(f64::NAN, |s| {
                    f64::from(u8::from(!s.time_to_stable_s.is_nan()))
                })
            },
        ));
    }
    all
}

static METRICS: LazyLock<Vec<Metric>> = LazyLock::new(build_metrics);

/// Every metric a check can name.
pub fn metrics() -> &'static [Metric] {
    &METRICS
}

/// The metric called `name`.
pub fn find_metric(name: &str) -> Option<&'static Metric> {
    metrics().iter().find(|m| m.name == name)
}

/// The range of the values a check of `metric` summarises: the metric's own, the range of a
/// difference of two of them, or that of a ratio of non-negative amounts.
pub(super) fn value_range(metric: &Metric, comparison: &Comparison) -> (f64, f64) {
    let (lo, hi) = metric.range;
    match comparison {
        Comparison::Each => (lo, hi),
        Comparison::PairedWith(_) => (lo - hi, hi - lo),
        Comparison::RatioTo(_) => (0.0, f64::INFINITY),
    }
}
