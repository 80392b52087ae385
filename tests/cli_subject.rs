//! `intent-teleop subject --print-config` prints a profile that `subject check` accepts, every
//! shipped subject checks, and a bad file exits non-zero naming the file, line and field.

mod common;

use std::process::Command;

fn cli(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_intent-teleop"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn print_config_then_check() {
    let (code, text, _) = cli(&["subject", "--print-config"]);
    assert_eq!(code, 0);
    assert_eq!(text, intent_teleop::operator::DEFAULT_SUBJECT_TOML);
    let path = common::scratch_file("printed_subject.toml", &text);
    let (code, out, err) = cli(&["subject", "check", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("ok"), "{out}");
}

#[test]
fn shipped_subjects_check() {
    for s in ["s1-skilled", "s4-unskilled"] {
        let (code, out, err) = cli(&["subject", "check", &format!("subjects/{s}.toml")]);
        assert_eq!(code, 0, "{s}: {err}");
        assert!(out.contains(s), "{out}");
    }
}

#[test]
fn bad_file_names_file_line_and_field() {
    let path = common::scratch_file(
        "bad_subject.toml",
        "id = \"x\"\n[planning]\noverlap = 2.0\n",
    );
    let (code, _, err) = cli(&["subject", "check", path.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("bad_subject.toml"), "{err}");
    assert!(err.contains("line 3, field `planning.overlap`"), "{err}");
    let (code, _, err) = cli(&["subject", "--help"]);
    assert_eq!(code, 0, "{err}");
}
