//! Scaled teleoperation (Eqs. 18-39) has the excerpt's properties: moving towards the goal it
//! equals the closed form `s_d v + (s_u - s_d)(v . v_k) v_k`; it does not depend on how
//! `v_l, v_m` complete the triad; `s_u = s_d = 1` is the identity; moving away every component is
//! scaled by `s_d`; degenerate inputs (zero increment, tool at the goal, a goal orientation half
//! a turn away) give the documented finite answers; gains outside Eqs. 21-22 are rejected.

mod common;

use intent_teleop::kinematics::{pose_increment, Pose};
use intent_teleop::teleop::{
    desired_directions, orthonormal_completion, scale_twist, scale_vector,
    scale_vector_closed_form, scale_vector_in_triad, ScalingGains, TeleopError,
};
use nalgebra::{Rotation3, Unit, Vector3};
use rand::RngExt;

fn unit(rng: &mut impl rand::Rng) -> Unit<Vector3<f64>> {
    Unit::new_normalize(Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    ))
}

fn gains(rng: &mut impl rand::Rng) -> ScalingGains {
    ScalingGains::new(rng.random_range(1.0..5.0), rng.random_range(0.0..1.0)).unwrap()
}

#[test]
fn equals_the_closed_form() {
    let mut rng = common::rng(41);
    for _ in 0..1000 {
        let k = unit(&mut rng);
        let v = unit(&mut rng).into_inner() * rng.random_range(0.0..0.01);
        let g = gains(&mut rng);
        let got = scale_vector(&v, Some(&k), &g);
        let want = scale_vector_closed_form(&v, &k, &g);
        assert!((got - want).norm() < 1e-15, "{got:?} vs {want:?}");
        if v.dot(&k) >= 0.0 {
            let aligned = v * g.s_d + k.into_inner() * ((g.s_u - g.s_d) * v.dot(&k));
            assert!((got - aligned).norm() < 1e-15);
        }
    }
}

#[test]
fn does_not_depend_on_the_choice_of_v_l_v_m() {
    let mut rng = common::rng(42);
    for _ in 0..500 {
        let k = unit(&mut rng);
        let v = unit(&mut rng).into_inner() * 0.003;
        let g = gains(&mut rng);
        let (l, m) = orthonormal_completion(&k);
        // The completion is orthonormal and right-handed.
        assert!(k.dot(&l).abs() < 1e-15 && k.dot(&m).abs() < 1e-15 && l.dot(&m).abs() < 1e-15);
        assert!((k.cross(&l) - m.into_inner()).norm() < 1e-15);
        let base = scale_vector_in_triad(&v, &k, &l, &m, &g);
        for _ in 0..5 {
            // Any other completion: the first turned about v_k.
            let r = Rotation3::from_axis_angle(&k, rng.random_range(0.0..6.3));
            let (l2, m2) = (r * l.into_inner(), r * m.into_inner());
            let other = scale_vector_in_triad(&v, &k, &l2, &m2, &g);
            assert!((base - other).norm() < 1e-15);
        }
    }
}

#[test]
fn unit_gains_are_the_identity() {
    let mut rng = common::rng(43);
    let g = ScalingGains::identity();
    for _ in 0..200 {
        let k = unit(&mut rng);
        let v = unit(&mut rng).into_inner() * 0.01;
        assert!((scale_vector(&v, Some(&k), &g) - v).norm() < 1e-16);
    }
}

#[test]
fn moving_away_scales_every_component_by_s_d() {
    let mut rng = common::rng(44);
    for _ in 0..500 {
        let k = unit(&mut rng);
        let mut v = unit(&mut rng).into_inner() * 0.004;
        if v.dot(&k) > 0.0 {
            v = -v;
        }
        let g = gains(&mut rng);
        let got = scale_vector(&v, Some(&k), &g);
        for i in 0..3 {
            assert!((got[i] - g.s_d * v[i]).abs() < 1e-16);
        }
    }
}

