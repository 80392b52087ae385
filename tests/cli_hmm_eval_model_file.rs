//! `intent-teleop hmm eval` reads `{"kind": "file", "path", "shape"}`: the shape's HMM from a
//! trained model file whose path is relative to the JSON file, sequences of `2 K` observation
//! vectors with `null` for a missing value, and prints what the library computes for that HMM.

mod common;

use intent_teleop::scene::ShapeClass;
use serde_json::{json, Value};

#[test]
fn a_model_file_is_read_relative_to_the_input() {
    let bank = common::sticky_bank(6.0, 1.0);
    let model_path = common::scratch_file("models/bank.json", &bank.to_json_string());
    let seq = json!([
        [0.1, 0.2, 0.0, null],
        [null, null, null, null],
        [0.3, 0.1, 1.9, 0.5]
    ]);
    let input = json!({
        "model": {"kind": "file", "path": "models/bank.json", "shape": "sphere"},
        "sequences": [seq]
    });
    let path = common::scratch_file("eval_model_file.json", &input.to_string());
    assert!(model_path.starts_with(path.parent().unwrap()));
    let (code, stdout, stderr) = common::run_cli(&["hmm", "eval", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let got: Value = serde_json::from_str(&stdout).unwrap();
    let r = &got["results"][0];

    let hmm = bank.shape(ShapeClass::Sphere).unwrap().plain_hmm().unwrap();
    let obs: Vec<Vec<f64>> = seq
        .as_array()
        .unwrap()
        .iter()
        .map(|o| {
            o.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let want = hmm.evaluate(&obs).unwrap();
    assert!((r["log_likelihood"].as_f64().unwrap() - want.log_likelihood).abs() < 1e-12);
    assert_eq!(r["viterbi_path"], json!(want.viterbi.states));
    assert_eq!(common::rows(&r["posteriors"]).len(), 3);
}

#[test]
fn a_missing_model_file_or_shape_is_named() {
    let bank = common::sticky_bank(6.0, 1.0);
    let mut v: Value = serde_json::from_str(&bank.to_json_string()).unwrap();
    v["shapes"].as_object_mut().unwrap().remove("cylinder");
    common::scratch_file("models/sphere_only.json", &v.to_string());
    for (name, model, needle) in [
        (
            "no_file",
            json!({"kind": "file", "path": "models/absent.json", "shape": "sphere"}),
            "absent.json",
        ),
        (
            "no_class",
            json!({"kind": "file", "path": "models/sphere_only.json", "shape": "cylinder"}),
            "has no cylinder model",
        ),
        (
            "bad_shape",
            json!({"kind": "file", "path": "models/sphere_only.json", "shape": "cone"}),
            "`shape` = `cone`",
        ),
        (
            "wrong_length",
            json!({"kind": "file", "path": "models/sphere_only.json", "shape": "sphere"}),
            "expected 4 values",
        ),
    ] {
        let input = json!({"model": model, "sequences": [[[0.1, 0.2]]]});
        let path = common::scratch_file(&format!("eval_file_{name}.json"), &input.to_string());
        let (code, stdout, stderr) = common::run_cli(&["hmm", "eval", path.to_str().unwrap()]);
        assert_eq!(code, 1, "{name}");
        assert!(stdout.is_empty(), "{name}");
        assert!(stderr.contains(needle), "{name}: {stderr}");
    }
}
