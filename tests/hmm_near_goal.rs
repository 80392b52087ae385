//! Near a grasp the HMM leaves out the references that point nowhere: within
//! `min_reference_mm` of a target its translation feature is missing, within
//! `min_reference_deg` of its orientation its rotation feature; maximum projection keeps every
//! cosine. And a tick of slow motion counts as the fraction of a tick its speed is of
//! `full_evidence_mm`: fine positioning with the hand's noise keeps the answer the approach
//! gave, where counting every tick whole lets the noise move it.

mod common;

use intent_teleop::intent::{
    Fairness, FeatureConfig, FeatureExtractor, HmmRecognizer, HmmRecognizerConfig, Recognizer,
};
use intent_teleop::kinematics::{Pose, Twist};
use nalgebra::{Rotation3, Vector3};
use rand::RngExt as _;

#[test]
fn references_nearer_than_the_floor_are_missing_for_the_hmm_only() {
    let scene = common::cylinder_sphere_scene();
    let targets = scene.targets();
    let config = FeatureConfig {
        min_reference_mm: 20.0,
        min_reference_deg: 5.0,
        ..FeatureConfig::default()
    };
    let fx = FeatureExtractor::new(config, &targets).unwrap();
    let goal = targets[2].pose_arm; // C1/side0
                                    // 15 mm short of the goal along x, turned 3 degrees from it; moving and turning.
    let tool = Pose::new(
        goal.rotation * Rotation3::from_euler_angles(0.0, 0.0, 3f64.to_radians()),
        goal.translation - Vector3::new(0.015, 0.0, 0.0),
    );
    let inc = Twist::new(0.001, 0.0005, 0.0, 0.0, 0.0, 0.01);
    let o = fx.observation_of(&tool, &inc);
    let mut plain = Vec::new();
    let mut hmm = Vec::new();
    let object = targets[2].object;
    let n_plain = fx.object_features(&o.cosines, object, &mut plain);
    let n_hmm = fx.hmm_object_features(&o, object, &mut hmm);
    let k = fx.object_targets(object).len();
    assert_eq!(
        n_plain,
        2 * k,
        "every cosine present for maximum projection"
    );
    assert_eq!(
        n_hmm,
        2 * k - 2,
        "the goal's translation and rotation missing"
    );
    for (i, (p, h)) in plain.iter().zip(&hmm).enumerate() {
        if i == 2 || i == k + 2 {
            assert!(h.is_nan(), "feature {i} of the goal is present");
        } else {
            assert_eq!(p, h, "feature {i} changed");
        }
    }
    // Farther than the floor, nothing is left out.
    let far = Pose::new(
        goal.rotation * Rotation3::from_euler_angles(0.0, 0.0, 10f64.to_radians()),
        goal.translation - Vector3::new(0.05, 0.0, 0.0),
    );
    let o = fx.observation_of(&far, &inc);
    assert_eq!(fx.hmm_object_features(&o, object, &mut hmm), 2 * k);
    // A floor of zero leaves out nothing even at 1 mm.
    let off = FeatureExtractor::new(
        FeatureConfig {
            min_reference_mm: 0.0,
            min_reference_deg: 0.0,
            ..FeatureConfig::default()
        },
        &targets,
    )
    .unwrap();
    let near = Pose::new(
        goal.rotation * Rotation3::from_euler_angles(0.0, 0.0, 1f64.to_radians()),
        goal.translation - Vector3::new(0.001, 0.0, 0.0),
    );
    let o = off.observation_of(&near, &inc);
    assert_eq!(off.hmm_object_features(&o, object, &mut hmm), 2 * k);
}

