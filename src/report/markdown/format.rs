//! How the report writes numbers, intervals and p-values.

use crate::report::stats::{MeanInterval, Wilcoxon};

pub(super) fn fmt_num(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "–".into()
    }
}

pub(super) fn fmt_ci(ci: &MeanInterval, digits: usize) -> String {
    if ci.low.is_finite() {
        format!(
            "{} [{}, {}]",
            fmt_num(ci.mean, digits),
            fmt_num(ci.low, digits),
            fmt_num(ci.high, digits)
        )
    } else {
        fmt_num(ci.mean, digits)
    }
}

pub(super) fn fmt_p(w: &Wilcoxon) -> String {
    if w.p_value.is_nan() {
        "– (no differences)".into()
    } else if w.p_value < 1e-4 {
        format!("{:.1e}", w.p_value)
    } else {
        format!("{:.4}", w.p_value)
    }
}
