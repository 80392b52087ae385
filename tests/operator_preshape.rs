//! The synthetic operator reaches as a person at the Omni does, on the kinematic arm from home:
//! it preshapes (the tool comes in to each grasp from behind it along the grasp's approach
//! direction), it keeps the tool point clear of the objects it does not reach for (no closer than
//! 20 mm to the upright cylinder that bounds one; over a tall box in its way where an operator
//! that ignores the objects goes through it), a grasp between close neighbours is approached with
//! the clearance they leave, and when the tool stops following its hand it notices, backs off and
//! changes the order of its corrections.

mod common;

use common::closed_loop::{setup, subject, Trial};
use intent_teleop::kinematics::Pose;
use intent_teleop::operator::{InputSource, OperatorView, Surroundings, SyntheticOperator};
use intent_teleop::teleop::{FrameMapping, OmniConfig};
use nalgebra::Vector3;

/// Every target of the default scene.
fn labels() -> Vec<String> {
    setup()
        .scene
        .targets()
        .into_iter()
        .map(|t| t.label)
        .collect()
}

/// Where the tool is, relative to `grasp`, when it first comes within `radius_m` of it: its
/// distance along the approach (negative: behind the grasp, on the approach side) and off it.
fn entry(tools: &[Pose], grasp: &Pose, radius_m: f64) -> Option<(f64, f64)> {
    let z = grasp.rotation * Vector3::z();
    tools.iter().find_map(|t| {
        let r = t.translation - grasp.translation;
        (r.norm() <= radius_m).then(|| {
            let along = r.dot(&z);
            (along, (r - z * along).norm())
        })
    })
}

#[test]
fn the_tool_comes_in_along_each_grasps_approach() {
    let s = setup();
    let p = subject("s1-skilled");
    let mut report = Vec::new();
    let mut behind = 0;
    let labels = labels();
    for (seed, label) in labels.iter().enumerate() {
        let run = Trial::new(&p, label, seed as u64).run();
        let grasp = s.scene.target(label).unwrap().pose_arm;
        let Some((along, lateral)) = entry(&run.tools, &grasp, 0.03) else {
            panic!("{label}: never within 30 mm");
        };
        report.push(format!(
            "{label}: along {:.1} mm, off {:.1} mm",
            along * 1e3,
            lateral * 1e3
        ));
        if along < 0.0 && lateral < 0.02 {
            behind += 1;
        }
    }
    let report = report.join("\n");
    println!("{report}");
    assert!(
        behind >= labels.len() - 2,
        "only {behind} of {} reaches came in along the approach:\n{report}",
        labels.len()
    );
}

/// The tool point's smallest distance to the bounding cylinder of an object other than the
/// target's over a reach, m (negative: inside it).
fn nearest_other(tools: &[Pose], sur: &Surroundings) -> f64 {
    let mut nearest = f64::INFINITY;
    for (i, o) in sur.objects.iter().enumerate() {
        if Some(i) == sur.target_object {
            continue;
        }
        for t in tools {
            let d = t.translation - o.centre_m;
            let h = sur.up.dot(&d);
            let lateral = (d - sur.up * h).norm() - o.radius_m;
            let vertical = h.abs() - o.half_height_m;
            let gap = if vertical <= 0.0 {
                lateral
            } else if lateral <= 0.0 {
                vertical
            } else {
                lateral.hypot(vertical)
            };
            nearest = nearest.min(gap);
        }
    }
    nearest
}

#[test]
fn the_tool_keeps_clear_of_the_other_objects() {
    // Over every reach of the default scene the tool point keeps 20 mm from the other objects.
    let s = setup();
    let careful = subject("s1-skilled");
    let mut worst = f64::INFINITY;
    let mut report = Vec::new();
    for (seed, label) in labels().iter().enumerate() {
        let target = s.scene.target(label).unwrap();
        let sur = Surroundings::of_scene(&s.scene, Some(target.object));
        let gap = nearest_other(&Trial::new(&careful, label, seed as u64).run().tools, &sur);
        report.push(format!("{label}: {:.1} mm", gap * 1e3));
        worst = worst.min(gap);
    }
    let report = report.join("\n");
    println!("{report}");
    assert!(worst >= 0.02, "{report}");

    // P1, between home and C1, made 0.35 m tall: the straight way to C1/top's standoff passes
    // through it. The operator goes over it, 40 mm clear or more; one that ignores the objects
    // passes within 20 mm of it or through it.
    let text = std::fs::read_to_string(common::path("scenes/default.toml")).unwrap();
    let tall = text.replacen("size = [0.06, 0.08, 0.10]", "size = [0.06, 0.08, 0.35]", 1);
    assert_ne!(tall, text);
    let scene = intent_teleop::scene::Scene::from_toml_str(&tall).unwrap();
    let target = scene.target("C1/top").unwrap();
    let sur = Surroundings::of_scene(&scene, Some(target.object));
    let mut careless = careful.clone();
    careless.planning.clearance_mm = 0.0;
    let gaps: Vec<(f64, f64, usize)> = (0..3)
        .map(|seed| {
            let mut t = Trial::new(&careful, "C1/top", seed);
            t.scene = Some(scene.clone());
            let run = t.run();
            let a = nearest_other(&run.tools, &sur);
            let mut t = Trial::new(&careless, "C1/top", seed);
            t.scene = Some(scene.clone());
            let b = nearest_other(&t.run().tools, &sur);
            (a, b, run.stats.detours)
        })
        .collect();
    println!("tall P1: (careful, careless, detours) {gaps:?}");
    for (careful_gap, careless_gap, detours) in gaps {
        assert!(detours > 0, "{detours}");
        assert!(careful_gap >= 0.04, "{careful_gap}");
        assert!(careless_gap < 0.02, "{careless_gap}");
    }
}

