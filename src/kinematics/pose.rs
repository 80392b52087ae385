//! Rigid poses and the pose increment of the excerpt's Eqs. 8-14.

use nalgebra::{
    Isometry3, Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6,
};

/// A rigid pose: rotation (columns `n`, `o`, `a` in the excerpt's notation) and position, in metres.
///
/// Kept as a rotation matrix because the excerpt's increment (Eqs. 11-13) and the chain's
/// composition both work on the matrix directly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Orientation of the frame: its columns are the frame's x (`n`), y (`o`) and z (`a`) axes.
    pub rotation: Rotation3<f64>,
    /// Origin of the frame, metres.
    pub translation: Vector3<f64>,
}

impl Default for Pose {
    fn default() -> Self {
        Self::identity()
    }
}

impl Pose {
    /// The identity pose.
    pub fn identity() -> Self {
        Self {
            rotation: Rotation3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// A pose from its rotation and translation (metres).
    pub fn new(rotation: Rotation3<f64>, translation: Vector3<f64>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// A pure translation (metres).
    pub fn from_translation(translation: Vector3<f64>) -> Self {
        Self::new(Rotation3::identity(), translation)
    }

    /// A pure rotation.
    pub fn from_rotation(rotation: Rotation3<f64>) -> Self {
        Self::new(rotation, Vector3::zeros())
    }

    /// URDF `<origin xyz rpy>`: `R = Rz(yaw) Ry(pitch) Rx(roll)`, then the translation.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Self::new(
            Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
            Vector3::from(xyz),
        )
    }

    /// Composition `self * other` (apply `other` in the frame of `self`).
    #[inline]
    pub fn compose(&self, other: &Pose) -> Pose {
        Pose {
            rotation: self.rotation * other.rotation,
            translation: self.translation + self.rotation * other.translation,
        }
    }

    /// The inverse pose.
    pub fn inverse(&self) -> Pose {
        let r_inv = self.rotation.inverse();
        Pose {
            rotation: r_inv,
            translation: -(r_inv * self.translation),
        }
    }

    /// The 4x4 homogeneous matrix.
    pub fn to_matrix(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(self.rotation.matrix());
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        m
    }

    /// The 4x4 homogeneous matrix as rows, for JSON.
    pub fn to_rows(&self) -> [[f64; 4]; 4] {
        let m = self.to_matrix();
        let mut rows = [[0.0; 4]; 4];
        for (i, row) in rows.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = m[(i, j)];
            }
        }
        rows
    }

    /// From a homogeneous matrix whose upper-left block is a rotation (re-orthonormalised).
    pub fn from_matrix(m: &Matrix4<f64>) -> Pose {
        let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
        Pose {
            rotation: Rotation3::from_matrix(&r),
            translation: m.fixed_view::<3, 1>(0, 3).into_owned(),
        }
    }

    /// From a unit quaternion and a translation (metres).
    pub fn from_quaternion(q: &UnitQuaternion<f64>, translation: Vector3<f64>) -> Pose {
        Pose::new(q.to_rotation_matrix(), translation)
    }

    /// The orientation as a unit quaternion.
    pub fn quaternion(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_rotation_matrix(&self.rotation)
    }

    /// As an nalgebra isometry.
    pub fn to_isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.translation), self.quaternion())
    }

    /// From an nalgebra isometry.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Pose {
        Pose::from_quaternion(&iso.rotation, iso.translation.vector)
    }

    /// Whether every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.rotation.matrix().iter().all(|v| v.is_finite())
            && self.translation.iter().all(|v| v.is_finite())
    }
}

/// A pose increment `V = [v; w]` (Eq. 15): translation in metres, rotation vector in radians.
pub type Twist = Vector6<f64>;

/// Eqs. 8-10: the translation increment `v = p_f - p_i`, metres.
#[inline]
pub fn translation_increment(initial: &Pose, final_: &Pose) -> Vector3<f64> {
    final_.translation - initial.translation
}

/// Eq. 14 (Eqs. 11-13 written out): the rotation increment
/// `w = 0.5 (n_i x n_f + o_i x o_f + a_i x a_f)`, radians to first order.
///
/// For a rotation of angle `theta` about the unit axis `k` (in the base frame) this is
/// `sin(theta) k`: exact in direction, and equal to `theta k` to second order in `theta`.
#[inline]
pub fn rotation_increment(initial: &Pose, final_: &Pose) -> Vector3<f64> {
    let ri = initial.rotation.matrix();
    let rf = final_.rotation.matrix();
    let mut w = Vector3::zeros();
    for c in 0..3 {
        w += ri.column(c).cross(&rf.column(c));
    }
    0.5 * w
}

/// Eq. 15: the increment `V = [v; w]` from the pose `initial` to the pose `final_` (Eqs. 8-14).
#[inline]
pub fn pose_increment(initial: &Pose, final_: &Pose) -> Twist {
    let v = translation_increment(initial, final_);
    let w = rotation_increment(initial, final_);
    Twist::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// Position error between two poses, metres.
pub fn position_error_m(a: &Pose, b: &Pose) -> f64 {
    (a.translation - b.translation).norm()
}

/// Orientation error between two poses: the angle of `R_a^T R_b`, radians in `[0, pi]`.
pub fn orientation_error_rad(a: &Pose, b: &Pose) -> f64 {
    let rel = a.rotation.inverse() * b.rotation;
    // trace = 1 + 2 cos(theta); clamp guards rounding just outside [-1, 1].
    let c = ((rel.matrix().trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    // acos loses precision near 0; use atan2 with the skew part for small angles.
    let m = rel.matrix();
    let s = 0.5
        * Vector3::new(
            m[(2, 1)] - m[(1, 2)],
            m[(0, 2)] - m[(2, 0)],
            m[(1, 0)] - m[(0, 1)],
        )
        .norm();
    s.atan2(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compose_inverse_is_identity() {
        let p = Pose::from_xyz_rpy([0.1, -0.2, 0.3], [0.4, -0.5, 0.6]);
        let e = p.compose(&p.inverse());
        assert!(position_error_m(&e, &Pose::identity()) < 1e-15);
        assert!(orientation_error_rad(&e, &Pose::identity()) < 1e-15);
    }

    #[test]
    fn orientation_error_of_known_rotation() {
        let a = Pose::from_xyz_rpy([0.0; 3], [0.1, 0.2, 0.3]);
        let extra = Rotation3::from_axis_angle(&Vector3::y_axis(), 0.7);
        let b = Pose::new(a.rotation * extra, Vector3::zeros());
        assert!((orientation_error_rad(&a, &b) - 0.7).abs() < 1e-14);
        let tiny = Pose::new(
            a.rotation * Rotation3::from_axis_angle(&Vector3::x_axis(), 1e-9),
            Vector3::zeros(),
        );
        assert!((orientation_error_rad(&a, &tiny) - 1e-9).abs() < 1e-15);
    }
}
