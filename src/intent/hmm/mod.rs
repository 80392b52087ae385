//! A general hidden Markov model, in log space throughout, with any number of states.
//!
//! A model is an initial distribution `pi`, a transition matrix `A` (row `i` is
//! `P(z_{t+1} = . | z_t = i)`) and an emission model behind the [`Emission`] trait. Sequences
//! are slices of observations; the algorithms are
//! - [`Hmm::log_likelihood`]: the forward algorithm, `ln P(x_1..T)`;
//! - [`Hmm::posteriors`]: forward-backward, `P(z_t = s | x_1..T)`;
//! - [`Hmm::viterbi`]: the most probable state path and its **joint** log-probability
//!   `max_z ln P(x, z)` (not the conditional `ln P(z | x)`);
//! - [`OnlineForward`]: the forward filter, one observation at a time, with optional forgetting
//!   or a sliding window;
//! - [`OnlineViterbi`]: the current best end state, one observation at a time;
//! - [`baum_welch`]: EM re-estimation of a model from several sequences, for every emission
//!   model that implements [`Reestimate`] ([`Categorical`], [`Exponential`],
//!   [`TruncatedExponential`], [`BandedTruncatedExponential`]).
//!
//! # Numerics
//! Every probability is handled as its natural logarithm. The forward recursion keeps the
//! filtered distribution normalised (`ln P(z_t | x_1..t)`) and accumulates the one-step
//! predictive log-likelihoods `ln c_t = ln P(x_t | x_1..t-1)`, so `ln P(x_1..T) = sum_t ln c_t`
//! and nothing underflows however long the sequence. Sums of probabilities are log-sum-exp
//! with the largest term factored out. Viterbi scores are shifted by their maximum each step and
//! the shifts accumulated, for the same reason. The batch and the online versions share the
//! per-step code, so an online run reproduces the batch numbers bit for bit.
//!
//! # Zero probabilities
//! Zero entries of `pi`, `A` or a categorical emission matrix are allowed (their logarithm is
//! `-inf`). A sequence that is impossible under the model has log-likelihood `-inf`; the
//! posteriors and the Viterbi path of such a sequence are undefined, and those functions return
//! [`HmmError::ZeroProbability`] naming the first impossible observation.
//!
//! # Missing observations
//! Per-dimension emission models ([`PerDimension`]: [`Exponential`],
//! [`TruncatedExponential`]) read a NaN value as a missing dimension: it contributes `ln 1 = 0`
//! to every state's log-likelihood that tick, exactly as if the dimension were not in the
//! model, and nothing to that dimension's rate in a Baum-Welch update.
//!
//! # Files
//! - `error.rs`: [`HmmError`], [`ObservationError`] and [`Location`];
//! - `params.rs`: the checks of probability rows, matrices and rates, and their flat storage;
//! - `emission.rs`: the [`Emission`] and [`PerDimension`] traits and [`fill_log_emissions`],
//!   the check and log-emission fill of one observation that every algorithm uses;
//! - `categorical.rs`, `exponential.rs`, `truncated_exponential.rs`: the emission models;
//! - `banded.rs`: [`BandedTruncatedExponential`], truncated exponentials whose rates depend
//!   on a band every state is in on each tick (a covariate the observation carries);
//! - `model.rs`: [`Hmm`], its parameters and the log-emissions of a whole sequence;
//! - `recursion.rs`: the per-step forward and Viterbi recursions;
//! - `forward_backward.rs`: the batch forward and backward algorithms;
//! - `viterbi.rs`: the batch Viterbi algorithm;
//! - `online.rs`: [`OnlineForward`] with its [`Memory`], and [`OnlineViterbi`];
//! - `reestimate.rs`: [`Reestimate`], the emission models' M-steps;
//! - `baum_welch.rs`: [`baum_welch`].

mod banded;
mod baum_welch;
mod categorical;
mod emission;
mod error;
mod exponential;
mod forward_backward;
mod model;
mod online;
mod params;
mod recursion;
mod reestimate;
mod truncated_exponential;
mod viterbi;

pub use banded::{BandedObservation, BandedTruncatedExponential};
pub use baum_welch::{baum_welch, BaumWelchConfig, BaumWelchFit};
pub use categorical::Categorical;
pub use emission::{fill_log_emissions, Emission, PerDimension};
pub use error::{HmmError, Location, ObservationError};
pub use exponential::Exponential;
pub use forward_backward::Evaluation;
pub use model::Hmm;
pub use online::{lazy_log_trans, LazyChain, Memory, OnlineForward, OnlineViterbi};
pub use params::ROW_SUM_TOLERANCE;
pub use reestimate::{DimensionCounts, Reestimate};
pub use truncated_exponential::{truncated_exponential_log_normaliser, TruncatedExponential};
pub use viterbi::ViterbiPath;
