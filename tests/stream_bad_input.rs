//! Every kind of bad input gives its own error, naming the line (or MCAP message) and the
//! field: empty input, an unknown header, wrong column counts, numbers that do not parse,
//! NaN and infinities, times that do not increase, non-unit quaternions, bad buttons, joint
//! names that do not match the chain, a cut last line in strict mode (a warning otherwise),
//! missing MCAP topics (listing the topics present), unknown message types and encodings,
//! messages that do not decode, and a cut MCAP file.

mod common;

use common::ros2::{joint_state, mcap, pose_stamped, Layout, Topic};
use intent_teleop::operator::streams::{
    detect_format, read_joint_csv, read_mcap, read_pose_csv, read_stream, read_usf, Location,
    ReadOptions, StreamError, StreamFormat, StreamWarning, JOINT_STATE_TYPE, POSE_STAMPED_TYPE,
};

const H: &str = "t,x,y,z,qx,qy,qz,qw,button\n";
const ROW0: &str = "0,0,0,0,0,0,0,1,1\n";

fn pose(text: &str) -> Result<usize, StreamError> {
    read_pose_csv(text.as_bytes(), &ReadOptions::default()).map(|s| s.len())
}

fn strict() -> ReadOptions {
    ReadOptions {
        strict: true,
        ..ReadOptions::default()
    }
}

fn line(n: usize) -> Location {
    Location::Line(n)
}

#[test]
fn pose_csv_empty_and_header_only() {
    assert_eq!(pose(""), Err(StreamError::Empty { header_only: false }));
    assert_eq!(
        pose("\n\n  \n"),
        Err(StreamError::Empty { header_only: false })
    );
    assert_eq!(pose(H), Err(StreamError::Empty { header_only: true }));
}

#[test]
fn pose_csv_unknown_header() {
    let err = pose("t,x,y,z,qw,qx,qy,qz,button\n0,0,0,0,1,0,0,0,1\n").unwrap_err();
    assert!(
        matches!(err, StreamError::UnknownHeader { ref found, .. } if found == "t,x,y,z,qw,qx,qy,qz,button")
    );
    assert!(
        err.to_string()
            .contains("expected `t,x,y,z,qx,qy,qz,qw,button`"),
        "{err}"
    );
    // A missing header: the first data row is reported as the header.
    assert!(matches!(pose(ROW0), Err(StreamError::UnknownHeader { .. })));
}

#[test]
fn pose_csv_wrong_column_counts() {
    let text = format!("{H}{ROW0}0.01,0,0,0,0,0,1,1\n");
    assert_eq!(
        pose(&text),
        Err(StreamError::ColumnCount {
            line: 3,
            expected: 9,
            found: 8
        })
    );
    let text = format!("{H}{ROW0}0.01,0,0,0,0,0,0,1,1,7\n");
    assert_eq!(
        pose(&text),
        Err(StreamError::ColumnCount {
            line: 3,
            expected: 9,
            found: 10
        })
    );
    // Too many fields on an unterminated last line is not a cut line.
    let text = format!("{H}{ROW0}0.01,0,0,0,0,0,0,1,1,7");
    assert!(matches!(
        pose(&text),
        Err(StreamError::ColumnCount { line: 3, .. })
    ));
}

#[test]
fn pose_csv_cut_last_line_is_a_warning_or_a_strict_error() {
    let text = format!("{H}{ROW0}0.01,0,0,0,0,0,0,0.99999999,1\n0.02,0,0,0.1");
    let s = read_pose_csv(text.as_bytes(), &ReadOptions::default()).unwrap();
    assert_eq!(s.len(), 2);
    assert_eq!(
        s.warnings,
        [StreamWarning::TruncatedLastLine {
            line: 4,
            expected: 9,
            found: 4
        }]
    );
    assert_eq!(
        read_pose_csv(text.as_bytes(), &strict()).unwrap_err(),
        StreamError::TruncatedLine {
            line: 4,
            expected: 9,
            found: 4
        }
    );
    // A complete last line without a newline is fine, in strict mode too.
    let text = format!("{H}{ROW0}0.01,0,0,0,0,0,0,1,0");
    let s = read_pose_csv(text.as_bytes(), &strict()).unwrap();
    assert_eq!((s.len(), s.warnings.len()), (2, 0));
    assert!(!s.samples[1].buttons.clutch());
}

