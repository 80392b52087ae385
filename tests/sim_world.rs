//! The Rapier world: the arm's link poses equal our FK of the measured joints to 1e-5 m; the
//! motors track a moving joint target (home plus sinusoids) within 5 mrad for 30 simulated
//! seconds without NaN or energy growth; objects on the table settle and stay put; a gripper
//! driven through an object pushes it and the contact is reported; the collision query finds a
//! hand pushed into the table; a joint aimed past its limit stops near it.

mod common;

use intent_teleop::kinematics::{orientation_error_rad, position_error_m, ArmState, Chain, Pose};
use intent_teleop::scene::Scene;
use intent_teleop::sim::check::approach;
use intent_teleop::sim::check::ReachSettings;
use intent_teleop::sim::{SimConfig, SimWorld};
use intent_teleop::teleop::{TeleopConfig, TeleopPipeline};
use nalgebra::Vector3;
use rand::RngExt;

#[test]
fn link_poses_match_fk() {
    let (scene, urdf, chain) = common::open_space();
    let mut world = SimWorld::new(&scene, &urdf, &chain, SimConfig::default()).unwrap();
    let mut rng = common::rng(51);
    let mut worst = (0.0_f64, 0.0_f64);
    for _ in 0..20 {
        let q: Vec<f64> = chain
            .joints
            .iter()
            .map(|j| rng.random_range(j.limits.lower..j.limits.upper))
            .collect();
        world.set_joint_positions(&q).unwrap();
        // A few steps under motors, then compare with FK of whatever was measured.
        for _ in 0..50 {
            world.step();
        }
        let measured = world.joint_positions();
        let ours = chain.link_poses(&measured).unwrap();
        let theirs = world.link_poses();
        let mut compared = 0;
        for (name, pose) in &ours {
            if let Some((_, p)) = theirs.iter().find(|(n, _)| n == name) {
                let fk_world = scene.arm.mount.compose(pose);
                worst.0 = worst.0.max(position_error_m(&fk_world, p));
                worst.1 = worst.1.max(orientation_error_rad(&fk_world, p));
                compared += 1;
            }
        }
        assert_eq!(compared, 8, "base and seven links compared");
    }
    eprintln!("link poses vs FK: {:.3e} m, {:.3e} rad", worst.0, worst.1);
    assert!(worst.0 < 1e-5, "link positions differ by {} m", worst.0);
    assert!(
        worst.1 < 1e-4,
        "link orientations differ by {} rad",
        worst.1
    );
}

#[test]
fn motors_track_a_moving_target() {
    let (scene, urdf, chain) = common::open_space();
    let cfg = SimConfig::default();
    let mut world = SimWorld::new(&scene, &urdf, &chain, cfg).unwrap();
    let home = scene.arm.home_q.clone();
    let dt = cfg.dt_s();
    let steps = (30.0 / dt) as usize;
    // A few tenths of a radian, kept inside each joint's limits.
    let amp: Vec<f64> = chain
        .joints
        .iter()
        .zip(&home)
        .map(|(j, h)| {
            0.3f64
                .min(j.limits.upper - h - 0.05)
                .min(h - j.limits.lower - 0.05)
        })
        .collect();
    assert!(amp.iter().all(|a| *a >= 0.1), "{amp:?}");
    let freq = [0.2, 0.3, 0.25, 0.35, 0.4, 0.3, 0.5];
    let target = |t: f64| -> (Vec<f64>, Vec<f64>) {
        let w = |j: usize| 2.0 * std::f64::consts::PI * freq[j];
        (
            (0..7)
                .map(|j| home[j] + amp[j] * (w(j) * t).sin())
                .collect(),
            (0..7).map(|j| amp[j] * w(j) * (w(j) * t).cos()).collect(),
        )
    };
    let mut max_err = 0.0_f64;
    let mut energy_first = 0.0_f64;
    let mut energy_last = 0.0_f64;
    for k in 0..steps {
        let t = (k + 1) as f64 * dt;
        let (q, qd) = target(t);
        world.set_joint_targets(&q, &qd).unwrap();
        world.step();
        let measured = world.joint_positions();
        assert!(measured.iter().all(|v| v.is_finite()), "NaN at step {k}");
        if t > 1.0 {
            for (m, want) in measured.iter().zip(&q) {
                max_err = max_err.max((m - want).abs());
            }
        }
        let e = world.kinetic_energy_j();
        if t < 10.0 {
            energy_first = energy_first.max(e);
        } else if t > 20.0 {
            energy_last = energy_last.max(e);
        }
        assert!(!world.contacts().arm_table && !world.contacts().arm_object);
    }
    eprintln!("tracking: max error {max_err:.6} rad; kinetic energy max {energy_first:.4} J (0-10 s), {energy_last:.4} J (20-30 s)");
    assert!(max_err <= 5e-3, "tracking error {max_err} rad");
    assert!(
        energy_last <= 1.2 * energy_first + 1e-6,
        "energy grew: {energy_first} J then {energy_last} J"
    );
}

