//! `intent-teleop stream convert` writes any readable stream as the native pose CSV whose poses
//! equal the shipped pose CSV (from the MCAP pose topic and from the joint CSV through the
//! URDF, to 1e-6) and which reads back identical to its source; `stream inspect` reports the
//! format, samples, rate, jitter, gaps, clutch, ranges and warnings; errors name the file and
//! exit with 1.

mod common;

use std::path::PathBuf;
use std::process::Command;

use intent_teleop::kinematics::{orientation_error_rad, position_error_m};
use intent_teleop::operator::streams::{read_pose_csv, ReadOptions, RecordedStream};

fn stream(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_intent-teleop"))
        .arg("stream")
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

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_stream");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn read(path: &std::path::Path) -> RecordedStream {
    read_pose_csv(std::fs::File::open(path).unwrap(), &ReadOptions::default()).unwrap()
}

fn shipped() -> RecordedStream {
    read(&common::path(common::POSE_CSV))
}

fn assert_same_poses(a: &RecordedStream, b: &RecordedStream, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    for (k, (x, y)) in a.samples.iter().zip(&b.samples).enumerate() {
        assert_eq!(x.t_s, y.t_s, "{what}: sample {k}");
        assert_eq!(x.buttons, y.buttons, "{what}: sample {k}");
        assert!(
            position_error_m(&x.pose, &y.pose) < 1e-6,
            "{what}: sample {k}"
        );
        assert!(
            orientation_error_rad(&x.pose, &y.pose) < 1e-6,
            "{what}: sample {k}"
        );
    }
}

#[test]
fn convert_mcap_pose_topic_gives_the_shipped_poses() {
    let out = tmp("from_mcap.csv");
    let (code, stdout, stderr) = stream(&[
        "convert",
        common::MCAP,
        "--topic",
        "/phantom/pose",
        "--to",
        "pose-csv",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("wrote 2743 samples"), "{stdout}");
    let converted = read(&out);
    assert_same_poses(&converted, &shipped(), "mcap pose topic");
    // The PoseStamped quaternions are written as stored: the same numbers as the shipped CSV.
    assert_eq!(converted.samples, shipped().samples);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with("t,x,y,z,qx,qy,qz,qw,button\n0.0,"),
        "{}",
        &text[..80]
    );
}

