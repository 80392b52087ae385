//! The synthetic operator clutches when the master's workspace runs out: in the first 15 s of a
//! reach far longer than the workspace (0.86 m at scale 1) it releases button 2,
//! re-centres and clutches again several times, with shorter strokes in a smaller workspace;
//! the stylus stays inside the workspace throughout without touching its limits, and the arm
//! does not move while the clutch is open.

mod common;

use common::closed_loop::{goal_from_home, subject, Trial};
use intent_teleop::kinematics::{position_error_m, Pose};
use intent_teleop::teleop::{OmniConfig, Workspace};
use nalgebra::{Rotation3, Vector3};

/// A goal 0.86 m from the home tool, towards the objects and beyond, turned 30 degrees.
fn far_goal() -> Pose {
    let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), 30f64.to_radians());
    goal_from_home(0.86, turn)
}

fn check(omni: OmniConfig, seed: u64) -> (usize, f64, f64) {
    let p = subject("s1-skilled");
    let mut t = Trial::new(&p, "C1/top", seed);
    t.goal = Some(far_goal());
    t.omni = omni;
    t.max_s = 15.0;
    let run = t.run();
    let mut releases = 0;
    let mut min_margin = f64::INFINITY;
    let mut clutched_path = 0.0;
    for (k, w) in run.samples.windows(2).enumerate() {
        min_margin = min_margin.min(omni.workspace.margin_m(&w[1].pose.translation));
        if w[0].buttons.clutch() && w[1].buttons.clutch() {
            clutched_path += (w[1].pose.translation - w[0].pose.translation).norm();
        }
        if w[0].buttons.clutch() && !w[1].buttons.clutch() {
            releases += 1;
        }
        // Clutch open: the arm holds still (`tools[i]` is the tool before sample `i`).
        if !w[1].buttons.clutch() && k + 2 < run.tools.len() {
            assert!(position_error_m(&run.tools[k + 1], &run.tools[k + 2]) < 1e-12);
        }
    }
    assert_eq!(releases, run.stats.clutches, "{:?}", run.stats);
    assert_eq!(
        run.stats.edge_hits, 0,
        "the stylus hit the workspace limits"
    );
    assert!(
        min_margin > 0.0,
        "the stylus left the workspace: margin {min_margin}"
    );
    (releases, min_margin, clutched_path / (releases + 1) as f64)
}

#[test]
fn clutches_on_a_long_reach_and_stays_inside() {
    let mut strokes = Vec::new();
    for seed in 0..3 {
        let (n, margin, stroke) = check(OmniConfig::default(), seed);
        println!(
            "default workspace, seed {seed}: {n} clutches, stroke {:.1} mm, smallest margin {:.1} mm",
            stroke * 1e3,
            margin * 1e3
        );
        strokes.push(stroke);
        assert!(n >= 5, "{n} clutches in 15 s of a 0.86 m reach");
    }
    let small = OmniConfig {
        workspace: Workspace {
            centre_m: [0.0, 0.0, 0.0],
            size_mm: [80.0, 60.0, 40.0],
        },
        ..OmniConfig::default()
    };
    for seed in 0..3 {
        let (n, margin, stroke) = check(small, seed);
        println!(
            "80x60x40 mm workspace, seed {seed}: {n} clutches, stroke {:.1} mm, smallest margin {:.1} mm",
            stroke * 1e3,
            margin * 1e3
        );
        assert!(n >= 5, "{n} clutches");
        assert!(
            stroke < 0.8 * strokes[seed as usize],
            "a smaller workspace gives shorter strokes"
        );
    }
}