#[test]
fn pose_csv_numbers() {
    let err = pose(&format!("{H}{ROW0}0.01,0,zero,0,0,0,0,1,1\n")).unwrap_err();
    assert_eq!(
        err,
        StreamError::NotANumber {
            at: line(3),
            field: "y".into(),
            text: "zero".into()
        }
    );
    assert_eq!(err.to_string(), "line 3, field `y`: `zero` is not a number");
    for (bad, field) in [("NaN", "z"), ("inf", "z"), ("-infinity", "z")] {
        let err = pose(&format!("{H}{ROW0}0.01,0,0,{bad},0,0,0,1,1\n")).unwrap_err();
        assert!(
            matches!(err, StreamError::NonFinite { at: Location::Line(3), field: ref f, .. } if f == field),
            "{bad}: {err}"
        );
    }
    let err = pose(&format!("{H}nan,0,0,0,0,0,0,1,1\n")).unwrap_err();
    assert!(
        matches!(err, StreamError::NonFinite { at: Location::Line(2), ref field, .. } if field == "t")
    );
    assert!(matches!(
        pose(&format!("{H}{ROW0}0.01,0,0,0,0,0,0,,1\n")),
        Err(StreamError::NotANumber { at: Location::Line(3), ref field, .. }) if field == "qw"
    ));
}

#[test]
fn pose_csv_times_must_increase() {
    let err = pose(&format!(
        "{H}{ROW0}0.02,0,0,0,0,0,0,1,1\n0.01,0,0,0,0,0,0,1,1\n"
    ))
    .unwrap_err();
    assert_eq!(
        err,
        StreamError::TimeNotIncreasing {
            at: line(4),
            t_s: 0.01,
            previous_s: 0.02
        }
    );
    assert!(err.to_string().starts_with("line 4, field `t`"), "{err}");
    // A repeated time is refused too.
    assert!(matches!(
        pose(&format!("{H}{ROW0}{ROW0}")),
        Err(StreamError::TimeNotIncreasing {
            at: Location::Line(3),
            ..
        })
    ));
}

#[test]
fn pose_csv_quaternions_must_be_unit() {
    // |q| = 1 + 2e-6: refused; 1 + 5e-7: accepted (and normalised).
    let err = pose(&format!("{H}{ROW0}0.01,0,0,0,0,0,0,1.000002,1\n")).unwrap_err();
    match err {
        StreamError::NonUnitQuaternion { at, norm } => {
            assert_eq!(at, line(3));
            assert!((norm - 1.000002).abs() < 1e-12);
        }
        other => panic!("{other}"),
    }
    assert_eq!(
        pose(&format!("{H}{ROW0}0.01,0,0,0,0,0,0,1.0000005,1\n")),
        Ok(2)
    );
    assert!(matches!(
        pose(&format!("{H}0,0,0,0,0,0,0,0,1\n")),
        Err(StreamError::NonUnitQuaternion { norm, .. }) if norm == 0.0
    ));
}

#[test]
fn pose_csv_buttons_and_text() {
    assert_eq!(
        pose(&format!("{H}{ROW0}0.01,0,0,0,0,0,0,1,2\n")),
        Err(StreamError::BadButton {
            line: 3,
            text: "2".into()
        })
    );
    let mut bytes = format!("{H}{ROW0}").into_bytes();
    bytes.extend(b"0.01,0,0,\xff,0,0,0,1,1\n");
    assert_eq!(
        read_pose_csv(&bytes[..], &ReadOptions::default()).unwrap_err(),
        StreamError::NotText { line: 3 }
    );
    // CRLF line endings, a byte-order mark and spaces around fields are accepted.
    let text = "\u{feff}t, x, y, z, qx, qy, qz, qw, button\r\n0, 0, 0, 0, 0, 0, 0, 1, 1\r\n";
    assert_eq!(pose(text), Ok(1));
}

