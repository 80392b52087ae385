//! A general hidden Markov model, in log space throughout, with any number of states.
//!
//! A model is an initial distribution `pi`, a transition matrix `A` (row `i` is
//! `P(z_{t+1} = . | z_t = i)`) and an emission model behind the [`Emission`] trait. Sequences
//! are slices of observations; the algorithms are
//! - [`Hmm::log_likelihood`]: the forward algorithm, `ln P(x_1..T)`;
//! - [`Hmm::posteriors`]: forward-backward, `P(z_t = s | x_1..T)`;
//! - [`Hmm::viterbi`]: the most probable state path and its **joint** log-probability
//!   `max_z ln P(x, z)` (not the conditional `ln P(z | x)`);
//! - [`OnlineForward`]: the forward filter, one observation at a time, with optional forgetting
//!   or a sliding window;
//! - [`OnlineViterbi`]: the current best end state, one observation at a time;
//! - [`baum_welch`]: EM re-estimation of a [`Categorical`] model from several sequences.
//!
//! # Numerics
//! Every probability is handled as its natural logarithm. The forward recursion keeps the
//! filtered distribution normalised (`ln P(z_t | x_1..t)`) and accumulates the one-step
//! predictive log-likelihoods `ln c_t = ln P(x_t | x_1..t-1)`, so `ln P(x_1..T) = sum_t ln c_t`
//! and nothing underflows however long the sequence. Sums of probabilities are log-sum-exp
//! with the largest term factored out. Viterbi scores are shifted by their maximum each step and
//! the shifts accumulated, for the same reason. The batch and the online versions share the
//! per-step code, so an online run reproduces the batch numbers bit for bit.
//!
//! # Zero probabilities
//! Zero entries of `pi`, `A` or a categorical emission matrix are allowed (their logarithm is
//! `-inf`). A sequence that is impossible under the model has log-likelihood `-inf`; the
//! posteriors and the Viterbi path of such a sequence are undefined, and those functions return
//! [`HmmError::ZeroProbability`] naming the first impossible observation.
//!
//! # Missing observations
//! Per-dimension emission models ([`PerDimension`]: [`Exponential`],
//! [`TruncatedExponential`]) read a NaN value as a missing dimension: it contributes `ln 1 = 0`
//! to every state's log-likelihood that tick, exactly as if the dimension were not in the
//! model. An observation with every dimension missing is a pure prediction step.
//! [`PerDimension::log_likelihood_masked`] takes an explicit mask instead.

use std::borrow::Borrow;
use std::fmt;

/// How far a probability row's sum may be from 1 and still be accepted.
pub const ROW_SUM_TOLERANCE: f64 = 1e-9;

/// Where in a model's parameters a problem is: a field and up to two indices, shown as
/// `transmat[2][3]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// The parameter's name (`startprob`, `transmat`, `emissionprob`, `rates`, ...).
    pub field: &'static str,
    /// The first index (the row of a matrix, the entry of a vector), if any.
    pub index: Option<usize>,
    /// The second index (the column of a matrix), if any.
    pub sub_index: Option<usize>,
}

impl Location {
    /// The whole field.
    pub fn field(field: &'static str) -> Self {
        Self {
            field,
            index: None,
            sub_index: None,
        }
    }

    /// Entry `i` of this location: the first free index is set.
    pub fn child(self, i: usize) -> Self {
        match self.index {
            None => Self {
                index: Some(i),
                ..self
            },
            Some(_) => Self {
                sub_index: Some(i),
                ..self
            },
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.field)?;
        if let Some(i) = self.index {
            write!(f, "[{i}]")?;
        }
        if let Some(j) = self.sub_index {
            write!(f, "[{j}]")?;
        }
        Ok(())
    }
}

