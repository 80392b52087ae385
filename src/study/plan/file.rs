//! The study file's schema: the parsed study (also what a manifest records), its target
//! selection and output settings, and its errors. The parser is in `parse.rs`.

use serde::{Deserialize, Serialize};

use super::{AssistSettings, ChangeOfMind, Mode, TaskCriterion};
use crate::toml_error::UnknownName;

/// The target rule that takes one grasp of each object: object `j` (in the scene file's order)
/// its grasp `j mod K_j`, taking the objects' grasps in turn rather than always the first (on
/// the default scene `C1/top`, `B1/side`, `P1/right`, `P2/top`, `C2/top`, `B2/side`).
pub const ONE_GRASP_PER_OBJECT: &str = "one-grasp-per-object";

/// Which targets a study runs. In a study file (and a manifest) `"all"`,
/// `"one-grasp-per-object"` or a list of labels.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "TargetsText", into = "TargetsText")]
pub enum TargetSelection {
    /// `"all"`: every grasp of every object of each scene.
    All,
    /// `"one-grasp-per-object"` ([`ONE_GRASP_PER_OBJECT`]).
    OneGraspPerObject,
    /// Labels such as `C2/top`, which every scene must have.
    List(Vec<String>),
}

impl TargetSelection {
    /// The rule's name as a study file gives it (`all`, `one-grasp-per-object`); none for a list.
    pub fn rule_name(&self) -> Option<&'static str> {
        match self {
            TargetSelection::All => Some("all"),
            TargetSelection::OneGraspPerObject => Some(ONE_GRASP_PER_OBJECT),
            TargetSelection::List(_) => None,
        }
    }

    /// The rule named `name`.
    pub fn rule(name: &str) -> Result<Self, UnknownName> {
        match name {
            "all" => Ok(TargetSelection::All),
            ONE_GRASP_PER_OBJECT => Ok(TargetSelection::OneGraspPerObject),
            _ => Err(UnknownName {
                what: "target rule",
                given: name.to_string(),
                known: "give \"all\", \"one-grasp-per-object\" or a list of labels such as [\"C2/top\"]",
            }),
        }
    }
}

/// The targets as a study file writes them: a rule's name or a list of labels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub(super) enum TargetsText {
    /// A rule's name.
    Rule(String),
    /// Labels.
    List(Vec<String>),
}

impl TryFrom<TargetsText> for TargetSelection {
    type Error = UnknownName;
    fn try_from(text: TargetsText) -> Result<Self, UnknownName> {
        match text {
            TargetsText::Rule(name) => TargetSelection::rule(&name),
            TargetsText::List(labels) => Ok(TargetSelection::List(labels)),
        }
    }
}

impl From<TargetSelection> for TargetsText {
    fn from(t: TargetSelection) -> Self {
        match t {
            TargetSelection::All => TargetsText::Rule("all".into()),
            TargetSelection::OneGraspPerObject => TargetsText::Rule(ONE_GRASP_PER_OBJECT.into()),
            TargetSelection::List(labels) => TargetsText::List(labels),
        }
    }
}

/// What a study writes beyond `trials.csv`, `ticks.csv` and the manifest (`[output]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSettings {
    /// Write `scores.csv`: every recogniser's score over every target on every tick, long form
    /// (18 targets and three recognisers make 54 rows a tick: off by default).
    pub scores: bool,
}

/// A parsed study file (also the study as a manifest records it).
///
/// Read from a manifest, every field but the name and seed may be missing (a hand-written or
/// older manifest) and takes its default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Study {
    /// The study's name: results go to `results/<name>/`.
    pub name: String,
    /// The study seed; each trial's seed derives from it and the simulated person the trial
    /// is for ([`person_seed`]).
    pub seed: u64,
    /// Scene files, as written (relative to the study file).
    #[serde(default)]
    pub scenes: Vec<String>,
    /// Subject files, as written (relative to the study file).
    #[serde(default)]
    pub subjects: Vec<String>,
    /// The targets.
    #[serde(default = "all_targets")]
    pub targets: TargetSelection,
    /// The modes.
    #[serde(default)]
    pub modes: Vec<Mode>,
    /// Repetitions of each (scene, subject, target, mode).
    #[serde(default = "one_repetition")]
    pub repetitions: u32,
    /// The trained model file, as written (relative to the study file), if given.
    #[serde(default)]
    pub model: Option<String>,
    /// When a trial is done.
    #[serde(default)]
    pub task: TaskCriterion,
    /// Teleoperation settings (frame, gains, device, IK).
    #[serde(default)]
    pub teleop: crate::teleop::TeleopConfig,
    /// Physics settings.
    #[serde(default)]
    pub physics: crate::sim::SimConfig,
    /// The recognisers' settings (`[recognizer.hmm]`).
    #[serde(default)]
    pub recognizer: crate::intent::RecognizerSettings,
    /// What the study writes besides trials and ticks (`[output]`).
    #[serde(default)]
    pub output: OutputSettings,
    /// Which recogniser each assisted mode follows (`[assist]`); written only when not the
    /// default.
    #[serde(default, skip_serializing_if = "AssistSettings::is_default")]
    pub assist: AssistSettings,
    /// Trials in which the person changes their mind (`[change_of_mind]`), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub change_of_mind: Option<ChangeOfMind>,
}

fn all_targets() -> TargetSelection {
    TargetSelection::All
}

fn one_repetition() -> u32 {
    1
}

/// A study file that cannot be used.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum StudyError {
    /// Not TOML, not a study's keys and types, or a value out of range (the line of the
    /// value, or 0 for one the plan finds wrong against the scenes, and the field).
    #[error(transparent)]
    Toml(#[from] crate::toml_error::TomlError),
    /// A shard that does not exist.
    #[error("shard `{0}`: expected i/n with 0 <= i < n, such as 0/4")]
    Shard(String),
}
