//! Checks of probability rows, matrices and rates, and the flat row-major storage the models
//! keep them in.

use super::{HmmError, Location};

/// How far a probability row's sum may be from 1 and still be accepted.
pub const ROW_SUM_TOLERANCE: f64 = 1e-9;

pub(super) fn check_probabilities(at: Location, row: &[f64]) -> Result<(), HmmError> {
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
pub(super) fn check_shape<R: AsRef<[f64]>>(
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

pub(super) fn flatten<R: AsRef<[f64]>>(matrix: &[R]) -> Vec<f64> {
    matrix
        .iter()
        .flat_map(|r| r.as_ref().iter().copied())
        .collect()
}

/// `row * cols + col` for `col < cols`, or `None` (no overflow, no panic).
pub(super) fn flat_index(row: usize, cols: usize, col: usize) -> Option<usize> {
    if col >= cols {
        return None;
    }
    row.checked_mul(cols)?.checked_add(col)
}

/// The value at row `row`, column `col` of the row-major `values` with `cols` columns, or `None`.
pub(super) fn flat_get(values: &[f64], row: usize, cols: usize, col: usize) -> Option<f64> {
    flat_index(row, cols, col)
        .and_then(|i| values.get(i))
        .copied()
}

/// `ln_norm - rate x` for the rate and log-normaliser of `state` in dimension `dim`, both
/// row-major with `n_dims` columns (`-inf` if either is unknown): the log-density of an
/// exponential (`ln_norm = ln rate`) or truncated exponential at an `x` in its support.
pub(super) fn rate_log_density(
    rates: &[f64],
    ln_norms: &[f64],
    state: usize,
    n_dims: usize,
    dim: usize,
    x: f64,
) -> f64 {
    match (
        flat_get(rates, state, n_dims, dim),
        flat_get(ln_norms, state, n_dims, dim),
    ) {
        (Some(r), Some(ln)) => ln - r * x,
        _ => f64::NEG_INFINITY,
    }
}

pub(super) fn rows_of(values: &[f64], cols: usize) -> Vec<Vec<f64>> {
    values.chunks(cols.max(1)).map(<[f64]>::to_vec).collect()
}

pub(super) fn check_rates<R: AsRef<[f64]>>(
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
