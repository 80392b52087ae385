//! The figures: their numbers against hand computations on a small results folder written
//! here from known rows, the files they write, and the errors for bad input.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use intent_teleop::intent::RecognizerKind;
use intent_teleop::report::plot::{
    accuracy_curve, completion_summary, default_timeline_trials, draw_all, fluctuation_summary,
    is_figure_file, timelines, tool_paths, PathSelection, PlotError, PlotOptions,
};
use intent_teleop::report::stats::MeanInterval;
use intent_teleop::report::{ReportError, Results};
use intent_teleop::study::Mode;

const TRIALS_HEADER: &str = "trial_id,scene,subject,skill,target,mode,repetition,seed,success,completion_time_s,master_path_m,master_rotation_rad,slave_path_m,slave_rotation_rad,clutches,hmm_fluctuations,max_projection_fluctuations,hmm_accuracy,hmm_object_accuracy,max_projection_accuracy,max_projection_object_accuracy,hmm_time_to_stable_s,max_projection_time_to_stable_s,final_position_error_m,final_orientation_error_rad,contact_ticks,max_object_displacement_m,objects_knocked";
const TICKS_HEADER: &str = "trial_id,tick,t_s,clutch,x_m,y_m,z_m,qx,qy,qz,qw,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,q7_rad,position_error_m,orientation_error_rad,hmm_target,hmm_probability,hmm_confident,max_projection_target,assist_target,contact,hmm_posterior,max_projection_score";

const TARGETS: [&str; 4] = ["C1/top", "C1/side", "P1/top", "P1/front"];
const TICKS_PER_TRIAL: usize = 10;

/// One fixture trial: `j = 4 subject + 2 mode + target`, subjects s1 (skilled) and s2
/// (unskilled), modes max-projection and hmm, targets C1/top and P1/top.
struct Spec {
    id: usize,
    subject: &'static str,
    skill: &'static str,
    mode: &'static str,
    target: &'static str,
    other_grasp: &'static str,
    other_object: &'static str,
    time_s: f64,
    success: bool,
}

fn spec(j: usize) -> Spec {
    let (subject, skill) = if j < 4 {
        ("s1", "skilled")
    } else {
        ("s2", "unskilled")
    };
    let mode = if (j / 2).is_multiple_of(2) {
        "max-projection"
    } else {
        "hmm"
    };
    let (target, other_grasp, other_object) = if j.is_multiple_of(2) {
        ("C1/top", "C1/side", "P1/top")
    } else {
        ("P1/top", "P1/front", "C1/top")
    };
    Spec {
        id: j,
        subject,
        skill,
        mode,
        target,
        other_grasp,
        other_object,
        time_s: 1.0 + 0.5 * j as f64,
        success: j != 2 && j != 5,
    }
}

/// The answers of tick `i` of trial `j`: the HMM is right from tick 4 in even trials (a
/// wrong grasp of the right object before) and from tick 8 in odd ones (no answer before);
/// maximum projection answers the other object except on the last tick, which it gets right.
fn answers(s: &Spec, i: usize) -> (&'static str, &'static str) {
    let hmm = if s.id.is_multiple_of(2) {
        if i >= 4 {
            s.target
        } else {
            s.other_grasp
        }
    } else if i >= 8 {
        s.target
    } else if i >= 4 {
        s.other_object
    } else {
        ""
    };
    let mp = if i == TICKS_PER_TRIAL - 1 {
        s.target
    } else {
        s.other_object
    };
    (hmm, mp)
}

