//! Model files round-trip exactly, and a file that does not fit is refused with an error that
//! says why: grasps that differ from the scene's (naming the shape class and both lists), another
//! format version, an unknown key, a shape class the scene needs but the file lacks.

mod common;

use intent_teleop::intent::{
    HmmRecognizer, HmmRecognizerConfig, IntentError, ModelBank, MODEL_FORMAT_VERSION,
};
use serde_json::Value;

#[test]
fn a_model_file_round_trips() {
    let bank = common::sticky_bank(6.0, 1.0);
    let text = bank.to_json_string();
    let back = ModelBank::from_json_str(&text).unwrap();
    assert_eq!(back, bank);
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["format_version"], MODEL_FORMAT_VERSION);
    assert_eq!(v["features"]["map"], "deviation");
    assert_eq!(
        v["shapes"]["sphere"]["grasps"],
        serde_json::json!(["top", "side"])
    );
    assert_eq!(v["provenance"]["made_by"], "tests/common");
}

#[test]
fn grasps_that_differ_from_the_scene_name_the_class_and_both_lists() {
    let bank = common::sticky_bank(6.0, 1.0);
    let mut v: Value = serde_json::from_str(&bank.to_json_string()).unwrap();
    v["shapes"]["sphere"]["grasps"] = serde_json::json!(["top", "front"]);
    let text = v.to_string();
    let bank = ModelBank::from_json_str(&text).unwrap();
    let scene = common::cylinder_sphere_scene();
    let e = ModelBank::from_json_str_for_scene(&text, &scene).unwrap_err();
    let msg = e.to_string();
    assert!(
        matches!(
            e,
            IntentError::GraspMismatch {
                class: "sphere",
                ..
            }
        ),
        "{msg}"
    );
    assert!(msg.contains("sphere"), "{msg}");
    assert!(msg.contains("[top, front]"), "{msg}");
    assert!(msg.contains("[top, side]"), "{msg}");
    assert!(msg.contains("B1"), "{msg}");
    let e = HmmRecognizer::new(&bank, &scene, HmmRecognizerConfig::default()).unwrap_err();
    assert!(matches!(e, IntentError::GraspMismatch { .. }));
}

#[test]
fn another_format_version_is_refused_first() {
    let text = r#"{"format_version": 2, "something_new": true}"#;
    let e = ModelBank::from_json_str(text).unwrap_err();
    assert_eq!(
        e,
        IntentError::FormatVersion {
            found: 2,
            expected: 1
        }
    );
    assert!(e.to_string().contains("version 2"));
}

#[test]
fn unknown_keys_and_missing_classes_are_refused() {
    let bank = common::sticky_bank(6.0, 1.0);
    let mut v: Value = serde_json::from_str(&bank.to_json_string()).unwrap();
    v["shapes"]["sphere"]["emissions"] = serde_json::json!([]);
    let e = ModelBank::from_json_str(&serde_json::to_string_pretty(&v).unwrap()).unwrap_err();
    assert!(matches!(e, IntentError::ModelSyntax { .. }), "{e}");
    assert!(e.to_string().contains("emissions"), "{e}");

    let mut v: Value = serde_json::from_str(&bank.to_json_string()).unwrap();
    v["shapes"].as_object_mut().unwrap().remove("cylinder");
    let e = ModelBank::from_json_str_for_scene(&v.to_string(), &common::cylinder_sphere_scene())
        .unwrap_err();
    assert!(e.to_string().contains("C1 is a cylinder"), "{e}");

    let mut v: Value = serde_json::from_str(&bank.to_json_string()).unwrap();
    v["shapes"]["sphere"]["rates"] = serde_json::json!([[1.0, 1.0], [1.0, 1.0]]);
    let e = ModelBank::from_json_str(&v.to_string()).unwrap_err();
    assert!(e.to_string().contains("sphere model"), "{e}");
}
