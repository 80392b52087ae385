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
