//! The report and the regression check on results folders built here from known rows (written
//! by the same record writers a study uses), and their errors on broken folders.

mod common;

use std::path::{Path, PathBuf};

use intent_teleop::intent::RecognizerKind;
use intent_teleop::report::check::{check, Baseline};
use intent_teleop::report::markdown::{
    assess_findings, pairs, phase_counts, render, ReportInputs, Verdict,
};
use intent_teleop::report::stats::wilcoxon_signed_rank;
use intent_teleop::report::{ReportError, Results};
use intent_teleop::study::schema::{tick_table, trial_table};
use intent_teleop::study::{Mode, RecognizerStats, TickAnswer, TickRecord, TrialRecord};

const TARGETS: [&str; 3] = ["C1/top", "B2/top", "P1/right"];
const SUBJECTS: [(&str, &str); 2] = [("s1-skilled", "skilled"), ("s4-unskilled", "unskilled")];

/// One trial's outcome, with `time_s` and the two recognisers' fluctuation counts chosen.
fn trial(
    id: u64,
    subject: usize,
    target: usize,
    mode: Mode,
    time_s: f64,
    hmm_fl: u32,
    mp_fl: u32,
) -> TrialRecord {
    let stats = |fluctuations, accuracy, object_accuracy, time_to_stable_s, coverage, late| {
        RecognizerStats {
            fluctuations,
            accuracy,
            object_accuracy,
            time_to_stable_s,
            coverage,
            late_accuracy: late,
            late_object_accuracy: late + 0.1,
            assist_follows: 0.0,
            switch_time_s: f64::NAN,
        }
    };
    let mut hmm = stats(hmm_fl, 0.8, 0.9, 2.0, 1.0, 0.85);
    hmm.assist_follows = 1.0;
    let mut mp = stats(mp_fl, 0.4, 0.5, f64::NAN, 0.9, 0.45);
    mp.assist_follows = 0.25;
    let goal = stats(1, 0.7, 0.8, 0.07, 0.7, 0.9);
    TrialRecord {
        trial_id: id,
        scene: "default".into(),
        subject: SUBJECTS[subject].0.into(),
        skill: SUBJECTS[subject].1.parse().expect("skill"),
        target: TARGETS[target].into(),
        mode,
        repetition: 0,
        seed: 1000 + id,
        success: time_s < 30.0,
        completion_time_s: time_s,
        master_path_m: 0.5,
        master_rotation_rad: 1.0,
        slave_path_m: 0.6 + 0.01 * id as f64,
        slave_rotation_rad: 1.0,
        clutches: 3 + id as u32 % 4,
        final_position_error_m: 0.005,
        final_orientation_error_rad: 0.02,
        contact_ticks: 0,
        max_object_displacement_m: 0.0,
        objects_knocked: 0,
        target_object_displacement_m: 0.0,
        assisted_fraction: 0.5,
        first_target: String::new(),
        change_at_s: f64::NAN,
        recognizers: [hmm, mp, goal],
        recorded: [true; 3],
    }
}

/// Ticks: ten per trial; the HMM answers the true target throughout, maximum projection
/// alternates between it and another, goal inference gives no answer for three ticks, then
/// another object's target, then from tick 6 the true target; the last four ticks are within
/// the fine phase.
fn ticks(t: &TrialRecord) -> Vec<TickRecord> {
    (0..10)
        .map(|k| TickRecord {
            trial_id: t.trial_id,
            tick: k,
            t_s: 0.01 * (k + 1) as f64,
            clutch: k == 0,
            tool_xyz_m: [0.5, 0.3 + 0.001 * k as f64, -0.2],
            tool_quat: [0.0, 0.0, 0.0, 1.0],
            q_rad: vec![0.0; 7],
            position_error_m: if k >= 6 { 0.01 } else { 0.2 },
            orientation_error_rad: 0.1,
            assist_target: String::new(),
            contact: false,
            answers: [
                TickAnswer {
                    target: t.target.clone(),
                    probability: 0.9,
                    confident: true,
                    posterior: vec![0.5, 0.5],
                },
                TickAnswer {
                    target: if k % 2 == 0 {
                        t.target.clone()
                    } else {
                        "C2/top".into()
                    },
                    probability: 1.5,
                    confident: false,
                    posterior: Vec::new(),
                },
                TickAnswer {
                    target: match k {
                        0..=2 => String::new(),
                        3..=5 => "C2/top".into(),
                        _ => t.target.clone(),
                    },
                    probability: 0.7,
                    confident: k >= 6,
                    posterior: Vec::new(),
                },
            ],
        })
        .collect()
}

fn manifest(name: &str, trials: usize) -> serde_json::Value {
    serde_json::json!({
        "format": 1,
        "program": "intent-teleop",
        "version": "0.1.0",
        "git_commit": "unknown",
        "study_file": "studies/x.toml",
        "study_hash": "0123456789abcdef",
        "study": {
            "name": name, "seed": 5, "scenes": ["../scenes/default.toml"],
            "targets": TARGETS, "modes": ["max-projection", "hmm"], "repetitions": 1,
            "model": "../results/models/default.json",
            "task": {"position_tolerance_mm": 10.0, "orientation_tolerance_deg": 5.0,
                     "hold_s": 0.5, "timeout_s": 30.0},
            "teleop": {"gains": {"s_u": 2.0, "s_d": 0.5}},
            "physics": {"physics_rate_hz": 1000.0}
        },
        "trials": trials,
        "first_trial_id": 0,
        "targets": [["C1/top", "B2/top", "P1/right", "C2/top"]],
        "subjects": [{"id": "s1-skilled", "skill": "skilled"},
                     {"id": "s4-unskilled", "skill": "unskilled"}],
        "complete": true
    })
}

