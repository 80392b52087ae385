//! The online algorithms, one observation at a time: the forward filter with its memory, and
//! the best end state of the Viterbi path.

use super::emission::check_log_likelihood;
use super::recursion::{
    first_argmax, forward_first, forward_next_linear, viterbi_first, viterbi_next,
};
use super::{fill_log_emissions, Emission, Hmm, HmmError, Location};

/// How much of the past the online forward filter's score remembers.
///
/// The filtered state distribution `P(z_t | x_1..t)` is always the exact one; only the score
/// ([`OnlineForward::log_likelihood`]) changes. With `ln c_u = ln P(x_u | x_1..u-1)` the
/// one-step predictive log-likelihood of observation `u`, the variants score as below. An
/// impossible observation (`ln c_u = -inf`) makes a `Full` or `Forgetting` score `-inf` from
/// then on, and a `Window` score `-inf` until it leaves the window.
///
/// In files: `{"kind": "full"}`, `{"kind": "forgetting", "factor": 0.98}`,
/// `{"kind": "window", "ticks": 50}`.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Memory {
    /// `score_t = sum_{u <= t} ln c_u = ln P(x_1..t)`: the batch forward log-likelihood.
    #[default]
    Full,
    /// `score_t = factor * score_{t-1} + ln c_t = sum_u factor^(t-u) ln c_u`, with `factor` in
    /// `(0, 1]`: an exponentially weighted log-likelihood whose memory is about
    /// `1 / (1 - factor)` ticks. It is not the log-probability of anything, but two models
    /// scored with the same factor compare on their recent fit, so the ranking can change when
    /// the operator changes their mind. `factor = 1` is [`Memory::Full`].
    Forgetting {
        /// The forgetting factor, in `(0, 1]`.
        factor: f64,
    },
    /// `score_t = sum_{u = t-ticks+1}^{t} ln c_u = ln P(x_{t-ticks+1}..x_t | x_1..x_{t-ticks})`:
    /// the log-likelihood of the last `ticks` observations given everything before them, i.e.
    /// `ln P(x_1..t) - ln P(x_1..t-ticks)` (and `ln P(x_1..t)` while `t <= ticks`). Kept as a
    /// running sum over a ring buffer (amortised `O(1)` per update), re-summed exactly once per
    /// `ticks` updates so that rounding does not accumulate.
    ///
    /// The window limits the score only: the filtered state still carries the whole history.
    Window {
        /// The window length in observations, at least 1.
        ticks: usize,
    },
}

/// The forward filter, updated one observation at a time in `O(K^2)` with no allocation.
///
/// It holds no reference to the model: pass the same [`Hmm`] to every update (the number of
/// states is checked). An observation that is impossible in every state makes the running
/// probability zero (`-inf`, recorded by [`OnlineForward::impossible_since`]) and is
/// otherwise treated as missing, so the filter keeps running.
#[derive(Debug, Clone)]
pub struct OnlineForward {
    k: usize,
    memory: Memory,
    filtered: Vec<f64>,
    scratch: Vec<f64>,
    log_em: Vec<f64>,
    /// The lazy chain of a weighted update not given one ([`lazy_log_trans`]).
    chain: LazyChain,
    /// `exp(prev - max prev)` of a forward step.
    probabilities: Vec<f64>,
    ticks: usize,
    total: f64,
    discounted: f64,
    last: f64,
    impossible_since: Option<usize>,
    ring: Vec<f64>,
    ring_len: usize,
    ring_pos: usize,
    ring_sum: f64,
    ring_neg_inf: usize,
}

/// The log transition matrix of the lazy chain that moves by `A` with probability `weight` and
/// stays otherwise, `ln(weight A(i, j) + (1 - weight) [i = j])`, written into `out` (`k x k`,
/// row-major like `log_trans`). Off the diagonal it is `ln weight + ln A(i, j)`; `weight = 0` is
/// the identity. Every row still sums to 1.
pub fn lazy_log_trans(log_trans: &[f64], k: usize, weight: f64, out: &mut [f64]) {
    fill_lazy_log_trans(log_trans, k, weight, |i| log_trans[i * k + i].exp(), out);
}

