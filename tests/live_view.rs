//! `intent-teleop trial --live` serves the trial to a Foxglove WebSocket client on the loopback
//! address: a client that subscribes to every advertised channel receives the trial's topics,
//! with the schemas of the MCAP export, paced on the trial's clock, and the tool frames of
//! `ticks.csv` (built with `--features live`).

use std::collections::{BTreeMap, HashMap};
use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Instant;

use foxglove::messages::FrameTransforms;
use foxglove::Decode;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde_json::{json, Value};
use tungstenite::client::IntoClientRequest;
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

/// An advertised channel: topic, message encoding, schema name.
#[derive(Debug, Clone)]
struct Advertised {
    topic: String,
    encoding: String,
    schema: String,
}

fn connect(address: &str) -> WebSocket<MaybeTlsStream<TcpStream>> {
    let mut request = address.into_client_request().expect("a request");
    request.headers_mut().insert(
        "Sec-WebSocket-Protocol",
        "foxglove.sdk.v1".parse().expect("a header"),
    );
    let (socket, response) = tungstenite::connect(request).expect("a connection");
    // A test that waits for ever says nothing: a silent server fails it.
    if let MaybeTlsStream::Plain(tcp) = socket.get_ref() {
        tcp.set_read_timeout(Some(std::time::Duration::from_secs(60)))
            .expect("a timeout");
    }
    assert_eq!(
        response
            .headers()
            .get("Sec-WebSocket-Protocol")
            .and_then(|v| v.to_str().ok()),
        Some("foxglove.sdk.v1")
    );
    socket
}

/// Kills the program when the test ends, however it ends.
struct Running(std::process::Child);

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

