//! The model: its parameters, their checks, and the log-emissions of a whole sequence.

use std::borrow::Borrow;

use super::params::{check_probabilities, flat_index, flatten, rows_of};
use super::{fill_log_emissions, Emission, HmmError, Location};

/// A hidden Markov model: initial distribution, transition matrix and an emission model.
#[derive(Debug, Clone, PartialEq)]
pub struct Hmm<E> {
    pub(super) n_states: usize,
    pub(super) startprob: Vec<f64>,
    pub(super) transmat: Vec<f64>,
    pub(super) log_start: Vec<f64>,
    pub(super) log_trans: Vec<f64>,
    /// `exp(ln A(i, i))`: the diagonal as the lazy chain of a weighted update uses it.
    pub(super) stay: Vec<f64>,
    pub(super) emission: E,
}

/// Log-emissions of a whole sequence, `T x K` row-major.
pub(super) struct Table {
    k: usize,
    values: Vec<f64>,
}

impl Table {
    pub(super) fn len(&self) -> usize {
        self.values.len() / self.k
    }

    pub(super) fn row(&self, t: usize) -> &[f64] {
        &self.values[t * self.k..(t + 1) * self.k]
    }
}

impl<E: Emission> Hmm<E> {
    /// A model from its initial distribution (one entry per state), its transition matrix (row
    /// `i`: the distribution of the next state after state `i`) and its emissions, which must
    /// describe the same number of states. Every probability row must be non-negative and sum to
    /// 1 within [`ROW_SUM_TOLERANCE`](super::ROW_SUM_TOLERANCE).
    pub fn new<R: AsRef<[f64]>>(
        startprob: &[f64],
        transmat: &[R],
        emission: E,
    ) -> Result<Self, HmmError> {
        let k = startprob.len();
        if k == 0 {
            return Err(HmmError::Empty {
                field: "startprob",
                what: "state",
            });
        }
        check_probabilities(Location::field("startprob"), startprob)?;
        if transmat.len() != k {
            return Err(HmmError::WrongLength {
                at: Location::field("transmat"),
                what: "rows",
                expected: k,
                got: transmat.len(),
            });
        }
        for (i, row) in transmat.iter().enumerate() {
            let row = row.as_ref();
            let at = Location::field("transmat").child(i);
            if row.len() != k {
                return Err(HmmError::WrongLength {
                    at,
                    what: "entries",
                    expected: k,
                    got: row.len(),
                });
            }
            check_probabilities(at, row)?;
        }
        if emission.n_states() != k {
            return Err(HmmError::WrongLength {
                at: Location::field(emission.parameter_name()),
                what: "rows",
                expected: k,
                got: emission.n_states(),
            });
        }
        let transmat = flatten(transmat);
        let log_trans: Vec<f64> = transmat.iter().map(|p| p.ln()).collect();
        Ok(Self {
            n_states: k,
            log_start: startprob.iter().map(|p| p.ln()).collect(),
            stay: (0..k).map(|i| log_trans[i * k + i].exp()).collect(),
            log_trans,
            startprob: startprob.to_vec(),
            transmat,
            emission,
        })
    }

    /// The number of hidden states.
    pub fn n_states(&self) -> usize {
        self.n_states
    }

    /// The initial distribution.
    pub fn startprob(&self) -> &[f64] {
        &self.startprob
    }

    /// Row `i` of the transition matrix (empty for an unknown state).
    pub fn transmat_row(&self, i: usize) -> &[f64] {
        let k = self.n_states;
        flat_index(i, k, 0)
            .and_then(|start| self.transmat.get(start..start.checked_add(k)?))
            .unwrap_or(&[])
    }

    /// The transition matrix, one row per state.
    pub fn transmat(&self) -> Vec<Vec<f64>> {
        rows_of(&self.transmat, self.n_states)
    }

    /// The emission model.
    pub fn emission(&self) -> &E {
        &self.emission
    }

    /// Checks every observation of `seq` and computes its log-emissions.
    pub(super) fn table<O: Borrow<E::Obs>>(&self, seq: &[O]) -> Result<Table, HmmError> {
        if seq.is_empty() {
            return Err(HmmError::EmptySequence);
        }
        let k = self.n_states;
        let mut values = vec![0.0; seq.len().saturating_mul(k)];
        for (t, (o, row)) in seq.iter().zip(values.chunks_exact_mut(k)).enumerate() {
            fill_log_emissions(&self.emission, t, o.borrow(), row)?;
        }
        Ok(Table { k, values })
    }
}
