#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod bench;
pub mod kinematics;
pub mod operator;