/// [`lazy_log_trans`] of `hmm` with its diagonal's `exp(ln A(i, i))` taken once, when the
/// model was made: the same bits.
fn lazy_log_trans_of<E>(hmm: &Hmm<E>, weight: f64, out: &mut [f64]) {
    fill_lazy_log_trans(&hmm.log_trans, hmm.n_states, weight, |i| hmm.stay[i], out);
}

/// The lazy chain's matrix in probability space, `weight A(i, j) + (1 - weight) [i = j]`.
fn lazy_trans_of<E>(hmm: &Hmm<E>, weight: f64, out: &mut [f64]) {
    let k = hmm.n_states;
    for (n, (o, &a)) in out.iter_mut().zip(&hmm.transmat).enumerate() {
        *o = if n / k == n % k {
            weight * a + (1.0 - weight)
        } else {
            weight * a
        };
    }
}

/// [`lazy_log_trans`] with `stay(i) = A(i, i)` given.
fn fill_lazy_log_trans(
    log_trans: &[f64],
    k: usize,
    weight: f64,
    stay: impl Fn(usize) -> f64,
    out: &mut [f64],
) {
    let ln_w = weight.ln();
    for i in 0..k {
        for j in 0..k {
            out[i * k + j] = if i == j {
                (weight * stay(i) + (1.0 - weight)).ln()
            } else {
                ln_w + log_trans[i * k + j]
            };
        }
    }
}

/// The lazy chain of one weighted update ([`lazy_log_trans`] of one model and weight),
/// computed once and shared by an object's online filter and decoder
/// ([`OnlineForward::update_lazy`], [`OnlineViterbi::update_lazy`]).
#[derive(Debug, Clone)]
pub struct LazyChain {
    k: usize,
    weight: f64,
    log_trans: Vec<f64>,
    /// The same matrix in probability space, `weight A(i, j) + (1 - weight) [i = j]`.
    trans: Vec<f64>,
}

impl LazyChain {
    /// A chain for models with `n_states` states (a full step until [`LazyChain::set`]).
    pub fn new(n_states: usize) -> Self {
        Self {
            k: n_states,
            weight: 1.0,
            log_trans: vec![0.0; n_states * n_states],
            trans: vec![0.0; n_states * n_states],
        }
    }

    /// The lazy chain of `hmm` for an observation that counts `weight` (in `[0, 1]`); an error
    /// (changing nothing) for a weight outside it or a model of another size.
    pub fn set<E: Emission>(&mut self, hmm: &Hmm<E>, weight: f64) -> Result<(), HmmError> {
        check_weight(weight)?;
        check_states(hmm, self.k, "lazy chain")?;
        self.fill(hmm, weight);
        Ok(())
    }

    /// [`LazyChain::set`] for a weight and model already checked.
    fn fill<E>(&mut self, hmm: &Hmm<E>, weight: f64) {
        if weight != 1.0 {
            lazy_log_trans_of(hmm, weight, &mut self.log_trans);
            lazy_trans_of(hmm, weight, &mut self.trans);
        }
        self.weight = weight;
    }

    /// The weight it was set for.
    pub fn weight(&self) -> f64 {
        self.weight
    }

    fn trans<'a, E>(&'a self, hmm: &'a Hmm<E>) -> &'a [f64] {
        if self.weight == 1.0 {
            &hmm.log_trans
        } else {
            &self.log_trans
        }
    }

    fn linear_trans<'a, E>(&'a self, hmm: &'a Hmm<E>) -> &'a [f64] {
        if self.weight == 1.0 {
            &hmm.transmat
        } else {
            &self.trans
        }
    }
}

/// Refuses an observation weight outside `[0, 1]` (or NaN).
fn check_weight(weight: f64) -> Result<(), HmmError> {
    if (0.0..=1.0).contains(&weight) {
        Ok(())
    } else {
        Err(HmmError::InvalidParameter {
            at: Location::field("observation weight"),
            value: weight,
            expected: "a number in [0, 1]",
        })
    }
}

/// The tempered log-emissions `weight * ln p(x | s)` of a weighted update, in place.
fn temper(log_em: &mut [f64], weight: f64) {
    if weight != 1.0 {
        log_em.iter_mut().for_each(|x| *x *= weight);
    }
}

