//! The velocity IK, run in closed loop with FK, tracks a straight-line tool motion and a
//! rotation-only tool motion to convergence, in the base frame and in the tool frame; a command
//! in the tool frame moves the arm exactly as the same command rotated into the base frame.

mod common;

use intent_teleop::kinematics::{
    orientation_error_rad, pose_increment, position_error_m, Chain, ControlFrame, DhTable,
    IkConfig, Pose, Twist, VelocityIk,
};
use nalgebra::{Rotation3, Unit, Vector3};

const START: [f64; 7] = [std::f64::consts::FRAC_PI_2, 0.5, 0.0, 1.2, 0.0, 0.8, 0.0];

/// Closed loop: each tick command at most 4 mm / 0.02 rad towards `goal`; returns the final
/// pose and the largest distance of the tool from the start-goal segment.
fn track(chain: &Chain, goal: &Pose, frame: ControlFrame, ticks: usize) -> (Pose, f64) {
    let mut ik = VelocityIk::new(chain, IkConfig::default()).unwrap();
    let mut q = START.to_vec();
    let start = chain.fk(&q).unwrap();
    let mut dq = vec![0.0; 7];
    let mut off_line = 0.0_f64;
    let seg = goal.translation - start.translation;
    for _ in 0..ticks {
        let tool = chain.fk(&q).unwrap();
        let mut v = pose_increment(&tool, goal);
        let (t, r) = (v.fixed_rows::<3>(0).norm(), v.fixed_rows::<3>(3).norm());
        let s = (0.004 / t.max(1e-12)).min(0.02 / r.max(1e-12)).min(1.0);
        v *= s;
        if frame == ControlFrame::Tool {
            let rt = tool.rotation.inverse();
            let lin = rt * v.fixed_rows::<3>(0).into_owned();
            let ang = rt * v.fixed_rows::<3>(3).into_owned();
            v = Twist::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
        }
        ik.solve(chain, &q, &v, frame, &mut dq).unwrap();
        for (qi, d) in q.iter_mut().zip(&dq) {
            *qi += d;
        }
        let p = chain.fk(&q).unwrap().translation - start.translation;
        let along = if seg.norm() > 0.0 {
            p.dot(&seg) / seg.norm_squared()
        } else {
            0.0
        };
        off_line = off_line.max((p - seg * along.clamp(0.0, 1.0)).norm());
    }
    (chain.fk(&q).unwrap(), off_line)
}

#[test]
fn straight_line_converges_and_stays_on_the_line() {
    let chain = DhTable::wmra7().to_chain();
    let start = chain.fk(&START).unwrap();
    for frame in [ControlFrame::Base, ControlFrame::Tool] {
        for dir in [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            Vector3::new(1.0, -1.0, 0.5).normalize(),
        ] {
            let goal = Pose::new(start.rotation, start.translation + 0.15 * dir);
            let (end, off_line) = track(&chain, &goal, frame, 600);
            assert!(
                position_error_m(&end, &goal) < 1e-6,
                "{frame:?} {dir:?}: {}",
                position_error_m(&end, &goal)
            );
            assert!(orientation_error_rad(&end, &goal) < 1e-6);
            assert!(
                off_line < 2e-3,
                "{frame:?} {dir:?}: left the line by {off_line}"
            );
        }
    }
}

#[test]
fn rotation_only_converges_without_moving_the_tool_point() {
    let chain = DhTable::wmra7().to_chain();
    let start = chain.fk(&START).unwrap();
    for frame in [ControlFrame::Base, ControlFrame::Tool] {
        for axis in [
            Vector3::new(-1.0, 0.2, 0.5),
            Vector3::y(),
            Vector3::z(),
            Vector3::new(0.3, 1.0, -0.4),
        ] {
            let rot = Rotation3::from_axis_angle(&Unit::new_normalize(axis), 0.5);
            let goal = Pose::new(rot * start.rotation, start.translation);
            let (end, drift) = track(&chain, &goal, frame, 600);
            assert!(
                orientation_error_rad(&end, &goal) < 1e-6,
                "{frame:?} {axis:?}: {}",
                orientation_error_rad(&end, &goal)
            );
            assert!(position_error_m(&end, &goal) < 1e-6);
            assert!(drift < 2e-3, "the tool point wandered {drift} m");
        }
    }
}

#[test]
fn tool_frame_command_equals_rotated_base_command() {
    let chain = DhTable::wmra7().to_chain();
    let tool = chain.fk(&START).unwrap();
    let v_tool = Twist::new(0.002, -0.001, 0.003, 0.004, 0.0, -0.006);
    let rl = tool.rotation * v_tool.fixed_rows::<3>(0).into_owned();
    let ra = tool.rotation * v_tool.fixed_rows::<3>(3).into_owned();
    let v_base = Twist::new(rl.x, rl.y, rl.z, ra.x, ra.y, ra.z);
    let mut a = [0.0; 7];
    let mut b = [0.0; 7];
    VelocityIk::new(&chain, IkConfig::default())
        .unwrap()
        .solve(&chain, &START, &v_tool, ControlFrame::Tool, &mut a)
        .unwrap();
    VelocityIk::new(&chain, IkConfig::default())
        .unwrap()
        .solve(&chain, &START, &v_base, ControlFrame::Base, &mut b)
        .unwrap();
    for i in 0..7 {
        assert!(
            (a[i] - b[i]).abs() < 1e-14,
            "joint {i}: {} vs {}",
            a[i],
            b[i]
        );
    }
}
