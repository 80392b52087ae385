//! Baseline files: their checks, read and checked (unknown keys and metrics, thresholds that
//! cannot fail and malformed values are errors naming the line).

use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use super::metrics::{find_metric, metrics, value_range};
use crate::report::{ReportError, TrialRecord};
use crate::study::Mode;
use crate::toml_error::{line_of, TomlError};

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
    pub fn matches(self, t: &TrialRecord) -> bool {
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
        let err = |line: usize, message: String| {
            ReportError::Baseline(TomlError::at_line(line, message).in_file(path))
        };
        // A baseline's errors name the file and line only (`b.toml:3: ...`).
        let raw: RawBaseline = toml::from_str(text).map_err(|e| {
            ReportError::Baseline(
                TomlError {
                    column: None,
                    ..TomlError::parse(text, &e)
                }
                .in_file(path),
            )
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
                        metrics()
                            .iter()
                            .map(|m| m.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
            let mode = match &c.mode {
                None => None,
                Some(m) => Some(m.parse::<Mode>().map_err(|e| err(line, e.to_string()))?),
            };
            if let Some(s) = &c.skill {
                s.parse::<crate::operator::subject::Skill>()
                    .map_err(|e| err(line, e.to_string()))?;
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
                    let b = b.parse::<Mode>().map_err(|e| err(line, e.to_string()))?;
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
