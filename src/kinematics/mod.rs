//! Kinematics of serial arms: chains from URDF or modified DH, forward kinematics, geometric
//! Jacobians in the base and tool frames, the pose increment of Eqs. 8-14, the desired directions towards a target (Eqs. 11-13), and the lab's
//! weighted-least-norm, singularity-robust velocity IK.

mod arm_state;
mod chain;
mod dh;
mod directions;
mod ik;
mod pose;
pub mod urdf_gen;

pub use arm_state::ArmState;
pub use chain::{
    manipulability, rotate_jacobian_in_place, to_tool_frame, Chain, ChainJoint, ChainLink,
    ChainWorkspace, JointKind, JointLimits,
};
pub use dh::{DhRow, DhTable, WMRA7_QDOT_MAX_RAD_S};
pub use directions::{desired_directions, DesiredDirections, AT_GOAL};
pub use ik::{
    damping_si, joint_limit_gradient, sr_damping, ControlFrame, IkConfig, IkReport, VelocityIk,
};
pub use pose::{
    orientation_error_rad, pose_increment, position_error_m, rotation_increment,
    translation_increment, Pose, Twist,
};

/// Errors of the kinematics module.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum KinematicsError {
    /// The URDF text is not a valid URDF document.
    #[error("the URDF does not parse: {message}")]
    UrdfParse {
        /// The parser's message.
        message: String,
    },
    /// A link named on the command line or in a scene is not in the URDF.
    #[error("no link named `{link}` in the URDF (links: {})", available.join(", "))]
    UnknownLink {
        /// The missing link.
        link: String,
        /// The links the URDF has.
        available: Vec<String>,
    },
    /// The base link is not an ancestor of the tip link.
    #[error("link `{base}` is not an ancestor of link `{tip}`: no chain joins them")]
    NotAnAncestor {
        /// The base link asked for.
        base: String,
        /// The tip link asked for.
        tip: String,
    },
    /// A joint on the chain is of a type a serial chain cannot hold.
    #[error(
        "joint `{joint}` is {kind}; a chain takes revolute, continuous, prismatic and fixed joints"
    )]
    UnsupportedJoint {
        /// The joint's name.
        joint: String,
        /// Its URDF type.
        kind: String,
    },
    /// A joint's definition is unusable.
    #[error("joint `{joint}`: {reason}")]
    InvalidJoint {
        /// The joint's name.
        joint: String,
        /// What is wrong.
        reason: String,
    },
    /// A joint vector has the wrong length.
    #[error("expected {expected} joint values, got {got}")]
    JointCount {
        /// The chain's number of joints.
        expected: usize,
        /// The number given.
        got: usize,
    },
    /// A value is NaN or infinite.
    #[error("{what} {index} is not finite ({value})")]
    NonFinite {
        /// What the value is.
        what: &'static str,
        /// Its index.
        index: usize,
        /// The value.
        value: f64,
    },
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
}
