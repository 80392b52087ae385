//! Builds small ROS 2 MCAP files for the tests: a plain-CDR encoder for PoseStamped and
//! JointState, and a writer for one or more topics.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::io::Cursor;

use mcap::records::MessageHeader;

/// A little-endian plain-CDR encoder (alignment counted after the 4-byte header).
#[derive(Default)]
pub struct Cdr {
    body: Vec<u8>,
}

impl Cdr {
    pub fn new() -> Self {
        Self::default()
    }
    fn align(&mut self, n: usize) {
        while !self.body.len().is_multiple_of(n) {
            self.body.push(0);
        }
    }
    pub fn u32(&mut self, v: u32) -> &mut Self {
        self.align(4);
        self.body.extend(v.to_le_bytes());
        self
    }
    pub fn i32(&mut self, v: i32) -> &mut Self {
        self.align(4);
        self.body.extend(v.to_le_bytes());
        self
    }
    pub fn f64(&mut self, v: f64) -> &mut Self {
        self.align(8);
        self.body.extend(v.to_le_bytes());
        self
    }
    pub fn string(&mut self, s: &str) -> &mut Self {
        self.u32(s.len() as u32 + 1);
        self.body.extend(s.as_bytes());
        self.body.push(0);
        self
    }
    pub fn finish(&self) -> Vec<u8> {
        let mut out = vec![0, 1, 0, 0];
        out.extend(&self.body);
        out
    }
}

/// A `geometry_msgs/msg/PoseStamped` at `stamp_ns`: position, quaternion `(x, y, z, w)`.
pub fn pose_stamped(stamp_ns: i64, frame: &str, p: [f64; 3], q: [f64; 4]) -> Vec<u8> {
    let mut c = Cdr::new();
    c.i32((stamp_ns.div_euclid(1_000_000_000)) as i32)
        .u32(stamp_ns.rem_euclid(1_000_000_000) as u32)
        .string(frame);
    for v in p.iter().chain(&q) {
        c.f64(*v);
    }
    c.finish()
}

/// A `sensor_msgs/msg/JointState` at `stamp_ns` with names and positions (no velocity or
/// effort).
pub fn joint_state(stamp_ns: i64, names: &[&str], q: &[f64]) -> Vec<u8> {
    let mut c = Cdr::new();
    c.i32((stamp_ns.div_euclid(1_000_000_000)) as i32)
        .u32(stamp_ns.rem_euclid(1_000_000_000) as u32)
        .string("");
    c.u32(names.len() as u32);
    for n in names {
        c.string(n);
    }
    c.u32(q.len() as u32);
    for v in q {
        c.f64(*v);
    }
    c.u32(0).u32(0);
    c.finish()
}

/// One topic of a test file: name, schema name, message encoding, messages.
pub struct Topic {
    pub name: String,
    pub schema: String,
    pub encoding: String,
    pub messages: Vec<Vec<u8>>,
}

impl Topic {
    pub fn new(name: &str, schema: &str, messages: Vec<Vec<u8>>) -> Self {
        Self {
            name: name.into(),
            schema: schema.into(),
            encoding: "cdr".into(),
            messages,
        }
    }
}

/// How a test file is laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// zstd-compressed chunks (as the shipped file).
    Zstd,
    /// Uncompressed chunks.
    Plain,
    /// No chunks: every record at the top level.
    Unchunked,
}

/// An MCAP file holding the topics, messages interleaved.
pub fn mcap(topics: &[Topic], layout: Layout) -> Vec<u8> {
    let options = mcap::WriteOptions::new()
        .profile("ros2")
        .compression(match layout {
            Layout::Zstd => Some(mcap::Compression::Zstd),
            _ => None,
        })
        .use_chunks(layout != Layout::Unchunked);
    let mut w = options.create(Cursor::new(Vec::new())).unwrap();
    let mut ids = Vec::new();
    for t in topics {
        let schema = if t.schema.is_empty() {
            0
        } else {
            w.add_schema(&t.schema, "ros2msg", b"").unwrap()
        };
        ids.push(
            w.add_channel(schema, &t.name, &t.encoding, &BTreeMap::new())
                .unwrap(),
        );
    }
    let longest = topics.iter().map(|t| t.messages.len()).max().unwrap_or(0);
    let mut seq = 0;
    for k in 0..longest {
        for (t, &id) in topics.iter().zip(&ids) {
            if let Some(m) = t.messages.get(k) {
                seq += 1;
                w.write_to_known_channel(
                    &MessageHeader {
                        channel_id: id,
                        sequence: seq,
                        log_time: k as u64 * 10_000_000,
                        publish_time: k as u64 * 10_000_000,
                    },
                    m,
                )
                .unwrap();
            }
        }
    }
    w.finish().unwrap();
    w.into_inner().into_inner()
}