/// What is wrong with one observation.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum ObservationError {
    /// A categorical symbol is not one of the model's symbols.
    #[error("symbol {symbol} is out of range: the model has {n_symbols} symbols, numbered from 0")]
    SymbolOutOfRange {
        /// The symbol given.
        symbol: usize,
        /// The model's number of symbols.
        n_symbols: usize,
    },
    /// An observation vector has the wrong number of values.
    #[error("expected {expected} values (one per dimension), got {got}")]
    Length {
        /// The model's number of dimensions.
        expected: usize,
        /// The number given.
        got: usize,
    },
    /// A value lies outside the support of its density (or is infinite).
    #[error("x[{dim}] = {value} is outside the support [{lower}, {upper}]")]
    OutOfSupport {
        /// The dimension.
        dim: usize,
        /// The value.
        value: f64,
        /// The support's lower end.
        lower: f64,
        /// The support's upper end.
        upper: f64,
    },
}

/// Errors of the HMM layer: invalid parameters, invalid sequences, impossible sequences.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum HmmError {
    /// A parameter that needs at least one entry has none.
    #[error("`{field}` is empty: a model needs at least one {what}")]
    Empty {
        /// The parameter.
        field: &'static str,
        /// What an entry is (a state, a symbol, a dimension).
        what: &'static str,
    },
    /// A vector or matrix has the wrong shape.
    #[error("`{at}` has {got} {what}, expected {expected}")]
    WrongLength {
        /// The parameter (and row).
        at: Location,
        /// What is counted (entries, rows).
        what: &'static str,
        /// The number needed.
        expected: usize,
        /// The number given.
        got: usize,
    },
    /// A probability is negative, above 1 or not finite.
    #[error("`{at}` = {value} is not a probability (expected a finite number in [0, 1])")]
    NotAProbability {
        /// The entry.
        at: Location,
        /// Its value.
        value: f64,
    },
    /// A probability row does not sum to 1 within [`ROW_SUM_TOLERANCE`].
    #[error("`{at}` sums to {sum}, expected 1 (within 1e-9)")]
    RowSum {
        /// The row.
        at: Location,
        /// Its sum.
        sum: f64,
    },
    /// A parameter (a rate, a bound, a setting) is out of range.
    #[error("`{at}` = {value}: expected {expected}")]
    InvalidParameter {
        /// The parameter.
        at: Location,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// A sequence has no observations.
    #[error("the sequence is empty")]
    EmptySequence,
    /// An observation does not fit the model.
    #[error("observation {t}: {error}")]
    Observation {
        /// The observation's index in the sequence (0-based).
        t: usize,
        /// What is wrong with it.
        error: ObservationError,
    },
    /// An emission model returned NaN or `+inf` as a log-likelihood.
    #[error("observation {t}: the emission log-likelihood of state {state} is {value}")]
    InvalidLogLikelihood {
        /// The observation's index.
        t: usize,
        /// The state.
        state: usize,
        /// The value returned.
        value: f64,
    },
    /// The sequence has probability zero under the model.
    #[error(
        "the sequence has probability zero under the model: observation {t} is impossible \
         after the ones before it"
    )]
    ZeroProbability {
        /// The first observation that cannot be explained (0-based).
        t: usize,
    },
    /// An online filter or decoder was used with a model of a different size.
    #[error("the model has {got} states, but this {what} was set up for {expected}")]
    StateCount {
        /// The filter or decoder.
        what: &'static str,
        /// The states it was set up for.
        expected: usize,
        /// The model's states.
        got: usize,
    },
    /// A problem with one of several sequences.
    #[error("sequence {index}: {error}")]
    InSequence {
        /// The sequence's index (0-based).
        index: usize,
        /// The problem.
        error: Box<HmmError>,
    },
    /// Training was given no sequences.
    #[error("no training sequences")]
    NoSequences,
}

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

fn per_dimension_log_likelihood<P: PerDimension + ?Sized>(p: &P, state: usize, obs: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (d, &x) in obs.iter().enumerate() {
        if !x.is_nan() {
            sum += p.log_density(state, d, x);
        }
    }
    sum
}

