//! The physics settings of a study.

use serde::{Deserialize, Serialize};

use super::SimError;

/// Settings of the physics world.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Physics steps per second.
    pub physics_rate_hz: f64,
    /// Joint motor stiffness (acceleration-based: 1/s^2).
    pub motor_stiffness: f64,
    /// Joint motor damping (1/s); `None`: critical, `2 sqrt(stiffness)`.
    pub motor_damping: Option<f64>,
    /// Solver iterations per step.
    pub solver_iterations: usize,
    /// Gravity, m/s^2, along the world's `-z`.
    pub gravity_m_s2: f64,
    /// How far each jaw stands open from the centre line during a preshape, m.
    pub jaw_opening_m: f64,
    /// Friction coefficient of objects and table.
    pub friction: f64,
    /// Simulate the fingers' prismatic joints under motors; off, they are fixed at the preshape
    /// opening, which the trials never change, and the arm simulates a quarter faster.
    pub driven_fingers: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            physics_rate_hz: 1000.0,
            motor_stiffness: 2.0e5,
            motor_damping: None,
            solver_iterations: 1,
            gravity_m_s2: 9.81,
            jaw_opening_m: 0.05,
            friction: 0.7,
            driven_fingers: false,
        }
    }
}

impl SimConfig {
    pub(super) fn validate(&self) -> Result<(), SimError> {
        let check = |field: &'static str, value: f64, ok: bool| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(SimError::InvalidConfig {
                    field,
                    value,
                    expected: "a finite number in range",
                })
            }
        };
        check(
            "physics_rate_hz",
            self.physics_rate_hz,
            self.physics_rate_hz > 0.0,
        )?;
        check(
            "motor_stiffness",
            self.motor_stiffness,
            self.motor_stiffness > 0.0,
        )?;
        if let Some(d) = self.motor_damping {
            check("motor_damping", d, d >= 0.0)?;
        }
        check(
            "solver_iterations",
            self.solver_iterations as f64,
            self.solver_iterations >= 1,
        )?;
        check("gravity_m_s2", self.gravity_m_s2, self.gravity_m_s2 >= 0.0)?;
        check(
            "jaw_opening_m",
            self.jaw_opening_m,
            self.jaw_opening_m >= 0.0,
        )?;
        check("friction", self.friction, self.friction >= 0.0)?;
        Ok(())
    }

    /// One physics step, seconds.
    pub fn dt_s(&self) -> f64 {
        1.0 / self.physics_rate_hz
    }
}
