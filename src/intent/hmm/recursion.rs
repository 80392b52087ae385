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
