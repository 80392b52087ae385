//! The desired directions from a tool pose towards a target pose: the unit translation
//! direction and the unit rotation vector of Eqs. 11-13. Scaled teleoperation (Eqs. 18-39) scales
//! about them, and the intention recogniser's reference vectors are the same directions.
//!
//! Degenerate inputs: at the goal position (or orientation) there is no direction (`None`); a
//! goal orientation turned 180 degrees away, where the Eqs. 11-13 vector `sin(theta) k`
//! vanishes, takes the axis of the relative rotation (either sign is as short; the one whose
//! largest component is positive is used).

use nalgebra::{Rotation3, Unit, Vector3};

use super::{orientation_error_rad, rotation_increment, Pose};

/// Below this distance (m) or angle (rad) the tool is at the goal and has no desired direction.
pub const AT_GOAL: f64 = 1e-9;

/// The unit directions from the current tool pose towards a target pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesiredDirections {
    /// Unit vector from the tool position to the target position (`None` at the goal).
    pub translation: Option<Unit<Vector3<f64>>>,
    /// Unit rotation vector from the tool orientation to the target's (Eqs. 11-13; `None` when
    /// aligned).
    pub rotation: Option<Unit<Vector3<f64>>>,
    /// Distance to the target position, metres.
    pub distance_m: f64,
    /// Angle to the target orientation, radians.
    pub angle_rad: f64,
}

impl DesiredDirections {
    /// The same directions expressed in another frame: `r` maps this frame's vectors into it
    /// (for tool-frame control, `r = R_tool^T`).
    pub fn rotated(&self, r: &Rotation3<f64>) -> Self {
        Self {
            translation: self
                .translation
                .map(|v| Unit::new_unchecked(r * v.into_inner())),
            rotation: self
                .rotation
                .map(|v| Unit::new_unchecked(r * v.into_inner())),
            ..*self
        }
    }
}

/// The desired translation and rotation directions from `tool` to `target` (both in the arm's
/// base frame); the rotation direction is that of Eqs. 11-13's `w` (see the module docs at 180
/// degrees).
pub fn desired_directions(tool: &Pose, target: &Pose) -> DesiredDirections {
    let d = target.translation - tool.translation;
    let distance_m = d.norm();
    let translation = (distance_m > AT_GOAL).then(|| Unit::new_unchecked(d / distance_m));
    let angle_rad = orientation_error_rad(tool, target);
    let rotation = if angle_rad <= AT_GOAL {
        None
    } else {
        let w = rotation_increment(tool, target);
        let n = w.norm();
        if n > 1e-6 * angle_rad.min(1.0) {
            Some(Unit::new_unchecked(w / n))
        } else {
            Some(half_turn_axis(&(target.rotation * tool.rotation.inverse())))
        }
    };
    DesiredDirections {
        translation,
        rotation,
        distance_m,
        angle_rad,
    }
}

/// The axis of a rotation by (nearly) 180 degrees: `(R + I) / 2 = k k^T`.
fn half_turn_axis(r: &Rotation3<f64>) -> Unit<Vector3<f64>> {
    let m = (r.matrix() + nalgebra::Matrix3::identity()) * 0.5;
    let i = (0..3)
        .max_by(|&a, &b| m[(a, a)].total_cmp(&m[(b, b)]))
        .unwrap_or(0);
    let mut k = m.column(i).into_owned();
    if k[i] < 0.0 {
        k = -k;
    }
    Unit::new_normalize(k)
}
