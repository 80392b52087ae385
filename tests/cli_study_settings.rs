//! A study's `[recognizer.hmm]` settings reach the recogniser, the manifest and the report's
//! design table; `[output] scores = true` writes `scores.csv` in long form (every recogniser's
//! score over every target on every tick) and nothing asks for it otherwise.

mod common;

use std::collections::BTreeMap;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_intent-teleop"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A two-trial study (HMM and unassisted, 4 s each) in its own folder, with `extra` appended.
fn study(name: &str, extra: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = common::path("target/tmp/cli_study_settings").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let root = common::path("");
    let text = format!(
        "name = \"{name}\"\nseed = 5\nscenes = [\"{r}/scenes/default.toml\"]\nsubjects = [\"{r}/subjects/s1-skilled.toml\"]\ntargets = [\"C1/top\"]\nmodes = [\"hmm\", \"unassisted\"]\nmodel = \"{r}/results/models/default.json\"\n\n[task]\ntimeout_s = 4.0\n{extra}",
        r = root.display()
    );
    let file = dir.join("study.toml");
    std::fs::write(&file, text).unwrap();
    (file, dir.join("results"))
}

#[test]
fn recogniser_settings_reach_the_manifest_and_the_report() {
    let (file, out) = study(
        "settings",
        "\n[recognizer.hmm]\nconfidence = 0.95\nmin_informative_ticks = 25\nmemory = { kind = \"forgetting\", factor = 0.9 }\n",
    );
    ok(&run(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]));
    let manifest = common::json(
        out.join("manifest.json")
            .strip_prefix(common::path(""))
            .unwrap()
            .to_str()
            .unwrap(),
    );
    let hmm = &manifest["study"]["recognizer"]["hmm"];
    assert_eq!(hmm["confidence"], 0.95);
    assert_eq!(hmm["min_informative_ticks"], 25);
    assert_eq!(hmm["memory"]["kind"], "forgetting");
    assert_eq!(hmm["memory"]["factor"], 0.9);
    // Unset fields keep their defaults, written out.
    assert_eq!(hmm["fairness"], "null-ratio");
    ok(&run(&["report", out.to_str().unwrap(), "--no-figures"]));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("memory: forgetting factor 0.9; confidence 0.95; 25 informative ticks"),
        "{report}"
    );
    // The recogniser used them: it was never confident before 25 informative ticks, and in
    // 4 s at 0.95 it acted on fewer ticks than with the defaults.
    assert!(!out.join("scores.csv").exists(), "nobody asked for scores");
    let (file2, out2) = study("defaults", "");
    ok(&run(&[
        "run",
        file2.to_str().unwrap(),
        "--out",
        out2.to_str().unwrap(),
        "--quiet",
    ]));
    let confident = |dir: &std::path::Path| {
        let text = std::fs::read_to_string(dir.join("ticks.csv")).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = header.iter().position(|h| *h == "hmm_confident").unwrap();
        let trial = header.iter().position(|h| *h == "trial_id").unwrap();
        lines
            .filter(|l| {
                let f: Vec<&str> = l.split(',').collect();
                f[trial] == "0" && f[col] == "1"
            })
            .count()
    };
    let (strict, default) = (confident(&out), confident(&out2));
    assert!(
        strict < default,
        "confident on {strict} ticks at 0.95 against {default} with the defaults"
    );
}

