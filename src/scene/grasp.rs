//! Grasp configurations: preshape poses of the tool frame in an object's frame.
//!
//! The tool frame's `z` is the approach axis and its `y` the direction in which the jaws open
//! (`x = y × z`). A preshape puts the tool frame `standoff` short of the object's surface along
//! the approach, jaws open around it, touching nothing.

use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use super::Shape;
use crate::kinematics::Pose;

/// One grasp configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    /// Its name within the object (`top`, `side-60`, `front`, ...).
    pub name: String,
    /// The tool's preshape pose in the object's frame.
    pub pose: Pose,
}

impl Grasp {
    /// A grasp from the tool position, approach direction and jaw direction in the object's
    /// frame (the jaw direction is made orthogonal to the approach).
    pub fn from_axes(
        name: impl Into<String>,
        position: Vector3<f64>,
        approach: Vector3<f64>,
        jaw: Vector3<f64>,
    ) -> Option<Self> {
        let a = approach.try_normalize(1e-12)?;
        let o = (jaw - a * jaw.dot(&a)).try_normalize(1e-9)?;
        let n = o.cross(&a);
        let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[n, o, a]));
        Some(Self {
            name: name.into(),
            pose: Pose::new(r, position),
        })
    }
}

/// How the preset grasps are laid out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GraspSettings {
    /// Distance from the object's surface to the tool frame along the approach, m.
    pub standoff_m: f64,
    /// Azimuths of the cylinder's side grasps, degrees; 0 approaches along the object's `+x`.
    pub cylinder_side_deg: Vec<f64>,
    /// Side approaches come down at this angle below the horizontal, degrees (0: level). A tilt
    /// lifts the wrist, which stands a whole hand length behind the tool frame, clear of the
    /// neighbouring objects.
    pub side_tilt_deg: f64,
    /// Which of a box's vertical faces are grasped: `front` (approach along `+x`), `left` (the
    /// tool on the `+y` side), `right` (on the `-y` side).
    pub box_faces: Vec<BoxFace>,
}

/// A box's vertical face, as seen from an arm on its `-x` side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BoxFace {
    /// The `-x` face: approach along `+x`.
    Front,
    /// The `+y` face: approach along `-y`.
    Left,
    /// The `-y` face: approach along `+y`.
    Right,
}

impl Default for GraspSettings {
    fn default() -> Self {
        Self {
            standoff_m: 0.04,
            cylinder_side_deg: vec![-60.0, 0.0, 60.0],
            side_tilt_deg: 0.0,
            box_faces: vec![BoxFace::Front, BoxFace::Left, BoxFace::Right],
        }
    }
}

fn side_name(deg: f64) -> String {
    if deg == 0.0 {
        "side0".into()
    } else {
        format!("side{deg:+}")
    }
}

/// The preset grasps of a shape: cylinder top and sides at several azimuths; sphere top and
/// side; box top and its front, left and right faces.
pub fn default_grasps(shape: &Shape, settings: &GraspSettings) -> Vec<Grasp> {
    let s = settings.standoff_m;
    let down = -Vector3::z();
    let top = |h: f64, jaw: Vector3<f64>| {
        Grasp::from_axes("top", Vector3::new(0.0, 0.0, h + s), down, jaw)
    };
    let (st, ct) = settings.side_tilt_deg.to_radians().sin_cos();
    let side = |name: String, deg: f64, reach: f64| {
        let (sn, cs) = deg.to_radians().sin_cos();
        let level = Vector3::new(cs, sn, 0.0);
        let u = level * ct - Vector3::z() * st;
        Grasp::from_axes(name, -u * (reach + s), u, Vector3::z().cross(&level))
    };
    let grasps = match *shape {
        Shape::Cylinder { radius_m, height_m } => {
            let mut g = vec![top(height_m / 2.0, Vector3::y())];
            for &deg in &settings.cylinder_side_deg {
                g.push(side(side_name(deg), deg, radius_m));
            }
            g
        }
        Shape::Sphere { radius_m } => vec![
            top(radius_m, Vector3::y()),
            side("side".into(), 0.0, radius_m),
        ],
        Shape::Box { size_m: [a, b, c] } => {
            // From the top the jaws straddle the narrower side.
            let jaw = if a <= b { Vector3::x() } else { Vector3::y() };
            let mut g = vec![top(c / 2.0, jaw)];
            for face in &settings.box_faces {
                g.push(match face {
                    BoxFace::Front => side("front".into(), 0.0, a / 2.0),
                    BoxFace::Left => side("left".into(), -90.0, b / 2.0),
                    BoxFace::Right => side("right".into(), 90.0, b / 2.0),
                });
            }
            g
        }
    };
    grasps.into_iter().flatten().collect()
}