/// The tool heads straight for C1/side0 along its approach from 0.3 m at 2 mm a tick, turning to the preshape's orientation on the way,, then holds within a
/// couple of millimetres of it with the hand's noise (0.05-0.15 mm a tick, random directions)
/// for 6 s. Returns the HMM's answers during the hold.
fn approach_then_hold(config: HmmRecognizerConfig, features: FeatureConfig) -> Vec<Option<usize>> {
    let scene = common::cylinder_sphere_scene();
    let targets = scene.targets();
    let goal = targets[2].pose_arm;
    let sticky = common::sticky_bank(6.0, 1.0);
    let bank = intent_teleop::intent::ModelBank::new(
        features,
        sticky
            .classes()
            .into_iter()
            .filter_map(|class| sticky.shape(class).map(|m| (class, m.clone())))
            .collect(),
        serde_json::json!({}),
    )
    .unwrap();
    let fx = FeatureExtractor::new(features, &targets).unwrap();
    let mut r = HmmRecognizer::new(&bank, &scene, config).unwrap();
    // Along the grasp's approach axis (the tool's z at the preshape), from 0.3 m back, turned
    // 0.6 rad from the preshape's orientation and turning to it on the way.
    let dir = -goal.rotation.matrix().column(2).into_owned();
    let mut p = goal.translation + dir * 0.3;
    let axis = nalgebra::Unit::new_normalize(Vector3::new(1.0, 1.0, 0.0));
    let ticks = 149;
    let turn = |theta: f64| goal.rotation * Rotation3::from_axis_angle(&axis, theta);
    for k in 0..ticks {
        let theta = 0.6 * (1.0 - k as f64 / ticks as f64);
        let d_theta = 0.6 / ticks as f64;
        let v = (goal.translation - p) / (ticks - k) as f64;
        // The base-frame rotation increment from turn(theta) to turn(theta - d_theta).
        let w = goal.rotation * (axis.into_inner() * -d_theta);
        let tool = Pose::new(turn(theta), p);
        let o = fx.observation_of(&tool, &Twist::new(v.x, v.y, v.z, w.x, w.y, w.z));
        r.observe(&o).unwrap();
        p += v;
    }
    assert_eq!(
        r.recognition().target_position,
        Some(2),
        "the approach is recognised"
    );
    let mut rng = common::rng(11);
    let mut answers = Vec::new();
    for _ in 0..600 {
        let n = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
        let size = rng.random_range(0.5e-4..1.5e-4);
        // Drift back towards the goal when more than 2 mm away.
        let back = goal.translation - p;
        let v = if back.norm() > 0.002 {
            back.normalize() * size
        } else {
            n * size
        };
        let tool = Pose::new(goal.rotation, p);
        let o = fx.observation_of(&tool, &Twist::new(v.x, v.y, v.z, 0.0, 0.0, 0.0));
        answers.push(r.observe(&o).unwrap().target_position);
        p += v;
    }
    answers
}

#[test]
fn fine_positioning_keeps_the_answer_the_approach_gave() {
    let right = |a: &[Option<usize>]| a.iter().filter(|x| **x == Some(2)).count();
    // A short memory (0.98, half a second of brisk motion) shows the difference the most.
    let memory = intent_teleop::intent::Memory::Forgetting { factor: 0.98 };
    // `sticky_bank`'s approach states score every grasp's features: the per-grasp rule.
    let fixed = HmmRecognizerConfig {
        memory,
        fairness: Fairness::PerGraspRatio,
        ..HmmRecognizerConfig::default()
    };
    let held = approach_then_hold(fixed, FeatureConfig::default());
    assert!(
        right(&held) >= 590,
        "with the floor and the weights the HMM stayed on the goal for {} of 600 ticks",
        right(&held)
    );
    // Every tick whole and every reference kept: the hand's noise moves the answer.
    let whole = HmmRecognizerConfig {
        memory,
        fairness: Fairness::PerGraspRatio,
        full_evidence_mm: 0.0,
        full_evidence_deg: 0.0,
        ..HmmRecognizerConfig::default()
    };
    let no_floor = FeatureConfig {
        min_reference_mm: 0.0,
        min_reference_deg: 0.0,
        ..FeatureConfig::default()
    };
    let drifted = approach_then_hold(whole, no_floor);
    assert!(
        right(&drifted) < 500,
        "without them it still stayed on the goal for {} of 600 ticks",
        right(&drifted)
    );
}
