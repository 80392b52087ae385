//! Truncated exponential densities whose rates depend on a band each state is in on each tick:
//! an HMM with emissions conditioned on a known covariate.
//!
//! State `s` in band `b` emits by the row `b K + s` of a [`TruncatedExponential`] with `B K`
//! rows (`K` states, `B` bands). The band of every state is part of the observation
//! ([`BandedObservation::bands`]), not a hidden variable: the shape models use it for the
//! distance from the tool to each state's grasp (the approach, or the fine phase within a few
//! centimetres), which the recogniser knows. With one band this is the plain model.

use super::emission::PerDimension;
use super::reestimate::{DimensionCounts, Reestimate};
use super::{Emission, HmmError, Location, ObservationError, TruncatedExponential};

/// One tick: the feature values (NaN where missing) and the band of every state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BandedObservation {
    /// The `D` values.
    pub values: Vec<f64>,
    /// One band index per state, each below the model's number of bands.
    pub bands: Vec<usize>,
}

impl BandedObservation {
    /// An observation whose every one of `n_states` states is in band 0.
    pub fn in_band_zero(values: Vec<f64>, n_states: usize) -> Self {
        Self {
            values,
            bands: vec![0; n_states],
        }
    }
}

/// Truncated exponential densities per dimension with one set of rates per state and band.
#[derive(Debug, Clone, PartialEq)]
pub struct BandedTruncatedExponential {
    n_states: usize,
    n_bands: usize,
    rows: TruncatedExponential,
}

impl BandedTruncatedExponential {
    /// A model of `n_states` states from `B n_states` rows of rates (row `b n_states + s`:
    /// state `s` in band `b`) on `[0, upper]`.
    pub fn new<R: AsRef<[f64]>>(
        rates: &[R],
        n_states: usize,
        upper: f64,
    ) -> Result<Self, HmmError> {
        if n_states == 0 || rates.is_empty() || !rates.len().is_multiple_of(n_states) {
            return Err(HmmError::InvalidParameter {
                at: Location::field("rates"),
                value: rates.len() as f64,
                expected: "rows: a whole number of bands times the number of states",
            });
        }
        Ok(Self {
            n_states,
            n_bands: rates.len() / n_states,
            rows: TruncatedExponential::new(rates, upper)?,
        })
    }

    /// The model with one band.
    pub fn single(rows: TruncatedExponential) -> Self {
        Self {
            n_states: rows.n_states(),
            n_bands: 1,
            rows,
        }
    }

    /// The number of bands.
    pub fn n_bands(&self) -> usize {
        self.n_bands
    }

    /// Every row's rates: `B K` rows of `D`.
    pub fn rates(&self) -> Vec<Vec<f64>> {
        self.rows.rates()
    }

    /// The upper end of the support.
    pub fn upper(&self) -> f64 {
        self.rows.upper()
    }

    /// The rows as one truncated-exponential model of `B K` states.
    pub fn rows(&self) -> &TruncatedExponential {
        &self.rows
    }

    /// The log-likelihood of `values` for state `state` in band `band`.
    pub fn log_likelihood_in_band(&self, state: usize, band: usize, values: &[f64]) -> f64 {
        if state >= self.n_states || band >= self.n_bands {
            return f64::NEG_INFINITY;
        }
        self.rows
            .log_likelihood(band * self.n_states + state, values)
    }

    /// The number of dimensions of the values.
    pub fn n_dims(&self) -> usize {
        PerDimension::n_dims(&self.rows)
    }
}

impl Emission for BandedTruncatedExponential {
    type Obs = BandedObservation;

    fn n_states(&self) -> usize {
        self.n_states
    }

    fn log_likelihood(&self, state: usize, obs: &BandedObservation) -> f64 {
        match obs.bands.get(state) {
            Some(&band) => self.log_likelihood_in_band(state, band, &obs.values),
            None => f64::NEG_INFINITY,
        }
    }

    fn fill_log_likelihoods(&self, obs: &BandedObservation, out: &mut [f64]) {
        for (s, slot) in out.iter_mut().enumerate() {
            *slot = match obs.bands.get(s) {
                Some(&band) if s < self.n_states && band < self.n_bands => self
                    .rows
                    .row_log_likelihood_checked(band * self.n_states + s, &obs.values),
                _ => f64::NEG_INFINITY,
            };
        }
    }