#[test]
fn a_grasp_between_close_neighbours_is_reached_under_assistance() {
    // C1/side-60's standoff line lies within the subject's 50 mm clearance of P2 all along it,
    // and C2/side-60's within P1's: the clearance gives way near such a grasp (SPEC section 9),
    // so the reach aims at the standoff rather than over the neighbour, and assistance towards
    // the grasp, which damps the rise a detour needs, does not hold it up.
    // A reach from home may still go over a neighbour first; what ended is aiming over it on
    // every plan (before, every one of them was a detour).
    let p = subject("s1-skilled");
    for label in ["C1/side-60", "C2/side-60"] {
        let (mut detours, mut plans) = (0, 0);
        for seed in 0..3 {
            let mut t = Trial::new(&p, label, seed);
            t.assisted = true;
            let run = t.run();
            let done = run.completion_s.unwrap_or(f64::INFINITY);
            let s = run.stats;
            println!(
                "{label} seed {seed}: {done:.2} s, {} detours in {} plans",
                s.detours, s.submovements
            );
            assert!(done < 15.0, "{label} seed {seed}: {done} s");
            detours += s.detours;
            plans += s.submovements;
        }
        // C2/side-60's grasp itself lies within P1's grown cylinder, so its reach still goes
        // over P1; C1/side-60's standoff is now clear at a smaller clearance.
        if label == "C1/side-60" {
            assert!(
                2 * detours < plans,
                "{label}: {detours} detours in {plans} plans"
            );
        }
    }
}

/// The operator's stats after 15 s of a tool that never moves, `offset_m` short of P1/top's
/// grasp along its approach (`None`: at home).
fn frozen(offset_m: Option<f64>) -> intent_teleop::operator::OperatorStats {
    let s = setup();
    let p = subject("s1-skilled");
    let omni = OmniConfig::default();
    let mut op =
        SyntheticOperator::new(&p, &FrameMapping::new(Default::default()), &omni, 3).unwrap();
    let target = s.scene.target("P1/top").unwrap();
    let tool = match offset_m {
        None => s.chain.fk(&s.home).unwrap(),
        Some(d) => {
            let z = target.pose_arm.rotation * Vector3::z();
            // Turned 20 degrees off the grasp, so that both channels are due to move.
            let turn = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), 0.35);
            Pose::new(
                turn * target.pose_arm.rotation,
                target.pose_arm.translation - z * d,
            )
        }
    };
    let sur = Surroundings::of_scene(&s.scene, Some(target.object));
    for k in 0..1500 {
        let view = OperatorView {
            t_s: k as f64 * 0.01,
            tool,
            target: Some(target.pose_arm),
            surroundings: Some(&sur),
            changes_of_mind: 0,
        };
        op.next_sample(&view).unwrap();
    }
    op.stats()
}

#[test]
fn a_frozen_arm_is_noticed_and_worked_around() {
    // The tool never moves: the arm is locked. The operator sees its submovements stall, and
    // after two in a row changes the order of its corrections (near the grasp, backing off
    // first), again and again.
    let mut fewest = usize::MAX;
    for offset in [None, Some(0.05)] {
        let stats = frozen(offset);
        println!("{offset:?}: {stats:?}");
        assert!(stats.stalls >= 4, "{stats:?}");
        assert!(stats.recoveries >= 2, "{stats:?}");
        fewest = fewest.min(stats.recoveries);
    }
    // With a tool that follows, two stalls in a row are the exception (a correction too small
    // for the arm to show, now and then), far rarer than with the locked arm.
    let p = subject("s1-skilled");
    let recoveries: Vec<usize> = (0..8)
        .map(|seed| Trial::new(&p, "P1/top", seed).run().stats.recoveries)
        .collect();
    println!("following arm, recoveries per seed: {recoveries:?}");
    assert!(
        recoveries.iter().sum::<usize>() <= 8,
        "{recoveries:?}: more than one recovery a trial with an arm that follows"
    );
    assert!(
        recoveries.iter().filter(|r| **r == 0).count() >= 4,
        "{recoveries:?}"
    );
    assert!(
        recoveries.iter().all(|r| 3 * r <= fewest),
        "{recoveries:?} against at least {fewest} with the arm locked"
    );
}
