//! `intent-teleop hmm eval` refuses malformed input with exit code 1, nothing on stdout, and a
//! message on stderr that names the file and the field or index at fault: rows that do not sum
//! to 1, negative probabilities and rates, symbols out of range, ragged or negative observation
//! vectors, empty sequences, unknown model keys and kinds, a `file` model without its `shape`,
//! bad JSON and a missing file. A missing argument is a usage error (exit code 2).

mod common;

const CAT: &str = r#""kind": "categorical", "startprob": [0.6, 0.4],
    "transmat": [[0.7, 0.3], [0.4, 0.6]], "emissionprob": [[0.5, 0.4, 0.1], [0.1, 0.3, 0.6]]"#;
const EXP: &str = r#""kind": "exponential", "startprob": [0.6, 0.4],
    "transmat": [[0.7, 0.3], [0.4, 0.6]], "rates": [[1.0, 2.0], [3.0, 4.0]]"#;

fn cases() -> Vec<(&'static str, String, Vec<&'static str>)> {
    vec![
        (
            "row_sum",
            r#"{"model": {"kind": "categorical", "startprob": [0.6, 0.4],
                "transmat": [[0.5, 0.3], [0.4, 0.6]], "emissionprob": [[0.5, 0.5], [0.5, 0.5]]},
                "sequences": [[0]]}"#
                .into(),
            vec!["model", "`transmat[0]` sums to 0.8,", "expected 1"],
        ),
        (
            "startprob_sum",
            r#"{"model": {"kind": "categorical", "startprob": [0.5, 0.3],
                "transmat": [[0.7, 0.3], [0.4, 0.6]], "emissionprob": [[0.5, 0.5], [0.5, 0.5]]},
                "sequences": [[0]]}"#
                .into(),
            vec!["model", "`startprob` sums to 0.8"],
        ),
        (
            "negative_probability",
            r#"{"model": {"kind": "categorical", "startprob": [0.6, 0.4],
                "transmat": [[0.7, 0.3], [0.4, 0.6]], "emissionprob": [[1.2, -0.2], [0.5, 0.5]]},
                "sequences": [[0]]}"#
                .into(),
            vec!["`emissionprob[0][0]` = 1.2 is not a probability"],
        ),
        (
            "negative_rate",
            r#"{"model": {"kind": "exponential", "startprob": [0.6, 0.4],
                "transmat": [[0.7, 0.3], [0.4, 0.6]], "rates": [[1.0, 2.0], [3.0, -4.0]]},
                "sequences": [[[0.1, 0.2]]]}"#
                .into(),
            vec!["`rates[1][1]` = -4", "above zero"],
        ),
        (
            "symbol_out_of_range",
            format!(r#"{{"model": {{{CAT}}}, "sequences": [[0, 1], [0, 2, 3, 1]]}}"#),
            vec!["sequences[1]", "observation 2", "symbol 3 is out of range"],
        ),
        (
            "negative_symbol",
            format!(r#"{{"model": {{{CAT}}}, "sequences": [[0, -1]]}}"#),
            vec!["sequences[0]", "observation 1", "symbol index"],
        ),
        (
            "ragged_vectors",
            format!(r#"{{"model": {{{EXP}}}, "sequences": [[[0.1, 0.2], [0.3], [0.1, 0.1]]]}}"#),
            vec![
                "sequences[0]",
                "observation 1",
                "expected 2 values (one per dimension), got 1",
            ],
        ),
        (
            "negative_observation",
            format!(r#"{{"model": {{{EXP}}}, "sequences": [[[0.1, 0.2], [0.3, -0.5]]]}}"#),
            vec![
                "sequences[0]",
                "observation 1",
                "x[1] = -0.5 is outside the support",
            ],
        ),
        (
            "non_number_observation",
            format!(r#"{{"model": {{{EXP}}}, "sequences": [[[0.1, "a"]]]}}"#),
            vec!["sequences[0]", "observation 0: x[1]", "expected a number"],
        ),
        (
            "empty_sequence",
            format!(r#"{{"model": {{{CAT}}}, "sequences": [[0, 1], []]}}"#),
            vec!["sequences[1]", "the sequence is empty"],
        ),
        (
            "impossible_sequence",
            r#"{"model": {"kind": "categorical", "startprob": [1.0, 0.0],
                "transmat": [[1.0, 0.0], [0.0, 1.0]], "emissionprob": [[1.0, 0.0], [0.0, 1.0]]},
                "sequences": [[0, 1]]}"#
                .into(),
            vec!["sequences[0]", "probability zero", "observation 1"],
        ),
        (
            "unknown_model_key",
            r#"{"model": {"kind": "categorical", "startprob": [1.0], "transmat": [[1.0]],
                "emissionprob": [[1.0]], "emisionprob": [[1.0]]}, "sequences": []}"#
                .into(),
            vec!["model", "unknown key `emisionprob`"],
        ),
        (
            "missing_model_key",
            r#"{"model": {"kind": "exponential", "startprob": [1.0], "transmat": [[1.0]]},
                "sequences": []}"#
                .into(),
            vec!["model", "missing `rates`"],
        ),
        (
            "unknown_kind",
            r#"{"model": {"kind": "gaussian"}, "sequences": []}"#.into(),
            vec!["model", "unknown kind `gaussian`"],
        ),
        (
            "file_kind",
            r#"{"model": {"kind": "file", "path": "models/cylinder.json"}, "sequences": [[0]]}"#
                .into(),
            vec!["model", "missing `shape`"],
        ),
        (
            "matrix_entry_type",
            r#"{"model": {"kind": "categorical", "startprob": [0.5, 0.5],
                "transmat": [[0.5, "x"], [0.5, 0.5]], "emissionprob": [[1.0], [1.0]]},
                "sequences": []}"#
                .into(),
            vec!["`transmat[0][1]`: expected a number"],
        ),
        (
            "bad_json",
            r#"{"model": {"kind": "categorical", "#.into(),
            vec!["not valid JSON", "line 1"],
        ),
        (
            "not_an_object",
            "[1, 2, 3]".into(),
            vec!["expected a JSON object"],
        ),
        (
            "no_sequences",
            format!(r#"{{"model": {{{CAT}}}}}"#),
            vec!["missing `sequences`"],
        ),
    ]
}

#[test]
fn each_malformed_input_gives_its_error() {
    for (name, text, needles) in cases() {
        let path = common::scratch_file(&format!("bad_{name}.json"), &text);
        let path = path.to_str().unwrap();
        let (code, stdout, stderr) = common::run_cli(&["hmm", "eval", path]);
        assert_eq!(code, 1, "{name}: exit code {code}, stderr {stderr}");
        assert!(stdout.is_empty(), "{name}: printed {stdout}");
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
fn a_missing_file_is_named() {
    let (code, stdout, stderr) = common::run_cli(&["hmm", "eval", "no/such/model.json"]);
    assert_eq!(code, 1);
    assert!(stdout.is_empty());
    assert!(stderr.contains("no/such/model.json"), "{stderr}");
}

#[test]
fn a_missing_argument_is_a_usage_error() {
    let (code, stdout, stderr) = common::run_cli(&["hmm", "eval"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stdout.is_empty());
}
