//! A serial kinematic chain: built from a URDF (base link to tip link) or from a DH table.

use std::io::Read;

use nalgebra::{Matrix3, Matrix6xX, Rotation3, Unit, Vector3};

use super::pose::Pose;
use super::KinematicsError;

/// The kind of a movable joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the joint axis; the coordinate is an angle in radians.
    Revolute,
    /// Translation along the joint axis; the coordinate is a distance in metres.
    Prismatic,
}

/// Limits of one joint: position in radians (revolute) or metres (prismatic), speed per second.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lowest position (`-inf` for a continuous joint).
    pub lower: f64,
    /// Highest position (`+inf` for a continuous joint).
    pub upper: f64,
    /// Largest speed, rad/s or m/s (`+inf` if the source gives none).
    pub velocity: f64,
}

impl JointLimits {
    /// Whether `q` lies within `[lower, upper]`.
    pub fn contains(&self, q: f64) -> bool {
        q >= self.lower && q <= self.upper
    }

    /// Whether both position limits are finite.
    pub fn is_bounded(&self) -> bool {
        self.lower.is_finite() && self.upper.is_finite()
    }
}

/// The axis of a joint in its own frame; the unit axes get a faster rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
enum AxisKind {
    X(f64),
    Y(f64),
    Z(f64),
    General,
}

/// One movable joint of a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainJoint {
    /// The joint's name (URDF) or `joint<i>` (DH).
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The joint frame in the frame of the previous movable joint (or of the base link), with
    /// every fixed joint in between folded in.
    pub origin: Pose,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    axis_kind: AxisKind,
    /// Position and speed limits.
    pub limits: JointLimits,
    /// The link that this joint moves.
    pub child_link: String,
}

impl ChainJoint {
    /// A joint with the given frame, axis and limits.
    pub fn new(
        name: impl Into<String>,
        kind: JointKind,
        origin: Pose,
        axis: Unit<Vector3<f64>>,
        limits: JointLimits,
        child_link: impl Into<String>,
    ) -> Self {
        let a = axis.into_inner();
        let axis_kind = if a.y == 0.0 && a.z == 0.0 {
            AxisKind::X(a.x.signum())
        } else if a.x == 0.0 && a.z == 0.0 {
            AxisKind::Y(a.y.signum())
        } else if a.x == 0.0 && a.y == 0.0 {
            AxisKind::Z(a.z.signum())
        } else {
            AxisKind::General
        };
        Self {
            name: name.into(),
            kind,
            origin,
            axis,
            axis_kind,
            limits,
            child_link: child_link.into(),
        }
    }

    /// The motion of the joint at position `q`, in the joint frame.
    #[inline]
    fn motion(&self, q: f64) -> Pose {
        match self.kind {
            JointKind::Revolute => {
                let rotation = match self.axis_kind {
                    AxisKind::X(sign) => {
                        let (s, c) = (sign * q).sin_cos();
                        Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
                    }
                    AxisKind::Y(sign) => {
                        let (s, c) = (sign * q).sin_cos();
                        Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
                    }
                    AxisKind::Z(sign) => {
                        let (s, c) = (sign * q).sin_cos();
                        Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
                    }
                    AxisKind::General => *Rotation3::from_axis_angle(&self.axis, q).matrix(),
                };
                Pose::from_rotation(Rotation3::from_matrix_unchecked(rotation))
            }
            JointKind::Prismatic => Pose::from_translation(self.axis.into_inner() * q),
        }
    }

    /// The frame of the moved child link: `origin * motion(q)`.
    #[inline]
    fn child_frame(&self, parent: &Pose, q: f64) -> Pose {
        let joint_frame = parent.compose(&self.origin);
        match self.kind {
            JointKind::Revolute => Pose {
                rotation: joint_frame.rotation * self.motion(q).rotation,
                translation: joint_frame.translation,
            },
            JointKind::Prismatic => Pose {
                rotation: joint_frame.rotation,
                translation: joint_frame.translation
                    + joint_frame.rotation * (self.axis.into_inner() * q),
            },
        }
    }
}

