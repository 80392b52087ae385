//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use intent_teleop::kinematics::Pose;
use nalgebra::{Matrix4, Matrix6xX};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt as _, SeedableRng};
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

/// A list of rows of numbers.
pub fn rows(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().expect("rows").iter().map(f64s).collect()
}

/// The evaluation cases of an HMM fixture file: the items of a top-level array, or the one
/// object.
pub fn hmm_cases(rel: &str) -> Vec<Value> {
    match json(rel) {
        Value::Array(cases) => cases,
        case => vec![case],
    }
}

/// Every HMM fixture file with evaluation cases.
pub const HMM_FIXTURES: [&str; 4] = [
    "tests/fixtures/hmm/categorical_random.json",
    "tests/fixtures/hmm/exponential_random.json",
    "tests/fixtures/hmm/healthy_fever.json",
    "tests/fixtures/hmm/baum_welch_categorical.json",
];

/// A categorical model from a fixture's `model` object.
pub fn categorical_hmm(
    model: &Value,
) -> intent_teleop::intent::Hmm<intent_teleop::intent::Categorical> {
    let emission =
        intent_teleop::intent::Categorical::new(&rows(&model["emissionprob"])).expect("emission");
    intent_teleop::intent::Hmm::new(
        &f64s(&model["startprob"]),
        &rows(&model["transmat"]),
        emission,
    )
    .expect("model")
}

/// An exponential model from a fixture's `model` object.
pub fn exponential_hmm(
    model: &Value,
) -> intent_teleop::intent::Hmm<intent_teleop::intent::Exponential> {
    let emission = intent_teleop::intent::Exponential::new(&rows(&model["rates"])).expect("rates");
    intent_teleop::intent::Hmm::new(
        &f64s(&model["startprob"]),
        &rows(&model["transmat"]),
        emission,
    )
    .expect("model")
}

/// A categorical sequence (symbol indices).
pub fn symbols(v: &Value) -> Vec<usize> {
    v.as_array()
        .expect("sequence")
        .iter()
        .map(|x| x.as_u64().expect("symbol") as usize)
        .collect()
}

/// Largest absolute difference between two equally shaped matrices.
pub fn max_abs_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len(), "row count");
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            assert_eq!(x.len(), y.len(), "column count");
            x.iter()
                .zip(y)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// Runs the program with `args` from the package root: (exit code, stdout, stderr).
pub fn run_cli(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_intent-teleop"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the program runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Writes `text` to a scratch file for one test and returns its path.
pub fn scratch_file(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("intent-teleop-tests");
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let path = dir.join(name);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).expect("scratch folder");
    }
    std::fs::write(&path, text).expect("scratch file");
    path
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

pub mod closed_loop;
pub mod ros2;

/// A scene with one cylinder (grasps top, side-60, side0, side+60) and one sphere (top, side),
/// in that order (`tests/fixtures/scenes/cylinder-sphere.toml`).
pub const CYLINDER_SPHERE_SCENE: &str = include_str!("../fixtures/scenes/cylinder-sphere.toml");

/// The cylinder-and-sphere scene.
pub fn cylinder_sphere_scene() -> intent_teleop::scene::Scene {
    intent_teleop::scene::Scene::from_toml_str(CYLINDER_SPHERE_SCENE)
        .expect("the test scene parses")
}

/// A model bank for the cylinder-and-sphere scene in which every state `s` of a shape with `K`
/// grasps has rate `own` on every translation dimension and on its own rotation dimension
/// (`K + s`), and rate `other` on the other rotation dimensions: an object's grasps lie close
/// together seen from the tool, so all its translation deviations are small together.
pub fn sticky_bank(own: f64, other: f64) -> intent_teleop::intent::ModelBank {
    use intent_teleop::intent::{FeatureConfig, ModelBank, ShapeModel};
    use intent_teleop::scene::ShapeClass;
    let config = FeatureConfig::default();
    let mut shapes = std::collections::BTreeMap::new();
    for (class, names) in [
        (
            ShapeClass::Cylinder,
            vec!["top", "side-60", "side0", "side+60"],
        ),
        (ShapeClass::Sphere, vec!["top", "side"]),
    ] {
        let k = names.len();
        let rates: Vec<Vec<f64>> = (0..k)
            .map(|s| {
                (0..2 * k)
                    .map(|d| if d < k || d == k + s { own } else { other })
                    .collect()
            })
            .collect();
        let transmat = intent_teleop::intent::sticky_transmat(k, 0.95).unwrap();
        let model = ShapeModel::new(
            class,
            names.into_iter().map(String::from).collect(),
            &vec![1.0 / k as f64; k],
            &transmat,
            &rates,
            config.map,
        )
        .unwrap();
        shapes.insert(class, model);
    }
    ModelBank::new(
        config,
        shapes,
        serde_json::json!({"made_by": "tests/common"}),
    )
    .unwrap()
}

