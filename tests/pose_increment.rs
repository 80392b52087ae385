//! The pose increment of Eqs. 8-14: zero for equal poses, the translation exactly `p_f - p_i`,
//! and for a small rotation by `theta` about a known axis the axis times the angle to second
//! order (Eq. 14 gives `sin(theta) k` exactly).

mod common;

use intent_teleop::kinematics::{pose_increment, Pose};
use nalgebra::{Rotation3, Unit, Vector3};
use rand::RngExt;

fn random_pose(rng: &mut impl rand::Rng) -> Pose {
    Pose::from_xyz_rpy(
        [
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ],
        [
            rng.random_range(-3.0..3.0),
            rng.random_range(-1.5..1.5),
            rng.random_range(-3.0..3.0),
        ],
    )
}

#[test]
fn equal_poses_give_zero() {
    let mut rng = common::rng(11);
    for _ in 0..100 {
        let p = random_pose(&mut rng);
        assert!(pose_increment(&p, &p).abs().max() < 1e-15);
    }
}

#[test]
fn translation_is_exact_and_independent_of_rotation() {
    let mut rng = common::rng(12);
    for _ in 0..100 {
        let a = random_pose(&mut rng);
        let b = random_pose(&mut rng);
        let v = pose_increment(&a, &b);
        let d = b.translation - a.translation;
        assert_eq!([v[0], v[1], v[2]], [d.x, d.y, d.z]);
    }
}

#[test]
fn small_rotation_is_axis_times_angle_to_second_order() {
    let mut rng = common::rng(13);
    for _ in 0..100 {
        let a = random_pose(&mut rng);
        let axis = Unit::new_normalize(Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ));
        for theta in [1e-2, 1e-3, 1e-4] {
            // Rotate by theta about `axis` given in the base frame.
            let b = Pose::new(
                Rotation3::from_axis_angle(&axis, theta) * a.rotation,
                a.translation,
            );
            let w = pose_increment(&a, &b).fixed_rows::<3>(3).into_owned();
            let err = (w - axis.into_inner() * theta).norm();
            // sin(theta) - theta = -theta^3/6: the error is third order.
            assert!(
                err <= theta.powi(3) / 6.0 * 1.001 + 1e-15,
                "theta {theta}: err {err:e}"
            );
            assert!((w - axis.into_inner() * theta.sin()).norm() < 1e-14);
        }
    }
}

#[test]
fn a_known_quarter_turn() {
    // 90 degrees about z: n = (0,1,0), o = (-1,0,0), a = (0,0,1).
    let a = Pose::identity();
    let b = Pose::from_rotation(Rotation3::from_axis_angle(
        &Vector3::z_axis(),
        std::f64::consts::FRAC_PI_2,
    ));
    let w = pose_increment(&a, &b);
    assert!((w[5] - 1.0).abs() < 1e-15 && w[3].abs() < 1e-15 && w[4].abs() < 1e-15);
}
