//! `intent-teleop kin` prints the tool pose and both Jacobians as JSON equal to the library's
//! (and so to roboticstoolbox's), and exits non-zero with a message naming the problem for a
//! missing link, a wrong number of joints, a non-finite value or a URDF that does not parse.

mod common;

use std::process::Command;

fn kin(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_intent-teleop"))
        .arg("kin")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn fk_and_jacobian_print_the_reference_values() {
    let fx = common::json("tests/fixtures/kinematics/wmra7_mdh.json");
    let sample = &fx["samples"][5];
    let q: Vec<String> = common::f64s(&sample["q"])
        .iter()
        .map(|v| format!("{v}"))
        .collect();
    let q_arg = format!("--q={}", q.join(","));
    for source in [
        vec!["--dh"],
        vec![
            "--urdf",
            "scenes/robots/wmra7.urdf",
            "--base",
            "base_link",
            "--tip",
            "tool",
        ],
    ] {
        for cmd in ["fk", "jacobian"] {
            let mut args = vec![cmd];
            args.extend(&source);
            args.push(&q_arg);
            let (code, stdout, stderr) = kin(&args);
            assert_eq!(code, 0, "{stderr}");
            let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
            for key in ["T", "J0", "Je"] {
                let got: Vec<Vec<f64>> = v[key]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(common::f64s)
                    .collect();
                let want: Vec<Vec<f64>> = sample[key]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(common::f64s)
                    .collect();
                assert_eq!(got.len(), want.len(), "{key} rows");
                for (gr, wr) in got.iter().zip(&want) {
                    assert_eq!(gr.len(), wr.len());
                    for (g, w) in gr.iter().zip(wr) {
                        assert!((g - w).abs() < 1e-9, "{cmd} {source:?} {key}: {g} vs {w}");
                    }
                }
            }
        }
    }
}

#[test]
fn errors_name_the_problem_and_exit_non_zero() {
    let urdf = "scenes/robots/wmra7.urdf";
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "fk",
                "--urdf",
                urdf,
                "--base",
                "base_link",
                "--tip",
                "hand",
                "--q=0,0,0,0,0,0,0",
            ],
            "no link named `hand`",
        ),
        (
            vec!["fk", "--dh", "--q=0,0,0"],
            "expected 7 joint values, got 3",
        ),
        (
            vec!["jacobian", "--dh", "--q=0,0,NaN,0,0,0,0"],
            "joint position 2 is not finite",
        ),
        (vec!["fk", "--dh", "--q=0,0,inf,0,0,0,0"], "not finite"),
        (
            vec![
                "fk",
                "--urdf",
                "tests/fixtures/kinematics/kuka_iiwa_fk.json",
                "--base",
                "a",
                "--tip",
                "b",
                "--q=0",
            ],
            "kuka_iiwa_fk.json",
        ),
        (
            vec![
                "fk",
                "--urdf",
                "no/such.urdf",
                "--base",
                "a",
                "--tip",
                "b",
                "--q=0",
            ],
            "no/such.urdf",
        ),
        (vec!["fk", "--q=0"], "--dh"),
    ];
    for (args, needle) in cases {
        let (code, stdout, stderr) = kin(&args);
        assert_ne!(code, 0, "{args:?} succeeded");
        assert!(stdout.is_empty(), "{args:?} printed a result: {stdout}");
        assert!(
            stderr.contains(needle),
            "{args:?}: `{stderr}` does not mention `{needle}`"
        );
    }
    // A URDF that does not parse names the file and says so.
    let (code, _, stderr) = kin(&[
        "fk",
        "--urdf",
        "tests/fixtures/kinematics/kuka_iiwa_fk.json",
        "--base",
        "a",
        "--tip",
        "b",
        "--q=0",
    ]);
    assert_eq!(code, 1);
    assert!(stderr.contains("does not parse"), "{stderr}");
}

#[test]
fn urdf_command_prints_the_shipped_file() {
    let (code, stdout, _) = kin(&["urdf"]);
    assert_eq!(code, 0);
    assert_eq!(
        stdout,
        std::fs::read_to_string(common::path("scenes/robots/wmra7.urdf")).unwrap()
    );
}

/// The modified-DH (Craig) forward kinematics of the fixture's table, computed here: every
/// frame's pose in the base frame, `T(i-1, i) = RotX(alpha) TransX(a) RotZ(q) TransZ(d)`.
fn mdh_frames(fx: &serde_json::Value, q: &[f64]) -> Vec<nalgebra::Matrix4<f64>> {
    let (alpha, a, d) = (
        common::f64s(&fx["alpha_rad"]),
        common::f64s(&fx["a_m"]),
        common::f64s(&fx["d_m"]),
    );
    let mut t = nalgebra::Matrix4::identity();
    let mut frames = Vec::new();
    for i in 0..q.len() {
        let (sa, ca) = alpha[i].sin_cos();
        let (st, ct) = q[i].sin_cos();
        #[rustfmt::skip]
        let link = nalgebra::Matrix4::new(
            ct, -st, 0.0, a[i],
            st * ca, ct * ca, -sa, -sa * d[i],
            st * sa, ct * sa, ca, ca * d[i],
            0.0, 0.0, 0.0, 1.0,
        );
        t *= link;
        frames.push(t);
    }
    frames
}

#[test]
fn joint_values_may_start_with_a_minus() {
    let (code, stdout, stderr) = kin(&["jacobian", "--dh", "--q", "-0.1,0.2,0,1.2,0,0.5,0"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let matrix = |key: &str| -> Vec<Vec<f64>> {
        v[key]
            .as_array()
            .unwrap()
            .iter()
            .map(common::f64s)
            .collect()
    };

    // The same numbers by hand: the tool pose, then each revolute joint's column
    // [z_i x (p_tool - p_i); z_i] in the base frame, and rotated into the tool frame.
    let fx = common::json("tests/fixtures/kinematics/wmra7_mdh.json");
    let frames = mdh_frames(&fx, &[-0.1, 0.2, 0.0, 1.2, 0.0, 0.5, 0.0]);
    let tool = frames[frames.len() - 1];
    let p_tool = tool.fixed_view::<3, 1>(0, 3).into_owned();
    let r_tool = tool.fixed_view::<3, 3>(0, 0).into_owned();
    let mut j0 = vec![vec![0.0; frames.len()]; 6];
    let mut je = vec![vec![0.0; frames.len()]; 6];
    for (i, f) in frames.iter().enumerate() {
        let z = f.fixed_view::<3, 1>(0, 2).into_owned();
        let p = f.fixed_view::<3, 1>(0, 3).into_owned();
        let lin = z.cross(&(p_tool - p));
        let (lin_e, z_e) = (r_tool.transpose() * lin, r_tool.transpose() * z);
        for k in 0..3 {
            j0[k][i] = lin[k];
            j0[k + 3][i] = z[k];
            je[k][i] = lin_e[k];
            je[k + 3][i] = z_e[k];
        }
    }
    let t: Vec<Vec<f64>> = (0..4)
        .map(|r| (0..4).map(|c| tool[(r, c)]).collect())
        .collect();
    for (key, want) in [("T", t), ("J0", j0), ("Je", je)] {
        let got = matrix(key);
        assert_eq!(got.len(), want.len(), "{key} rows");
        for (gr, wr) in got.iter().zip(&want) {
            assert_eq!(gr.len(), wr.len(), "{key} columns");
            for (g, w) in gr.iter().zip(wr) {
                assert!((g - w).abs() < 1e-12, "{key}: {g} vs {w}");
            }
        }
    }
}
