//! The per-step recursions, shared by the batch and the online algorithms (so an online run
//! reproduces the batch numbers bit for bit).

/// `ln sum_i exp(f(i))` over `i < n`, with the largest term factored out.
#[inline]
pub(super) fn log_sum_exp_by(n: usize, f: impl Fn(usize) -> f64) -> f64 {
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
pub(super) fn normalise_log(v: &mut [f64]) -> f64 {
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
pub(super) fn normalise_max(v: &mut [f64]) -> f64 {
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
pub(super) fn forward_first(log_start: &[f64], log_em: &[f64], out: &mut [f64]) -> f64 {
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
pub(super) fn forward_next(
    log_trans: &[f64],
    prev: &[f64],
    log_em: &[f64],
    out: &mut [f64],
) -> f64 {
    let k = prev.len();
    for (j, (o, &e)) in out.iter_mut().zip(log_em).enumerate() {
        *o = log_sum_exp_by(k, |i| prev[i] + log_trans[i * k + j]) + e;
    }
    normalise_log(out)
}

/// [`forward_next`] with the sum over the previous states taken in probability space,
/// `ln sum_i exp(prev_i - m) A(i, j) + m` with `m = max prev` and `trans` the linear `A`
/// (`log_trans` its logarithm): `k` exponentials a step instead of `k^2`, the same value to
/// rounding. A sum that underflows (every state that leads to `j` nearly impossible) is taken
/// in log space instead, so nothing that log space keeps finite becomes impossible.
#[inline]
pub(super) fn forward_next_linear(
    trans: &[f64],
    log_trans: &[f64],
    prev: &[f64],
    log_em: &[f64],
    scratch: &mut [f64],
    out: &mut [f64],
) -> f64 {
    let k = prev.len();
    let m = prev.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !m.is_finite() {
        return forward_next(log_trans, prev, log_em, out);
    }
    for (p, &v) in scratch.iter_mut().zip(prev) {
        *p = (v - m).exp();
    }
    for (j, (o, &e)) in out.iter_mut().zip(log_em).enumerate() {
        let mut s = 0.0;
        for (i, &p) in scratch.iter().enumerate() {
            s += p * trans[i * k + j];
        }
        *o = if s >= f64::MIN_POSITIVE {
            m + s.ln() + e
        } else {
            log_sum_exp_by(k, |i| prev[i] + log_trans[i * k + j]) + e
        };
    }
    normalise_log(out)
}

/// The first Viterbi step: `out = ln pi + ln b_1`, shifted to a maximum of 0; returns the shift.
#[inline]
pub(super) fn viterbi_first(log_start: &[f64], log_em: &[f64], out: &mut [f64]) -> f64 {
    for ((o, &s), &e) in out.iter_mut().zip(log_start).zip(log_em) {
        *o = s + e;
    }
    normalise_max(out)
}

/// One Viterbi step (the recursion `delta_t(j) = b_t(j) max_i delta_{t-1}(i) A(i, j)`), shifted
/// to a maximum of 0; returns the shift. The back-pointer is the last maximising `i`
/// (hmmlearn's rule).
#[inline]
pub(super) fn viterbi_next(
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
pub(super) fn first_argmax(v: &[f64]) -> usize {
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::ChaCha8Rng;
    use rand::{RngExt, SeedableRng};

    /// A random `k x k` stochastic matrix with some zeros, and its logarithm.
    fn random_chain(rng: &mut ChaCha8Rng, k: usize) -> (Vec<f64>, Vec<f64>) {
        let mut a: Vec<f64> = (0..k * k)
            .map(|_| {
                if rng.random::<f64>() < 0.2 {
                    0.0
                } else {
                    rng.random()
                }
            })
            .collect();
        for i in 0..k {
            a[i * k + i] += 0.1;
            let s: f64 = a[i * k..(i + 1) * k].iter().sum();
            a[i * k..(i + 1) * k].iter_mut().for_each(|x| *x /= s);
        }
        let log_a = a.iter().map(|p| p.ln()).collect();
        (a, log_a)
    }

    fn linear_step(a: &[f64], log_a: &[f64], prev: &[f64], em: &[f64]) -> (f64, Vec<f64>) {
        let k = prev.len();
        let (mut scratch, mut out) = (vec![0.0; k], vec![0.0; k]);
        let c = forward_next_linear(a, log_a, prev, em, &mut scratch, &mut out);
        (c, out)
    }

    #[test]
    fn the_probability_space_step_is_the_log_space_step() {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let mut worst = 0.0_f64;
        for k in [1, 2, 4, 7] {
            for _ in 0..200 {
                let (a, log_a) = random_chain(&mut rng, k);
                let mut prev: Vec<f64> = (0..k).map(|_| -30.0 * rng.random::<f64>()).collect();
                normalise_log(&mut prev);
                let em: Vec<f64> = (0..k).map(|_| -20.0 * rng.random::<f64>()).collect();
                let mut want = vec![0.0; k];
                let want_c = forward_next(&log_a, &prev, &em, &mut want);
                let (c, got) = linear_step(&a, &log_a, &prev, &em);
                worst = worst.max((c - want_c).abs());
                for (g, w) in got.iter().zip(&want) {
                    if w.is_finite() {
                        worst = worst.max((g - w).abs());
                    } else {
                        assert_eq!(g, w);
                    }
                }
            }
        }
        assert!(worst < 1e-12, "differs by {worst:e}");
    }

    #[test]
    fn a_sum_that_underflows_is_taken_in_log_space() {
        // State 1 is reached only from state 0, whose log-probability (-800) underflows exp:
        // in probability space its successor would be impossible, in log space it is not.
        let a = [0.5, 0.5, 0.0, 1.0];
        let log_a: Vec<f64> = a.iter().map(|p: &f64| p.ln()).collect();
        let prev = [-800.0, 0.0];
        let em = [0.0, 0.0];
        let mut want = vec![0.0; 2];
        let want_c = forward_next(&log_a, &prev, &em, &mut want);
        let (c, got) = linear_step(&a, &log_a, &prev, &em);
        assert!(
            got[0].is_finite() && (got[0] - want[0]).abs() < 1e-9,
            "{got:?} {want:?}"
        );
        assert!((got[1] - want[1]).abs() < 1e-12 && (c - want_c).abs() < 1e-12);
        // Every previous state impossible: the log-space step's answer, -inf everywhere.
        let (c, got) = linear_step(&a, &log_a, &[f64::NEG_INFINITY; 2], &em);
        assert_eq!(c, f64::NEG_INFINITY);
        assert!(got.iter().all(|x| *x == f64::NEG_INFINITY));
    }
}
