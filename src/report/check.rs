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

use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use crate::study::Mode;

use super::results::{Results, TrialRow};
use super::stats::{mean, median};
use super::ReportError;

/// A metric a check can name: its name, what it means, the range of its per-trial values, and
/// its value for one trial (NaN: the trial has none, as a trial that never reached a stable
/// answer has no time to it).
#[derive(Debug, Clone, Copy)]
pub struct Metric {
    /// The name baselines use.
    pub name: &'static str,
    /// What it means.
    pub meaning: &'static str,
    /// The smallest and largest value a trial can have (a floor at or below the first, or a
    /// ceiling at or above the second, cannot fail).
    pub range: (f64, f64),
    /// Its value for one trial; a check takes the mean over the trials it selects.
    pub value: fn(&TrialRow) -> f64,
}

const FRACTION: (f64, f64) = (0.0, 1.0);
const AMOUNT: (f64, f64) = (0.0, f64::INFINITY);

const fn metric(
    name: &'static str,
    meaning: &'static str,
    range: (f64, f64),
    value: fn(&TrialRow) -> f64,
) -> Metric {
    Metric {
        name,
        meaning,
        range,
        value,
    }
}

/// Every metric a check can name.
pub const METRICS: [Metric; 38] = [
    metric(
        "success_rate",
        "fraction of trials meeting the task criterion",
        FRACTION,
        |t| t.success as u8 as f64,
    ),
    metric(
        "successful_time_s",
        "mean completion time of the successful trials, s",
        AMOUNT,
        |t| {
            if t.success {
                t.completion_time_s
            } else {
                f64::NAN
            }
        },
    ),
    metric(
        "completion_time_s",
        "mean completion time, timeouts counted at the timeout, s",
        AMOUNT,
        |t| t.completion_time_s,
    ),
    metric(
        "hmm_accuracy",
        "HMM fraction of its answered ticks on the true target",
        FRACTION,
        |t| t.hmm_accuracy,
    ),
    metric(
        "hmm_object_accuracy",
        "HMM fraction of its answered ticks on the true object",
        FRACTION,
        |t| t.hmm_object_accuracy,
    ),
    metric(
        "max_projection_accuracy",
        "maximum-projection fraction of its answered ticks on the true target",
        FRACTION,
        |t| t.max_projection_accuracy,
    ),
    metric(
        "max_projection_object_accuracy",
        "maximum-projection fraction of its answered ticks on the true object",
        FRACTION,
        |t| t.max_projection_object_accuracy,
    ),
    metric(
        "hmm_coverage",
        "HMM fraction of ticks with an answer",
        FRACTION,
        |t| t.hmm_coverage,
    ),
    metric(
        "max_projection_coverage",
        "maximum-projection fraction of ticks with an answer",
        FRACTION,
        |t| t.max_projection_coverage,
    ),
    metric(
        "hmm_late_accuracy",
        "HMM accuracy over the second half of each trial's ticks",
        FRACTION,
        |t| t.hmm_late_accuracy,
    ),
    metric(
        "hmm_late_object_accuracy",
        "HMM object accuracy over the second half of each trial's ticks",
        FRACTION,
        |t| t.hmm_late_object_accuracy,
    ),
    metric(
        "max_projection_late_accuracy",
        "maximum-projection accuracy over the second half of each trial's ticks",
        FRACTION,
        |t| t.max_projection_late_accuracy,
    ),
    metric(
        "max_projection_late_object_accuracy",
        "maximum-projection object accuracy over the second half of each trial's ticks",
        FRACTION,
        |t| t.max_projection_late_object_accuracy,
    ),
    metric(
        "hmm_fluctuations",
        "HMM changes of answer per trial",
        AMOUNT,
        |t| t.hmm_fluctuations as f64,
    ),
    metric(
        "max_projection_fluctuations",
        "maximum-projection changes of answer per trial",
        AMOUNT,
        |t| t.max_projection_fluctuations as f64,
    ),
    metric(
        "hmm_final_right",
        "fraction of trials whose last HMM answer is the true target (those with a time to stable recognition)",
        FRACTION,
        |t| f64::from(u8::from(!t.hmm_time_to_stable_s.is_nan())),
    ),
    metric(
        "hmm_time_to_stable_s",
        "HMM time to its final stable correct answer (trials that have one), s",
        AMOUNT,
        |t| t.hmm_time_to_stable_s,
    ),
    metric(
        "max_projection_time_to_stable_s",
        "the same for maximum projection, s",
        AMOUNT,
        |t| t.max_projection_time_to_stable_s,
    ),
    metric("clutches", "clutch openings per trial", AMOUNT, |t| {
        t.clutches as f64
    }),
    metric(
        "slave_path_m",
        "tool path length per trial, m",
        AMOUNT,
        |t| t.slave_path_m,
    ),
    metric(
        "master_path_m",
        "stylus path length per trial, m",
        AMOUNT,
        |t| t.master_path_m,
    ),
    metric(
        "final_position_error_m",
        "final distance to the target, m",
        AMOUNT,
        |t| t.final_position_error_m,
    ),
    metric(
        "assisted_fraction",
        "fraction of the ticks on which assistance acted",
        FRACTION,
        |t| t.assisted_fraction,
    ),
    metric(
        "assist_follows_hmm",
        "of the assisted ticks, the fraction towards the HMM's confident answer",
        FRACTION,
        |t| t.assist_follows_hmm,
    ),
    metric(
        "assist_follows_max_projection",
        "of the assisted ticks, the fraction towards maximum projection's answer",
        FRACTION,
        |t| t.assist_follows_max_projection,
    ),
    metric(
        "goal_accuracy",
        "goal-inference fraction of its answered ticks on the true target",
        FRACTION,
        |t| t.goal_accuracy,
    ),
    metric(
        "goal_object_accuracy",
        "goal-inference fraction of its answered ticks on the true object",
        FRACTION,
        |t| t.goal_object_accuracy,
    ),
    metric(
        "goal_coverage",
        "goal-inference fraction of ticks with an answer",
        FRACTION,
        |t| t.goal_coverage,
    ),
    metric(
        "goal_late_accuracy",
        "goal-inference accuracy over the second half of each trial's ticks",
        FRACTION,
        |t| t.goal_late_accuracy,
    ),
    metric(
        "goal_late_object_accuracy",
        "goal-inference object accuracy over the second half of each trial's ticks",
        FRACTION,
        |t| t.goal_late_object_accuracy,
    ),
    metric(
        "goal_fluctuations",
        "goal-inference changes of answer per trial",
        AMOUNT,
        |t| {
            if t.has_goal {
                t.goal_fluctuations as f64
            } else {
                f64::NAN
            }
        },
    ),
    metric(
        "goal_final_right",
        "fraction of trials whose last goal-inference answer is the true target",
        FRACTION,
        |t| {
            if t.has_goal {
                f64::from(u8::from(!t.goal_time_to_stable_s.is_nan()))
            } else {
                f64::NAN
            }
        },
    ),
    metric(
        "goal_time_to_stable_s",
        "goal-inference time to its final stable correct answer (trials that have one), s",
        AMOUNT,
        |t| t.goal_time_to_stable_s,
    ),
    metric(
        "assist_follows_goal",
        "of the assisted ticks, the fraction towards goal inference's confident answer",
        FRACTION,
        |t| t.assist_follows_goal,
    ),
    metric(
        "hmm_switch_time_s",
        "after a change of mind, time to the HMM's first answer on the new target's object \
         (trials where it came), s",
        AMOUNT,
        |t| t.hmm_switch_time_s,
    ),
    metric(
        "max_projection_switch_time_s",
        "after a change of mind, time to maximum projection's first answer on the new target's \
         object (trials where it came), s",
        AMOUNT,
        |t| t.max_projection_switch_time_s,
    ),
    metric(
        "goal_switch_time_s",
        "after a change of mind, time to goal inference's first answer on the new target's \
         object (trials where it came), s",
        AMOUNT,
        |t| t.goal_switch_time_s,
    ),
    metric(
        "objects_knocked",
        "objects moved more than 5 mm per trial",
        AMOUNT,
        |t| t.objects_knocked as f64,
    ),
];