impl OnlineForward {
    /// A filter for models with `n_states` states and the given memory.
    pub fn new(n_states: usize, memory: Memory) -> Result<Self, HmmError> {
        if n_states == 0 {
            return Err(HmmError::Empty {
                field: "n_states",
                what: "state",
            });
        }
        let ring = match memory {
            Memory::Full => Vec::new(),
            Memory::Forgetting { factor } => {
                if !(factor > 0.0 && factor <= 1.0) {
                    return Err(HmmError::InvalidParameter {
                        at: Location::field("forgetting factor"),
                        value: factor,
                        expected: "a number in (0, 1]",
                    });
                }
                Vec::new()
            }
            Memory::Window { ticks } => {
                if ticks == 0 {
                    return Err(HmmError::InvalidParameter {
                        at: Location::field("window"),
                        value: 0.0,
                        expected: "at least one tick",
                    });
                }
                vec![0.0; ticks]
            }
        };
        Ok(Self {
            k: n_states,
            memory,
            filtered: vec![0.0; n_states],
            scratch: vec![0.0; n_states],
            log_em: vec![0.0; n_states],
            chain: LazyChain::new(n_states),
            probabilities: vec![0.0; n_states],
            ticks: 0,
            total: 0.0,
            discounted: 0.0,
            last: 0.0,
            impossible_since: None,
            ring,
            ring_len: 0,
            ring_pos: 0,
            ring_sum: 0.0,
            ring_neg_inf: 0,
        })
    }

    /// A filter sized for `hmm`.
    pub fn for_model<E: Emission>(hmm: &Hmm<E>, memory: Memory) -> Result<Self, HmmError> {
        Self::new(hmm.n_states(), memory)
    }

    /// Forgets every observation: the next update is the first.
    pub fn reset(&mut self) {
        self.ticks = 0;
        self.total = 0.0;
        self.discounted = 0.0;
        self.last = 0.0;
        self.impossible_since = None;
        self.ring.iter_mut().for_each(|x| *x = 0.0);
        self.ring_len = 0;
        self.ring_pos = 0;
        self.ring_sum = 0.0;
        self.ring_neg_inf = 0;
    }

    /// Adds one observation; returns its predictive log-likelihood `ln P(x_t | x_1..t-1)`
    /// (`-inf` if it is impossible). On an error nothing changes.
    pub fn update<E: Emission>(&mut self, hmm: &Hmm<E>, obs: &E::Obs) -> Result<f64, HmmError> {
        check_states(hmm, self.k, "online filter")?;
        fill_log_emissions(&hmm.emission, self.ticks, obs, &mut self.log_em)?;
        Ok(self.advance(hmm))
    }

    /// Adds one observation given as its per-state log-likelihoods `ln p(x_t | s)`.
    pub fn update_log_emissions<E: Emission>(
        &mut self,
        hmm: &Hmm<E>,
        log_emissions: &[f64],
    ) -> Result<f64, HmmError> {
        check_states(hmm, self.k, "online filter")?;
        take_log_emissions(self.ticks, log_emissions, &mut self.log_em)?;
        Ok(self.advance(hmm))
    }

    /// [`OnlineForward::update_log_emissions`] for an observation that counts `weight` (in
    /// `[0, 1]`) of a full tick: its log-emissions are multiplied by `weight` (a tempered
    /// likelihood, `p(x | s)^weight`), the chain takes a lazy step (with probability `weight`
    /// a transition by `A`, otherwise it stays: [`lazy_log_trans`]), and [`Memory::Forgetting`]
    /// discounts the score by `factor^weight` instead of `factor`. An observation that says
    /// little then neither adds much nor erases what came before. A weight of 1 is
    /// `update_log_emissions`; a weight outside `[0, 1]` (or NaN) is an error and changes
    /// nothing.
    pub fn update_weighted_log_emissions<E: Emission>(
        &mut self,
        hmm: &Hmm<E>,
        log_emissions: &[f64],
        weight: f64,
    ) -> Result<f64, HmmError> {
        check_weight(weight)?;
        check_states(hmm, self.k, "online filter")?;
        take_log_emissions(self.ticks, log_emissions, &mut self.log_em)?;
        temper(&mut self.log_em, weight);
        Ok(self.advance_weighted(hmm, weight))
    }