    fn check_observation(&self, obs: &BandedObservation) -> Result<(), ObservationError> {
        self.rows.check_observation(&obs.values)?;
        if obs.bands.len() != self.n_states {
            return Err(ObservationError::Length {
                expected: self.n_states,
                got: obs.bands.len(),
            });
        }
        if let Some(&band) = obs.bands.iter().find(|&&b| b >= self.n_bands) {
            return Err(ObservationError::SymbolOutOfRange {
                symbol: band,
                n_symbols: self.n_bands,
            });
        }
        Ok(())
    }

    fn parameter_name(&self) -> &'static str {
        "rates"
    }
}

impl Reestimate for BandedTruncatedExponential {
    type Counts = DimensionCounts;

    fn zero_counts(&self) -> DimensionCounts {
        self.rows.zero_counts()
    }

    /// State `s`'s posterior goes to its row in the band it was in on this tick.
    fn accumulate(&self, counts: &mut DimensionCounts, obs: &BandedObservation, gamma: &[f64]) {
        let mut rows = vec![0.0; self.n_bands * self.n_states];
        for (s, (&g, &band)) in gamma.iter().zip(&obs.bands).enumerate() {
            if let Some(slot) = rows.get_mut(band * self.n_states + s) {
                *slot = g;
            }
        }
        self.rows.accumulate(counts, &obs.values, &rows);
    }

    /// Every row's weighted rate MLE, as [`TruncatedExponential`]'s; a row no tick was in keeps
    /// its rates.
    fn reestimate(&self, counts: &DimensionCounts) -> Result<Self, HmmError> {
        Ok(Self {
            n_states: self.n_states,
            n_bands: self.n_bands,
            rows: self.rows.reestimate(counts)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_state_filled_at_once_is_each_state_bit_for_bit() {
        // Rates of every sign, values across the support, missing ones, both bands.
        let rates = [
            [1.5, -2.0, 0.0, 7.25],
            [3.0, 4.0, -0.5, 0.125],
            [0.0, 0.5, 9.0, -3.0],
            [5.0, -1.0, 2.5, 1.0],
            [0.3, 0.7, -8.0, 4.0],
            [2.0, 2.0, 2.0, -2.0],
        ];
        let e = BandedTruncatedExponential::new(&rates, 3, 2.0).unwrap();
        let mut seen_finite = 0;
        for k in 0..64u32 {
            let x = |i: u32| {
                let v = f64::from((k * 7 + i * 13) % 41) / 20.0;
                if (k + i).is_multiple_of(5) {
                    f64::NAN
                } else {
                    v
                }
            };
            let obs = BandedObservation {
                values: (0..4).map(x).collect(),
                bands: (0..3).map(|s| ((k >> s) & 1) as usize).collect(),
            };
            e.check_observation(&obs).unwrap();
            let mut all = [0.0; 4];
            e.fill_log_likelihoods(&obs, &mut all);
            for (s, &v) in all.iter().enumerate() {
                assert_eq!(v.to_bits(), e.log_likelihood(s, &obs).to_bits(), "{k} {s}");
                seen_finite += usize::from(v.is_finite());
            }
            // A state beyond the model's is impossible, as log_likelihood says.
            assert_eq!(all[3], f64::NEG_INFINITY);
            let mut plain = [0.0; 6];
            e.rows().fill_log_likelihoods(&obs.values, &mut plain);
            for (row, &v) in plain.iter().enumerate() {
                let want = e.rows().log_likelihood(row, &obs.values);
                assert_eq!(v.to_bits(), want.to_bits(), "{k} row {row}");
            }
        }
        assert_eq!(seen_finite, 64 * 3);
    }

    #[test]
    fn each_state_emits_by_its_band_row() {
        let rates = [[1.0, 2.0], [3.0, 4.0], [0.0, 0.5], [5.0, -1.0]];
        let e = BandedTruncatedExponential::new(&rates, 2, 2.0).unwrap();
        let plain = TruncatedExponential::new(&rates, 2.0).unwrap();
        let obs = BandedObservation {
            values: vec![0.3, f64::NAN],
            bands: vec![1, 0],
        };
        assert_eq!(
            e.log_likelihood(0, &obs),
            plain.log_likelihood(2, &obs.values)
        );
        assert_eq!(
            e.log_likelihood(1, &obs),
            plain.log_likelihood(1, &obs.values)
        );
        let bad = BandedObservation {
            values: vec![0.3, 0.1],
            bands: vec![2, 0],
        };
        assert!(e.check_observation(&bad).is_err());
        assert!(BandedTruncatedExponential::new(&rates[..3], 2, 2.0).is_err());
    }
}
