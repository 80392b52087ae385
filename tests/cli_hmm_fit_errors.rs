//! `intent-teleop hmm fit` refuses bad input with exit code 1, nothing on stdout, and a message
//! on stderr naming the file and the field or sequence at fault: what `hmm eval` refuses (bad
//! rows, rates, symbols, vectors, keys, kinds, JSON, impossible sequences), and also a missing,
//! zero or fractional `n_iter`, a missing, negative or non-number `tol`, no sequences, an empty
//! sequence or one of a single observation, and data whose rate has no maximum-likelihood value
//! (every value 0). It never panics.

mod common;

const CAT: &str = r#""kind": "categorical", "startprob": [0.6, 0.4],
    "transmat": [[0.7, 0.3], [0.4, 0.6]], "emissionprob": [[0.5, 0.4, 0.1], [0.1, 0.3, 0.6]]"#;
const EXP: &str = r#""kind": "exponential", "startprob": [0.6, 0.4],
    "transmat": [[0.7, 0.3], [0.4, 0.6]], "rates": [[1.0, 2.0], [3.0, 4.0]]"#;
const TRUNC: &str = r#""kind": "truncated-exponential", "upper": 2.0, "startprob": [0.6, 0.4],
    "transmat": [[0.7, 0.3], [0.4, 0.6]], "rates": [[1.0, -2.0], [3.0, 0.0]]"#;
const SETTINGS: &str = r#""n_iter": 5, "tol": 0.01"#;

fn cases() -> Vec<(&'static str, String, Vec<&'static str>)> {
    vec![
        (
            "n_iter_zero",
            format!(r#"{{"model": {{{CAT}}}, "sequences": [[0, 1]], "n_iter": 0, "tol": 0.1}}"#),
            vec!["`n_iter` = 0", "at least 1"],
        ),
        (
            "n_iter_fraction",
            format!(r#"{{"model": {{{CAT}}}, "sequences": [[0, 1]], "n_iter": 2.5, "tol": 0.1}}"#),
            vec!["`n_iter` = 2.5", "whole number"],
        ),
        (
            "n_iter_missing",
            format!(r#"{{"model": {{{CAT}}}, "sequences": [[0, 1]], "tol": 0.1}}"#),
            vec!["missing `n_iter`"],
        ),
        (
            "tol_negative",
            format!(r#"{{"model": {{{CAT}}}, "sequences": [[0, 1]], "n_iter": 3, "tol": -1e-3}}"#),
            vec!["`tol` = -0.001", "0 or more"],
        ),
        (
            "tol_string",
            format!(r#"{{"model": {{{CAT}}}, "sequences": [[0, 1]], "n_iter": 3, "tol": "0"}}"#),
            vec!["`tol`: expected a number"],
        ),
        (
            "tol_missing",
            format!(r#"{{"model": {{{CAT}}}, "sequences": [[0, 1]], "n_iter": 3}}"#),
            vec!["missing `tol`"],
        ),
        (
            "no_sequences",
            format!(r#"{{"model": {{{CAT}}}, "sequences": [], {SETTINGS}}}"#),
            vec!["`sequences` is empty"],
        ),
        (
            "one_observation",
            format!(
                r#"{{"model": {{{EXP}}}, "sequences": [[[0.1, 0.2], [0.3, 0.1]], [[0.5, 0.5]]], {SETTINGS}}}"#
            ),
            vec!["sequences[1] has 1 observation", "at least 2"],
        ),
        (
            "empty_sequence",
            format!(r#"{{"model": {{{CAT}}}, "sequences": [[0, 1], []], {SETTINGS}}}"#),
            vec!["sequences[1]", "the sequence is empty"],
        ),
        (
            "no_maximum",
            r#"{"model": {"kind": "exponential", "startprob": [1.0], "transmat": [[1.0]],
                "rates": [[1.0, 2.0]]}, "sequences": [[[0.0, 0.2], [0.0, 0.3]]],
                "n_iter": 3, "tol": 0}"#
                .into(),
            vec![
                "`rates[0][0]` has no maximum-likelihood value",
                "rate would be infinite",
            ],
        ),
        (
            "row_sum",
            format!(
                r#"{{"model": {{"kind": "categorical", "startprob": [0.6, 0.4],
                "transmat": [[0.5, 0.3], [0.4, 0.6]], "emissionprob": [[0.5, 0.5], [0.5, 0.5]]}},
                "sequences": [[0, 1]], {SETTINGS}}}"#
            ),
            vec!["model", "`transmat[0]` sums to 0.8,", "expected 1"],
        ),
        (
            "negative_rate",
            format!(
                r#"{{"model": {{"kind": "exponential", "startprob": [0.6, 0.4],
                "transmat": [[0.7, 0.3], [0.4, 0.6]], "rates": [[1.0, 2.0], [3.0, -4.0]]}},
                "sequences": [[[0.1, 0.2], [0.1, 0.2]]], {SETTINGS}}}"#
            ),
            vec!["`rates[1][1]` = -4", "above zero"],
        ),
        (
            "truncated_upper",
            format!(
                r#"{{"model": {{"kind": "truncated-exponential", "upper": -1,
                "startprob": [1.0], "transmat": [[1.0]], "rates": [[1.0]]}},
                "sequences": [[[0.1], [0.2]]], {SETTINGS}}}"#
            ),
            vec!["model", "`upper` = -1"],
        ),
        (
            "truncated_out_of_support",
            format!(
                r#"{{"model": {{{TRUNC}}}, "sequences": [[[0.1, 0.2], [2.5, null]]], {SETTINGS}}}"#
            ),
            vec![
                "sequences[0]",
                "observation 1",
                "x[0] = 2.5 is outside the support [0, 2]",
            ],
        ),
        (
            "symbol_out_of_range",
            format!(r#"{{"model": {{{CAT}}}, "sequences": [[0, 1], [0, 2, 3, 1]], {SETTINGS}}}"#),
            vec!["sequences[1]", "observation 2", "symbol 3 is out of range"],
        ),
        (
            "negative_symbol",
            format!(r#"{{"model": {{{CAT}}}, "sequences": [[0, -1]], {SETTINGS}}}"#),
            vec!["sequences[0]", "observation 1", "symbol index"],
        ),
        (
            "ragged_vectors",
            format!(
                r#"{{"model": {{{EXP}}}, "sequences": [[[0.1, 0.2], [0.3], [0.1, 0.1]]], {SETTINGS}}}"#
            ),
            vec![
                "sequences[0]",
                "observation 1",
                "expected 2 values (one per dimension), got 1",
            ],
        ),
        (
            "negative_observation",
            format!(
                r#"{{"model": {{{EXP}}}, "sequences": [[[0.1, 0.2], [0.3, -0.5]]], {SETTINGS}}}"#
            ),
            vec![
                "sequences[0]",
                "observation 1",
                "x[1] = -0.5 is outside the support",
            ],
        ),
        (
            "impossible_sequence",
            format!(
                r#"{{"model": {{"kind": "categorical", "startprob": [1.0, 0.0],
                "transmat": [[1.0, 0.0], [0.0, 1.0]], "emissionprob": [[1.0, 0.0], [0.0, 1.0]]}},
                "sequences": [[0, 0], [0, 1]], {SETTINGS}}}"#
            ),
            vec!["sequences[1]", "probability zero", "observation 1"],
        ),
        (
            "unknown_model_key",
            format!(
                r#"{{"model": {{"kind": "truncated-exponential", "upper": 2, "startprob": [1.0],
                "transmat": [[1.0]], "rates": [[1.0]], "rate": [[1.0]]}},
                "sequences": [[[0.1], [0.2]]], {SETTINGS}}}"#
            ),
            vec!["model", "unknown key `rate`"],
        ),
        (
            "unknown_kind",
            format!(r#"{{"model": {{"kind": "gaussian"}}, "sequences": [], {SETTINGS}}}"#),
            vec!["model", "unknown kind `gaussian`"],
        ),
        (
            "bad_json",
            r#"{"model": {"kind": "categorical", "#.into(),
            vec!["not valid JSON", "line 1"],
        ),
        (
            "missing_sequences",
            format!(r#"{{"model": {{{CAT}}}, {SETTINGS}}}"#),
            vec!["missing `sequences`"],
        ),
    ]
}

