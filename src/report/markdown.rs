//! The markdown report (`report.md`): the study's design from the manifest, tables per mode and
//! subject, paired comparisons with 95% intervals and Wilcoxon p-values, and the results held
//! against the excerpt's findings (SPEC.md section 13), from the result files alone.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use crate::study::Mode;

use super::results::{Results, TickRow, TrialRow};
use super::stats::{mean, wilcoxon_signed_rank, MeanInterval, Wilcoxon};
use super::ReportError;

/// Distance to the true target below which a tick counts as fine positioning and orienting, m.
/// The excerpt separates a coarse approach from fine positioning without a number; 5 cm is
/// about one object's width in the default scene.
pub const FINE_PHASE_M: f64 = 0.05;

/// Each trial's recognition split into the coarse approach and fine positioning (from ticks).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PhaseCounts {
    /// Time spent farther than [`FINE_PHASE_M`] from the target, s.
    pub coarse_s: f64,
    /// Time spent within it, s.
    pub fine_s: f64,
    /// HMM changes of answer in the coarse phase.
    pub hmm_coarse: u64,
    /// HMM changes of answer in the fine phase.
    pub hmm_fine: u64,
    /// Maximum-projection changes of answer in the coarse phase.
    pub mp_coarse: u64,
    /// Maximum-projection changes of answer in the fine phase.
    pub mp_fine: u64,
}

/// Counts one recogniser's changes of answer tick by tick: a change is a new answer that
/// differs from the last non-empty one (SPEC.md section 11: an empty answer neither counts nor
/// breaks a run). Returns whether this tick's answer is a change.
fn is_change<'a>(last: &mut Option<&'a str>, answer: &'a str) -> bool {
    if answer.is_empty() {
        return false;
    }
    let changed = last.is_some_and(|l| l != answer);
    *last = Some(answer);
    changed
}

/// Splits a trial's ticks into phases and counts each recogniser's changes in each.
pub fn phase_counts(ticks: &[TickRow]) -> PhaseCounts {
    let mut c = PhaseCounts::default();
    let (mut last_hmm, mut last_mp) = (None, None);
    let mut t_prev = 0.0;
    for t in ticks {
        let fine = t.position_error_m < FINE_PHASE_M;
        let h = is_change(&mut last_hmm, &t.hmm_target) as u64;
        let m = is_change(&mut last_mp, &t.max_projection_target) as u64;
        let dt = (t.t_s - t_prev).max(0.0);
        t_prev = t.t_s;
        if fine {
            c.fine_s += dt;
            c.hmm_fine += h;
            c.mp_fine += m;
        } else {
            c.coarse_s += dt;
            c.hmm_coarse += h;
            c.mp_coarse += m;
        }
    }
    c
}

/// A paired comparison of one metric between two conditions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Paired {
    /// Mean of `a - b` with its 95% interval.
    pub difference: MeanInterval,
    /// Mean of `a`.
    pub mean_a: f64,
    /// Mean of `b`.
    pub mean_b: f64,
    /// The signed-rank test of the differences.
    pub wilcoxon: Wilcoxon,
}

impl Paired {
    /// Compares paired values.
    pub fn of(a: &[f64], b: &[f64]) -> Self {
        let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
        Self {
            difference: MeanInterval::of(&d),
            mean_a: mean(a),
            mean_b: mean(b),
            wilcoxon: wilcoxon_signed_rank(&d),
        }
    }
}

/// Trials of two modes matched on (scene, subject, target, repetition), in the order of the
/// first mode's trials.
pub fn pairs<'r>(trials: &'r [TrialRow], a: Mode, b: Mode) -> Vec<(&'r TrialRow, &'r TrialRow)> {
    type Key<'k> = (&'k str, &'k str, &'k str, u32);
    let key = |t: &'r TrialRow| -> Key<'r> {
        (
            t.scene.as_str(),
            t.subject.as_str(),
            t.target.as_str(),
            t.repetition,
        )
    };
    let of_b: BTreeMap<Key<'r>, &'r TrialRow> = trials
        .iter()
        .filter(|t| t.mode == b)
        .map(|t| (key(t), t))
        .collect();
    trials
        .iter()
        .filter(|t| t.mode == a)
        .filter_map(|t| of_b.get(&key(t)).map(|u| (t, *u)))
        .collect()
}

fn fmt_num(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "–".into()
    }
}