/// Inverse-CDF draw from `rate exp(-rate x) / (1 - exp(-rate upper))` on `[0, upper]`.
#[allow(dead_code)]
pub fn truncated_exponential_draw(rng: &mut impl rand::Rng, rate: f64, upper: f64) -> f64 {
    let u: f64 = rng.random();
    (-(u * (-rate * upper).exp_m1()).ln_1p() / rate).clamp(0.0, upper)
}

/// The default scene, its arm's URDF and the arm's chain.
pub fn default_scene() -> (
    intent_teleop::scene::Scene,
    String,
    intent_teleop::kinematics::Chain,
) {
    let text = std::fs::read_to_string(path("scenes/default.toml")).unwrap();
    let scene = intent_teleop::scene::Scene::from_toml_str(&text).unwrap();
    let urdf = std::fs::read_to_string(path("scenes/robots/wmra7.urdf")).unwrap();
    let chain =
        intent_teleop::kinematics::Chain::from_urdf_str(&urdf, "base_link", "tool").unwrap();
    (scene, urdf, chain)
}

/// The default scene with its table and objects moved far out of the arm's way.
pub fn open_space() -> (
    intent_teleop::scene::Scene,
    String,
    intent_teleop::kinematics::Chain,
) {
    let text = std::fs::read_to_string(path("scenes/default.toml")).unwrap();
    let (table, first) = ("centre = [0.648, 0.002]", "position = [0.734, -0.15]");
    assert!(text.contains(table) && text.contains(first));
    let text = text
        .replace(table, "centre = [3.0, 3.0]")
        .replace(first, "position = [3.0, 3.0]");
    // Keep only the first object (now far away).
    let keep: String = text
        .split("[[objects]]")
        .take(2)
        .collect::<Vec<_>>()
        .join("[[objects]]");
    let scene = intent_teleop::scene::Scene::from_toml_str(&keep).unwrap();
    let (_, urdf, chain) = default_scene();
    (scene, urdf, chain)
}

/// The gripper driven from C1's side preshape 20 cm along its approach, 1 mm each 10 ms (the
/// jaws pass either side of C1 and the palm meets it): how far C1 moved, m, and on how many
/// physics steps its contact was reported.
pub fn push_c1(
    world: &mut intent_teleop::sim::SimWorld,
    scene: &intent_teleop::scene::Scene,
    chain: &intent_teleop::kinematics::Chain,
) -> (f64, usize) {
    use intent_teleop::sim::check::{approach, ReachSettings};
    let c1 = scene.target("C1/side0").unwrap();
    // Preshape first, in kinematics only.
    let s = ReachSettings::default();
    let (q_pre, pe, _) = approach(chain, &scene.arm.home_q, &c1.pose_arm, &s);
    assert!(pe < 1e-3);
    world.set_joint_positions(&q_pre).unwrap();
    let a = c1.pose_arm.rotation * nalgebra::Vector3::z();
    let mut q = q_pre.clone();
    let mut touched = 0;
    for i in 1..=200 {
        let goal = Pose::new(
            c1.pose_arm.rotation,
            c1.pose_arm.translation + a * (0.001 * i as f64),
        );
        let (next, _, _) = approach(chain, &q, &goal, &ReachSettings { max_ticks: 50, ..s });
        let qd: Vec<f64> = next.iter().zip(&q).map(|(n, o)| (n - o) / 0.01).collect();
        q = next;
        for _ in 0..10 {
            world.set_joint_targets(&q, &qd).unwrap();
            world.step();
            touched += world.contacts().objects_touched.contains(&0) as usize;
        }
    }
    (world.object_displacements_m()[0], touched)
}

/// Joint 6 (5 to 90 degrees) aimed 0.5 rad past each end in turn, the other joints at home:
/// slowly, with a moving target, and at once, with a step. The most it went past an end, rad,
/// `[slowly, at once]`.
pub fn aim_joint_6_past_its_limits(
    world: &mut intent_teleop::sim::SimWorld,
    scene: &intent_teleop::scene::Scene,
    chain: &intent_teleop::kinematics::Chain,
) -> [f64; 2] {
    let home = scene.arm.home_q.clone();
    let zero = vec![0.0; 7];
    let j = 5;
    let (lower, upper) = (chain.joints[j].limits.lower, chain.joints[j].limits.upper);
    let mut worst = [0.0_f64; 2];
    for (end, past) in [(upper, upper + 0.5), (lower, lower - 0.5)] {
        let start = world.joint_positions()[j];
        for k in 1..=3000 {
            let mut q = home.clone();
            q[j] = start + (past - start) * (k as f64 / 2000.0).min(1.0);
            world.set_joint_targets(&q, &zero).unwrap();
            world.step();
            worst[0] = worst[0].max((world.joint_positions()[j] - end) * (past - end).signum());
        }
        let mut q = home.clone();
        q[j] = (lower + upper) / 2.0;
        world.set_joint_positions(&q).unwrap();
        q[j] = past;
        for _ in 0..1000 {
            world.set_joint_targets(&q, &zero).unwrap();
            world.step();
            worst[1] = worst[1].max((world.joint_positions()[j] - end) * (past - end).signum());
        }
    }
    worst
}
