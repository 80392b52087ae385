//! The maximum-projection baseline has no memory: each tick's answer is the argmax of
//! translation cosine + rotation cosine over every target from that tick alone (a missing
//! channel contributing 0), a tick with both channels missing reports none, and an increment
//! aimed straight at a target (position and orientation, from the real reference vectors)
//! gives that target the score 2.

mod common;

use intent_teleop::intent::{
    FeatureConfig, FeatureExtractor, MaxProjection, Observation, Recognition, Recognizer,
    TargetIndex,
};
use intent_teleop::kinematics::{desired_directions, Pose, Twist};
use intent_teleop::scene::Scene;
use nalgebra::{Rotation3, Vector3};

/// One tick of `mp` on this tool pose and increment, observed as a trial observes it.
fn update<'a>(
    mp: &'a mut MaxProjection,
    scene: &Scene,
    tool: &Pose,
    inc: &Twist,
) -> &'a Recognition {
    let ex = FeatureExtractor::new(FeatureConfig::default(), &scene.targets()).unwrap();
    mp.observe(&ex.observation_of(tool, inc)).unwrap()
}

fn tool() -> Pose {
    Pose::new(
        Rotation3::from_euler_angles(0.2, 2.8, -0.4),
        Vector3::new(0.45, 0.25, -0.05),
    )
}

#[test]
fn an_increment_aimed_at_a_target_scores_two() {
    let scene = common::cylinder_sphere_scene();
    let targets = scene.targets();
    let mut mp = MaxProjection::new(FeatureConfig::default(), &scene).unwrap();
    for (i, t) in targets.iter().enumerate() {
        let d = desired_directions(&tool(), &t.pose_arm);
        let v = d.translation.unwrap().into_inner() * 1e-3;
        let w = d.rotation.unwrap().into_inner() * 5e-3;
        let inc = Twist::new(v.x, v.y, v.z, w.x, w.y, w.z);
        let rec = update(&mut mp, &scene, &tool(), &inc).clone();
        assert_eq!(rec.target_position, Some(i), "{}", t.label);
        assert_eq!(
            rec.target,
            Some(TargetIndex {
                object: t.object,
                grasp: t.grasp
            })
        );
        assert!((rec.scores[i] - 2.0).abs() < 1e-12);
        assert!(rec.confident);
    }
}

#[test]
fn below_the_noise_thresholds_there_is_no_answer() {
    let scene = common::cylinder_sphere_scene();
    let mut mp = MaxProjection::new(FeatureConfig::default(), &scene).unwrap();
    let t = &scene.targets()[1];
    let d = desired_directions(&tool(), &t.pose_arm);
    let v = d.translation.unwrap().into_inner() * 1e-3;
    assert!(update(
        &mut mp,
        &scene,
        &tool(),
        &Twist::new(v.x, v.y, v.z, 0.0, 0.0, 0.0)
    )
    .target
    .is_some());
    // 0.04 mm and 0.04 degrees: both below the defaults, so nothing is kept.
    let tiny = Twist::new(4e-5, 0.0, 0.0, 0.0, 0.04f64.to_radians(), 0.0);
    let rec = update(&mut mp, &scene, &tool(), &tiny);
    assert_eq!(rec.target, None);
    assert!(!rec.confident);
    // Non-finite inputs are missing ticks, never a panic.
    let rec = update(&mut mp, &scene, &tool(), &Twist::from_element(f64::NAN));
    assert_eq!(rec.target, None);
}

#[test]
fn each_tick_stands_alone() {
    let scene = common::cylinder_sphere_scene();
    let ex = FeatureExtractor::new(FeatureConfig::default(), &scene.targets()).unwrap();
    let mut a = MaxProjection::new(FeatureConfig::default(), &scene).unwrap();
    let mut b = MaxProjection::new(FeatureConfig::default(), &scene).unwrap();
    let mut rng = common::rng(3);
    use rand::RngExt;
    let mut o = Observation::missing(ex.n_targets());
    for _ in 0..50 {
        let inc =
            Twist::from_fn(|r, _| (if r < 3 { 1e-3 } else { 1e-2 }) * rng.random_range(-1.0..1.0));
        ex.observe(&tool(), &inc, &mut o);
        let ra = a.observe(&o).unwrap().clone();
        // A fresh baseline sees the same tick the same way: nothing carried over.
        b.reset();
        let rb = b.observe(&o).unwrap();
        assert_eq!(&ra, rb);
        // Translation only: the missing rotation contributes 0.
        let c = &o.cosines;
        let mut t_only = c.clone();
        t_only.rotation.iter_mut().for_each(|x| *x = f64::NAN);
        let r = b
            .observe(&Observation::from_cosines(t_only))
            .unwrap()
            .clone();
        for (s, t) in r.scores.iter().zip(&c.translation) {
            assert_eq!(*s, *t);
        }
    }
}
