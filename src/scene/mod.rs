//! Scenes: the arm's placement, a table, and labelled objects (cylinders, spheres, boxes) with
//! their grasp configurations. Scene files are TOML (`scenes/*.toml`); every error names the
//! line and the field.

mod file;
mod footprint;
mod grasp;
mod outline;

pub use grasp::{default_grasps, BoxFace, Grasp, GraspSettings};
pub(crate) use outline::silhouette;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::kinematics::Pose;
use crate::toml_error::TomlError;

/// The shape classes the recogniser has one model for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShapeClass {
    /// An upright cylinder.
    Cylinder,
    /// A sphere.
    Sphere,
    /// A box.
    Box,
}

impl ShapeClass {
    /// The lowercase name used in files.
    pub fn name(&self) -> &'static str {
        match self {
            ShapeClass::Cylinder => "cylinder",
            ShapeClass::Sphere => "sphere",
            ShapeClass::Box => "box",
        }
    }
}

/// An object's geometry; its frame has `z` up and the origin at the centre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "lowercase")]
pub enum Shape {
    /// An upright cylinder.
    Cylinder {
        /// Radius, m.
        radius_m: f64,
        /// Height, m.
        height_m: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius, m.
        radius_m: f64,
    },
    /// A box.
    Box {
        /// Full size along the object's x, y, z, m.
        size_m: [f64; 3],
    },
}

impl Shape {
    /// The shape's class.
    pub fn class(&self) -> ShapeClass {
        match self {
            Shape::Cylinder { .. } => ShapeClass::Cylinder,
            Shape::Sphere { .. } => ShapeClass::Sphere,
            Shape::Box { .. } => ShapeClass::Box,
        }
    }

    /// Half the object's height: its centre's height above the surface it rests on.
    pub fn half_height_m(&self) -> f64 {
        match *self {
            Shape::Cylinder { height_m, .. } => height_m / 2.0,
            Shape::Sphere { radius_m } => radius_m,
            Shape::Box { size_m } => size_m[2] / 2.0,
        }
    }
}

/// A labelled object on the table.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneObject {
    /// Its label, such as `C2`.
    pub id: String,
    /// Its geometry.
    pub shape: Shape,
    /// Its pose in the world frame (resting on the table, turned about the vertical).
    pub pose: Pose,
    /// Its mass, kg.
    pub mass_kg: f64,
    /// Its grasp configurations (tool preshape poses in the object's frame).
    pub grasps: Vec<Grasp>,
}

impl SceneObject {
    /// The world pose of grasp `g`'s preshape.
    pub fn grasp_pose_world(&self, g: &Grasp) -> Pose {
        self.pose.compose(&g.pose)
    }
}

/// The table: a box whose top surface is horizontal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table {
    /// Centre of the top surface in the world, m.
    pub top_centre_m: Vector3<f64>,
    /// Size along world x and y, and thickness, m.
    pub size_m: [f64; 3],
}

/// Where the arm stands and how it starts.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmSpec {
    /// The URDF path as written in the scene file (relative to the scene file).
    pub urdf: String,
    /// The chain's base link.
    pub base_link: String,
    /// The chain's tip (tool) link.
    pub tip_link: String,
    /// Home joint positions, rad.
    pub home_q: Vec<f64>,
    /// The arm base frame in the world.
    pub mount: Pose,
    home_line: usize,
}

/// A target of a trial: one grasp of one object.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// Index of the object in the scene.
    pub object: usize,
    /// Index of the grasp in the object's grasps.
    pub grasp: usize,
    /// The label, `C2/top`.
    pub label: String,
    /// The preshape pose in the arm's base frame.
    pub pose_arm: Pose,
}

/// A scene: the arm, the table and the objects.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The scene's name.
    pub name: String,
    /// What it is for.
    pub description: String,
    /// The arm.
    pub arm: ArmSpec,
    /// The table.
    pub table: Table,
    /// The objects, in file order.
    pub objects: Vec<SceneObject>,
}

impl Scene {
    /// Reads a scene from TOML text; errors name the line and field.
    pub fn from_toml_str(text: &str) -> Result<Self, TomlError> {
        file::parse(text)
    }

    /// Checks the home pose against the arm's chain (joint count, limits).
    pub fn check_arm(&self, chain: &crate::kinematics::Chain) -> Result<(), TomlError> {
        if self.arm.home_q.len() != chain.dof() {
            return Err(TomlError::invalid(
                self.arm.home_line,
                "arm.home_deg",
                format!(
                    "the arm has {} joints ({}), the home pose gives {}",
                    chain.dof(),
                    chain.joint_names().join(", "),
                    self.arm.home_q.len()
                ),
            ));
        }
        for (i, (q, j)) in self.arm.home_q.iter().zip(&chain.joints).enumerate() {
            if !j.limits.contains(*q) {
                return Err(TomlError::invalid(
                    self.arm.home_line,
                    format!("arm.home_deg[{i}]"),
                    format!(
                        "{:.3} deg is outside joint {}'s limits [{:.3}, {:.3}] deg",
                        q.to_degrees(),
                        j.name,
                        j.limits.lower.to_degrees(),
                        j.limits.upper.to_degrees()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Every (object, grasp) target, in object then grasp order.
    pub fn targets(&self) -> Vec<Target> {
        let to_arm = self.arm.mount.inverse();
        self.objects
            .iter()
            .enumerate()
            .flat_map(|(oi, o)| {
                let to_arm = &to_arm;
                o.grasps.iter().enumerate().map(move |(gi, g)| Target {
                    object: oi,
                    grasp: gi,
                    label: format!("{}/{}", o.id, g.name),
                    pose_arm: to_arm.compose(&o.grasp_pose_world(g)),
                })
            })
            .collect()
    }

    /// The target with label `C2/top`, if any.
    pub fn target(&self, label: &str) -> Option<Target> {
        self.targets().into_iter().find(|t| t.label == label)
    }

    /// A world pose expressed in the arm's base frame.
    pub fn world_to_arm(&self, p: &Pose) -> Pose {
        self.arm.mount.inverse().compose(p)
    }
}
