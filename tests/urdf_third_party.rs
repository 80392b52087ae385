//! Third-party URDFs (the KUKA iiwa and Franka Panda shipped in pybullet_data) load through the
//! same chain code, fixed joints folded and a prismatic finger included. Every link frame on the
//! chain is checked against both sets of numbers in `tests/fixtures/kinematics/*_fk.json`:
//! - `links`, a double-precision numpy chain (checked against roboticstoolbox to 1e-15 and
//!   against pybullet to 4e-7), to 1e-9;
//! - `pybullet_links`, pybullet's own link frames (`getLinkState`, float32-rounded), to 1e-6.
//!
//! Both are the largest absolute difference over the 16 entries of the 4x4 matrices.

mod common;

use intent_teleop::kinematics::{Chain, JointKind};

fn check(urdf: &str, fixture: &str) {
    let fx = common::json(fixture);
    let text = std::fs::read_to_string(common::path(urdf)).unwrap();
    let base = fx["base"].as_str().unwrap();
    let tip = fx["tip"].as_str().unwrap();
    let chain = Chain::from_urdf_str(&text, base, tip).unwrap();
    let names: Vec<&str> = fx["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(chain.joint_names(), names);
    for (joint, kind) in chain
        .joints
        .iter()
        .zip(fx["joint_types"].as_array().unwrap())
    {
        let want = match kind.as_str().unwrap() {
            "prismatic" => JointKind::Prismatic,
            _ => JointKind::Revolute,
        };
        assert_eq!(joint.kind, want, "{}", joint.name);
    }
    let mut worst = 0.0_f64;
    let mut worst_pybullet = 0.0_f64;
    let mut compared = 0;
    for s in fx["samples"].as_array().unwrap() {
        let q = common::f64s(&s["q"]);
        for (link, pose) in chain.link_poses(&q).unwrap() {
            let want = &s["links"][&link];
            assert!(!want.is_null(), "{fixture} has no frame for link {link}");
            worst = worst.max(common::pose_diff(&pose, &common::matrix4(want)));
            compared += 1;
            let pybullet = &s["pybullet_links"][&link];
            assert!(
                !pybullet.is_null(),
                "{fixture} has no pybullet frame for link {link}"
            );
            worst_pybullet =
                worst_pybullet.max(common::pose_diff(&pose, &common::matrix4(pybullet)));
        }
        let tool = chain.fk(&q).unwrap();
        worst = worst.max(common::pose_diff(&tool, &common::matrix4(&s["links"][tip])));
    }
    assert!(compared > 100);
    eprintln!(
        "{urdf}: {compared} link frames; max diff {worst:.3e} from `links`, \
         {worst_pybullet:.3e} from `pybullet_links`"
    );
    assert!(worst < 1e-9, "{urdf}: link frames differ by {worst:e}");
    assert!(
        worst_pybullet < 1e-6,
        "{urdf}: link frames differ from pybullet's by {worst_pybullet:e}"
    );
}

#[test]
fn kuka_iiwa_matches_reference() {
    check(
        "tests/fixtures/kinematics/kuka_iiwa.urdf",
        "tests/fixtures/kinematics/kuka_iiwa_fk.json",
    );
}

#[test]
fn franka_panda_with_fixed_and_prismatic_joints_matches_reference() {
    check(
        "tests/fixtures/kinematics/panda.urdf",
        "tests/fixtures/kinematics/panda_fk.json",
    );
    let text =
        std::fs::read_to_string(common::path("tests/fixtures/kinematics/panda.urdf")).unwrap();
    let chain = Chain::from_urdf_str(&text, "panda_link0", "panda_leftfinger").unwrap();
    // 7 revolute + 1 prismatic; panda_joint8 and panda_hand_joint are fixed and folded.
    assert_eq!(chain.dof(), 8);
    assert_eq!(chain.links.len(), 11);
    let lim = chain.joints[7].limits;
    assert_eq!((lim.lower, lim.upper), (0.0, 0.04));
}