/// The metric called `name`.
pub fn find_metric(name: &str) -> Option<&'static Metric> {
    METRICS.iter().find(|m| m.name == name)
}

/// The range of the values a check of `metric` summarises: the metric's own, the range of a
/// difference of two of them, or that of a ratio of non-negative amounts.
fn value_range(metric: &Metric, comparison: &Comparison) -> (f64, f64) {
    let (lo, hi) = metric.range;
    match comparison {
        Comparison::Each => (lo, hi),
        Comparison::PairedWith(_) => (lo - hi, hi - lo),
        Comparison::RatioTo(_) => (0.0, f64::INFINITY),
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBaseline {
    study: Spanned<String>,
    trials: Option<Spanned<u64>>,
    seed: Option<u64>,
    #[serde(default)]
    note: Option<String>,
    #[serde(default)]
    check: Vec<Spanned<RawCheck>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCheck {
    name: Option<String>,
    metric: String,
    mode: Option<String>,
    skill: Option<String>,
    at_least: Option<f64>,
    at_most: Option<f64>,
    near: Option<f64>,
    tolerance: Option<f64>,
    below: Option<String>,
    paired_with: Option<String>,
    ratio_to: Option<String>,
    statistic: Option<String>,
    trials: Option<String>,
}

/// Which trials a check takes by whether the simulated person changes their mind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrialKind {
    /// Trials without a change of mind (`trials = "direct"`).
    Direct,
    /// Trials with one (`trials = "change-of-mind"`).
    ChangeOfMind,
}

impl TrialKind {
    /// Its name in baselines.
    pub fn name(self) -> &'static str {
        match self {
            TrialKind::Direct => "direct",
            TrialKind::ChangeOfMind => "change-of-mind",
        }
    }

    /// Whether `t` is of this kind.
    pub fn matches(self, t: &TrialRow) -> bool {
        t.changes_mind() == (self == TrialKind::ChangeOfMind)
    }
}

/// What a check requires of the measured value.
#[derive(Debug, Clone, PartialEq)]
pub enum Bound {
    /// At least this.
    AtLeast(f64),
    /// At most this.
    AtMost(f64),
    /// Within `tolerance` of `value`.
    Near {
        /// The expected value.
        value: f64,
        /// The allowed distance.
        tolerance: f64,
    },
    /// Less than another metric's mean over the same trials.
    Below(String),
}

/// What a check measures per trial (or pair of trials) before its statistic.
#[derive(Debug, Clone, PartialEq)]
pub enum Comparison {
    /// The metric of each selected trial.
    Each,
    /// Per simulated person (scene, subject, target, repetition): the metric in the check's
    /// mode minus the metric in this mode (`paired_with`).
    PairedWith(Mode),
    /// Per trial: the metric divided by another metric of the same trial (`ratio_to`); a trial
    /// where the other is 0 has no value.
    RatioTo(String),
}

/// How a check summarises the per-trial (or per-pair) values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Statistic {
    /// Their mean (the default).
    Mean,
    /// Their median.
    Median,
}

