//! One trial exported as MCAP for Foxglove and read back with the `mcap` crate: every channel's
//! schema and encoding, one message per tick on each per-tick topic, frames that chain from the
//! arm's base to the tool and reproduce `ticks.csv`'s tool positions, objects that move when
//! the trial knocked them, the trial's labels as metadata; and the refusals: an unknown trial,
//! a re-run that differs from the results, an output that cannot be written.

mod common;

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use foxglove::messages::{FrameTransforms, SceneUpdate};
use foxglove::Decode;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Runs `study` (a fixture) into a fresh folder and returns it.
fn run_study(study: &str, name: &str) -> PathBuf {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("export-{name}"));
    let _ = std::fs::remove_dir_all(&out);
    let out_s = out.to_str().expect("utf-8 path");
    let (code, stdout, stderr) =
        common::run_cli(&["run", study, "--out", out_s, "--force", "--quiet"]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    out
}

/// Exports trial `id` of `results`: (exit code, output).
fn export(results: &Path, id: u64, out: &Path) -> (i32, String) {
    let (code, stdout, stderr) = common::run_cli(&[
        "export",
        results.to_str().expect("utf-8 path"),
        "--trial",
        &id.to_string(),
        "--to",
        "mcap",
        out.to_str().expect("utf-8 path"),
    ]);
    (code, format!("{stdout}{stderr}"))
}

/// `ticks.csv`'s tool positions of trial `id`.
fn tool_positions(results: &Path, id: u64) -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string(results.join("ticks.csv")).expect("ticks.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).expect("a column");
    let (t, x, y, z) = (col("trial_id"), col("x_m"), col("y_m"), col("z_m"));
    lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|c| c[t] == id.to_string())
        .map(|c| [x, y, z].map(|i| c[i].parse::<f64>().expect("a number")))
        .collect()
}

struct Read {
    /// Per topic: (schema name, schema encoding, message encoding, message count).
    channels: BTreeMap<String, (String, String, String, usize)>,
    messages: HashMap<String, Vec<(u64, Vec<u8>)>>,
    metadata: BTreeMap<String, String>,
}

fn read(path: &Path) -> Read {
    let bytes = std::fs::read(path).expect("the file");
    let mut channels = BTreeMap::new();
    let mut messages: HashMap<String, Vec<(u64, Vec<u8>)>> = HashMap::new();
    for m in mcap::MessageStream::new(&bytes).expect("an MCAP file") {
        let m = m.expect("a message");
        let schema = m.channel.schema.as_ref().expect("a schema");
        let e = channels.entry(m.channel.topic.clone()).or_insert((
            schema.name.clone(),
            schema.encoding.clone(),
            m.channel.message_encoding.clone(),
            0,
        ));
        e.3 += 1;
        messages
            .entry(m.channel.topic.clone())
            .or_default()
            .push((m.log_time, m.data.to_vec()));
    }
    let summary = mcap::Summary::read(&bytes)
        .expect("a summary")
        .expect("a summary");
    let mut metadata = BTreeMap::new();
    for idx in &summary.metadata_indexes {
        let md = mcap::read::metadata(&bytes, idx).expect("metadata");
        if md.name == "trial" {
            metadata = md.metadata;
        }
    }
    Read {
        channels,
        messages,
        metadata,
    }
}

/// The pose of `child` in `root`'s frame through the transforms of one `/tf` message.
fn chain_to(
    tf: &FrameTransforms,
    root: &str,
    child: &str,
) -> Option<(UnitQuaternion<f64>, Vector3<f64>)> {
    let mut frame = child.to_string();
    let (mut r, mut p) = (UnitQuaternion::identity(), Vector3::zeros());
    while frame != root {
        let t = tf.transforms.iter().find(|t| t.child_frame_id == frame)?;
        let (tr, ro) = (t.translation?, t.rotation?);
        let q = UnitQuaternion::from_quaternion(Quaternion::new(ro.w, ro.x, ro.y, ro.z));
        // parent_T_child composed before what we have: parent_T_frame = parent_T_child * child_T_frame.
        p = q * p + Vector3::new(tr.x, tr.y, tr.z);
        r = q * r;
        frame = t.parent_frame_id.clone();
    }
    Some((r, p))
}

