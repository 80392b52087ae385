//! The HMM recogniser compares objects with different numbers of grasps fairly.
//! - With approach states that score every grasp's features (`sticky_bank`, as `train
//!   --approach-all-grasps` fits them), [`Fairness::PerGraspRatio`] is the fair rule: motion
//!   aimed at a sphere's grasp (two grasps, four features) is recognised as the sphere although
//!   a cylinder just behind it (four grasps, eight features) has the larger raw log-likelihood,
//!   and motion aimed at the cylinder's grasp is recognised as the cylinder. The raw comparison
//!   ([`Fairness::Raw`]) and the plain ratio get the first case wrong, so the test has teeth.
//! - With own-grasp approach states (the trained models, `own_grasp_approach`), the default
//!   plain ratio recognises the near object aimed at, where every-feature rates let a far
//!   object whose grasps lie in one direction outvote it under either rule.

mod common;

use intent_teleop::intent::{
    Cosines, Fairness, HmmRecognizer, HmmRecognizerConfig, ModelBank, Observation, Recognizer,
    TargetIndex,
};

/// Targets: C1/top, C1/side-60, C1/side0, C1/side+60, B1/top, B1/side. Deviations `1 - c`.
fn cosines(translation_dev: [f64; 6], rotation_dev: [f64; 6]) -> Cosines {
    Cosines {
        translation: translation_dev.iter().map(|d| 1.0 - d).collect(),
        rotation: rotation_dev.iter().map(|d| 1.0 - d).collect(),
    }
}

/// Aimed at B1/top exactly; C1 lies almost on the same line, turned a little away.
fn aimed_at_sphere() -> Cosines {
    cosines(
        [0.03, 0.03, 0.03, 0.03, 0.0, 0.02],
        [0.3, 0.4, 0.5, 0.6, 0.0, 0.7],
    )
}

/// Aimed at C1/side0 exactly; B1 somewhat off.
fn aimed_at_cylinder() -> Cosines {
    cosines(
        [0.01, 0.01, 0.0, 0.01, 0.05, 0.05],
        [0.5, 0.5, 0.0, 0.5, 0.4, 0.6],
    )
}

fn run(fairness: Fairness, c: &Cosines, ticks: usize) -> HmmRecognizer {
    run_bank(&common::sticky_bank(6.0, 1.0), fairness, c, ticks)
}

/// `ticks` ticks of `c` through a recogniser of `bank` on the cylinder-and-sphere scene.
fn run_bank(bank: &ModelBank, fairness: Fairness, c: &Cosines, ticks: usize) -> HmmRecognizer {
    let config = HmmRecognizerConfig {
        fairness,
        ..HmmRecognizerConfig::default()
    };
    let mut r = HmmRecognizer::new(bank, &common::cylinder_sphere_scene(), config).unwrap();
    observe(&mut r, c, ticks);
    r
}

fn observe(r: &mut HmmRecognizer, c: &Cosines, ticks: usize) {
    for _ in 0..ticks {
        r.observe(&Observation::from_cosines(c.clone())).unwrap();
    }
}

#[test]
fn the_raw_comparison_prefers_the_longer_vector() {
    let r = run(Fairness::Raw, &aimed_at_sphere(), 40);
    assert_eq!(r.recognition().target.map(|t| t.object), Some(0));
    let r = run(Fairness::NullRatio, &aimed_at_sphere(), 40);
    assert_eq!(
        r.recognition().target.map(|t| t.object),
        Some(0),
        "the plain ratio adds ln 2 per dimension, so it favours the longer vector too"
    );
}

#[test]
fn motion_aimed_at_the_sphere_is_the_sphere() {
    let r = run(Fairness::PerGraspRatio, &aimed_at_sphere(), 40);
    let rec = r.recognition();
    assert_eq!(
        rec.target,
        Some(TargetIndex {
            object: 1,
            grasp: 0
        })
    );
    assert_eq!(rec.target_position, Some(4));
    assert!(rec.confident, "{rec:?}");
    let sum: f64 = rec.scores.iter().sum();
    assert!((sum - 1.0).abs() < 1e-12, "{sum}");
}