#[test]
fn each_bad_input_gives_its_error() {
    for (name, text, needles) in cases() {
        let path = common::scratch_file(&format!("bad_fit_{name}.json"), &text);
        let path = path.to_str().unwrap();
        let (code, stdout, stderr) = common::run_cli(&["hmm", "fit", path]);
        assert_eq!(code, 1, "{name}: exit code {code}, stderr {stderr}");
        assert!(stdout.is_empty(), "{name}: printed {stdout}");
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
        assert!(
            stderr.contains(path),
            "{name}: `{stderr}` does not name the file"
        );
        for needle in needles {
            assert!(
                stderr.contains(needle),
                "{name}: `{stderr}` does not mention `{needle}`"
            );
        }
    }
}

#[test]
fn the_good_versions_of_the_settings_fit() {
    // The same inputs with valid settings succeed, so the errors above come from what is wrong.
    for (model, seq) in [
        (CAT, "[0, 1, 2, 1]"),
        (TRUNC, "[[0.1, 1.9], [null, 0.5], [1.0, 1.0]]"),
    ] {
        let text =
            format!(r#"{{"model": {{{model}}}, "sequences": [{seq}], "n_iter": 1, "tol": 0}}"#);
        let path = common::scratch_file("good_fit.json", &text);
        let (code, stdout, stderr) = common::run_cli(&["hmm", "fit", path.to_str().unwrap()]);
        assert_eq!(code, 0, "{stderr}");
        assert!(stdout.contains("\"iterations\": 1"), "{stdout}");
    }
}

#[test]
fn a_missing_file_is_named_and_a_missing_argument_is_a_usage_error() {
    let (code, stdout, stderr) = common::run_cli(&["hmm", "fit", "no/such/input.json"]);
    assert_eq!(code, 1);
    assert!(stdout.is_empty());
    assert!(stderr.contains("no/such/input.json"), "{stderr}");
    let (code, _, _) = common::run_cli(&["hmm", "fit"]);
    assert_eq!(code, 2);
}