#[test]
fn a_trial_exports_to_mcap_that_reproduces_its_ticks() {
    let results = run_study("tests/fixtures/studies/export.toml", "study");
    let out = results.join("trial-0.mcap");
    let (code, text) = export(&results, 0, &out);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("trial 0"), "{text}");
    let r = read(&out);
    let positions = tool_positions(&results, 0);
    let n = positions.len();
    assert!(n > 100, "the trial has {n} ticks");
    let want: [(&str, &str, &str, &str, Option<usize>); 11] = [
        (
            "/tf",
            "foxglove.FrameTransforms",
            "protobuf",
            "protobuf",
            Some(n),
        ),
        (
            "/arm",
            "foxglove.SceneUpdate",
            "protobuf",
            "protobuf",
            Some(1),
        ),
        (
            "/scene",
            "foxglove.SceneUpdate",
            "protobuf",
            "protobuf",
            Some(n),
        ),
        // Sent again whenever a knocked object moved its grasps (this trial knocks one).
        (
            "/targets",
            "foxglove.SceneUpdate",
            "protobuf",
            "protobuf",
            None,
        ),
        (
            "/answers",
            "foxglove.SceneUpdate",
            "protobuf",
            "protobuf",
            Some(n),
        ),
        (
            "/tool_path",
            "foxglove.SceneUpdate",
            "protobuf",
            "protobuf",
            Some(n),
        ),
        (
            "/stylus",
            "foxglove.PoseInFrame",
            "protobuf",
            "protobuf",
            Some(n),
        ),
        (
            "/recognizers/hmm",
            "intent_teleop.RecognizerAnswer",
            "jsonschema",
            "json",
            Some(n),
        ),
        (
            "/recognizers/max_projection",
            "intent_teleop.RecognizerAnswer",
            "jsonschema",
            "json",
            Some(n),
        ),
        (
            "/recognizers/goal",
            "intent_teleop.RecognizerAnswer",
            "jsonschema",
            "json",
            Some(n),
        ),
        (
            "/trial",
            "intent_teleop.TrialState",
            "jsonschema",
            "json",
            Some(n),
        ),
    ];
    assert_eq!(r.channels.len(), want.len(), "{:?}", r.channels.keys());
    for (topic, schema, schema_enc, enc, count) in want {
        let got = r
            .channels
            .get(topic)
            .unwrap_or_else(|| panic!("no {topic}"));
        assert_eq!(
            (got.0.as_str(), got.1.as_str(), got.2.as_str()),
            (schema, schema_enc, enc),
            "{topic}"
        );
        if let Some(c) = count {
            assert_eq!(got.3, c, "{topic}: messages");
        }
    }
    // The log times are the trial's clock: the end of each tick, 10 ms apart.
    let tf = &r.messages["/tf"];
    assert_eq!(tf[0].0, 10_000_000);
    assert_eq!(tf[n - 1].0, n as u64 * 10_000_000);
    // The frames chain from the arm's base to the tool and put it where ticks.csv does.
    let mut worst = 0.0f64;
    for ((_, data), want) in tf.iter().zip(&positions) {
        let msg = FrameTransforms::decode(&data[..]).expect("FrameTransforms");
        let (_, p) = chain_to(&msg, "base_link", "tool").expect("a chain from base_link to tool");
        worst = worst.max((p - Vector3::from(*want)).norm());
        // And the base hangs on the world, the stylus on the master's frame.
        assert!(chain_to(&msg, "world", "tool").is_some());
        assert!(chain_to(&msg, "world", "stylus").is_some());
        assert!(chain_to(&msg, "base_link", "finger_left").is_some());
    }
    assert!(worst < 1e-6, "the frames miss the tool by {worst} m");
    // Every link drawn in its own frame.
    let arm = SceneUpdate::decode(&r.messages["/arm"][0].1[..]).expect("SceneUpdate");
    assert!(arm.entities.iter().all(|e| e.frame_locked));
    assert!(arm
        .entities
        .iter()
        .any(|e| e.frame_id == "link2" && !e.cylinders.is_empty()));
    assert!(arm
        .entities
        .iter()
        .any(|e| e.frame_id == "finger_left" && !e.cubes.is_empty()));
    // The recognisers' answers are the trial's: the last HMM answer is ticks.csv's.
    let last: serde_json::Value =
        serde_json::from_slice(&r.messages["/recognizers/hmm"][n - 1].1).expect("JSON");
    let ticks = std::fs::read_to_string(results.join("ticks.csv")).expect("ticks.csv");
    let header: Vec<&str> = ticks.lines().next().expect("header").split(',').collect();
    let hmm_col = header
        .iter()
        .position(|h| *h == "hmm_target")
        .expect("hmm_target");
    let last_row = ticks.lines().rfind(|l| l.starts_with("0,")).expect("a row");
    assert_eq!(
        last["target"],
        last_row.split(',').nth(hmm_col).expect("a field")
    );
    assert_eq!(last["posterior"].as_array().expect("posterior").len(), 18);
    // The labels.
    let trials = std::fs::read_to_string(results.join("trials.csv")).expect("trials.csv");
    let row: Vec<&str> = trials.lines().nth(1).expect("a row").split(',').collect();
    assert_eq!(r.metadata["trial_id"], "0");
    assert_eq!(r.metadata["subject"], row[2]);
    assert_eq!(r.metadata["target"], row[4]);
    assert_eq!(r.metadata["mode"], row[5]);
    assert_eq!(r.metadata["seed"], row[7]);
    assert_eq!(r.metadata["study"], "export");

    // A knocked object moves in /scene: the trial of the fixture that knocks one.
    let id = trials
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .find(|c| c[27] != "0")
        .map(|c| c[0].parse::<u64>().expect("an id"))
        .expect("a trial of the fixture knocks an object");
    let out = results.join("knocked.mcap");
    let (code, text) = export(&results, id, &out);
    assert_eq!(code, 0, "{text}");
    let r = read(&out);
    let scenes = &r.messages["/scene"];
    let centre = |data: &[u8], id: &str| {
        let u = SceneUpdate::decode(data).expect("SceneUpdate");
        let e = u.entities.iter().find(|e| e.id == id).expect("the object");
        let pose = e
            .cubes
            .iter()
            .map(|c| c.pose)
            .chain(e.cylinders.iter().map(|c| c.pose))
            .chain(e.spheres.iter().map(|c| c.pose))
            .next()
            .flatten()
            .expect("a pose");
        let p = pose.position.expect("a position");
        Vector3::new(p.x, p.y, p.z)
    };
    let first = &scenes[0].1;
    let last = &scenes[scenes.len() - 1].1;
    let moved = SceneUpdate::decode(&first[..])
        .expect("SceneUpdate")
        .entities
        .iter()
        .filter(|e| e.id.starts_with("object/"))
        .map(|e| (centre(first, &e.id) - centre(last, &e.id)).norm())
        .fold(0.0, f64::max);
    assert!(moved > 0.005, "no object moved more than 5 mm ({moved} m)");
    // The knocked object's grasps moved with it, and /targets said so.
    let targets = &r.messages["/targets"];
    assert!(
        targets.len() > 1,
        "/targets was sent {} times",
        targets.len()
    );
    let triads = |data: &[u8]| {
        SceneUpdate::decode(data)
            .expect("SceneUpdate")
            .entities
            .iter()
            .map(|e| {
                let p = e.arrows[0]
                    .pose
                    .and_then(|p| p.position)
                    .expect("a position");
                (e.id.clone(), Vector3::new(p.x, p.y, p.z))
            })
            .collect::<Vec<_>>()
    };
    let (before, after) = (triads(&targets[0].1), triads(&targets[targets.len() - 1].1));
    let shifted = before
        .iter()
        .zip(&after)
        .map(|((_, a), (_, b))| (a - b).norm())
        .fold(0.0, f64::max);
    assert!(
        shifted > 0.005,
        "no target moved more than 5 mm ({shifted} m)"
    );
}