#[test]
fn motion_aimed_at_the_cylinder_is_the_cylinder() {
    let r = run(Fairness::PerGraspRatio, &aimed_at_cylinder(), 40);
    let rec = r.recognition();
    assert_eq!(
        rec.target,
        Some(TargetIndex {
            object: 0,
            grasp: 2
        })
    );
    assert!(rec.confident, "{rec:?}");
}

#[test]
fn a_change_of_mind_is_followed() {
    let mut r = run(Fairness::PerGraspRatio, &aimed_at_cylinder(), 200);
    assert_eq!(r.recognition().target.map(|t| t.object), Some(0));
    observe(&mut r, &aimed_at_sphere(), 100);
    assert_eq!(
        r.recognition().target,
        Some(TargetIndex {
            object: 1,
            grasp: 0
        })
    );
}

#[test]
fn not_confident_before_the_minimum_ticks_nor_on_missing_ticks() {
    let r = run(Fairness::PerGraspRatio, &aimed_at_sphere(), 3);
    assert!(!r.recognition().confident);
    let mut r = run(Fairness::PerGraspRatio, &aimed_at_sphere(), 40);
    let before = r.recognition().clone();
    // A tick with both channels missing changes nothing.
    r.observe(&Observation::missing(6)).unwrap();
    assert_eq!(r.recognition(), &before);
    assert_eq!(r.informative_ticks(), 40);
    r.reset();
    assert_eq!(r.recognition().target, None);
    assert!(!r.recognition().confident);
}

/// Aimed at B1/top; the sphere's side grasp well off (a near object's grasps spread out), and
/// all four of C1's grasps, beyond, nearly on the line (a far object's grasps lie in one
/// direction). Rotations uninformative.
fn aimed_at_the_near_sphere() -> Cosines {
    cosines([0.03, 0.03, 0.03, 0.03, 0.0, 0.4], [0.3; 6])
}

/// `bank` with every approach state emitting only its own grasp's features.
fn own_grasp_bank(bank: &ModelBank) -> ModelBank {
    use intent_teleop::intent::{is_own_grasp_approach, own_grasp_approach};
    use intent_teleop::scene::ShapeClass;
    let shapes = [ShapeClass::Cylinder, ShapeClass::Sphere]
        .into_iter()
        .map(|class| {
            let model = bank.shape(class).unwrap();
            assert!(!is_own_grasp_approach(model));
            let own = own_grasp_approach(class, model).unwrap();
            assert!(is_own_grasp_approach(&own));
            (class, own)
        })
        .collect();
    ModelBank::new(
        *bank.features(),
        shapes,
        serde_json::json!({"made_by": "tests"}),
    )
    .unwrap()
}

#[test]
fn a_far_objects_grasps_in_one_direction_do_not_outvote_the_near_object_aimed_at() {
    // Rates fitted to every feature: sharp on every translation cosine, as demonstrations of
    // approaches from afar make them.
    let fitted_to_all = common::sticky_bank(6.0, 1.0);
    let own_only = own_grasp_bank(&fitted_to_all);
    let answer = |bank, fairness| {
        run_bank(bank, fairness, &aimed_at_the_near_sphere(), 40)
            .recognition()
            .target
    };
    assert_eq!(
        answer(&fitted_to_all, Fairness::NullRatio).map(|t| t.object),
        Some(0),
        "with every feature fitted, the cylinder's four nearly aimed-at grasps win"
    );
    assert_eq!(
        answer(&fitted_to_all, Fairness::PerGraspRatio).map(|t| t.object),
        Some(0),
        "dividing by the number of grasps does not undo it"
    );
    assert_eq!(
        answer(&own_only, Fairness::default()),
        Some(TargetIndex {
            object: 1,
            grasp: 0
        })
    );
    // The grasp within the object still follows the motion: aimed at C1/side0 it is C1/side0.
    let r = run_bank(&own_only, Fairness::default(), &aimed_at_cylinder(), 40);
    assert_eq!(
        r.recognition().target,
        Some(TargetIndex {
            object: 0,
            grasp: 2
        })
    );
}
