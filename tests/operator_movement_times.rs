//! The synthetic operator's movement times behave as people's do (Fitts): on the kinematic arm
//! from home, a skilled and an unskilled subject take longer to reach goals farther away (the
//! same orientation change, 0.1, 0.2 and 0.35 m along one direction), and less long when the
//! tolerance is wider (20 mm and 10 degrees against 10 mm and 5 degrees, the same goal).

mod common;

use common::closed_loop::{goal_from_home, subject, Trial};
use intent_teleop::kinematics::Pose;
use nalgebra::{Rotation3, Vector3};

const SEEDS: std::ops::Range<u64> = 0..8;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    0.5 * (v[(n - 1) / 2] + v[n / 2])
}

/// A goal `distance_m` from the home tool, along a fixed direction towards the objects and
/// down, turned 30 degrees about a fixed axis.
fn goal(distance_m: f64) -> Pose {
    let turn = Rotation3::from_axis_angle(&Vector3::x_axis(), 30f64.to_radians());
    goal_from_home(distance_m, turn)
}

fn median_time(name: &str, goal_pose: Pose, tol_mm: f64, tol_deg: f64) -> f64 {
    let mut p = subject(name);
    p.task.position_tolerance_mm = tol_mm;
    p.task.orientation_tolerance_deg = tol_deg;
    median(
        SEEDS
            .map(|seed| {
                let mut t = Trial::new(&p, "P1/top", seed);
                t.goal = Some(goal_pose);
                t.done_mm = tol_mm;
                t.done_deg = tol_deg;
                t.run().completion_s.unwrap_or(120.0)
            })
            .collect(),
    )
}

#[test]
fn farther_goals_take_longer() {
    for name in ["s1-skilled", "s4-unskilled"] {
        let times: Vec<f64> = [0.1, 0.2, 0.35]
            .iter()
            .map(|d| median_time(name, goal(*d), 10.0, 5.0))
            .collect();
        println!("{name}: median times at 0.1, 0.2, 0.35 m: {times:?} s");
        assert!(
            times[0] < times[1] && times[1] < times[2],
            "{name}: {times:?}"
        );
        assert!(times[2] < 120.0, "{name}: {times:?}");
    }
}

#[test]
fn wider_tolerances_are_quicker() {
    for name in ["s1-skilled", "s4-unskilled"] {
        let g = goal(0.25);
        let tight = median_time(name, g, 10.0, 5.0);
        let wide = median_time(name, g, 20.0, 10.0);
        println!("{name}: median {tight:.2} s at 10 mm / 5 deg, {wide:.2} s at 20 mm / 10 deg");
        assert!(wide < tight, "{name}: {wide} against {tight}");
    }
}
