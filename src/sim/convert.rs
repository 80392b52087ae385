//! The one place where the program's nalgebra `f64` meets Rapier's glam `f32`.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rapier3d::glamx::{Quat, Vec3};
use rapier3d::math::Pose as GPose;

use crate::kinematics::Pose;

/// A vector to Rapier.
pub fn vec_to_glam(v: &Vector3<f64>) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

/// A vector from Rapier.
pub fn vec_from_glam(v: Vec3) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

/// A pose to Rapier.
pub fn pose_to_glam(p: &Pose) -> GPose {
    let q = p.quaternion();
    let rot = Quat::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize();
    GPose::from_parts(vec_to_glam(&p.translation), rot)
}

/// A pose from Rapier.
pub fn pose_from_glam(p: &GPose) -> Pose {
    let r = p.rotation;
    let q = UnitQuaternion::from_quaternion(Quaternion::new(
        r.w as f64, r.x as f64, r.y as f64, r.z as f64,
    ));
    Pose::from_quaternion(&q, vec_from_glam(p.translation))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{orientation_error_rad, position_error_m};

    #[test]
    fn round_trip_within_f32() {
        let p = Pose::from_xyz_rpy([0.3, -1.2, 0.8], [0.4, -1.1, 2.9]);
        let back = pose_from_glam(&pose_to_glam(&p));
        assert!(position_error_m(&p, &back) < 1e-6);
        assert!(orientation_error_rad(&p, &back) < 1e-6);
    }
}
