//! `manifest.json`: how a results folder was made. The study runner writes it and the results
//! reader reads it, through this one type.

use serde::{Deserialize, Serialize};

use super::plan::{Shard, Study, TrialSpec};
use super::record::SceneLayout;
use super::LoadedStudy;
use crate::operator::subject::Skill;

/// The manifest's format; a reader refuses another.
pub const MANIFEST_FORMAT: u32 = 1;

/// What a results folder holds and how it was made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Manifest format ([`MANIFEST_FORMAT`]).
    pub format: u32,
    /// The program that wrote it.
    #[serde(default)]
    pub program: String,
    /// Its version.
    #[serde(default)]
    pub version: String,
    /// Commit of the program's source, or `unknown`.
    #[serde(default)]
    pub git_commit: String,
    /// The study file as given to `run`.
    #[serde(default)]
    pub study_file: String,
    /// Fingerprint of the study file and every file it names (hex).
    #[serde(default)]
    pub study_hash: String,
    /// The study as run, resolved (every default filled in).
    pub study: Study,
    /// Which shard of the plan this folder holds.
    #[serde(default = "all_shards")]
    pub shard: Shard,
    /// Number of trials in the folder.
    pub trials: u64,
    /// The first trial's id, if any.
    #[serde(default)]
    pub first_trial_id: Option<u64>,
    /// Every scene's targets, in posterior order.
    pub targets: Vec<Vec<String>>,
    /// The subjects and their skill.
    pub subjects: Vec<SubjectEntry>,
    /// Every scene's table, objects and targets in the arm's base frame.
    #[serde(default)]
    pub layout: Option<Vec<SceneLayout>>,
    /// Whether every trial finished.
    pub complete: bool,
    /// The goal-inference settings each scene's trials ran (the study's `[recognizer.goal]`,
    /// else the scene's model file's fit, else the defaults), in scene order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub goal_inference: Vec<crate::intent::GoalInferenceConfig>,
    /// The shard folders this one was merged from (none: not merged).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub merged_from: Vec<String>,
    /// How a one-trial folder (`intent-teleop trial`, `replay`) was made, to run it again
    /// (none: a study's folder, run again from `study_file`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rerun: Option<Rerun>,
}

/// The command that made a one-trial folder, with its arguments (every path absolute), and
/// the fingerprint of the files it read in the manifest's `study_hash`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rerun {
    /// `trial` or `replay`.
    pub command: String,
    /// Its arguments, as the command's own names for them.
    pub arguments: serde_json::Value,
}

fn all_shards() -> Shard {
    Shard::ALL
}

/// A subject as the manifest lists it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SubjectEntry {
    /// Subject id.
    pub id: String,
    /// Skilled or unskilled.
    pub skill: Skill,
}

impl Manifest {
    /// The manifest of `trials` of `study`'s shard `shard` (`complete` once they have all
    /// finished); `git_commit` is the program source's commit, or `unknown`.
    pub fn of(
        study: &LoadedStudy,
        shard: Shard,
        trials: &[&TrialSpec],
        complete: bool,
        git_commit: String,
    ) -> Self {
        Self {
            format: MANIFEST_FORMAT,
            program: "intent-teleop".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            git_commit,
            study_file: study.path.display().to_string(),
            study_hash: format!("{:016x}", study.hash),
            study: study.study.clone(),
            shard,
            trials: trials.len() as u64,
            first_trial_id: trials.first().map(|t| t.id),
            targets: study.target_labels(),
            subjects: study
                .subjects
                .iter()
                .map(|s| SubjectEntry {
                    id: s.id.clone(),
                    skill: s.skill,
                })
                .collect(),
            layout: Some(
                study
                    .scenes
                    .iter()
                    .map(|s| SceneLayout::of(&s.scene))
                    .collect(),
            ),
            complete,
            goal_inference: study
                .models
                .iter()
                .map(|bank| study.study.recognizer.goal_for(bank))
                .collect(),
            merged_from: Vec::new(),
            rerun: None,
        }
    }

    /// The study's name.
    pub fn name(&self) -> &str {
        &self.study.name
    }

    /// The study's seed.
    pub fn seed(&self) -> Option<u64> {
        Some(self.study.seed)
    }
}
