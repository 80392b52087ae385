//! Plan expansion: a study's trials, every (scene, subject, target, mode, repetition) with its
//! id and seed, the trials with a change of mind after the direct ones.

use serde::{Deserialize, Serialize};

use super::{next_object_targets, person_seed, Mode, Person, Study, StudyError, TargetSelection};
use crate::toml_error::TomlError;

impl Study {
    /// The plan: every (scene, subject, target, mode, repetition), scene-major, with ids from 0
    /// and seeds from the study seed and the simulated person ([`person_seed`]: the same in
    /// every mode of a (scene, subject, target, repetition)). `targets[s]` are the labels scene
    /// `s` offers, `scene_names[s]` its name and `subject_ids[j]` subject `j`'s id (from their
    /// files, so that the seeds do not change when the study's files move; a missing entry
    /// falls back to the path the study gives).
    pub fn plan(
        &self,
        targets: &[Vec<String>],
        scene_names: &[String],
        subject_ids: &[String],
    ) -> Result<Vec<TrialSpec>, StudyError> {
        let mut out = Vec::new();
        let mut selections = Vec::with_capacity(targets.len());
        for (si, scene_targets) in targets.iter().enumerate() {
            let labels: Vec<String> = match &self.targets {
                TargetSelection::OneGraspPerObject => one_grasp_per_object(scene_targets),
                TargetSelection::All => scene_targets.clone(),
                TargetSelection::List(l) => {
                    for label in l {
                        if !scene_targets.contains(label) {
                            return Err(StudyError::from(TomlError::invalid(
                                0,
                                "targets",
                                format!(
                                    "scene `{}` has no target `{label}` (it has {})",
                                    self.scenes.get(si).map_or("?", |s| s.as_str()),
                                    scene_targets.join(", ")
                                ),
                            )));
                        }
                    }
                    l.clone()
                }
            };
            let trials = Trials {
                scene: si,
                labels: &labels,
                firsts: None,
                modes: &self.modes,
            };
            self.push_trials(&mut out, &trials, scene_names, subject_ids);
            selections.push(labels);
        }
        if self.change_of_mind.is_some() {
            for (si, labels) in selections.iter().enumerate() {
                let modes = self
                    .change_of_mind
                    .as_ref()
                    .and_then(|c| c.modes.clone())
                    .unwrap_or_else(|| self.modes.clone());
                let firsts = next_object_targets(labels).map_err(|message| {
                    StudyError::from(TomlError::invalid(
                        0,
                        "change_of_mind.first",
                        format!(
                            "scene `{}`: {message}",
                            self.scenes.get(si).map_or("?", |s| s.as_str())
                        ),
                    ))
                })?;
                let trials = Trials {
                    scene: si,
                    labels,
                    firsts: Some(&firsts),
                    modes: &modes,
                };
                self.push_trials(&mut out, &trials, scene_names, subject_ids);
            }
        }
        Ok(out)
    }

    /// Appends the trials of `trials` in (subject, target, mode, repetition) order.
    fn push_trials(
        &self,
        out: &mut Vec<TrialSpec>,
        trials: &Trials,
        scene_names: &[String],
        subject_ids: &[String],
    ) {
        let si = trials.scene;
        for subject in 0..self.subjects.len() {
            for (i, target) in trials.labels.iter().enumerate() {
                let first = trials.firsts.and_then(|f| f.get(i));
                for &mode in trials.modes {
                    for repetition in 0..self.repetitions {
                        let id = out.len() as u64;
                        let person = Person {
                            scene: scene_names
                                .get(si)
                                .or(self.scenes.get(si))
                                .map_or("", |s| s.as_str()),
                            subject: subject_ids
                                .get(subject)
                                .or(self.subjects.get(subject))
                                .map_or("", |s| s.as_str()),
                            target,
                            first_target: first.map(String::as_str),
                            repetition,
                        };
                        out.push(TrialSpec {
                            id,
                            scene: si,
                            subject,
                            target: target.clone(),
                            mode,
                            repetition,
                            seed: person_seed(self.seed, &person),
                            first_target: first.cloned(),
                        });
                    }
                }
            }
        }
    }
}

/// One scene's block of a plan: its targets, each one's first target if the person changes
/// their mind, and the modes.
struct Trials<'a> {
    scene: usize,
    labels: &'a [String],
    firsts: Option<&'a [String]>,
    modes: &'a [Mode],
}

/// One trial of a study.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct TrialSpec {
    /// Position in the plan, from 0.
    pub id: u64,
    /// Index into the study's scenes.
    pub scene: usize,
    /// Index into the study's subjects.
    pub subject: usize,
    /// The target label, `C2/top`.
    pub target: String,
    /// The mode.
    pub mode: Mode,
    /// The repetition, from 0.
    pub repetition: u32,
    /// The trial's seed: the simulated person's ([`person_seed`]), the same in every mode.
    pub seed: u64,
    /// In a trial with a change of mind ([`ChangeOfMind`]), the target the person heads for
    /// first.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_target: Option<String>,
}

/// [`super::ONE_GRASP_PER_OBJECT`] over a scene's target labels (`object/grasp`, objects in order, each
/// object's grasps together).
fn one_grasp_per_object(labels: &[String]) -> Vec<String> {
    let object_of = |l: &String| l.split('/').next().unwrap_or_default().to_string();
    let mut objects: Vec<(String, Vec<String>)> = Vec::new();
    for l in labels {
        let o = object_of(l);
        match objects.last_mut() {
            Some((last, grasps)) if *last == o => grasps.push(l.clone()),
            _ => objects.push((o, vec![l.clone()])),
        }
    }
    objects
        .iter()
        .enumerate()
        .filter_map(|(j, (_, grasps))| grasps.get(j % grasps.len().max(1)).cloned())
        .collect()
}
