//! The project's poses, colours, shapes and times as the Foxglove SDK's messages: stamps,
//! vectors, quaternions, poses, frame transforms, colours, scene entities and their
//! primitives, axes triads.

use foxglove::messages::{
    ArrowPrimitive, Color, CubePrimitive, CylinderPrimitive, FrameTransform, Pose as FgPose,
    Quaternion, SceneEntity, SpherePrimitive, Timestamp, Vector3 as FgVector3,
};
use nalgebra::{Rotation3, Vector3};

use super::Primitive;
use crate::intent::RecognizerKind;
use crate::kinematics::Pose;
use crate::scene::Shape;

pub(super) fn stamp(ns: u64) -> Timestamp {
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

fn fg_vector(v: &Vector3<f64>) -> FgVector3 {
    FgVector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

fn fg_quaternion(r: &Rotation3<f64>) -> Quaternion {
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(r);
    Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

pub(super) fn fg_pose(p: &Pose) -> FgPose {
    FgPose {
        position: Some(fg_vector(&p.translation)),
        orientation: Some(fg_quaternion(&p.rotation)),
    }
}

pub(super) fn transform(ns: u64, parent: &str, child: &str, p: &Pose) -> FrameTransform {
    FrameTransform {
        timestamp: Some(stamp(ns)),
        parent_frame_id: parent.into(),
        child_frame_id: child.into(),
        translation: Some(fg_vector(&p.translation)),
        rotation: Some(fg_quaternion(&p.rotation)),
    }
}

pub(super) fn colour(rgb: u32, a: f64) -> Color {
    let c = |s: u32| ((rgb >> s) & 0xff) as f64 / 255.0;
    Color {
        r: c(16),
        g: c(8),
        b: c(0),
        a,
    }
}

/// The recognisers' colours in the 3D view: the figures' (Okabe-Ito).
pub(super) fn recognizer_colour(kind: RecognizerKind) -> Color {
    match kind {
        RecognizerKind::Hmm => colour(0x0072B2, 0.8),
        RecognizerKind::MaxProjection => colour(0xE69F00, 0.8),
        RecognizerKind::Goal => colour(0xCC79A7, 0.8),
    }
}

pub(super) fn entity(ns: u64, frame: &str, id: &str) -> SceneEntity {
    SceneEntity {
        timestamp: Some(stamp(ns)),
        frame_id: frame.into(),
        id: id.into(),
        ..Default::default()
    }
}

pub(super) fn add_primitive(e: &mut SceneEntity, pose: &Pose, p: &Primitive, color: Color) {
    let pose = Some(fg_pose(pose));
    match *p {
        Primitive::Box { size_m } => e.cubes.push(CubePrimitive {
            pose,
            size: Some(FgVector3 {
                x: size_m[0],
                y: size_m[1],
                z: size_m[2],
            }),
            color: Some(color),
        }),
        Primitive::Cylinder { radius_m, length_m } => e.cylinders.push(CylinderPrimitive {
            pose,
            size: Some(FgVector3 {
                x: 2.0 * radius_m,
                y: 2.0 * radius_m,
                z: length_m,
            }),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: Some(color),
        }),
        Primitive::Sphere { radius_m } => e.spheres.push(SpherePrimitive {
            pose,
            size: Some(FgVector3 {
                x: 2.0 * radius_m,
                y: 2.0 * radius_m,
                z: 2.0 * radius_m,
            }),
            color: Some(color),
        }),
    }
}

pub(super) fn shape_primitive(shape: &Shape) -> Primitive {
    match *shape {
        Shape::Cylinder { radius_m, height_m } => Primitive::Cylinder {
            radius_m,
            length_m: height_m,
        },
        Shape::Sphere { radius_m } => Primitive::Sphere { radius_m },
        Shape::Box { size_m } => Primitive::Box { size_m },
    }
}

/// An axes triad (x red, y green, z blue) of arrows `length_m` long at `pose`.
pub(super) fn triad(e: &mut SceneEntity, pose: &Pose, length_m: f64) {
    for (axis, rgb) in [
        (Vector3::x(), 0xD55E00),
        (Vector3::y(), 0x009E73),
        (Vector3::z(), 0x0072B2),
    ] {
        // An arrow points along its pose's x axis.
        let dir = pose.rotation * axis;
        let turn = Rotation3::rotation_between(&Vector3::x(), &dir).unwrap_or_else(|| {
            Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
        });
        e.arrows.push(ArrowPrimitive {
            pose: Some(fg_pose(&Pose::new(turn, pose.translation))),
            shaft_length: 0.75 * length_m,
            shaft_diameter: 0.05 * length_m,
            head_length: 0.25 * length_m,
            head_diameter: 0.12 * length_m,
            color: Some(colour(rgb, 1.0)),
        });
    }
}