#[test]
fn a_joint_aimed_past_its_limit_stops_at_it() {
    let (scene, urdf, chain) = common::open_space();
    let mut world = SimWorld::new(&scene, &urdf, &chain, SimConfig::default()).unwrap();
    let [worst_slow, worst_step] = common::aim_joint_6_past_its_limits(&mut world, &scene, &chain);
    eprintln!(
        "limits: joint 6 went at most {worst_slow:.5} rad past an end when aimed there slowly, \
         {worst_step:.5} rad when aimed there at once"
    );
    // The limit is soft against a motor this stiff: a few hundredths of the 0.5 rad aimed past.
    for worst in [worst_slow, worst_step] {
        assert!(worst < 0.1, "joint 6 went {worst} rad past its limit");
    }
}

#[test]
fn objects_settle_and_stay_put() {
    let (scene, urdf, chain) = common::default_scene();
    let mut world = SimWorld::new(&scene, &urdf, &chain, SimConfig::default()).unwrap();
    let home = scene.arm.home_q.clone();
    let zero = vec![0.0; 7];
    for _ in 0..30_000 {
        world.set_joint_targets(&home, &zero).unwrap();
        world.step();
    }
    let drift = world.object_displacements_m();
    eprintln!("settling: object drift over 30 s {drift:?} m");
    for (o, d) in scene.objects.iter().zip(drift) {
        assert!(d < 1e-3, "{} drifted {d} m", o.id);
    }
}

#[test]
fn a_gripper_driven_through_an_object_pushes_it() {
    let (scene, urdf, chain) = common::default_scene();
    let cfg = SimConfig::default();
    let mut world = SimWorld::new(&scene, &urdf, &chain, cfg).unwrap();
    let (moved, touched) = common::push_c1(&mut world, &scene, &chain);
    eprintln!("push: C1 moved {moved:.4} m, contact reported on {touched} steps");
    assert!(touched > 0, "no contact with C1 was reported");
    assert!(moved > 0.02, "C1 moved only {moved} m");
    // Another object far from the push stays where it was.
    assert!(world.object_displacements_m()[5] < 1e-3);
}

#[test]
fn a_gripper_held_near_an_object_does_not_touch_it() {
    // At the C1/side0 preshape the jaws stand off C1 by the grasp standoff: close enough for
    // the physics to keep speculative contact points, but not touching.
    let (scene, urdf, chain) = common::default_scene();
    let mut world = SimWorld::new(&scene, &urdf, &chain, SimConfig::default()).unwrap();
    let c1 = scene.target("C1/side0").unwrap();
    let (q_pre, pe, _) = approach(
        &chain,
        &scene.arm.home_q,
        &c1.pose_arm,
        &ReachSettings::default(),
    );
    assert!(pe < 1e-3);
    world.set_joint_positions(&q_pre).unwrap();
    let zero = vec![0.0; 7];
    let mut touching = 0;
    for _ in 0..500 {
        world.set_joint_targets(&q_pre, &zero).unwrap();
        world.step();
        touching += world.contacts().arm_object as u32;
    }
    assert_eq!(
        touching, 0,
        "steps reported as touching C1 while held off it"
    );
}

