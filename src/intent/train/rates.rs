//! Maximum-likelihood rates: the exponential rate, and the truncated exponential's rate on
//! `[0, upper]` (by its mean), with its mean and variance.

use super::TrainError;

/// The mean of the present (non-NaN) samples, after checking each lies in `[lower, upper]`.
fn checked_mean(
    samples: &[f64],
    lower: f64,
    upper: f64,
    what: &'static str,
) -> Result<f64, TrainError> {
    let mut sum = 0.0;
    let mut n = 0usize;
    for (index, &value) in samples.iter().enumerate() {
        if value.is_nan() {
            continue;
        }
        if !(value.is_finite() && value >= lower && value <= upper) {
            return Err(TrainError::SampleOutOfRange {
                index,
                value,
                lower,
                upper,
            });
        }
        sum += value;
        n += 1;
    }
    if n == 0 {
        return Err(TrainError::NoSamples { what });
    }
    Ok(sum / n as f64)
}

/// The maximum-likelihood rate of an exponential density `rate exp(-rate x)` on `[0, inf)`:
/// `1 / mean` (the root of `d/d rate sum_i (ln rate - rate x_i) = n / rate - sum_i x_i = 0`).
pub fn exponential_rate_mle(samples: &[f64]) -> Result<f64, TrainError> {
    let mean = checked_mean(samples, 0.0, f64::INFINITY, "an exponential rate")?;
    if mean <= 0.0 {
        return Err(TrainError::DegenerateMean {
            mean,
            reason: "every sample is 0, so the rate would be infinite",
        });
    }
    Ok(1.0 / mean)
}

/// `phi(a) = 1/a - 1/(e^a - 1)`: the mean of the truncated exponential on `[0, 1]` with rate
/// `a`. `phi(0) = 1/2`, decreasing, `phi(-a) = 1 - phi(a)`.
fn unit_mean(a: f64) -> f64 {
    if a.abs() < 1e-2 {
        let a2 = a * a;
        0.5 - a / 12.0 + a * a2 / 720.0 - a * a2 * a2 / 30240.0
    } else if a > 0.0 {
        1.0 / a - 1.0 / a.exp_m1()
    } else {
        1.0 - unit_mean(-a)
    }
}

/// `v(a) = -phi'(a) = 1/a^2 - 1/(4 sinh^2(a/2))`: the variance of the truncated exponential on
/// `[0, 1]` with rate `a`. Even in `a`, `v(0) = 1/12`.
fn unit_variance(a: f64) -> f64 {
    let a = a.abs();
    if a < 0.1 {
        let a2 = a * a;
        1.0 / 12.0 - a2 / 240.0 + a2 * a2 / 6048.0 - a2 * a2 * a2 / 172800.0
    } else {
        let s = (a / 2.0).sinh();
        1.0 / (a * a) - 1.0 / (4.0 * s * s)
    }
}

fn check_upper(upper: f64) -> Result<(), TrainError> {
    if upper.is_finite() && upper > 0.0 {
        Ok(())
    } else {
        Err(TrainError::InvalidParameter {
            field: "upper",
            value: upper,
            expected: "a finite upper bound above zero",
        })
    }
}

/// The mean of the truncated exponential `rate exp(-rate x) / (1 - exp(-rate upper))` on
/// `[0, upper]`: `1/rate - upper / (exp(rate upper) - 1)`, continuous through `rate = 0`
/// (`upper / 2`). NaN for an invalid `upper`.
pub fn truncated_exponential_mean(rate: f64, upper: f64) -> f64 {
    if check_upper(upper).is_err() {
        return f64::NAN;
    }
    upper * unit_mean(rate * upper)
}

/// The variance of the same truncated exponential: `1/rate^2 - upper^2 / (4 sinh^2(rate upper /
/// 2))`, `upper^2 / 12` at `rate = 0`. It is also the Fisher information of one sample about
/// `rate`, so the rate MLE from `n` samples has standard error about `1 / sqrt(n variance)`.
pub fn truncated_exponential_variance(rate: f64, upper: f64) -> f64 {
    if check_upper(upper).is_err() {
        return f64::NAN;
    }
    upper * upper * unit_variance(rate * upper)
}

/// Solves `phi(a) = mu` for `mu` in `(0, 1/2]`, `a >= 0`, by Newton's method safeguarded with
/// bisection on the bracket `[0, 1/mu]` (`phi(1/mu) < mu`).
fn solve_unit_mean(mu: f64) -> f64 {
    if mu >= 0.5 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0_f64, 1.0 / mu);
    let mut a = (12.0 * (0.5 - mu)).clamp(lo, hi);
    for _ in 0..200 {
        let f = unit_mean(a) - mu;
        if f == 0.0 {
            return a;
        }
        // phi is decreasing: f > 0 means the root is above a.
        if f > 0.0 {
            lo = a;
        } else {
            hi = a;
        }
        let slope = -unit_variance(a);
        let newton = a - f / slope;
        let next = if slope < 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - a).abs() <= 2.0 * f64::EPSILON * next.abs() || hi - lo <= 4.0 * f64::EPSILON * hi
        {
            return next;
        }
        a = next;
    }
    a
}

/// The truncated-exponential rate on `[0, upper]` whose mean is `mean`: the root of
/// `mean = 1/rate - upper / (exp(rate upper) - 1)` (the maximum-likelihood equation), for
/// `mean` strictly inside `(0, upper)`. The rate is positive for `mean < upper / 2`, zero at
/// `mean = upper / 2` (uniform) and negative above. Solved in `a = rate upper` by bracketed
/// Newton iteration to full double precision; the symmetry `phi(-a) = 1 - phi(a)` handles
/// `mean > upper / 2`.
pub fn truncated_exponential_rate_for_mean(mean: f64, upper: f64) -> Result<f64, TrainError> {
    check_upper(upper)?;
    if mean.is_nan() || mean <= 0.0 {
        return Err(TrainError::DegenerateMean {
            mean,
            reason: "at or below 0, the rate would be +infinity",
        });
    }
    if mean >= upper {
        return Err(TrainError::DegenerateMean {
            mean,
            reason: "at or above the upper bound, the rate would be -infinity",
        });
    }
    let mu = mean / upper;
    let a = if mu <= 0.5 {
        solve_unit_mean(mu)
    } else {
        -solve_unit_mean(1.0 - mu)
    };
    Ok(a / upper)
}

/// The maximum-likelihood rate of the truncated exponential on `[0, upper]` from samples in
/// `[0, upper]`: the log-likelihood `n ln(rate / (1 - e^{-rate upper})) - rate sum x` is
/// concave in `rate`, and its stationary point is where the model mean
/// `1/rate - upper / (exp(rate upper) - 1)` equals the sample mean
/// ([`truncated_exponential_rate_for_mean`]). Negative when the samples crowd towards `upper`.
pub fn truncated_exponential_rate_mle(samples: &[f64], upper: f64) -> Result<f64, TrainError> {
    check_upper(upper)?;
    let mean = checked_mean(samples, 0.0, upper, "a truncated exponential rate")?;
    truncated_exponential_rate_for_mean(mean, upper)
}
