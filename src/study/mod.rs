//! Studies: a study file crosses scenes, subjects, targets, modes and repetitions under one
//! seed; the plan lists every trial with its id and seed; shards split the plan for job arrays.

mod builder;
mod files;
mod load;
mod manifest;
pub mod merge;
mod plan;
mod record;
mod runner;
mod scene_state;
pub mod schema;
pub mod training;
pub mod trial;

pub use builder::{InvalidStudy, StudyBuilder};
pub use files::{read_text, relative_to, FileError, FileProblem};
pub use load::{
    load_model, load_subject, LoadError, LoadedScene, LoadedStudy, ModelMismatch, SceneLoadError,
    StudyFileError,
};
pub use manifest::{Manifest, Rerun, SubjectEntry, MANIFEST_FORMAT};
pub use plan::{
    fnv1a64, next_object_targets, person_seed, splitmix64, AssistSettings, ChangeOfMind,
    FirstTarget, HoldTimer, Mode, NextObjectError, OutputSettings, Person, Shard, Study,
    StudyError, TargetSelection, TaskCriterion, TrialSpec, NEXT_OBJECT, ONE_GRASP_PER_OBJECT,
};
pub use record::{
    CsvObserver, ObjectLayout, SceneLayout, TableLayout, TargetLayout, Tick, TrialObserver,
};
pub use runner::{
    write_atomic, ChunkRows, FileSink, Headers, MemorySink, ResultSink, RunError, RunSummary,
    Runner, CHUNK,
};
pub use scene_state::{MovingTargets, SceneState};
pub use schema::{RecognizerStats, TickAnswer, TickRecord, TrialRecord};