#[test]
fn usf_bad_lines() {
    let opts = ReadOptions::default();
    let usf = |t: &str| read_usf(t.as_bytes(), &opts).map(|s| s.len());
    assert_eq!(usf(""), Err(StreamError::Empty { header_only: false }));
    assert_eq!(
        usf("1 2 3 4 5 6 \n1 2 3 4 5 \n1 2 3 4 5 6 \n"),
        Err(StreamError::ColumnCount {
            line: 2,
            expected: 6,
            found: 5
        })
    );
    assert!(matches!(
        usf("1 2 3 4 5 6 \n1 2 3 4 5 x \n"),
        Err(StreamError::NotANumber { at: Location::Line(2), ref field, .. }) if field == "wz"
    ));
    // A cut last line: a warning, or an error when strict; a cut inside a number is not parsed.
    let s = read_usf("1 2 3 4 5 6 \n1 2 3 4e".as_bytes(), &opts).unwrap();
    assert_eq!(s.len(), 1);
    assert_eq!(s.warnings.len(), 1);
    assert_eq!(
        read_usf("1 2 3 4 5 6 \n1 2 3 4e".as_bytes(), &strict()).unwrap_err(),
        StreamError::TruncatedLine {
            line: 2,
            expected: 6,
            found: 4
        }
    );
    for rate in [0.0, -100.0, f64::NAN, f64::INFINITY] {
        let o = ReadOptions {
            usf_rate_hz: rate,
            ..ReadOptions::default()
        };
        assert!(matches!(
            read_usf("1 2 3 4 5 6\n".as_bytes(), &o),
            Err(StreamError::InvalidOption {
                field: "usf_rate_hz",
                ..
            })
        ));
    }
}

#[test]
fn usf_nan_names_its_field() {
    let err = read_usf(
        "1 2 3 4 5 6 \n1 2 3 4 nan 6 \n".as_bytes(),
        &ReadOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(err, StreamError::NonFinite { at: Location::Line(2), ref field, value } if field == "wy" && value.is_nan()),
        "{err}"
    );
}

const JH: &str = "t,waist,shoulder,elbow,yaw,pitch,roll\n";

#[test]
fn joint_csv_bad_input() {
    let chain = common::geomagic_chain();
    let o = ReadOptions::default();
    let joints = |t: &str| read_joint_csv(t.as_bytes(), &chain, &o).map(|s| s.len());
    assert_eq!(joints(&format!("{JH}0,0,0.3,-0.6,3.1,-3.1,3.1\n")), Ok(1));
    assert_eq!(joints(""), Err(StreamError::Empty { header_only: false }));
    assert_eq!(joints(JH), Err(StreamError::Empty { header_only: true }));
    // Names out of order.
    let err = joints("t,shoulder,waist,elbow,yaw,pitch,roll\n0,0,0,0,0,0,0\n").unwrap_err();
    match &err {
        StreamError::JointNames {
            at,
            expected,
            found,
            in_order,
        } => {
            assert_eq!(*at, line(1));
            assert_eq!(
                expected,
                &["waist", "shoulder", "elbow", "yaw", "pitch", "roll"]
            );
            assert_eq!(found[0], "shoulder");
            assert!(*in_order);
        }
        other => panic!("{other}"),
    }
    assert!(
        err.to_string().contains("do not match the chain's joints"),
        "{err}"
    );
    // A missing joint column.
    assert!(matches!(
        joints("t,waist,shoulder,elbow,yaw,pitch\n0,0,0,0,0,0\n"),
        Err(StreamError::JointNames { .. })
    ));
    // Not starting with t.
    assert!(matches!(
        joints("time,waist,shoulder,elbow,yaw,pitch,roll\n0,0,0,0,0,0,0\n"),
        Err(StreamError::UnknownHeader { .. })
    ));
    assert_eq!(
        joints(&format!("{JH}0,0,0,0,0,0\n0.01,0,0,0,0,0,0\n")),
        Err(StreamError::ColumnCount {
            line: 2,
            expected: 7,
            found: 6
        })
    );
    assert!(matches!(
        joints(&format!("{JH}0,0,0,0,0,0,0\n0.01,0,0,inf,0,0,0\n")),
        Err(StreamError::NonFinite { at: Location::Line(3), ref field, .. }) if field == "elbow"
    ));
    assert!(matches!(
        joints(&format!("{JH}0.1,0,0,0,0,0,0\n0.05,0,0,0,0,0,0\n")),
        Err(StreamError::TimeNotIncreasing {
            at: Location::Line(3),
            ..
        })
    ));
    // The shipped file, cut inside its last row.
    let bytes = common::bytes(common::JOINT_CSV);
    let cut = &bytes[..bytes.len() - 30];
    let s = read_joint_csv(cut, &chain, &o).unwrap();
    assert_eq!(s.len(), 2742);
    assert!(matches!(
        s.warnings[..],
        [StreamWarning::TruncatedLastLine { line: 2744, .. }]
    ));
    assert!(matches!(
        read_joint_csv(cut, &chain, &strict()),
        Err(StreamError::TruncatedLine { line: 2744, .. })
    ));
    // Without a chain.
    assert!(matches!(
        read_stream(StreamFormat::JointCsv, &bytes[..], None, None, &o),
        Err(StreamError::NeedsChain { .. })
    ));
}

