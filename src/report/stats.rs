//! The statistics of figures and reports: means with Student-t 95% intervals, and the Wilcoxon
//! signed-rank test for paired comparisons (exact for small samples without ties, as scipy's
//! `wilcoxon` does; the normal approximation with the tie correction otherwise).

/// Mean of `x` (NaN for none).
pub fn mean(x: &[f64]) -> f64 {
    if x.is_empty() {
        return f64::NAN;
    }
    x.iter().sum::<f64>() / x.len() as f64
}

/// Sample standard deviation (`n - 1` in the denominator; NaN for fewer than two values).
pub fn std_dev(x: &[f64]) -> f64 {
    if x.len() < 2 {
        return f64::NAN;
    }
    let m = mean(x);
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

/// Median (NaN for none).
pub fn median(x: &[f64]) -> f64 {
    if x.is_empty() {
        return f64::NAN;
    }
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

/// Regularised incomplete beta function `I_x(a, b)` (continued fraction, Numerical Recipes
/// section 6.4).
pub fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front =
        libm::lgamma(a + b) - libm::lgamma(a) - libm::lgamma(b) + a * x.ln() + b * (1.0 - x).ln();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_continued_fraction(a, b, x) / a
    } else {
        1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b
    }
}

/// What keeps the continued fraction's terms off zero (Lentz's method).
const TINY: f64 = 1e-300;

/// One term `aa` of the continued fraction by Lentz's method: `d` and `c` updated, and the
/// factor `d c` the fraction is multiplied by returned.
fn lentz_step(aa: f64, c: &mut f64, d: &mut f64) -> f64 {
    *d = 1.0 + aa * *d;
    if d.abs() < TINY {
        *d = TINY;
    }
    *c = 1.0 + aa / *c;
    if c.abs() < TINY {
        *c = TINY;
    }
    *d = 1.0 / *d;
    *d * *c
}

fn beta_continued_fraction(a: f64, b: f64, x: f64) -> f64 {
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=300 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        h *= lentz_step(aa, &mut c, &mut d);
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        let del = lentz_step(aa, &mut c, &mut d);
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// Student-t cumulative distribution with `dof` degrees of freedom.
pub fn student_t_cdf(t: f64, dof: f64) -> f64 {
    let x = dof / (dof + t * t);
    let tail = 0.5 * incomplete_beta(dof / 2.0, 0.5, x);
    if t >= 0.0 {
        1.0 - tail
    } else {
        tail
    }
}

/// The `p` quantile of Student's t with `dof` degrees of freedom (bisection on the CDF).
pub fn student_t_quantile(p: f64, dof: f64) -> f64 {
    if !(0.0..=1.0).contains(&p) || dof <= 0.0 {
        return f64::NAN;
    }
    if p == 0.5 {
        return 0.0;
    }
    let (mut lo, mut hi) = (-1e3, 1e3);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if student_t_cdf(mid, dof) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Standard normal cumulative distribution.
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// A mean with its two-sided 95% Student-t confidence interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanInterval {
    /// Number of values.
    pub n: usize,
    /// Their mean.
    pub mean: f64,
    /// Lower end of the 95% interval (NaN for fewer than two values).
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

impl MeanInterval {
    /// The mean of `x` and its 95% interval `mean +- t(0.975, n-1) s / sqrt(n)`.
    pub fn of(x: &[f64]) -> Self {
        let n = x.len();
        let m = mean(x);
        if n < 2 {
            return Self {
                n,
                mean: m,
                low: f64::NAN,
                high: f64::NAN,
            };
        }
        let half = student_t_quantile(0.975, (n - 1) as f64) * std_dev(x) / (n as f64).sqrt();
        Self {
            n,
            mean: m,
            low: m - half,
            high: m + half,
        }
    }
}

/// How a Wilcoxon p-value was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WilcoxonMethod {
    /// The exact null distribution of the rank sum (no ties, no zeros, at most 50 pairs).
    Exact,
    /// Every sign assignment of the ranks enumerated (ties or zeros, at most 13 pairs).
    Permutation,
    /// The normal approximation with the tie correction, no continuity correction.
    Normal,
}

/// The outcome of a two-sided Wilcoxon signed-rank test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wilcoxon {
    /// Pairs with a non-zero difference (zeros are dropped, scipy's `zero_method="wilcox"`).
    pub n: usize,
    /// The smaller of the positive and negative rank sums.
    pub statistic: f64,
    /// Two-sided p-value (NaN when every difference is zero).
    pub p_value: f64,
    /// How the p-value was computed.
    pub method: WilcoxonMethod,
}

