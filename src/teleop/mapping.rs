//! Master-to-slave frame mapping, Eqs. 3, 4, 16 and 17.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::kinematics::{ControlFrame, Twist};

/// Eq. 3: `R_ms` for base-frame control: slave `(x, y, z) = (-z_m, -x_m, y_m)`.
pub const R_MS_BASE: [[f64; 3]; 3] = [[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

/// Eq. 4: `R_ms` for end-effector-frame control (the slave increment is in the tool frame).
pub const R_MS_TOOL: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];

/// The mapping `V_s = M V_m` with `M = blockdiag(R_ms, R_ms)` (Eqs. 16-17), plus a motion scale.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrameMapping {
    /// Which frame `V_s` is expressed in (and so which `R_ms`).
    pub frame: ControlFrame,
    r_ms: Matrix3<f64>,
    /// Master-to-slave scale of translation (1 in the lab code).
    pub translation_scale: f64,
    /// Master-to-slave scale of rotation (1 in the lab code).
    pub rotation_scale: f64,
}

impl FrameMapping {
    /// The excerpt's mapping for `frame` with unit motion scale.
    pub fn new(frame: ControlFrame) -> Self {
        let r = match frame {
            ControlFrame::Base => R_MS_BASE,
            ControlFrame::Tool => R_MS_TOOL,
        };
        Self {
            frame,
            r_ms: Matrix3::from_fn(|i, j| r[i][j]),
            translation_scale: 1.0,
            rotation_scale: 1.0,
        }
    }

    /// The same mapping with the given motion scales.
    pub fn with_scale(mut self, translation: f64, rotation: f64) -> Self {
        self.translation_scale = translation;
        self.rotation_scale = rotation;
        self
    }

    /// `R_ms`.
    pub fn r_ms(&self) -> &Matrix3<f64> {
        &self.r_ms
    }

    /// Eq. 16: `V_s = M V_m`, `M = blockdiag(R_ms, R_ms)` (Eq. 17), times the motion scales.
    #[inline]
    pub fn map(&self, v_m: &Twist) -> Twist {
        let v = self.r_ms * Vector3::new(v_m[0], v_m[1], v_m[2]) * self.translation_scale;
        let w = self.r_ms * Vector3::new(v_m[3], v_m[4], v_m[5]) * self.rotation_scale;
        Twist::new(v.x, v.y, v.z, w.x, w.y, w.z)
    }
}