/// Writes a results folder: every (subject, target) in max-projection then hmm mode.
/// `mp_time(target)` and `hmm_time(target)` give the completion times.
fn write_folder(
    name: &str,
    mp_time: impl Fn(usize, usize) -> f64,
    hmm_time: impl Fn(usize, usize) -> f64,
    mp_more_fluctuations: bool,
) -> PathBuf {
    let mut rows = Vec::new();
    let mut id = 0;
    for s in 0..2 {
        for t in 0..3 {
            let (few, many) = (10 + 5 * s as u32 + t as u32, 60 + 10 * s as u32 + t as u32);
            let (h, m) = if mp_more_fluctuations {
                (few, many)
            } else {
                (many, few)
            };
            rows.push(trial(id, s, t, Mode::MaxProjection, mp_time(s, t), h, m));
            rows.push(trial(id + 1, s, t, Mode::Hmm, hmm_time(s, t), h, m));
            id += 2;
        }
    }
    write_rows(name, &rows)
}

/// Writes a results folder of these trial rows (each with its scripted ticks).
fn write_rows(name: &str, rows: &[TrialRecord]) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("report-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("folder");
    let tick_table = tick_table(7);
    let mut trials_csv = format!("{}\n", trial_table().header()).into_bytes();
    let mut ticks_csv = format!("{}\n", tick_table.header()).into_bytes();
    for r in rows {
        trial_table().write_row(r, &mut trials_csv).expect("row");
        for k in ticks(r) {
            tick_table.write_row(&k, &mut ticks_csv).expect("row");
        }
    }
    std::fs::write(dir.join("trials.csv"), trials_csv).expect("trials");
    std::fs::write(dir.join("ticks.csv"), ticks_csv).expect("ticks");
    std::fs::write(
        dir.join("manifest.json"),
        serde_json::to_string_pretty(&manifest(name, rows.len())).expect("json"),
    )
    .expect("manifest");
    dir
}

fn agreeing_folder(name: &str) -> PathBuf {
    // Max projection takes twice as long as the HMM for every target.
    write_folder(
        name,
        |s, t| 2.0 * (10.0 + s as f64 + 2.0 * t as f64),
        |s, t| 10.0 + s as f64 + 2.0 * t as f64,
        true,
    )
}

#[test]
fn phases_and_changes_are_counted_as_the_spec_defines() {
    let row = |k: u64, e: f64, h: &str| {
        let answer = |target: &str| TickAnswer {
            target: target.into(),
            probability: 0.5,
            ..TickAnswer::default()
        };
        TickRecord {
            tick: k,
            t_s: 0.01 * (k + 1) as f64,
            position_error_m: e,
            answers: [answer(h), answer(""), answer(if k >= 4 { h } else { "" })],
            ..TickRecord::default()
        }
    };
    // A, (none), A, B, B, A: the empty answer neither counts nor breaks the run, so the changes
    // are at ticks 3 (fine) and 5 (fine).
    let ticks = [
        row(0, 0.2, "A"),
        row(1, 0.2, ""),
        row(2, 0.04, "A"),
        row(3, 0.04, "B"),
        row(4, 0.2, "B"),
        row(5, 0.03, "A"),
    ];
    let c = phase_counts(&ticks, "A");
    let (hmm, mp, goal) = (
        RecognizerKind::Hmm,
        RecognizerKind::MaxProjection,
        RecognizerKind::Goal,
    );
    assert_eq!((c.coarse_changes(hmm), c.fine_changes(hmm)), (0, 2));
    assert_eq!((c.coarse_changes(mp), c.fine_changes(mp)), (0, 0));
    // Goal inference answers from tick 4 (B, A): one change, at tick 5.
    assert_eq!((c.coarse_changes(goal), c.fine_changes(goal)), (0, 1));
    // Accuracy by phase, over answered ticks, the truth `A`: the HMM right on tick 0 of the
    // coarse ticks 0 and 4 (A, B) and on ticks 2 and 5 of the fine 2, 3, 5; goal inference on
    // tick 5 of the fine 5 (and its coarse tick 4, B, wrong); maximum projection never answers.
    assert_eq!(c.coarse_accuracy(hmm), Some(0.5));
    assert_eq!(c.fine_accuracy(hmm), Some(2.0 / 3.0));
    assert_eq!(
        (c.coarse_accuracy(goal), c.fine_accuracy(goal)),
        (Some(0.0), Some(1.0))
    );
    assert_eq!(c.coarse_accuracy(mp), None);
    assert!((c.coarse_s - 0.03).abs() < 1e-12, "{}", c.coarse_s);
    assert!((c.fine_s - 0.03).abs() < 1e-12, "{}", c.fine_s);
}