/// Two-sided Wilcoxon signed-rank test of paired differences `d` against a median of zero,
/// choosing the method as `scipy.stats.wilcoxon(d, method="auto")` does (scipy 1.17): exact
/// without ties or zeros up to 50 pairs, an enumeration of sign flips with ties or zeros up to
/// 13 pairs, the normal approximation otherwise. NaN differences are left out.
pub fn wilcoxon_signed_rank(d: &[f64]) -> Wilcoxon {
    let all: Vec<f64> = d.iter().copied().filter(|v| !v.is_nan()).collect();
    let mut nz: Vec<f64> = all.iter().copied().filter(|v| *v != 0.0).collect();
    let n = nz.len();
    let n_zero = all.len() - n;
    if n == 0 {
        return Wilcoxon {
            n,
            statistic: 0.0,
            p_value: f64::NAN,
            method: WilcoxonMethod::Normal,
        };
    }
    nz.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    // Average ranks of tied magnitudes.
    let mut ranks = vec![0.0; n];
    let mut tie_term = 0.0;
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && nz[j + 1].abs() == nz[i].abs() {
            j += 1;
        }
        let r = (i + j) as f64 / 2.0 + 1.0;
        for rank in ranks.iter_mut().take(j + 1).skip(i) {
            *rank = r;
        }
        let t = (j - i + 1) as f64;
        tie_term += t * t * t - t;
        i = j + 1;
    }
    let w_plus: f64 = nz
        .iter()
        .zip(&ranks)
        .filter(|(v, _)| **v > 0.0)
        .map(|(_, r)| r)
        .sum();
    let total = (n * (n + 1)) as f64 / 2.0;
    let statistic = w_plus.min(total - w_plus);
    let method = if tie_term == 0.0 && n_zero == 0 && all.len() <= 50 {
        WilcoxonMethod::Exact
    } else if all.len() <= 13 {
        WilcoxonMethod::Permutation
    } else {
        WilcoxonMethod::Normal
    };
    let p_value = match method {
        WilcoxonMethod::Exact => {
            // Number of subsets of {1..n} with each rank sum.
            let max = n * (n + 1) / 2;
            let mut counts = vec![0.0f64; max + 1];
            counts[0] = 1.0;
            for k in 1..=n {
                for s in (k..=max).rev() {
                    counts[s] += counts[s - k];
                }
            }
            let lower: f64 = counts[..=(statistic as usize)].iter().sum::<f64>();
            (2.0 * lower / 2f64.powi(n as i32)).min(1.0)
        }
        WilcoxonMethod::Permutation => {
            // Every assignment of signs to the (averaged) ranks; the sums are multiples of 0.5,
            // so comparing doubled sums as integers is exact.
            let doubled: Vec<i64> = ranks.iter().map(|r| (2.0 * r).round() as i64).collect();
            let observed = (2.0 * w_plus).round() as i64;
            let (mut below, mut above) = (0u64, 0u64);
            for mask in 0u32..(1 << n) {
                let s: i64 = (0..n)
                    .filter(|k| mask & (1 << k) != 0)
                    .map(|k| doubled[k])
                    .sum();
                below += (s <= observed) as u64;
                above += (s >= observed) as u64;
            }
            (2.0 * below.min(above) as f64 / (1u64 << n) as f64).min(1.0)
        }
        WilcoxonMethod::Normal => {
            let nf = n as f64;
            let var = nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0 - tie_term / 48.0;
            let z = (statistic - total / 2.0) / var.sqrt();
            (2.0 * normal_cdf(z)).min(1.0)
        }
    };
    Wilcoxon {
        n,
        statistic,
        p_value,
        method,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_the_printed_table() {
        // Two-sided 95% critical values from any statistics table.
        for (dof, t) in [
            (1.0, 12.706),
            (2.0, 4.303),
            (5.0, 2.571),
            (10.0, 2.228),
            (30.0, 2.042),
        ] {
            assert!(
                (student_t_quantile(0.975, dof) - t).abs() < 5e-4,
                "dof {dof}"
            );
        }
    }

    #[test]
    fn exact_wilcoxon_matches_a_hand_count() {
        // d = 1, 2, 3 all positive: W- = 0, P(W <= 0) = 1/8, two-sided 1/4.
        let w = wilcoxon_signed_rank(&[1.0, 2.0, 3.0]);
        assert_eq!(w.statistic, 0.0);
        assert!((w.p_value - 0.25).abs() < 1e-15);
        assert_eq!(w.method, WilcoxonMethod::Exact);
    }
}
