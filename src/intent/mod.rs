//! Intention recognition (SPEC section 7): a generic hidden Markov model in log space and the
//! maximum-likelihood estimates used to train one.
//!
//! - [`hmm`]: the model ([`Hmm`]) with pluggable emissions ([`Categorical`], [`Exponential`],
//!   [`TruncatedExponential`]), forward, forward-backward posteriors, Viterbi, the online
//!   forward filter ([`OnlineForward`]) and online Viterbi ([`OnlineViterbi`]), and Baum-Welch
//!   re-estimation of a categorical model ([`baum_welch`]).
//! - [`train`]: closed-form and 1-D maximum-likelihood estimates: exponential and truncated
//!   exponential rates, and the self-transition probability from labelled sequences.
//!
//! Nothing here reads files: callers parse their inputs and hand over slices.

pub mod hmm;
pub mod train;

pub use hmm::{
    baum_welch, truncated_exponential_log_normaliser, BaumWelchConfig, BaumWelchFit, Categorical,
    Emission, Evaluation, Exponential, Hmm, HmmError, Location, Memory, ObservationError,
    OnlineForward, OnlineViterbi, PerDimension, TruncatedExponential, ViterbiPath,
    ROW_SUM_TOLERANCE,
};
pub use train::{
    exponential_rate_mle, self_transition_mle, sticky_transmat, truncated_exponential_mean,
    truncated_exponential_rate_for_mean, truncated_exponential_rate_mle,
    truncated_exponential_variance, SelfTransitionFit, TrainError,
};
