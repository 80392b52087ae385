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

/// An online algorithm around its step, one observation at a time: the number of states it was
/// set up for, the observation's log-emissions, the lazy chain of a weighted update not given
/// one, and the number of observations so far. [`OnlineForward`] and [`OnlineViterbi`].
#[derive(Debug, Clone)]
pub struct Online<S> {
    k: usize,
    log_em: Vec<f64>,
    /// The lazy chain of a weighted update not given one ([`lazy_log_trans`]).
    chain: LazyChain,
    ticks: usize,
    step: S,
}

/// The step of an online algorithm: one observation's log-emissions taken in by a transition
/// matrix (the lazy chain's).
pub trait Step {
    /// What an update returns.
    type Out;
    /// What the algorithm is called in a wrong-model error.
    const WHAT: &'static str;
    /// Takes in one observation.
    fn advance<E>(&mut self, hmm: &Hmm<E>, obs: Observed<'_>) -> Self::Out;
}

/// One observation as a [`Step`] takes it in.
pub struct Observed<'a> {
    /// Its log-emissions, zeroed by the step if it is impossible in every state.
    log_em: &'a mut [f64],
    /// The lazy chain the step moves by.
    chain: &'a LazyChain,
    /// Its index, from 0.
    t: usize,
}

/// One step of an online recursion from `prev` into `out`, which are then swapped so that
/// `prev` holds the new state: `step(log_em, prev, out)`, or, for an observation impossible in
/// every state (a step of `-inf`), the step again with the log-emissions zeroed (the
/// observation treated as missing). Returns what the last step returned and whether the
/// observation was impossible.
fn step_or_skip(
    log_em: &mut [f64],
    prev: &mut Vec<f64>,
    out: &mut Vec<f64>,
    mut step: impl FnMut(&[f64], &[f64], &mut [f64]) -> f64,
) -> (f64, bool) {
    let mut value = step(log_em, prev, out);
    let impossible = value == f64::NEG_INFINITY;
    if impossible {
        log_em.iter_mut().for_each(|x| *x = 0.0);
        value = step(log_em, prev, out);
    }
    std::mem::swap(prev, out);
    (value, impossible)
}

/// The forward filter, updated one observation at a time in `O(K^2)` with no allocation.
///
/// It holds no reference to the model: pass the same [`Hmm`] to every update (the number of
/// states is checked). An observation that is impossible in every state makes the running
/// probability zero (`-inf`, recorded by [`OnlineForward::impossible_since`]) and is
/// otherwise treated as missing, so the filter keeps running.
pub type OnlineForward = Online<ForwardStep>;

/// The forward filter's own state ([`OnlineForward`]).
#[derive(Debug, Clone)]
pub struct ForwardStep {
    memory: Memory,
    filtered: Vec<f64>,
    scratch: Vec<f64>,
    /// `exp(prev - max prev)` of a forward step.
    probabilities: Vec<f64>,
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

impl<S: Step> Online<S> {
    fn with_step(n_states: usize, step: S) -> Self {
        Self {
            k: n_states,
            log_em: vec![0.0; n_states],
            chain: LazyChain::new(n_states),
            ticks: 0,
            step,
        }
    }

    /// Adds one observation; returns what the step makes of it ([`OnlineForward`]: its
    /// predictive log-likelihood `ln P(x_t | x_1..t-1)`, `-inf` if it is impossible;
    /// [`OnlineViterbi`]: the current best end state). On an error nothing changes.
    pub fn update<E: Emission>(&mut self, hmm: &Hmm<E>, obs: &E::Obs) -> Result<S::Out, HmmError> {
        check_states(hmm, self.k, S::WHAT)?;
        fill_log_emissions(&hmm.emission, self.ticks, obs, &mut self.log_em)?;
        Ok(self.advance(hmm))
    }

    /// Adds one observation given as its per-state log-likelihoods `ln p(x_t | s)`.
    pub fn update_log_emissions<E: Emission>(
        &mut self,
        hmm: &Hmm<E>,
        log_emissions: &[f64],
    ) -> Result<S::Out, HmmError> {
        check_states(hmm, self.k, S::WHAT)?;
        take_log_emissions(self.ticks, log_emissions, &mut self.log_em)?;
        Ok(self.advance(hmm))
    }

