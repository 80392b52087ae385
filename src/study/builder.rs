//! A study made in code rather than read from a file: what `trial` and `replay` run, and what
//! a program embedding the library builds.
//!
//! ```
//! use intent_teleop::study::{Mode, StudyBuilder};
//! let study = StudyBuilder::new("trial", 7)
//!     .scene("scenes/default.toml")
//!     .subject("subjects/s1-skilled.toml")
//!     .target("C1/top")
//!     .mode(Mode::Hmm)
//!     .model("results/models/default.json")
//!     .build()?;
//! assert_eq!(study.modes, [Mode::Hmm]);
//! # Ok::<(), intent_teleop::study::InvalidStudy>(())
//! ```

use super::{
    AssistSettings, ChangeOfMind, Mode, OutputSettings, Study, TargetSelection, TaskCriterion,
};

/// A study made by [`StudyBuilder`] that is not valid.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[error("the study's `{field}`: {message}")]
pub struct InvalidStudy {
    /// The field, as a study file names it (`modes`, `task.timeout_s`, ...).
    pub field: &'static str,
    /// What is wrong.
    pub message: String,
}

/// Builds a [`Study`] field by field, every setting not given at its default (a study file's
/// defaults); [`StudyBuilder::build`] checks it.
#[derive(Debug, Clone)]
pub struct StudyBuilder {
    study: Study,
}

impl StudyBuilder {
    /// A study called `name` (its results folder's name) with seed `seed`, no scene, subject,
    /// target or mode yet, and every target of its scenes unless told otherwise.
    pub fn new(name: impl Into<String>, seed: u64) -> Self {
        Self {
            study: Study {
                name: name.into(),
                seed,
                scenes: Vec::new(),
                subjects: Vec::new(),
                targets: TargetSelection::List(Vec::new()),
                modes: Vec::new(),
                repetitions: 1,
                model: None,
                task: TaskCriterion::default(),
                teleop: Default::default(),
                physics: Default::default(),
                recognizer: Default::default(),
                output: OutputSettings::default(),
                assist: AssistSettings::default(),
                change_of_mind: None,
            },
        }
    }

    /// Adds a scene file (as a study file names it: relative to the study, or absolute).
    pub fn scene(mut self, file: impl Into<String>) -> Self {
        self.study.scenes.push(file.into());
        self
    }

    /// Adds a subject file.
    pub fn subject(mut self, file: impl Into<String>) -> Self {
        self.study.subjects.push(file.into());
        self
    }

    /// Adds a target label (`C1/top`), replacing a rule given by [`StudyBuilder::targets`].
    pub fn target(mut self, label: impl Into<String>) -> Self {
        match &mut self.study.targets {
            TargetSelection::List(list) => list.push(label.into()),
            other => *other = TargetSelection::List(vec![label.into()]),
        }
        self
    }

    /// Which targets the study runs.
    pub fn targets(mut self, targets: TargetSelection) -> Self {
        self.study.targets = targets;
        self
    }

    /// Adds a mode.
    pub fn mode(mut self, mode: Mode) -> Self {
        self.study.modes.push(mode);
        self
    }

    /// The trained model file.
    pub fn model(mut self, file: impl Into<String>) -> Self {
        self.study.model = Some(file.into());
        self
    }

    /// Repetitions of each (scene, subject, target, mode).
    pub fn repetitions(mut self, n: u32) -> Self {
        self.study.repetitions = n;
        self
    }

    /// When a trial is done.
    pub fn task(mut self, task: TaskCriterion) -> Self {
        self.study.task = task;
        self
    }

    /// What the study writes besides trials and ticks.
    pub fn output(mut self, output: OutputSettings) -> Self {
        self.study.output = output;
        self
    }

    /// Trials in which the person changes their mind.
    pub fn change_of_mind(mut self, change: ChangeOfMind) -> Self {
        self.study.change_of_mind = Some(change);
        self
    }

    /// The study, checked as a study file is: a name that can name a folder, at least one
    /// scene, subject, target and mode, no mode twice, at least one repetition, a task with
    /// tolerances and a timeout above zero and a hold below the timeout.
    pub fn build(self) -> Result<Study, InvalidStudy> {
        let s = self.study;
        let invalid = |field, message: String| Err(InvalidStudy { field, message });
        let name = &s.name;
        if name.is_empty()
            || name.starts_with('.')
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
        {
            return invalid(
                "name",
                format!("`{name}` must be letters, digits, `-`, `_` or `.` (it names the results folder)"),
            );
        }
        if s.scenes.is_empty() {
            return invalid("scenes", "needs at least one file".into());
        }
        if s.subjects.is_empty() {
            return invalid("subjects", "needs at least one file".into());
        }
        if matches!(&s.targets, TargetSelection::List(l) if l.is_empty()) {
            return invalid("targets", "the list is empty".into());
        }
        if s.modes.is_empty() {
            return invalid("modes", "needs at least one mode".into());
        }
        let twice = s
            .modes
            .iter()
            .enumerate()
            .find(|(i, m)| s.modes[..*i].contains(m));
        if let Some((_, m)) = twice {
            return invalid("modes", format!("`{m}` is listed twice"));
        }
        if s.repetitions == 0 {
            return invalid("repetitions", "must be at least 1".into());
        }
        let t = s.task;
        if let Some((field, message)) = t.invalid_field() {
            return invalid(field, message);
        }
        if let Some(c) = &s.change_of_mind {
            if !(c.after_s > 0.0 && c.after_s < t.timeout_s) {
                return invalid(
                    "change_of_mind.after_s",
                    format!(
                        "must be above zero and below the timeout ({} s), got {}",
                        t.timeout_s, c.after_s
                    ),
                );
            }
        }
        Ok(s)
    }
}
