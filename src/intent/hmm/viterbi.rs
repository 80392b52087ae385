//! The batch Viterbi algorithm: the most probable state path of a sequence.

use std::borrow::Borrow;

use super::model::Table;
use super::recursion::{first_argmax, viterbi_first, viterbi_next};
use super::{Emission, Hmm, HmmError};

/// The most probable state path of a sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct ViterbiPath {
    /// The states, one per observation.
    pub states: Vec<usize>,
    /// The joint log-probability of the path and the observations, `max_z ln P(x, z)`.
    pub log_prob: f64,
}

impl<E: Emission> Hmm<E> {
    /// The Viterbi recursion over a table of log-emissions, then the path traced back.
    pub(super) fn viterbi_table(&self, table: &Table) -> Result<ViterbiPath, HmmError> {
        let (k, n) = (self.n_states, table.len());
        let mut cur = vec![0.0; k];
        let mut next = vec![0.0; k];
        let mut back = vec![0usize; n * k];
        let mut offset = viterbi_first(&self.log_start, table.row(0), &mut cur);
        if offset == f64::NEG_INFINITY {
            return Err(HmmError::ZeroProbability { t: 0 });
        }
        for t in 1..n {
            let shift = viterbi_next(
                &self.log_trans,
                &cur,
                table.row(t),
                &mut next,
                Some(&mut back[t * k..(t + 1) * k]),
            );
            if shift == f64::NEG_INFINITY {
                return Err(HmmError::ZeroProbability { t });
            }
            offset += shift;
            std::mem::swap(&mut cur, &mut next);
        }
        let last = first_argmax(&cur);
        let mut states = vec![last; n];
        for t in (1..n).rev() {
            states[t - 1] = back[t * k + states[t]];
        }
        Ok(ViterbiPath {
            states,
            log_prob: offset + cur[last],
        })
    }

    /// The Viterbi algorithm: the most probable state path and its joint log-probability
    /// `max_z ln P(x, z)`. Ties go as in hmmlearn: the final state is the first maximising
    /// index, each back-pointer the last.
    pub fn viterbi<O: Borrow<E::Obs>>(&self, seq: &[O]) -> Result<ViterbiPath, HmmError> {
        let table = self.table(seq)?;
        self.viterbi_table(&table)
    }
}
