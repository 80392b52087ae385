//! The study file, the trial plan, seeds and shards, one job a file: the modes (`mode.rs`) and
//! the task (`task.rs`), the study file's schema (`file.rs`) and its parser (`parse.rs`), plan
//! expansion (`expand.rs`), changes of mind (`mind.rs`), seeds and shards (`seeds.rs`).

mod expand;
mod file;
mod mind;
mod mode;
mod parse;
mod seeds;
mod task;

pub use expand::TrialSpec;
pub use file::{OutputSettings, Study, StudyError, TargetSelection, ONE_GRASP_PER_OBJECT};
pub use mind::{next_object_targets, ChangeOfMind, FirstTarget, NextObjectError, NEXT_OBJECT};
pub use mode::{AssistSettings, Mode};
pub use seeds::{fnv1a64, person_seed, splitmix64, Person, Shard};
pub use task::{HoldTimer, TaskCriterion};
