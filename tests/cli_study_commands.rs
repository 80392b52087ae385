//! `train`, `trial` and `replay` from the command line: training on the skilled subject's
//! demonstrations reproduces the committed default model byte for byte from the command
//! recorded in it; one trial writes one trial row and its ticks; a recording replays sample by
//! sample; every study command's help shows an example.

mod common;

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

fn scratch(name: &str) -> std::path::PathBuf {
    let d = common::path("target/tmp/cli_study").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn the_committed_model_is_what_its_command_makes() {
    let committed = std::fs::read_to_string(common::path("results/models/default.json")).unwrap();
    let model: serde_json::Value = serde_json::from_str(&committed).unwrap();
    let command = model["provenance"]["command"]
        .as_str()
        .expect("the model records its command");
    assert!(command.starts_with("intent-teleop train "), "{command}");
    let dir = scratch("train");
    let out = dir.join("model.json");
    let mut args: Vec<String> = command
        .split_whitespace()
        .skip(1)
        .map(String::from)
        .collect();
    let i = args.iter().position(|a| a == "--out").unwrap();
    args[i + 1] = out.display().to_string();
    let refs: Vec<&str> = args.iter().map(|a| a.as_str()).collect();
    let stdout = ok(&run(&refs));
    assert!(stdout.contains("trained 3 shape models"), "{stdout}");
    let mut fresh: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    // Only the output path in the recorded command differs.
    fresh["provenance"]["command"] = model["provenance"]["command"].clone();
    assert!(fresh == model, "retraining gave a different model");
}

#[test]
fn one_trial_and_one_replay() {
    let dir = scratch("trial");
    let out = dir.join("t");
    let stdout = ok(&run(&[
        "trial",
        "--subject",
        "subjects/s1-skilled.toml",
        "--target",
        "B2/top",
        "--mode",
        "oracle",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(stdout.contains("completion_time_s"), "{stdout}");
    let trials = std::fs::read_to_string(out.join("trials.csv")).unwrap();
    assert_eq!(trials.lines().count(), 2);
    assert!(trials.lines().nth(1).unwrap().contains(",B2/top,oracle,"));
    let ticks = std::fs::read_to_string(out.join("ticks.csv")).unwrap();
    assert!(ticks.lines().count() > 100);

    let rout = dir.join("r");
    ok(&run(&[
        "replay",
        "data/recordings/wpi_geomagic_touch_pose.csv",
        "--target",
        "C1/top",
        "--mode",
        "max-projection",
        "--out",
        rout.to_str().unwrap(),
    ]));
    let ticks = std::fs::read_to_string(rout.join("ticks.csv")).unwrap();
    assert_eq!(
        ticks.lines().count(),
        1 + 2743,
        "one tick per recorded sample"
    );
    let bad = run(&[
        "replay",
        "data/recordings/wpi_geomagic_touch_pose.csv",
        "--target",
        "Q1/top",
    ]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("Q1/top"));
    let bad = run(&[
        "trial",
        "--subject",
        "subjects/s1-skilled.toml",
        "--target",
        "C1/top",
        "--mode",
        "fast",
    ]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("unknown mode `fast`"));
}

#[test]
fn every_study_command_has_an_example() {
    for cmd in ["train", "trial", "run", "plan", "merge", "replay", "demo"] {
        let out = run(&[cmd, "--help"]);
        let text = ok(&out);
        assert!(
            text.contains("Example"),
            "{cmd} --help has no example:\n{text}"
        );
    }
}
