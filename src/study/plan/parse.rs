//! The study file's parser: its raw keys as TOML gives them, then every value checked, each
//! error naming the line and field.

use serde::Deserialize;
use toml::Spanned;

use super::file::TargetsText;
use super::{
    AssistSettings, ChangeOfMind, FirstTarget, Mode, OutputSettings, Study, StudyError,
    TargetSelection, TaskCriterion, NEXT_OBJECT, ONE_GRASP_PER_OBJECT,
};
use crate::toml_error::{line_of, TomlError};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStudy {
    name: Spanned<String>,
    seed: u64,
    scenes: Spanned<Vec<String>>,
    subjects: Spanned<Vec<String>>,
    targets: Spanned<TargetsText>,
    modes: Spanned<Vec<String>>,
    #[serde(default = "one")]
    repetitions: Spanned<u32>,
    #[serde(default)]
    model: Option<String>,
    #[serde(default)]
    task: TaskCriterion,
    #[serde(default)]
    teleop: crate::teleop::TeleopConfig,
    #[serde(default)]
    physics: crate::sim::SimConfig,
    #[serde(default = "default_recognizer")]
    recognizer: Spanned<crate::intent::RecognizerSettings>,
    #[serde(default)]
    output: OutputSettings,
    #[serde(default)]
    assist: AssistSettings,
    #[serde(default)]
    change_of_mind: Option<Spanned<RawChangeOfMind>>,
}

/// `[change_of_mind]` as the file gives it: the rule's name checked after.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawChangeOfMind {
    after_s: f64,
    #[serde(default)]
    first: Option<String>,
    #[serde(default)]
    modes: Option<Vec<Mode>>,
}

fn default_recognizer() -> Spanned<crate::intent::RecognizerSettings> {
    Spanned::new(0..0, Default::default())
}

fn one() -> Spanned<u32> {
    Spanned::new(0..0, 1)
}

impl Study {
    /// Reads a study file; errors name the line and field.
    pub fn from_toml_str(text: &str) -> Result<Self, StudyError> {
        let raw: RawStudy = toml::from_str(text).map_err(|e| TomlError::parse(text, &e))?;
        let invalid = |s: std::ops::Range<usize>, field: &str, message: String| {
            StudyError::from(TomlError::invalid(line_of(text, s.start), field, message))
        };
        let name = raw.name.get_ref().trim().to_string();
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
            || name.starts_with('.')
        {
            return Err(invalid(raw.name.span(), "name", format!("`{name}` must be letters, digits, `-`, `_` or `.` (it names the results folder)")));
        }
        for (field, list) in [("scenes", &raw.scenes), ("subjects", &raw.subjects)] {
            if list.get_ref().is_empty() {
                return Err(invalid(
                    list.span(),
                    field,
                    "needs at least one file".into(),
                ));
            }
        }
        let mut modes = Vec::new();
        for m in raw.modes.get_ref() {
            let mode = m
                .parse::<Mode>()
                .map_err(|e| invalid(raw.modes.span(), "modes", e.to_string()))?;
            if modes.contains(&mode) {
                return Err(invalid(
                    raw.modes.span(),
                    "modes",
                    format!("`{m}` is listed twice"),
                ));
            }
            modes.push(mode);
        }
        if modes.is_empty() {
            return Err(invalid(
                raw.modes.span(),
                "modes",
                "needs at least one mode".into(),
            ));
        }
        let targets = match raw.targets.get_ref() {
            TargetsText::Rule(name) => TargetSelection::rule(name).map_err(|_| {
                invalid(
                    raw.targets.span(),
                    "targets",
                    format!(
                        "`{name}`: give \"all\", \"{ONE_GRASP_PER_OBJECT}\" or a list of labels such as [\"C2/top\"]"
                    ),
                )
            })?,
            TargetsText::List(l) if l.is_empty() => {
                return Err(invalid(
                    raw.targets.span(),
                    "targets",
                    "the list is empty".into(),
                ));
            }
            TargetsText::List(l) => TargetSelection::List(l.clone()),
        };
        if *raw.repetitions.get_ref() == 0 {
            return Err(invalid(
                raw.repetitions.span(),
                "repetitions",
                "must be at least 1".into(),
            ));
        }
        let t = raw.task;
        if let Some((field, message)) = t.invalid_field() {
            return Err(invalid(0..0, field, message));
        }
        raw.teleop
            .validate()
            .map_err(|e| invalid(0..0, "teleop", e.to_string()))?;
        let mut change_of_mind = None;
        if let Some(c) = &raw.change_of_mind {
            let span = c.span();
            let c = c.get_ref();
            if !(c.after_s > 0.0 && c.after_s < t.timeout_s) {
                return Err(invalid(
                    span,
                    "change_of_mind.after_s",
                    format!(
                        "must be above zero and below the timeout ({} s), got {}",
                        t.timeout_s, c.after_s
                    ),
                ));
            }
            if let Some(m) = c.modes.iter().flatten().find(|m| !modes.contains(m)) {
                return Err(invalid(
                    span,
                    "change_of_mind.modes",
                    format!("`{m}` is not one of the study's modes"),
                ));
            }
            if let Some(m) = c.modes.as_ref().and_then(|m| {
                m.iter()
                    .enumerate()
                    .find(|(i, x)| m[..*i].contains(x))
                    .map(|(_, x)| *x)
            }) {
                return Err(invalid(
                    span,
                    "change_of_mind.modes",
                    format!("`{m}` is listed twice"),
                ));
            }
            if c.modes.as_ref().is_some_and(|m| m.is_empty()) {
                return Err(invalid(
                    span,
                    "change_of_mind.modes",
                    "the list is empty".into(),
                ));
            }
            let first = match c.first.as_deref() {
                None => FirstTarget::default(),
                Some(name) => name.parse::<FirstTarget>().map_err(|_| {
                    invalid(
                        span,
                        "change_of_mind.first",
                        format!("`{name}`: the only rule is \"{NEXT_OBJECT}\""),
                    )
                })?,
            };
            change_of_mind = Some(ChangeOfMind {
                after_s: c.after_s,
                first,
                modes: c.modes.clone(),
            });
        }
        raw.recognizer
            .get_ref()
            .validate()
            .map_err(|e| invalid(raw.recognizer.span(), "recognizer.hmm", e.to_string()))?;
        Ok(Self {
            name,
            seed: raw.seed,
            scenes: raw.scenes.into_inner(),
            subjects: raw.subjects.into_inner(),
            targets,
            modes,
            repetitions: raw.repetitions.into_inner(),
            model: raw.model,
            task: t,
            teleop: raw.teleop,
            physics: raw.physics,
            recognizer: raw.recognizer.into_inner(),
            output: raw.output,
            assist: raw.assist,
            change_of_mind,
        })
    }
}