/// A link on the chain and where its frame sits.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainLink {
    /// The link's name.
    pub name: String,
    /// The last movable joint before this link (`None`: rigidly attached to the base link).
    pub after_joint: Option<usize>,
    /// The link frame in the frame of that joint's child link (or of the base link).
    pub offset: Pose,
}

/// A serial chain of revolute and prismatic joints from a base link to a tip link.
///
/// Poses are in the base link's frame; the tip frame is the tool frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// The base link's name.
    pub base_link: String,
    /// The tip link's name (the tool frame).
    pub tip_link: String,
    /// The movable joints from base to tip.
    pub joints: Vec<ChainJoint>,
    /// The tip frame in the frame of the last movable joint's child (fixed joints folded).
    pub tip_offset: Pose,
    /// Every link from base to tip, in chain order, base first.
    pub links: Vec<ChainLink>,
}

/// Scratch space for FK and Jacobians, so that the hot path does not allocate.
#[derive(Debug, Clone)]
pub struct ChainWorkspace {
    /// Frame of each joint's child link in the base frame, after the last `forward` call.
    pub frames: Vec<Pose>,
    /// The base-frame Jacobian after the last `jacobian_into` call.
    pub j0: Matrix6xX<f64>,
}

impl ChainWorkspace {
    /// A workspace sized for `chain`.
    pub fn new(chain: &Chain) -> Self {
        Self {
            frames: vec![Pose::identity(); chain.dof()],
            j0: Matrix6xX::zeros(chain.dof()),
        }
    }
}

impl Chain {
    /// Builds the chain from `base` to `tip` of a URDF document.
    pub fn from_urdf_str(text: &str, base: &str, tip: &str) -> Result<Self, KinematicsError> {
        let robot = urdf_rs::read_from_string(text).map_err(|e| KinematicsError::UrdfParse {
            message: e.to_string(),
        })?;
        Self::from_urdf(&robot, base, tip)
    }

    /// Builds the chain from `base` to `tip` of a URDF read from `reader`.
    pub fn from_urdf_reader(
        mut reader: impl Read,
        base: &str,
        tip: &str,
    ) -> Result<Self, KinematicsError> {
        let mut text = String::new();
        reader
            .read_to_string(&mut text)
            .map_err(|e| KinematicsError::UrdfParse {
                message: e.to_string(),
            })?;
        Self::from_urdf_str(&text, base, tip)
    }