#[test]
fn an_export_that_cannot_be_made_says_why_and_leaves_no_file() {
    let results = run_study("tests/fixtures/studies/export.toml", "refusals");
    // An unknown trial.
    let out = results.join("none.mcap");
    let (code, text) = export(&results, 999, &out);
    assert_ne!(code, 0);
    assert!(
        text.contains("no trial 999") && text.contains("trials.csv"),
        "{text}"
    );
    assert!(!out.exists());
    // An output that cannot be written: a folder under a file.
    let blocked = results.join("trials.csv").join("x.mcap");
    let (code, text) = export(&results, 0, &blocked);
    assert_ne!(code, 0);
    assert!(text.contains("x.mcap"), "{text}");
    // Results that another build (or a hand) made: one tool position changed.
    let ticks = std::fs::read_to_string(results.join("ticks.csv")).expect("ticks.csv");
    let mut lines: Vec<String> = ticks.lines().map(String::from).collect();
    let row = lines
        .iter()
        .position(|l| l.starts_with("0,40,"))
        .expect("tick 40 of trial 0");
    let mut fields: Vec<String> = lines[row].split(',').map(String::from).collect();
    let x: f64 = fields[4].parse().expect("x");
    fields[4] = (x + 1e-9).to_string();
    lines[row] = fields.join(",");
    std::fs::write(results.join("ticks.csv"), lines.join("\n") + "\n").expect("write");
    let out = results.join("edited.mcap");
    let (code, text) = export(&results, 0, &out);
    assert_ne!(code, 0);
    assert!(
        text.contains("tick 40") && text.contains("another build"),
        "{text}"
    );
    assert!(!out.exists());
    let partial = results.join(".edited.mcap.partial");
    assert!(!partial.exists());
}

