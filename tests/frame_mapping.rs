//! The master-to-slave mapping `V_s = M V_m` (Eqs. 3, 4, 16, 17) reproduces the lab code's
//! base-frame mapping `(-dz, -dx, dy, -wz, -wx, wy)`, uses Eq. 4's matrix in tool-frame mode,
//! maps with proper rotations, and applies the motion scales.

use intent_teleop::kinematics::{ControlFrame, Twist};
use intent_teleop::teleop::{FrameMapping, R_MS_BASE, R_MS_TOOL};
use nalgebra::Matrix3;

#[test]
fn base_frame_is_the_lab_codes_mapping() {
    let m = FrameMapping::new(ControlFrame::Base);
    let (dx, dy, dz, wx, wy, wz) = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
    let v = m.map(&Twist::new(dx, dy, dz, wx, wy, wz));
    assert_eq!(v, Twist::new(-dz, -dx, dy, -wz, -wx, wy));
}

#[test]
fn tool_frame_uses_eq_4() {
    let m = FrameMapping::new(ControlFrame::Tool);
    let v = m.map(&Twist::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0));
    assert_eq!(v, Twist::new(1.0, -2.0, -3.0, 4.0, -5.0, -6.0));
}

#[test]
fn mappings_are_proper_rotations() {
    for r in [R_MS_BASE, R_MS_TOOL] {
        let m = Matrix3::from_fn(|i, j| r[i][j]);
        assert!((m * m.transpose() - Matrix3::identity()).abs().max() < 1e-15);
        assert!((m.determinant() - 1.0).abs() < 1e-15);
    }
}

#[test]
fn motion_scale_scales_translation_and_rotation_separately() {
    let m = FrameMapping::new(ControlFrame::Base).with_scale(0.5, 2.0);
    let v = m.map(&Twist::new(0.0, 0.0, 1.0, 0.0, 0.0, 1.0));
    assert_eq!(v, Twist::new(-0.5, 0.0, 0.0, -2.0, 0.0, 0.0));
}
