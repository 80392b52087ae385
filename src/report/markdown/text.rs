//! The markdown text: the design, the tables, the comparisons, the findings and the figures.

use std::fmt::Write as _;

use crate::report::results::TrialRow;
use crate::report::stats::{mean, MeanInterval};
use crate::report::ReportError;
use crate::study::{Mode, TargetSelection};

use super::format::{fmt_ci, fmt_num, fmt_p};
use super::inputs::{column, ordered_unique};
use super::{assess_findings, modes_present, pairs, Paired, ReportInputs, FINE_PHASE_M};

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
    let list = |v: &[String]| -> String {
        if v.is_empty() {
            return "–".into();
        }
        v.iter()
            .map(|s| format!("`{s}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(w, "| trials | {} |", trials.len());
    let _ = writeln!(w, "| scenes | {} |", list(&study.scenes));
    let _ = writeln!(
        w,
        "| subjects | {} |",
        m.subjects
            .iter()
            .map(|s| format!("`{}` ({})", s.id, s.skill))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let targets_run = match &study.targets {
        TargetSelection::All(all) => format!("`{all}`"),
        TargetSelection::List(l) => list(l),
    };
    let _ = writeln!(w, "| targets | {targets_run} |");
    let modes_run: Vec<String> = study.modes.iter().map(|m| m.name().to_string()).collect();
    let _ = writeln!(w, "| modes | {} |", list(&modes_run));
    let _ = writeln!(w, "| repetitions | {} |", study.repetitions);
    let task = &study.task;
    let _ = writeln!(
        w,
        "| task | within {:?} mm and {:?} degrees of the target preshape for {:?} s; timeout {:?} s |",
        task.position_tolerance_mm, task.orientation_tolerance_deg, task.hold_s, task.timeout_s
    );
    let gains = &study.teleop.gains;
    let _ = writeln!(
        w,
        "| assistance | s_u = {:?}, s_d = {:?} (Eqs. 18-39) |",
        gains.s_u, gains.s_d
    );
    let _ = writeln!(
        w,
        "| physics | Rapier multibody at {:?} Hz |",
        study.physics.physics_rate_hz
    );
    let _ = writeln!(
        w,
        "| HMM model | `{}` |",
        study.model.as_deref().unwrap_or("–")
    );
    let hmm = &study.recognizer.hmm;
    let memory = match hmm.memory {
        crate::intent::Memory::Full => "full (no forgetting)".to_string(),
        crate::intent::Memory::Forgetting { factor } => format!("forgetting factor {factor}"),
        crate::intent::Memory::Window { ticks } => format!("window of {ticks} ticks"),
    };
    let _ = writeln!(
        w,
        "| HMM recogniser (`[recognizer.hmm]`) | memory: {memory}; confidence {}; {} informative ticks before acting; a tick counts whole from {} mm or {} degrees of motion; fairness `{}` |",
        hmm.confidence,
        hmm.min_informative_ticks,
        hmm.full_evidence_mm,
        hmm.full_evidence_deg,
        serde_json::to_value(hmm.fairness)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default()
    );
    let _ = writeln!(w);

    // Per mode.
    let _ = writeln!(w, "## Results per mode\n");
    let _ = writeln!(
        w,
        "Time is the completion time of successful trials (mean, 95% interval). Fluctuations \
         count changes of the recognised target in a trial (a tick without an answer neither \
         counts nor breaks a run). Coverage is the fraction of ticks on which a recogniser gave \
         an answer; accuracy is the fraction of those answered ticks on the true target (object \
         and grasp), object accuracy the fraction of them on the true object; a trial without \
         an answered tick has no accuracy and is left out of the mean. Both recognisers run in \
         every mode on the same motion.\n"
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
        (Mode::Unassisted, Mode::Oracle),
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
            .filter(|&i| trials[i].skill.name() == skill)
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
        let ph = |i: usize| &inputs.phases[i];
        type PairOf<'a> = Box<dyn Fn(usize) -> (Option<f64>, Option<f64>) + 'a>;
        let finite = |v: f64| (!v.is_nan()).then_some(v);
        let of_trials = |h: fn(&TrialRow) -> f64, m: fn(&TrialRow) -> f64| -> PairOf<'_> {
            Box::new(move |i| (finite(h(&trials[i])), finite(m(&trials[i]))))
        };
        let metrics: [(&str, PairOf<'_>, usize); 8] = [
            (
                "fluctuations per trial",
                of_trials(
                    |t| t.hmm_fluctuations as f64,
                    |t| t.max_projection_fluctuations as f64,
                ),
                1,
            ),
            (
                "fluctuations per s, coarse",
                Box::new(|i| {
                    (
                        per_s(ph(i).hmm_coarse, ph(i).coarse_s),
                        per_s(ph(i).mp_coarse, ph(i).coarse_s),
                    )
                }),
                2,
            ),
            (
                "fluctuations per s, fine",
                Box::new(|i| {
                    (
                        per_s(ph(i).hmm_fine, ph(i).fine_s),
                        per_s(ph(i).mp_fine, ph(i).fine_s),
                    )
                }),
                2,
            ),
            (
                "coverage",
                of_trials(|t| t.hmm_coverage, |t| t.max_projection_coverage),
                3,
            ),
            (
                "accuracy (answered ticks)",
                of_trials(|t| t.hmm_accuracy, |t| t.max_projection_accuracy),
                3,
            ),
            (
                "object accuracy (answered ticks)",
                of_trials(
                    |t| t.hmm_object_accuracy,
                    |t| t.max_projection_object_accuracy,
                ),
                3,
            ),
            (
                "accuracy, second half",
                of_trials(|t| t.hmm_late_accuracy, |t| t.max_projection_late_accuracy),
                3,
            ),
            (
                "time to stable (s, both stable)",
                of_trials(
                    |t| t.hmm_time_to_stable_s,
                    |t| t.max_projection_time_to_stable_s,
                ),
                2,
            ),
        ];
        let rows = metrics.iter().map(|(name, pair, digits)| {
            let (a, b): (Vec<f64>, Vec<f64>) = idx
                .iter()
                .filter_map(|&i| match pair(i) {
                    (Some(a), Some(b)) => Some((a, b)),
                    _ => None,
                })
                .unzip();
            (*name, a, b, *digits)
        });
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
        "| {first} | trials | success | time (s) | HMM fluct. | MP fluct. | HMM cov. | HMM acc. | HMM obj. acc. | MP cov. | MP acc. | MP obj. acc. | clutches | objects knocked (total) |"
    );
    let cols = first.matches('|').count() + 14;
    let _ = writeln!(w, "|{}", "---|".repeat(cols));
}

fn table_row(w: &mut String, label: &str, sel: &[&TrialRow]) {
    let ok: Vec<&TrialRow> = sel.iter().copied().filter(|t| t.success).collect();
    let time = MeanInterval::of(&column(&ok, |t| t.completion_time_s));
    let ci = |f: fn(&TrialRow) -> f64, d| fmt_ci(&MeanInterval::of(&column(sel, f)), d);
    let _ = writeln!(
        w,
        "| {label} | {} | {}/{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
        sel.len(),
        ok.len(),
        sel.len(),
        fmt_ci(&time, 1),
        ci(|t| t.hmm_fluctuations as f64, 0),
        ci(|t| t.max_projection_fluctuations as f64, 0),
        present_mean(sel, |t| t.hmm_coverage),
        present_mean(sel, |t| t.hmm_accuracy),
        present_mean(sel, |t| t.hmm_object_accuracy),
        present_mean(sel, |t| t.max_projection_coverage),
        present_mean(sel, |t| t.max_projection_accuracy),
        present_mean(sel, |t| t.max_projection_object_accuracy),
        fmt_num(mean(&column(sel, |t| t.clutches as f64)), 1),
        sel.iter().map(|t| t.objects_knocked).sum::<u32>(),
    );
}

/// The mean over the trials that have a value (NaN: none has), to three places.
fn present_mean(sel: &[&TrialRow], f: fn(&TrialRow) -> f64) -> String {
    let v: Vec<f64> = column(sel, f).into_iter().filter(|x| !x.is_nan()).collect();
    fmt_num(mean(&v), 3)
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