    /// [`OnlineForward::update_weighted_log_emissions`] by a lazy chain already computed for
    /// `hmm` and the observation's weight ([`LazyChain::set`]), to the same bits.
    pub fn update_lazy<E: Emission>(
        &mut self,
        hmm: &Hmm<E>,
        log_emissions: &[f64],
        chain: &LazyChain,
    ) -> Result<f64, HmmError> {
        check_states(hmm, self.k, "online filter")?;
        check_states(hmm, chain.k, "lazy chain")?;
        take_log_emissions(self.ticks, log_emissions, &mut self.log_em)?;
        temper(&mut self.log_em, chain.weight);
        Ok(self.advance_by(hmm, chain.linear_trans(hmm), chain.trans(hmm), chain.weight))
    }

    fn advance<E>(&mut self, hmm: &Hmm<E>) -> f64 {
        self.advance_weighted(hmm, 1.0)
    }

    fn advance_weighted<E>(&mut self, hmm: &Hmm<E>, weight: f64) -> f64 {
        // Out of `self` while the step borrows it (no allocation: an empty chain takes its
        // place).
        let mut chain = std::mem::replace(&mut self.chain, LazyChain::new(0));
        chain.fill(hmm, weight);
        let c = self.advance_by(hmm, chain.linear_trans(hmm), chain.trans(hmm), weight);
        self.chain = chain;
        c
    }

    /// One filter step by the transition matrix `trans` (`log_trans` its logarithm).
    fn advance_by<E>(
        &mut self,
        hmm: &Hmm<E>,
        trans: &[f64],
        log_trans: &[f64],
        weight: f64,
    ) -> f64 {
        let probabilities = &mut self.probabilities;
        let mut step = |em: &[f64], prev: &[f64], out: &mut [f64], first: bool| {
            if first {
                forward_first(&hmm.log_start, em, out)
            } else {
                forward_next_linear(trans, log_trans, prev, em, probabilities, out)
            }
        };
        let first = self.ticks == 0;
        let mut c = step(&self.log_em, &self.filtered, &mut self.scratch, first);
        if c == f64::NEG_INFINITY {
            // Impossible in every state: keep the prediction alone as the filtered state.
            self.log_em.iter_mut().for_each(|x| *x = 0.0);
            step(&self.log_em, &self.filtered, &mut self.scratch, first);
            c = f64::NEG_INFINITY;
            self.impossible_since.get_or_insert(self.ticks);
        }
        std::mem::swap(&mut self.filtered, &mut self.scratch);
        self.ticks += 1;
        self.last = c;
        self.total += c;
        match self.memory {
            Memory::Full => {}
            Memory::Forgetting { factor } => {
                let f = if weight == 1.0 {
                    factor
                } else {
                    factor.powf(weight)
                };
                self.discounted = f * self.discounted + c;
            }
            Memory::Window { .. } => self.push_window(c),
        }
        c
    }

    fn push_window(&mut self, c: f64) {
        let w = self.ring.len();
        if self.ring_len == w {
            let old = self.ring[self.ring_pos];
            if old == f64::NEG_INFINITY {
                self.ring_neg_inf -= 1;
            } else {
                self.ring_sum -= old;
            }
        } else {
            self.ring_len += 1;
        }
        self.ring[self.ring_pos] = c;
        if c == f64::NEG_INFINITY {
            self.ring_neg_inf += 1;
        } else {
            self.ring_sum += c;
        }
        self.ring_pos = (self.ring_pos + 1) % w;
        if self.ring_pos == 0 {
            // Once per lap, re-sum exactly so that rounding does not accumulate.
            self.ring_sum = self.ring[..self.ring_len]
                .iter()
                .filter(|x| x.is_finite())
                .sum();
        }
    }

    /// The score chosen by the [`Memory`]: `ln P(x_1..t)`, its forgetting-weighted version, or
    /// the windowed log-likelihood. 0 before the first observation.
    pub fn log_likelihood(&self) -> f64 {
        match self.memory {
            Memory::Full => self.total,
            Memory::Forgetting { .. } => self.discounted,
            Memory::Window { .. } => {
                if self.ring_neg_inf > 0 {
                    f64::NEG_INFINITY
                } else {
                    self.ring_sum
                }
            }
        }
    }

    /// `ln P(x_1..t)` whatever the memory: equal to the batch forward log-likelihood.
    pub fn total_log_likelihood(&self) -> f64 {
        self.total
    }