/// The joints that put the hand at C1's top preshape lowered 25 cm: inside C1 and the table.
fn hand_in_the_table(scene: &Scene, chain: &Chain) -> Vec<f64> {
    let c1 = scene.target("C1/top").unwrap();
    let low = Pose::new(
        c1.pose_arm.rotation,
        c1.pose_arm.translation - Vector3::z() * 0.25,
    );
    let (q, pe, _) = approach(
        chain,
        &scene.arm.home_q,
        &low,
        &ReachSettings {
            max_ticks: 4000,
            ..ReachSettings::default()
        },
    );
    assert!(pe < 1e-3, "could not reach into the table ({pe} m)");
    q
}

#[test]
fn collision_query_finds_a_hand_in_the_table() {
    let (scene, urdf, chain) = common::default_scene();
    let mut world = SimWorld::new(&scene, &urdf, &chain, SimConfig::default()).unwrap();
    assert!(
        !world.arm_intersections().arm_table,
        "home is clear of the table"
    );
    let q = hand_in_the_table(&scene, &chain);
    world.set_joint_positions(&q).unwrap();
    let hits = world.arm_intersections();
    assert!(
        hits.arm_table,
        "the hand is 10 cm into the table and no collision was found"
    );
    assert!(hits.objects_touched.contains(&0));
}

#[test]
fn clearance_is_the_gap_from_the_finger_tips_to_the_table() {
    // The table alone, far from the objects' scene: the tool pointing straight down, 0.1 m above
    // the table's top. The fingers reach 0.01 m past the tool point along the approach, so the
    // arm's nearest point to the table is 0.09 m above it.
    let (scene, urdf, chain) = common::open_space();
    let text = std::fs::read_to_string(common::path("scenes/default.toml")).unwrap();
    let table = Scene::from_toml_str(&text).unwrap().table;
    let mut scene = scene;
    scene.table = table;
    let world_up = scene.arm.mount.rotation.inverse() * Vector3::z();
    let top = scene.arm.mount.inverse();
    let top_base = top.rotation * table.top_centre_m + top.translation;
    let c1 = Scene::from_toml_str(&text)
        .unwrap()
        .target("C1/top")
        .unwrap();
    // C1/top's preshape points down; keep its orientation, put it 0.1 m above the table's top.
    let height = world_up.dot(&(c1.pose_arm.translation - top_base));
    let goal = Pose::new(
        c1.pose_arm.rotation,
        c1.pose_arm.translation + world_up * (0.1 - height),
    );
    let (q, pe, oe) = approach(&chain, &scene.arm.home_q, &goal, &ReachSettings::default());
    assert!(pe < 1e-3 && oe < 1e-2, "{pe} m, {oe} rad");
    let mut world = SimWorld::new(&scene, &urdf, &chain, SimConfig::default()).unwrap();
    world.set_joint_positions(&q).unwrap();
    let clearance = world.arm_clearance_m(None);
    assert!(
        (clearance - 0.09).abs() < 2e-3,
        "clearance {clearance} m, expected 0.09 m"
    );
}

