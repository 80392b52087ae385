//! The arm's collision geometry as the 3D view draws it: every URDF link's collision shapes
//! (boxes, cylinders, spheres) in the link's frame, and the fixed place of each link that is
//! not on the kinematic chain (the gripper's fingers) on its parent.

use crate::kinematics::{Chain, Pose};

use super::VizError;

/// One collision primitive, in its link's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive {
    /// A box of these edge lengths, m.
    Box {
        /// Edge lengths along the primitive's x, y, z, m.
        size_m: [f64; 3],
    },
    /// A cylinder along its z axis.
    Cylinder {
        /// Radius, m.
        radius_m: f64,
        /// Length, m.
        length_m: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius, m.
        radius_m: f64,
    },
}

/// A link's collision shapes: each primitive with its pose in the link's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkGeometry {
    /// The URDF link's name (the frame it is drawn in).
    pub link: String,
    /// The shapes.
    pub shapes: Vec<(Pose, Primitive)>,
}

/// A link off the chain, fixed on its parent at its joint's origin (a prismatic finger at its
/// zero position).
#[derive(Debug, Clone, PartialEq)]
pub struct FixedLink {
    /// The link.
    pub link: String,
    /// Its parent link.
    pub parent: String,
    /// Its pose in the parent's frame.
    pub origin: Pose,
}

/// The arm as drawn: the chain's links (base first), their shapes, and the links off the chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmGeometry {
    /// The chain's links, base first, as [`Chain::link_poses`] names them.
    pub chain_links: Vec<String>,
    /// Every link's collision shapes (links without any are left out).
    pub links: Vec<LinkGeometry>,
    /// The links off the chain whose parent is drawn (on the chain or itself fixed).
    pub fixed: Vec<FixedLink>,
}

impl ArmGeometry {
    /// Reads the collision shapes of the URDF `text` whose chain is `chain` (at any joint
    /// position). Meshes are left out; a link off the chain hangs at its joint's origin.
    pub fn from_urdf_str(text: &str, chain: &Chain) -> Result<Self, VizError> {
        let robot = urdf_rs::read_from_string(text).map_err(|e| VizError::Urdf(e.to_string()))?;
        let chain_links: Vec<String> = chain
            .link_poses(&vec![0.0; chain.dof()])
            .map_err(|e| VizError::Urdf(e.to_string()))?
            .into_iter()
            .map(|(name, _)| name)
            .collect();
        let links = robot
            .links
            .iter()
            .map(|l| LinkGeometry {
                link: l.name.clone(),
                shapes: l
                    .collision
                    .iter()
                    .filter_map(|c| {
                        let origin = Pose::from_xyz_rpy(*c.origin.xyz, *c.origin.rpy);
                        let p = match &c.geometry {
                            urdf_rs::Geometry::Box { size } => Primitive::Box { size_m: **size },
                            urdf_rs::Geometry::Cylinder { radius, length } => Primitive::Cylinder {
                                radius_m: *radius,
                                length_m: *length,
                            },
                            urdf_rs::Geometry::Sphere { radius } => {
                                Primitive::Sphere { radius_m: *radius }
                            }
                            _ => return None,
                        };
                        Some((origin, p))
                    })
                    .collect(),
            })
            .filter(|g| !g.shapes.is_empty())
            .collect();
        // Links off the chain, in an order whose parents come first.
        let mut placed: Vec<String> = chain_links.clone();
        let mut fixed = Vec::new();
        loop {
            let before = fixed.len();
            for j in &robot.joints {
                let (parent, child) = (&j.parent.link, &j.child.link);
                if placed.contains(parent) && !placed.contains(child) {
                    fixed.push(FixedLink {
                        link: child.clone(),
                        parent: parent.clone(),
                        origin: Pose::from_xyz_rpy(*j.origin.xyz, *j.origin.rpy),
                    });
                    placed.push(child.clone());
                }
            }
            if fixed.len() == before {
                break;
            }
        }
        Ok(Self {
            chain_links,
            links,
            fixed,
        })
    }

    /// The links drawn: the chain's and the fixed ones.
    pub fn frames(&self) -> impl Iterator<Item = &str> {
        self.chain_links
            .iter()
            .map(String::as_str)
            .chain(self.fixed.iter().map(|f| f.link.as_str()))
    }
}
