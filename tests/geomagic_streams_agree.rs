//! The four files of the Geomagic Touch session (the pose CSV, the joint CSV through
//! `geomagic.urdf` from `base` to `stylus`, and the MCAP's `/phantom/pose` and
//! `/phantom/joint_states` topics) give the same 2743 stylus poses, to 1e-6 m in position and
//! 1e-6 rad in orientation (compared as the angle between orientations, because the files'
//! quaternion signs flip), at equal timestamps.

mod common;

use intent_teleop::kinematics::{orientation_error_rad, position_error_m};
use intent_teleop::operator::streams::{
    read_joint_csv, read_mcap, read_pose_csv, ReadOptions, RecordedStream, StreamFormat,
};

fn all_four() -> Vec<(&'static str, RecordedStream)> {
    let chain = common::geomagic_chain();
    let opts = ReadOptions::default();
    let mcap = common::bytes(common::MCAP);
    vec![
        (
            "pose csv",
            read_pose_csv(&common::bytes(common::POSE_CSV)[..], &opts).unwrap(),
        ),
        (
            "joint csv",
            read_joint_csv(&common::bytes(common::JOINT_CSV)[..], &chain, &opts).unwrap(),
        ),
        (
            "mcap pose",
            read_mcap(&mcap[..], Some("/phantom/pose"), None, &opts).unwrap(),
        ),
        (
            "mcap joints",
            read_mcap(
                &mcap[..],
                Some("/phantom/joint_states"),
                Some(&chain),
                &opts,
            )
            .unwrap(),
        ),
    ]
}

#[test]
fn four_sources_give_the_same_poses_at_the_same_times() {
    let streams = all_four();
    let (_, reference) = &streams[0];
    assert_eq!(reference.len(), 2743);
    for (name, s) in &streams {
        assert_eq!(s.len(), 2743, "{name}");
        assert!(s.warnings.is_empty(), "{name}: {:?}", s.warnings);
        let mut max_pos: f64 = 0.0;
        let mut max_rot: f64 = 0.0;
        for (k, (a, b)) in reference.samples.iter().zip(&s.samples).enumerate() {
            assert_eq!(a.t_s, b.t_s, "{name}: sample {k}");
            assert_eq!(a.buttons, b.buttons, "{name}: sample {k}");
            max_pos = max_pos.max(position_error_m(&a.pose, &b.pose));
            max_rot = max_rot.max(orientation_error_rad(&a.pose, &b.pose));
        }
        eprintln!("{name}: max position difference {max_pos:.3e} m, max rotation difference {max_rot:.3e} rad");
        assert!(max_pos < 1e-6, "{name}: {max_pos}");
        assert!(max_rot < 1e-6, "{name}: {max_rot}");
    }
}

#[test]
fn formats_topics_and_stamps_are_reported() {
    let streams = all_four();
    let formats: Vec<StreamFormat> = streams.iter().map(|(_, s)| s.format).collect();
    assert_eq!(
        formats,
        [
            StreamFormat::PoseCsv,
            StreamFormat::JointCsv,
            StreamFormat::Mcap,
            StreamFormat::Mcap
        ]
    );
    assert_eq!(streams[2].1.topic.as_deref(), Some("/phantom/pose"));
    assert_eq!(streams[2].1.frame_id.as_deref(), Some("base"));
    assert_eq!(streams[3].1.topic.as_deref(), Some("/phantom/joint_states"));
    // t0 = 1480452588.247344931 s UNIX (data/recordings/README.md).
    assert_eq!(streams[2].1.start_stamp_ns, Some(1_480_452_588_247_344_931));
    assert_eq!(streams[3].1.start_stamp_ns, Some(1_480_452_588_247_344_931));
    let span = streams[0].1.duration_s();
    assert!((span - 27.420).abs() < 5e-4, "{span}");
}

#[test]
fn without_a_topic_the_only_pose_topic_is_read() {
    let mcap = common::bytes(common::MCAP);
    let s = read_mcap(&mcap[..], None, None, &ReadOptions::default()).unwrap();
    assert_eq!(s.topic.as_deref(), Some("/phantom/pose"));
    assert_eq!(s.len(), 2743);
}