#[test]
fn report_tables_and_comparisons_hold_the_numbers_put_in() {
    let dir = agreeing_folder("agree");
    let results = Results::load(&dir).expect("results");
    assert_eq!(results.trials.len(), 12);
    let p = pairs(&results.trials, Mode::MaxProjection, Mode::Hmm);
    assert_eq!(p.len(), 6);
    for (a, b) in &p {
        assert_eq!((&a.subject, &a.target), (&b.subject, &b.target));
        assert_eq!(a.mode, Mode::MaxProjection);
    }
    let inputs = ReportInputs::new(&results, Vec::new()).expect("ticks");
    // Each fixture trial: maximum projection alternates over ten ticks (nine changes: five in
    // the coarse six ticks, four in the fine four); the HMM never changes; goal inference
    // changes once, at tick 6, the first in the fine phase.
    for ph in &inputs.phases {
        assert_eq!(ph.coarse, [0, 5, 0]);
        assert_eq!(ph.fine, [0, 4, 1]);
    }
    let text = render(&inputs).expect("report");
    // HMM times over its six trials are 10,12,14,11,13,15 s: mean 12.5 s.
    assert!(text.contains("| hmm | 6 | 6/6 | 12.5 ["), "{text}");
    // Max projection is 2x: the paired difference is +12.5 s on average, and all six
    // differences are positive: the exact two-sided p is 2/64.
    let exact = wilcoxon_signed_rank(&[10.0, 12.0, 14.0, 11.0, 13.0, 15.0]).p_value;
    assert!((exact - 2.0 / 64.0).abs() < 1e-15);
    let time_row = text
        .lines()
        .find(|l| l.starts_with("| max-projection − hmm | time (s) |"))
        .expect("the paired time row");
    assert!(
        time_row.starts_with("| max-projection − hmm | time (s) | 6 | 25.00 | 12.50 | 12.50 [")
            && time_row.ends_with("| 0.0312 |"),
        "{time_row}"
    );
    // The three recognisers on the same motion: HMM against goal inference, 12 trials, the
    // HMM's counts put in (mean 13.5) against goal inference's 1 in every row.
    let row = text
        .lines()
        .find(|l| l.starts_with("| all | fluctuations per trial | GI | 12 |"))
        .expect("the HMM against goal inference row");
    assert!(row.contains("| 12 | 13.5 | 1.0 | 12.5 ["), "{row}");
    let row = text
        .lines()
        .find(|l| l.starts_with("| all | fluctuations per s, fine | GI | 12 |"))
        .expect("the fine-phase row");
    // One change in the 0.04 s of fine positioning: 25 per s.
    assert!(row.contains("| 0.00 | 25.00 |"), "{row}");
    // By phase: goal inference's coarse answers (ticks 3-5) are all on another object, its
    // fine ones (6-9) all right; the HMM is right throughout.
    for (phase, goal) in [("coarse", "0.000"), ("fine", "1.000")] {
        let head = format!("| all | accuracy, {phase} | GI | 12 | 1.000 | {goal} |");
        assert!(
            text.lines().any(|l| l.starts_with(&head)),
            "no `{head}`\n{text}"
        );
    }
    assert!(text.contains("| goal inference (`[recognizer.goal]`) | beta 50 per m"));
    assert!(text.contains("## Against the excerpt's findings"));
    let f = assess_findings(&inputs, &TARGETS);
    assert_eq!(f.len(), 4);
    assert_eq!(f[0].verdict, Verdict::Agrees, "{:?}", f[0]);
    // Maximum projection changes 5 times in 0.06 s coarse and 4 times in 0.04 s fine (83 and
    // 100 per s), the HMM never: the gap is larger in fine positioning.
    assert_eq!(f[1].verdict, Verdict::Agrees, "{:?}", f[1]);
    assert!(
        f[1].evidence.contains("83.33") && f[1].evidence.contains("100.00"),
        "{}",
        f[1].evidence
    );
    assert_eq!(f[2].verdict, Verdict::Agrees, "{:?}", f[2]);
    assert!(f[2].evidence.contains("2.00x"), "{}", f[2].evidence);
    // Unskilled subjects were given more fluctuations.
    assert_eq!(f[3].verdict, Verdict::Agrees, "{:?}", f[3]);
}

#[test]
fn figure_data_hold_goal_inference_from_its_columns() {
    use intent_teleop::report::plot::{accuracy_curve, fluctuation_summary, timelines};
    let dir = agreeing_folder("goal-figures");
    let results = Results::load(&dir).expect("results");
    for g in fluctuation_summary(&results) {
        let goal = g
            .of(RecognizerKind::Goal)
            .expect("goal inference's fluctuations");
        assert!(goal.values.iter().all(|v| *v == 1.0), "{:?}", goal.values);
    }
    // Every fixture tick falls in the first bin (ticks end at 0.1 s of 10 s or more): goal
    // inference answered 7 of the 10 ticks and was right on 4.
    let curve = accuracy_curve(&results, 4).expect("curve");
    let goal = curve.of(RecognizerKind::Goal).expect("goal curve");
    assert!(
        (goal.target[0].mean - 4.0 / 7.0).abs() < 1e-12,
        "{:?}",
        goal.target[0]
    );
    assert!(goal.target[1].mean.is_nan());
    let tl = timelines(&results, &[0]).expect("timeline");
    let runs = tl[0].runs(RecognizerKind::Goal).expect("goal runs");
    assert_eq!(runs.len(), 2, "{runs:?}");
    assert!((runs[1].start_s - 0.07).abs() < 1e-12);
}

#[test]
fn findings_that_the_results_contradict_are_reported_as_disagreeing() {
    // The HMM fluctuates more, and max projection is faster for every target.
    let dir = write_folder(
        "disagree",
        |_, t| 10.0 + t as f64,
        |_, t| 20.0 + t as f64,
        false,
    );
    let results = Results::load(&dir).expect("results");
    let inputs = ReportInputs::new(&results, Vec::new()).expect("ticks");
    let f = assess_findings(&inputs, &TARGETS);
    assert_eq!(f[0].verdict, Verdict::Disagrees, "{:?}", f[0]);
    assert_eq!(f[2].verdict, Verdict::Disagrees, "{:?}", f[2]);
    let text = render(&inputs).expect("report");
    assert!(text.contains("**disagrees**"));
}

