//! Subject files: the shipped profiles (at least six, skilled and unskilled) parse and build an
//! operator; the printed default is the default profile; an unknown key, a value out of range
//! or a value of the wrong type is an error naming its line and field.

mod common;

use intent_teleop::kinematics::ControlFrame;
use intent_teleop::operator::subject::Skill;
use intent_teleop::operator::{
    SubjectError, SubjectProfile, SyntheticOperator, DEFAULT_SUBJECT_TOML,
};
use intent_teleop::teleop::{FrameMapping, OmniConfig};
use intent_teleop::toml_error::TomlError;

#[test]
fn shipped_subjects_parse_and_build() {
    let mut skilled = 0;
    let mut unskilled = 0;
    let dir = common::path("subjects");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let p = SubjectProfile::from_toml_str(&text)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(
            Some(p.id.as_str()),
            path.file_stem().and_then(|s| s.to_str()),
            "the id is the file name"
        );
        match p.skill {
            Skill::Skilled => skilled += 1,
            Skill::Unskilled => unskilled += 1,
            Skill::Recorded => panic!("{}: a subject file is a simulated person", path.display()),
        }
        SyntheticOperator::new(
            &p,
            &FrameMapping::new(ControlFrame::Base),
            &OmniConfig::default(),
            1,
        )
        .unwrap();
        n += 1;
    }
    assert!(
        n >= 6 && skilled >= 3 && unskilled >= 3,
        "{skilled} skilled, {unskilled} unskilled"
    );
}

#[test]
fn printed_default_is_the_default() {
    assert_eq!(
        SubjectProfile::from_toml_str(DEFAULT_SUBJECT_TOML).unwrap(),
        SubjectProfile::default()
    );
    // Every parameter is in the printed file, with a comment.
    let printed = toml::from_str::<toml::Table>(DEFAULT_SUBJECT_TOML).unwrap();
    let full = toml::from_str::<toml::Table>(&SubjectProfile::default().to_toml_string()).unwrap();
    assert_eq!(printed.len(), full.len());
    for (k, v) in &full {
        if let Some(t) = v.as_table() {
            assert_eq!(printed[k].as_table().unwrap().len(), t.len(), "[{k}]");
        }
    }
    for line in DEFAULT_SUBJECT_TOML.lines() {
        let l = line.trim();
        if l.contains(" = ") && !l.starts_with("description") {
            assert!(l.contains('#'), "no comment: {l}");
        }
    }
}

fn with(section: &str, line: &str) -> String {
    DEFAULT_SUBJECT_TOML.replacen(
        &format!("[{section}]\n"),
        &format!("[{section}]\n{line}\n"),
        1,
    )
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.starts_with(needle)).unwrap() + 1
}

#[test]
fn unknown_key_names_its_line() {
    let text = with("motor", "tremor_amplitude = 0.2");
    match SubjectProfile::from_toml_str(&text) {
        Err(SubjectError::Toml(TomlError {
            line,
            message,
            column: Some(_),
            ..
        })) => {
            assert_eq!(line, line_of(&text, "tremor_amplitude ="));
            assert!(message.contains("tremor_amplitude"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    let text = format!("{DEFAULT_SUBJECT_TOML}\n[strategy]\nx = 1\n");
    match SubjectProfile::from_toml_str(&text) {
        Err(SubjectError::Toml(TomlError {
            line,
            message,
            column: Some(_),
            ..
        })) => {
            assert_eq!(line, line_of(&text, "[strategy]"), "{message}");
            assert!(message.contains("strategy"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn out_of_range_names_line_and_field() {
    for (section, key, bad) in [
        ("perception", "reaction_time_s", "0.4"),
        ("planning", "overlap", "1.5"),
        ("mapping", "error_deg", "-3.0"),
        ("motor", "tremor_amplitude_mm", "nan"),
        ("clutch", "margin_mm", "0.0"),
        ("task", "timeout_s", "-1.0"),
    ] {
        let text = DEFAULT_SUBJECT_TOML
            .lines()
            .map(|l| {
                if l.starts_with(&format!("{key} = ")) {
                    format!("{key} = {bad}")
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        match SubjectProfile::from_toml_str(&text) {
            Err(SubjectError::Toml(TomlError {
                line,
                field: Some(field),
                message,
                ..
            })) => {
                assert_eq!(field, format!("{section}.{key}"));
                assert_eq!(line, line_of(&text, &format!("{key} = ")), "{field}");
                assert!(message.contains("out of range"), "{message}");
                let shown =
                    SubjectError::from(TomlError::invalid(line, field, message)).to_string();
                assert!(shown.starts_with(&format!("line {line}, field `{section}.{key}`")));
            }
            other => panic!("{key} = {bad}: {other:?}"),
        }
    }
    // A band given the wrong way round.
    let text = "[motor]\ntremor_frequency_hz = [12.0, 8.0]\n";
    match SubjectProfile::from_toml_str(text) {
        Err(SubjectError::Toml(TomlError {
            line,
            field: Some(field),
            ..
        })) => {
            assert_eq!((line, field.as_str()), (2, "motor.tremor_frequency_hz"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn wrong_type_names_its_line() {
    let text = with("planning", "dwell_s = \"long\"").replacen("dwell_s = 0.05", "", 1);
    match SubjectProfile::from_toml_str(&text) {
        Err(SubjectError::Toml(TomlError {
            line,
            column: Some(_),
            ..
        })) => assert_eq!(line, line_of(&text, "dwell_s = \"")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_operator_refuses_what_does_not_fit_the_master() {
    let mut p = SubjectProfile::default();
    p.clutch.margin_mm = 30.0; // the default workspace is 70 mm deep
    let e = SyntheticOperator::new(
        &p,
        &FrameMapping::new(ControlFrame::Base),
        &OmniConfig::default(),
        0,
    )
    .unwrap_err();
    assert!(e.to_string().contains("clutch.margin_mm"), "{e}");
    let mut p = SubjectProfile::default();
    p.motor.tremor_frequency_hz = [8.0, 12.0];
    let slow = OmniConfig {
        increment_period_s: 0.05,
        ..OmniConfig::default()
    };
    let e =
        SyntheticOperator::new(&p, &FrameMapping::new(ControlFrame::Base), &slow, 0).unwrap_err();
    assert!(e.to_string().contains("Nyquist"), "{e}");
}

#[test]
fn a_subject_file_cannot_say_it_is_a_recording() {
    // `recorded` labels replayed people in results; a subject file is a simulated person.
    let e =
        SubjectProfile::from_toml_str("id = \"x\"\nskill = \"recorded\"\n").expect_err("refused");
    assert!(e.to_string().contains("skill"), "{e}");
    assert!(SubjectProfile::from_toml_str("id = \"x\"\nskill = \"unskilled\"\n").is_ok());
}
