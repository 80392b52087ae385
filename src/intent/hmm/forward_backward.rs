//! The batch forward and backward recursions: the sequence log-likelihood, the posteriors, and
//! everything of one sequence at once.

use std::borrow::Borrow;

use super::model::Table;
use super::recursion::{forward_first, forward_next_linear, log_sum_exp_by};
use super::{Emission, Hmm, HmmError, ViterbiPath};

/// Everything [`Hmm::evaluate`] computes for one sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// `ln P(x)` (the forward algorithm).
    pub log_likelihood: f64,
    /// The Viterbi path and its joint log-probability.
    pub viterbi: ViterbiPath,
    /// `P(z_t = s | x)`, one row per observation, one column per state.
    pub posteriors: Vec<Vec<f64>>,
}

/// The stored forward pass: normalised `ln P(z_t | x_1..t)` and `ln c_t` per step.
pub(super) struct ForwardPass {
    pub(super) log_alpha: Vec<f64>,
    pub(super) log_c: Vec<f64>,
}

impl<E: Emission> Hmm<E> {
    /// `ln P(x_1..T)` by the forward algorithm, or `-inf` if the sequence is impossible.
    fn forward_log_likelihood(&self, table: &Table) -> f64 {
        let k = self.n_states;
        let mut cur = vec![0.0; k];
        let mut next = vec![0.0; k];
        let mut scratch = vec![0.0; k];
        let mut total = forward_first(&self.log_start, table.row(0), &mut cur);
        for t in 1..table.len() {
            if total == f64::NEG_INFINITY {
                break;
            }
            total += forward_next_linear(
                &self.transmat,
                &self.log_trans,
                &cur,
                table.row(t),
                &mut scratch,
                &mut next,
            );
            std::mem::swap(&mut cur, &mut next);
        }
        total
    }

    pub(super) fn forward_pass(&self, table: &Table) -> Result<ForwardPass, HmmError> {
        let (k, n) = (self.n_states, table.len());
        let mut log_alpha = vec![0.0; n * k];
        let mut log_c = Vec::with_capacity(n);
        let mut scratch = vec![0.0; k];
        let c = forward_first(&self.log_start, table.row(0), &mut log_alpha[..k]);
        log_c.push(c);
        for t in 1..n {
            if log_c[t - 1] == f64::NEG_INFINITY {
                break;
            }
            let (done, rest) = log_alpha.split_at_mut(t * k);
            let c = forward_next_linear(
                &self.transmat,
                &self.log_trans,
                &done[(t - 1) * k..],
                table.row(t),
                &mut scratch,
                &mut rest[..k],
            );
            log_c.push(c);
        }
        if let Some(t) = log_c.iter().position(|&c| c == f64::NEG_INFINITY) {
            return Err(HmmError::ZeroProbability { t });
        }
        Ok(ForwardPass { log_alpha, log_c })
    }

    /// The scaled backward pass: `ln beta_t(i) - sum_{u > t} ln c_u`, from the backward recursion
    /// `beta_t(i) = sum_j A(i, j) b_{t+1}(j) beta_{t+1}(j)`.
    pub(super) fn backward_pass(&self, table: &Table, log_c: &[f64]) -> Vec<f64> {
        let (k, n) = (self.n_states, table.len());
        let mut log_beta = vec![0.0; n * k];
        for t in (0..n.saturating_sub(1)).rev() {
            let (head, tail) = log_beta.split_at_mut((t + 1) * k);
            let next = &tail[..k];
            let em = table.row(t + 1);
            let c = log_c[t + 1];
            for (i, b) in head[t * k..].iter_mut().enumerate() {
                let row = &self.log_trans[i * k..(i + 1) * k];
                *b = log_sum_exp_by(k, |j| row[j] + em[j] + next[j]) - c;
            }
        }
        log_beta
    }

    /// Posteriors from a forward and a backward pass, each row normalised.
    pub(super) fn gammas(&self, fwd: &ForwardPass, log_beta: &[f64]) -> Vec<Vec<f64>> {
        fwd.log_alpha
            .chunks(self.n_states)
            .zip(log_beta.chunks(self.n_states))
            .map(|(a, b)| {
                let mut row: Vec<f64> = a.iter().zip(b).map(|(x, y)| (x + y).exp()).collect();
                let sum: f64 = row.iter().sum();
                if sum > 0.0 {
                    row.iter_mut().for_each(|p| *p /= sum);
                }
                row
            })
            .collect()
    }

    /// `ln P(x_1..T)`, the sequence log-likelihood by the forward algorithm (log-sum-exp
    /// stable); `-inf` if the sequence is impossible under the model.
    pub fn log_likelihood<O: Borrow<E::Obs>>(&self, seq: &[O]) -> Result<f64, HmmError> {
        let table = self.table(seq)?;
        Ok(self.forward_log_likelihood(&table))
    }

    /// `P(z_t = s | x_1..T)` by forward-backward: one row per observation, one column per state,
    /// each row summing to 1.
    pub fn posteriors<O: Borrow<E::Obs>>(&self, seq: &[O]) -> Result<Vec<Vec<f64>>, HmmError> {
        let table = self.table(seq)?;
        let fwd = self.forward_pass(&table)?;
        let beta = self.backward_pass(&table, &fwd.log_c);
        Ok(self.gammas(&fwd, &beta))
    }

    /// Log-likelihood, Viterbi path and posteriors of one sequence, computing the emissions once.
    pub fn evaluate<O: Borrow<E::Obs>>(&self, seq: &[O]) -> Result<Evaluation, HmmError> {
        let table = self.table(seq)?;
        let fwd = self.forward_pass(&table)?;
        let beta = self.backward_pass(&table, &fwd.log_c);
        Ok(Evaluation {
            log_likelihood: fwd.log_c.iter().sum(),
            viterbi: self.viterbi_table(&table)?,
            posteriors: self.gammas(&fwd, &beta),
        })
    }
}