#[test]
fn bad_recogniser_settings_name_the_field() {
    for (extra, field) in [
        ("\n[recognizer.hmm]\nconfidence = 1.5\n", "recognizer.hmm"),
        (
            "\n[recognizer.hmm]\nmemory = { kind = \"forgetting\", factor = 0.0 }\n",
            "memory.factor",
        ),
        (
            "\n[recognizer.hmm]\nmemory = { kind = \"forgetting\", factor = 0.49 }\n",
            "[0.5, 1]",
        ),
        ("\n[assist]\nhmm = \"oracle\"\n", "unknown variant `oracle`"),
        ("\n[recognizer.hmm]\nthreshold = 0.5\n", "threshold"),
        (
            "\n[recognizer.goal]\nbeta_per_m = -1.0\n",
            "goal.beta_per_m",
        ),
        ("\n[recognizer.goal]\nbeta = 1.0\n", "beta"),
        ("\n[output]\nscore = true\n", "score"),
    ] {
        let (file, out) = study("bad", extra);
        let o = run(&[
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        assert!(!o.status.success(), "{extra} was accepted");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("study.toml"), "{err}");
        assert!(err.contains(field), "{extra}: {err}");
        assert!(err.contains("line"), "{extra}: {err}");
        assert!(!out.join("manifest.json").exists());
    }
}

#[test]
fn scores_csv_holds_every_score_of_every_tick() {
    let (file, out) = study("scores", "\n[output]\nscores = true\n");
    ok(&run(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]));
    let scores = std::fs::read_to_string(out.join("scores.csv")).unwrap();
    let ticks = std::fs::read_to_string(out.join("ticks.csv")).unwrap();
    let mut lines = scores.lines();
    assert_eq!(lines.next(), Some("trial_id,tick,recognizer,target,score"));
    // (trial, tick, recogniser) -> scores over the 18 targets, in order.
    let mut by_tick: BTreeMap<(u64, u64, String), Vec<(String, f64)>> = BTreeMap::new();
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        assert_eq!(f.len(), 5, "{l}");
        by_tick
            .entry((f[0].parse().unwrap(), f[1].parse().unwrap(), f[2].into()))
            .or_default()
            .push((f[3].into(), f[4].parse().unwrap()));
    }
    let mut tl = ticks.lines();
    let header: Vec<&str> = tl.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (ti, tk, mpt, mps, post) = (
        col("trial_id"),
        col("tick"),
        col("max_projection_target"),
        col("max_projection_score"),
        col("hmm_posterior"),
    );
    let (gt, gp) = (col("goal_target"), col("goal_probability"));
    let (mut n, mut goal_answers) = (0, 0);
    for l in tl {
        let f: Vec<&str> = l.split(',').collect();
        let key = |r: &str| {
            (
                f[ti].parse().unwrap(),
                f[tk].parse().unwrap(),
                r.to_string(),
            )
        };
        let hmm = &by_tick[&key("hmm")];
        let mp = &by_tick[&key("max-projection")];
        let goal = &by_tick[&key("goal")];
        assert_eq!((hmm.len(), mp.len(), goal.len()), (18, 18, 18));
        // Goal inference's rows are its posterior; its answer, when it has one, the best.
        assert!((goal.iter().map(|(_, s)| s).sum::<f64>() - 1.0).abs() < 1e-4);
        if !f[gt].is_empty() {
            goal_answers += 1;
            let best = goal.iter().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
            assert_eq!(best.0, f[gt]);
            assert!((best.1 - f[gp].parse::<f64>().unwrap()).abs() <= 5.1e-5);
        }
        assert_eq!(hmm[0].0, "C1/top");
        // The HMM's rows are its posterior (ticks.csv rounds it to 4 places).
        let posterior: Vec<f64> = f[post].split(';').map(|p| p.parse().unwrap()).collect();
        for ((_, s), p) in hmm.iter().zip(&posterior) {
            assert!((s - p).abs() <= 5.1e-5, "{s} against {p}");
        }
        assert!((hmm.iter().map(|(_, s)| s).sum::<f64>() - 1.0).abs() < 1e-4);
        // Maximum projection's answer is its best score.
        if f[mpt].is_empty() {
            assert!(mp.iter().all(|(_, s)| *s == 0.0));
        } else {
            let best = mp.iter().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
            let answered = mp.iter().find(|(t, _)| t == f[mpt]).unwrap();
            assert_eq!(answered.1, best.1);
            assert!((answered.1 - f[mps].parse::<f64>().unwrap()).abs() <= 5.1e-5);
        }
        n += 1;
    }
    assert_eq!(by_tick.len(), 3 * n, "one block per recogniser and tick");
    assert!(
        goal_answers > n / 2,
        "goal inference answered {goal_answers} of {n} ticks"
    );
}