#[test]
fn towards_the_goal_is_amplified_across_is_damped() {
    let k = Unit::new_normalize(Vector3::new(1.0, 0.0, 0.0));
    let g = ScalingGains::new(2.0, 0.5).unwrap();
    let got = scale_vector(&Vector3::new(1.0, 1.0, -1.0), Some(&k), &g);
    assert!((got - Vector3::new(2.0, 0.5, -0.5)).norm() < 1e-15);
}

#[test]
fn degenerate_inputs_are_finite_and_documented() {
    let g = ScalingGains::default();
    let k = Unit::new_normalize(Vector3::new(0.2, -0.4, 0.9));
    // Zero increment: zero.
    assert_eq!(
        scale_vector(&Vector3::zeros(), Some(&k), &g),
        Vector3::zeros()
    );
    // Tool at the goal: no direction; everything by s_d.
    let tool = Pose::from_xyz_rpy([0.3, 0.2, 0.5], [0.1, 0.2, 0.3]);
    let dirs = desired_directions(&tool, &tool);
    assert!(dirs.translation.is_none() && dirs.rotation.is_none());
    let v = intent_teleop::kinematics::Twist::new(1e-3, -2e-3, 5e-4, 1e-2, 0.0, -1e-2);
    let scaled = scale_twist(&v, &dirs, &g);
    assert!((scaled - v * g.s_d).norm() < 1e-18);
    // Half a turn away: Eqs. 11-13 give a zero vector; the direction is the rotation's axis.
    for axis in [
        Vector3::x_axis(),
        Vector3::y_axis(),
        Unit::new_normalize(Vector3::new(1.0, 2.0, -2.0)),
    ] {
        let goal = Pose::new(
            Rotation3::from_axis_angle(&axis, std::f64::consts::PI) * tool.rotation,
            tool.translation,
        );
        assert!(pose_increment(&tool, &goal).fixed_rows::<3>(3).norm() < 1e-12);
        let dirs = desired_directions(&tool, &goal);
        let w = dirs.rotation.expect("a direction at 180 degrees");
        assert!(
            (w.dot(&axis).abs() - 1.0).abs() < 1e-9,
            "{w:?} is not along {axis:?}"
        );
        assert!((dirs.angle_rad - std::f64::consts::PI).abs() < 1e-9);
        let s = scale_twist(&v, &dirs, &g);
        assert!(s.iter().all(|x| x.is_finite()));
    }
}

#[test]
fn rotation_direction_is_the_axis_towards_the_goal() {
    let mut rng = common::rng(45);
    for _ in 0..200 {
        let tool = Pose::from_xyz_rpy(
            [0.0; 3],
            [
                rng.random_range(-3.0..3.0),
                rng.random_range(-1.5..1.5),
                rng.random_range(-3.0..3.0),
            ],
        );
        let axis = unit(&mut rng);
        let angle = rng.random_range(0.01..3.0);
        let goal = Pose::new(
            Rotation3::from_axis_angle(&axis, angle) * tool.rotation,
            Vector3::new(0.1, 0.0, 0.0),
        );
        let d = desired_directions(&tool, &goal);
        assert!((d.rotation.unwrap().into_inner() - axis.into_inner()).norm() < 1e-9);
        assert!((d.translation.unwrap().into_inner() - Vector3::x()).norm() < 1e-15);
        assert!((d.angle_rad - angle).abs() < 1e-9);
        assert!((d.distance_m - 0.1).abs() < 1e-15);
    }
}

#[test]
fn gains_outside_eqs_21_22_are_rejected() {
    for (s_u, s_d) in [
        (0.9, 0.5),
        (2.0, -0.1),
        (2.0, 1.1),
        (f64::NAN, 0.5),
        (f64::INFINITY, 0.5),
    ] {
        match ScalingGains::new(s_u, s_d) {
            Err(TeleopError::InvalidGains { .. }) => {}
            other => panic!("({s_u}, {s_d}) gave {other:?}"),
        }
    }
    assert!(ScalingGains::new(1.0, 0.0).is_ok());
    assert!(ScalingGains::new(1.0, 1.0).is_ok());
    let msg = ScalingGains::new(0.5, 0.5).unwrap_err().to_string();
    assert!(msg.contains("s_u >= 1"), "{msg}");
}