#[test]
fn a_live_trial_reaches_a_subscribed_client() {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("live-trial");
    let _ = std::fs::remove_dir_all(&out);
    let speed = 4.0;
    let mut child = Command::new(env!("CARGO_BIN_EXE_intent-teleop"))
        .args([
            "trial",
            "--subject",
            "subjects/s1-skilled.toml",
            "--target",
            "C1/top",
            "--mode",
            "hmm",
            "--seed",
            "3",
            "--live",
            "--live-port",
            "0",
            "--speed",
            &speed.to_string(),
            "--out",
        ])
        .arg(&out)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("the program");
    let mut stdout = BufReader::new(child.stdout.take().expect("stdout"));
    let mut child = Running(child);
    let mut line = String::new();
    let address = loop {
        line.clear();
        assert!(
            stdout.read_line(&mut line).expect("a line") > 0,
            "no address"
        );
        if let Some(rest) = line.strip_prefix("live view at ") {
            break rest
                .split_whitespace()
                .next()
                .expect("an address")
                .to_string();
        }
    };
    assert!(address.starts_with("ws://127.0.0.1:"), "{address}");

    let mut socket = connect(&address);
    // The server introduces itself, then advertises the trial's channels.
    let mut advertised: BTreeMap<u64, Advertised> = BTreeMap::new();
    let mut capabilities = Vec::new();
    while advertised.len() < 12 {
        match socket.read().expect("a message") {
            Message::Text(text) => {
                let v: Value = serde_json::from_str(text.as_str()).expect("JSON");
                match v["op"].as_str() {
                    Some("serverInfo") => {
                        capabilities = v["capabilities"].as_array().cloned().unwrap_or_default();
                    }
                    Some("advertise") => {
                        for c in v["channels"].as_array().expect("channels") {
                            advertised.insert(
                                c["id"].as_u64().expect("an id"),
                                Advertised {
                                    topic: c["topic"].as_str().expect("a topic").into(),
                                    encoding: c["encoding"].as_str().expect("an encoding").into(),
                                    schema: c["schemaName"].as_str().expect("a schema").into(),
                                },
                            );
                        }
                    }
                    _ => {}
                }
            }
            other => panic!("before subscribing: {other:?}"),
        }
    }
    assert!(capabilities.contains(&json!("time")), "{capabilities:?}");
    let by_topic: HashMap<&str, &Advertised> =
        advertised.values().map(|a| (a.topic.as_str(), a)).collect();
    for (topic, encoding, schema) in [
        ("/tf", "protobuf", "foxglove.FrameTransforms"),
        ("/arm", "protobuf", "foxglove.SceneUpdate"),
        ("/scene", "protobuf", "foxglove.SceneUpdate"),
        ("/targets", "protobuf", "foxglove.SceneUpdate"),
        ("/answers", "protobuf", "foxglove.SceneUpdate"),
        ("/tool_path", "protobuf", "foxglove.SceneUpdate"),
        ("/stylus", "protobuf", "foxglove.PoseInFrame"),
        ("/recognizers/hmm", "json", "intent_teleop.RecognizerAnswer"),
        (
            "/recognizers/max_projection",
            "json",
            "intent_teleop.RecognizerAnswer",
        ),
        (
            "/recognizers/goal",
            "json",
            "intent_teleop.RecognizerAnswer",
        ),
        ("/trial", "json", "intent_teleop.TrialState"),
        ("/trial_result", "json", "intent_teleop.TrialResult"),
    ] {
        let a = by_topic
            .get(topic)
            .unwrap_or_else(|| panic!("{topic} advertised"));
        assert_eq!((a.encoding.as_str(), a.schema.as_str()), (encoding, schema));
    }

    // Subscribe to everything: subscription i is channel i's.
    let subscriptions: Vec<Value> = advertised
        .keys()
        .map(|id| json!({"id": id, "channelId": id}))
        .collect();
    let started = Instant::now();
    socket
        .send(Message::text(
            json!({"op": "subscribe", "subscriptions": subscriptions}).to_string(),
        ))
        .expect("subscribed");

    let mut received: HashMap<String, Vec<(u64, Vec<u8>)>> = HashMap::new();
    let mut times = Vec::new();
    // Until the trial's result (after its every tick, on the same queue) and the time of its
    // last tick (on the server's other queue) have both arrived.
    let mut end: Option<u64> = None;
    while end.is_none_or(|ns| times.last() != Some(&ns)) {
        match socket.read() {
            Ok(Message::Binary(data)) => match data.first() {
                Some(1) => {
                    let sub = u32::from_le_bytes(data[1..5].try_into().expect("4 bytes"));
                    let log_time = u64::from_le_bytes(data[5..13].try_into().expect("8 bytes"));
                    let topic = advertised[&u64::from(sub)].topic.clone();
                    if topic == "/trial_result" {
                        end = Some(log_time);
                    }
                    received
                        .entry(topic)
                        .or_default()
                        .push((log_time, data[13..].to_vec()));
                }
                Some(2) => times.push(u64::from_le_bytes(data[1..9].try_into().expect("8 bytes"))),
                _ => {}
            },
            Ok(Message::Close(_)) => panic!("closed before the trial's end"),
            Err(e) => panic!("reading: {e}"),
            Ok(_) => {}
        }
    }
    let wall_s = started.elapsed().as_secs_f64();
    // The client leaves; the program ends without waiting out its linger.
    socket.close(None).expect("closing");
    while socket.read().is_ok() {}
    let status = child.0.wait().expect("the program ends");
    assert!(status.success(), "{status:?}");
    assert!(
        started.elapsed().as_secs_f64() < wall_s + 5.0,
        "the program waited for a client that had left"
    );

    // Every tick of ticks.csv on every per-tick topic, in order, on the trial's clock.
    let ticks = std::fs::read_to_string(out.join("ticks.csv")).expect("ticks.csv");
    let mut lines = ticks.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).expect("a column");
    let (t_col, x, y, z) = (col("t_s"), col("x_m"), col("y_m"), col("z_m"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let n = rows.len();
    assert!(n > 300, "{n} ticks");
    for topic in [
        "/tf",
        "/scene",
        "/answers",
        "/tool_path",
        "/stylus",
        "/recognizers/hmm",
        "/recognizers/max_projection",
        "/recognizers/goal",
        "/trial",
    ] {
        let got = received.get(topic).map_or(0, Vec::len);
        assert_eq!(got, n, "{topic}: {got} messages for {n} ticks");
        let log: Vec<u64> = received[topic].iter().map(|m| m.0).collect();
        assert!(log.windows(2).all(|w| w[0] < w[1]), "{topic} in order");
    }
    // The shapes with the first tick and again on the first tick a trial second after the last
    // time, for a late viewer.
    let trial_s = rows[n - 1][t_col];
    let sent_t: Vec<f64> = received["/trial"]
        .iter()
        .map(|m| {
            let v: Value = serde_json::from_slice(&m.1).expect("JSON");
            v["t_s"].as_f64().expect("t_s")
        })
        .collect();
    let mut sent = sent_t[0];
    let mut resends = 0;
    for &t in &sent_t {
        if t - sent >= 1.0 {
            resends += 1;
            sent = t;
        }
    }
    assert!(resends >= 5, "{resends} resends in {trial_s} s");
    let arm = received.get("/arm").map_or(0, Vec::len);
    assert_eq!(arm, 1 + resends);
    assert!(received.get("/targets").map_or(0, Vec::len) >= arm);
    // The result, after the last tick.
    let result: Value = serde_json::from_slice(&received["/trial_result"][0].1).expect("JSON");
    assert_eq!(result["t_s"].as_f64(), sent_t.last().copied());
    assert!((trial_s - sent_t[n - 1]).abs() < 1e-9);
    assert_eq!(result["target"], "C1/top");
    let trials = std::fs::read_to_string(out.join("trials.csv")).expect("trials.csv");
    let mut lines = trials.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let row: Vec<&str> = lines.next().expect("a row").split(',').collect();
    let column = |n: &str| row[header.iter().position(|h| *h == n).expect("a column")];
    assert_eq!(column("success") == "1", result["success"] == json!(true));
    let completion: f64 = column("completion_time_s").parse().expect("a time");
    let sent_completion = result["completion_time_s"].as_f64().expect("a time");
    assert!(
        (completion - sent_completion).abs() < 1e-3,
        "{completion} {sent_completion}"
    );
    // The server's clock is the trial's.
    assert_eq!(times.len(), n);
    assert_eq!(times.last().copied(), end);
    assert!(times.windows(2).all(|w| w[0] < w[1]));
    // Paced at the speed asked for, not as fast as it runs.
    assert!(
        wall_s > 0.8 * trial_s / speed,
        "{wall_s} s for {trial_s} s at {speed}x"
    );
    // The tool's frame through /tf is ticks.csv's tool position on every tick.
    let mut worst = 0.0f64;
    for ((_, data), row) in received["/tf"].iter().zip(&rows) {
        let tf = FrameTransforms::decode(&data[..]).expect("FrameTransforms");
        let p = chain_to(&tf, "base_link", "tool").expect("a chain from base_link to tool");
        worst = worst.max((p - Vector3::new(row[x], row[y], row[z])).norm());
    }
    assert!(worst < 1e-6, "the frames miss the tool by {worst} m");
    // Each recogniser's answer on its tick, with a score for every target.
    let k = n / 2;
    let answer: Value = serde_json::from_slice(&received["/recognizers/hmm"][k].1).expect("JSON");
    assert_eq!(answer["labels"].as_array().map(Vec::len), Some(18));
    assert_eq!(answer["posterior"].as_array().map(Vec::len), Some(18));
    assert!((answer["t_s"].as_f64().expect("t_s") - rows[k][t_col]).abs() < 1e-12);
}

/// The position of `child` in `root`'s frame through one `/tf` message's transforms.
fn chain_to(tf: &FrameTransforms, root: &str, child: &str) -> Option<Vector3<f64>> {
    let mut frame = child.to_string();
    let mut p = Vector3::zeros();
    while frame != root {
        let t = tf.transforms.iter().find(|t| t.child_frame_id == frame)?;
        let (tr, ro) = (t.translation?, t.rotation?);
        let q = UnitQuaternion::from_quaternion(Quaternion::new(ro.w, ro.x, ro.y, ro.z));
        p = q * p + Vector3::new(tr.x, tr.y, tr.z);
        frame = t.parent_frame_id.clone();
    }
    Some(p)
}
