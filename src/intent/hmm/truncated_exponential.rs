//! Independent truncated exponential densities per dimension on `[0, upper]`, and their
//! normalising constant.

use super::emission::{check_per_dimension, per_dimension_log_likelihood};
use super::params::{check_rates, flat_get, flatten, rate_log_density, rows_of};
use super::{Emission, HmmError, Location, ObservationError, PerDimension};

/// `ln(1 - e^{-b})` for `b > 0`, accurate for small and large `b` (Maechler's log1mexp).
fn log1mexp(b: f64) -> f64 {
    if b < std::f64::consts::LN_2 {
        (-(-b).exp_m1()).ln()
    } else {
        (-(-b).exp()).ln_1p()
    }
}

/// The log normalising constant of the truncated exponential on `[0, upper]`:
/// `ln(rate / (1 - exp(-rate upper)))`, continuous through `rate = 0` (where it is
/// `-ln upper`, the uniform density) and valid for negative rates.
///
/// With `a = rate upper` this is `-ln upper + ln(a / (1 - e^{-a}))`; the second term is
/// `a/2 - a^2/24 + a^4/2880` for `|a| < 0.01`, and for `a < 0` it is rewritten with `b = -a`
/// as `ln b - b - ln(1 - e^{-b})` so that nothing overflows.
pub fn truncated_exponential_log_normaliser(rate: f64, upper: f64) -> f64 {
    let a = rate * upper;
    let g = if a.abs() < 1e-2 {
        let a2 = a * a;
        a / 2.0 - a2 / 24.0 + a2 * a2 / 2880.0
    } else if a > 0.0 {
        a.ln() - log1mexp(a)
    } else {
        let b = -a;
        b.ln() - b - log1mexp(b)
    };
    g - upper.ln()
}

/// Independent truncated exponential densities per dimension on `[0, upper]`:
/// `p(x | s) = rate exp(-rate x) / (1 - exp(-rate upper))`.
///
/// Any finite rate is allowed: a positive rate gives a decreasing density (small values
/// likely), a zero rate the uniform density `1 / upper`, and a **negative** rate an increasing
/// density (values near `upper` likely), which is still a proper density on a bounded
/// interval. The normaliser is computed stably for every sign and size of `rate upper`
/// ([`truncated_exponential_log_normaliser`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TruncatedExponential {
    n_states: usize,
    n_dims: usize,
    upper: f64,
    rates: Vec<f64>,
    log_norm: Vec<f64>,
}

impl TruncatedExponential {
    /// A model from its rates (one row per state, one column per dimension; any finite value)
    /// and the upper end of the support, finite and above zero, shared by every dimension.
    pub fn new<R: AsRef<[f64]>>(rates: &[R], upper: f64) -> Result<Self, HmmError> {
        if !(upper.is_finite() && upper > 0.0) {
            return Err(HmmError::InvalidParameter {
                at: Location::field("upper"),
                value: upper,
                expected: "a finite upper bound above zero",
            });
        }
        let n_dims = check_rates(rates, f64::is_finite, "a finite rate")?;
        let rates_flat = flatten(rates);
        let log_norm = rates_flat
            .iter()
            .map(|&r| truncated_exponential_log_normaliser(r, upper))
            .collect();
        Ok(Self {
            n_states: rates.len(),
            n_dims,
            upper,
            rates: rates_flat,
            log_norm,
        })
    }

    /// The upper end of the support.
    pub fn upper(&self) -> f64 {
        self.upper
    }

    /// The rate of `state` in dimension `dim` (NaN if either is unknown).
    pub fn rate(&self, state: usize, dim: usize) -> f64 {
        flat_get(&self.rates, state, self.n_dims, dim).unwrap_or(f64::NAN)
    }

    /// The rates, one row per state.
    pub fn rates(&self) -> Vec<Vec<f64>> {
        rows_of(&self.rates, self.n_dims)
    }

    /// `sum_d ln p_d(x_d | row)` over the present (non-NaN) values, for values that
    /// [`Emission::check_observation`] accepted (one per dimension, each in the support): the
    /// sum [`Emission::log_likelihood`] makes, term by term in the same order, without its
    /// per-value checks. `-inf` for an unknown row.
    #[inline]
    pub(super) fn row_log_likelihood_checked(&self, row: usize, values: &[f64]) -> f64 {
        let d = self.n_dims;
        let span = row.checked_mul(d).and_then(|a| Some(a..a.checked_add(d)?));
        let (Some(rates), Some(norms)) = (
            span.clone().and_then(|r| self.rates.get(r)),
            span.and_then(|r| self.log_norm.get(r)),
        ) else {
            return f64::NEG_INFINITY;
        };
        let mut sum = 0.0;
        for ((&x, &r), &ln) in values.iter().zip(rates).zip(norms) {
            if !x.is_nan() {
                sum += ln - r * x;
            }
        }
        sum
    }
}

impl PerDimension for TruncatedExponential {
    fn n_dims(&self) -> usize {
        self.n_dims
    }

    fn support(&self) -> (f64, f64) {
        (0.0, self.upper)
    }

    /// `ln(rate / (1 - exp(-rate upper))) - rate x` for `0 <= x <= upper`.
    fn log_density(&self, state: usize, dim: usize, x: f64) -> f64 {
        if !(x >= 0.0 && x <= self.upper) {
            return f64::NEG_INFINITY;
        }
        rate_log_density(&self.rates, &self.log_norm, state, self.n_dims, dim, x)
    }
}

impl Emission for TruncatedExponential {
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

    fn fill_log_likelihoods(&self, obs: &[f64], out: &mut [f64]) {
        for (s, slot) in out.iter_mut().enumerate() {
            *slot = self.row_log_likelihood_checked(s, obs);
        }
    }

    fn parameter_name(&self) -> &'static str {
        "rates"
    }
}
