//! Changes of mind: the `[change_of_mind]` section and the rule that picks what a person who
//! changes their mind heads for first.

use serde::{Deserialize, Serialize};

use super::Mode;
use crate::toml_error::UnknownName;

/// The name of the rule that picks what a simulated person who changes their mind heads for
/// first: the first of the study's targets on the next object (objects in the order the
/// study's targets first name them, after the last back to the first).
pub const NEXT_OBJECT: &str = "next-object";

/// What a simulated person who changes their mind heads for first (`first` in
/// `[change_of_mind]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FirstTarget {
    /// [`NEXT_OBJECT`]: the first of the study's targets on the next object
    /// ([`next_object_targets`]).
    #[default]
    NextObject,
}

impl FirstTarget {
    /// Its name in a study file.
    pub fn name(self) -> &'static str {
        match self {
            FirstTarget::NextObject => NEXT_OBJECT,
        }
    }
}

impl std::fmt::Display for FirstTarget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for FirstTarget {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, UnknownName> {
        match s {
            NEXT_OBJECT => Ok(FirstTarget::NextObject),
            _ => Err(UnknownName {
                what: "first-target rule",
                given: s.to_string(),
                known: "the only rule is \"next-object\"",
            }),
        }
    }
}

/// Why [`next_object_targets`] has nothing for a selection.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum NextObjectError {
    /// The selection's targets are all on one object (or none).
    #[error("a change of mind needs targets on two objects or more, the study has {0}")]
    TooFewObjects(usize),
    /// No target of the selection is on the next object.
    #[error("no target on `{0}`")]
    NoTarget(String),
}

/// Trials in which the simulated person changes their mind (`[change_of_mind]`): they set out
/// for a first target and, `after_s` into the trial, turn to the trial's own target, which is
/// what the trial must reach. With the section the plan holds, after every trial without a
/// change, one such trial for every (scene, subject, target, mode, repetition), so adding the
/// section changes none of the other trials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChangeOfMind {
    /// When the person changes their mind, s into the trial.
    pub after_s: f64,
    /// What they head for first: [`FirstTarget::NextObject`] (the only rule, and the default).
    #[serde(default)]
    pub first: FirstTarget,
    /// The modes these trials run in, each one of the study's (default: all of them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes: Option<Vec<Mode>>,
}

/// [`NEXT_OBJECT`] over a selection of target labels (`object/grasp`, each object's grasps
/// together): for each label, the first label of the next object of the selection, the last
/// object's being the first's. An error if the selection has one object only.
pub fn next_object_targets(labels: &[String]) -> Result<Vec<String>, NextObjectError> {
    let object_of = |l: &str| l.split('/').next().unwrap_or_default().to_string();
    let objects = {
        let mut v: Vec<String> = Vec::new();
        for l in labels {
            let o = object_of(l);
            if !v.contains(&o) {
                v.push(o);
            }
        }
        v
    };
    if objects.len() < 2 {
        return Err(NextObjectError::TooFewObjects(objects.len()));
    }
    labels
        .iter()
        .map(|l| {
            let j = objects.iter().position(|o| *o == object_of(l)).unwrap_or(0);
            let next = &objects[(j + 1) % objects.len()];
            labels
                .iter()
                .find(|m| object_of(m) == *next)
                .cloned()
                .ok_or_else(|| NextObjectError::NoTarget(next.clone()))
        })
        .collect()
}
