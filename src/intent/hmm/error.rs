//! What can be wrong with a model's parameters, a sequence or one observation.

use std::fmt;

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
    /// A probability row does not sum to 1 within [`ROW_SUM_TOLERANCE`](super::ROW_SUM_TOLERANCE).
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
    /// Re-estimation found no finite maximum-likelihood value for a parameter.
    #[error("`{at}` has no maximum-likelihood value: the weighted mean of its values is {mean}, {reason}")]
    NoMaximum {
        /// The parameter.
        at: Location,
        /// The posterior-weighted mean of the values it is fitted to.
        mean: f64,
        /// Why no finite value fits.
        reason: &'static str,
    },
}
