//! `intent-teleop hmm fit FILE` reproduces the reference fits: hmmlearn's categorical
//! Baum-Welch (`baum_welch_categorical.json`, 10 iterations, `tol = 0`) and the numpy EM of
//! exponential and truncated-exponential models with missing values, to 1e-8 (history, start,
//! transitions, emissions, final log-likelihood); it stops by `tol` after the first iteration
//! whose gain is below it, as hmmlearn does; the fitted model it prints is `hmm eval` input
//! that scores the printed final log-likelihood; and a shape model from a model file comes back
//! as a truncated-exponential model on the feature map's range; its help shows an example that
//! runs.

mod common;

use serde_json::{json, Value};

fn fit(name: &str, input: &Value) -> Value {
    let path = common::scratch_file(name, &input.to_string());
    let (code, stdout, stderr) = common::run_cli(&["hmm", "fit", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{name}: {stderr}");
    assert!(stderr.is_empty(), "{name}: {stderr}");
    serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{name}: {e}: {stdout}"))
}

fn max_diff(a: &Value, b: &Value) -> f64 {
    match (a, b) {
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{a} vs {b}");
            x.iter()
                .zip(y)
                .map(|(p, q)| max_diff(p, q))
                .fold(0.0, f64::max)
        }
        _ => (a.as_f64().unwrap() - b.as_f64().unwrap()).abs(),
    }
}

fn categorical_input(n_iter: u64, tol: f64) -> (Value, Value) {
    let mut fx = common::json("tests/fixtures/hmm/baum_welch_categorical.json");
    let want = fx["expected_baum_welch"].clone();
    fx["n_iter"] = json!(n_iter);
    fx["tol"] = json!(tol);
    (fx, want)
}

#[test]
fn categorical_fit_matches_hmmlearn() {
    let (input, want) = categorical_input(10, 0.0);
    let got = fit("fit_categorical.json", &input);
    assert_eq!(got["iterations"], json!(10));
    assert_eq!(got["stopped_by_tol"], json!(false));
    assert_eq!(got["model"]["kind"], json!("categorical"));
    let d = [
        max_diff(&got["log_likelihoods"], &want["history"]),
        max_diff(&got["model"]["startprob"], &want["startprob"]),
        max_diff(&got["model"]["transmat"], &want["transmat"]),
        max_diff(&got["model"]["emissionprob"], &want["emissionprob"]),
        max_diff(&got["final_log_likelihood"], &want["final_log_likelihood"]),
    ];
    assert!(d.iter().all(|&x| x < 1e-8), "{d:?}");
}

#[test]
fn rate_fits_match_the_numpy_reference() {
    for (file, emission) in [
        (
            "tests/fixtures/hmm/baum_welch_truncated_exponential.json",
            "truncated-exponential",
        ),
        (
            "tests/fixtures/hmm/baum_welch_exponential.json",
            "exponential",
        ),
    ] {
        let (code, stdout, stderr) = common::run_cli(&["hmm", "fit", file]);
        assert_eq!(code, 0, "{file}: {stderr}");
        let got: Value = serde_json::from_str(&stdout).unwrap();
        let want = &common::json(file)["expected_fit"];
        assert_eq!(got["model"]["kind"], json!(emission), "{file}");
        assert_eq!(got["iterations"], want["iterations"], "{file}");
        assert_eq!(got["stopped_by_tol"], want["stopped_by_tol"], "{file}");
        for (key, tol) in [("log_likelihoods", 1e-9), ("final_log_likelihood", 1e-9)] {
            let d = max_diff(&got[key], &want[key]);
            assert!(d < tol, "{file} {key} off by {d}");
        }
        for (key, tol) in [("startprob", 1e-9), ("transmat", 1e-9), ("rates", 1e-8)] {
            let d = max_diff(&got["model"][key], &want["model"][key]);
            assert!(d < tol, "{file} {key} off by {d}");
        }
    }
}

#[test]
fn tol_stops_after_the_first_small_gain() {
    // The gains of the reference history; a tol between two of them stops where hmmlearn would.
    let (_, want) = categorical_input(10, 0.0);
    let history = common::f64s(&want["history"]);
    let gains: Vec<f64> = history.windows(2).map(|w| w[1] - w[0]).collect();
    let tol = 0.5 * (gains[2] + gains[3]);
    let stop = gains.iter().position(|&g| g < tol).unwrap() + 2;
    assert!(
        stop < 10,
        "the fixture's gains must fall below {tol} before 10 iterations"
    );
    let (input, _) = categorical_input(10, tol);
    let got = fit("fit_categorical_tol.json", &input);
    assert_eq!(got["stopped_by_tol"], json!(true));
    assert_eq!(got["iterations"], json!(stop));
    let d = max_diff(&got["log_likelihoods"], &json!(history[..stop]));
    assert!(d < 1e-8, "{d}");
    // n_iter below that stops at n_iter, not by tol.
    let (input, _) = categorical_input(2, tol);
    let got = fit("fit_categorical_n_iter.json", &input);
    assert_eq!(got["stopped_by_tol"], json!(false));
    assert_eq!(got["iterations"], json!(2));
}

#[test]
fn the_fitted_model_is_eval_input_and_scores_its_final_log_likelihood() {
    let file = "tests/fixtures/hmm/baum_welch_truncated_exponential.json";
    let input = common::json(file);
    let (_, stdout, _) = common::run_cli(&["hmm", "fit", file]);
    let got: Value = serde_json::from_str(&stdout).unwrap();
    let eval_input = json!({"model": got["model"], "sequences": input["sequences"]});
    let path = common::scratch_file("fit_then_eval.json", &eval_input.to_string());
    let (code, stdout, stderr) = common::run_cli(&["hmm", "eval", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let eval: Value = serde_json::from_str(&stdout).unwrap();
    let total: f64 = eval["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["log_likelihood"].as_f64().unwrap())
        .sum();
    let want = got["final_log_likelihood"].as_f64().unwrap();
    assert!((total - want).abs() < 1e-12, "{total} vs {want}");
    // The fit improved on the start.
    assert!(want > got["log_likelihoods"][0].as_f64().unwrap() + 1.0);
}

#[test]
fn a_shape_model_from_a_model_file_is_fitted_as_truncated_exponential() {
    // The sphere model of a model file without a fine phase: 2 grasps, 4 features in [0, 2].
    let bank = common::sticky_bank(6.0, 1.0);
    let model_path = common::scratch_file("models/one_phase.json", &bank.to_json_string());
    let mut rng = common::rng(5);
    use rand::RngExt;
    let seqs: Vec<Vec<Vec<f64>>> = (0..3)
        .map(|_| {
            (0..30)
                .map(|_| (0..4).map(|_| rng.random_range(0.0..2.0)).collect())
                .collect()
        })
        .collect();
    let input = json!({
        "model": {"kind": "file", "path": model_path, "shape": "sphere"},
        "sequences": seqs, "n_iter": 3, "tol": 0.0,
    });
    let got = fit("fit_shape_model.json", &input);
    assert_eq!(got["model"]["kind"], json!("truncated-exponential"));
    assert_eq!(got["model"]["upper"], json!(2.0));
    assert_eq!(got["model"]["rates"].as_array().unwrap().len(), 2);
    assert_eq!(got["iterations"], json!(3));
    let h = common::f64s(&got["log_likelihoods"]);
    assert!(h[2] >= h[0], "{h:?}");

    // The committed model has a fine phase, whose emissions need the tool's distances: refused.
    let input = json!({
        "model": {"kind": "file", "path": common::path("results/models/default.json"),
                  "shape": "sphere"},
        "sequences": seqs, "n_iter": 3, "tol": 0.0,
    });
    let path = common::scratch_file("fit_fine_phase_model.json", &input.to_string());
    let (code, stdout, stderr) = common::run_cli(&["hmm", "fit", path.to_str().unwrap()]);
    assert_eq!(code, 1, "{stdout}");
    assert!(
        stderr.contains("fine phase") && stderr.contains("--one-phase"),
        "{stderr}"
    );
}

#[test]
fn help_shows_an_example_that_runs() {
    let (code, stdout, _) = common::run_cli(&["hmm", "fit", "--help"]);
    assert_eq!(code, 0);
    let example = stdout
        .lines()
        .skip_while(|l| !l.starts_with("Example:"))
        .nth(1)
        .unwrap_or_else(|| panic!("no example in {stdout}"))
        .trim();
    let args: Vec<&str> = example.split_whitespace().collect();
    assert_eq!(&args[..3], ["intent-teleop", "hmm", "fit"], "{example}");
    let (code, _, stderr) = common::run_cli(&args[1..]);
    assert_eq!(code, 0, "{example}: {stderr}");
}
