//! A knocked object takes its grasps with it: after an object moves, its targets are where a
//! scene that placed the object there would put them, the other objects' targets do not change
//! by a bit, and every consumer of the tick's scene state (the features, the operator's view of
//! the objects, the objects' poses the observers get) sees it where it now stands.

mod common;

use intent_teleop::intent::{FeatureConfig, FeatureExtractor};
use intent_teleop::kinematics::{Pose, Twist};
use intent_teleop::scene::Scene;
use intent_teleop::study::SceneState;

fn default_text() -> String {
    std::fs::read_to_string(common::path("scenes/default.toml")).unwrap()
}

#[test]
fn a_moved_objects_targets_follow_it() {
    let text = default_text();
    let scene = Scene::from_toml_str(&text).unwrap();
    let c1 = scene.objects.iter().position(|o| o.id == "C1").unwrap();
    let o = &scene.objects[c1];
    // The same scene with C1 pushed 5 cm along x, 3 cm along y and turned 30 degrees.
    let (x, y) = (o.pose.translation.x, o.pose.translation.y);
    let old = format!("position = [{x}, {y}]");
    assert!(text.contains(&old), "{old}");
    let moved_text = text.replacen(&old, &format!("position = [{}, {}]", x + 0.05, y + 0.03), 1);
    let yaw_old = "yaw_deg = -17.7";
    assert!(moved_text.contains(yaw_old));
    let moved_text = moved_text.replacen(yaw_old, "yaw_deg = 12.3", 1);
    let moved = Scene::from_toml_str(&moved_text).unwrap();

    let targets = scene.targets();
    let features = FeatureExtractor::new(FeatureConfig::default(), &targets).unwrap();
    let mut state = SceneState::new(&scene, &targets, Some(c1));
    let mut now: Vec<Pose> = scene.objects.iter().map(|o| o.pose).collect();
    // Resting objects: nothing moves, to the bit.
    state.update(now.clone());
    assert_eq!(state.targets(), &targets[..]);
    assert_eq!(state.original_targets(), &targets[..]);
    now[c1] = moved.objects[c1].pose;
    state.update(now.clone());
    let want = moved.targets();
    for (i, (got, want)) in state.targets().iter().zip(&want).enumerate() {
        if got.object == c1 {
            let e = (got.pose_arm.translation - want.pose_arm.translation).norm();
            assert!(e < 1e-12, "{}: {e}", got.label);
            let r = got.pose_arm.rotation.inverse() * want.pose_arm.rotation;
            assert!(r.angle() < 1e-12, "{}", got.label);
            let shift = (got.pose_arm.translation - targets[i].pose_arm.translation).norm();
            let turn = (got.pose_arm.rotation.inverse() * targets[i].pose_arm.rotation).angle();
            assert!(
                shift > 0.01 && turn > 0.5,
                "{} moved: {shift} m, {turn} rad",
                got.label
            );
        } else {
            assert_eq!(got, &targets[i], "{} stays", got.label);
        }
    }
    // The scene as placed is still there, for what must know where things began.
    assert_eq!(state.original_targets(), &targets[..]);
    // The observers get the objects where they stand.
    assert_eq!(state.objects_world(), &now[..]);
    // The operator sees the object where it stands: its centre in the arm's base frame is the
    // one a scene that placed it there gives.
    let seen = &state.surroundings().objects[c1].centre_m;
    let placed = intent_teleop::operator::Surroundings::of_scene(&moved, Some(c1));
    assert!((seen - placed.objects[c1].centre_m).norm() < 1e-12);
    let before = intent_teleop::operator::Surroundings::of_scene(&scene, Some(c1));
    assert!((seen - before.objects[c1].centre_m).norm() > 0.05);
    // The features point at the moved targets, and not at the scene's.
    let tool = Pose::identity();
    let i = state.targets().iter().position(|t| t.object == c1).unwrap();
    let d = state.targets()[i].pose_arm.translation.normalize() * 1e-3;
    let inc = Twist::new(d.x, d.y, d.z, 0.0, 0.0, 0.0);
    let mut o = intent_teleop::intent::Observation::missing(targets.len());
    features.observe_at(&tool, &inc, state.targets(), &mut o);
    assert!((o.cosines.translation[i] - 1.0).abs() < 1e-12);
    let placed = features.observation_of(&tool, &inc);
    assert!(placed.cosines.translation[i] < 0.9999);
    assert_eq!(
        o.distance_m[i],
        state.targets()[i].pose_arm.translation.norm()
    );
}