fn manifest() -> String {
    r#"{
  "complete": true,
  "format": 1,
  "git_commit": "test",
  "version": "test",
  "study": {"name": "fixture", "seed": 1, "task": {"timeout_s": 5.0}},
  "trials": 8,
  "targets": [["C1/top", "C1/side", "P1/top", "P1/front"]],
  "subjects": [{"id": "s1", "skill": "skilled"}, {"id": "s2", "skill": "unskilled"}],
  "layout": [{
    "scene": "default",
    "table": {"top_centre_m": [0.6, 0.4, -0.35], "size_m": [0.4, 0.5, 0.04]},
    "objects": [
      {"id": "C1", "shape": "cylinder", "radius_m": 0.035, "height_m": 0.14,
       "position_m": [0.55, 0.3, -0.28], "quaternion_xyzw": [0.0, 0.0, 0.0, 1.0]},
      {"id": "P1", "shape": "box", "size_m": [0.06, 0.08, 0.1],
       "position_m": [0.65, 0.5, -0.3], "quaternion_xyzw": [0.0, 0.0, 0.3826834, 0.9238795]}
    ],
    "targets": [
      {"label": "C1/top", "position_m": [0.55, 0.3, -0.17], "approach": [0.0, 0.0, -1.0]},
      {"label": "C1/side", "position_m": [0.48, 0.3, -0.28], "approach": [1.0, 0.0, 0.0]},
      {"label": "P1/top", "position_m": [0.65, 0.5, -0.2], "approach": [0.0, 0.0, -1.0]},
      {"label": "P1/front", "position_m": [0.58, 0.5, -0.3], "approach": [1.0, 0.0, 0.0]}
    ]
  }]
}
"#
    .to_string()
}

fn target_position(label: &str) -> [f64; 3] {
    match label {
        "C1/top" => [0.55, 0.3, -0.17],
        _ => [0.65, 0.5, -0.2],
    }
}

