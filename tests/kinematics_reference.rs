//! FK, both Jacobians and the manipulability of the DH arm equal roboticstoolbox-python's
//! (`tests/fixtures/kinematics/wmra7_mdh.json`) to 1e-9, through the DH table, the chain built
//! from it and the shipped URDF alike.

mod common;

use intent_teleop::kinematics::{manipulability, Chain, DhTable};

fn chains() -> Vec<(&'static str, Chain)> {
    let urdf = std::fs::read_to_string(common::path("scenes/robots/wmra7.urdf")).unwrap();
    vec![
        ("dh chain", DhTable::wmra7().to_chain()),
        (
            "wmra7.urdf",
            Chain::from_urdf_str(&urdf, "base_link", "tool").unwrap(),
        ),
    ]
}

#[test]
fn table_matches_fixture_parameters() {
    let fx = common::json("tests/fixtures/kinematics/wmra7_mdh.json");
    let dh = DhTable::wmra7();
    let alpha = common::f64s(&fx["alpha_rad"]);
    let d = common::f64s(&fx["d_m"]);
    let qmin = common::f64s(&fx["qmin_rad"]);
    let qmax = common::f64s(&fx["qmax_rad"]);
    for i in 0..7 {
        assert!((dh.rows[i].alpha_rad - alpha[i]).abs() < 1e-15);
        assert!((dh.rows[i].d_m - d[i]).abs() < 1e-15);
        assert!((dh.limits[i].lower - qmin[i]).abs() < 1e-15);
        assert!((dh.limits[i].upper - qmax[i]).abs() < 1e-15);
    }
}

#[test]
fn home_pose_is_the_spec_pose() {
    let t = DhTable::wmra7().fk(&[0.0; 7]).unwrap().to_matrix();
    let want = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 1.3527],
        [0.0, -1.0, 0.0, 0.2512],
    ];
    for r in 0..3 {
        for c in 0..4 {
            assert!(
                (t[(r, c)] - want[r][c]).abs() < 1e-12,
                "T[{r}][{c}] = {}",
                t[(r, c)]
            );
        }
    }
}

#[test]
fn fk_and_jacobians_match_roboticstoolbox() {
    let fx = common::json("tests/fixtures/kinematics/wmra7_mdh.json");
    let samples = fx["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 61);
    let dh = DhTable::wmra7();
    for (name, chain) in chains() {
        let mut worst = [0.0_f64; 5];
        for s in samples {
            let q = common::f64s(&s["q"]);
            let t = common::matrix4(&s["T"]);
            let tool = chain.fk(&q).unwrap();
            worst[0] = worst[0].max(common::pose_diff(&tool, &t));
            let (_, j0) = chain.jacobian(&q).unwrap();
            worst[1] = worst[1].max((j0.clone() - common::matrix6xn(&s["J0"])).abs().max());
            let (_, je) = chain.jacobian_tool(&q).unwrap();
            worst[2] = worst[2].max((je - common::matrix6xn(&s["Je"])).abs().max());
            let m = s["manipulability"].as_f64().unwrap();
            worst[3] = worst[3].max((manipulability(&j0) - m).abs());
            // Every link frame too.
            let frames = dh.frames(&q).unwrap();
            let links = s["links"].as_array().unwrap();
            for (i, l) in links.iter().enumerate() {
                worst[4] = worst[4].max(common::pose_diff(&frames[i], &common::matrix4(l)));
            }
            let poses = chain.link_poses(&q).unwrap();
            for (i, l) in links.iter().enumerate() {
                let (link_name, p) = &poses[i + 1];
                assert_eq!(link_name, &format!("link{}", i + 1));
                worst[4] = worst[4].max(common::pose_diff(p, &common::matrix4(l)));
            }
        }
        for (what, w) in ["T", "J0", "Je", "manipulability", "links"]
            .iter()
            .zip(worst)
        {
            assert!(
                w < 1e-9,
                "{name}: {what} differs from roboticstoolbox by {w:e}"
            );
        }
    }
}
