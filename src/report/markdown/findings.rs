//! The results held against the excerpt's findings (SPEC.md section 13), finding by finding.

use crate::intent::RecognizerKind;
use crate::report::stats::mean;
use crate::report::TrialRecord;
use crate::study::Mode;

use super::format::{fmt_num, fmt_p};
use super::inputs::{column, ordered_unique};
use super::{pairs, Paired, PhaseCounts, ReportInputs, FINE_PHASE_M};

/// One finding of the excerpt and what the results say.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// What the excerpt found.
    pub claim: &'static str,
    /// Agrees, partly agrees, disagrees, or cannot be judged from these results.
    pub verdict: Verdict,
    /// The measured evidence.
    pub evidence: String,
}

/// How a result stands against a finding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The results agree.
    Agrees,
    /// In part.
    Partly,
    /// They do not.
    Disagrees,
    /// The direction agrees but the test cannot tell it from chance (p >= 0.05).
    Inconclusive,
    /// The study lacks the trials to judge.
    NotTested,
}

impl Verdict {
    /// How the report writes the verdict.
    pub(super) fn text(&self) -> &'static str {
        match self {
            Verdict::Agrees => "agrees",
            Verdict::Partly => "agrees in part",
            Verdict::Disagrees => "disagrees",
            Verdict::Inconclusive => "inconclusive",
            Verdict::NotTested => "not tested by this study",
        }
    }
}

