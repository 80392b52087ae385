//! The scene file format (TOML) and its validation.

use std::collections::BTreeMap;

use nalgebra::{Rotation3, Vector2, Vector3};
use serde::Deserialize;
use toml::Spanned;

use super::footprint::Footprint;
use super::grasp::{default_grasps, Grasp, GraspSettings};
use super::{ArmSpec, Scene, SceneObject, Shape, Table};
use crate::kinematics::Pose;
use crate::toml_error::{line_of, TomlError};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    name: String,
    #[serde(default)]
    description: String,
    arm: RawArm,
    table: RawTable,
    #[serde(default)]
    grasps: GraspSettings,
    objects: Vec<RawObject>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawArm {
    urdf: String,
    base_link: String,
    tip_link: String,
    home_deg: Spanned<Vec<f64>>,
    #[serde(default)]
    mount: RawMount,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMount {
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy_deg: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTable {
    /// Centre of the top surface, world x and y, m.
    centre: Spanned<[f64; 2]>,
    /// Height of the top surface, m.
    height: Spanned<f64>,
    /// Size along x, y, and thickness, m.
    size: Spanned<[f64; 3]>,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "lowercase")]
enum RawShape {
    Cylinder,
    Sphere,
    Box,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObject {
    id: Spanned<String>,
    shape: Spanned<RawShape>,
    radius: Option<Spanned<f64>>,
    height: Option<Spanned<f64>>,
    size: Option<Spanned<[f64; 3]>>,
    /// World x and y of the object's centre, m (it rests on the table).
    position: Spanned<[f64; 2]>,
    #[serde(default)]
    yaw_deg: f64,
    mass: Spanned<f64>,
    grasps: Option<Spanned<Vec<RawGrasp>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGrasp {
    name: String,
    position: [f64; 3],
    approach: [f64; 3],
    jaw: [f64; 3],
}

struct Lines<'a>(&'a str);

impl Lines<'_> {
    fn line(&self, offset: usize) -> usize {
        line_of(self.0, offset)
    }
    fn of<T>(&self, s: &Spanned<T>) -> usize {
        self.line(s.span().start)
    }
}

fn invalid(line: usize, field: impl Into<String>, message: impl Into<String>) -> TomlError {
    TomlError::invalid(line, field, message)
}

fn positive(lines: &Lines, v: &Spanned<f64>, field: String) -> Result<f64, TomlError> {
    let x = *v.get_ref();
    if x > 0.0 && x.is_finite() {
        Ok(x)
    } else {
        Err(invalid(
            lines.of(v),
            field,
            format!("must be a finite number above zero, got {x}"),
        ))
    }
}

fn finite_all(line: usize, field: &str, v: &[f64]) -> Result<(), TomlError> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(x) => Err(invalid(line, field, format!("{x} is not a finite number"))),
        None => Ok(()),
    }
}

