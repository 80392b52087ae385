//! The report's section on trials in which the simulated person changes their mind: per mode,
//! how the trials ended, and per recogniser how long after the change it first named the new
//! target's object and how often its answers were right (judged against what the person was
//! heading for on each tick).

use std::fmt::Write as _;

use crate::intent::RecognizerKind;
use crate::report::stats::median;
use crate::report::TrialRecord;

use super::format::fmt_num;
use super::inputs::column;
use super::modes_present;

/// The `q`-quantile of some values (linear between order statistics; NaN if none).
fn quantile(x: &[f64], q: f64) -> f64 {
    let mut v: Vec<f64> = x.iter().copied().filter(|x| !x.is_nan()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let h = q * (v.len() - 1) as f64;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    v[lo] + (h - lo as f64) * (v[hi] - v[lo])
}

/// Median [first quartile, third quartile] of the values that are not NaN, and how many.
fn median_iqr(x: &[f64]) -> String {
    let v: Vec<f64> = x.iter().copied().filter(|x| !x.is_nan()).collect();
    if v.is_empty() {
        return "–".into();
    }
    format!(
        "{} [{}, {}]",
        fmt_num(median(&v), 2),
        fmt_num(quantile(&v, 0.25), 2),
        fmt_num(quantile(&v, 0.75), 2)
    )
}

/// Writes the section for `changes` (trials with a change of mind); nothing if there are none.
pub fn change_of_mind_section(w: &mut String, changes: &[TrialRecord], kept_apart: bool) {
    if changes.is_empty() {
        return;
    }
    let at: Vec<f64> = column(&changes.iter().collect::<Vec<_>>(), |t| t.change_at_s);
    let _ = writeln!(w, "## Changes of mind\n");
    let _ = writeln!(
        w,
        "In {} trials the simulated person set out for another target (the first target) and, \
         {} s into the trial, turned to the trial's target, which the trial must reach. {} \
         Switch is the time from the change to a \
         recogniser's first answer on the new target's object (median [quartiles], over the \
         trials where it came; `switched` counts them). Accuracy is over the answered ticks, \
         each judged against what the person was heading for on it.\n",
        changes.len(),
        fmt_num(median(&at), 2),
        if kept_apart {
            "These trials are kept out of the sections above."
        } else {
            "Every trial of the study is one: the sections above are over them, judged tick by \
             tick against what the person was heading for."
        }
    );
    let kinds: Vec<RecognizerKind> = RecognizerKind::ALL
        .iter()
        .copied()
        .filter(|k| changes.iter().all(|t| t.recognizer(*k).is_some()))
        .collect();
    let _ = write!(w, "| mode | trials | success | time (s, median) |");
    for k in &kinds {
        let a = k.abbreviation();
        let _ = write!(w, " {a} switch (s) | {a} switched | {a} acc. |");
    }
    let _ = writeln!(w);
    let _ = writeln!(w, "|{}", "---|".repeat(4 + 3 * kinds.len()));
    for mode in modes_present(changes) {
        let sel: Vec<&TrialRecord> = changes.iter().filter(|t| t.mode == mode).collect();
        let ok: Vec<&TrialRecord> = sel.iter().copied().filter(|t| t.success).collect();
        let _ = write!(
            w,
            "| {} | {} | {}/{} | {} |",
            mode.name(),
            sel.len(),
            ok.len(),
            sel.len(),
            fmt_num(median(&column(&ok, |t| t.completion_time_s)), 2)
        );
        for k in &kinds {
            let stats: Vec<_> = sel.iter().filter_map(|t| t.recognizer(*k)).collect();
            let switch: Vec<f64> = stats.iter().map(|s| s.switch_time_s).collect();
            let switched = switch.iter().filter(|x| !x.is_nan()).count();
            let acc: Vec<f64> = stats
                .iter()
                .map(|s| s.accuracy)
                .filter(|x| !x.is_nan())
                .collect();
            let _ = write!(
                w,
                " {} | {switched}/{} | {} |",
                median_iqr(&switch),
                stats.len(),
                fmt_num(crate::report::stats::mean(&acc), 3)
            );
        }
        let _ = writeln!(w);
    }
    let _ = writeln!(w);
}

#[cfg(test)]
mod tests {
    use super::quantile;

    #[test]
    fn quartiles_interpolate_between_order_statistics() {
        let x = [4.0, 1.0, f64::NAN, 3.0, 2.0];
        assert_eq!(quantile(&x, 0.5), 2.5);
        assert_eq!(quantile(&x, 0.25), 1.75);
        assert_eq!(quantile(&x, 0.75), 3.25);
        assert!(quantile(&[f64::NAN], 0.5).is_nan());
    }
}