fn check_per_dimension<P: PerDimension + ?Sized>(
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

fn check_probabilities(at: Location, row: &[f64]) -> Result<(), HmmError> {
    for (j, &value) in row.iter().enumerate() {
        if !(value.is_finite() && (0.0..=1.0).contains(&value)) {
            return Err(HmmError::NotAProbability {
                at: at.child(j),
                value,
            });
        }
    }
    let sum: f64 = row.iter().sum();
    if (sum - 1.0).abs() > ROW_SUM_TOLERANCE {
        return Err(HmmError::RowSum { at, sum });
    }
    Ok(())
}

/// Checks a non-empty rectangular matrix with `rows` rows (if given), returning its column count.
fn check_shape<R: AsRef<[f64]>>(
    field: &'static str,
    matrix: &[R],
    rows: Option<usize>,
    what: &'static str,
) -> Result<usize, HmmError> {
    if matrix.is_empty() {
        return Err(HmmError::Empty {
            field,
            what: "state",
        });
    }
    if let Some(expected) = rows {
        if matrix.len() != expected {
            return Err(HmmError::WrongLength {
                at: Location::field(field),
                what: "rows",
                expected,
                got: matrix.len(),
            });
        }
    }
    let cols = matrix[0].as_ref().len();
    if cols == 0 {
        return Err(HmmError::Empty { field, what });
    }
    for (i, row) in matrix.iter().enumerate() {
        if row.as_ref().len() != cols {
            return Err(HmmError::WrongLength {
                at: Location::field(field).child(i),
                what: "entries",
                expected: cols,
                got: row.as_ref().len(),
            });
        }
    }
    Ok(cols)
}

fn flatten<R: AsRef<[f64]>>(matrix: &[R]) -> Vec<f64> {
    matrix
        .iter()
        .flat_map(|r| r.as_ref().iter().copied())
        .collect()
}

/// `row * cols + col` for `col < cols`, or `None` (no overflow, no panic).
fn flat_index(row: usize, cols: usize, col: usize) -> Option<usize> {
    if col >= cols {
        return None;
    }
    row.checked_mul(cols)?.checked_add(col)
}

fn rows_of(values: &[f64], cols: usize) -> Vec<Vec<f64>> {
    values.chunks(cols.max(1)).map(<[f64]>::to_vec).collect()
}

/// A categorical emission model: state `s` emits symbol `k` with probability `B[s][k]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Categorical {
    n_states: usize,
    n_symbols: usize,
    prob: Vec<f64>,
    log_prob: Vec<f64>,
}

impl Categorical {
    /// A model from its emission matrix, one row per state, one column per symbol; every row is
    /// a probability distribution (non-negative, summing to 1 within [`ROW_SUM_TOLERANCE`]).
    pub fn new<R: AsRef<[f64]>>(emissionprob: &[R]) -> Result<Self, HmmError> {
        let n_symbols = check_shape("emissionprob", emissionprob, None, "symbol")?;
        for (i, row) in emissionprob.iter().enumerate() {
            check_probabilities(Location::field("emissionprob").child(i), row.as_ref())?;
        }
        let prob = flatten(emissionprob);
        let log_prob = prob.iter().map(|p| p.ln()).collect();
        Ok(Self {
            n_states: emissionprob.len(),
            n_symbols,
            prob,
            log_prob,
        })
    }

    /// The number of symbols.
    pub fn n_symbols(&self) -> usize {
        self.n_symbols
    }

    /// `P(symbol | state)`; 0 for an unknown state or symbol.
    pub fn probability(&self, state: usize, symbol: usize) -> f64 {
        flat_index(state, self.n_symbols, symbol)
            .and_then(|i| self.prob.get(i))
            .copied()
            .unwrap_or(0.0)
    }

    /// The emission matrix, one row per state.
    pub fn emissionprob(&self) -> Vec<Vec<f64>> {
        rows_of(&self.prob, self.n_symbols)
    }
}

impl Emission for Categorical {
    type Obs = usize;

    fn n_states(&self) -> usize {
        self.n_states
    }

    fn log_likelihood(&self, state: usize, obs: &usize) -> f64 {
        flat_index(state, self.n_symbols, *obs)
            .and_then(|i| self.log_prob.get(i))
            .copied()
            .unwrap_or(f64::NEG_INFINITY)
    }

