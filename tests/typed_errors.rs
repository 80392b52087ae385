//! The library's errors say what went wrong in their types: a study that cannot be loaded names
//! the file (study, scene, subject or model) and why, a recogniser refuses an observation for
//! another scene, and the target selection and change-of-mind rule are written as before.

mod common;

use std::path::{Path, PathBuf};

use intent_teleop::intent::{build_recognizers, IntentError, Observation, RecognizerSettings};
use intent_teleop::operator::subject::SubjectError;
use intent_teleop::study::{
    load_model, ChangeOfMind, FileProblem, FirstTarget, LoadError, LoadedScene, LoadedStudy,
    SceneLoadError, Study, StudyError, StudyFileError, TargetSelection,
};
use intent_teleop::toml_error::TomlError;

/// A study of one trial whose scene, subject and model are the given files.
fn study_text(scene: &Path, subject: &Path, model: &Path) -> String {
    format!(
        "name = \"typed\"\nseed = 1\nscenes = [{:?}]\nsubjects = [{:?}]\ntargets = [\"C1/top\"]\n\
         modes = [\"unassisted\"]\nmodel = {:?}\n",
        scene.display().to_string(),
        subject.display().to_string(),
        model.display().to_string(),
    )
}

struct Files {
    scene: PathBuf,
    subject: PathBuf,
    model: PathBuf,
}

fn good() -> Files {
    Files {
        scene: common::path("scenes/default.toml"),
        subject: common::path("subjects/s1-skilled.toml"),
        model: common::path("results/models/default.json"),
    }
}

// The library's own error, returned as `LoadedStudy::load` returns it, to be matched by value.
#[allow(clippy::result_large_err)]
fn load(name: &str, files: &Files) -> Result<LoadedStudy, LoadError> {
    let study = common::scratch_file(
        &format!("typed-errors/study-{name}.toml"),
        &study_text(&files.scene, &files.subject, &files.model),
    );
    LoadedStudy::load(&study)
}

#[test]
fn the_files_load_as_they_are() {
    let study = load("good", &good()).expect("the study loads");
    assert_eq!(study.plan().expect("a plan").len(), 1);
}

#[test]
fn a_bad_scene_is_a_scene_error_with_its_path_line_and_field() {
    // The first object's mass below zero (read before the arm's URDF, which the scene's
    // scratch copy would not find).
    let text = std::fs::read_to_string(common::path("scenes/default.toml")).unwrap();
    let line = text.lines().position(|l| l.starts_with("mass =")).unwrap() + 1;
    let bad = text.replacen("\nmass = ", "\nmass = -1.0 # ", 1);
    let scene = common::scratch_file("typed-errors/bad-scene.toml", &bad);
    let files = Files {
        scene: scene.clone(),
        ..good()
    };
    match load("bad-scene", &files) {
        Err(LoadError::Scene {
            path,
            source:
                FileProblem::Invalid(SceneLoadError::Scene(TomlError {
                    line: l,
                    field: Some(field),
                    ..
                })),
        }) => {
            assert_eq!(path, scene);
            assert_eq!(l, line);
            assert!(field.ends_with(".mass"), "{field}");
        }
        other => panic!("expected a scene error, got {other:?}"),
    }
    // The same scene on its own, and a scene that is not there.
    assert!(matches!(
        LoadedScene::load(&scene),
        Err(LoadError::Scene { path, source: FileProblem::Invalid(_) }) if path == scene
    ));
    let missing = common::path("scenes/no-such-scene.toml");
    let files = Files {
        scene: missing.clone(),
        ..good()
    };
    let e = load("missing-scene", &files).unwrap_err();
    assert!(
        matches!(&e, LoadError::Scene { path, source: FileProblem::Read(_) } if *path == missing),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("reading the scene "), "{e}");
}

#[test]
fn a_bad_subject_is_a_subject_error_with_its_path_line_and_field() {
    let subject = common::scratch_file(
        "typed-errors/bad-subject.toml",
        "[planning]\noverlap = 1.5\n",
    );
    let files = Files {
        subject: subject.clone(),
        ..good()
    };
    match load("bad-subject", &files) {
        Err(LoadError::Subject {
            path,
            source:
                FileProblem::Invalid(SubjectError::Toml(TomlError {
                    line,
                    field: Some(field),
                    ..
                })),
        }) => {
            assert_eq!(path, subject);
            assert_eq!((line, field.as_str()), (2, "planning.overlap"));
        }
        other => panic!("expected a subject error, got {other:?}"),
    }
}

#[test]
fn a_bad_model_is_a_model_error_with_its_path_and_scene() {
    let model = common::scratch_file("typed-errors/bad-model.json", "{\"x\": 1}\n");
    let files = Files {
        model: model.clone(),
        ..good()
    };
    match load("bad-model", &files) {
        Err(LoadError::Model {
            path,
            source: FileProblem::Invalid(mismatch),
        }) => {
            assert_eq!(path, model);
            assert_eq!(mismatch.scene, "default");
        }
        other => panic!("expected a model error, got {other:?}"),
    }
    let scene = LoadedScene::load(&common::path("scenes/default.toml")).unwrap();
    assert!(matches!(
        load_model(&model, &scene),
        Err(LoadError::Model { path, .. }) if path == model
    ));
}