#[test]
fn convert_joint_csv_through_the_urdf_gives_the_shipped_poses() {
    let out = tmp("from_joints.csv");
    let (code, _, stderr) = stream(&[
        "convert",
        common::JOINT_CSV,
        "--urdf",
        "data/recordings/geomagic.urdf",
        "--base",
        "base",
        "--tip",
        "stylus",
        "--to",
        "pose-csv",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let converted = read(&out);
    assert_same_poses(&converted, &shipped(), "joint csv");
    // qw >= 0 in every written row.
    let text = std::fs::read_to_string(&out).unwrap();
    for row in text.lines().skip(1) {
        let qw: f64 = row.split(',').nth(7).unwrap().parse().unwrap();
        assert!(qw >= 0.0, "{row}");
    }
}

#[test]
fn convert_mcap_joint_states_gives_the_shipped_poses() {
    let out = tmp("from_mcap_joints.csv");
    let (code, _, stderr) = stream(&[
        "convert",
        common::MCAP,
        "--topic",
        "/phantom/joint_states",
        "--urdf",
        "data/recordings/geomagic.urdf",
        "--base",
        "base",
        "--tip",
        "stylus",
        "--to",
        "pose-csv",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert_same_poses(&read(&out), &shipped(), "mcap joint states");
}

#[test]
fn pose_csv_round_trip_is_identical() {
    let once = tmp("round_trip_1.csv");
    let twice = tmp("round_trip_2.csv");
    let (code, _, stderr) = stream(&[
        "convert",
        common::POSE_CSV,
        "--to",
        "pose-csv",
        once.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let (code, _, stderr) = stream(&[
        "convert",
        once.to_str().unwrap(),
        "--to",
        "pose-csv",
        twice.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let original = shipped();
    assert_eq!(read(&once).samples, original.samples);
    assert_eq!(
        std::fs::read(&once).unwrap(),
        std::fs::read(&twice).unwrap()
    );
    // No temporary file is left behind.
    let leftovers: Vec<_> = std::fs::read_dir(once.parent().unwrap())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".partial"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn convert_usf_warns_about_the_cut_line() {
    let out = tmp("from_usf.csv");
    let (code, stdout, stderr) = stream(&[
        "convert",
        common::USF,
        "--to",
        "pose-csv",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("wrote 567 samples"), "{stdout}");
    assert!(
        stderr.contains("warning:") && stderr.contains("line 568"),
        "{stderr}"
    );
    assert_eq!(read(&out).len(), 567);
}

#[test]
fn inspect_pose_csv() {
    let (code, out, stderr) = stream(&["inspect", common::POSE_CSV]);
    assert_eq!(code, 0, "{stderr}");
    for want in [
        "format       pose-csv",
        "samples      2743",
        "duration     27.420 s",
        "rate         100.00 Hz (median dt 10.000 ms)",
        "jitter       dt min 9.930 ms, max 10.067 ms",
        "gaps         none",
        "clutch       held in 2743 of 2743 samples, 1 period:",
        "position     x",
        "orientation  ",
        "warnings     none",
    ] {
        assert!(out.contains(want), "missing `{want}` in\n{out}");
    }
}

#[test]
fn inspect_usf_and_mcap() {
    let (code, out, stderr) = stream(&["inspect", common::USF]);
    assert_eq!(code, 0, "{stderr}");
    assert!(out.contains("format       usf"), "{out}");
    assert!(out.contains("samples      567"), "{out}");
    assert!(out.contains("the file has no timestamps"), "{out}");
    assert!(
        out.contains("warnings     1") && out.contains("line 568"),
        "{out}"
    );

    let (code, out, stderr) = stream(&["inspect", common::MCAP]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        out.contains("format       mcap, topic /phantom/pose, frame base"),
        "{out}"
    );
    assert!(
        out.contains("start        1480452588.247344931 s UNIX"),
        "{out}"
    );
    assert!(
        out.contains("/phantom/joint_states (sensor_msgs/msg/JointState, 2743 messages)"),
        "{out}"
    );

    let (code, out, stderr) = stream(&["inspect", common::MCAP, "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["samples"], 2743);
    assert_eq!(v["topics"].as_array().unwrap().len(), 2);
    assert!((v["rate_hz"].as_f64().unwrap() - 100.0).abs() < 0.01);
}

#[test]
fn inspect_reports_gaps_and_clutch_periods() {
    let path = tmp("gappy.csv");
    let mut text = String::from("t,x,y,z,qx,qy,qz,qw,button\n");
    for k in 0..100 {
        let t = if k < 50 {
            k as f64 * 0.01
        } else {
            k as f64 * 0.01 + 0.2
        };
        let button = u8::from(!(20..30).contains(&k));
        text += &format!("{t},0,0,{},0,0,0,1,{button}\n", k as f64 * 1e-3);
    }
    std::fs::write(&path, text).unwrap();
    let (code, out, stderr) = stream(&["inspect", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        out.contains("gaps         1 with dt over 1.5 x median = 15.000 ms:"),
        "{out}"
    );
    assert!(
        out.contains("t = 0.490 s -> 0.700 s (210.000 ms), before sample 50"),
        "{out}"
    );
    assert!(
        out.contains("held in 90 of 100 samples, 2 periods"),
        "{out}"
    );
    assert!(out.contains("z      0.000 ..    99.000 mm"), "{out}");
}

#[test]
fn errors_name_the_file_and_exit_1() {
    let (code, _, err) = stream(&["inspect", "data/recordings/no_such_file.csv"]);
    assert_eq!(code, 1);
    assert!(err.contains("data/recordings/no_such_file.csv"), "{err}");

    let path = tmp("bad.csv");
    std::fs::write(
        &path,
        "t,x,y,z,qx,qy,qz,qw,button\n0,0,0,0,0,0,0,1,1\n0.01,0,0,0,0,0,0,2,1\n",
    )
    .unwrap();
    let (code, _, err) = stream(&["inspect", path.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        err.contains("bad.csv") && err.contains("line 3") && err.contains("qx,qy,qz,qw"),
        "{err}"
    );

    let (code, _, err) = stream(&["inspect", common::MCAP, "--topic", "/nope"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("wpi_geomagic_touch_pose.mcap")
            && err.contains("/phantom/pose (geometry_msgs/msg/PoseStamped"),
        "{err}"
    );

    let (code, _, err) = stream(&["inspect", common::JOINT_CSV]);
    assert_eq!(code, 1);
    assert!(
        err.contains("wpi_geomagic_touch_joints.csv") && err.contains("URDF"),
        "{err}"
    );

    let (code, _, err) = stream(&["inspect", common::POSE_CSV, "--rate", "50"]);
    assert_eq!(code, 1);
    assert!(err.contains("--rate"), "{err}");

    let (code, _, err) = stream(&[
        "inspect",
        "data/recordings/wpi_geomagic_touch_2016-11-29.bag",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("ROS 1 bag"), "{err}");

    let (code, _, err) = stream(&["inspect", common::USF, "--strict"]);
    assert_eq!(code, 1);
    assert!(err.contains("line 568"), "{err}");

    // Usage errors exit with 2.
    let (code, _, _) = stream(&["inspect", common::POSE_CSV, "--format", "xml"]);
    assert_eq!(code, 2);
}

#[test]
fn help_has_examples() {
    for sub in ["inspect", "convert"] {
        let (code, out, _) = stream(&[sub, "--help"]);
        assert_eq!(code, 0);
        assert!(out.contains("Example"), "{out}");
        assert!(
            out.contains(&format!("intent-teleop stream {sub} data/recordings/")),
            "{out}"
        );
    }
}