impl Statistic {
    /// Its name in baselines.
    pub fn name(self) -> &'static str {
        match self {
            Statistic::Mean => "mean",
            Statistic::Median => "median",
        }
    }
}

/// One check of a baseline.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// What it is called in the output.
    pub name: String,
    /// The metric.
    pub metric: String,
    /// Only trials of this mode (None: every mode).
    pub mode: Option<Mode>,
    /// Only trials of this skill.
    pub skill: Option<String>,
    /// Only trials with (or without) a change of mind (None: both).
    pub trials: Option<TrialKind>,
    /// What is measured per trial or pair.
    pub comparison: Comparison,
    /// How those values are summarised.
    pub statistic: Statistic,
    /// The requirement.
    pub bound: Bound,
    /// Line of the check in the baseline file.
    pub line: usize,
}

/// A baseline file.
#[derive(Debug, Clone, PartialEq)]
pub struct Baseline {
    /// The file.
    pub path: PathBuf,
    /// The study it is for.
    pub study: String,
    /// Its number of trials, if stated.
    pub trials: Option<u64>,
    /// Its seed, if stated.
    pub seed: Option<u64>,
    /// What the thresholds rest on.
    pub note: Option<String>,
    /// The checks, in file order.
    pub checks: Vec<Check>,
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

impl Baseline {
    /// Reads a baseline file; errors name the file and line.
    pub fn load(path: &Path) -> Result<Self, ReportError> {
        let text = std::fs::read_to_string(path).map_err(|cause| ReportError::Io {
            path: path.to_path_buf(),
            cause,
        })?;
        Self::parse(path, &text)
    }

