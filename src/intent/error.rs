//! Errors of the recognisers, their features, training and model files.

use super::{HmmError, TrainError};

/// What can go wrong setting up a recogniser, training one, or reading a model file.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum IntentError {
    /// A setting is out of range.
    #[error("`{field}` = {value}: expected {expected}")]
    InvalidConfig {
        /// The setting's name.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// The scene's targets are not grouped by object and numbered by grasp from 0.
    #[error("target {index} ({label}) is out of order: targets must come object by object, grasps numbered from 0")]
    TargetOrder {
        /// The target's position in the list.
        index: usize,
        /// Its label.
        label: String,
    },
    /// The scene has no targets.
    #[error("the scene has no grasp targets")]
    NoTargets,
    /// An object's shape class has no model in the model file.
    #[error("object {object} is a {class}, but the model file has no {class} model (it has: {})", available.join(", "))]
    MissingModel {
        /// The object's label.
        object: String,
        /// Its shape class.
        class: &'static str,
        /// The classes the file has.
        available: Vec<&'static str>,
    },
    /// A model's grasps are not the scene's grasps of that shape class.
    #[error(
        "{class} grasps do not match: the model file has [{}], object {object} in the scene has [{}]",
        model.join(", "), scene.join(", ")
    )]
    GraspMismatch {
        /// The shape class.
        class: &'static str,
        /// The scene object whose grasps differ.
        object: String,
        /// The grasp names in the model file, in state order.
        model: Vec<String>,
        /// The object's grasp names, in scene order.
        scene: Vec<String>,
    },
    /// A model file of another format version.
    #[error("model file format version {found}; this program reads version {expected}")]
    FormatVersion {
        /// The version in the file.
        found: u64,
        /// The version this program reads.
        expected: u64,
    },
    /// A model file that is not valid JSON or does not have the model file's fields.
    #[error("model file, line {line}, column {column}: {message}")]
    ModelSyntax {
        /// The 1-based line.
        line: usize,
        /// The 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A shape class's model parameters are invalid.
    #[error("{class} model: {error}")]
    Model {
        /// The shape class.
        class: &'static str,
        /// What is wrong.
        #[source]
        error: HmmError,
    },
    /// A shape class's model has a number of grasps and phases that does not fit its parameters.
    #[error("{class} model: {grasps} grasp names and {phases} phases need grasps x phases rows of rates (at least one grasp), got {rows}")]
    GraspCount {
        /// The shape class.
        class: &'static str,
        /// The number of rows of rates.
        rows: usize,
        /// The number of grasp names.
        grasps: usize,
        /// The number of phases (1 for none).
        phases: usize,
    },
    /// A demonstration's phase labels do not fit it.
    #[error("demonstration {sequence}: {what}")]
    PhaseLabels {
        /// The demonstration (0-based).
        sequence: usize,
        /// What is wrong.
        what: String,
    },
    /// A demonstration's observation has the wrong number of values.
    #[error("demonstration {sequence}, tick {tick}: expected {expected} values (2 per grasp), got {got}")]
    ObservationLength {
        /// The demonstration (0-based).
        sequence: usize,
        /// The tick (0-based).
        tick: usize,
        /// `2 K` for `K` grasps.
        expected: usize,
        /// The number given.
        got: usize,
    },
    /// A demonstration is labelled with a grasp the shape does not have.
    #[error(
        "demonstration {sequence} is labelled grasp {grasp}, but the shape has {n_grasps} grasps"
    )]
    GraspOutOfRange {
        /// The demonstration (0-based).
        sequence: usize,
        /// Its label.
        grasp: usize,
        /// The shape's number of grasps.
        n_grasps: usize,
    },
    /// A rate could not be estimated.
    #[error("{class} model, state {state} ({grasp}), dimension {dim}: {error}")]
    Train {
        /// The shape class.
        class: &'static str,
        /// The state (the grasp index).
        state: usize,
        /// The grasp's name.
        grasp: String,
        /// The observation dimension.
        dim: usize,
        /// What went wrong.
        #[source]
        error: TrainError,
    },
    /// Baum-Welch refinement of a shape model failed.
    #[error("{class} model, Baum-Welch from the label-based model: {error}")]
    Refine {
        /// The shape class.
        class: &'static str,
        /// What went wrong.
        #[source]
        error: HmmError,
    },
    /// A recogniser was given an observation for a different number of targets than its
    /// scene has.
    #[error(
        "the {recognizer} recogniser: an observation of {got} targets, the scene has {expected}"
    )]
    ObservationTargets {
        /// The recogniser's name.
        recognizer: &'static str,
        /// The scene's number of targets.
        expected: usize,
        /// The observation's.
        got: usize,
    },
    /// A training parameter is invalid.
    #[error("{class} model: {error}")]
    TrainParameter {
        /// The shape class.
        class: &'static str,
        /// What went wrong.
        #[source]
        error: TrainError,
    },
}
