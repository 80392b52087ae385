//! The PHANToM Omni master: its workspace, rates, and clutched increments (Eqs. 8-14).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::TeleopError;
use crate::kinematics::{pose_increment, Pose, Twist};

/// The Omni's reachable stylus workspace, as a box in the device base frame
/// (x right, y up, z towards the operator).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Workspace {
    /// Centre of the box, metres.
    pub centre_m: [f64; 3],
    /// Full size along x (width), y (height), z (depth), millimetres.
    pub size_mm: [f64; 3],
}

impl Default for Workspace {
    /// About 160 W x 120 H x 70 D mm (the Omni's specification), centred at the origin.
    fn default() -> Self {
        Self {
            centre_m: [0.0, 0.0, 0.0],
            size_mm: [160.0, 120.0, 70.0],
        }
    }
}

impl Workspace {
    fn half_extent_m(&self) -> Vector3<f64> {
        Vector3::new(self.size_mm[0], self.size_mm[1], self.size_mm[2]) * 0.5e-3
    }

    /// Whether the point (metres, device base frame) is inside the workspace.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        self.margin_m(p) >= 0.0
    }

    /// Distance from `p` to the nearest face, metres: positive inside, negative outside.
    pub fn margin_m(&self, p: &Vector3<f64>) -> f64 {
        let d = (p - Vector3::from(self.centre_m)).abs();
        let h = self.half_extent_m();
        (h - d).min()
    }

    /// The nearest point of the workspace to `p`.
    pub fn clamp(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let c = Vector3::from(self.centre_m);
        let h = self.half_extent_m();
        Vector3::from_fn(|i, _| p[i].clamp(c[i] - h[i], c[i] + h[i]))
    }
}

/// The master device's model and rates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OmniConfig {
    /// The reachable stylus workspace.
    pub workspace: Workspace,
    /// The device's servo loop rate, Hz (the Omni's 1 kHz).
    pub servo_rate_hz: f64,
    /// The interval between increments, seconds (the lab's pipeline: every 10 ms).
    pub increment_period_s: f64,
}

impl Default for OmniConfig {
    fn default() -> Self {
        Self {
            workspace: Workspace::default(),
            servo_rate_hz: 1000.0,
            increment_period_s: 0.01,
        }
    }
}

impl OmniConfig {
    /// Checks the rates and sizes.
    pub fn validate(&self) -> Result<(), TeleopError> {
        let positive = |field: &'static str, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(TeleopError::InvalidConfig {
                    field,
                    value,
                    expected: "a finite number above zero",
                })
            }
        };
        positive("servo_rate_hz", self.servo_rate_hz)?;
        positive("increment_period_s", self.increment_period_s)?;
        for s in self.workspace.size_mm {
            positive("workspace.size_mm", s)?;
        }
        Ok(())
    }
}

/// Turns successive stylus poses into increments, only while the clutch is held.
///
/// Releasing the clutch lets the operator re-centre the stylus (indexing): the first sample
/// after the clutch closes again only sets the reference, so the slave does not jump.
#[derive(Debug, Clone, Default)]
pub struct IncrementTracker {
    last: Option<Pose>,
}

impl IncrementTracker {
    /// A tracker with no reference yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// The increment `V_m` (Eqs. 8-15) from the previous clutched sample to `pose`; zero when
    /// the clutch is open or was just closed.
    pub fn update(&mut self, pose: &Pose, clutch: bool) -> Twist {
        if !clutch {
            self.last = None;
            return Twist::zeros();
        }
        let v = match &self.last {
            Some(prev) => pose_increment(prev, pose),
            None => Twist::zeros(),
        };
        self.last = Some(*pose);
        v
    }

    /// Whether the clutch was held at the last sample.
    pub fn engaged(&self) -> bool {
        self.last.is_some()
    }
}