    /// Parses baseline text (`path` is for messages).
    pub fn parse(path: &Path, text: &str) -> Result<Self, ReportError> {
        let err = |line: usize, message: String| ReportError::Baseline {
            path: path.to_path_buf(),
            line,
            message,
        };
        let raw: RawBaseline = toml::from_str(text).map_err(|e| {
            let line = e.span().map_or(0, |s| line_of(text, s.start));
            err(line, e.message().to_string())
        })?;
        let mut checks = Vec::new();
        for c in raw.check {
            let line = line_of(text, c.span().start);
            let c = c.into_inner();
            let known = |m: &str| find_metric(m).is_some();
            if !known(&c.metric) {
                return Err(err(
                    line,
                    format!(
                        "unknown metric `{}` (metrics: {})",
                        c.metric,
                        METRICS.map(|m| m.name).join(", ")
                    ),
                ));
            }
            let mode = match &c.mode {
                None => None,
                Some(m) => Some(m.parse::<Mode>().map_err(|e| err(line, e))?),
            };
            if let Some(s) = &c.skill {
                s.parse::<crate::operator::subject::Skill>()
                    .map_err(|e| err(line, e))?;
            }
            if [c.at_least, c.at_most, c.near, c.tolerance]
                .iter()
                .flatten()
                .any(|v| !v.is_finite())
            {
                return Err(err(line, "a threshold must be a finite number".into()));
            }
            let bound = match (c.at_least, c.at_most, c.near, c.tolerance, &c.below) {
                (Some(v), None, None, None, None) => Bound::AtLeast(v),
                (None, Some(v), None, None, None) => Bound::AtMost(v),
                (None, None, Some(v), Some(t), None) if t >= 0.0 => Bound::Near {
                    value: v,
                    tolerance: t,
                },
                (None, None, None, None, Some(other)) if known(other) => {
                    Bound::Below(other.clone())
                }
                (None, None, None, None, Some(other)) => {
                    return Err(err(line, format!("unknown metric `{other}` in `below`")))
                }
                _ => {
                    return Err(err(
                        line,
                        "a check needs exactly one of `at_least`, `at_most`, `near` with a \
                         non-negative `tolerance`, or `below`"
                            .into(),
                    ))
                }
            };
            let trials = match c.trials.as_deref() {
                None => None,
                Some("direct") => Some(TrialKind::Direct),
                Some("change-of-mind") => Some(TrialKind::ChangeOfMind),
                Some(other) => {
                    return Err(err(
                        line,
                        format!("trials `{other}`: expected `direct` or `change-of-mind`"),
                    ))
                }
            };
            let statistic = match c.statistic.as_deref() {
                None | Some("mean") => Statistic::Mean,
                Some("median") => Statistic::Median,
                Some(other) => {
                    return Err(err(
                        line,
                        format!("statistic `{other}`: expected `mean` or `median`"),
                    ))
                }
            };
            let comparison = match (&c.paired_with, &c.ratio_to) {
                (None, None) => Comparison::Each,
                (Some(b), None) => {
                    let b = b.parse::<Mode>().map_err(|e| err(line, e))?;
                    if mode.is_none() || mode == Some(b) {
                        return Err(err(
                            line,
                            "`paired_with` needs `mode`, another mode than it".into(),
                        ));
                    }
                    Comparison::PairedWith(b)
                }
                (None, Some(o)) if known(o) => Comparison::RatioTo(o.clone()),
                (None, Some(o)) => {
                    return Err(err(line, format!("unknown metric `{o}` in `ratio_to`")))
                }
                (Some(_), Some(_)) => {
                    return Err(err(
                        line,
                        "a check has `paired_with` or `ratio_to`, not both".into(),
                    ))
                }
            };
            if let Some(range) = find_metric(&c.metric).map(|m| value_range(m, &comparison)) {
                let (lo, hi) = range;
                let cannot_fail = match bound {
                    Bound::AtLeast(v) => (v <= lo).then(|| format!("a floor of {v}")),
                    Bound::AtMost(v) => (v >= hi).then(|| format!("a ceiling of {v}")),
                    _ => None,
                };
                if let Some(what) = cannot_fail {
                    return Err(err(
                        line,
                        format!(
                            "{what} on `{}` cannot fail: its values lie in [{lo}, {hi}]",
                            c.metric
                        ),
                    ));
                }
            }
            let name = c.name.clone().unwrap_or_else(|| {
                let mut n = c.metric.clone();
                match &comparison {
                    Comparison::Each => {}
                    Comparison::PairedWith(b) => n.push_str(&format!(" - {}", b.name())),
                    Comparison::RatioTo(o) => n.push_str(&format!(" / {o}")),
                }
                if statistic == Statistic::Median {
                    n = format!("median {n}");
                }
                if let Some(m) = &mode {
                    n.push_str(&format!(" [{}]", m.name()));
                }
                if let Some(s) = &c.skill {
                    n.push_str(&format!(" [{s}]"));
                }
                if let Some(k) = trials {
                    n.push_str(&format!(" [{}]", k.name()));
                }
                n
            });
            checks.push(Check {
                name,
                metric: c.metric,
                mode,
                skill: c.skill,
                trials,
                comparison,
                statistic,
                bound,
                line,
            });
        }
        if checks.is_empty() {
            return Err(err(1, "the baseline has no [[check]]".into()));
        }
        Ok(Baseline {
            path: path.to_path_buf(),
            study: raw.study.into_inner(),
            trials: raw.trials.map(Spanned::into_inner),
            seed: raw.seed,
            note: raw.note,
            checks,
        })
    }
}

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
                return Err(ReportError::Baseline {
                    path: baseline.path.clone(),
                    line: c.line,
                    message: format!(
                        "a ceiling of {v} s on `{}` cannot fail: a switch comes by the {timeout} s timeout less the earliest change of mind ({earliest_change} s), {limit} s",
                        c.metric
                    ),
                });
            }
        }
        let is_time = matches!(
            c.metric.as_str(),
            "completion_time_s"
                | "successful_time_s"
                | "hmm_time_to_stable_s"
                | "max_projection_time_to_stable_s"
                | "goal_time_to_stable_s"
                | "hmm_switch_time_s"
                | "max_projection_switch_time_s"
                | "goal_switch_time_s"
        );
        if let (true, Comparison::Each, Bound::AtMost(v)) = (is_time, &c.comparison, &c.bound) {
            if *v >= timeout {
                return Err(ReportError::Baseline {
                    path: baseline.path.clone(),
                    line: c.line,
                    message: format!(
                        "a ceiling of {v} s on `{}` cannot fail: the study's trials end by its {timeout} s timeout",
                        c.metric
                    ),
                });
            }
        }
    }
    let mut out = Vec::new();
    for c in &baseline.checks {
        let sel: Vec<&TrialRow> = results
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
                .map(|t| (m.value)(t))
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
fn paired_differences(results: &Results, sel: &[&TrialRow], metric: &str, b: Mode) -> Vec<f64> {
    let Some(m) = find_metric(metric) else {
        return Vec::new();
    };
    sel.iter()
        .filter_map(|a| {
            let other = results
                .trials
                .iter()
                .find(|t| t.mode == b && t.same_person(a))?;
            let d = (m.value)(a) - (m.value)(other);
            (!d.is_nan()).then_some(d)
        })
        .collect()
}

/// Per selected trial, `metric / other`: a trial where either is NaN, or both are 0, is left
/// out; one where only `other` is 0 counts as infinite (the HMM changing its answer where
/// maximum projection never does is the worst ratio, not no ratio; a median takes it in its
/// place).
fn ratios(sel: &[&TrialRow], metric: &str, other: &str) -> Vec<f64> {
    let (Some(m), Some(o)) = (find_metric(metric), find_metric(other)) else {
        return Vec::new();
    };
    sel.iter()
        .filter_map(|t| {
            let (x, y) = ((m.value)(t), (o.value)(t));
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
