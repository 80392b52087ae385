//! The emission-model traits, the checks every observation goes through, and the fill of one
//! observation's per-state log-emissions.

use super::{HmmError, ObservationError};

/// An emission model: the log-likelihood `ln p(x | z = state)` of one observation per state.
///
/// The observation type is unsized so that vectors can be passed as `&[f64]`. A model whose
/// observations are independent per dimension should also implement [`PerDimension`] and read a
/// NaN dimension as missing (contributing 0).
pub trait Emission {
    /// One observation (`usize` for a symbol, `[f64]` for a vector).
    type Obs: ?Sized;

    /// The number of hidden states the model describes.
    fn n_states(&self) -> usize;

    /// `ln p(obs | state)`: a log-probability or log-density, `-inf` where it is zero. Never NaN
    /// for an observation that [`Emission::check_observation`] accepts; for an unknown state it
    /// returns `-inf` (never panics).
    fn log_likelihood(&self, state: usize, obs: &Self::Obs) -> f64;

    /// Checks that an observation fits the model (a symbol in range, a vector of the right length
    /// with values in the support). The algorithms call this before using an observation.
    fn check_observation(&self, obs: &Self::Obs) -> Result<(), ObservationError> {
        let _ = obs;
        Ok(())
    }

    /// The parameter's name for error messages (`emissionprob`, `rates`).
    fn parameter_name(&self) -> &'static str {
        "emission"
    }

    /// Every state's [`Emission::log_likelihood`] of an observation that
    /// [`Emission::check_observation`] accepted, into `out` (one per state; states beyond the
    /// model's get `-inf`). A model may compute them together, to the same bits.
    fn fill_log_likelihoods(&self, obs: &Self::Obs, out: &mut [f64]) {
        for (s, slot) in out.iter_mut().enumerate() {
            *slot = self.log_likelihood(s, obs);
        }
    }
}

/// An emission model that is a product of independent one-dimensional densities.
///
/// A missing dimension (NaN in the observation, or `false` in an explicit mask) contributes
/// `ln 1 = 0`: the observation is scored as if that dimension were not in the model.
pub trait PerDimension {
    /// The number of dimensions of an observation.
    fn n_dims(&self) -> usize;

    /// The support `[lower, upper]` of every dimension's density.
    fn support(&self) -> (f64, f64);

    /// `ln p_d(x | state)` of dimension `dim`; `-inf` outside the support or for an unknown state
    /// or dimension.
    fn log_density(&self, state: usize, dim: usize, x: f64) -> f64;

    /// `sum_d ln p_d(x_d | state)` over the dimensions that are present: `present[d]` is true
    /// and `values[d]` is not NaN. Entries beyond the shorter of the two slices are ignored.
    fn log_likelihood_masked(&self, state: usize, values: &[f64], present: &[bool]) -> f64 {
        let mut sum = 0.0;
        for (d, (&x, &p)) in values.iter().zip(present).enumerate() {
            if p && !x.is_nan() {
                sum += self.log_density(state, d, x);
            }
        }
        sum
    }
}

pub(super) fn per_dimension_log_likelihood<P: PerDimension + ?Sized>(
    p: &P,
    state: usize,
    obs: &[f64],
) -> f64 {
    let mut sum = 0.0;
    for (d, &x) in obs.iter().enumerate() {
        if !x.is_nan() {
            sum += p.log_density(state, d, x);
        }
    }
    sum
}

pub(super) fn check_per_dimension<P: PerDimension + ?Sized>(
    p: &P,
    obs: &[f64],
) -> Result<(), ObservationError> {
    if obs.len() != p.n_dims() {
        return Err(ObservationError::Length {
            expected: p.n_dims(),
            got: obs.len(),
        });
    }
    let (lower, upper) = p.support();
    for (dim, &value) in obs.iter().enumerate() {
        if value.is_nan() {
            continue;
        }
        if !(value.is_finite() && value >= lower && value <= upper) {
            return Err(ObservationError::OutOfSupport {
                dim,
                value,
                lower,
                upper,
            });
        }
    }
    Ok(())
}

pub(super) fn check_log_likelihood(t: usize, state: usize, value: f64) -> Result<(), HmmError> {
    if value.is_nan() || value == f64::INFINITY {
        Err(HmmError::InvalidLogLikelihood { t, state, value })
    } else {
        Ok(())
    }
}

/// Checks observation `t` against `emission` and writes its log-emissions `ln p(obs | s)`, one
/// per state, into `out` (state `s` in `out[s]`; `out` holds one slot per state of the model).
///
/// This is what every algorithm does with an observation before using it: the batch ones for
/// each observation of a sequence, the online ones for each update. Errors:
/// [`HmmError::Observation`] (at index `t`) if the model refuses the observation
/// ([`Emission::check_observation`]), [`HmmError::InvalidLogLikelihood`] if a state's
/// log-likelihood is NaN or `+inf`. After an error `out` may be partly written.
pub fn fill_log_emissions<E: Emission + ?Sized>(
    emission: &E,
    t: usize,
    obs: &E::Obs,
    out: &mut [f64],
) -> Result<(), HmmError> {
    emission
        .check_observation(obs)
        .map_err(|error| HmmError::Observation { t, error })?;
    emission.fill_log_likelihoods(obs, out);
    for (s, &v) in out.iter().enumerate() {
        check_log_likelihood(t, s, v)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::Categorical;
    use super::*;

    #[test]
    fn fills_every_state_and_names_the_observation_it_refuses() {
        let e = Categorical::new(&[[0.5, 0.5], [0.25, 0.75]]).unwrap();
        let mut row = [0.0; 2];
        fill_log_emissions(&e, 3, &1, &mut row).unwrap();
        assert_eq!(row, [0.5f64.ln(), 0.75f64.ln()]);
        assert!(matches!(
            fill_log_emissions(&e, 3, &2, &mut row),
            Err(HmmError::Observation { t: 3, .. })
        ));
    }
}