/// Writes the fixture folder `name` under the test's scratch folder and returns it.
fn fixture(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("plot")
        .join(name);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    fs::write(dir.join("manifest.json"), manifest()).unwrap();
    let mut trials = format!("{TRIALS_HEADER}\n");
    let mut ticks = format!("{TICKS_HEADER}\n");
    for j in 0..8 {
        let s = spec(j);
        let hmm_fluct = if j % 2 == 0 { 1 } else { 0 };
        trials.push_str(&format!(
            "{},default,{},{},{},{},0,{},{},{:.3},0.5,1.0,0.6,1.1,2,{hmm_fluct},1,0.6,0.8,0.1,0.1,NaN,NaN,0.01,0.02,0,0.0,0\n",
            s.id, s.subject, s.skill, s.target, s.mode, 100 + j, u8::from(s.success), s.time_s
        ));
        let start = [0.2, 0.9, 0.3];
        let end = target_position(s.target);
        for i in 0..TICKS_PER_TRIAL {
            // Ticks at the middle of tenths of the trial: two in each of five bins.
            let t = (i as f64 + 0.5) / TICKS_PER_TRIAL as f64 * s.time_s;
            let f = i as f64 / (TICKS_PER_TRIAL - 1) as f64;
            let p: Vec<f64> = (0..3).map(|k| start[k] + f * (end[k] - start[k])).collect();
            let (hmm, mp) = answers(&s, i);
            ticks.push_str(&format!(
                "{j},{i},{t},1,{},{},{},0,0,0,1,0,0,0,0,0,0,0,0.1,0.1,{hmm},0.5,0,{mp},,0,0.25;0.25;0.25;0.25,0.5\n",
                p[0], p[1], p[2]
            ));
        }
    }
    fs::write(dir.join("trials.csv"), trials).unwrap();
    fs::write(dir.join("ticks.csv"), ticks).unwrap();
    dir
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn accuracy_curve_bins_equal_a_hand_computation() {
    let results = Results::load(&fixture("accuracy")).unwrap();
    let curve = accuracy_curve(&results, 5).unwrap();
    assert_eq!(curve.trials, 8);
    assert_eq!(curve.bins, 5);
    // The fixture's files are older than goal inference: it has no curve.
    assert!(curve.of(RecognizerKind::Goal).is_none());
    let h = curve.of(RecognizerKind::Hmm).expect("the HMM's curve");
    let m = curve.of(RecognizerKind::MaxProjection).expect("MP's curve");
    // HMM: even trials right from tick 4 (bins 2-4) and on the other grasp before; odd ones
    // silent in bins 0-1 (left out there: a tick without an answer is not wrong), on another
    // object in bins 2-3, right in bin 4.
    let hmm: Vec<f64> = h.target.iter().map(|m| m.mean).collect();
    assert_eq!(hmm, vec![0.0, 0.0, 0.5, 0.5, 1.0]);
    assert_eq!(
        h.target[0],
        MeanInterval::of(&[0.0; 4]),
        "bin 0: the four even trials"
    );
    // Bin 2 holds four ones and four zeros: s = sqrt(2/7), t(0.975, 7) = 2.364624.
    let half = 2.364624 * (2.0f64 / 7.0).sqrt() / 8f64.sqrt();
    assert!(
        close(h.target[2].low, 0.5 - half, 1e-5),
        "{:?}",
        h.target[2]
    );
    assert!(
        close(h.target[2].high, 0.5 + half, 1e-5),
        "{:?}",
        h.target[2]
    );
    assert_eq!(
        h.target[2],
        MeanInterval::of(&[1., 1., 1., 1., 0., 0., 0., 0.])
    );
    // Every trial agrees in bin 4: no width.
    assert_eq!(h.target[4].low, 1.0);
    assert_eq!(h.target[4].high, 1.0);
    // HMM, true object: even trials always on the object, odd ones only in bin 4.
    let obj: Vec<f64> = h.object.iter().map(|m| m.mean).collect();
    assert_eq!(obj, vec![1.0, 1.0, 0.5, 0.5, 1.0]);
    // Maximum projection: right on the last tick only, one of bin 4's two ticks.
    let mp: Vec<f64> = m.target.iter().map(|m| m.mean).collect();
    assert_eq!(mp, vec![0.0, 0.0, 0.0, 0.0, 0.5]);
    let mp_obj: Vec<f64> = m.object.iter().map(|m| m.mean).collect();
    assert_eq!(mp_obj, mp);
    assert!(close(curve.bin_centre(0), 0.1, 1e-12));
}

#[test]
fn completion_means_and_intervals_equal_the_statistics() {
    let results = Results::load(&fixture("completion")).unwrap();
    let groups = completion_summary(&results);
    // Two subjects by two modes, in manifest and Mode::ALL order.
    let keys: Vec<(&str, Mode)> = groups
        .iter()
        .map(|g| (g.subject.as_str(), g.mode))
        .collect();
    assert_eq!(
        keys,
        vec![
            ("s1", Mode::MaxProjection),
            ("s1", Mode::Hmm),
            ("s2", Mode::MaxProjection),
            ("s2", Mode::Hmm)
        ]
    );
    // s1, hmm: trials 2 (2.0 s, timed out) and 3 (2.5 s).
    let g = &groups[1];
    assert_eq!(g.trials.len(), 2);
    assert_eq!(g.all.n, 2);
    assert!(close(g.all.mean, 2.25, 1e-12));
    // n = 2: s = 0.25 sqrt(2), t(0.975, 1) = 12.7062; half = 12.7062 * 0.25.
    assert!(
        close(g.all.high - g.all.mean, 12.7062 * 0.25, 1e-3),
        "{:?}",
        g.all
    );
    assert_eq!(g.all, MeanInterval::of(&[2.0, 2.5]));
    assert_eq!(g.successful.n, 1);
    assert!(close(g.successful.mean, 2.5, 1e-12));
    assert!(g.successful.low.is_nan());
    assert_eq!(
        g.trials.iter().map(|p| p.success).collect::<Vec<_>>(),
        vec![false, true]
    );
    // s2, max-projection: trials 4 (3.0 s) and 5 (3.5 s, timed out).
    assert!(close(groups[2].all.mean, 3.25, 1e-12));
    assert!(close(groups[2].successful.mean, 3.0, 1e-12));
}

#[test]
fn fluctuation_summary_groups_by_skill_and_mode() {
    let results = Results::load(&fixture("fluctuations")).unwrap();
    let groups = fluctuation_summary(&results);
    assert_eq!(groups.len(), 4);
    assert_eq!(groups[0].skill, "skilled");
    assert_eq!(groups[0].mode, Mode::MaxProjection);
    // Trials 0 (even: 1 change) and 1 (odd: none).
    let hmm = groups[0].of(RecognizerKind::Hmm).expect("HMM");
    assert_eq!(hmm.values, vec![1.0, 0.0]);
    assert!(close(hmm.mean.mean, 0.5, 1e-12));
    let mp = groups[0].of(RecognizerKind::MaxProjection).expect("MP");
    assert_eq!(mp.mean, MeanInterval::of(&[1.0, 1.0]));
    assert!(groups[0].of(RecognizerKind::Goal).is_none());
    assert_eq!(groups[3].skill, "unskilled");
    assert_eq!(groups[3].mode, Mode::Hmm);
}

#[test]
fn timelines_and_paths_pick_the_first_skilled_subject() {
    let results = Results::load(&fixture("defaults")).unwrap();
    // s1's hmm trials, one per target.
    assert_eq!(default_timeline_trials(&results), vec![2, 3]);
    let tl = timelines(&results, &[2]).unwrap();
    let tl = &tl[0];
    assert_eq!(tl.targets, TARGETS);
    assert_eq!(tl.true_target, 0);
    // Trial 2: C1/side (index 1) for ticks 0-3, then C1/top to the end.
    let hmm = tl.runs(RecognizerKind::Hmm).expect("HMM runs");
    let runs: Vec<usize> = hmm.iter().map(|r| r.target).collect();
    assert_eq!(runs, vec![1, 0]);
    let t = |i: usize| (i as f64 + 0.5) / 10.0 * 2.0;
    assert!(close(hmm[0].start_s, t(0), 1e-12));
    assert!(close(hmm[0].end_s, t(4), 1e-12));
    assert!(close(hmm[1].end_s, t(9), 1e-12));
    assert!(tl.runs(RecognizerKind::Goal).is_none(), "no goal columns");
    let mp: Vec<usize> = tl
        .runs(RecognizerKind::MaxProjection)
        .expect("MP runs")
        .iter()
        .map(|r| r.target)
        .collect();
    assert_eq!(mp, vec![2, 0]);

    let selection = PathSelection::default_for(&results).unwrap();
    assert_eq!(selection.subject, "s1");
    assert_eq!(selection.target, "C1/top");
    let set = tool_paths(&results, &selection).unwrap();
    let ids: Vec<u64> = set.paths.iter().map(|p| p.trial.trial_id).collect();
    assert_eq!(ids, vec![0, 2]);
    assert!(set.layout.is_some());
    // Straight lines of ten ticks, all farther apart than the thinning step.
    assert_eq!(set.paths[0].points.len(), 10);
    assert!(close(set.paths[0].points[9][2], -0.17, 1e-12));
}

fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |o: usize| u32::from_be_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
    (be(16), be(20))
}