/// The `/tf` count and the worst miss of the frames' tool position against `ticks.csv` in
/// `dir`, for the MCAP file `mcap`.
fn frames_against_ticks(dir: &Path, mcap: &Path) -> (usize, usize, f64) {
    let r = read(mcap);
    let positions = tool_positions(dir, 0);
    let tf = &r.messages["/tf"];
    let worst = tf
        .iter()
        .zip(&positions)
        .map(|((_, data), want)| {
            let msg = FrameTransforms::decode(&data[..]).expect("FrameTransforms");
            let (_, p) = chain_to(&msg, "base_link", "tool").expect("a chain");
            (p - Vector3::from(*want)).norm()
        })
        .fold(0.0, f64::max);
    (tf.len(), positions.len(), worst)
}

#[test]
fn trial_and_replay_write_mcap_beside_their_csv() {
    let base = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("export-single");
    let _ = std::fs::remove_dir_all(&base);
    let trial = base.join("trial");
    let trial_mcap = trial.join("trial.mcap");
    let (code, stdout, stderr) = common::run_cli(&[
        "trial",
        "--subject",
        "subjects/s1-skilled.toml",
        "--target",
        "C1/top",
        "--mode",
        "hmm",
        "--seed",
        "3",
        "--out",
        trial.to_str().expect("utf-8 path"),
        "--mcap",
        trial_mcap.to_str().expect("utf-8 path"),
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let (n_tf, n_ticks, worst) = frames_against_ticks(&trial, &trial_mcap);
    assert!(n_ticks > 100);
    assert_eq!(n_tf, n_ticks);
    assert!(worst < 1e-6, "{worst} m");
    assert_eq!(read(&trial_mcap).metadata["mode"], "hmm");

    let replay = base.join("replay");
    let replay_mcap = replay.join("replay.mcap");
    let (code, stdout, stderr) = common::run_cli(&[
        "replay",
        "data/recordings/wpi_geomagic_touch_pose.csv",
        "--target",
        "C1/top",
        "--mode",
        "unassisted",
        "--out",
        replay.to_str().expect("utf-8 path"),
        "--mcap",
        replay_mcap.to_str().expect("utf-8 path"),
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let (n_tf, n_ticks, worst) = frames_against_ticks(&replay, &replay_mcap);
    assert!(n_ticks > 100);
    assert_eq!(n_tf, n_ticks);
    assert!(worst < 1e-6, "{worst} m");
    let md = read(&replay_mcap).metadata;
    assert_eq!(
        (md["skill"].as_str(), md["mode"].as_str()),
        ("recorded", "unassisted")
    );
}

/// The messages of every topic but the metadata: what two files of one trial share.
fn same_messages(a: &Path, b: &Path) {
    let (ra, rb) = (read(a), read(b));
    assert_eq!(ra.channels, rb.channels);
    for (topic, messages) in &ra.messages {
        assert!(rb.messages[topic] == *messages, "{topic} differs");
    }
}

#[test]
fn trial_and_replay_folders_export_as_a_study_does() {
    let base = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("export-folders");
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).expect("a folder");
    let s = |p: &Path| p.to_str().expect("utf-8 path").to_string();
    // Inputs copied, so that they can be changed afterwards.
    let subject = base.join("subject.toml");
    std::fs::copy("subjects/s1-skilled.toml", &subject).expect("a subject");
    let recording = base.join("pose.csv");
    std::fs::copy("data/recordings/wpi_geomagic_touch_pose.csv", &recording).expect("a recording");

    // A person who changes their mind, run by `trial` with its own seed and first target.
    let trial = base.join("trial");
    let trial_mcap = base.join("trial.mcap");
    let (code, stdout, stderr) = common::run_cli(&[
        "trial",
        "--subject",
        &s(&subject),
        "--target",
        "C1/top",
        "--first-target",
        "B1/side",
        "--change-at-s",
        "2",
        "--mode",
        "goal",
        "--seed",
        "5",
        "--out",
        &s(&trial),
        "--mcap",
        &s(&trial_mcap),
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let manifest: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(trial.join("manifest.json")).expect("a manifest"),
    )
    .expect("JSON");
    assert_eq!(manifest["rerun"]["command"], "trial");
    assert_eq!(manifest["rerun"]["arguments"]["first_target"], "B1/side");
    let exported = base.join("trial-again.mcap");
    let (code, text) = export(&trial, 0, &exported);
    assert_eq!(code, 0, "{text}");
    same_messages(&trial_mcap, &exported);
    let md = read(&exported).metadata;
    assert_eq!(
        (md["first_target"].as_str(), md["mode"].as_str()),
        ("B1/side", "goal")
    );
    // --study is for a study's folder.
    let (code, _, stderr) = common::run_cli(&[
        "export",
        &s(&trial),
        "--trial",
        "0",
        "--study",
        "studies/guard.toml",
        &s(&base.join("no.mcap")),
    ]);
    assert_ne!(code, 0);
    assert!(stderr.contains("made by `intent-teleop trial`"), "{stderr}");

    // A replay of a recorded stream, from another working directory.
    let replay = base.join("replay");
    let replay_mcap = base.join("replay.mcap");
    let (code, stdout, stderr) = common::run_cli(&[
        "replay",
        &s(&recording),
        "--target",
        "B2/top",
        "--mode",
        "hmm",
        "--out",
        &s(&replay),
        "--mcap",
        &s(&replay_mcap),
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let exported = base.join("replay-again.mcap");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_intent-teleop"))
        .args(["export", &s(&replay), "--trial", "0", &s(&exported)])
        .current_dir(&base)
        .output()
        .expect("the program runs");
    assert!(out.status.success(), "{out:?}");
    same_messages(&replay_mcap, &exported);

    // Changed inputs are refused, naming them, and nothing is written.
    let refused = base.join("refused.mcap");
    for (input, folder, name) in [
        (&recording, &replay, "pose.csv"),
        (&subject, &trial, "subject.toml"),
    ] {
        let text = std::fs::read_to_string(input).expect("the input") + "\n";
        std::fs::write(input, text).expect("changed");
        let (code, text) = export(folder, 0, &refused);
        assert_ne!(code, 0);
        assert!(
            text.contains("has changed") && text.contains(name),
            "{text}"
        );
        assert!(!refused.exists());
    }
}

#[test]
fn a_live_view_that_cannot_be_served_says_why() {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("live-refused");
    let args = |speed: &str| {
        common::run_cli(&[
            "trial",
            "--subject",
            "subjects/s1-skilled.toml",
            "--target",
            "C1/top",
            "--live",
            "--live-port",
            "0",
            "--speed",
            speed,
            "--out",
            out.to_str().expect("utf-8 path"),
        ])
    };
    for speed in ["0", "-1", "1e9", "NaN"] {
        let (code, _, stderr) = args(speed);
        assert_ne!(code, 0);
        assert!(
            stderr.contains("--speed must be a number from 0.001 to 1000"),
            "{speed}: {stderr}"
        );
    }
    assert!(!out.join("ticks.csv").exists());
    if !cfg!(feature = "live") {
        let (code, _, stderr) = args("1");
        assert_ne!(code, 0);
        assert!(stderr.contains("--features live"), "{stderr}");
    }
}
