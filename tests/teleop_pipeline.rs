//! The per-tick pipeline: increments flow only while the clutch is held and re-clutching does not
//! jump the slave; without a target nothing is scaled; with one, `V_s'` is Eqs. 18-39 of `V_s`
//! about the directions to the target, in whichever control frame is configured; in closed loop
//! an operator's motion towards the goal gets there faster with assistance, and deviations shrink.

mod common;

use intent_teleop::kinematics::{position_error_m, ControlFrame, DhTable, Pose};
use intent_teleop::teleop::{
    desired_directions, scale_twist, TeleopConfig, TeleopError, TeleopPipeline,
};
use nalgebra::{Rotation3, Vector3};

const HOME: [f64; 7] = [std::f64::consts::FRAC_PI_2, 0.5, 0.0, 1.2, 0.0, 0.8, 0.0];

fn pipeline(frame: ControlFrame) -> TeleopPipeline {
    let config = TeleopConfig {
        frame,
        ..TeleopConfig::default()
    };
    TeleopPipeline::new(DhTable::wmra7().to_chain(), config).unwrap()
}

fn stylus(x_mm: f64, y_mm: f64, z_mm: f64) -> Pose {
    Pose::from_translation(Vector3::new(x_mm, y_mm, z_mm) * 1e-3)
}

#[test]
fn increments_only_while_clutched_and_reclutching_does_not_jump() {
    let mut p = pipeline(ControlFrame::Base);
    let mut q = HOME.to_vec();
    // First clutched sample only sets the reference.
    let t = p.tick(&stylus(0.0, 0.0, 0.0), true, &q, None).unwrap();
    assert_eq!(t.increment.v_m.norm(), 0.0);
    assert!(t.command.dq.iter().all(|d| *d == 0.0));
    // A 2 mm move along master -z is slave +x (Eq. 3).
    let t = p.tick(&stylus(0.0, 0.0, -2.0), true, &q, None).unwrap();
    assert!(
        (t.increment.v_s[0] - 0.002).abs() < 1e-15
            && t.increment.v_s[1].abs() < 1e-15
            && t.increment.v_s[2].abs() < 1e-15
    );
    q.clone_from(&t.command.q_target);
    // Clutch open: the stylus travels 50 mm, nothing moves.
    for z in [-10.0, -30.0, -52.0] {
        let t = p.tick(&stylus(0.0, 0.0, z), false, &q, None).unwrap();
        assert_eq!(t.increment.v_m.norm(), 0.0);
        assert!(t.command.dq.iter().all(|d| *d == 0.0));
    }
    // Clutch closed again far away: no jump.
    let t = p.tick(&stylus(20.0, 5.0, 30.0), true, &q, None).unwrap();
    assert_eq!(t.increment.v_m.norm(), 0.0);
    assert!(t.command.dq.iter().all(|d| *d == 0.0));
    // And motion resumes from there.
    let t = p.tick(&stylus(20.0, 6.0, 30.0), true, &q, None).unwrap();
    assert!((t.increment.v_s[2] - 0.001).abs() < 1e-15);
}

#[test]
fn no_target_no_scaling() {
    let mut p = pipeline(ControlFrame::Base);
    p.tick(&stylus(0.0, 0.0, 0.0), true, &HOME, None).unwrap();
    let t = p.tick(&stylus(1.0, -2.0, 0.5), true, &HOME, None).unwrap();
    assert!(!t.command.assisted && t.command.directions.is_none());
    assert_eq!(t.command.v_s_scaled, t.increment.v_s);
}