#[test]
fn draw_all_draws_every_figure_as_svg_and_png() {
    let dir = fixture("figures");
    let results = Results::load(&dir).unwrap();
    let figures = draw_all(&results, &PlotOptions::default()).unwrap();
    let names: Vec<&str> = figures.drawn().map(|f| f.name.as_str()).collect();
    assert_eq!(
        names,
        vec![
            "recognition-trial-2",
            "recognition-trial-3",
            "completion-time",
            "fluctuations",
            "accuracy",
            "tool-path"
        ]
    );
    assert_eq!(figures.skipped().count(), 0);
    let svg = |name: &str| {
        figures
            .drawn()
            .find(|f| f.name == name)
            .map(|f| f.svg.clone())
            .unwrap()
    };
    let timeline = svg("recognition-trial-2");
    for text in [
        "time (s)",
        "target (object/grasp)",
        "HMM answer",
        "maximum projection answer",
        "true target",
        "C1/top",
        "C1/side",
        "P1/front",
    ] {
        assert!(timeline.contains(text), "the timeline lacks `{text}`");
    }
    let completion = svg("completion-time");
    for text in [
        "completion time (s)",
        "subject",
        "s1",
        "s2",
        "max-projection assisted",
        "HMM assisted",
        "trial, timed out",
        "timeout",
    ] {
        assert!(
            completion.contains(text),
            "the completion figure lacks `{text}`"
        );
    }
    assert!(
        !completion.contains("oracle assisted"),
        "a mode with no trials in the legend"
    );
    let fluct = svg("fluctuations");
    for text in [
        "changes of recognised target per trial",
        "skilled subjects",
        "unskilled subjects",
        "HMM: mean, 95% CI",
    ] {
        assert!(
            fluct.contains(text),
            "the fluctuation figure lacks `{text}`"
        );
    }
    let acc = svg("accuracy");
    for text in [
        "normalised time t / T",
        "true object",
        "maximum projection: mean, 95% band",
    ] {
        assert!(acc.contains(text), "the accuracy figure lacks `{text}`");
    }
    let path = svg("tool-path");
    for text in ["x (m)", "y (m)", "z (m)", "start", "C1/top", "from above"] {
        assert!(path.contains(text), "the tool-path figure lacks `{text}`");
    }
    for f in figures.drawn() {
        assert!(
            f.svg.trim_end().ends_with("</svg>"),
            "{}: a cut SVG",
            f.name
        );
        let (w, h) = png_size(&f.png);
        assert!(w >= 1000 && h >= 550, "{}: {w}x{h}", f.name);
        // A blank canvas of this size compresses to a few kilobytes.
        assert!(f.png.len() > 30_000, "{}: {} bytes", f.name, f.png.len());
        assert!(is_figure_file(&f.svg_file_name()) && is_figure_file(&f.png_file_name()));
    }
}