fn fmt_ci(ci: &MeanInterval, digits: usize) -> String {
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

fn fmt_p(w: &Wilcoxon) -> String {
    if w.p_value.is_nan() {
        "– (no differences)".into()
    } else if w.p_value < 1e-4 {
        format!("{:.1e}", w.p_value)
    } else {
        format!("{:.4}", w.p_value)
    }
}

/// The modes present, in the results' standard order.
pub fn modes_present(trials: &[TrialRow]) -> Vec<Mode> {
    Mode::ALL
        .iter()
        .copied()
        .filter(|m| trials.iter().any(|t| t.mode == *m))
        .collect()
}

fn ordered_unique<'a>(items: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut out: Vec<&str> = Vec::new();
    for i in items {
        if !out.contains(&i) {
            out.push(i);
        }
    }
    out
}

fn column(trials: &[&TrialRow], f: impl Fn(&TrialRow) -> f64) -> Vec<f64> {
    trials.iter().map(|t| f(t)).collect()
}

/// A figure to embed: its path relative to the report, and a caption.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Path relative to `report.md`'s folder.
    pub path: String,
    /// Caption.
    pub caption: String,
}

/// Everything the report is drawn from.
pub struct ReportInputs<'a> {
    /// The results.
    pub results: &'a Results,
    /// Per-trial phase counts, in `results.trials` order.
    pub phases: Vec<PhaseCounts>,
    /// Figures to embed.
    pub figures: Vec<Figure>,
    /// Figures that could not be drawn, with the reason.
    pub skipped: Vec<(String, String)>,
}

/// Gathers every trial's [`PhaseCounts`] from a pass over `ticks.csv` (its own, or one shared
/// with the figures).
pub struct PhaseCollector {
    index: BTreeMap<u64, usize>,
    phases: Vec<PhaseCounts>,
}

impl PhaseCollector {
    /// For the trials of `results`.
    pub fn new(results: &Results) -> Self {
        Self {
            index: results
                .trials
                .iter()
                .enumerate()
                .map(|(i, t)| (t.trial_id, i))
                .collect(),
            phases: vec![PhaseCounts::default(); results.trials.len()],
        }
    }

    /// Takes one trial's ticks.
    pub fn visit(&mut self, trial: &TrialRow, ticks: &[TickRow]) {
        if let Some(&i) = self.index.get(&trial.trial_id) {
            self.phases[i] = phase_counts(ticks);
        }
    }

    /// The phase counts, in `results.trials` order.
    pub fn finish(self) -> Vec<PhaseCounts> {
        self.phases
    }
}

impl<'a> ReportInputs<'a> {
    /// Reads the ticks once to split every trial's recognition into phases.
    pub fn new(results: &'a Results, figures: Vec<Figure>) -> Result<Self, ReportError> {
        let mut phases = PhaseCollector::new(results);
        results.for_each_trial_ticks(
            |_| true,
            |trial, ticks| {
                phases.visit(trial, ticks);
                Ok::<(), ReportError>(())
            },
        )?;
        Ok(Self::with_phases(results, phases.finish(), figures))
    }

    /// From phase counts already gathered (by a [`PhaseCollector`] in another pass).
    pub fn with_phases(
        results: &'a Results,
        phases: Vec<PhaseCounts>,
        figures: Vec<Figure>,
    ) -> Self {
        Self {
            results,
            phases,
            figures,
            skipped: Vec::new(),
        }
    }
}