    fn check_observation(&self, obs: &usize) -> Result<(), ObservationError> {
        if *obs < self.n_symbols {
            Ok(())
        } else {
            Err(ObservationError::SymbolOutOfRange {
                symbol: *obs,
                n_symbols: self.n_symbols,
            })
        }
    }

    fn parameter_name(&self) -> &'static str {
        "emissionprob"
    }
}

fn check_rates<R: AsRef<[f64]>>(
    rates: &[R],
    ok: impl Fn(f64) -> bool,
    expected: &'static str,
) -> Result<usize, HmmError> {
    let n_dims = check_shape("rates", rates, None, "dimension")?;
    for (i, row) in rates.iter().enumerate() {
        for (j, &value) in row.as_ref().iter().enumerate() {
            if !ok(value) {
                return Err(HmmError::InvalidParameter {
                    at: Location::field("rates").child(i).child(j),
                    value,
                    expected,
                });
            }
        }
    }
    Ok(n_dims)
}

/// Independent exponential densities per dimension: `p(x_d | s) = rate[s][d] exp(-rate[s][d] x_d)`
/// on `[0, inf)`. Densities can exceed 1, so log-likelihoods can be positive.
#[derive(Debug, Clone, PartialEq)]
pub struct Exponential {
    n_states: usize,
    n_dims: usize,
    rates: Vec<f64>,
    log_rates: Vec<f64>,
}

impl Exponential {
    /// A model from its rates, one row per state, one column per dimension; every rate is finite
    /// and above zero.
    pub fn new<R: AsRef<[f64]>>(rates: &[R]) -> Result<Self, HmmError> {
        let n_dims = check_rates(
            rates,
            |r| r.is_finite() && r > 0.0,
            "a finite rate above zero",
        )?;
        let rates_flat = flatten(rates);
        let log_rates = rates_flat.iter().map(|r| r.ln()).collect();
        Ok(Self {
            n_states: rates.len(),
            n_dims,
            rates: rates_flat,
            log_rates,
        })
    }

    /// The rate of `state` in dimension `dim` (NaN if either is unknown).
    pub fn rate(&self, state: usize, dim: usize) -> f64 {
        flat_index(state, self.n_dims, dim)
            .and_then(|i| self.rates.get(i))
            .copied()
            .unwrap_or(f64::NAN)
    }

    /// The rates, one row per state.
    pub fn rates(&self) -> Vec<Vec<f64>> {
        rows_of(&self.rates, self.n_dims)
    }
}

impl PerDimension for Exponential {
    fn n_dims(&self) -> usize {
        self.n_dims
    }

    fn support(&self) -> (f64, f64) {
        (0.0, f64::INFINITY)
    }

    /// `ln rate - rate x` for `x >= 0`.
    fn log_density(&self, state: usize, dim: usize, x: f64) -> f64 {
        if x.is_nan() || x < 0.0 {
            return f64::NEG_INFINITY;
        }
        let Some(i) = flat_index(state, self.n_dims, dim) else {
            return f64::NEG_INFINITY;
        };
        match (self.rates.get(i), self.log_rates.get(i)) {
            (Some(&r), Some(&lr)) => lr - r * x,
            _ => f64::NEG_INFINITY,
        }
    }
}

impl Emission for Exponential {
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

    fn parameter_name(&self) -> &'static str {
        "rates"
    }
}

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
        flat_index(state, self.n_dims, dim)
            .and_then(|i| self.rates.get(i))
            .copied()
            .unwrap_or(f64::NAN)
    }

    /// The rates, one row per state.
    pub fn rates(&self) -> Vec<Vec<f64>> {
        rows_of(&self.rates, self.n_dims)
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
        let Some(i) = flat_index(state, self.n_dims, dim) else {
            return f64::NEG_INFINITY;
        };
        match (self.rates.get(i), self.log_norm.get(i)) {
            (Some(&r), Some(&ln)) => ln - r * x,
            _ => f64::NEG_INFINITY,
        }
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

    fn parameter_name(&self) -> &'static str {
        "rates"
    }
}