#[test]
fn a_chosen_trial_is_drawn_and_an_unknown_one_is_an_error() {
    let dir = fixture("trial");
    let results = Results::load(&dir).unwrap();
    let options = PlotOptions {
        trial: Some(5),
        ..PlotOptions::default()
    };
    let figures = draw_all(&results, &options).unwrap();
    let first = figures.drawn().next().unwrap();
    assert_eq!(first.name, "recognition-trial-5");
    assert_eq!(first.png_file_name(), "recognition-trial-5.png");
    let path = figures.drawn().find(|f| f.name == "tool-path").unwrap();
    assert!(path.svg.contains("s2 towards P1/top"));

    let options = PlotOptions {
        trial: Some(99),
        ..PlotOptions::default()
    };
    let err = draw_all(&results, &options).unwrap_err();
    assert!(
        matches!(err, PlotError::UnknownTrial { id: 99, .. }),
        "{err:?}"
    );
    let text = err.to_string();
    assert!(
        text.contains("trial 99") && text.contains("trials.csv"),
        "{text}"
    );
}

#[test]
fn figures_without_their_data_say_what_is_missing() {
    let dir = fixture("no-data");
    let results = Results::load(&dir).unwrap();
    assert!(matches!(
        accuracy_curve(&results, 0),
        Err(PlotError::NoTimeBins)
    ));
    let nobody = PathSelection {
        scene: "default".into(),
        subject: "nobody".into(),
        target: "C1/top".into(),
    };
    match tool_paths(&results, &nobody) {
        Err(PlotError::NoPathTrials { subject, .. }) => assert_eq!(subject, "nobody"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_results_name_the_file() {
    // ticks.csv missing.
    let dir = fixture("no-ticks");
    fs::remove_file(dir.join("ticks.csv")).unwrap();
    let err = Results::load(&dir).unwrap_err();
    assert!(err.to_string().contains("ticks.csv"), "{err}");

    // A column missing from trials.csv.
    let dir = fixture("no-column");
    let text = fs::read_to_string(dir.join("trials.csv")).unwrap();
    fs::write(
        dir.join("trials.csv"),
        text.replace("hmm_fluctuations", "hmm_fluct"),
    )
    .unwrap();
    match Results::load(&dir).unwrap_err() {
        ReportError::MissingColumns { path, columns } => {
            assert!(path.ends_with("trials.csv"));
            assert_eq!(columns, "hmm_fluctuations");
        }
        other => panic!("{other}"),
    }

    // An answer that is not one of the manifest's targets.
    let dir = fixture("bad-answer");
    let text = fs::read_to_string(dir.join("ticks.csv")).unwrap();
    fs::write(dir.join("ticks.csv"), text.replacen("C1/side", "Z9/top", 1)).unwrap();
    let results = Results::load(&dir).unwrap();
    let err = draw_all(&results, &PlotOptions::default()).unwrap_err();
    assert!(
        matches!(err, PlotError::Results(ReportError::Field { .. })),
        "{err:?}"
    );
    assert!(err.to_string().contains("Z9/top"), "{err}");
}

#[test]
fn the_command_prints_each_figure_and_fails_clearly() {
    let exe = env!("CARGO_BIN_EXE_intent-teleop");
    let dir = fixture("cli");
    let out = dir.join("out");
    // A figure of an earlier run goes; a file of someone else's stays.
    fs::create_dir_all(&out).unwrap();
    fs::write(out.join("recognition-trial-999.svg"), "<svg/>").unwrap();
    fs::write(out.join("notes.txt"), "mine").unwrap();
    let run = Command::new(exe)
        .args([
            "plot",
            dir.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stdout = String::from_utf8_lossy(&run.stdout);
    for name in [
        "completion-time.svg",
        "completion-time.png",
        "tool-path.png",
    ] {
        assert!(
            stdout.contains(&out.join(name).display().to_string()),
            "{stdout}"
        );
    }

    let mut files: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert!(!files.iter().any(|n| n.contains("partial")), "{files:?}");
    assert!(!files.contains(&"recognition-trial-999.svg".to_string()));
    assert!(files.contains(&"notes.txt".to_string()), "{files:?}");
    let figures: Vec<&String> = files.iter().filter(|n| is_figure_file(n)).collect();
    assert_eq!(figures.len(), 12, "{files:?}");
    for name in figures {
        assert!(stdout.contains(&out.join(name).display().to_string()));
        let bytes = fs::read(out.join(name)).unwrap();
        if name.ends_with(".png") {
            png_size(&bytes);
        } else {
            assert!(String::from_utf8(bytes)
                .unwrap()
                .trim_end()
                .ends_with("</svg>"));
        }
    }
    assert!(stdout.contains("6 figures (12 files)"), "{stdout}");

    let missing = dir.join("does-not-exist");
    let run = Command::new(exe)
        .args(["plot", missing.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("manifest.json"), "{stderr}");

    let run = Command::new(exe)
        .args(["plot", dir.to_str().unwrap(), "--trial", "1234"])
        .output()
        .unwrap();
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("trial 1234"), "{stderr}");
    assert!(
        !dir.join("figures").exists(),
        "an error left a figures folder"
    );

    let help = Command::new(exe).args(["plot", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(
        help.contains("Example:") && help.contains("--trial"),
        "{help}"
    );
}

#[test]
fn without_a_layout_the_tool_path_says_the_objects_are_missing() {
    let dir = fixture("no-layout");
    let mut manifest: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    manifest.as_object_mut().unwrap().remove("layout");
    fs::write(dir.join("manifest.json"), manifest.to_string()).unwrap();
    let results = Results::load(&dir).unwrap();
    let figures = draw_all(&results, &PlotOptions::default()).unwrap();
    let path = figures.drawn().find(|f| f.name == "tool-path").unwrap();
    assert!(
        path.notes.iter().any(|n| n.contains("no scene layout")),
        "{:?}",
        path.notes
    );
    let svg = &path.svg;
    assert!(svg.contains("no scene layout"));
    assert!(
        !svg.contains("other targets"),
        "a legend entry for targets not drawn"
    );
}