fn pose_msgs(n: usize) -> Vec<Vec<u8>> {
    (0..n)
        .map(|k| {
            pose_stamped(
                1_000_000_000 + k as i64 * 10_000_000,
                "base",
                [0.01 * k as f64, 0.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            )
        })
        .collect()
}

#[test]
fn mcap_missing_topic_lists_the_topics_present() {
    let bytes = common::bytes(common::MCAP);
    let err = read_mcap(
        &bytes[..],
        Some("/phantom/posee"),
        None,
        &ReadOptions::default(),
    )
    .unwrap_err();
    match &err {
        StreamError::TopicNotFound { topic, available } => {
            assert_eq!(topic, "/phantom/posee");
            let listed: Vec<(&str, &str, usize)> = available
                .iter()
                .map(|t| (t.topic.as_str(), t.schema.as_str(), t.messages))
                .collect();
            assert_eq!(
                listed,
                [
                    ("/phantom/joint_states", JOINT_STATE_TYPE, 2743),
                    ("/phantom/pose", POSE_STAMPED_TYPE, 2743)
                ]
            );
        }
        other => panic!("{other}"),
    }
    let text = err.to_string();
    assert!(
        text.contains("/phantom/pose (geometry_msgs/msg/PoseStamped, 2743 messages)")
            && text.contains("/phantom/joint_states (sensor_msgs/msg/JointState"),
        "{text}"
    );
}

#[test]
fn mcap_joint_states_need_the_chain() {
    let bytes = common::bytes(common::MCAP);
    let err = read_mcap(
        &bytes[..],
        Some("/phantom/joint_states"),
        None,
        &ReadOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(err, StreamError::NeedsChain { ref what } if what.contains("/phantom/joint_states"))
    );
}

#[test]
fn mcap_unknown_type_and_encoding_name_the_topic() {
    let o = ReadOptions::default();
    let file = mcap(
        &[
            Topic::new("/chatter", "std_msgs/msg/String", vec![vec![0, 1, 0, 0]]),
            Topic {
                encoding: "json".into(),
                ..Topic::new("/pose_json", POSE_STAMPED_TYPE, vec![b"{}".to_vec()])
            },
            Topic::new("/raw", "", vec![vec![1, 2, 3]]),
        ],
        Layout::Zstd,
    );
    assert_eq!(
        read_mcap(&file[..], Some("/chatter"), None, &o).unwrap_err(),
        StreamError::UnsupportedMessageType {
            topic: "/chatter".into(),
            schema: "std_msgs/msg/String".into()
        }
    );
    assert_eq!(
        read_mcap(&file[..], Some("/pose_json"), None, &o).unwrap_err(),
        StreamError::UnsupportedEncoding {
            topic: "/pose_json".into(),
            encoding: "json".into()
        }
    );
    assert!(matches!(
        read_mcap(&file[..], Some("/raw"), None, &o),
        Err(StreamError::UnsupportedMessageType { ref schema, .. }) if schema.is_empty()
    ));
    // No topic given and no CDR pose topic to choose.
    assert!(matches!(
        read_mcap(&file[..], None, None, &o),
        Err(StreamError::TopicNotGiven { ref available }) if available.len() == 3
    ));
}

#[test]
fn mcap_bad_messages_name_the_message_and_field() {
    let o = ReadOptions::default();
    let read = |msgs: Vec<Vec<u8>>| {
        let file = mcap(&[Topic::new("/p", POSE_STAMPED_TYPE, msgs)], Layout::Plain);
        read_mcap(&file[..], Some("/p"), None, &o)
    };
    let at2 = Location::Message {
        topic: "/p".into(),
        index: 2,
    };
    assert_eq!(read(pose_msgs(5)).map(|s| s.len()), Ok(5));
    // NaN in a field.
    let mut m = pose_msgs(5);
    m[2] = pose_stamped(
        1_020_000_000,
        "base",
        [0.0, f64::NAN, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    );
    let err = read(m).unwrap_err();
    assert!(
        matches!(err, StreamError::NonFinite { ref at, ref field, .. } if *at == at2 && field == "pose.position.y"),
        "{err}"
    );
    assert!(
        err.to_string()
            .starts_with("topic `/p` message 2, field `pose.position.y`"),
        "{err}"
    );
    // A non-unit quaternion.
    let mut m = pose_msgs(5);
    m[2] = pose_stamped(1_020_000_000, "base", [0.0; 3], [0.0, 0.0, 0.1, 1.0]);
    assert!(matches!(read(m), Err(StreamError::NonUnitQuaternion { ref at, .. }) if *at == at2));
    // Time going back.
    let mut m = pose_msgs(5);
    m[2] = pose_stamped(1_005_000_000, "base", [0.0; 3], [0.0, 0.0, 0.0, 1.0]);
    assert_eq!(
        read(m).unwrap_err(),
        StreamError::TimeNotIncreasing {
            at: at2.clone(),
            t_s: 0.005,
            previous_s: 0.01
        }
    );
    // A message cut short, a wrong CDR header, a frame id without its NUL.
    for bad in [
        pose_msgs(3)[2][..40].to_vec(),
        {
            let mut b = pose_msgs(3)[2].clone();
            b[1] = 7;
            b
        },
        {
            let mut b = pose_msgs(3)[2].clone();
            b[4 + 8 + 4 + 4] = b'x'; // the NUL of "base"
            b
        },
    ] {
        let mut m = pose_msgs(5);
        m[2] = bad;
        let err = read(m).unwrap_err();
        assert!(
            matches!(err, StreamError::BadMessage { ref at, ref schema, .. } if *at == at2 && schema == POSE_STAMPED_TYPE),
            "{err}"
        );
    }
    // An empty topic.
    assert_eq!(
        read(Vec::new()).unwrap_err(),
        StreamError::NoMessages { topic: "/p".into() }
    );
}

#[test]
fn mcap_joint_names_are_matched_by_name() {
    let chain = common::geomagic_chain();
    let o = ReadOptions::default();
    let names = ["waist", "shoulder", "elbow", "yaw", "pitch", "roll"];
    let q = [0.1, 0.3, -0.6, 3.1, -3.1, 3.1];
    let read = |msgs: Vec<Vec<u8>>| {
        let file = mcap(&[Topic::new("/j", JOINT_STATE_TYPE, msgs)], Layout::Zstd);
        read_mcap(&file[..], Some("/j"), Some(&chain), &o)
    };
    let reference = read(vec![joint_state(5, &names, &q)]).unwrap();
    assert_eq!(reference.samples[0].pose, chain.fk(&q).unwrap());
    // Reordered, with an extra joint: the same pose, and a warning about the extra name.
    let s = read(vec![joint_state(
        5,
        &[
            "gripper", "roll", "pitch", "yaw", "elbow", "shoulder", "waist",
        ],
        &[9.0, 3.1, -3.1, 3.1, -0.6, 0.3, 0.1],
    )])
    .unwrap();
    assert_eq!(s.samples[0].pose, reference.samples[0].pose);
    assert!(
        matches!(&s.warnings[..], [StreamWarning::ExtraJoints { names, .. }] if names == &["gripper"])
    );
    // A missing joint.
    let err = read(vec![
        joint_state(5, &names, &q),
        joint_state(6, &names[..5], &q[..5]),
    ])
    .unwrap_err();
    assert!(
        matches!(
            err,
            StreamError::JointNames {
                at: Location::Message { index: 1, .. },
                in_order: false,
                ..
            }
        ),
        "{err}"
    );
    // Names and positions of different lengths.
    assert!(matches!(
        read(vec![joint_state(5, &names, &q[..5])]),
        Err(StreamError::BadMessage { .. })
    ));
    // A non-finite joint position names the joint.
    let mut bad = q;
    bad[3] = f64::INFINITY;
    assert!(matches!(
        read(vec![joint_state(5, &names, &bad)]),
        Err(StreamError::NonFinite { ref field, .. }) if field == "position[yaw]"
    ));
}

#[test]
fn mcap_cut_files_empty_and_garbage() {
    let o = ReadOptions::default();
    let bytes = common::bytes(common::MCAP);
    assert_eq!(
        read_mcap(&[][..], None, None, &o).unwrap_err(),
        StreamError::Empty { header_only: false }
    );
    assert!(matches!(
        read_mcap(&b"not an mcap file at all"[..], None, None, &o),
        Err(StreamError::Mcap { .. })
    ));
    // Cut in the middle of the data section: the messages before the cut are kept.
    let file = mcap(
        &[Topic::new("/p", POSE_STAMPED_TYPE, pose_msgs(50))],
        Layout::Unchunked,
    );
    let cut = &file[..file.len() / 2];
    let s = read_mcap(cut, Some("/p"), None, &o).unwrap();
    assert!(s.len() > 5 && s.len() < 50, "{}", s.len());
    assert_eq!(
        s.warnings,
        [StreamWarning::TruncatedFile { messages: s.len() }]
    );
    assert!(matches!(
        read_mcap(cut, Some("/p"), None, &strict()),
        Err(StreamError::McapTruncated { .. })
    ));
    // The shipped file cut inside its first chunk: nothing to keep, and the error says why.
    for topic in [None, Some("/phantom/pose")] {
        assert_eq!(
            read_mcap(&bytes[..1000], topic, None, &o).unwrap_err(),
            StreamError::McapTruncated { messages: 0 }
        );
    }
    // A corrupted chunk fails its CRC before any of its messages is used.
    let mut bad = bytes.clone();
    let mid = bad.len() / 3;
    bad[mid] ^= 0x55;
    assert!(matches!(
        read_mcap(&bad[..], Some("/phantom/pose"), None, &o),
        Err(StreamError::Mcap { .. })
    ));
}

#[test]
fn format_detection() {
    let det = |name: &str, head: &[u8]| detect_format(Some(name), head);
    assert_eq!(
        det("x.mcap", &common::bytes(common::MCAP)),
        Ok(StreamFormat::Mcap)
    );
    assert_eq!(
        det("x.bin", &common::bytes(common::MCAP)),
        Ok(StreamFormat::Mcap)
    );
    assert_eq!(det("a.csv", H.as_bytes()), Ok(StreamFormat::PoseCsv));
    assert_eq!(det("a.dat", H.as_bytes()), Ok(StreamFormat::PoseCsv));
    assert_eq!(det("a.csv", JH.as_bytes()), Ok(StreamFormat::JointCsv));
    assert_eq!(det("a", b"1 2 3 4 5 6 \n"), Ok(StreamFormat::Usf));
    assert_eq!(det("a.txt", b"garbage"), Ok(StreamFormat::Usf));
    assert_eq!(det("a.csv", b"garbage"), Ok(StreamFormat::PoseCsv));
    assert!(matches!(
        det("a.bag", b"#ROSBAG V2.0\n"),
        Err(StreamError::UnknownFormat { .. })
    ));
    assert!(matches!(
        det("a", b"garbage"),
        Err(StreamError::UnknownFormat { .. })
    ));
    assert!(matches!(
        detect_format(None, b""),
        Err(StreamError::UnknownFormat { .. })
    ));
}
