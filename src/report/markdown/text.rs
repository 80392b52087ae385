//! The markdown text: the design, the tables, the comparisons, the findings and the figures.

use std::fmt::Write as _;

use crate::intent::RecognizerKind;
use crate::report::stats::{mean, MeanInterval};
use crate::report::ReportError;
use crate::report::{RecognizerStats, TrialRecord};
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
        TargetSelection::List(l) => list(l),
        rule => format!("`{}`", rule.rule_name().unwrap_or_default()),
    };
    let _ = writeln!(w, "| targets | {targets_run} |");
    let modes_run: Vec<String> = study.modes.iter().map(|m| m.name().to_string()).collect();
    let _ = writeln!(w, "| modes | {} |", list(&modes_run));
    let _ = writeln!(w, "| repetitions | {} |", study.repetitions);
    if let Some(c) = &study.change_of_mind {
        let modes = c.modes.as_ref().map_or("every mode".to_string(), |m| {
            m.iter().map(|m| m.name()).collect::<Vec<_>>().join(", ")
        });
        let _ = writeln!(
            w,
            "| change of mind | {} s into the trial, first to `{}`, in {modes} ({} trials, a section of their own) |",
            c.after_s,
            c.first,
            inputs.changes_of_mind.len()
        );
    }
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
    let recorded: Vec<crate::intent::GoalInferenceConfig> = if m.goal_inference.is_empty() {
        vec![study.recognizer.goal.unwrap_or_default()]
    } else {
        m.goal_inference.clone()
    };
    let mut shown: Vec<crate::intent::GoalInferenceConfig> = Vec::new();
    for g in recorded {
        if !shown.contains(&g) {
            shown.push(g);
        }
    }
    // Results written before goal inference ran have no goal settings to show.
    let ran_goal = trials
        .iter()
        .any(|t| t.recognizer(RecognizerKind::Goal).is_some());
    for goal in shown.into_iter().filter(|_| ran_goal) {
        let source = if study.recognizer.goal.is_some() {
            "the study's table"
        } else if goal == crate::intent::GoalInferenceConfig::default() {
            "the defaults"
        } else {
            "the model file's fit"
        };
        let _ = writeln!(
            w,
            "| goal inference (`[recognizer.goal]`) | beta {} per m; rho {} m per rad; memory {}; confidence {} ({source}) |",
            fmt_num(goal.beta_per_m, 3).trim_end_matches('0').trim_end_matches('.'),
            fmt_num(goal.rho_m_per_rad, 4).trim_end_matches('0').trim_end_matches('.'),
            goal.memory_m.map_or("none (never forgets)".to_string(), |m| {
                format!("fades by e over {m} m of pose path")
            }),
            goal.confidence
        );
    }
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
         an answered tick has no accuracy and is left out of the mean. MP is maximum projection, \
         GI goal inference; all three recognisers run in every mode on the same motion.\n"
    );
    table_header(w, "mode");
    for mode in &modes {
        let sel: Vec<&TrialRecord> = trials.iter().filter(|t| t.mode == *mode).collect();
        table_row(w, mode.name(), &sel);
    }
    let _ = writeln!(w);
    let _ = writeln!(w, "## Results per mode and subject\n");
    table_header(w, "mode | subject");
    for mode in &modes {
        for s in &subjects {
            let sel: Vec<&TrialRecord> = trials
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
        (Mode::Goal, Mode::Hmm),
        (Mode::MaxProjection, Mode::Goal),
        (Mode::Unassisted, Mode::Hmm),
        (Mode::Unassisted, Mode::MaxProjection),
        (Mode::Unassisted, Mode::Goal),
        (Mode::Hmm, Mode::Oracle),
        (Mode::Goal, Mode::Oracle),
        (Mode::Unassisted, Mode::Oracle),
    ];
    type Metric = (&'static str, fn(&TrialRecord) -> f64, usize);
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
            let _ = writeln!(
                w,
                "| {} − {} | {name} | {} | {} |",
                a.name(),
                b.name(),
                p.len(),
                paired_cells(&xa, &xb, digits)
            );
        }
    }
    let _ = writeln!(w);

    // Recognisers on the same motion.
    let _ = writeln!(w, "## The three recognisers on the same motion\n");
    let _ = writeln!(
        w,
        "Within each trial every recogniser saw the same motion, so each trial is a pair: the \
         HMM is set against maximum projection and against goal inference in turn. Fine \
         positioning is every tick within {} mm of the true target's preshape; the coarse \
         approach is the rest. Time to stable counts the trials in which both recognisers of \
         the pair ended on the true target.\n",
        FINE_PHASE_M * 1e3
    );
    let _ = writeln!(
        w,
        "| trials | metric | B | n | HMM mean | B mean | HMM − B [95% interval] | Wilcoxon p |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|---|---|");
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
    type Of = fn(&RecognizerStats) -> f64;
    let per_trial: [(&str, Of, usize); 6] = [
        ("fluctuations per trial", |s| s.fluctuations as f64, 1),
        ("coverage", |s| s.coverage, 3),
        ("accuracy (answered ticks)", |s| s.accuracy, 3),
        ("object accuracy (answered ticks)", |s| s.object_accuracy, 3),
        ("accuracy, second half", |s| s.late_accuracy, 3),
        ("time to stable (s, both stable)", |s| s.time_to_stable_s, 2),
    ];
    let finite = |v: f64| (!v.is_nan()).then_some(v);
    for (group, idx) in &groups {
        for other in [RecognizerKind::MaxProjection, RecognizerKind::Goal] {
            let ph = |i: usize| &inputs.phases[i];
            let value = |i: usize, kind: RecognizerKind, f: Of| {
                trials[i].recognizer(kind).and_then(|s| finite(f(s)))
            };
            // (metric, the (HMM, other) pairs, digits)
            type Row<'n> = (&'n str, Vec<(f64, f64)>, usize);
            let mut rows: Vec<Row> = Vec::new();
            let pairs_of = |f: &dyn Fn(usize, RecognizerKind) -> Option<f64>| -> Vec<(f64, f64)> {
                idx.iter()
                    .filter_map(|&i| Some((f(i, RecognizerKind::Hmm)?, f(i, other)?)))
                    .collect()
            };
            let (name, f, digits) = per_trial[0];
            rows.push((name, pairs_of(&|i, k| value(i, k, f)), digits));
            rows.push((
                "fluctuations per s, coarse",
                pairs_of(&|i, k| {
                    trials[i].recognizer(k)?;
                    per_s(ph(i).coarse_changes(k), ph(i).coarse_s)
                }),
                2,
            ));
            rows.push((
                "fluctuations per s, fine",
                pairs_of(&|i, k| {
                    trials[i].recognizer(k)?;
                    per_s(ph(i).fine_changes(k), ph(i).fine_s)
                }),
                2,
            ));
            for &(name, f, digits) in &per_trial[1..] {
                rows.push((name, pairs_of(&|i, k| value(i, k, f)), digits));
                if name == "accuracy (answered ticks)" {
                    rows.push((
                        "accuracy, coarse",
                        pairs_of(&|i, k| {
                            trials[i].recognizer(k)?;
                            ph(i).coarse_accuracy(k)
                        }),
                        3,
                    ));
                    rows.push((
                        "accuracy, fine",
                        pairs_of(&|i, k| {
                            trials[i].recognizer(k)?;
                            ph(i).fine_accuracy(k)
                        }),
                        3,
                    ));
                }
            }
            for (name, pairs, digits) in rows {
                if pairs.is_empty() {
                    continue;
                }
                let (a, b): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
                let _ = writeln!(
                    w,
                    "| {group} | {name} | {} | {} | {} |",
                    other.abbreviation(),
                    a.len(),
                    paired_cells(&a, &b, digits)
                );
            }
        }
    }
    let _ = writeln!(w);

    findings(w, inputs, &targets);
    let kept_apart = trials.iter().all(|t| !t.changes_mind());
    super::mind::change_of_mind_section(w, &inputs.changes_of_mind, kept_apart);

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
/// The paired comparison of `a` with `b` as table cells: both means, the difference's 95%
/// interval and the Wilcoxon signed-rank test, `digits` after the point.
fn paired_cells(a: &[f64], b: &[f64], digits: usize) -> String {
    let c = Paired::of(a, b);
    format!(
        "{} | {} | {} | {}",
        fmt_num(c.mean_a, digits),
        fmt_num(c.mean_b, digits),
        fmt_ci(&c.difference, digits),
        fmt_p(&c.wilcoxon)
    )
}