#[test]
fn clearance_counts_only_the_other_objects() {
    // At C1's top preshape the jaws stand over C1 by the grasp's standoff: C1 is the nearest
    // body, so leaving it out makes the clearance larger; at its side preshape the fingers come
    // nearer the table than C1, so leaving C1 out changes nothing.
    let (scene, urdf, chain) = common::default_scene();
    let mut world = SimWorld::new(&scene, &urdf, &chain, SimConfig::default()).unwrap();
    let mut at = |label: &str| {
        let t = scene.target(label).unwrap();
        let (q, pe, _) = approach(
            &chain,
            &scene.arm.home_q,
            &t.pose_arm,
            &ReachSettings::default(),
        );
        assert!(pe < 1e-3, "{label}");
        world.set_joint_positions(&q).unwrap();
        (
            world.arm_clearance_m(None),
            world.arm_clearance_m(Some(t.object)),
            world.arm_intersections(),
        )
    };
    let (top_all, top_others, hits) = at("C1/top");
    println!("C1/top: {top_all} m with C1, {top_others} m without");
    assert!(hits.objects_touched.is_empty() && !hits.arm_table);
    assert!(top_all > 0.0 && top_all < 0.04, "{top_all}");
    assert!(top_others > top_all + 0.01, "{top_others} vs {top_all}");
    let (side_all, side_others, _) = at("C1/side0");
    println!("C1/side0: {side_all} m with C1, {side_others} m without");
    assert!(side_all > 0.0 && side_others >= side_all);
    // A hand in the table has none.
    let q = hand_in_the_table(&scene, &chain);
    world.set_joint_positions(&q).unwrap();
    let c1 = scene.target("C1/top").unwrap();
    assert_eq!(world.arm_clearance_m(Some(c1.object)), 0.0);
}

#[test]
fn an_idle_arm_holds_its_commanded_pose() {
    // Clutch open for 2 s at home. The pipeline holds the command it last gave, so the tool
    // stays where it was; commanding the measured joints instead (`q + dq` with `dq = 0`) lets
    // gravity pull the arm down a little more every tick.
    let (scene, urdf, chain) = common::default_scene();
    let sag = |held: bool| {
        let mut world = SimWorld::new(&scene, &urdf, &chain, SimConfig::default()).unwrap();
        let mut pipeline = TeleopPipeline::new(chain.clone(), TeleopConfig::default()).unwrap();
        let mut q = world.joint_positions();
        let start = chain.fk(&scene.arm.home_q).unwrap();
        for _ in 0..200 {
            let arm = ArmState::new(&chain, &q).unwrap();
            let inc = pipeline
                .increment(&Pose::identity(), false, arm.tool())
                .unwrap();
            let command = pipeline.command(&inc, &arm, None).unwrap().q_target.clone();
            let target = if held { command } else { q.clone() };
            world.advance(&target, 0.01).unwrap();
            q = world.joint_positions();
        }
        position_error_m(&start, &chain.fk(&q).unwrap())
    };
    let (held, followed) = (sag(true), sag(false));
    println!(
        "tool moved {:.2} mm held, {:.2} mm following",
        held * 1e3,
        followed * 1e3
    );
    assert!(held < 1e-3, "{held} m");
    assert!(
        followed > 5.0 * held && followed > 5e-3,
        "{followed} m against {held} m"
    );
}

#[test]
fn joint_margin_is_the_share_of_the_half_range_left() {
    use intent_teleop::sim::check::joint_margin;
    let (_, _, chain) = common::default_scene();
    let mid: Vec<f64> = chain
        .joints
        .iter()
        .map(|j| 0.5 * (j.limits.lower + j.limits.upper))
        .collect();
    let (m, _) = joint_margin(&chain, &mid);
    assert!((m - 1.0).abs() < 1e-12, "{m}");
    // Joint 6 (5..90 degrees) a quarter of its half range from its upper limit.
    let mut q = mid.clone();
    let l = &chain.joints[5].limits;
    q[5] = l.upper - 0.25 * 0.5 * (l.upper - l.lower);
    let (m, j) = joint_margin(&chain, &q);
    assert_eq!(j, 5);
    assert!((m - 0.25).abs() < 1e-12, "{m}");
    q[2] = chain.joints[2].limits.lower;
    assert_eq!(joint_margin(&chain, &q), (0.0, 2));
}
