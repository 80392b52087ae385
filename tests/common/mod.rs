//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use intent_teleop::kinematics::Pose;
use nalgebra::{Matrix4, Matrix6xX};
use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;
use serde_json::Value;

/// A path inside the package.
pub fn path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Reads a JSON fixture.
pub fn json(rel: &str) -> Value {
    let text = std::fs::read_to_string(path(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// A seeded portable generator for a test.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

pub fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

pub fn matrix4(v: &Value) -> Matrix4<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().expect("rows").iter().map(f64s).collect();
    Matrix4::from_fn(|r, c| rows[r][c])
}

pub fn pose(v: &Value) -> Pose {
    Pose::from_matrix(&matrix4(v))
}

pub fn matrix6xn(v: &Value) -> Matrix6xX<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().expect("rows").iter().map(f64s).collect();
    Matrix6xX::from_fn(rows[0].len(), |r, c| rows[r][c])
}

/// Largest absolute difference between two 4x4 poses' matrices.
pub fn pose_diff(a: &Pose, b: &Matrix4<f64>) -> f64 {
    (a.to_matrix() - b).abs().max()
}

/// The bytes of a file inside the package.
pub fn bytes(rel: &str) -> Vec<u8> {
    std::fs::read(path(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// The Geomagic Touch's chain, `base` to `stylus`, from `data/recordings/geomagic.urdf`.
pub fn geomagic_chain() -> intent_teleop::kinematics::Chain {
    let text = std::fs::read_to_string(path("data/recordings/geomagic.urdf")).expect("URDF");
    intent_teleop::kinematics::Chain::from_urdf_str(&text, "base", "stylus").expect("chain")
}

/// The shipped recordings.
pub const POSE_CSV: &str = "data/recordings/wpi_geomagic_touch_pose.csv";
/// The shipped joint-angle CSV.
pub const JOINT_CSV: &str = "data/recordings/wpi_geomagic_touch_joints.csv";
/// The shipped MCAP.
pub const MCAP: &str = "data/recordings/wpi_geomagic_touch_pose.mcap";
/// The shipped USF increment text.
pub const USF: &str = "data/recordings/usf_omni_increments_trans.txt";

pub mod ros2;
