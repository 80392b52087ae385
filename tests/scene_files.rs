//! Scene files: the default scene has at least two objects of each shape on the table with
//! their preset grasps; every grasp is a proper tool frame whose open jaws straddle the object
//! at the standoff; and each kind of bad file (unknown key, duplicate id, non-positive size,
//! overlapping objects, objects off the table, a field that does not fit the shape, a home pose
//! that does not fit the arm) is an error naming its line and field.

mod common;

use std::collections::BTreeMap;

use intent_teleop::kinematics::Chain;
use intent_teleop::scene::{Scene, Shape, ShapeClass};
use intent_teleop::toml_error::TomlError;
use nalgebra::Vector3;

fn default_text() -> String {
    std::fs::read_to_string(common::path("scenes/default.toml")).unwrap()
}

#[test]
fn default_scene_has_two_of_each_shape() {
    let scene = Scene::from_toml_str(&default_text()).unwrap();
    let mut count: BTreeMap<ShapeClass, usize> = BTreeMap::new();
    for o in &scene.objects {
        *count.entry(o.shape.class()).or_default() += 1;
        // Resting on the table.
        let bottom = o.pose.translation.z - o.shape.half_height_m();
        assert!(
            (bottom - scene.table.top_centre_m.z).abs() < 1e-12,
            "{} floats",
            o.id
        );
    }
    for class in [ShapeClass::Cylinder, ShapeClass::Sphere, ShapeClass::Box] {
        assert!(
            count.get(&class).copied().unwrap_or(0) >= 2,
            "{class:?}: {count:?}"
        );
    }
    let targets = scene.targets();
    assert_eq!(targets.len(), 18);
    assert!(scene.target("C2/top").is_some() && scene.target("P1/front").is_some());
    let urdf = std::fs::read_to_string(common::path("scenes/robots/wmra7.urdf")).unwrap();
    let chain = Chain::from_urdf_str(&urdf, &scene.arm.base_link, &scene.arm.tip_link).unwrap();
    scene.check_arm(&chain).unwrap();
}

#[test]
fn the_default_task_is_not_trivial() {
    // From home the tool is at least 0.3 m from every target and at least 45 degrees from half
    // of them or more; the objects' footprints are at least 3 cm apart.
    let text = default_text();
    let scene = Scene::from_toml_str(&text).unwrap();
    let urdf = std::fs::read_to_string(common::path("scenes/robots/wmra7.urdf")).unwrap();
    let chain = Chain::from_urdf_str(&urdf, &scene.arm.base_link, &scene.arm.tip_link).unwrap();
    let home = chain.fk(&scene.arm.home_q).unwrap();
    let targets = scene.targets();
    let (mut nearest, mut turned) = (f64::INFINITY, 0);
    for t in &targets {
        nearest = nearest.min((t.pose_arm.translation - home.translation).norm());
        let angle = (t.pose_arm.rotation * home.rotation.inverse()).angle();
        turned += (angle >= 45f64.to_radians()) as usize;
    }
    assert!(nearest >= 0.3, "a target {nearest} m from home");
    assert!(
        2 * turned >= targets.len(),
        "{turned} of {} targets turned 45 degrees",
        targets.len()
    );
    // Every footprint grown by 1.5 cm all round (a box's half sizes by 1.5 cm, which is more)
    // still overlaps no other, on a table made large enough to hold them.
    let (head, objects) = text.split_at(text.find("[[objects]]").unwrap());
    let head = head.replacen("size = [0.413, 0.553, 0.04]", "size = [2.0, 2.0, 0.04]", 1);
    assert!(head.contains("size = [2.0, 2.0, 0.04]"));
    let numbers = |v: &str| -> Vec<f64> {
        v.trim_matches(|c| c == '[' || c == ']')
            .split(',')
            .map(|x| x.trim().parse().unwrap())
            .collect()
    };
    let mut grown_objects = 0;
    let objects: Vec<String> = objects
        .lines()
        .map(|line| {
            if let Some(v) = line.strip_prefix("radius = ") {
                grown_objects += 1;
                format!("radius = {}", numbers(v)[0] + 0.015)
            } else if let Some(v) = line.strip_prefix("size = ") {
                grown_objects += 1;
                let n = numbers(v);
                format!("size = [{}, {}, {}]", n[0] + 0.03, n[1] + 0.03, n[2])
            } else {
                line.to_string()
            }
        })
        .collect();
    assert_eq!(grown_objects, scene.objects.len());
    let grown = format!("{head}{}", objects.join("\n"));
    if let Err(e) = Scene::from_toml_str(&grown) {
        panic!("footprints closer than 3 cm: {e}");
    }
}