    /// The last observation's predictive log-likelihood `ln P(x_t | x_1..t-1)`.
    pub fn last_log_predictive(&self) -> f64 {
        self.last
    }

    /// `ln P(z_t = s | x_1..t)` for every state, or `None` before the first observation.
    pub fn filtered_log(&self) -> Option<&[f64]> {
        (self.ticks > 0).then_some(self.filtered.as_slice())
    }

    /// `P(z_t = state | x_1..t)`; `None` before the first observation or for an unknown state.
    pub fn filtered_probability(&self, state: usize) -> Option<f64> {
        self.filtered_log()?.get(state).map(|x| x.exp())
    }

    /// The number of observations so far.
    pub fn ticks(&self) -> usize {
        self.ticks
    }

    /// The index of the first observation that was impossible in every state, if any.
    pub fn impossible_since(&self) -> Option<usize> {
        self.impossible_since
    }

    /// The memory the filter was set up with.
    pub fn memory(&self) -> Memory {
        self.memory
    }
}

/// Online Viterbi: after each observation, the end state of the most probable path so far,
/// in `O(K^2)` per update with no allocation.
///
/// After `t` observations [`OnlineViterbi::best_state`] equals the last state of the batch
/// Viterbi path of `x_1..t` (the same recursion, the same tie rule) and
/// [`OnlineViterbi::log_prob`] its joint log-probability. No back-pointers are kept, so the
/// earlier states of the path are not available (the best path's end can jump between states
/// as evidence arrives; the batch path is the one to read afterwards). An observation that is
/// impossible in every state makes the path probability zero (`-inf`) and is otherwise
/// treated as missing.
#[derive(Debug, Clone)]
pub struct OnlineViterbi {
    k: usize,
    delta: Vec<f64>,
    scratch: Vec<f64>,
    log_em: Vec<f64>,
    /// The lazy chain of a weighted update not given one ([`lazy_log_trans`]).
    chain: LazyChain,
    offset: f64,
    ticks: usize,
    best: usize,
    impossible: bool,
}

impl OnlineViterbi {
    /// A decoder for models with `n_states` states.
    pub fn new(n_states: usize) -> Result<Self, HmmError> {
        if n_states == 0 {
            return Err(HmmError::Empty {
                field: "n_states",
                what: "state",
            });
        }
        Ok(Self {
            k: n_states,
            delta: vec![0.0; n_states],
            scratch: vec![0.0; n_states],
            log_em: vec![0.0; n_states],
            chain: LazyChain::new(n_states),
            offset: 0.0,
            ticks: 0,
            best: 0,
            impossible: false,
        })
    }

    /// A decoder sized for `hmm`.
    pub fn for_model<E: Emission>(hmm: &Hmm<E>) -> Result<Self, HmmError> {
        Self::new(hmm.n_states())
    }

    /// Forgets every observation.
    pub fn reset(&mut self) {
        self.offset = 0.0;
        self.ticks = 0;
        self.best = 0;
        self.impossible = false;
    }

    /// Adds one observation; returns the current best end state. On an error nothing changes.
    pub fn update<E: Emission>(&mut self, hmm: &Hmm<E>, obs: &E::Obs) -> Result<usize, HmmError> {
        check_states(hmm, self.k, "online Viterbi decoder")?;
        fill_log_emissions(&hmm.emission, self.ticks, obs, &mut self.log_em)?;
        Ok(self.advance(hmm))
    }

    /// Adds one observation given as its per-state log-likelihoods `ln p(x_t | s)`.
    pub fn update_log_emissions<E: Emission>(
        &mut self,
        hmm: &Hmm<E>,
        log_emissions: &[f64],
    ) -> Result<usize, HmmError> {
        check_states(hmm, self.k, "online Viterbi decoder")?;
        take_log_emissions(self.ticks, log_emissions, &mut self.log_em)?;
        Ok(self.advance(hmm))
    }

