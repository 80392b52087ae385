//! Modified (Craig) Denavit-Hartenberg tables, and the remote arm's (the excerpt's Table 1).

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use super::chain::{Chain, ChainJoint, ChainLink, JointKind, JointLimits};
use super::pose::Pose;
use super::KinematicsError;

/// One row of a modified DH table: `T(i-1,i) = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhRow {
    /// `alpha_{i-1}`, radians.
    pub alpha_rad: f64,
    /// `a_{i-1}`, metres.
    pub a_m: f64,
    /// `d_i`, metres.
    pub d_m: f64,
    /// Added to the joint coordinate: `theta_i = q_i + offset`, radians.
    pub theta_offset_rad: f64,
}

/// A revolute arm described by a modified DH table, with joint limits.
#[derive(Debug, Clone, PartialEq)]
pub struct DhTable {
    /// The rows, joint 1 first.
    pub rows: Vec<DhRow>,
    /// The limits of each joint.
    pub limits: Vec<JointLimits>,
}

/// Joint speed limit of the remote arm (SPEC section 1), rad/s.
pub const WMRA7_QDOT_MAX_RAD_S: f64 = 0.9;

impl DhTable {
    /// The 7-DOF arm of the excerpt's Table 1 (USF WMRA), with the USF lab controller's limits.
    pub fn wmra7() -> Self {
        let alpha_deg = [-90.0, 90.0, -90.0, 90.0, -90.0, 90.0, -90.0_f64];
        let d_mm = [102.0, 133.0, 502.0, 130.0, 387.7, -11.8, 361.0_f64];
        let qmin_deg = [-10.0, -15.0, -170.0, -170.0, -170.0, 5.0, -200.0_f64];
        let qmax_deg = [200.0, 120.0, 170.0, 170.0, 170.0, 90.0, 200.0_f64];
        let rows = (0..7)
            .map(|i| DhRow {
                alpha_rad: alpha_deg[i].to_radians(),
                a_m: 0.0,
                d_m: d_mm[i] / 1000.0,
                theta_offset_rad: 0.0,
            })
            .collect();
        let limits = (0..7)
            .map(|i| JointLimits {
                lower: qmin_deg[i].to_radians(),
                upper: qmax_deg[i].to_radians(),
                velocity: WMRA7_QDOT_MAX_RAD_S,
            })
            .collect();
        Self { rows, limits }
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.rows.len()
    }

    /// The textbook modified-DH link transform of row `i` at joint angle `q`.
    pub fn link_transform(row: &DhRow, q: f64) -> Pose {
        let (sa, ca) = row.alpha_rad.sin_cos();
        let (st, ct) = (q + row.theta_offset_rad).sin_cos();
        // Craig (3.6).
        let r = Matrix3::new(ct, -st, 0.0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca);
        let p = Vector3::new(row.a_m, -sa * row.d_m, ca * row.d_m);
        Pose::new(Rotation3::from_matrix_unchecked(r), p)
    }

    /// Frames 1..n in the base frame at `q`, computed directly from the DH matrices.
    pub fn frames(&self, q: &[f64]) -> Result<Vec<Pose>, KinematicsError> {
        if q.len() != self.dof() {
            return Err(KinematicsError::JointCount {
                expected: self.dof(),
                got: q.len(),
            });
        }
        let mut t = Pose::identity();
        Ok(self
            .rows
            .iter()
            .zip(q)
            .map(|(row, &qi)| {
                t = t.compose(&Self::link_transform(row, qi));
                t
            })
            .collect())
    }

    /// The last frame's pose at `q`, from the DH matrices.
    pub fn fk(&self, q: &[f64]) -> Result<Pose, KinematicsError> {
        Ok(*self.frames(q)?.last().ok_or(KinematicsError::JointCount {
            expected: 1,
            got: 0,
        })?)
    }

    /// The joint origin of row `i` as a URDF `<origin>`: `xyz = (a, -d sin alpha, d cos alpha)`,
    /// `rpy = (alpha, 0, 0)`, axis `z` (RotZ and TransZ commute).
    pub fn urdf_origin(row: &DhRow) -> ([f64; 3], [f64; 3]) {
        let (sa, ca) = row.alpha_rad.sin_cos();
        (
            [row.a_m, -row.d_m * sa, row.d_m * ca],
            [row.alpha_rad, 0.0, 0.0],
        )
    }

    /// The same arm as a [`Chain`] from `base_link` through `link1..linkN` (tip `link<N>`).
    pub fn to_chain(&self) -> Chain {
        let mut links = vec![ChainLink {
            name: "base_link".into(),
            after_joint: None,
            offset: Pose::identity(),
        }];
        let joints = self
            .rows
            .iter()
            .zip(&self.limits)
            .enumerate()
            .map(|(i, (row, limits))| {
                let (xyz, rpy) = Self::urdf_origin(row);
                let mut origin = Pose::from_xyz_rpy(xyz, rpy);
                if row.theta_offset_rad != 0.0 {
                    origin = origin.compose(&Pose::from_rotation(Rotation3::from_axis_angle(
                        &Vector3::z_axis(),
                        row.theta_offset_rad,
                    )));
                }
                let child = format!("link{}", i + 1);
                links.push(ChainLink {
                    name: child.clone(),
                    after_joint: Some(i),
                    offset: Pose::identity(),
                });
                ChainJoint::new(
                    format!("joint{}", i + 1),
                    JointKind::Revolute,
                    origin,
                    Unit::new_unchecked(Vector3::z()),
                    *limits,
                    child,
                )
            })
            .collect();
        Chain {
            base_link: "base_link".into(),
            tip_link: format!("link{}", self.dof()),
            joints,
            tip_offset: Pose::identity(),
            links,
        }
    }
}
