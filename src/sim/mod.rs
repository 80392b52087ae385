//! The physics world (Rapier): the arm loaded from its URDF as a multibody with a fixed root and
//! joint motors, a static table, and the objects as dynamic bodies resting on it.
//!
//! The arm is driven by acceleration-based joint motors towards position targets with velocity
//! feed-forward, set every physics step; the joints' measured positions come back from the
//! simulation, so the arm really lags and contacts really push it. This is the only module that
//! sees Rapier's glam `f32` types (through [`convert`]).

pub mod check;
mod config;
pub mod convert;
mod world;

pub use config::SimConfig;
pub use world::{ContactReport, SimWorld, TOUCH_DISTANCE_M};

/// Errors of the physics world.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SimError {
    /// Rapier's URDF loader refused the arm.
    #[error("the physics engine could not load the arm's URDF: {0}")]
    Urdf(String),
    /// A chain joint has no counterpart among the loaded multibody joints.
    #[error("joint `{0}` of the chain is not a movable joint of the loaded arm")]
    MissingJoint(String),
    /// A setting is out of range.
    #[error("`{field}` = {value}: expected {expected}")]
    InvalidConfig {
        /// The setting's name.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// Wrong number of joint values.
    #[error("expected {expected} joint values, got {got}")]
    JointCount {
        /// The arm's joints.
        expected: usize,
        /// Given.
        got: usize,
    },
}