#[test]
fn timed_out_targets_are_left_out_and_small_samples_are_inconclusive() {
    // Every trial towards two of the targets times out in both modes (30 s); only target 0 can
    // be timed, so "twice as long for two of three targets" cannot be judged.
    let dir = write_folder(
        "untimed",
        |_, t| if t == 0 { 20.0 } else { 30.0 },
        |_, t| if t == 0 { 10.0 } else { 30.0 },
        true,
    );
    let results = Results::load(&dir).expect("results");
    let inputs = ReportInputs::new(&results, Vec::new()).expect("ticks");
    let f = assess_findings(&inputs, &TARGETS);
    assert_eq!(f[2].verdict, Verdict::NotTested, "{:?}", f[2]);
    assert!(
        f[2].evidence.contains("`B2/top` (0/2 and 0/2 succeeded)"),
        "{}",
        f[2].evidence
    );
    assert!(f[2].evidence.contains("2.00x"), "{}", f[2].evidence);

    // Two trials in all: maximum projection fluctuates more in both, but two pairs cannot
    // give p < 0.05 (the smallest two-sided p is 0.5).
    let dir = agreeing_folder("two-trials");
    let trials = std::fs::read_to_string(dir.join("trials.csv")).expect("read");
    let kept: Vec<&str> = trials.lines().take(3).collect();
    std::fs::write(dir.join("trials.csv"), kept.join("\n") + "\n").expect("write");
    let ticks = std::fs::read_to_string(dir.join("ticks.csv")).expect("read");
    let kept: Vec<&str> = ticks
        .lines()
        .filter(|l| l.starts_with("trial_id") || l.starts_with("0,") || l.starts_with("1,"))
        .collect();
    std::fs::write(dir.join("ticks.csv"), kept.join("\n") + "\n").expect("write");
    let mut m = manifest("two-trials", 2);
    m["complete"] = serde_json::json!(true);
    std::fs::write(dir.join("manifest.json"), m.to_string()).expect("write");
    let results = Results::load(&dir).expect("results");
    let inputs = ReportInputs::new(&results, Vec::new()).expect("ticks");
    let f = assess_findings(&inputs, &TARGETS);
    assert_eq!(f[0].verdict, Verdict::Inconclusive, "{:?}", f[0]);
    assert!(
        f[0].evidence
            .contains("the smallest p 2 pairs can give is 0.500"),
        "{}",
        f[0].evidence
    );
}

