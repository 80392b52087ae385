//! The categorical emission model: a symbol per observation.

use super::params::{check_probabilities, check_shape, flat_get, flatten, rows_of};
use super::{Emission, HmmError, Location, ObservationError};

/// A categorical emission model: state `s` emits symbol `k` with probability `B[s][k]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Categorical {
    n_states: usize,
    pub(super) n_symbols: usize,
    pub(super) prob: Vec<f64>,
    log_prob: Vec<f64>,
}

impl Categorical {
    /// A model from its emission matrix, one row per state, one column per symbol; every row is
    /// a probability distribution (non-negative, summing to 1 within [`ROW_SUM_TOLERANCE`](super::ROW_SUM_TOLERANCE)).
    pub fn new<R: AsRef<[f64]>>(emissionprob: &[R]) -> Result<Self, HmmError> {
        let n_symbols = check_shape("emissionprob", emissionprob, None, "symbol")?;
        for (i, row) in emissionprob.iter().enumerate() {
            check_probabilities(Location::field("emissionprob").child(i), row.as_ref())?;
        }
        let prob = flatten(emissionprob);
        let log_prob = prob.iter().map(|p| p.ln()).collect();
        Ok(Self {
            n_states: emissionprob.len(),
            n_symbols,
            prob,
            log_prob,
        })
    }

    /// The number of symbols.
    pub fn n_symbols(&self) -> usize {
        self.n_symbols
    }

    /// `P(symbol | state)`; 0 for an unknown state or symbol.
    pub fn probability(&self, state: usize, symbol: usize) -> f64 {
        flat_get(&self.prob, state, self.n_symbols, symbol).unwrap_or(0.0)
    }

    /// The emission matrix, one row per state.
    pub fn emissionprob(&self) -> Vec<Vec<f64>> {
        rows_of(&self.prob, self.n_symbols)
    }
}

impl Emission for Categorical {
    type Obs = usize;

    fn n_states(&self) -> usize {
        self.n_states
    }

    fn log_likelihood(&self, state: usize, obs: &usize) -> f64 {
        flat_get(&self.log_prob, state, self.n_symbols, *obs).unwrap_or(f64::NEG_INFINITY)
    }

    fn check_observation(&self, obs: &usize) -> Result<(), ObservationError> {
        if *obs < self.n_symbols {
            Ok(())
        } else {
            Err(ObservationError::SymbolOutOfRange {
                symbol: *obs,
                n_symbols: self.n_symbols,
            })
        }
    }

    fn parameter_name(&self) -> &'static str {
        "emissionprob"
    }
}