#[test]
fn a_bad_study_file_is_a_study_error_with_its_path_line_and_field() {
    let g = good();
    let text = study_text(&g.scene, &g.subject, &g.model) + "repetitions = 0\n";
    let study = common::scratch_file("typed-errors/bad-study.toml", &text);
    match LoadedStudy::load(&study) {
        Err(LoadError::Study {
            path,
            source:
                FileProblem::Invalid(StudyFileError::Invalid(StudyError::Toml(TomlError {
                    line,
                    field: Some(field),
                    ..
                }))),
        }) => {
            assert_eq!(path, study);
            assert_eq!((line, field.as_str()), (8, "repetitions"));
        }
        other => panic!("expected a study error, got {other:?}"),
    }
    // A study that names no model, and one that is not there.
    let text = study_text(&g.scene, &g.subject, &g.model)
        .lines()
        .filter(|l| !l.starts_with("model"))
        .collect::<Vec<_>>()
        .join("\n");
    let study = common::scratch_file("typed-errors/no-model.toml", &text);
    assert!(matches!(
        LoadedStudy::load(&study),
        Err(LoadError::Study { path, source: FileProblem::Invalid(StudyFileError::NoModel) })
            if path == study
    ));
    let missing = common::path("studies/no-such-study.toml");
    let e = LoadedStudy::load(&missing).unwrap_err();
    assert!(
        matches!(
            &e,
            LoadError::Study {
                source: FileProblem::Read(_),
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(e.path(), missing);
}

#[test]
fn an_observation_for_another_scene_is_an_error_and_changes_nothing() {
    let scene = LoadedScene::load(&common::path("scenes/default.toml")).unwrap();
    let bank = load_model(&common::path("results/models/default.json"), &scene).unwrap();
    let n = scene.targets.len();
    let mut recognizers =
        build_recognizers(&bank, &scene.scene, &RecognizerSettings::default()).unwrap();
    for r in &mut recognizers {
        let before = r.recognition().clone();
        let name = r.name();
        for wrong in [n - 1, n + 1] {
            match r.observe(&Observation::missing(wrong)) {
                Err(IntentError::ObservationTargets {
                    recognizer,
                    expected,
                    got,
                }) => {
                    assert_eq!((recognizer, expected, got), (name, n, wrong));
                }
                other => panic!("{name}: expected an error, got {other:?}"),
            }
            assert_eq!(r.recognition(), &before, "{}", r.name());
        }
        assert!(r.observe(&Observation::missing(n)).is_ok(), "{}", r.name());
    }
}

#[test]
fn target_selection_and_the_change_of_mind_rule_are_written_as_before() {
    for (selection, json) in [
        (TargetSelection::All, r#""all""#),
        (
            TargetSelection::OneGraspPerObject,
            r#""one-grasp-per-object""#,
        ),
        (
            TargetSelection::List(vec!["C1/top".into(), "B2/side".into()]),
            r#"["C1/top","B2/side"]"#,
        ),
    ] {
        assert_eq!(serde_json::to_string(&selection).unwrap(), json);
        let back: TargetSelection = serde_json::from_str(json).unwrap();
        assert_eq!(back, selection);
    }
    assert!(serde_json::from_str::<TargetSelection>(r#""some""#).is_err());

    let change = ChangeOfMind {
        after_s: 2.5,
        first: FirstTarget::NextObject,
        modes: None,
    };
    let json = serde_json::to_string(&change).unwrap();
    assert_eq!(json, r#"{"after_s":2.5,"first":"next-object"}"#);
    assert_eq!(serde_json::from_str::<ChangeOfMind>(&json).unwrap(), change);
    // Without `first`, the only rule.
    assert_eq!(
        serde_json::from_str::<ChangeOfMind>(r#"{"after_s":2.5}"#).unwrap(),
        change
    );
    assert_eq!(FirstTarget::NextObject.to_string(), "next-object");
    assert_eq!("next-object".parse(), Ok(FirstTarget::NextObject));
    assert!("random".parse::<FirstTarget>().is_err());

    // A study file's text gives the same, and so does the study written back as a manifest
    // would write it.
    let g = good();
    for (text, selection) in [
        ("\"all\"", TargetSelection::All),
        (
            "\"one-grasp-per-object\"",
            TargetSelection::OneGraspPerObject,
        ),
        ("[\"C1/top\"]", TargetSelection::List(vec!["C1/top".into()])),
    ] {
        let file = study_text(&g.scene, &g.subject, &g.model)
            .replace("targets = [\"C1/top\"]", &format!("targets = {text}"))
            + "\n[change_of_mind]\nafter_s = 2.5\nfirst = \"next-object\"\n";
        let study = Study::from_toml_str(&file).unwrap();
        assert_eq!(study.targets, selection);
        assert_eq!(study.change_of_mind.as_ref(), Some(&change));
        let json = serde_json::to_value(&study).unwrap();
        assert_eq!(
            json["targets"],
            serde_json::from_str::<serde_json::Value>(text).unwrap()
        );
        assert_eq!(json["change_of_mind"]["first"], "next-object");
        let back: Study = serde_json::from_value(json).unwrap();
        assert_eq!(back, study);
    }
}