// ---------------------------------------------------------------------------------------------
// The per-step recursions, shared by the batch and the online algorithms.

/// `ln sum_i exp(f(i))` over `i < n`, with the largest term factored out.
#[inline]
fn log_sum_exp_by(n: usize, f: impl Fn(usize) -> f64) -> f64 {
    let mut m = f64::NEG_INFINITY;
    for i in 0..n {
        let v = f(i);
        if v > m {
            m = v;
        }
    }
    if !m.is_finite() {
        return m;
    }
    let mut s = 0.0;
    for i in 0..n {
        s += (f(i) - m).exp();
    }
    m + s.ln()
}

/// Subtracts `ln sum exp(v)` from `v` (when finite) and returns it.
#[inline]
fn normalise_log(v: &mut [f64]) -> f64 {
    let c = log_sum_exp_by(v.len(), |i| v[i]);
    if c.is_finite() {
        for x in v.iter_mut() {
            *x -= c;
        }
    }
    c
}

/// Subtracts `max v` from `v` (when finite) and returns it.
#[inline]
fn normalise_max(v: &mut [f64]) -> f64 {
    let m = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if m.is_finite() {
        for x in v.iter_mut() {
            *x -= m;
        }
    }
    m
}

/// The first forward step: `out = normalise(ln pi + ln b_1)`; returns `ln c_1 = ln P(x_1)`.
#[inline]
fn forward_first(log_start: &[f64], log_em: &[f64], out: &mut [f64]) -> f64 {
    for ((o, &s), &e) in out.iter_mut().zip(log_start).zip(log_em) {
        *o = s + e;
    }
    normalise_log(out)
}

/// One forward step (the forward recursion
/// `alpha_t(j) = b_t(j) sum_i alpha_{t-1}(i) A(i, j)`, normalised): `prev` is
/// `ln P(z_{t-1} | x_1..t-1)`, `out` becomes `ln P(z_t | x_1..t)`; returns
/// `ln c_t = ln P(x_t | x_1..t-1)`.
#[inline]
fn forward_next(log_trans: &[f64], prev: &[f64], log_em: &[f64], out: &mut [f64]) -> f64 {
    let k = prev.len();
    for (j, (o, &e)) in out.iter_mut().zip(log_em).enumerate() {
        *o = log_sum_exp_by(k, |i| prev[i] + log_trans[i * k + j]) + e;
    }
    normalise_log(out)
}

/// The first Viterbi step: `out = ln pi + ln b_1`, shifted to a maximum of 0; returns the shift.
#[inline]
fn viterbi_first(log_start: &[f64], log_em: &[f64], out: &mut [f64]) -> f64 {
    for ((o, &s), &e) in out.iter_mut().zip(log_start).zip(log_em) {
        *o = s + e;
    }
    normalise_max(out)
}

/// One Viterbi step (the recursion `delta_t(j) = b_t(j) max_i delta_{t-1}(i) A(i, j)`), shifted
/// to a maximum of 0; returns the shift. The back-pointer is the last maximising `i`
/// (hmmlearn's rule).
#[inline]
fn viterbi_next(
    log_trans: &[f64],
    prev: &[f64],
    log_em: &[f64],
    out: &mut [f64],
    mut back: Option<&mut [usize]>,
) -> f64 {
    let k = prev.len();
    for (j, (o, &e)) in out.iter_mut().zip(log_em).enumerate() {
        let mut best = f64::NEG_INFINITY;
        let mut arg = 0;
        for (i, &p) in prev.iter().enumerate() {
            let v = p + log_trans[i * k + j];
            if v >= best {
                best = v;
                arg = i;
            }
        }
        *o = best + e;
        if let Some(b) = back.as_deref_mut() {
            b[j] = arg;
        }
    }
    normalise_max(out)
}

