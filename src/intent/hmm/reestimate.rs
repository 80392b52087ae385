//! The emission half of Baum-Welch's M-step: [`Reestimate`], the expected counts an emission
//! model needs from the E-step and its maximum-likelihood update from them, for
//! [`Categorical`], [`Exponential`] and [`TruncatedExponential`].

use super::params::flat_index;
use super::{Categorical, Emission, Exponential, HmmError, Location, TruncatedExponential};
use crate::intent::train::{truncated_exponential_rate_for_mean, TrainError};

/// An emission model that Baum-Welch can re-estimate: it gathers expected counts from each
/// observation weighted by the posteriors `gamma_t(s) = P(z_t = s | x)`, and turns them into
/// the parameters that maximise the expected complete-data log-likelihood (plain maximum
/// likelihood, no priors).
pub trait Reestimate: Emission + Sized {
    /// The expected counts (sufficient statistics) summed over observations.
    type Counts;

    /// Counts of nothing, shaped for this model.
    fn zero_counts(&self) -> Self::Counts;

    /// Adds one observation, `gamma[s]` being the posterior of state `s` at its tick. The
    /// observation has passed [`Emission::check_observation`].
    fn accumulate(&self, counts: &mut Self::Counts, obs: &Self::Obs, gamma: &[f64]);

    /// The re-estimated model. A state (or a state's dimension) with no expected counts keeps
    /// its old parameters; counts with no finite maximum are an error.
    fn reestimate(&self, counts: &Self::Counts) -> Result<Self, HmmError>;
}

impl Reestimate for Categorical {
    /// `n[s][k] = sum_t gamma_t(s) [x_t = k]`, row-major.
    type Counts = Vec<f64>;

    fn zero_counts(&self) -> Vec<f64> {
        vec![0.0; self.prob.len()]
    }

    fn accumulate(&self, counts: &mut Vec<f64>, obs: &usize, gamma: &[f64]) {
        for (i, gi) in gamma.iter().enumerate() {
            if let Some(slot) = flat_index(i, self.n_symbols, *obs).and_then(|j| counts.get_mut(j))
            {
                *slot += gi;
            }
        }
    }

    /// `B[s][k] = n[s][k] / sum_k n[s][k]`; a row with no counts keeps the old row.
    fn reestimate(&self, counts: &Vec<f64>) -> Result<Self, HmmError> {
        Categorical::new(&normalised_rows(counts, &self.prob, self.n_symbols))
    }
}

/// Normalises each row of `counts`; a row with no counts keeps the old row.
pub(super) fn normalised_rows(counts: &[f64], old: &[f64], cols: usize) -> Vec<Vec<f64>> {
    counts
        .chunks(cols.max(1))
        .zip(old.chunks(cols.max(1)))
        .map(|(c, o)| {
            let sum: f64 = c.iter().sum();
            if sum > 0.0 && sum.is_finite() {
                c.iter().map(|x| x / sum).collect()
            } else {
                o.to_vec()
            }
        })
        .collect()
}

/// The weighted counts of a per-dimension model, one entry per (state, dimension), row-major:
/// `weight = sum_t gamma_t(s)` and `weighted_sum = sum_t gamma_t(s) x_{t,d}`, both over the
/// ticks where dimension `d` is present (a NaN value adds nothing).
#[derive(Debug, Clone, PartialEq)]
pub struct DimensionCounts {
    n_dims: usize,
    weight: Vec<f64>,
    weighted_sum: Vec<f64>,
}

impl DimensionCounts {
    fn new(n_states: usize, n_dims: usize) -> Self {
        Self {
            n_dims,
            weight: vec![0.0; n_states * n_dims],
            weighted_sum: vec![0.0; n_states * n_dims],
        }
    }

    fn add(&mut self, obs: &[f64], gamma: &[f64]) {
        let n = self.n_dims.max(1);
        for ((w_row, s_row), &g) in self
            .weight
            .chunks_exact_mut(n)
            .zip(self.weighted_sum.chunks_exact_mut(n))
            .zip(gamma)
        {
            for ((w, s), &x) in w_row.iter_mut().zip(s_row.iter_mut()).zip(obs) {
                if !x.is_nan() {
                    *w += g;
                    *s += g * x;
                }
            }
        }
    }

    /// New rates, one row per state: `rate(weight, weighted_sum)` where the weight is above
    /// zero, the old rate where it is not.
    fn rates(
        &self,
        old: &[Vec<f64>],
        rate: impl Fn(f64, f64) -> Result<f64, (f64, &'static str)>,
    ) -> Result<Vec<Vec<f64>>, HmmError> {
        let n = self.n_dims.max(1);
        old.iter()
            .zip(self.weight.chunks_exact(n))
            .zip(self.weighted_sum.chunks_exact(n))
            .enumerate()
            .map(|(s, ((old_row, w_row), s_row))| {
                old_row
                    .iter()
                    .zip(w_row)
                    .zip(s_row)
                    .enumerate()
                    .map(|(d, ((&old, &w), &sum))| {
                        if !(w > 0.0 && w.is_finite()) {
                            return Ok(old);
                        }
                        rate(w, sum).map_err(|(mean, reason)| HmmError::NoMaximum {
                            at: Location::field("rates").child(s).child(d),
                            mean,
                            reason,
                        })
                    })
                    .collect()
            })
            .collect()
    }
}

/// A per-dimension model whose every (state, dimension) has one rate, fitted from its weighted
/// mean: Baum-Welch re-estimates it by [`DimensionCounts`].
trait RateFromMean: Emission<Obs = [f64]> + super::PerDimension + Sized {
    /// The rates, one row per state.
    fn rate_rows(&self) -> Vec<Vec<f64>>;