fn err_text(dir: &Path) -> String {
    match Results::load(dir) {
        Ok(_) => panic!("{} should not load", dir.display()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn broken_results_folders_are_refused_with_the_file_line_and_column() {
    // Missing file.
    let dir = agreeing_folder("missing-ticks");
    std::fs::remove_file(dir.join("ticks.csv")).expect("remove");
    let e = err_text(&dir);
    assert!(e.contains("ticks.csv"), "{e}");

    // A column missing from trials.csv.
    let dir = agreeing_folder("missing-column");
    let text = std::fs::read_to_string(dir.join("trials.csv")).expect("read");
    let cut: String = text
        .lines()
        .map(|l| l.split_once(',').map_or("", |x| x.1).to_string() + "\n")
        .collect();
    std::fs::write(dir.join("trials.csv"), cut).expect("write");
    let e = err_text(&dir);
    assert!(e.contains("trials.csv") && e.contains("trial_id"), "{e}");

    // A malformed field: line 4, column hmm_accuracy.
    let dir = agreeing_folder("bad-field");
    let text = std::fs::read_to_string(dir.join("trials.csv")).expect("read");
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[3] = lines[3].replacen(",0.8000,", ",zero point eight,", 1);
    std::fs::write(dir.join("trials.csv"), lines.join("\n") + "\n").expect("write");
    let e = err_text(&dir);
    assert!(
        e.contains("trials.csv:4") && e.contains("hmm_accuracy") && e.contains("zero point eight"),
        "{e}"
    );

    // An unfinished study.
    let dir = agreeing_folder("incomplete");
    let mut m = manifest("incomplete", 12);
    m["complete"] = serde_json::json!(false);
    std::fs::write(dir.join("manifest.json"), m.to_string()).expect("write");
    let e = err_text(&dir);
    assert!(
        e.contains("manifest.json") && e.contains("did not finish"),
        "{e}"
    );

    // No trials at all.
    let dir = agreeing_folder("empty");
    std::fs::write(
        dir.join("trials.csv"),
        format!("{}\n", trial_table().header()),
    )
    .expect("write");
    let e = err_text(&dir);
    assert!(e.contains("trials.csv") && e.contains("no trials"), "{e}");

    // A value no trial can have, a duplicated trial, a file cut off mid-line, an empty file.
    let dir = agreeing_folder("bad-values");
    let text = std::fs::read_to_string(dir.join("trials.csv")).expect("read");
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[2] = lines[2].replacen(",0.8000,", ",7.5000,", 1);
    std::fs::write(dir.join("trials.csv"), lines.join("\n") + "\n").expect("write");
    let e = err_text(&dir);
    assert!(
        e.contains("trials.csv:3") && e.contains("hmm_accuracy") && e.contains("fraction"),
        "{e}"
    );
    let dir = agreeing_folder("duplicate-id");
    let text = std::fs::read_to_string(dir.join("trials.csv")).expect("read");
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[5] = format!("2,{}", lines[5].split_once(',').map_or("", |x| x.1));
    std::fs::write(dir.join("trials.csv"), lines.join("\n") + "\n").expect("write");
    let e = err_text(&dir);
    assert!(
        e.contains("trials.csv:6") && e.contains("trial 2 is also on line 4"),
        "{e}"
    );
    let dir = agreeing_folder("cut-off");
    let text = std::fs::read_to_string(dir.join("trials.csv")).expect("read");
    std::fs::write(dir.join("trials.csv"), &text[..text.len() - 2]).expect("write");
    let e = err_text(&dir);
    assert!(e.contains("trials.csv") && e.contains("cut off"), "{e}");
    let dir = agreeing_folder("empty-ticks");
    std::fs::write(dir.join("ticks.csv"), "").expect("write");
    let e = err_text(&dir);
    assert!(e.contains("ticks.csv") && e.contains("empty"), "{e}");
    // A target the manifest does not list, in trials.csv and in ticks.csv.
    let dir = agreeing_folder("unknown-target");
    let text = std::fs::read_to_string(dir.join("trials.csv")).expect("read");
    std::fs::write(
        dir.join("trials.csv"),
        text.replacen(",C1/top,", ",C9/top,", 1),
    )
    .expect("write");
    let e = err_text(&dir);
    assert!(
        e.contains("trials.csv:2") && e.contains("`target`") && e.contains("C9/top"),
        "{e}"
    );
    let dir = agreeing_folder("unknown-answer");
    let text = std::fs::read_to_string(dir.join("ticks.csv")).expect("read");
    std::fs::write(
        dir.join("ticks.csv"),
        text.replacen(",C2/top,", ",C7/side,", 1),
    )
    .expect("write");
    let results = Results::load(&dir).expect("the trials are fine");
    let e = ReportInputs::new(&results, Vec::new())
        .err()
        .expect("an unknown answer")
        .to_string();
    assert!(
        e.contains("ticks.csv:3") && e.contains("max_projection_target") && e.contains("C7/side"),
        "{e}"
    );

    // A missing file is named once, with the system's reason.
    let dir = agreeing_folder("no-manifest");
    std::fs::remove_file(dir.join("manifest.json")).expect("remove");
    let e = err_text(&dir);
    assert_eq!(e.matches("No such file").count(), 1, "{e}");

    // Ticks of a trial trials.csv does not have, found while streaming.
    let dir = agreeing_folder("stray-ticks");
    let mut ticks = std::fs::read_to_string(dir.join("ticks.csv")).expect("read");
    let last = ticks.lines().last().expect("a row").to_string();
    ticks.push_str(&last.replacen("11,", "99,", 1));
    ticks.push('\n');
    std::fs::write(dir.join("ticks.csv"), ticks).expect("write");
    let results = Results::load(&dir).expect("the header is fine");
    let e = match ReportInputs::new(&results, Vec::new()) {
        Err(e @ ReportError::Field { .. }) => e.to_string(),
        other => panic!("{:?}", other.err()),
    };
    assert!(e.contains("ticks.csv:122") && e.contains("trial 99"), "{e}");
}

const BASELINE: &str = r#"
study = "agree-check"
trials = 12

[[check]]
metric = "hmm_accuracy"
at_least = 0.75

[[check]]
metric = "hmm_fluctuations"
below = "max_projection_fluctuations"

[[check]]
metric = "successful_time_s"
mode = "hmm"
near = 12.5
tolerance = 0.01

[[check]]
metric = "success_rate"
skill = "unskilled"
at_most = 0.5
"#;

#[test]
fn check_measures_each_bound_and_names_the_miss() {
    let dir = agreeing_folder("agree-check");
    let results = Results::load(&dir).expect("results");
    let baseline = Baseline::parse(Path::new("b.toml"), BASELINE).expect("baseline");
    let out = check(&results, &baseline).expect("checks");
    assert_eq!(out.len(), 4);
    assert!((out[0].measured - 0.8).abs() < 1e-12 && out[0].passed);
    assert!(out[1].passed && out[1].other.is_some_and(|o| o > out[1].measured));
    assert!((out[2].measured - 12.5).abs() < 1e-12 && out[2].passed);
    assert_eq!(out[2].trials, 6);
    // Five of the six unskilled trials succeeded (one max-projection trial took the whole
    // 30 s), so the success rate 5/6 breaks its ceiling of 0.5.
    assert!(
        (out[3].measured - 5.0 / 6.0).abs() < 1e-12,
        "{}",
        out[3].measured
    );
    assert!(!out[3].passed);
    assert_eq!(out[3].check.line, 19, "the line of its [[check]]");

    // Through the program: exit status 1 and the failing check named.
    let path = common::scratch_file("baseline-agree.toml", BASELINE);
    let (code, stdout, stderr) = common::run_cli(&[
        "check",
        dir.to_str().expect("utf-8"),
        "--baseline",
        path.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(stdout.contains("success_rate [unskilled]") && stdout.contains("FAILED"));
    assert!(stderr.contains("1 of 4 checks failed"), "{stderr}");
    let passing = BASELINE.replace("at_most = 0.5", "at_most = 0.9");
    let path = common::scratch_file("baseline-agree-ok.toml", &passing);
    let (code, stdout, _) = common::run_cli(&[
        "check",
        dir.to_str().expect("utf-8"),
        "--baseline",
        path.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{stdout}");
    assert!(stdout.contains("all 4 checks hold"));

    // A check that selects no trials fails, saying so; the others are still measured.
    let none = BASELINE.replace("skill = \"unskilled\"", "mode = \"oracle\"");
    let path = common::scratch_file("baseline-agree-none.toml", &none);
    let (code, stdout, _) = common::run_cli(&[
        "check",
        dir.to_str().expect("utf-8"),
        "--baseline",
        path.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 1, "{stdout}");
    assert!(stdout.contains("(selects no trials)"), "{stdout}");
    assert_eq!(stdout.matches("  ok").count(), 3, "{stdout}");

    // --list-metrics needs neither a results folder nor a baseline.
    let (code, stdout, stderr) = common::run_cli(&["check", "--list-metrics"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("hmm_object_accuracy") && stdout.contains("success_rate"));
}

#[test]
fn paired_and_ratio_checks_summarise_per_person_and_per_trial() {
    let dir = agreeing_folder("agree-paired");
    let results = Results::load(&dir).expect("results");
    let text = r#"study = "agree-paired"

[[check]]
metric = "completion_time_s"
mode = "max-projection"
paired_with = "hmm"
statistic = "median"
at_least = 1.0

[[check]]
metric = "completion_time_s"
mode = "max-projection"
paired_with = "hmm"
at_most = 100.0

[[check]]
metric = "max_projection_fluctuations"
ratio_to = "hmm_fluctuations"
statistic = "median"
at_most = 100.0

[[check]]
metric = "clutches"
ratio_to = "master_path_m"
at_most = 1000.0
"#;
    let baseline = Baseline::parse(Path::new("b.toml"), text).expect("baseline");
    let out = check(&results, &baseline).expect("checks");
    // The same differences worked out here, person by person.
    let mut d: Vec<f64> = results
        .trials
        .iter()
        .filter(|t| t.mode == Mode::MaxProjection)
        .map(|a| {
            let b = results
                .trials
                .iter()
                .find(|b| b.mode == Mode::Hmm && b.subject == a.subject && b.target == a.target)
                .expect("a pair");
            a.completion_time_s - b.completion_time_s
        })
        .collect();
    d.sort_by(f64::total_cmp);
    let median = (d[2] + d[3]) / 2.0;
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    assert_eq!(out[0].values, 6);
    assert_eq!(out[0].unit(), "pairs");
    assert!(
        (out[0].measured - median).abs() < 1e-12,
        "{} vs {median}",
        out[0].measured
    );
    assert!((out[1].measured - mean).abs() < 1e-12);
    assert!(out[0].requirement().starts_with("median >="));
    assert!(out[0].check.name.contains("- hmm") && out[0].check.name.starts_with("median"));
    // A zero denominator counts as infinite unless the numerator is 0 too.
    let mut r: Vec<f64> = results
        .trials
        .iter()
        .filter(|t| {
            t.stats(RecognizerKind::Hmm).fluctuations != 0
                || t.stats(RecognizerKind::MaxProjection).fluctuations != 0
        })
        .map(|t| {
            if t.stats(RecognizerKind::Hmm).fluctuations == 0 {
                f64::INFINITY
            } else {
                t.stats(RecognizerKind::MaxProjection).fluctuations as f64
                    / t.stats(RecognizerKind::Hmm).fluctuations as f64
            }
        })
        .collect();
    r.sort_by(f64::total_cmp);
    assert_eq!(out[2].values, r.len());
    let mid = r.len() / 2;
    let want = if r.len().is_multiple_of(2) {
        (r[mid - 1] + r[mid]) / 2.0
    } else {
        r[mid]
    };
    assert!(
        out[2].measured == want || (out[2].measured - want).abs() < 1e-12,
        "{} vs {want}",
        out[2].measured
    );
    let ratios: Vec<f64> = results
        .trials
        .iter()
        .filter(|t| t.master_path_m != 0.0)
        .map(|t| t.clutches as f64 / t.master_path_m)
        .collect();
    assert_eq!(out[3].values, ratios.len());
    assert!((out[3].measured - ratios.iter().sum::<f64>() / ratios.len() as f64).abs() < 1e-9);
}

#[test]
fn checks_that_could_not_fail_are_refused() {
    let bad = |check: &str| match Baseline::parse(
        Path::new("b.toml"),
        &format!("study = \"x\"\n[[check]]\n{check}"),
    ) {
        Ok(_) => panic!("accepted: {check}"),
        Err(e) => e.to_string(),
    };
    let e = bad("metric = \"success_rate\"\nat_least = 0.0\n");
    assert!(e.contains("b.toml:2") && e.contains("cannot fail"), "{e}");
    let e = bad("metric = \"hmm_accuracy\"\nat_most = 1.0\n");
    assert!(e.contains("a ceiling of 1"), "{e}");
    let e = bad("metric = \"hmm_fluctuations\"\nat_least = -1.0\n");
    assert!(e.contains("[0, inf]"), "{e}");
    // A difference of fractions lies in [-1, 1]; a ratio of amounts in [0, inf).
    let e = bad(
        "metric = \"hmm_accuracy\"\nmode = \"hmm\"\npaired_with = \"unassisted\"\nat_least = -1.0\n",
    );
    assert!(e.contains("[-1, 1]"), "{e}");
    let e = bad(
        "metric = \"hmm_fluctuations\"\nratio_to = \"max_projection_fluctuations\"\nat_least = 0.0\n",
    );
    assert!(e.contains("cannot fail"), "{e}");
    let e = bad("metric = \"hmm_accuracy\"\npaired_with = \"unassisted\"\nat_least = 0.1\n");
    assert!(e.contains("needs `mode`"), "{e}");
    let e = bad("metric = \"hmm_accuracy\"\nstatistic = \"mode\"\nat_least = 0.1\n");
    assert!(e.contains("`mean` or `median`"), "{e}");
    let e = bad("metric = \"hmm_accuracy\"\nat_least = nan\n");
    assert!(e.contains("finite"), "{e}");
    // A time ceiling at or above the study's timeout (30 s in these results) cannot fail.
    let dir = agreeing_folder("agree-timeout");
    let results = Results::load(&dir).expect("results");
    let late = Baseline::parse(
        Path::new("b.toml"),
        "study = \"agree-timeout\"\n[[check]]\nmetric = \"completion_time_s\"\nat_most = 30.0\n",
    )
    .expect("read");
    let e = check(&results, &late).expect_err("refused").to_string();
    assert!(e.contains("b.toml:2") && e.contains("timeout"), "{e}");
    // The share of trials whose last HMM answer is right counts the trials without one.
    let right = Baseline::parse(
        Path::new("b.toml"),
        "study = \"agree-timeout\"\n[[check]]\nmetric = \"hmm_final_right\"\nat_least = 0.01\n",
    )
    .expect("read");
    let out = check(&results, &right).expect("checks");
    let want = results
        .trials
        .iter()
        .filter(|t| !t.stats(RecognizerKind::Hmm).time_to_stable_s.is_nan())
        .count() as f64
        / results.trials.len() as f64;
    assert_eq!(out[0].values, results.trials.len());
    assert!((out[0].measured - want).abs() < 1e-12);
    // Within the range, the same checks are read.
    for ok in [
        "metric = \"success_rate\"\nat_least = 0.01\n",
        "metric = \"hmm_accuracy\"\nat_most = 0.99\n",
        "metric = \"hmm_accuracy\"\nmode = \"hmm\"\npaired_with = \"unassisted\"\nat_least = -0.5\n",
    ] {
        Baseline::parse(Path::new("b.toml"), &format!("study = \"x\"\n[[check]]\n{ok}"))
            .unwrap_or_else(|e| panic!("{ok}: {e}"));
    }
}

#[test]
fn malformed_baselines_are_refused_with_the_line() {
    let bad = |text: &str| match Baseline::parse(Path::new("b.toml"), text) {
        Ok(_) => panic!("accepted: {text}"),
        Err(e) => e.to_string(),
    };
    let e = bad("study = \"x\"\n\n[[check]]\nmetric = \"hmm_acuracy\"\nat_least = 0.4\n");
    assert!(
        e.contains("b.toml:3") && e.contains("unknown metric `hmm_acuracy`"),
        "{e}"
    );
    let e =
        bad("study = \"x\"\n[[check]]\nmetric = \"hmm_accuracy\"\nat_least = 0.4\nat_most = 0.9\n");
    assert!(e.contains("b.toml:2") && e.contains("exactly one"), "{e}");
    let e = bad(
        "study = \"x\"\n[[check]]\nmetric = \"hmm_accuracy\"\nmode = \"fast\"\nat_least = 0.4\n",
    );
    assert!(e.contains("unknown mode `fast`"), "{e}");
    let e = bad("study = \"x\"\n[[check]]\nmetric = \"hmm_accuracy\"\nat_lest = 0.4\n");
    assert!(e.contains("b.toml:4") && e.contains("at_lest"), "{e}");
    let e = bad("study = \"x\"\n");
    assert!(e.contains("no [[check]]"), "{e}");
    // A baseline for another study.
    let dir = agreeing_folder("agree-other");
    let results = Results::load(&dir).expect("results");
    let baseline = Baseline::parse(
        Path::new("b.toml"),
        "study = \"guard\"\n[[check]]\nmetric = \"hmm_accuracy\"\nat_least = 0.1\n",
    )
    .expect("baseline");
    let e = check(&results, &baseline)
        .expect_err("another study")
        .to_string();
    assert!(e.contains("`guard`") && e.contains("`agree-other`"), "{e}");
}

#[test]
fn the_report_command_draws_the_figures_and_embeds_each_one() {
    let dir = agreeing_folder("cli-report");
    let d = dir.to_str().expect("utf-8");
    let (code, stdout, stderr) = common::run_cli(&["report", d]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let text = std::fs::read_to_string(dir.join("report.md")).expect("report.md written");
    let links: Vec<&str> = text
        .match_indices("](figures/")
        .map(|(i, _)| {
            let rest = &text[i + 2..];
            &rest[..rest.find(')').expect("a closed link")]
        })
        .collect();
    assert!(links.len() >= 5, "{} figures embedded", links.len());
    for l in &links {
        assert!(dir.join(l).is_file(), "{l} is embedded but not written");
        assert!(l.ends_with(".png"));
    }
    assert!(stdout.contains("report.md"), "{stdout}");
    // Without figures: the same report, nothing embedded.
    let (code, _, stderr) = common::run_cli(&["report", d, "--no-figures"]);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(dir.join("report.md")).expect("report.md");
    assert!(!text.contains("](figures/"));
    assert!(text.contains("## Paired comparisons between modes"));
    // A folder that is not a results folder: the error names the missing manifest.
    let (code, _, stderr) = common::run_cli(&["report", "scenes"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("manifest.json"), "{stderr}");
}

/// The agreeing folder's twelve trials, then a copy of each in which the person changed their
/// mind 3 s in (first to the next target), slower, less accurate, and switching after
/// `1 + 0.1 k` s for the `k`-th copy.
fn folder_with_changes(name: &str) -> (PathBuf, Vec<TrialRecord>) {
    let mut rows = Vec::new();
    let mut id = 0;
    for s in 0..2 {
        for t in 0..3 {
            for mode in [Mode::MaxProjection, Mode::Hmm] {
                let time = 10.0 + s as f64 + 2.0 * t as f64;
                rows.push(trial(id, s, t, mode, time, 10, 60));
                id += 1;
            }
        }
    }
    let direct = rows.len();
    let changes: Vec<TrialRecord> = (0..direct)
        .map(|k| {
            let mut r = rows[k].clone();
            r.trial_id = (direct + k) as u64;
            let t = TARGETS
                .iter()
                .position(|x| *x == r.target)
                .expect("a target");
            r.first_target = TARGETS[(t + 1) % 3].into();
            r.change_at_s = 3.0;
            r.recognizer_mut(RecognizerKind::Hmm).switch_time_s = 1.0 + 0.1 * k as f64;
            r.recognizer_mut(RecognizerKind::Hmm).accuracy = 0.5;
            r.completion_time_s = if r.mode == Mode::Hmm { 15.0 } else { 20.0 };
            r
        })
        .collect();
    rows.extend(changes.iter().cloned());
    (write_rows(name, &rows), changes)
}

#[test]
fn trials_with_a_change_of_mind_are_checked_apart_and_reported_in_their_own_section() {
    let (dir, changes) = folder_with_changes("changes");
    let results = Results::load(&dir).expect("results");
    assert_eq!(results.trials.len(), 24);
    assert_eq!(
        results.trials.iter().filter(|t| t.changes_mind()).count(),
        12
    );
    let text = r#"study = "changes"

[[check]]
metric = "hmm_switch_time_s"
trials = "change-of-mind"
statistic = "median"
at_most = 1.5

[[check]]
metric = "hmm_accuracy"
trials = "direct"
at_least = 0.7

[[check]]
metric = "hmm_accuracy"
at_least = 0.7

[[check]]
metric = "completion_time_s"
mode = "max-projection"
paired_with = "hmm"
trials = "change-of-mind"
at_least = 4.0
"#;
    let baseline = Baseline::parse(Path::new("b.toml"), text).expect("baseline");
    let out = check(&results, &baseline).expect("checks");
    // The median of 1.0, 1.1, ..., 2.1 is 1.55: over the ceiling, and the name says which trials.
    assert_eq!(out[0].values, 12);
    assert!(
        (out[0].measured - 1.55).abs() < 1e-12,
        "{}",
        out[0].measured
    );
    assert!(!out[0].passed);
    assert_eq!(
        out[0].check.name,
        "median hmm_switch_time_s [change-of-mind]"
    );
    // Direct trials alone hold 0.8; pooled with the changes' 0.5 it is 0.65.
    assert!((out[1].measured - 0.8).abs() < 1e-12 && out[1].passed);
    assert!((out[2].measured - 0.65).abs() < 1e-12 && !out[2].passed);
    // A change trial pairs with the change trial of the same person (20 - 15 s), not with the
    // direct one.
    assert_eq!(out[3].values, 6);
    assert!((out[3].measured - 5.0).abs() < 1e-12);
    let e = Baseline::parse(
        Path::new("b.toml"),
        "study = \"x\"\n[[check]]\nmetric = \"hmm_accuracy\"\ntrials = \"sometimes\"\nat_least = 0.4\n",
    )
    .expect_err("an unknown kind of trial")
    .to_string();
    assert!(
        e.contains("b.toml:2") && e.contains("trials `sometimes`"),
        "{e}"
    );
    // A switch comes by the 30 s timeout less the 3 s change: a ceiling of 27 s cannot fail.
    let never = Baseline::parse(
        Path::new("b.toml"),
        "study = \"changes\"\n[[check]]\nmetric = \"hmm_switch_time_s\"\ntrials = \"change-of-mind\"\nat_most = 27.0\n",
    )
    .expect("a baseline");
    let e = check(&results, &never)
        .expect_err("a ceiling that cannot fail")
        .to_string();
    assert!(e.contains("cannot fail") && e.contains("27"), "{e}");
    let can = Baseline::parse(
        Path::new("b.toml"),
        "study = \"changes\"\n[[check]]\nmetric = \"hmm_switch_time_s\"\ntrials = \"change-of-mind\"\nat_most = 26.9\n",
    )
    .expect("a baseline");
    assert!(check(&results, &can).is_ok());

    // The report compares the modes on the direct trials and gives the changes a section.
    let d = dir.to_str().expect("utf-8");
    let (code, stdout, stderr) = common::run_cli(&["report", d, "--no-figures"]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let report = std::fs::read_to_string(dir.join("report.md")).expect("report.md");
    assert!(report.contains("| trials | 12 |"), "{report}");
    let section = &report[report.find("## Changes of mind").expect("the section")..];
    assert!(section.contains("In 12 trials"), "{section}");
    // HMM mode's six switch times are 1.1, 1.3, ..., 2.1: median 1.6, quartiles 1.35 and 1.85.
    let hmm_switch: Vec<f64> = changes
        .iter()
        .filter(|t| t.mode == Mode::Hmm)
        .map(|t| t.stats(RecognizerKind::Hmm).switch_time_s)
        .collect();
    assert_eq!(hmm_switch.len(), 6);
    let row = section
        .lines()
        .find(|l| l.starts_with("| hmm |"))
        .expect("an HMM-mode row");
    assert!(
        row.contains("| 6 | 6/6 | 15.00 | 1.60 [1.35, 1.85] | 6/6 | 0.500 |"),
        "{row}"
    );
}

/// Keeps only the columns of a CSV file that `keep` accepts.
fn drop_columns(path: &Path, keep: impl Fn(&str) -> bool) {
    let text = std::fs::read_to_string(path).expect("read");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let kept: Vec<usize> = (0..header.len()).filter(|&i| keep(header[i])).collect();
    let mut out = String::new();
    for line in std::iter::once(header.join(",").as_str()).chain(lines) {
        let fields: Vec<&str> = line.split(',').collect();
        let row: Vec<&str> = kept.iter().map(|&i| fields[i]).collect();
        out.push_str(&row.join(","));
        out.push('\n');
    }
    std::fs::write(path, out).expect("write");
}

#[test]
fn results_written_before_goal_inference_and_coverage_still_load_and_report() {
    let dir = agreeing_folder("before-goal");
    let later = |c: &str| {
        c.starts_with("goal_")
            || c == "assist_follows_goal"
            || c.ends_with("_coverage")
            || c.contains("_late_")
            || c.starts_with("assist")
            || c.ends_with("_switch_time_s")
            || c == "first_target"
            || c == "change_at_s"
    };
    drop_columns(&dir.join("trials.csv"), |c| {
        !later(c) || c == "assist_target"
    });
    drop_columns(&dir.join("ticks.csv"), |c| !c.starts_with("goal_"));
    let results = Results::load(&dir).expect("an older folder loads");
    assert_eq!(results.trials.len(), 12);
    for t in &results.trials {
        assert!(t.recognizer(RecognizerKind::Goal).is_none());
        let hmm = t.recognizer(RecognizerKind::Hmm).expect("the HMM ran");
        assert!(hmm.coverage.is_nan() && hmm.assist_follows.is_nan());
        assert_eq!(hmm.accuracy, 0.8);
        assert!(!t.changes_mind());
    }
    let inputs = ReportInputs::new(&results, Vec::new()).expect("ticks");
    let text = render(&inputs).expect("report");
    assert!(text.contains("| hmm | 6 | 6/6 | 12.5 ["), "{text}");
    // Goal inference's and the coverage cells are blank rather than zero.
    assert!(
        text.contains("| 66 [60, 72] | – | – | 0.800 | 0.900 | – |"),
        "{text}"
    );
}