    /// [`OnlineViterbi::update_log_emissions`] for an observation that counts `weight` of a
    /// full tick, as [`OnlineForward::update_weighted_log_emissions`]: tempered log-emissions
    /// and the lazy chain's transitions.
    pub fn update_weighted_log_emissions<E: Emission>(
        &mut self,
        hmm: &Hmm<E>,
        log_emissions: &[f64],
        weight: f64,
    ) -> Result<usize, HmmError> {
        check_weight(weight)?;
        check_states(hmm, self.k, "online Viterbi decoder")?;
        take_log_emissions(self.ticks, log_emissions, &mut self.log_em)?;
        temper(&mut self.log_em, weight);
        Ok(self.advance_weighted(hmm, weight))
    }

    /// [`OnlineViterbi::update_weighted_log_emissions`] by a lazy chain already computed for
    /// `hmm` and the observation's weight ([`LazyChain::set`]), to the same bits.
    pub fn update_lazy<E: Emission>(
        &mut self,
        hmm: &Hmm<E>,
        log_emissions: &[f64],
        chain: &LazyChain,
    ) -> Result<usize, HmmError> {
        check_states(hmm, self.k, "online Viterbi decoder")?;
        check_states(hmm, chain.k, "lazy chain")?;
        take_log_emissions(self.ticks, log_emissions, &mut self.log_em)?;
        temper(&mut self.log_em, chain.weight);
        Ok(self.advance_by(hmm, chain.trans(hmm)))
    }

    fn advance<E>(&mut self, hmm: &Hmm<E>) -> usize {
        self.advance_weighted(hmm, 1.0)
    }

    fn advance_weighted<E>(&mut self, hmm: &Hmm<E>, weight: f64) -> usize {
        let mut chain = std::mem::replace(&mut self.chain, LazyChain::new(0));
        chain.fill(hmm, weight);
        let best = self.advance_by(hmm, chain.trans(hmm));
        self.chain = chain;
        best
    }

    fn advance_by<E>(&mut self, hmm: &Hmm<E>, trans: &[f64]) -> usize {
        let step = |em: &[f64], prev: &[f64], out: &mut [f64], first: bool| {
            if first {
                viterbi_first(&hmm.log_start, em, out)
            } else {
                viterbi_next(trans, prev, em, out, None)
            }
        };
        let first = self.ticks == 0;
        let mut shift = step(&self.log_em, &self.delta, &mut self.scratch, first);
        if shift == f64::NEG_INFINITY {
            self.log_em.iter_mut().for_each(|x| *x = 0.0);
            shift = step(&self.log_em, &self.delta, &mut self.scratch, first);
            self.impossible = true;
        }
        std::mem::swap(&mut self.delta, &mut self.scratch);
        self.offset = if first { shift } else { self.offset + shift };
        self.ticks += 1;
        self.best = first_argmax(&self.delta);
        self.best
    }

    /// The end state of the most probable path so far; `None` before the first observation.
    pub fn best_state(&self) -> Option<usize> {
        (self.ticks > 0).then_some(self.best)
    }

    /// `max_z ln P(x_1..t, z_1..t)`, the joint log-probability of the best path so far (`-inf`
    /// once an impossible observation was seen); `None` before the first observation.
    pub fn log_prob(&self) -> Option<f64> {
        if self.ticks == 0 {
            None
        } else if self.impossible {
            Some(f64::NEG_INFINITY)
        } else {
            Some(self.offset + self.delta[self.best])
        }
    }

    /// The number of observations so far.
    pub fn ticks(&self) -> usize {
        self.ticks
    }
}

/// Checks that `hmm` has the `k` states an online `what` was set up for.
fn check_states<E: Emission>(hmm: &Hmm<E>, k: usize, what: &'static str) -> Result<(), HmmError> {
    if hmm.n_states() != k {
        return Err(HmmError::StateCount {
            what,
            expected: k,
            got: hmm.n_states(),
        });
    }
    Ok(())
}

/// Checks observation `t`'s log-emissions as given (one per state, none NaN or `+inf`) and
/// copies them into `slots`.
fn take_log_emissions(t: usize, given: &[f64], slots: &mut [f64]) -> Result<(), HmmError> {
    if given.len() != slots.len() {
        return Err(HmmError::WrongLength {
            at: Location::field("log_emissions"),
            what: "entries",
            expected: slots.len(),
            got: given.len(),
        });
    }
    for (s, &v) in given.iter().enumerate() {
        check_log_likelihood(t, s, v)?;
    }
    slots.copy_from_slice(given);
    Ok(())
}