#[test]
fn target_scales_about_its_directions_in_either_frame() {
    let chain = DhTable::wmra7().to_chain();
    let tool = chain.fk(&HOME).unwrap();
    let goal = Pose::new(
        Rotation3::from_euler_angles(0.2, -0.1, 0.3) * tool.rotation,
        tool.translation + Vector3::new(0.1, -0.05, -0.08),
    );
    for frame in [ControlFrame::Base, ControlFrame::Tool] {
        let mut p = pipeline(frame);
        let gains = p.config().gains;
        p.tick(&Pose::identity(), true, &HOME, Some(&goal)).unwrap();
        let moved = Pose::new(
            Rotation3::from_euler_angles(0.01, 0.004, -0.006),
            Vector3::new(0.001, -0.002, 0.0015),
        );
        let t = p.tick(&moved, true, &HOME, Some(&goal)).unwrap();
        assert!(t.command.assisted);
        let mut dirs = desired_directions(&tool, &goal);
        if frame == ControlFrame::Tool {
            dirs = dirs.rotated(&tool.rotation.inverse());
        }
        let want = scale_twist(&t.increment.v_s, &dirs, &gains);
        assert!((t.command.v_s_scaled - want).norm() < 1e-15, "{frame:?}");
        assert!(
            (t.command.v_s_scaled - t.increment.v_s).norm() > 1e-4,
            "{frame:?}: nothing was scaled"
        );
    }
}

/// An operator who moves the stylus 1 mm a tick towards where they see the goal, with a fixed
/// sideways error of 0.5 mm a tick; returns ticks until within 5 mm, and the largest distance from
/// the straight line.
fn reach(assist: bool) -> (usize, f64) {
    let chain = DhTable::wmra7().to_chain();
    let mut p = TeleopPipeline::new(chain.clone(), TeleopConfig::default()).unwrap();
    let mut q = HOME.to_vec();
    let start = chain.fk(&q).unwrap();
    let goal = Pose::new(
        start.rotation,
        start.translation + Vector3::new(0.0, -0.15, -0.1),
    );
    let line = (goal.translation - start.translation).normalize();
    let mut stylus_p = Vector3::zeros();
    let mut off = 0.0_f64;
    for tick in 0..2000 {
        let tool = chain.fk(&q).unwrap();
        if position_error_m(&tool, &goal) < 0.005 {
            return (tick, off);
        }
        // Slave direction to goal, seen through the inverse of Eq. 3 (master = R_ms^T slave).
        let to_goal = (goal.translation - tool.translation).normalize();
        let side = to_goal.cross(&Vector3::z()).normalize();
        let slave_step = to_goal * 0.001 + side * 0.0005;
        let r_ms = *p.mapping_matrix();
        stylus_p += r_ms.transpose() * slave_step;
        let t = p
            .tick(
                &Pose::from_translation(stylus_p),
                true,
                &q,
                assist.then_some(&goal),
            )
            .unwrap();
        q.clone_from(&t.command.q_target);
        let d = chain.fk(&q).unwrap().translation - start.translation;
        off = off.max((d - line * d.dot(&line)).norm());
    }
    (usize::MAX, off)
}

#[test]
fn assistance_gets_there_faster_and_straighter() {
    let (t_plain, off_plain) = reach(false);
    let (t_assist, off_assist) = reach(true);
    assert!(t_plain < 2000 && t_assist < 2000);
    // s_u = 2 along the way: about half the ticks.
    let ratio = t_plain as f64 / t_assist as f64;
    assert!(
        (1.6..2.4).contains(&ratio),
        "plain {t_plain} ticks, assisted {t_assist}"
    );
    assert!(
        off_assist < off_plain,
        "assisted path {off_assist} m off the line, plain {off_plain} m"
    );
}

#[test]
fn bad_settings_and_inputs_are_errors() {
    let chain = DhTable::wmra7().to_chain();
    let mut cfg = TeleopConfig::default();
    cfg.gains.s_u = 0.5;
    assert!(matches!(
        TeleopPipeline::new(chain.clone(), cfg),
        Err(TeleopError::InvalidGains { .. })
    ));
    let mut cfg = TeleopConfig::default();
    cfg.ik.dt_s = 0.02;
    assert!(matches!(
        TeleopPipeline::new(chain.clone(), cfg),
        Err(TeleopError::InvalidConfig {
            field: "ik.dt_s",
            ..
        })
    ));
    let mut p = TeleopPipeline::new(chain, TeleopConfig::default()).unwrap();
    assert!(p.tick(&Pose::identity(), true, &HOME[..6], None).is_err());
    let nan = Pose::from_translation(Vector3::new(f64::NAN, 0.0, 0.0));
    assert!(matches!(
        p.tick(&nan, true, &HOME, None),
        Err(TeleopError::NonFinite { .. })
    ));
}