    /// [`Online::update_log_emissions`] for an observation that counts `weight` (in `[0, 1]`)
    /// of a full tick: its log-emissions are multiplied by `weight` (a tempered likelihood,
    /// `p(x | s)^weight`), the chain takes a lazy step (with probability `weight` a transition
    /// by `A`, otherwise it stays: [`lazy_log_trans`]), and the filter's
    /// [`Memory::Forgetting`] discounts the score by `factor^weight` instead of `factor`. An
    /// observation that says little then neither adds much nor erases what came before. A
    /// weight of 1 is `update_log_emissions`; a weight outside `[0, 1]` (or NaN) is an error and
    /// changes nothing.
    pub fn update_weighted_log_emissions<E: Emission>(
        &mut self,
        hmm: &Hmm<E>,
        log_emissions: &[f64],
        weight: f64,
    ) -> Result<S::Out, HmmError> {
        check_weight(weight)?;
        check_states(hmm, self.k, S::WHAT)?;
        take_log_emissions(self.ticks, log_emissions, &mut self.log_em)?;
        temper(&mut self.log_em, weight);
        Ok(self.advance_weighted(hmm, weight))
    }

    /// [`Online::update_weighted_log_emissions`] by a lazy chain already computed for `hmm`
    /// and the observation's weight ([`LazyChain::set`]), to the same bits.
    pub fn update_lazy<E: Emission>(
        &mut self,
        hmm: &Hmm<E>,
        log_emissions: &[f64],
        chain: &LazyChain,
    ) -> Result<S::Out, HmmError> {
        check_states(hmm, self.k, S::WHAT)?;
        check_states(hmm, chain.k, "lazy chain")?;
        take_log_emissions(self.ticks, log_emissions, &mut self.log_em)?;
        temper(&mut self.log_em, chain.weight);
        Ok(self.advance_by(hmm, chain))
    }

    /// The number of observations so far.
    pub fn ticks(&self) -> usize {
        self.ticks
    }

    fn advance<E>(&mut self, hmm: &Hmm<E>) -> S::Out {
        self.advance_weighted(hmm, 1.0)
    }

    fn advance_weighted<E>(&mut self, hmm: &Hmm<E>, weight: f64) -> S::Out {
        // Out of `self` while the step borrows it (no allocation: an empty chain takes its
        // place).
        let mut chain = std::mem::replace(&mut self.chain, LazyChain::new(0));
        chain.fill(hmm, weight);
        let out = self.advance_by(hmm, &chain);
        self.chain = chain;
        out
    }

    fn advance_by<E>(&mut self, hmm: &Hmm<E>, chain: &LazyChain) -> S::Out {
        let obs = Observed {
            log_em: &mut self.log_em,
            chain,
            t: self.ticks,
        };
        let out = self.step.advance(hmm, obs);
        self.ticks += 1;
        out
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
        let step = ForwardStep {
            memory,
            filtered: vec![0.0; n_states],
            scratch: vec![0.0; n_states],
            probabilities: vec![0.0; n_states],
            total: 0.0,
            discounted: 0.0,
            last: 0.0,
            impossible_since: None,
            ring,
            ring_len: 0,
            ring_pos: 0,
            ring_sum: 0.0,
            ring_neg_inf: 0,
        };
        Ok(Self::with_step(n_states, step))
    }

    /// A filter sized for `hmm`.
    pub fn for_model<E: Emission>(hmm: &Hmm<E>, memory: Memory) -> Result<Self, HmmError> {
        Self::new(hmm.n_states(), memory)
    }

    /// Forgets every observation: the next update is the first.
    pub fn reset(&mut self) {
        self.ticks = 0;
        let s = &mut self.step;
        s.total = 0.0;
        s.discounted = 0.0;
        s.last = 0.0;
        s.impossible_since = None;
        s.ring.iter_mut().for_each(|x| *x = 0.0);
        s.ring_len = 0;
        s.ring_pos = 0;
        s.ring_sum = 0.0;
        s.ring_neg_inf = 0;
    }

    /// The score chosen by the [`Memory`]: `ln P(x_1..t)`, its forgetting-weighted version, or
    /// the windowed log-likelihood. 0 before the first observation.
    pub fn log_likelihood(&self) -> f64 {
        match self.step.memory {
            Memory::Full => self.step.total,
            Memory::Forgetting { .. } => self.step.discounted,
            Memory::Window { .. } => {
                if self.step.ring_neg_inf > 0 {
                    f64::NEG_INFINITY
                } else {
                    self.step.ring_sum
                }
            }
        }
    }

    /// `ln P(x_1..t)` whatever the memory: equal to the batch forward log-likelihood.
    pub fn total_log_likelihood(&self) -> f64 {
        self.step.total
    }

