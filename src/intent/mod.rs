//! Intention recognition (SPEC sections 7 and 8): a generic hidden Markov model in log space,
//! the features, the per-shape HMM recogniser and the maximum-projection baseline, training,
//! and model files.
//!
//! - [`hmm`]: the model ([`Hmm`]) with pluggable emissions ([`Categorical`], [`Exponential`],
//!   [`TruncatedExponential`]), forward, forward-backward posteriors, Viterbi, the online
//!   forward filter ([`OnlineForward`]) and online Viterbi ([`OnlineViterbi`]), and Baum-Welch
//!   re-estimation ([`baum_welch`]) of every emission model that implements [`Reestimate`].
//! - [`features`]: reference vectors to every grasp, per-tick cosines and the feature maps.
//! - [`recognizer`]: the [`Recognizer`] trait, [`HmmRecognizer`] and [`MaxProjection`].
//! - [`goal`]: [`GoalInference`], Bayesian goal inference over every target.
//! - [`train`]: closed-form and 1-D maximum-likelihood estimates (exponential and truncated
//!   exponential rates, the self-transition probability), [`train_shape_model`] from labels
//!   and [`refine_shape_model`] by Baum-Welch.
//! - [`model`]: model files ([`ModelBank`]).
//!
//! Nothing here reads files or knows of physics: callers parse their inputs and hand over
//! text, slices and poses.

mod error;
pub mod features;
pub mod goal;
pub mod hmm;
mod kinds;
pub mod model;
pub mod recognizer;
pub mod train;

pub use error::IntentError;
pub use features::{
    Cosines, FeatureConfig, FeatureExtractor, FeatureMap, Observation, TargetLayout,
};
pub use goal::{
    fit_goal_inference, GoalInference, GoalInferenceConfig, GoalInferenceFit, GoalTrace,
    MAX_BETA_PER_M, MAX_FIT_RHO_M_PER_RAD,
};
pub use hmm::{
    baum_welch, fill_log_emissions, lazy_log_trans, truncated_exponential_log_normaliser,
    BandedObservation, BandedTruncatedExponential, BaumWelchConfig, BaumWelchFit, Categorical,
    DimensionCounts, Emission, Evaluation, Exponential, Hmm, HmmError, LazyChain, Location, Memory,
    ObservationError, OnlineForward, OnlineViterbi, PerDimension, Reestimate, TruncatedExponential,
    ViterbiPath, ROW_SUM_TOLERANCE,
};
pub use kinds::{build_recognizers, RecognizerKind, RecognizerSettings};
pub use model::{ModelBank, ModelFile, ShapeModel, ShapeModelFile, MODEL_FORMAT_VERSION};
pub use recognizer::{
    Fairness, HmmRecognizer, HmmRecognizerConfig, MaxProjection, Recognition, Recognizer,
    TargetIndex, MIN_FORGETTING_FACTOR,
};
pub use train::{
    decoded_as_own, exponential_rate_mle, is_own_grasp_approach, keeps_grasps, nearest_states,
    own_grasp_approach, refine_shape_model, self_transition_mle, sticky_transmat,
    train_shape_model, truncated_exponential_mean, truncated_exponential_rate_for_mean,
    truncated_exponential_rate_mle, truncated_exponential_variance, Demonstration, RefineReport,
    RefineStop, SelfTransition, SelfTransitionFit, ShapeFit, TrainError,
};
