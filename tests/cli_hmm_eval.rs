//! `intent-teleop hmm eval FILE` prints, for every sequence, the log-likelihood, Viterbi path,
//! Viterbi joint log-probability and posteriors that hmmlearn computed, to 1e-9 (the path
//! exactly), for every case of every fixture in `tests/fixtures/hmm/`; the fixtures' extra keys
//! (`expected`, `state_names`, `true_model`, ...) are ignored, so the single-case files are fed
//! as they are.

mod common;

use serde_json::Value;

fn check_output(label: &str, stdout: &str, expected: &Value) {
    let got: Value = serde_json::from_str(stdout).unwrap_or_else(|e| panic!("{label}: {e}"));
    let got = got["results"].as_array().unwrap();
    let want = expected["results"].as_array().unwrap();
    assert_eq!(got.len(), want.len(), "{label}");
    for (j, (g, w)) in got.iter().zip(want).enumerate() {
        for key in ["log_likelihood", "viterbi_log_prob"] {
            let (a, b) = (g[key].as_f64().unwrap(), w[key].as_f64().unwrap());
            assert!((a - b).abs() < 1e-9, "{label} [{j}] {key}: {a} vs {b}");
        }
        assert_eq!(g["viterbi_path"], w["viterbi_path"], "{label} [{j}]");
        let d = common::max_abs_diff(
            &common::rows(&g["posteriors"]),
            &common::rows(&w["posteriors"]),
        );
        assert!(d < 1e-9, "{label} [{j}] posteriors off by {d}");
    }
}

#[test]
fn single_case_fixtures_are_read_as_they_are() {
    for file in [
        "tests/fixtures/hmm/healthy_fever.json",
        "tests/fixtures/hmm/baum_welch_categorical.json",
    ] {
        let (code, stdout, stderr) = common::run_cli(&["hmm", "eval", file]);
        assert_eq!(code, 0, "{file}: {stderr}");
        assert!(stderr.is_empty(), "{file}: {stderr}");
        check_output(file, &stdout, &common::json(file)["expected"]);
    }
}

#[test]
fn every_case_of_the_random_fixtures_matches() {
    for file in [
        "tests/fixtures/hmm/categorical_random.json",
        "tests/fixtures/hmm/exponential_random.json",
    ] {
        for (c, case) in common::hmm_cases(file).iter().enumerate() {
            let name = format!(
                "eval_{}_{c}.json",
                file.rsplit('/').next().unwrap().trim_end_matches(".json")
            );
            let path = common::scratch_file(&name, &case.to_string());
            let (code, stdout, stderr) = common::run_cli(&["hmm", "eval", path.to_str().unwrap()]);
            assert_eq!(code, 0, "{file} case {c}: {stderr}");
            check_output(&format!("{file} case {c}"), &stdout, &case["expected"]);
        }
    }
}

#[test]
fn healthy_fever_prints_the_textbook_answer() {
    let (code, stdout, _) =
        common::run_cli(&["hmm", "eval", "tests/fixtures/hmm/healthy_fever.json"]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&stdout).unwrap();
    let r = &v["results"][0];
    assert_eq!(r["viterbi_path"], serde_json::json!([0, 0, 1]));
    let p = r["viterbi_log_prob"].as_f64().unwrap().exp();
    assert!((p - 0.01512).abs() < 1e-15, "{p}");
}

#[test]
fn null_is_a_missing_value() {
    // Dimension 1 missing everywhere equals the model without it.
    let with_null = r#"{"model": {"kind": "exponential", "startprob": [0.4, 0.6],
        "transmat": [[0.9, 0.1], [0.2, 0.8]], "rates": [[1.0, 7.0], [3.0, 0.5]]},
        "sequences": [[[0.2, null], [0.9, null], [0.1, null]]]}"#;
    let dropped = r#"{"model": {"kind": "exponential", "startprob": [0.4, 0.6],
        "transmat": [[0.9, 0.1], [0.2, 0.8]], "rates": [[1.0], [3.0]]},
        "sequences": [[[0.2], [0.9], [0.1]]]}"#;
    let a = common::scratch_file("eval_null.json", with_null);
    let b = common::scratch_file("eval_dropped.json", dropped);
    let (ca, sa, ea) = common::run_cli(&["hmm", "eval", a.to_str().unwrap()]);
    let (cb, sb, _) = common::run_cli(&["hmm", "eval", b.to_str().unwrap()]);
    assert_eq!((ca, cb), (0, 0), "{ea}");
    assert_eq!(sa, sb);
}

#[test]
fn help_shows_an_example() {
    let (code, stdout, _) = common::run_cli(&["hmm", "eval", "--help"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("Example:"), "{stdout}");
    assert!(stdout.contains("intent-teleop hmm eval"), "{stdout}");
}