/// The first index of the largest value (hmmlearn's rule for the final Viterbi state).
fn first_argmax(v: &[f64]) -> usize {
    let mut arg = 0;
    let mut best = f64::NEG_INFINITY;
    for (i, &x) in v.iter().enumerate() {
        if x > best {
            best = x;
            arg = i;
        }
    }
    arg
}

fn check_log_likelihood(t: usize, state: usize, value: f64) -> Result<(), HmmError> {
    if value.is_nan() || value == f64::INFINITY {
        Err(HmmError::InvalidLogLikelihood { t, state, value })
    } else {
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// The model and the batch algorithms.

/// A hidden Markov model: initial distribution, transition matrix and an emission model.
#[derive(Debug, Clone, PartialEq)]
pub struct Hmm<E> {
    n_states: usize,
    startprob: Vec<f64>,
    transmat: Vec<f64>,
    log_start: Vec<f64>,
    log_trans: Vec<f64>,
    emission: E,
}

/// The most probable state path of a sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct ViterbiPath {
    /// The states, one per observation.
    pub states: Vec<usize>,
    /// The joint log-probability of the path and the observations, `max_z ln P(x, z)`.
    pub log_prob: f64,
}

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

/// Log-emissions of a whole sequence, `T x K` row-major.
struct Table {
    k: usize,
    values: Vec<f64>,
}

impl Table {
    fn len(&self) -> usize {
        self.values.len() / self.k
    }

    fn row(&self, t: usize) -> &[f64] {
        &self.values[t * self.k..(t + 1) * self.k]
    }
}

/// The stored forward pass: normalised `ln P(z_t | x_1..t)` and `ln c_t` per step.
struct ForwardPass {
    log_alpha: Vec<f64>,
    log_c: Vec<f64>,
}

impl<E: Emission> Hmm<E> {
    /// A model from its initial distribution (one entry per state), its transition matrix (row
    /// `i`: the distribution of the next state after state `i`) and its emissions, which must
    /// describe the same number of states. Every probability row must be non-negative and sum to
    /// 1 within [`ROW_SUM_TOLERANCE`].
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
        Ok(Self {
            n_states: k,
            log_start: startprob.iter().map(|p| p.ln()).collect(),
            log_trans: transmat.iter().map(|p| p.ln()).collect(),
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

    fn table<O: Borrow<E::Obs>>(&self, seq: &[O]) -> Result<Table, HmmError> {
        if seq.is_empty() {
            return Err(HmmError::EmptySequence);
        }
        let k = self.n_states;
        let mut values = Vec::with_capacity(seq.len().saturating_mul(k));
        for (t, o) in seq.iter().enumerate() {
            let obs = o.borrow();
            self.emission
                .check_observation(obs)
                .map_err(|error| HmmError::Observation { t, error })?;
            for s in 0..k {
                let v = self.emission.log_likelihood(s, obs);
                check_log_likelihood(t, s, v)?;
                values.push(v);
            }
        }
        Ok(Table { k, values })
    }

    /// `ln P(x_1..T)` by the forward algorithm, or `-inf` if the sequence is impossible.
    fn forward_log_likelihood(&self, table: &Table) -> f64 {
        let k = self.n_states;
        let mut cur = vec![0.0; k];
        let mut next = vec![0.0; k];
        let mut total = forward_first(&self.log_start, table.row(0), &mut cur);
        for t in 1..table.len() {
            if total == f64::NEG_INFINITY {
                break;
            }
            total += forward_next(&self.log_trans, &cur, table.row(t), &mut next);
            std::mem::swap(&mut cur, &mut next);
        }
        total
    }

    fn forward_pass(&self, table: &Table) -> Result<ForwardPass, HmmError> {
        let (k, n) = (self.n_states, table.len());
        let mut log_alpha = vec![0.0; n * k];
        let mut log_c = Vec::with_capacity(n);
        let c = forward_first(&self.log_start, table.row(0), &mut log_alpha[..k]);
        log_c.push(c);
        for t in 1..n {
            if log_c[t - 1] == f64::NEG_INFINITY {
                break;
            }
            let (done, rest) = log_alpha.split_at_mut(t * k);
            let c = forward_next(
                &self.log_trans,
                &done[(t - 1) * k..],
                table.row(t),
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
    fn backward_pass(&self, table: &Table, log_c: &[f64]) -> Vec<f64> {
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
    fn gammas(&self, fwd: &ForwardPass, log_beta: &[f64]) -> Vec<Vec<f64>> {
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

    fn viterbi_table(&self, table: &Table) -> Result<ViterbiPath, HmmError> {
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

    /// The Viterbi algorithm: the most probable state path and its joint log-probability
    /// `max_z ln P(x, z)`. Ties go as in hmmlearn: the final state is the first maximising
    /// index, each back-pointer the last.
    pub fn viterbi<O: Borrow<E::Obs>>(&self, seq: &[O]) -> Result<ViterbiPath, HmmError> {
        let table = self.table(seq)?;
        self.viterbi_table(&table)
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

// ---------------------------------------------------------------------------------------------
// Online algorithms.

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

    fn check_model<E: Emission>(&self, hmm: &Hmm<E>) -> Result<(), HmmError> {
        if hmm.n_states() != self.k {
            return Err(HmmError::StateCount {
                what: "online filter",
                expected: self.k,
                got: hmm.n_states(),
            });
        }
        Ok(())
    }

    /// Adds one observation; returns its predictive log-likelihood `ln P(x_t | x_1..t-1)`
    /// (`-inf` if it is impossible). On an error nothing changes.
    pub fn update<E: Emission>(&mut self, hmm: &Hmm<E>, obs: &E::Obs) -> Result<f64, HmmError> {
        self.check_model(hmm)?;
        let t = self.ticks;
        hmm.emission
            .check_observation(obs)
            .map_err(|error| HmmError::Observation { t, error })?;
        for (s, slot) in self.log_em.iter_mut().enumerate() {
            let v = hmm.emission.log_likelihood(s, obs);
            check_log_likelihood(t, s, v)?;
            *slot = v;
        }
        Ok(self.advance(hmm))
    }

    /// Adds one observation given as its per-state log-likelihoods `ln p(x_t | s)`.
    pub fn update_log_emissions<E: Emission>(
        &mut self,
        hmm: &Hmm<E>,
        log_emissions: &[f64],
    ) -> Result<f64, HmmError> {
        self.check_model(hmm)?;
        if log_emissions.len() != self.k {
            return Err(HmmError::WrongLength {
                at: Location::field("log_emissions"),
                what: "entries",
                expected: self.k,
                got: log_emissions.len(),
            });
        }
        for (s, &v) in log_emissions.iter().enumerate() {
            check_log_likelihood(self.ticks, s, v)?;
        }
        self.log_em.copy_from_slice(log_emissions);
        Ok(self.advance(hmm))
    }

    fn advance<E>(&mut self, hmm: &Hmm<E>) -> f64 {
        let step = |em: &[f64], prev: &[f64], out: &mut [f64], first: bool| {
            if first {
                forward_first(&hmm.log_start, em, out)
            } else {
                forward_next(&hmm.log_trans, prev, em, out)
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
            Memory::Forgetting { factor } => self.discounted = factor * self.discounted + c,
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

    fn check_model<E: Emission>(&self, hmm: &Hmm<E>) -> Result<(), HmmError> {
        if hmm.n_states() != self.k {
            return Err(HmmError::StateCount {
                what: "online Viterbi decoder",
                expected: self.k,
                got: hmm.n_states(),
            });
        }
        Ok(())
    }

    /// Adds one observation; returns the current best end state. On an error nothing changes.
    pub fn update<E: Emission>(&mut self, hmm: &Hmm<E>, obs: &E::Obs) -> Result<usize, HmmError> {
        self.check_model(hmm)?;
        let t = self.ticks;
        hmm.emission
            .check_observation(obs)
            .map_err(|error| HmmError::Observation { t, error })?;
        for (s, slot) in self.log_em.iter_mut().enumerate() {
            let v = hmm.emission.log_likelihood(s, obs);
            check_log_likelihood(t, s, v)?;
            *slot = v;
        }
        Ok(self.advance(hmm))
    }

    /// Adds one observation given as its per-state log-likelihoods `ln p(x_t | s)`.
    pub fn update_log_emissions<E: Emission>(
        &mut self,
        hmm: &Hmm<E>,
        log_emissions: &[f64],
    ) -> Result<usize, HmmError> {
        self.check_model(hmm)?;
        if log_emissions.len() != self.k {
            return Err(HmmError::WrongLength {
                at: Location::field("log_emissions"),
                what: "entries",
                expected: self.k,
                got: log_emissions.len(),
            });
        }
        for (s, &v) in log_emissions.iter().enumerate() {
            check_log_likelihood(self.ticks, s, v)?;
        }
        self.log_em.copy_from_slice(log_emissions);
        Ok(self.advance(hmm))
    }

    fn advance<E>(&mut self, hmm: &Hmm<E>) -> usize {
        let step = |em: &[f64], prev: &[f64], out: &mut [f64], first: bool| {
            if first {
                viterbi_first(&hmm.log_start, em, out)
            } else {
                viterbi_next(&hmm.log_trans, prev, em, out, None)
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

// ---------------------------------------------------------------------------------------------
// Baum-Welch.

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
    /// Re-estimate the emission matrix.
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
pub struct BaumWelchFit {
    /// The model after the last M-step.
    pub model: Hmm<Categorical>,
    /// `history[i]` is the total log-likelihood of all sequences under the parameters after `i`
    /// M-steps (hmmlearn's `monitor_.history`): `history[0]` belongs to the starting model, and
    /// the final model's log-likelihood is not in it.
    pub history: Vec<f64>,
    /// Whether EM stopped because the improvement fell below `tol` (rather than at `max_iter`).
    pub converged: bool,
}

struct Counts {
    start: Vec<f64>,
    trans: Vec<f64>,
    emis: Vec<f64>,
}

/// One E-step: expected counts and the total log-likelihood.
fn e_step<S: AsRef<[usize]>>(
    model: &Hmm<Categorical>,
    sequences: &[S],
) -> Result<(Counts, f64), HmmError> {
    let k = model.n_states;
    let m = model.emission.n_symbols;
    let mut counts = Counts {
        start: vec![0.0; k],
        trans: vec![0.0; k * k],
        emis: vec![0.0; k * m],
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
        for (&symbol, g) in seq.iter().zip(&gamma) {
            for (i, gi) in g.iter().enumerate() {
                counts.emis[i * m + symbol] += gi;
            }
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

/// Normalises each row of `counts`; a row with no counts keeps the old row.
fn normalised_rows(counts: &[f64], old: &[f64], cols: usize) -> Vec<Vec<f64>> {
    counts
        .chunks(cols)
        .zip(old.chunks(cols))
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

/// Baum-Welch (EM) re-estimation of a categorical HMM's initial distribution, transition matrix
/// and emission matrix from several sequences, trained jointly (plain maximum likelihood, no
/// priors), as hmmlearn's `CategoricalHMM.fit` with `init_params=""`:
/// - startprob: the sum over sequences of `gamma_0`, normalised;
/// - transmat: the sum over sequences and `t` of `xi_t`, normalised per row (a length-1 sequence
///   adds nothing);
/// - emissionprob: the sum of `gamma_t(s)` over the `t` where `x_t = k`, normalised per row.
///
/// A row with no expected counts (a state never visited, or never left) keeps its old values;
/// zero probabilities stay zero. Each iteration is an E-step (whose total log-likelihood is
/// appended to the history) followed by an M-step; see [`BaumWelchFit::history`].
pub fn baum_welch<S: AsRef<[usize]>>(
    start: &Hmm<Categorical>,
    sequences: &[S],
    config: &BaumWelchConfig,
) -> Result<BaumWelchFit, HmmError> {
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
    let m = start.emission.n_symbols;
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
            Categorical::new(&normalised_rows(&counts.emis, &model.emission.prob, m))?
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