pub(super) fn parse(text: &str) -> Result<Scene, TomlError> {
    let lines = Lines(text);
    let raw: RawScene = toml::from_str(text).map_err(|e| TomlError::parse(text, &e))?;

    // The arm.
    let home_line = lines.of(&raw.arm.home_deg);
    finite_all(home_line, "arm.home_deg", raw.arm.home_deg.get_ref())?;
    let m = &raw.arm.mount;
    let mount = Pose::new(
        Rotation3::from_euler_angles(
            m.rpy_deg[0].to_radians(),
            m.rpy_deg[1].to_radians(),
            m.rpy_deg[2].to_radians(),
        ),
        Vector3::from(m.xyz),
    );
    if !mount.is_finite() {
        return Err(invalid(1, "arm.mount", "not finite"));
    }
    let arm = ArmSpec {
        urdf: raw.arm.urdf.clone(),
        base_link: raw.arm.base_link.clone(),
        tip_link: raw.arm.tip_link.clone(),
        home_q: raw
            .arm
            .home_deg
            .get_ref()
            .iter()
            .map(|d| d.to_radians())
            .collect(),
        mount,
        home_line,
    };

    // The table.
    let t = &raw.table;
    let size = *t.size.get_ref();
    for (i, s) in size.iter().enumerate() {
        if !(*s > 0.0 && s.is_finite()) {
            return Err(invalid(
                lines.of(&t.size),
                format!("table.size[{i}]"),
                format!("must be a finite number above zero, got {s}"),
            ));
        }
    }
    finite_all(lines.of(&t.centre), "table.centre", t.centre.get_ref())?;
    finite_all(lines.of(&t.height), "table.height", &[*t.height.get_ref()])?;
    let centre = *t.centre.get_ref();
    let table = Table {
        top_centre_m: Vector3::new(centre[0], centre[1], *t.height.get_ref()),
        size_m: size,
    };
    let lo = Vector2::new(centre[0] - size[0] / 2.0, centre[1] - size[1] / 2.0);
    let hi = Vector2::new(centre[0] + size[0] / 2.0, centre[1] + size[1] / 2.0);

    // Grasp settings.
    if !(raw.grasps.standoff_m >= 0.0 && raw.grasps.standoff_m.is_finite()) {
        return Err(invalid(
            1,
            "grasps.standoff_m",
            format!(
                "must be a finite number, zero or above, got {}",
                raw.grasps.standoff_m
            ),
        ));
    }

    // The objects.
    if raw.objects.is_empty() {
        return Err(invalid(
            lines.line(text.len()),
            "objects",
            "the scene has no objects",
        ));
    }
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut objects = Vec::new();
    let mut footprints = Vec::new();
    for (i, o) in raw.objects.iter().enumerate() {
        let field = |f: &str| format!("objects[{i}].{f}");
        let id = o.id.get_ref().trim().to_string();
        let id_line = lines.of(&o.id);
        if id.is_empty() || id.contains('/') || id.contains(',') {
            return Err(invalid(
                id_line,
                field("id"),
                format!("`{id}` is not a label (letters and digits, such as C2)"),
            ));
        }
        if let Some(first) = seen.insert(id.clone(), id_line) {
            return Err(invalid(
                id_line,
                field("id"),
                format!("`{id}` is already the id of the object on line {first}"),
            ));
        }
        let kind = *o.shape.get_ref();
        // A field given (on `line`) that the shape has no use for.
        let needs = |name: &str, given_on: Option<usize>| -> Result<(), TomlError> {
            match given_on {
                Some(line) => Err(invalid(
                    line,
                    field(name),
                    format!("does not apply to a {kind:?}").to_lowercase(),
                )),
                None => Ok(()),
            }
        };
        let shape_line = lines.of(&o.shape);
        let require = |v: &Option<Spanned<f64>>, name: &str| -> Result<f64, TomlError> {
            match v {
                Some(v) => positive(&lines, v, field(name)),
                None => Err(invalid(
                    shape_line,
                    field(name),
                    format!("a {} needs a {name}", format!("{kind:?}").to_lowercase()),
                )),
            }
        };
        let shape = match kind {
            RawShape::Cylinder => {
                needs("size", o.size.as_ref().map(|s| lines.of(s)))?;
                Shape::Cylinder {
                    radius_m: require(&o.radius, "radius")?,
                    height_m: require(&o.height, "height")?,
                }
            }
            RawShape::Sphere => {
                needs("size", o.size.as_ref().map(|s| lines.of(s)))?;
                needs("height", o.height.as_ref().map(|s| lines.of(s)))?;
                Shape::Sphere {
                    radius_m: require(&o.radius, "radius")?,
                }
            }
            RawShape::Box => {
                needs("radius", o.radius.as_ref().map(|s| lines.of(s)))?;
                needs("height", o.height.as_ref().map(|s| lines.of(s)))?;
                let size = o.size.as_ref().ok_or_else(|| {
                    invalid(shape_line, field("size"), "a box needs a size = [x, y, z]")
                })?;
                let s = *size.get_ref();
                for (k, v) in s.iter().enumerate() {
                    if !(*v > 0.0 && v.is_finite()) {
                        return Err(invalid(
                            lines.of(size),
                            format!("objects[{i}].size[{k}]"),
                            format!("must be a finite number above zero, got {v}"),
                        ));
                    }
                }
                Shape::Box { size_m: s }
            }
        };
        let mass_kg = positive(&lines, &o.mass, field("mass"))?;
        let pos_line = lines.of(&o.position);
        let [x, y] = *o.position.get_ref();
        finite_all(pos_line, &field("position"), &[x, y, o.yaw_deg])?;
        let yaw = o.yaw_deg.to_radians();
        let footprint = match shape {
            Shape::Cylinder { radius_m, .. } | Shape::Sphere { radius_m } => Footprint::Disc {
                centre: Vector2::new(x, y),
                radius: radius_m,
            },
            Shape::Box { size_m } => Footprint::Rect {
                centre: Vector2::new(x, y),
                half: Vector2::new(size_m[0] / 2.0, size_m[1] / 2.0),
                yaw,
            },
        };
        if !footprint.inside(lo, hi) {
            return Err(invalid(
                pos_line,
                field("position"),
                format!(
                    "`{id}` at ({x}, {y}) is not wholly on the table (x {} to {}, y {} to {})",
                    lo.x, hi.x, lo.y, hi.y
                ),
            ));
        }
        for (j, other) in footprints.iter().enumerate() {
            if footprint.overlaps(other) {
                let other_id: &SceneObject = &objects[j];
                return Err(invalid(
                    pos_line,
                    field("position"),
                    format!("`{id}` overlaps `{}`", other_id.id),
                ));
            }
        }
        let pose = Pose::new(
            Rotation3::from_axis_angle(&Vector3::z_axis(), yaw),
            Vector3::new(x, y, table.top_centre_m.z + shape.half_height_m()),
        );
        let grasps = match &o.grasps {
            None => default_grasps(&shape, &raw.grasps),
            Some(list) => {
                let line = lines.of(list);
                let mut gs = Vec::new();
                for (k, g) in list.get_ref().iter().enumerate() {
                    finite_all(
                        line,
                        &format!("objects[{i}].grasps[{k}]"),
                        &[g.position, g.approach, g.jaw].concat(),
                    )?;
                    let grasp = Grasp::from_axes(
                        g.name.clone(),
                        Vector3::from(g.position),
                        Vector3::from(g.approach),
                        Vector3::from(g.jaw),
                    )
                    .ok_or_else(|| {
                        invalid(
                            line,
                            format!("objects[{i}].grasps[{k}]"),
                            "approach must be non-zero and jaw not parallel to it",
                        )
                    })?;
                    if gs.iter().any(|h: &Grasp| h.name == grasp.name)
                        || grasp.name.is_empty()
                        || grasp.name.contains('/')
                    {
                        return Err(invalid(
                            line,
                            format!("objects[{i}].grasps[{k}].name"),
                            format!("`{}` is empty, has a `/`, or is used twice", grasp.name),
                        ));
                    }
                    gs.push(grasp);
                }
                if gs.is_empty() {
                    return Err(invalid(
                        line,
                        field("grasps"),
                        "an object needs at least one grasp",
                    ));
                }
                gs
            }
        };
        footprints.push(footprint);
        objects.push(SceneObject {
            id,
            shape,
            pose,
            mass_kg,
            grasps,
        });
    }
    Ok(Scene {
        name: raw.name,
        description: raw.description,
        arm,
        table,
        objects,
    })
}
