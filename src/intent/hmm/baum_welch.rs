//! Baum-Welch (EM) re-estimation of a model from several sequences, for any emission model
//! that can be re-estimated ([`Reestimate`]).

use std::borrow::Borrow;

use super::reestimate::normalised_rows;
use super::{Categorical, Hmm, HmmError, Location, Reestimate};

/// Settings of [`baum_welch`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaumWelchConfig {
    /// The largest number of EM iterations (E-step then M-step).
    pub max_iter: usize,
    /// Stop after an iteration whose log-likelihood improved on the previous one's by less than
    /// this (hmmlearn's `tol`); `0` runs until the likelihood stops increasing or `max_iter`.
    pub tol: f64,
    /// Re-estimate the initial distribution.
    pub update_startprob: bool,
    /// Re-estimate the transition matrix.
    pub update_transmat: bool,
    /// Re-estimate the emission parameters (the emission matrix, or the rates).
    pub update_emissionprob: bool,
}

impl Default for BaumWelchConfig {
    fn default() -> Self {
        Self {
            max_iter: 100,
            tol: 1e-6,
            update_startprob: true,
            update_transmat: true,
            update_emissionprob: true,
        }
    }
}

/// The result of [`baum_welch`].
#[derive(Debug, Clone, PartialEq)]
pub struct BaumWelchFit<E = Categorical> {
    /// The model after the last M-step.
    pub model: Hmm<E>,
    /// `history[i]` is the total log-likelihood of all sequences under the parameters after `i`
    /// M-steps (hmmlearn's `monitor_.history`): `history[0]` belongs to the starting model, and
    /// the final model's log-likelihood is not in it.
    pub history: Vec<f64>,
    /// Whether EM stopped because the improvement fell below `tol` (rather than at `max_iter`).
    pub converged: bool,
}

struct Counts<C> {
    start: Vec<f64>,
    trans: Vec<f64>,
    emission: C,
}

/// One E-step: expected counts and the total log-likelihood.
fn e_step<E, O, S>(model: &Hmm<E>, sequences: &[S]) -> Result<(Counts<E::Counts>, f64), HmmError>
where
    E: Reestimate,
    O: Borrow<E::Obs>,
    S: AsRef<[O]>,
{
    let k = model.n_states;
    let mut counts = Counts {
        start: vec![0.0; k],
        trans: vec![0.0; k * k],
        emission: model.emission.zero_counts(),
    };
    let mut total = 0.0;
    for (index, seq) in sequences.iter().enumerate() {
        let seq = seq.as_ref();
        let in_seq = |error| HmmError::InSequence {
            index,
            error: Box::new(error),
        };
        let table = model.table(seq).map_err(in_seq)?;
        let fwd = model.forward_pass(&table).map_err(in_seq)?;
        let beta = model.backward_pass(&table, &fwd.log_c);
        total += fwd.log_c.iter().sum::<f64>();
        let gamma = model.gammas(&fwd, &beta);
        if let Some(g0) = gamma.first() {
            counts.start.iter_mut().zip(g0).for_each(|(c, g)| *c += g);
        }
        for (obs, g) in seq.iter().zip(&gamma) {
            model
                .emission
                .accumulate(&mut counts.emission, obs.borrow(), g);
        }
        // xi_t(i, j) = alpha^_t(i) A(i, j) b_{t+1}(j) beta^_{t+1}(j) / c_{t+1}
        for t in 0..table.len().saturating_sub(1) {
            let la = &fwd.log_alpha[t * k..(t + 1) * k];
            let lb = &beta[(t + 1) * k..(t + 2) * k];
            let em = table.row(t + 1);
            let c = fwd.log_c[t + 1];
            for ((&a, log_row), count_row) in la
                .iter()
                .zip(model.log_trans.chunks_exact(k))
                .zip(counts.trans.chunks_exact_mut(k))
            {
                for (((n, &lt), &e), &b) in count_row.iter_mut().zip(log_row).zip(em).zip(lb) {
                    *n += (a + lt + e + b - c).exp();
                }
            }
        }
    }
    Ok((counts, total))
}

/// Baum-Welch (EM) re-estimation of an HMM's initial distribution, transition matrix and
/// emission parameters from several sequences, trained jointly (plain maximum likelihood, no
/// priors), as hmmlearn's `fit` with `init_params=""`:
/// - startprob: the sum over sequences of `gamma_0`, normalised;
/// - transmat: the sum over sequences and `t` of `xi_t`, normalised per row (a length-1 sequence
///   adds nothing);
/// - emissions: [`Reestimate`] from the posteriors `gamma_t` (a categorical emission matrix:
///   the sum of `gamma_t(s)` over the `t` where `x_t = k`, normalised per row; exponential and
///   truncated-exponential rates: the posterior-weighted rate MLE per state and dimension, over
///   the ticks where that dimension is present).
///
/// A row with no expected counts (a state never visited, or never left) keeps its old values;
/// zero probabilities stay zero. Each iteration is an E-step (whose total log-likelihood is
/// appended to the history) followed by an M-step, and EM stops after the iteration whose
/// log-likelihood gained less than `tol` on the one before, or after `max_iter` iterations (the
/// M-step of the last iteration is always made, as in hmmlearn); see [`BaumWelchFit::history`].
pub fn baum_welch<E, O, S>(
    start: &Hmm<E>,
    sequences: &[S],
    config: &BaumWelchConfig,
) -> Result<BaumWelchFit<E>, HmmError>
where
    E: Reestimate + Clone,
    O: Borrow<E::Obs>,
    S: AsRef<[O]>,
{
    if config.tol.is_nan() {
        return Err(HmmError::InvalidParameter {
            at: Location::field("tol"),
            value: config.tol,
            expected: "a number (not NaN)",
        });
    }
    if sequences.is_empty() {
        return Err(HmmError::NoSequences);
    }
    let k = start.n_states;
    let mut model = start.clone();
    let mut history = Vec::with_capacity(config.max_iter);
    let mut converged = false;
    for _ in 0..config.max_iter {
        let (counts, total) = e_step(&model, sequences)?;
        let startprob = if config.update_startprob {
            normalised_rows(&counts.start, &model.startprob, k)
                .pop()
                .unwrap_or_else(|| model.startprob.clone())
        } else {
            model.startprob.clone()
        };
        let transmat = if config.update_transmat {
            normalised_rows(&counts.trans, &model.transmat, k)
        } else {
            model.transmat()
        };
        let emission = if config.update_emissionprob {
            model.emission.reestimate(&counts.emission)?
        } else {
            model.emission.clone()
        };
        model = Hmm::new(&startprob, &transmat, emission)?;
        history.push(total);
        if let [.., previous, last] = history[..] {
            if last - previous < config.tol {
                converged = true;
                break;
            }
        }
    }
    Ok(BaumWelchFit {
        model,
        history,
        converged,
    })
}