    /// Builds the chain from `base` to `tip` of a parsed URDF.
    ///
    /// Fixed joints fold into the next transform; revolute, continuous and prismatic joints
    /// become chain joints; any other joint type on the path is an error.
    pub fn from_urdf(
        robot: &urdf_rs::Robot,
        base: &str,
        tip: &str,
    ) -> Result<Self, KinematicsError> {
        let link_names: Vec<String> = robot.links.iter().map(|l| l.name.clone()).collect();
        for link in [base, tip] {
            if !link_names.iter().any(|n| n == link) {
                return Err(KinematicsError::UnknownLink {
                    link: link.to_string(),
                    available: link_names.clone(),
                });
            }
        }
        // Walk up from the tip through each link's parent joint until the base.
        let mut path: Vec<&urdf_rs::Joint> = Vec::new();
        let mut current = tip.to_string();
        while current != base {
            let joint = robot
                .joints
                .iter()
                .find(|j| j.child.link == current)
                .ok_or_else(|| KinematicsError::NotAnAncestor {
                    base: base.to_string(),
                    tip: tip.to_string(),
                })?;
            path.push(joint);
            current = joint.parent.link.clone();
            if path.len() > robot.joints.len() {
                return Err(KinematicsError::NotAnAncestor {
                    base: base.to_string(),
                    tip: tip.to_string(),
                });
            }
        }
        path.reverse();

        let mut joints = Vec::new();
        let mut links = vec![ChainLink {
            name: base.to_string(),
            after_joint: None,
            offset: Pose::identity(),
        }];
        // Transform accumulated since the last movable joint's child frame.
        let mut pending = Pose::identity();
        for joint in path {
            let origin = Pose::from_xyz_rpy(*joint.origin.xyz, *joint.origin.rpy);
            let kind = match joint.joint_type {
                urdf_rs::JointType::Fixed => {
                    pending = pending.compose(&origin);
                    links.push(ChainLink {
                        name: joint.child.link.clone(),
                        after_joint: joints.len().checked_sub(1),
                        offset: pending,
                    });
                    continue;
                }
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    JointKind::Revolute
                }
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                ref other => {
                    return Err(KinematicsError::UnsupportedJoint {
                        joint: joint.name.clone(),
                        kind: format!("{other:?}").to_lowercase(),
                    })
                }
            };
            let axis_v = Vector3::from(*joint.axis.xyz);
            if !axis_v.iter().all(|v| v.is_finite()) || axis_v.norm() == 0.0 {
                return Err(KinematicsError::InvalidJoint {
                    joint: joint.name.clone(),
                    reason: "its axis is zero or not finite".into(),
                });
            }
            let limits = if matches!(joint.joint_type, urdf_rs::JointType::Continuous) {
                JointLimits {
                    lower: f64::NEG_INFINITY,
                    upper: f64::INFINITY,
                    velocity: positive_or_inf(joint.limit.velocity),
                }
            } else {
                JointLimits {
                    lower: joint.limit.lower,
                    upper: joint.limit.upper,
                    velocity: positive_or_inf(joint.limit.velocity),
                }
            };
            if limits.lower.is_nan() || limits.upper.is_nan() || limits.lower > limits.upper {
                return Err(KinematicsError::InvalidJoint {
                    joint: joint.name.clone(),
                    reason: format!(
                        "its lower limit {} is above its upper limit {}",
                        limits.lower, limits.upper
                    ),
                });
            }
            joints.push(ChainJoint::new(
                joint.name.clone(),
                kind,
                pending.compose(&origin),
                Unit::new_normalize(axis_v),
                limits,
                joint.child.link.clone(),
            ));
            pending = Pose::identity();
            links.push(ChainLink {
                name: joint.child.link.clone(),
                after_joint: Some(joints.len() - 1),
                offset: Pose::identity(),
            });
        }
        Ok(Self {
            base_link: base.to_string(),
            tip_link: tip.to_string(),
            joints,
            tip_offset: pending,
            links,
        })
    }

    /// The number of movable joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joint names in chain order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Checks that `q` has one finite entry per joint.
    pub fn check_q(&self, q: &[f64]) -> Result<(), KinematicsError> {
        check_joint_count(self.dof(), q.len())?;
        check_finite("joint position", q)
    }

    /// Forward kinematics into the workspace's frames; returns the tip (tool) pose.
    ///
    /// `q` must have `dof()` entries (checked by [`Chain::check_q`], not here).
    #[inline]
    pub fn forward(&self, q: &[f64], ws: &mut ChainWorkspace) -> Pose {
        let mut parent = Pose::identity();
        for (i, joint) in self.joints.iter().enumerate() {
            parent = joint.child_frame(&parent, q[i]);
            ws.frames[i] = parent;
        }
        parent.compose(&self.tip_offset)
    }

    /// The tool pose at `q`.
    pub fn fk(&self, q: &[f64]) -> Result<Pose, KinematicsError> {
        self.check_q(q)?;
        let mut ws = ChainWorkspace::new(self);
        Ok(self.forward(q, &mut ws))
    }

    /// The pose of every link on the chain at `q`, base first.
    pub fn link_poses(&self, q: &[f64]) -> Result<Vec<(String, Pose)>, KinematicsError> {
        self.check_q(q)?;
        let mut ws = ChainWorkspace::new(self);
        self.forward(q, &mut ws);
        Ok(self
            .links
            .iter()
            .map(|link| {
                let frame = match link.after_joint {
                    None => Pose::identity(),
                    Some(j) => ws.frames[j],
                };
                (link.name.clone(), frame.compose(&link.offset))
            })
            .collect())
    }

    /// The geometric Jacobian of the tool frame in the base frame (rows `v` then `w`), into
    /// `ws.j0`; returns the tool pose. `q` must have `dof()` entries.
    #[inline]
    pub fn jacobian_into(&self, q: &[f64], ws: &mut ChainWorkspace) -> Pose {
        let tool = self.forward(q, ws);
        let p_tool = tool.translation;
        for (i, joint) in self.joints.iter().enumerate() {
            let frame = &ws.frames[i];
            let z = frame.rotation * joint.axis.into_inner();
            let mut col = ws.j0.column_mut(i);
            match joint.kind {
                JointKind::Revolute => {
                    let v = z.cross(&(p_tool - frame.translation));
                    col.fixed_rows_mut::<3>(0).copy_from(&v);
                    col.fixed_rows_mut::<3>(3).copy_from(&z);
                }
                JointKind::Prismatic => {
                    col.fixed_rows_mut::<3>(0).copy_from(&z);
                    col.fixed_rows_mut::<3>(3).fill(0.0);
                }
            }
        }
        tool
    }

    /// The tool pose and the base-frame Jacobian `J_0` (6 x dof) at `q`.
    pub fn jacobian(&self, q: &[f64]) -> Result<(Pose, Matrix6xX<f64>), KinematicsError> {
        self.check_q(q)?;
        let mut ws = ChainWorkspace::new(self);
        let tool = self.jacobian_into(q, &mut ws);
        Ok((tool, ws.j0))
    }

    /// The tool pose and the tool-frame Jacobian `J_e = blockdiag(R^T, R^T) J_0` at `q`.
    pub fn jacobian_tool(&self, q: &[f64]) -> Result<(Pose, Matrix6xX<f64>), KinematicsError> {
        let (tool, j0) = self.jacobian(q)?;
        Ok((tool, to_tool_frame(&tool, &j0)))
    }
}

