//! `intent-teleop train --fit baum-welch` writes a model whose provenance says so: the fit's
//! method, each shape's iterations, why EM stopped and its log-likelihoods (never decreasing),
//! the settings, and a command that includes the fit; the committed label-trained model reads
//! as fitted from labels; bad Baum-Welch settings and an unknown fit are refused.

mod common;

use intent_teleop::intent::ModelBank;
use serde_json::Value;

#[test]
fn a_baum_welch_model_records_its_fit() {
    let out = common::scratch_file("train_fit/bw.json", "");
    let out_s = out.to_str().unwrap();
    let (code, stdout, stderr) = common::run_cli(&[
        "train",
        "--out",
        out_s,
        "--repetitions",
        "1",
        "--fit",
        "baum-welch",
        "--fit-iterations",
        "5",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("Baum-Welch: box"), "{stdout}");
    let text = std::fs::read_to_string(&out).unwrap();
    let bank = ModelBank::from_json_str(&text).unwrap();
    assert_eq!(bank.fit_method(), "baum-welch");
    let p: &Value = bank.provenance();
    assert_eq!(p["settings"]["fit"]["kind"], "baum-welch");
    assert_eq!(p["settings"]["fit"]["max_iter"], 5);
    let command = p["command"].as_str().unwrap();
    assert!(
        command.contains("--fit baum-welch --fit-iterations 5 --fit-tol 0.01"),
        "{command}"
    );
    let shapes = p["fit"]["shapes"].as_object().unwrap();
    assert_eq!(shapes.len(), 3, "{shapes:?}");
    for (class, r) in shapes {
        let n = r["iterations"].as_u64().unwrap();
        assert!(n <= 5, "{class}: {n}");
        let how = r["stopped_by"].as_str().unwrap();
        assert!(
            ["tol", "max-iter", "grasp"].contains(&how),
            "{class}: {how}"
        );
        let ll = common::f64s(&r["log_likelihoods"]);
        assert!(
            !ll.is_empty() && ll.len() as u64 <= n + 1,
            "{class}: {ll:?}"
        );
        for w in ll.windows(2) {
            assert!(w[1] >= w[0] - 1e-9 * w[0].abs(), "{class}: {ll:?}");
        }
    }
}

#[test]
fn label_models_read_as_fitted_from_labels() {
    let text = std::fs::read_to_string(common::path("results/models/default.json")).unwrap();
    let bank = ModelBank::from_json_str(&text).unwrap();
    assert_eq!(bank.fit_method(), "labels");
    assert!(bank.provenance().get("fit").is_none());
}

#[test]
fn bad_fit_settings_are_refused() {
    for (args, needle, want) in [
        (
            vec!["--fit", "baum-welch", "--fit-iterations", "0"],
            "--fit-iterations 0",
            1,
        ),
        (
            vec!["--fit", "baum-welch", "--fit-tol", "-1"],
            "--fit-tol -1",
            1,
        ),
        (vec!["--fit", "em"], "invalid value 'em'", 2),
    ] {
        let out = common::scratch_file("train_fit/never.json", "");
        let _ = std::fs::remove_file(&out);
        let mut all = vec!["train", "--out", out.to_str().unwrap()];
        all.extend(&args);
        let (code, stdout, stderr) = common::run_cli(&all);
        assert_eq!(code, want, "{args:?}: {stderr}");
        assert!(stdout.is_empty(), "{args:?}: {stdout}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?} wrote a model");
    }
}

#[test]
fn help_explains_the_fits() {
    let (code, stdout, _) = common::run_cli(&["train", "--help"]);
    assert_eq!(code, 0);
    for needle in [
        "--fit <FIT>",
        "baum-welch",
        "--fit-iterations",
        "--fit-tol",
        "Examples:",
    ] {
        assert!(stdout.contains(needle), "{needle}: {stdout}");
    }
}
