//! Scaled teleoperation, Eqs. 18-39: amplify the part of the slave increment along the desired
//! direction, damp the rest.
//!
//! Translation (Eqs. 18-29) and rotation (Eqs. 30-39) are the same operation on a 3-vector: with
//! `v_k` the unit desired direction and `v_l`, `v_m` completing an orthonormal triad, project
//! `v_s` on each; if `v_s . v_k >= 0` scale the `v_k` part by `s_u` and the others by `s_d`, else
//! scale all three by `s_d`; sum.
//!
//! Degenerate inputs, each with a defined, finite answer:
//! - a zero increment gives zero;
//! - no desired direction (the tool already at the goal position, or orientation) scales the
//!   whole of that part by `s_d`: at the goal every motion moves away from it (Eqs. 26-28);
//! - a goal orientation turned 180 degrees away: see [`desired_directions`] (in
//!   [`crate::kinematics`], shared with the intention recogniser's reference vectors).

use nalgebra::{Unit, Vector3};
use serde::{Deserialize, Serialize};

use super::TeleopError;
use crate::kinematics::Twist;
pub use crate::kinematics::{desired_directions, DesiredDirections};

/// The scale-up and scale-down factors, Eqs. 21-22: `s_u >= 1`, `0 <= s_d <= 1`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScalingGains {
    /// Scale along the desired direction, `s_u >= 1`.
    pub s_u: f64,
    /// Scale across it, and of everything when moving away, `0 <= s_d <= 1`.
    pub s_d: f64,
}

impl Default for ScalingGains {
    /// `s_u = 2`, `s_d = 0.5` **(assumed; the excerpt gives no values)**.
    fn default() -> Self {
        Self { s_u: 2.0, s_d: 0.5 }
    }
}

impl ScalingGains {
    /// Gains checked against Eqs. 21-22.
    pub fn new(s_u: f64, s_d: f64) -> Result<Self, TeleopError> {
        let g = Self { s_u, s_d };
        g.validate()?;
        Ok(g)
    }

    /// Eqs. 21-22: `s_u >= 1` and `1 >= s_d >= 0`, both finite.
    pub fn validate(&self) -> Result<(), TeleopError> {
        let reason = if !self.s_u.is_finite() || !self.s_d.is_finite() {
            Some("both must be finite")
        } else if self.s_u < 1.0 {
            Some("Eq. 21 requires s_u >= 1")
        } else if !(0.0..=1.0).contains(&self.s_d) {
            Some("Eq. 22 requires 0 <= s_d <= 1")
        } else {
            None
        };
        match reason {
            Some(reason) => Err(TeleopError::InvalidGains {
                s_u: self.s_u,
                s_d: self.s_d,
                reason,
            }),
            None => Ok(()),
        }
    }

    /// No assistance: `s_u = s_d = 1`.
    pub fn identity() -> Self {
        Self { s_u: 1.0, s_d: 1.0 }
    }
}

/// Two unit vectors `v_l`, `v_m` completing `v_k` to a right-handed orthonormal triad.
pub fn orthonormal_completion(
    v_k: &Unit<Vector3<f64>>,
) -> (Unit<Vector3<f64>>, Unit<Vector3<f64>>) {
    let k = v_k.into_inner();
    // The basis axis least aligned with v_k keeps the cross product well conditioned.
    let a = k.abs();
    let helper = if a.x <= a.y && a.x <= a.z {
        Vector3::x()
    } else if a.y <= a.z {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let l = Unit::new_normalize(k.cross(&helper));
    let m = Unit::new_normalize(k.cross(&l));
    (l, m)
}

/// Eqs. 18-29 (and 30-39 for rotation) with a given triad `v_k, v_l, v_m`.
#[inline]
pub fn scale_vector_in_triad(
    v_s: &Vector3<f64>,
    v_k: &Vector3<f64>,
    v_l: &Vector3<f64>,
    v_m: &Vector3<f64>,
    gains: &ScalingGains,
) -> Vector3<f64> {
    // Eqs. 18-20: projections on the triad.
    let t_k = v_k * v_s.dot(v_k);
    let t_l = v_l * v_s.dot(v_l);
    let t_m = v_m * v_s.dot(v_m);
    // Eqs. 23-25 when moving towards the goal, Eqs. 26-28 when moving away.
    let s_k = if v_s.dot(v_k) >= 0.0 {
        gains.s_u
    } else {
        gains.s_d
    };
    // Eq. 29: the sum.
    t_k * s_k + t_l * gains.s_d + t_m * gains.s_d
}

/// Eqs. 18-29 (translation) or 30-39 (rotation): `v_s` scaled about the desired direction `v_k`;
/// with no direction (at the goal) everything is scaled by `s_d`.
#[inline]
pub fn scale_vector(
    v_s: &Vector3<f64>,
    v_k: Option<&Unit<Vector3<f64>>>,
    gains: &ScalingGains,
) -> Vector3<f64> {
    match v_k {
        Some(k) => {
            let (l, m) = orthonormal_completion(k);
            scale_vector_in_triad(v_s, k, &l, &m, gains)
        }
        None => v_s * gains.s_d,
    }
}

/// The closed form of Eqs. 18-29: `s_d v + (s_u - s_d)(v . v_k) v_k` when `v . v_k >= 0`, else
/// `s_d v`.
pub fn scale_vector_closed_form(
    v_s: &Vector3<f64>,
    v_k: &Unit<Vector3<f64>>,
    gains: &ScalingGains,
) -> Vector3<f64> {
    let along = v_s.dot(v_k);
    if along >= 0.0 {
        v_s * gains.s_d + v_k.into_inner() * ((gains.s_u - gains.s_d) * along)
    } else {
        v_s * gains.s_d
    }
}

/// Eqs. 18-39 on a twist: translation about `dirs.translation`, rotation about `dirs.rotation`.
#[inline]
pub fn scale_twist(v_s: &Twist, dirs: &DesiredDirections, gains: &ScalingGains) -> Twist {
    let v = scale_vector(
        &Vector3::new(v_s[0], v_s[1], v_s[2]),
        dirs.translation.as_ref(),
        gains,
    );
    let w = scale_vector(
        &Vector3::new(v_s[3], v_s[4], v_s[5]),
        dirs.rotation.as_ref(),
        gains,
    );
    Twist::new(v.x, v.y, v.z, w.x, w.y, w.z)
}