#[test]
fn grasps_are_tool_frames_straddling_the_object() {
    let scene = Scene::from_toml_str(&default_text()).unwrap();
    let standoff = 0.04;
    let tilt = 30f64.to_radians();
    for o in &scene.objects {
        for g in &o.grasps {
            let r = g.pose.rotation.matrix();
            assert!(
                (r * r.transpose() - nalgebra::Matrix3::identity())
                    .abs()
                    .max()
                    < 1e-12
            );
            assert!((r.determinant() - 1.0).abs() < 1e-12);
            let approach = r.column(2).into_owned();
            let jaw = r.column(1).into_owned();
            let p = g.pose.translation;
            // The approach axis runs through the object's centre line, and the tool frame stands
            // `standoff` off the surface.
            let (reach, width) = match o.shape {
                Shape::Cylinder { radius_m, height_m } => {
                    if g.name == "top" {
                        (height_m / 2.0, 2.0 * radius_m)
                    } else {
                        (radius_m, 2.0 * radius_m)
                    }
                }
                Shape::Sphere { radius_m } => (radius_m, 2.0 * radius_m),
                Shape::Box { size_m } => match g.name.as_str() {
                    "top" => (size_m[2] / 2.0, size_m[0].min(size_m[1])),
                    "front" => (size_m[0] / 2.0, size_m[1]),
                    _ => (size_m[1] / 2.0, size_m[0]),
                },
            };
            let along = -p.dot(&approach);
            assert!(
                (along - (reach + standoff)).abs() < 1e-12,
                "{}/{}: {along}",
                o.id,
                g.name
            );
            assert!(
                (p + approach * along).norm() < 1e-12,
                "{}/{} approach misses the centre",
                o.id,
                g.name
            );
            // Jaws open 2 x 5 cm straddle the object across the jaw direction.
            assert!(width < 2.0 * 0.05, "{}/{} is {width} m wide", o.id, g.name);
            assert!(jaw.dot(&approach).abs() < 1e-12);
            if g.name == "top" {
                assert!((approach - (-Vector3::z())).norm() < 1e-12);
            } else {
                // Side grasps come down at the scene's tilt, jaws level.
                assert!(
                    (approach.z + tilt.sin()).abs() < 1e-12,
                    "{}/{}: {approach:?}",
                    o.id,
                    g.name
                );
                assert!(jaw.z.abs() < 1e-12);
            }
        }
    }
}

fn error(text: &str) -> (usize, String, String) {
    match Scene::from_toml_str(text) {
        Err(TomlError {
            line,
            field,
            message,
            ..
        }) => (line, field.unwrap_or_default(), message),
        Ok(_) => panic!("accepted:\n{text}"),
    }
}

fn line_of(text: &str, needle: &str, nth: usize) -> usize {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.contains(needle))
        .nth(nth)
        .map(|(i, _)| i + 1)
        .unwrap()
}

#[test]
fn bad_files_name_line_and_field() {
    let base = default_text();
    // Unknown key.
    let t = base.replacen("mass = 0.30", "mass = 0.30\ncolour = \"red\"", 1);
    let (line, _, msg) = error(&t);
    assert_eq!(line, line_of(&t, "colour", 0));
    assert!(msg.contains("colour"), "{msg}");
    // Duplicate id.
    let t = base.replacen("id = \"B1\"", "id = \"C1\"", 1);
    let (line, field, msg) = error(&t);
    assert_eq!(
        (line, field.as_str()),
        (line_of(&t, "id = \"C1\"", 1), "objects[1].id")
    );
    assert!(msg.contains("already"), "{msg}");
    // Non-positive size.
    let t = base.replacen("radius = 0.045", "radius = -0.045", 1);
    let (line, field, _) = error(&t);
    assert_eq!(
        (line, field.as_str()),
        (line_of(&t, "radius = -0.045", 0), "objects[1].radius")
    );
    let t = base.replacen("size = [0.06, 0.08, 0.10]", "size = [0.06, 0.0, 0.10]", 1);
    let (_, field, _) = error(&t);
    assert_eq!(field, "objects[2].size[1]");
    let t = base.replacen("mass = 0.25", "mass = 0", 1);
    assert_eq!(error(&t).1, "objects[1].mass");
    // Overlapping objects.
    let t = base.replacen("position = [0.734, 0.159]", "position = [0.74, -0.12]", 1);
    let (line, field, msg) = error(&t);
    assert_eq!(
        (line, field.as_str()),
        (
            line_of(&t, "position = [0.74, -0.12]", 0),
            "objects[1].position"
        )
    );
    assert!(msg.contains("overlaps `C1`"), "{msg}");
    // Off the table.
    let t = base.replacen("position = [0.562, 0.154]", "position = [0.562, 0.26]", 1);
    let (_, field, msg) = error(&t);
    assert_eq!(field, "objects[5].position");
    assert!(msg.contains("not wholly on the table"), "{msg}");
    // A field that does not fit the shape, and a missing one.
    let t = base.replacen("radius = 0.045", "radius = 0.045\nheight = 0.1", 1);
    assert_eq!(error(&t).1, "objects[1].height");
    let t = base.replacen("size = [0.06, 0.08, 0.10]\n", "", 1);
    assert_eq!(error(&t).1, "objects[2].size");
    // Unknown shape and bad TOML.
    let t = base.replacen("shape = \"sphere\"", "shape = \"cone\"", 1);
    let (line, _, msg) = error(&t);
    assert_eq!(line, line_of(&t, "cone", 0));
    assert!(msg.contains("cone") || msg.contains("variant"), "{msg}");
    let (line, _, _) = error("name = \"x\"\n[arm\n");
    assert_eq!(line, 2);
}