/// The results held against SPEC.md section 13, finding by finding.
pub fn assess_findings(inputs: &ReportInputs, targets: &[&str]) -> Vec<Finding> {
    let trials = &inputs.results.trials;
    let mut out = Vec::new();

    // 1. HMM fluctuates far less than maximum projection.
    let h: Vec<f64> = trials
        .iter()
        .map(|t| t.stats(RecognizerKind::Hmm).fluctuations as f64)
        .collect();
    let p: Vec<f64> = trials
        .iter()
        .map(|t| t.stats(RecognizerKind::MaxProjection).fluctuations as f64)
        .collect();
    let c = Paired::of(&h, &p);
    let significant = c.wilcoxon.p_value < 0.05;
    // How often maximum projection changes its answer for each change of the HMM's (infinite
    // when the HMM never changes and maximum projection does).
    let ratio = if c.mean_a > 0.0 {
        c.mean_b / c.mean_a
    } else if c.mean_b > 0.0 {
        f64::INFINITY
    } else {
        1.0
    };
    let smallest_p = 2.0 / 2f64.powi(c.wilcoxon.n.min(60) as i32);
    out.push(Finding {
        claim: "HMM recognition fluctuates far less than maximum projection.",
        verdict: if trials.is_empty() {
            Verdict::NotTested
        } else if ratio <= 1.0 {
            Verdict::Disagrees
        } else if !significant {
            Verdict::Inconclusive
        } else if ratio >= 2.0 {
            Verdict::Agrees
        } else {
            Verdict::Partly
        },
        evidence: format!(
            "maximum projection changes its answer {} times a trial against the HMM's {} \
             ({} as often; paired over {} trials, Wilcoxon p = {}{}).",
            fmt_num(c.mean_b, 1),
            fmt_num(c.mean_a, 1),
            if ratio.is_finite() {
                format!("{ratio:.1} times")
            } else {
                "infinitely".into()
            },
            h.len(),
            fmt_p(&c.wilcoxon),
            if significant {
                String::new()
            } else {
                format!(
                    "; the smallest p {} pairs can give is {:.3}",
                    c.wilcoxon.n, smallest_p
                )
            }
        ),
    });

    // 1b. Most of all in fine positioning and orienting.
    let sum = |f: fn(&PhaseCounts) -> u64| inputs.phases.iter().map(f).sum::<u64>() as f64;
    let coarse_s: f64 = inputs.phases.iter().map(|c| c.coarse_s).sum();
    let fine_s: f64 = inputs.phases.iter().map(|c| c.fine_s).sum();
    let rate = |n: f64, s: f64| if s > 0.0 { n / s } else { f64::NAN };
    let (hc, hf) = (
        rate(sum(|c| c.coarse_changes(RecognizerKind::Hmm)), coarse_s),
        rate(sum(|c| c.fine_changes(RecognizerKind::Hmm)), fine_s),
    );
    let (mc, mf) = (
        rate(
            sum(|c| c.coarse_changes(RecognizerKind::MaxProjection)),
            coarse_s,
        ),
        rate(
            sum(|c| c.fine_changes(RecognizerKind::MaxProjection)),
            fine_s,
        ),
    );
    let (gap_coarse, gap_fine) = (mc - hc, mf - hf);
    out.push(Finding {
        claim: "The difference is largest in fine positioning and orienting.",
        verdict: if fine_s == 0.0 || coarse_s == 0.0 {
            Verdict::NotTested
        } else if gap_fine > gap_coarse {
            Verdict::Agrees
        } else {
            Verdict::Disagrees
        },
        evidence: format!(
            "changes per second, HMM against maximum projection: {} vs {} in the coarse approach \
             ({:.0} s of ticks), {} vs {} within {} mm of the target ({:.0} s); the gap is {} \
             per s coarse and {} per s fine.",
            fmt_num(hc, 2),
            fmt_num(mc, 2),
            coarse_s,
            fmt_num(hf, 2),
            fmt_num(mf, 2),
            FINE_PHASE_M * 1e3,
            fine_s,
            fmt_num(gap_coarse, 2),
            fmt_num(gap_fine, 2)
        ),
    });

    // 2. Maximum-projection assistance took about twice as long as HMM assistance for two of
    //    the three targets.
    let pairs_mh = pairs(trials, Mode::MaxProjection, Mode::Hmm);
    let mut per_target = Vec::new();
    let mut about_twice = 0;
    let mut longer = 0;
    let mut untimed = Vec::new();
    // A target is a label within one scene: the same label in two scenes is two targets.
    let scenes = ordered_unique(trials.iter().map(|t| t.scene.as_str()));
    let keyed: Vec<(&str, &str)> = scenes
        .iter()
        .flat_map(|sc| targets.iter().map(move |t| (*sc, *t)))
        .collect();
    for (scene, label) in keyed {
        let p: Vec<_> = pairs_mh
            .iter()
            .filter(|(a, _)| a.target == label && a.scene == scene)
            .collect();
        if p.is_empty() {
            continue;
        }
        let target = if scenes.len() > 1 {
            format!("{scene}:{label}")
        } else {
            label.to_string()
        };
        let ta = mean(
            &p.iter()
                .map(|(a, _)| a.completion_time_s)
                .collect::<Vec<_>>(),
        );
        let tb = mean(
            &p.iter()
                .map(|(_, b)| b.completion_time_s)
                .collect::<Vec<_>>(),
        );
        let ok_a = p.iter().filter(|(a, _)| a.success).count();
        let ok_b = p.iter().filter(|(_, b)| b.success).count();
        if ok_a == 0 && ok_b == 0 {
            // Every trial timed out in both modes: equal times measure the timeout, not the
            // assistance.
            untimed.push(format!(
                "`{target}` (0/{} and 0/{} succeeded)",
                p.len(),
                p.len()
            ));
            continue;
        }
        let ratio = ta / tb;
        if ratio >= 1.5 {
            about_twice += 1;
        }
        if ratio > 1.0 {
            longer += 1;
        }
        per_target.push(format!(
            "`{target}` {:.1} s vs {:.1} s ({:.2}x; {ok_a}/{} and {ok_b}/{} succeeded)",
            ta,
            tb,
            ratio,
            p.len(),
            p.len()
        ));
    }
    let n_targets = per_target.len();
    out.push(Finding {
        claim: "Maximum-projection assistance took about twice as long as HMM assistance for two of the three targets.",
        verdict: if n_targets < 2 {
            Verdict::NotTested
        } else if about_twice * 3 >= 2 * n_targets {
            Verdict::Agrees
        } else if longer * 2 > n_targets || about_twice > 0 {
            Verdict::Partly
        } else {
            Verdict::Disagrees
        },
        evidence: {
            let mut e = if n_targets == 0 {
                "no target has a successful max-projection or hmm trial to time.".to_string()
            } else {
                format!(
                    "mean time (timeouts counted at the timeout), max-projection vs hmm: {}. \
                     Max projection took at least 1.5 times as long for {about_twice} of \
                     {n_targets} timed targets and longer at all for {longer}.",
                    per_target.join("; ")
                )
            };
            if !untimed.is_empty() {
                e.push_str(&format!(
                    " Left out, every trial timed out in both modes: {}.",
                    untimed.join(", ")
                ));
            }
            if n_targets < 2 {
                e.push_str(" Fewer than two targets can be timed.");
            }
            e
        },
    });

    // 3. An unskilled subject fluctuates more than a skilled one.
    let by_skill = |skill: &str, f: fn(&TrialRecord) -> u32| -> (f64, f64) {
        let sel: Vec<&TrialRecord> = trials.iter().filter(|t| t.skill.name() == skill).collect();
        let per_trial = mean(&column(&sel, |t| f(t) as f64));
        let per_s = mean(&column(&sel, |t| {
            f(t) as f64 / t.completion_time_s.max(0.01)
        }));
        (per_trial, per_s)
    };
    let (hs, hu) = (
        by_skill("skilled", |t| t.stats(RecognizerKind::Hmm).fluctuations),
        by_skill("unskilled", |t| t.stats(RecognizerKind::Hmm).fluctuations),
    );
    let (ms, mu) = (
        by_skill("skilled", |t| {
            t.stats(RecognizerKind::MaxProjection).fluctuations
        }),
        by_skill("unskilled", |t| {
            t.stats(RecognizerKind::MaxProjection).fluctuations
        }),
    );
    let more = [hu.0 > hs.0, mu.0 > ms.0, hu.1 > hs.1, mu.1 > ms.1];
    let n_more = more.iter().filter(|b| **b).count();
    out.push(Finding {
        claim: "An unskilled subject fluctuates more than a skilled one.",
        verdict: if hs.0.is_nan() || hu.0.is_nan() {
            Verdict::NotTested
        } else if n_more == 4 {
            Verdict::Agrees
        } else if n_more > 0 {
            Verdict::Partly
        } else {
            Verdict::Disagrees
        },
        evidence: format!(
            "HMM changes per trial skilled {} vs unskilled {} ({} vs {} per s); maximum \
             projection {} vs {} ({} vs {} per s).",
            fmt_num(hs.0, 1),
            fmt_num(hu.0, 1),
            fmt_num(hs.1, 2),
            fmt_num(hu.1, 2),
            fmt_num(ms.0, 1),
            fmt_num(mu.0, 1),
            fmt_num(ms.1, 2),
            fmt_num(mu.1, 2)
        ),
    });
    out
}
