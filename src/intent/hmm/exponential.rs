//! Independent exponential densities per dimension.

use super::emission::{check_per_dimension, per_dimension_log_likelihood};
use super::params::{check_rates, flat_get, flatten, rate_log_density, rows_of};
use super::{Emission, HmmError, ObservationError, PerDimension};

/// Independent exponential densities per dimension: `p(x_d | s) = rate[s][d] exp(-rate[s][d] x_d)`
/// on `[0, inf)`. Densities can exceed 1, so log-likelihoods can be positive.
#[derive(Debug, Clone, PartialEq)]
pub struct Exponential {
    n_states: usize,
    n_dims: usize,
    rates: Vec<f64>,
    log_rates: Vec<f64>,
}

impl Exponential {
    /// A model from its rates, one row per state, one column per dimension; every rate is finite
    /// and above zero.
    pub fn new<R: AsRef<[f64]>>(rates: &[R]) -> Result<Self, HmmError> {
        let n_dims = check_rates(
            rates,
            |r| r.is_finite() && r > 0.0,
            "a finite rate above zero",
        )?;
        let rates_flat = flatten(rates);
        let log_rates = rates_flat.iter().map(|r| r.ln()).collect();
        Ok(Self {
            n_states: rates.len(),
            n_dims,
            rates: rates_flat,
            log_rates,
        })
    }

    /// The rate of `state` in dimension `dim` (NaN if either is unknown).
    pub fn rate(&self, state: usize, dim: usize) -> f64 {
        flat_get(&self.rates, state, self.n_dims, dim).unwrap_or(f64::NAN)
    }

    /// The rates, one row per state.
    pub fn rates(&self) -> Vec<Vec<f64>> {
        rows_of(&self.rates, self.n_dims)
    }
}

impl PerDimension for Exponential {
    fn n_dims(&self) -> usize {
        self.n_dims
    }

    fn support(&self) -> (f64, f64) {
        (0.0, f64::INFINITY)
    }

    /// `ln rate - rate x` for `x >= 0`.
    fn log_density(&self, state: usize, dim: usize, x: f64) -> f64 {
        if x.is_nan() || x < 0.0 {
            return f64::NEG_INFINITY;
        }
        rate_log_density(&self.rates, &self.log_rates, state, self.n_dims, dim, x)
    }
}

impl Emission for Exponential {
    type Obs = [f64];

    fn n_states(&self) -> usize {
        self.n_states
    }

    fn log_likelihood(&self, state: usize, obs: &[f64]) -> f64 {
        per_dimension_log_likelihood(self, state, obs)
    }

    fn check_observation(&self, obs: &[f64]) -> Result<(), ObservationError> {
        check_per_dimension(self, obs)
    }

    fn parameter_name(&self) -> &'static str {
        "rates"
    }
}