#[test]
fn home_pose_must_fit_the_arm() {
    let urdf = std::fs::read_to_string(common::path("scenes/robots/wmra7.urdf")).unwrap();
    let chain = Chain::from_urdf_str(&urdf, "base_link", "tool").unwrap();
    let t = default_text().replace(
        "home_deg = [86.3, 70.9, -77.8, 92.7, -50.5, 69.9, -49.8]",
        "home_deg = [86.3, 70.9, -77.8]",
    );
    let scene = Scene::from_toml_str(&t).unwrap();
    match scene.check_arm(&chain) {
        Err(TomlError {
            line,
            field: Some(field),
            message,
            ..
        }) => {
            assert_eq!(line, line_of(&t, "home_deg", 0));
            assert_eq!(field, "arm.home_deg");
            assert!(message.contains("7 joints"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    let t = default_text().replace("69.9, -49.8]", "95.0, -49.8]");
    let scene = Scene::from_toml_str(&t).unwrap();
    let err = scene.check_arm(&chain).unwrap_err().to_string();
    assert!(
        err.contains("arm.home_deg[5]") && err.contains("limits"),
        "{err}"
    );
}

#[test]
fn scene_check_passes_the_default_scene_and_fails_a_bad_one() {
    let run = |path: &std::path::Path| {
        std::process::Command::new(env!("CARGO_BIN_EXE_intent-teleop"))
            .args(["scene", "check"])
            .arg(path)
            .output()
            .unwrap()
    };
    let out = run(&common::path("scenes/default.toml"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("all 18 grasps reachable and collision-free"),
        "{stdout}"
    );
    // Each grasp's row gives the joint margin along its approach and the clearance going in.
    let row = stdout.lines().find(|l| l.starts_with("C1/top")).unwrap();
    let cells: Vec<&str> = row.split_whitespace().collect();
    let margin = cells[6].trim_end_matches('%').parse::<f64>().unwrap();
    let clearance = cells[7].parse::<f64>().unwrap();
    assert!(
        cells[5].starts_with('q') && (0.0..=100.0).contains(&margin),
        "{row}"
    );
    assert!(clearance > 0.0 && clearance < 1000.0, "{row}");
    // The same scene with a grasp of C2 from under the table.
    let dir = common::path("target/tmp");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::create_dir_all(dir.join("robots")).unwrap();
    std::fs::copy(
        common::path("scenes/robots/wmra7.urdf"),
        dir.join("robots/wmra7.urdf"),
    )
    .unwrap();
    let bad = dir.join("under.toml");
    let text = default_text().replace(
        "mass = 0.20\n",
        "mass = 0.20\ngrasps = [{ name = \"under\", position = [0.0, 0.0, -0.09], approach = [0.0, 0.0, 1.0], jaw = [0.0, 1.0, 0.0] }]\n",
    );
    assert!(text.contains("under"));
    std::fs::write(&bad, text).unwrap();
    let out = run(&bad);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    let row = stdout
        .lines()
        .find(|l| l.starts_with("C2/under"))
        .expect("a row for C2/under");
    assert!(row.contains("NO") || row.contains("table"), "{row}");
    assert!(stdout.contains("grasps fail"), "{stdout}");
    // A scene whose file names a URDF that is not there names both files.
    let lost = dir.join("lost.toml");
    std::fs::write(
        &lost,
        default_text().replace("robots/wmra7.urdf", "robots/none.urdf"),
    )
    .unwrap();
    let out = run(&lost);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr.contains("none.urdf") && stderr.contains("lost.toml"),
        "{stderr}"
    );
}