/// A [`KinematicsError::JointCount`] unless `got` is the `expected` number of joints.
pub(crate) fn check_joint_count(expected: usize, got: usize) -> Result<(), KinematicsError> {
    if got != expected {
        return Err(KinematicsError::JointCount { expected, got });
    }
    Ok(())
}

/// A [`KinematicsError::NonFinite`] naming the first of `values` that is not finite.
pub(crate) fn check_finite<'a>(
    what: &'static str,
    values: impl IntoIterator<Item = &'a f64>,
) -> Result<(), KinematicsError> {
    if let Some((index, &value)) = values.into_iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(KinematicsError::NonFinite { what, index, value });
    }
    Ok(())
}

fn positive_or_inf(v: f64) -> f64 {
    if v > 0.0 && v.is_finite() {
        v
    } else {
        f64::INFINITY
    }
}

/// `J_e = blockdiag(R^T, R^T) J_0`: a base-frame Jacobian expressed in the tool frame.
pub fn to_tool_frame(tool: &Pose, j0: &Matrix6xX<f64>) -> Matrix6xX<f64> {
    let mut je = j0.clone();
    rotate_jacobian_in_place(&tool.rotation.inverse(), &mut je);
    je
}

/// Replaces each column `[v; w]` of `j` by `[R v; R w]`.
#[inline]
pub fn rotate_jacobian_in_place(r: &Rotation3<f64>, j: &mut Matrix6xX<f64>) {
    for mut col in j.column_iter_mut() {
        let v = r * Vector3::new(col[0], col[1], col[2]);
        let w = r * Vector3::new(col[3], col[4], col[5]);
        col.fixed_rows_mut::<3>(0).copy_from(&v);
        col.fixed_rows_mut::<3>(3).copy_from(&w);
    }
}

/// Manipulability `sqrt(det(J J^T))` (Yoshikawa) of a 6 x n Jacobian; 0 when rank-deficient.
pub fn manipulability(j: &Matrix6xX<f64>) -> f64 {
    let mut g = nalgebra::Matrix6::zeros();
    for col in j.column_iter() {
        for r in 0..6 {
            for c in r..6 {
                g[(r, c)] += col[r] * col[c];
            }
        }
    }
    for r in 0..6 {
        for c in 0..r {
            g[(r, c)] = g[(c, r)];
        }
    }
    sqrt_det_spd(g)
}

/// `sqrt(det(A))` of a symmetric positive semi-definite 6x6 matrix by Cholesky; 0 if singular.
pub(crate) fn sqrt_det_spd(a: nalgebra::Matrix6<f64>) -> f64 {
    match a.cholesky() {
        Some(ch) => {
            let l = ch.l_dirty();
            (0..6).map(|i| l[(i, i)]).product::<f64>().max(0.0)
        }
        None => 0.0,
    }
}