    /// The last observation's predictive log-likelihood `ln P(x_t | x_1..t-1)`.
    pub fn last_log_predictive(&self) -> f64 {
        self.step.last
    }

    /// `ln P(z_t = s | x_1..t)` for every state, or `None` before the first observation.
    pub fn filtered_log(&self) -> Option<&[f64]> {
        (self.ticks > 0).then_some(self.step.filtered.as_slice())
    }

    /// `P(z_t = state | x_1..t)`; `None` before the first observation or for an unknown state.
    pub fn filtered_probability(&self, state: usize) -> Option<f64> {
        self.filtered_log()?.get(state).map(|x| x.exp())
    }

    /// The index of the first observation that was impossible in every state, if any.
    pub fn impossible_since(&self) -> Option<usize> {
        self.step.impossible_since
    }

    /// The memory the filter was set up with.
    pub fn memory(&self) -> Memory {
        self.step.memory
    }
}

impl Step for ForwardStep {
    type Out = f64;
    const WHAT: &'static str = "online filter";

    /// One filter step by the chain's transition matrix.
    fn advance<E>(&mut self, hmm: &Hmm<E>, obs: Observed<'_>) -> f64 {
        let chain = obs.chain;
        let (trans, log_trans) = (chain.linear_trans(hmm), chain.trans(hmm));
        let probabilities = &mut self.probabilities;
        let first = obs.t == 0;
        let (mut c, impossible) = step_or_skip(
            obs.log_em,
            &mut self.filtered,
            &mut self.scratch,
            |em, prev, out| {
                if first {
                    forward_first(&hmm.log_start, em, out)
                } else {
                    forward_next_linear(trans, log_trans, prev, em, probabilities, out)
                }
            },
        );
        if impossible {
            // Impossible in every state: the prediction alone is kept as the filtered state.
            c = f64::NEG_INFINITY;
            self.impossible_since.get_or_insert(obs.t);
        }
        self.last = c;
        self.total += c;
        match self.memory {
            Memory::Full => {}
            Memory::Forgetting { factor } => {
                let weight = chain.weight;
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
}

impl ForwardStep {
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
pub type OnlineViterbi = Online<ViterbiStep>;

/// The online Viterbi decoder's own state ([`OnlineViterbi`]).
#[derive(Debug, Clone)]
pub struct ViterbiStep {
    delta: Vec<f64>,
    scratch: Vec<f64>,
    offset: f64,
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
        let step = ViterbiStep {
            delta: vec![0.0; n_states],
            scratch: vec![0.0; n_states],
            offset: 0.0,
            best: 0,
            impossible: false,
        };
        Ok(Self::with_step(n_states, step))
    }

    /// A decoder sized for `hmm`.
    pub fn for_model<E: Emission>(hmm: &Hmm<E>) -> Result<Self, HmmError> {
        Self::new(hmm.n_states())
    }

    /// Forgets every observation.
    pub fn reset(&mut self) {
        self.ticks = 0;
        self.step.offset = 0.0;
        self.step.best = 0;
        self.step.impossible = false;
    }

    /// The end state of the most probable path so far; `None` before the first observation.
    pub fn best_state(&self) -> Option<usize> {
        (self.ticks > 0).then_some(self.step.best)
    }

    /// `max_z ln P(x_1..t, z_1..t)`, the joint log-probability of the best path so far (`-inf`
    /// once an impossible observation was seen); `None` before the first observation.
    pub fn log_prob(&self) -> Option<f64> {
        if self.ticks == 0 {
            None
        } else if self.step.impossible {
            Some(f64::NEG_INFINITY)
        } else {
            Some(self.step.offset + self.step.delta[self.step.best])
        }
    }
}

impl Step for ViterbiStep {
    type Out = usize;
    const WHAT: &'static str = "online Viterbi decoder";

    fn advance<E>(&mut self, hmm: &Hmm<E>, obs: Observed<'_>) -> usize {
        let trans = obs.chain.trans(hmm);
        let first = obs.t == 0;
        let (shift, impossible) = step_or_skip(
            obs.log_em,
            &mut self.delta,
            &mut self.scratch,
            |em, prev, out| {
                if first {
                    viterbi_first(&hmm.log_start, em, out)
                } else {
                    viterbi_next(trans, prev, em, out, None)
                }
            },
        );
        if impossible {
            self.impossible = true;
        }
        self.offset = if first { shift } else { self.offset + shift };
        self.best = first_argmax(&self.delta);
        self.best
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