    /// The rate whose mean is `mean`, or the mean and why there is none.
    fn rate_for_mean(&self, mean: f64) -> Result<f64, (f64, &'static str)>;

    /// The same model with `rates`.
    fn with_rates(&self, rates: &[Vec<f64>]) -> Result<Self, HmmError>;
}

impl<R: RateFromMean> Reestimate for R {
    type Counts = DimensionCounts;

    fn zero_counts(&self) -> DimensionCounts {
        DimensionCounts::new(self.n_states(), super::PerDimension::n_dims(self))
    }

    fn accumulate(&self, counts: &mut DimensionCounts, obs: &[f64], gamma: &[f64]) {
        counts.add(obs, gamma);
    }

    /// Each rate from its weighted mean `sum_t gamma_t(s) x_{t,d} / sum_t gamma_t(s)` over the
    /// ticks where `d` is present ([`RateFromMean::rate_for_mean`]).
    fn reestimate(&self, counts: &DimensionCounts) -> Result<Self, HmmError> {
        let rates = counts.rates(&self.rate_rows(), |w, sum| {
            let mean = sum / w;
            self.rate_for_mean(mean)
        })?;
        self.with_rates(&rates)
    }
}

impl RateFromMean for Exponential {
    fn rate_rows(&self) -> Vec<Vec<f64>> {
        self.rates()
    }

    /// The weighted exponential rate MLE, `rate[s][d] = sum_t gamma_t(s) / sum_t gamma_t(s)
    /// x_{t,d}` over the ticks where `d` is present (the root of `sum_t gamma_t(s) (1 / rate -
    /// x_{t,d}) = 0`).
    fn rate_for_mean(&self, mean: f64) -> Result<f64, (f64, &'static str)> {
        if mean > 0.0 && mean.is_finite() {
            Ok(1.0 / mean)
        } else {
            Err((
                mean,
                "every value with weight is 0, so the rate would be infinite",
            ))
        }
    }

    fn with_rates(&self, rates: &[Vec<f64>]) -> Result<Self, HmmError> {
        Exponential::new(rates)
    }
}

impl RateFromMean for TruncatedExponential {
    fn rate_rows(&self) -> Vec<Vec<f64>> {
        self.rates()
    }

    /// The weighted truncated-exponential rate MLE on `[0, upper]`: the weighted
    /// log-likelihood `sum_t gamma_t(s) (ln(rate / (1 - e^{-rate upper})) - rate x_{t,d})` is
    /// concave in the rate, and its stationary point is where the model mean
    /// `1/rate - upper / (e^{rate upper} - 1)` equals the weighted mean
    /// `sum_t gamma_t(s) x_{t,d} / sum_t gamma_t(s)` ([`truncated_exponential_rate_for_mean`],
    /// the same root finding as training from labels, where every weight is 0 or 1).
    fn rate_for_mean(&self, mean: f64) -> Result<f64, (f64, &'static str)> {
        truncated_exponential_rate_for_mean(mean, self.upper()).map_err(|e| match e {
            TrainError::DegenerateMean { mean, reason } => (mean, reason),
            _ => (mean, "no finite rate has this mean"),
        })
    }

    fn with_rates(&self, rates: &[Vec<f64>]) -> Result<Self, HmmError> {
        TruncatedExponential::new(rates, self.upper())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dimension_without_weight_keeps_its_rate_and_nan_adds_nothing() {
        let e = Exponential::new(&[[2.0, 3.0], [4.0, 5.0]]).unwrap();
        let mut c = e.zero_counts();
        e.accumulate(&mut c, &[0.5, f64::NAN], &[1.0, 0.0]);
        e.accumulate(&mut c, &[0.25, f64::NAN], &[1.0, 0.0]);
        let r = e.reestimate(&c).unwrap().rates();
        assert_eq!(r, vec![vec![1.0 / 0.375, 3.0], vec![4.0, 5.0]]);
    }

    #[test]
    fn values_all_zero_have_no_maximum() {
        let e = Exponential::new(&[[2.0]]).unwrap();
        let mut c = e.zero_counts();
        e.accumulate(&mut c, &[0.0], &[1.0]);
        assert!(matches!(
            e.reestimate(&c),
            Err(HmmError::NoMaximum { at, .. }) if at.to_string() == "rates[0][0]"
        ));
    }
}
