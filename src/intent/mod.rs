//! Intention recognition (SPEC section 7): a generic hidden Markov model in log space.
//!
//! - [`hmm`]: the model ([`Hmm`]) with pluggable emissions ([`Categorical`], [`Exponential`],
//!   [`TruncatedExponential`]), forward, forward-backward posteriors, Viterbi, the online
//!   forward filter ([`OnlineForward`]) and online Viterbi ([`OnlineViterbi`]), and Baum-Welch
//!   re-estimation of a categorical model ([`baum_welch`]).
//!
//! Nothing here reads files: callers parse their inputs and hand over slices.

pub mod hmm;

pub use hmm::{
    baum_welch, truncated_exponential_log_normaliser, BaumWelchConfig, BaumWelchFit, Categorical,
    Emission, Evaluation, Exponential, Hmm, HmmError, Location, Memory, ObservationError,
    OnlineForward, OnlineViterbi, PerDimension, TruncatedExponential, ViterbiPath,
    ROW_SUM_TOLERANCE,
};