fn per_s(changes: u64, s: f64) -> Option<f64> {
    (s > 0.0).then(|| changes as f64 / s)
}

fn table_header(w: &mut String, first: &str) {
    let _ = writeln!(
        w,
        "| {first} | trials | success | time (s) | HMM fluct. | MP fluct. | GI fluct. | HMM cov. | HMM acc. | HMM obj. acc. | MP cov. | MP acc. | MP obj. acc. | GI cov. | GI acc. | GI obj. acc. | clutches | objects knocked (total) |"
    );
    let cols = first.matches('|').count() + 18;
    let _ = writeln!(w, "|{}", "---|".repeat(cols));
}

fn table_row(w: &mut String, label: &str, sel: &[&TrialRecord]) {
    let ok: Vec<&TrialRecord> = sel.iter().copied().filter(|t| t.success).collect();
    let time = MeanInterval::of(&column(&ok, |t| t.completion_time_s));
    let ci = |f: fn(&TrialRecord) -> f64, d| fmt_ci(&MeanInterval::of(&column(sel, f)), d);
    let _ = writeln!(
        w,
        "| {label} | {} | {}/{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
        sel.len(),
        ok.len(),
        sel.len(),
        fmt_ci(&time, 1),
        ci(|t| t.stats(RecognizerKind::Hmm).fluctuations as f64, 0),
        ci(|t| t.stats(RecognizerKind::MaxProjection).fluctuations as f64, 0),
        if sel.iter().all(|t| t.recognizer(RecognizerKind::Goal).is_some()) {
            ci(|t| t.stats(RecognizerKind::Goal).fluctuations as f64, 0)
        } else {
            "–".into()
        },
        present_mean(sel, |t| t.stats(RecognizerKind::Hmm).coverage),
        present_mean(sel, |t| t.stats(RecognizerKind::Hmm).accuracy),
        present_mean(sel, |t| t.stats(RecognizerKind::Hmm).object_accuracy),
        present_mean(sel, |t| t.stats(RecognizerKind::MaxProjection).coverage),
        present_mean(sel, |t| t.stats(RecognizerKind::MaxProjection).accuracy),
        present_mean(sel, |t| t.stats(RecognizerKind::MaxProjection).object_accuracy),
        present_mean(sel, |t| t.stats(RecognizerKind::Goal).coverage),
        present_mean(sel, |t| t.stats(RecognizerKind::Goal).accuracy),
        present_mean(sel, |t| t.stats(RecognizerKind::Goal).object_accuracy),
        fmt_num(mean(&column(sel, |t| t.clutches as f64)), 1),
        sel.iter().map(|t| t.objects_knocked).sum::<u32>(),
    );
}

/// The mean over the trials that have a value (NaN: none has), to three places.
fn present_mean(sel: &[&TrialRecord], f: fn(&TrialRecord) -> f64) -> String {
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
         both recognisers, the HMM and maximum projection (for some of the four: *agrees in \
         part*).\n",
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
