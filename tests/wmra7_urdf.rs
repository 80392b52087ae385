//! The shipped `scenes/robots/wmra7.urdf` is exactly what the generator writes from the DH
//! table, its FK equals the DH matrices' to 1e-12 over many random joint vectors, and it carries
//! the limits, the gripper, collision shapes and plausible inertias the physics world needs.

mod common;

use intent_teleop::kinematics::{urdf_gen, Chain, DhTable, JointKind};
use rand::RngExt;

fn shipped() -> String {
    std::fs::read_to_string(common::path("scenes/robots/wmra7.urdf")).unwrap()
}

#[test]
fn committed_file_is_the_generator_output() {
    assert_eq!(
        shipped(),
        urdf_gen::wmra7_urdf(),
        "regenerate with `cargo run --release -- kin urdf > scenes/robots/wmra7.urdf`"
    );
}

#[test]
fn urdf_fk_equals_dh_fk() {
    let dh = DhTable::wmra7();
    let chain = Chain::from_urdf_str(&shipped(), "base_link", "tool").unwrap();
    assert_eq!(chain.dof(), 7);
    let mut rng = common::rng(3);
    let mut worst = 0.0_f64;
    for _ in 0..2000 {
        let q: Vec<f64> = dh
            .limits
            .iter()
            .map(|l| rng.random_range(l.lower..l.upper))
            .collect();
        let a = dh.fk(&q).unwrap();
        let b = chain.fk(&q).unwrap();
        worst = worst.max((a.to_matrix() - b.to_matrix()).abs().max());
        let frames = dh.frames(&q).unwrap();
        for (i, (_, p)) in chain
            .link_poses(&q)
            .unwrap()
            .iter()
            .skip(1)
            .take(7)
            .enumerate()
        {
            worst = worst.max((frames[i].to_matrix() - p.to_matrix()).abs().max());
        }
    }
    assert!(worst < 1e-12, "URDF and DH FK differ by {worst:e}");
}

#[test]
fn limits_speeds_and_gripper() {
    let dh = DhTable::wmra7();
    let chain = Chain::from_urdf_str(&shipped(), "base_link", "tool").unwrap();
    for (j, l) in chain.joints.iter().zip(&dh.limits) {
        assert_eq!(j.kind, JointKind::Revolute);
        assert!((j.limits.lower - l.lower).abs() < 1e-15);
        assert!((j.limits.upper - l.upper).abs() < 1e-15);
        assert_eq!(j.limits.velocity, 0.9);
    }
    for side in ["finger_left", "finger_right"] {
        let finger = Chain::from_urdf_str(&shipped(), "base_link", side).unwrap();
        assert_eq!(finger.dof(), 8);
        assert_eq!(finger.joints[7].kind, JointKind::Prismatic);
        assert!(
            finger.joints[7].limits.upper > 0.04,
            "jaws open wide enough for a 6 cm object"
        );
    }
    // Open jaws straddle the tool frame on its y axis.
    let q_open: Vec<f64> = vec![0.3, 0.5, 0.1, 1.0, 0.2, 0.8, 0.4, 0.05];
    let left = Chain::from_urdf_str(&shipped(), "base_link", "finger_left").unwrap();
    let right = Chain::from_urdf_str(&shipped(), "base_link", "finger_right").unwrap();
    let tool = chain.fk(&q_open[..7]).unwrap();
    let l = tool
        .inverse()
        .compose(&left.fk(&q_open).unwrap())
        .translation;
    let r = tool
        .inverse()
        .compose(&right.fk(&q_open).unwrap())
        .translation;
    assert!((l.y - 0.05).abs() < 1e-12 && (r.y + 0.05).abs() < 1e-12);
}

#[test]
fn every_link_has_collision_geometry_and_positive_inertia() {
    let robot = urdf_rs::read_from_string(&shipped()).unwrap();
    for link in robot.links.iter().filter(|l| l.name != "tool") {
        let m = link.inertial.mass.value;
        assert!(m > 0.0, "{} has no mass", link.name);
        let i = &link.inertial.inertia;
        assert!(i.ixx > 0.0 && i.iyy > 0.0 && i.izz > 0.0, "{}", link.name);
        // Triangle inequality of principal moments.
        assert!(i.ixx + i.iyy >= i.izz && i.iyy + i.izz >= i.ixx && i.izz + i.ixx >= i.iyy);
        if link.name != "tool" {
            assert!(
                !link.collision.is_empty(),
                "{} has no collision shape",
                link.name
            );
        }
    }
    let total: f64 = robot.links.iter().map(|l| l.inertial.mass.value).sum();
    assert!((10.0..40.0).contains(&total), "arm mass {total} kg");
}