/// Writes the report's markdown.
pub fn render(inputs: &ReportInputs) -> Result<String, ReportError> {
    let r = inputs.results;
    let m = &r.manifest;
    let trials = &r.trials;
    let mut out = String::new();
    let w = &mut out;
    let study = &m.study;
    let modes = modes_present(trials);
    let subjects = ordered_unique(trials.iter().map(|t| t.subject.as_str()));
    let targets = ordered_unique(trials.iter().map(|t| t.target.as_str()));

    let _ = writeln!(w, "# Study `{}`\n", m.name());
    let _ = writeln!(
        w,
        "Made by intent-teleop {} (commit `{}`) from the study file `{}` (fingerprint `{}`), \
         seed {}; drawn from `manifest.json`, `trials.csv` and `ticks.csv` in this folder \
         (`intent-teleop report {}`).\n",
        m.version,
        m.git_commit,
        m.study_file,
        m.study_hash,
        m.seed().map_or("?".into(), |s| s.to_string()),
        r.dir.display()
    );

    // Design.
    let _ = writeln!(w, "## Design\n");
    let _ = writeln!(w, "| | |\n|---|---|");
    let list = |v: &serde_json::Value| -> String {
        v.as_array()
            .map(|a| {
                a.iter()
                    .map(|x| x.as_str().map_or(x.to_string(), |s| format!("`{s}`")))
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_else(|| "–".into())
    };
    let _ = writeln!(w, "| trials | {} |", trials.len());
    let _ = writeln!(w, "| scenes | {} |", list(&study["scenes"]));
    let _ = writeln!(
        w,
        "| subjects | {} |",
        m.subjects
            .iter()
            .map(|s| format!("`{}` ({})", s.id, s.skill))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(w, "| targets | {} |", list(&study["targets"]));
    let _ = writeln!(w, "| modes | {} |", list(&study["modes"]));
    let _ = writeln!(w, "| repetitions | {} |", study["repetitions"]);
    let task = &study["task"];
    let _ = writeln!(
        w,
        "| task | within {} mm and {} degrees of the target preshape for {} s; timeout {} s |",
        task["position_tolerance_mm"],
        task["orientation_tolerance_deg"],
        task["hold_s"],
        task["timeout_s"]
    );
    let gains = &study["teleop"]["gains"];
    let _ = writeln!(
        w,
        "| assistance | s_u = {}, s_d = {} (eqs 18-39) |",
        gains["s_u"], gains["s_d"]
    );
    let _ = writeln!(
        w,
        "| physics | Rapier multibody at {} Hz |",
        study["physics"]["physics_rate_hz"]
    );
    let _ = writeln!(
        w,
        "| HMM model | `{}` |",
        study["model"].as_str().unwrap_or("–")
    );
    let _ = writeln!(w);

    // Per mode.
    let _ = writeln!(w, "## Results per mode\n");
    let _ = writeln!(
        w,
        "Time is the completion time of successful trials (mean, 95% interval). Fluctuations \
         count changes of the recognised target in a trial; accuracy is the fraction of ticks \
         on the true target (object and grasp), object accuracy the fraction on the true object. \
         Both recognisers run in every mode on the same motion.\n"
    );
    table_header(w, "mode");
    for mode in &modes {
        let sel: Vec<&TrialRow> = trials.iter().filter(|t| t.mode == *mode).collect();
        table_row(w, mode.name(), &sel);
    }
    let _ = writeln!(w);
    let _ = writeln!(w, "## Results per mode and subject\n");
    table_header(w, "mode | subject");
    for mode in &modes {
        for s in &subjects {
            let sel: Vec<&TrialRow> = trials
                .iter()
                .filter(|t| t.mode == *mode && t.subject == *s)
                .collect();
            if !sel.is_empty() {
                table_row(w, &format!("{} | `{s}`", mode.name()), &sel);
            }
        }
    }
    let _ = writeln!(w);

    // Paired comparisons between modes.
    let _ = writeln!(w, "## Paired comparisons between modes\n");
    let _ = writeln!(
        w,
        "Trials are paired on (scene, subject, target, repetition). The difference is A − B, \
         its mean with a 95% Student-t interval; p is the two-sided Wilcoxon signed-rank test \
         (exact without ties or zero differences up to 50 pairs, by enumerating sign flips up \
         to 13 pairs with ties or zeros, the normal approximation with the tie correction \
         otherwise; zero differences dropped, as scipy does). Time counts a timed-out trial at \
         the timeout, so it is a lower bound on the time that trial would have needed.\n"
    );
    let _ = writeln!(
        w,
        "| A − B | metric | pairs | mean A | mean B | A − B [95% interval] | Wilcoxon p |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|---|");
    let comparisons = [
        (Mode::MaxProjection, Mode::Hmm),
        (Mode::Unassisted, Mode::Hmm),
        (Mode::Unassisted, Mode::MaxProjection),
        (Mode::Hmm, Mode::Oracle),
    ];
    type Metric = (&'static str, fn(&TrialRow) -> f64, usize);
    let metrics: [Metric; 4] = [
        ("time (s)", |t| t.completion_time_s, 2),
        ("success", |t| t.success as u8 as f64, 2),
        ("clutches", |t| t.clutches as f64, 1),
        ("tool path (m)", |t| t.slave_path_m, 3),
    ];
    for (a, b) in comparisons {
        let p = pairs(trials, a, b);
        if p.is_empty() {
            continue;
        }
        for (name, f, digits) in metrics {
            let xa: Vec<f64> = p.iter().map(|(x, _)| f(x)).collect();
            let xb: Vec<f64> = p.iter().map(|(_, y)| f(y)).collect();
            let c = Paired::of(&xa, &xb);
            let _ = writeln!(
                w,
                "| {} − {} | {name} | {} | {} | {} | {} | {} |",
                a.name(),
                b.name(),
                p.len(),
                fmt_num(c.mean_a, digits),
                fmt_num(c.mean_b, digits),
                fmt_ci(&c.difference, digits),
                fmt_p(&c.wilcoxon)
            );
        }
    }
    let _ = writeln!(w);

    // Recognisers on the same motion.
    let _ = writeln!(w, "## HMM against maximum projection on the same motion\n");
    let _ = writeln!(
        w,
        "Within each trial both recognisers saw the same motion, so each trial is a pair. \
         Fine positioning is every tick within {} mm of the true target's preshape; the coarse \
         approach is the rest.\n",
        FINE_PHASE_M * 1e3
    );
    let _ = writeln!(
        w,
        "| trials | metric | n | HMM | max projection | HMM − MP [95% interval] | Wilcoxon p |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|---|");
    let all: Vec<usize> = (0..trials.len()).collect();
    let mut groups: Vec<(String, Vec<usize>)> = vec![("all".into(), all)];
    for skill in ["skilled", "unskilled"] {
        let idx: Vec<usize> = (0..trials.len())
            .filter(|&i| trials[i].skill == skill)
            .collect();
        if !idx.is_empty() {
            groups.push((skill.into(), idx));
        }
    }
    for mode in &modes {
        let idx: Vec<usize> = (0..trials.len())
            .filter(|&i| trials[i].mode == *mode)
            .collect();
        groups.push((format!("mode {}", mode.name()), idx));
    }
    for (group, idx) in &groups {
        let rows: [(&str, Vec<f64>, Vec<f64>, usize); 5] = [
            (
                "fluctuations per trial",
                idx.iter()
                    .map(|&i| trials[i].hmm_fluctuations as f64)
                    .collect(),
                idx.iter()
                    .map(|&i| trials[i].max_projection_fluctuations as f64)
                    .collect(),
                1,
            ),
            (
                "fluctuations per s, coarse",
                idx.iter()
                    .filter_map(|&i| per_s(inputs.phases[i].hmm_coarse, inputs.phases[i].coarse_s))
                    .collect(),
                idx.iter()
                    .filter_map(|&i| per_s(inputs.phases[i].mp_coarse, inputs.phases[i].coarse_s))
                    .collect(),
                2,
            ),
            (
                "fluctuations per s, fine",
                idx.iter()
                    .filter_map(|&i| per_s(inputs.phases[i].hmm_fine, inputs.phases[i].fine_s))
                    .collect(),
                idx.iter()
                    .filter_map(|&i| per_s(inputs.phases[i].mp_fine, inputs.phases[i].fine_s))
                    .collect(),
                2,
            ),
            (
                "accuracy",
                idx.iter().map(|&i| trials[i].hmm_accuracy).collect(),
                idx.iter()
                    .map(|&i| trials[i].max_projection_accuracy)
                    .collect(),
                3,
            ),
            (
                "object accuracy",
                idx.iter().map(|&i| trials[i].hmm_object_accuracy).collect(),
                idx.iter()
                    .map(|&i| trials[i].max_projection_object_accuracy)
                    .collect(),
                3,
            ),
        ];
        for (name, a, b, digits) in rows {
            if a.is_empty() {
                continue;
            }
            let c = Paired::of(&a, &b);
            let _ = writeln!(
                w,
                "| {group} | {name} | {} | {} | {} | {} | {} |",
                a.len(),
                fmt_num(c.mean_a, digits),
                fmt_num(c.mean_b, digits),
                fmt_ci(&c.difference, digits),
                fmt_p(&c.wilcoxon)
            );
        }
    }
    let _ = writeln!(w);

    findings(w, inputs, &targets);

    if !inputs.figures.is_empty() || !inputs.skipped.is_empty() {
        let _ = writeln!(w, "## Figures\n");
        for (figure, reason) in &inputs.skipped {
            let _ = writeln!(w, "- Not drawn: `{figure}`: {reason}\n");
        }
        for f in &inputs.figures {
            let alt = f
                .path
                .rsplit('/')
                .next()
                .unwrap_or(&f.path)
                .trim_end_matches(".png");
            let _ = writeln!(w, "![{alt}]({})\n\n*{}*\n", f.path, f.caption);
        }
    }
    Ok(out)
}

/// Changes per second over a phase lasting `s` seconds (None when the phase is empty).
fn per_s(changes: u64, s: f64) -> Option<f64> {
    (s > 0.0).then(|| changes as f64 / s)
}

fn table_header(w: &mut String, first: &str) {
    let _ = writeln!(
        w,
        "| {first} | trials | success | time (s) | HMM fluct. | MP fluct. | HMM acc. | HMM obj. acc. | MP acc. | MP obj. acc. | clutches | objects knocked (total) |"
    );
    let cols = first.matches('|').count() + 12;
    let _ = writeln!(w, "|{}", "---|".repeat(cols));
}

fn table_row(w: &mut String, label: &str, sel: &[&TrialRow]) {
    let ok: Vec<&TrialRow> = sel.iter().copied().filter(|t| t.success).collect();
    let time = MeanInterval::of(&column(&ok, |t| t.completion_time_s));
    let ci = |f: fn(&TrialRow) -> f64, d| fmt_ci(&MeanInterval::of(&column(sel, f)), d);
    let _ = writeln!(
        w,
        "| {label} | {} | {}/{} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
        sel.len(),
        ok.len(),
        sel.len(),
        fmt_ci(&time, 1),
        ci(|t| t.hmm_fluctuations as f64, 0),
        ci(|t| t.max_projection_fluctuations as f64, 0),
        fmt_num(mean(&column(sel, |t| t.hmm_accuracy)), 3),
        fmt_num(mean(&column(sel, |t| t.hmm_object_accuracy)), 3),
        fmt_num(mean(&column(sel, |t| t.max_projection_accuracy)), 3),
        fmt_num(mean(&column(sel, |t| t.max_projection_object_accuracy)), 3),
        fmt_num(mean(&column(sel, |t| t.clutches as f64)), 1),
        sel.iter().map(|t| t.objects_knocked).sum::<u32>(),
    );
}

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
    fn text(&self) -> &'static str {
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
    let h: Vec<f64> = trials.iter().map(|t| t.hmm_fluctuations as f64).collect();
    let p: Vec<f64> = trials
        .iter()
        .map(|t| t.max_projection_fluctuations as f64)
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
        rate(sum(|c| c.hmm_coarse), coarse_s),
        rate(sum(|c| c.hmm_fine), fine_s),
    );
    let (mc, mf) = (
        rate(sum(|c| c.mp_coarse), coarse_s),
        rate(sum(|c| c.mp_fine), fine_s),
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
    let by_skill = |skill: &str, f: fn(&TrialRow) -> u32| -> (f64, f64) {
        let sel: Vec<&TrialRow> = trials.iter().filter(|t| t.skill == skill).collect();
        let per_trial = mean(&column(&sel, |t| f(t) as f64));
        let per_s = mean(&column(&sel, |t| {
            f(t) as f64 / t.completion_time_s.max(0.01)
        }));
        (per_trial, per_s)
    };
    let (hs, hu) = (
        by_skill("skilled", |t| t.hmm_fluctuations),
        by_skill("unskilled", |t| t.hmm_fluctuations),
    );
    let (ms, mu) = (
        by_skill("skilled", |t| t.max_projection_fluctuations),
        by_skill("unskilled", |t| t.max_projection_fluctuations),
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

fn findings(w: &mut String, inputs: &ReportInputs, targets: &[&str]) {
    let _ = writeln!(w, "## Against the excerpt's findings\n");
    let _ = writeln!(
        w,
        "The simulation is not tuned to reproduce these; each is measured here and the verdict \
         follows the numbers (SPEC.md sections 12 and 13). The readings: \"far less\" is at most \
         half as often with a Wilcoxon p < 0.05 (less but not half: *agrees in part*; less but \
         p >= 0.05: *inconclusive*); \"largest in fine positioning\" is a larger per-second gap \
         between the recognisers within {} mm of the target than outside; \"about twice as long\" \
         is at least 1.5 times for at least two of three timed targets (longer for most, or 1.5 \
         times for some: *agrees in part*), a target being timed when some trial of either mode \
         succeeded; \"unskilled fluctuates more\" is more changes per trial and per second for \
         both recognisers (for some of the four: *agrees in part*).\n",
        FINE_PHASE_M * 1e3
    );
    let _ = writeln!(w, "| finding | here | evidence |\n|---|---|---|");
    for f in assess_findings(inputs, targets) {
        let _ = writeln!(
            w,
            "| {} | **{}** | {} |",
            f.claim,
            f.verdict.text(),
            f.evidence
        );
    }
    let _ = writeln!(w);
}
