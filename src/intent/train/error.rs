//! The estimators' errors.

/// Errors of the estimators.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum TrainError {
    /// There is nothing to estimate from.
    #[error("no samples to estimate {what} from")]
    NoSamples {
        /// The quantity.
        what: &'static str,
    },
    /// A sample lies outside the density's support (or is infinite).
    #[error("sample {index} = {value} is outside the support [{lower}, {upper}]")]
    SampleOutOfRange {
        /// The sample's index.
        index: usize,
        /// Its value.
        value: f64,
        /// The support's lower end.
        lower: f64,
        /// The support's upper end.
        upper: f64,
    },
    /// The sample mean sits at an end of the support, where the likelihood has no maximum.
    #[error("sample mean {mean}: {reason}")]
    DegenerateMean {
        /// The sample mean.
        mean: f64,
        /// Why no finite rate fits.
        reason: &'static str,
    },
    /// A parameter is out of range.
    #[error("`{field}` = {value}: expected {expected}")]
    InvalidParameter {
        /// The parameter.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
}
