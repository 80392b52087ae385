//! ROS 2 MCAP: `geometry_msgs/msg/PoseStamped` and `sensor_msgs/msg/JointState` topics in CDR.
//!
//! The file is read front to back with the `mcap` crate's linear reader (chunks decompressed,
//! their CRCs checked before any record in them is used) up to the end of the data section.
//! Messages are decoded by hand: plain CDR, little- or big-endian as the 4-byte encapsulation
//! header says, each primitive aligned to its size counted from the end of that header, a
//! string as a `u32` length that counts its terminating NUL.

use std::collections::{BTreeMap, HashMap};
use std::fmt;
use std::io::Read;

use mcap::records::{op, Record};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use mcap::McapError;

use super::{
    pose_from_stored, summary::median_dt_or, Location, ReadOptions, RecordedStream, StreamError,
    StreamFormat, StreamWarning,
};
use crate::kinematics::{Chain, ChainWorkspace};
use crate::operator::{Buttons, MasterSample};

/// The ROS 2 type name of a stamped pose.
pub const POSE_STAMPED_TYPE: &str = "geometry_msgs/msg/PoseStamped";
/// The ROS 2 type name of joint states.
pub const JOINT_STATE_TYPE: &str = "sensor_msgs/msg/JointState";

/// The largest record (a message, or the records of a decompressed chunk) the reader accepts.
const RECORD_LIMIT_BYTES: usize = 64 << 20;
/// The most bytes asked of the reader at a time.
const READ_BLOCK_BYTES: usize = 1 << 20;

/// A topic of an MCAP file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicInfo {
    /// The topic's name.
    pub topic: String,
    /// Its message type (schema name; empty if the channel has no schema).
    pub schema: String,
    /// Its message encoding (`cdr` for ROS 2).
    pub message_encoding: String,
    /// Messages on it in the data section (up to a problem, if reading stopped at one).
    pub messages: usize,
}

impl fmt::Display for TopicInfo {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let schema = if self.schema.is_empty() {
            "no schema"
        } else {
            &self.schema
        };
        write!(f, "{} ({schema}, {} messages)", self.topic, self.messages)
    }
}

/// Lists the topics of an MCAP file, with their types and message counts.
pub fn mcap_topics(reader: impl Read) -> Result<Vec<TopicInfo>, StreamError> {
    let mut scan = Scan::new(Want::Nothing, None);
    drive(reader, &mut scan)?;
    Ok(scan.topics())
}

/// Reads one topic of a ROS 2 MCAP file.
///
/// `topic` names it; without one, the file's only `PoseStamped` topic is read. Poses are taken
/// as they are (the frame is `header.frame_id`, kept in [`RecordedStream::frame_id`]);
/// `JointState` positions go through `chain`'s forward kinematics, matched to the chain's
/// joints by name (each must be present; names the chain lacks are ignored with a warning).
/// Times are `header.stamp`, counted from the first message's; they must increase. The files
/// carry no buttons: the clutch is held throughout.
///
/// A missing topic is an error listing the topics present; an unknown message type or a
/// non-CDR encoding is an error naming the topic and type. A file cut short keeps the messages
/// before the cut with a warning, or is refused when [`ReadOptions::strict`] is set.
pub fn read_mcap(
    reader: impl Read,
    topic: Option<&str>,
    chain: Option<&Chain>,
    options: &ReadOptions,
) -> Result<RecordedStream, StreamError> {
    let want = match topic {
        Some(t) => Want::Topic(t.to_string()),
        None => Want::OnlyPose,
    };
    let mut scan = Scan::new(want, chain);
    let end = drive(reader, &mut scan)?;
    let topics = scan.topics();
    let cut_before_topic = || StreamError::McapTruncated { messages: 0 };
    let index = match topic {
        Some(t) => scan
            .decoders
            .iter()
            .position(|d| d.topic == t)
            .ok_or_else(|| match end {
                End::Truncated => cut_before_topic(),
                End::Complete => StreamError::TopicNotFound {
                    topic: t.to_string(),
                    available: topics.clone(),
                },
            })?,
        None => {
            let poses: Vec<usize> = (0..scan.decoders.len())
                .filter(|&i| scan.decoders[i].kind == Kind::Pose)
                .collect();
            match poses[..] {
                [one] => one,
                [] if end == End::Truncated => return Err(cut_before_topic()),
                _ => return Err(StreamError::TopicNotGiven { available: topics }),
            }
        }
    };
    let decoder = scan.decoders.swap_remove(index);
    if let Some(err) = decoder.error {
        return Err(err);
    }
    let mut warnings = decoder.warnings;
    if end == End::Truncated {
        if options.strict || decoder.samples.is_empty() {
            return Err(StreamError::McapTruncated {
                messages: decoder.samples.len(),
            });
        }
        warnings.push(StreamWarning::TruncatedFile {
            messages: decoder.samples.len(),
        });
    }
    if decoder.samples.is_empty() {
        return Err(StreamError::NoMessages {
            topic: decoder.topic,
        });
    }
    let period = median_dt_or(&decoder.samples);
    let mut stream = RecordedStream::with_period(StreamFormat::Mcap, decoder.samples, period);
    stream.warnings = warnings;
    stream.topic = Some(decoder.topic);
    stream.frame_id = decoder.frame_id;
    stream.start_stamp_ns = decoder.first_ns;
    stream.source_quaternions = decoder.quaternions;
    Ok(stream)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum End {
    Complete,
    Truncated,
}

/// Feeds `reader` through mcap's linear reader, handing every record of the data section to
/// `scan`, and stops at the data end record.
fn drive(mut reader: impl Read, scan: &mut Scan<'_>) -> Result<End, StreamError> {
    let options = LinearReaderOptions::default()
        .with_validate_chunk_crcs(true)
        .with_prevalidate_chunk_crcs(true)
        .with_record_length_limit(RECORD_LIMIT_BYTES);
    let mut linear = LinearReader::new_with_options(options);
    let mut total = 0usize;
    let mut records = 0usize;
    while let Some(event) = linear.next_event() {
        match event {
            Ok(LinearReadEvent::ReadRequest(need)) => {
                let buf = linear.insert(need.clamp(1, READ_BLOCK_BYTES));
                let n = loop {
                    match reader.read(buf) {
                        Ok(n) => break n,
                        Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                        Err(e) => {
                            return Err(StreamError::Io {
                                message: e.to_string(),
                            })
                        }
                    }
                };
                if n == 0 && total == 0 {
                    return Err(StreamError::Empty { header_only: false });
                }
                total += n;
                linear.notify_read(n);
            }
            Ok(LinearReadEvent::Record { opcode, data }) => {
                if opcode == op::DATA_END {
                    return Ok(End::Complete);
                }
                scan.record(opcode, data, records)?;
                records += 1;
            }
            Err(McapError::UnexpectedEof) => return Ok(End::Truncated),
            Err(e) => {
                return Err(StreamError::Mcap {
                    records,
                    message: e.to_string(),
                })
            }
        }
    }
    Ok(End::Complete)
}

#[derive(Debug, Clone, PartialEq, Eq)]
enum Want {
    Nothing,
    Topic(String),
    OnlyPose,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Pose,
    Joints,
}

impl Kind {
    fn type_name(self) -> &'static str {
        match self {
            Kind::Pose => POSE_STAMPED_TYPE,
            Kind::Joints => JOINT_STATE_TYPE,
        }
    }
}

struct ChannelEntry {
    topic: String,
    schema_id: u16,
    schema: String,
    message_encoding: String,
    messages: usize,
    decoder: Option<usize>,
}

/// What has been seen of the file so far.
struct Scan<'c> {
    want: Want,
    chain: Option<&'c Chain>,
    schemas: HashMap<u16, String>,
    channels: BTreeMap<u16, ChannelEntry>,
    decoders: Vec<Decoder>,
}

impl<'c> Scan<'c> {
    fn new(want: Want, chain: Option<&'c Chain>) -> Self {
        Self {
            want,
            chain,
            schemas: HashMap::new(),
            channels: BTreeMap::new(),
            decoders: Vec::new(),
        }
    }

    fn topics(&self) -> Vec<TopicInfo> {
        let mut by_topic: BTreeMap<(&str, &str), TopicInfo> = BTreeMap::new();
        for c in self.channels.values() {
            by_topic
                .entry((&c.topic, &c.schema))
                .or_insert_with(|| TopicInfo {
                    topic: c.topic.clone(),
                    schema: c.schema.clone(),
                    message_encoding: c.message_encoding.clone(),
                    messages: 0,
                })
                .messages += c.messages;
        }
        by_topic.into_values().collect()
    }

    fn record(&mut self, opcode: u8, data: &[u8], records: usize) -> Result<(), StreamError> {
        if !matches!(opcode, op::SCHEMA | op::CHANNEL | op::MESSAGE) {
            return Ok(());
        }
        let bad = |message: String| StreamError::Mcap { records, message };
        match mcap::parse_record(opcode, data).map_err(|e| bad(e.to_string()))? {
            Record::Schema { header, .. } => {
                if header.id == 0 {
                    return Err(bad("a schema has the reserved id 0".into()));
                }
                match self.schemas.get(&header.id) {
                    Some(name) if *name != header.name => {
                        return Err(bad(format!(
                            "schema {} is defined twice, as `{name}` and as `{}`",
                            header.id, header.name
                        )))
                    }
                    Some(_) => {}
                    None => {
                        self.schemas.insert(header.id, header.name);
                    }
                }
            }
            Record::Channel(ch) => {
                let schema = match ch.schema_id {
                    0 => String::new(),
                    id => self.schemas.get(&id).cloned().ok_or_else(|| {
                        bad(format!(
                            "channel `{}` refers to schema {id}, which is not defined before it",
                            ch.topic
                        ))
                    })?,
                };
                if let Some(old) = self.channels.get(&ch.id) {
                    if old.topic != ch.topic
                        || old.schema_id != ch.schema_id
                        || old.message_encoding != ch.message_encoding
                    {
                        return Err(bad(format!(
                            "channel {} is defined twice, as `{}` and as `{}`",
                            ch.id, old.topic, ch.topic
                        )));
                    }
                    return Ok(());
                }
                let decoder = self.decoder_for(&ch.topic, &schema, &ch.message_encoding)?;
                self.channels.insert(
                    ch.id,
                    ChannelEntry {
                        topic: ch.topic,
                        schema_id: ch.schema_id,
                        schema,
                        message_encoding: ch.message_encoding,
                        messages: 0,
                        decoder,
                    },
                );
            }
            Record::Message { header, data } => {
                let entry = self.channels.get_mut(&header.channel_id).ok_or_else(|| {
                    bad(format!(
                        "a message is on channel {}, which is not defined before it",
                        header.channel_id
                    ))
                })?;
                entry.messages += 1;
                if let Some(i) = entry.decoder {
                    let decoder = &mut self.decoders[i];
                    decoder.message(&data, self.chain);
                    if matches!(self.want, Want::Topic(_)) {
                        if let Some(err) = decoder.error.take() {
                            return Err(err);
                        }
                    }
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// The decoder for a newly defined channel, or `None` if it is not to be read.
    fn decoder_for(
        &mut self,
        topic: &str,
        schema: &str,
        encoding: &str,
    ) -> Result<Option<usize>, StreamError> {
        let kind = match schema {
            POSE_STAMPED_TYPE => Some(Kind::Pose),
            JOINT_STATE_TYPE => Some(Kind::Joints),
            _ => None,
        };
        let wanted = match &self.want {
            Want::Nothing => false,
            Want::Topic(t) => t == topic,
            Want::OnlyPose => kind == Some(Kind::Pose) && encoding == "cdr",
        };
        if !wanted {
            return Ok(None);
        }
        let Some(kind) = kind else {
            return Err(StreamError::UnsupportedMessageType {
                topic: topic.into(),
                schema: schema.into(),
            });
        };
        if encoding != "cdr" {
            return Err(StreamError::UnsupportedEncoding {
                topic: topic.into(),
                encoding: encoding.into(),
            });
        }
        if kind == Kind::Joints && self.chain.is_none() {
            return Err(StreamError::NeedsChain {
                what: format!("topic `{topic}` ({JOINT_STATE_TYPE})"),
            });
        }
        if let Some(i) = self.decoders.iter().position(|d| d.topic == topic) {
            if self.decoders[i].kind != kind {
                return Err(StreamError::Mcap {
                    records: 0,
                    message: format!("topic `{topic}` is declared with two message types"),
                });
            }
            return Ok(Some(i));
        }
        self.decoders.push(Decoder::new(topic, kind, self.chain));
        Ok(Some(self.decoders.len() - 1))
    }
}

/// Turns the messages of one topic into samples.
struct Decoder {
    topic: String,
    kind: Kind,
    samples: Vec<MasterSample>,
    warnings: Vec<StreamWarning>,
    error: Option<StreamError>,
    failed: bool,
    index: usize,
    first_ns: Option<i64>,
    previous_ns: Option<i64>,
    frame_id: Option<String>,
    /// PoseStamped: each sample's quaternion as stored.
    quaternions: Vec<[f64; 4]>,
    /// JointState: the names of the last message, and for each chain joint its index there.
    names: Vec<String>,
    map: Vec<usize>,
    q: Vec<f64>,
    ws: Option<ChainWorkspace>,
}

impl Decoder {
    fn new(topic: &str, kind: Kind, chain: Option<&Chain>) -> Self {
        Self {
            topic: topic.to_string(),
            kind,
            samples: Vec::new(),
            warnings: Vec::new(),
            error: None,
            failed: false,
            index: 0,
            first_ns: None,
            previous_ns: None,
            frame_id: None,
            quaternions: Vec::new(),
            names: Vec::new(),
            map: Vec::new(),
            q: chain.map(|c| vec![0.0; c.dof()]).unwrap_or_default(),
            ws: chain.map(ChainWorkspace::new),
        }
    }

    fn at(&self) -> Location {
        Location::Message {
            topic: self.topic.clone(),
            index: self.index,
        }
    }

    fn message(&mut self, data: &[u8], chain: Option<&Chain>) {
        if self.failed {
            return;
        }
        let result = match self.kind {
            Kind::Pose => self.pose(data),
            Kind::Joints => self.joints(data, chain),
        };
        match result {
            Ok(sample) => self.samples.push(sample),
            Err(err) => {
                self.error = Some(err);
                self.failed = true;
            }
        }
        self.index += 1;
    }

    fn bad(&self, reason: String) -> StreamError {
        StreamError::BadMessage {
            at: self.at(),
            schema: self.kind.type_name().into(),
            reason,
        }
    }

    /// `std_msgs/msg/Header`: the stamp as nanoseconds, and the frame id.
    fn header<'a>(&mut self, c: &mut Cdr<'a>) -> Result<(f64, &'a str), StreamError> {
        let sec = c.i32("header.stamp.sec").map_err(|r| self.bad(r))?;
        let nanosec = c.u32("header.stamp.nanosec").map_err(|r| self.bad(r))?;
        if nanosec >= 1_000_000_000 {
            return Err(self.bad(format!("header.stamp.nanosec = {nanosec} is not below 1e9")));
        }
        let frame = c.string("header.frame_id").map_err(|r| self.bad(r))?;
        let ns = i64::from(sec) * 1_000_000_000 + i64::from(nanosec);
        let first = *self.first_ns.get_or_insert(ns);
        // Exact integer nanoseconds, one rounding: equal to the decimal seconds of a CSV.
        let t_s = (ns - first) as f64 / 1e9;
        if let Some(previous) = self.previous_ns {
            if ns <= previous {
                return Err(StreamError::TimeNotIncreasing {
                    at: self.at(),
                    t_s,
                    previous_s: (previous - first) as f64 / 1e9,
                });
            }
        }
        self.previous_ns = Some(ns);
        Ok((t_s, frame))
    }

    fn finite(&self, field: &str, value: f64) -> Result<f64, StreamError> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(StreamError::NonFinite {
                at: self.at(),
                field: field.into(),
                value,
            })
        }
    }

    fn pose(&mut self, data: &[u8]) -> Result<MasterSample, StreamError> {
        const FIELDS: [&str; 7] = [
            "pose.position.x",
            "pose.position.y",
            "pose.position.z",
            "pose.orientation.x",
            "pose.orientation.y",
            "pose.orientation.z",
            "pose.orientation.w",
        ];
        let mut c = Cdr::new(data).map_err(|r| self.bad(r))?;
        let (t_s, frame) = self.header(&mut c)?;
        if self.frame_id.is_none() {
            self.frame_id = Some(frame.to_string());
        }
        let mut v = [0.0; 7];
        for (k, value) in v.iter_mut().enumerate() {
            let raw = c.f64(FIELDS[k]).map_err(|r| self.bad(r))?;
            *value = self.finite(FIELDS[k], raw)?;
        }
        let q = [v[3], v[4], v[5], v[6]];
        let pose = pose_from_stored(|| self.at(), [v[0], v[1], v[2]], q)?;
        self.quaternions.push(q);
        Ok(MasterSample {
            t_s,
            pose,
            buttons: Buttons::CLUTCH,
        })
    }

    fn joints(&mut self, data: &[u8], chain: Option<&Chain>) -> Result<MasterSample, StreamError> {
        let (Some(chain), Some(mut ws)) = (chain, self.ws.take()) else {
            return Err(StreamError::NeedsChain {
                what: format!("topic `{}` ({JOINT_STATE_TYPE})", self.topic),
            });
        };
        let result = self.joints_with(data, chain, &mut ws);
        self.ws = Some(ws);
        result
    }

    fn joints_with(
        &mut self,
        data: &[u8],
        chain: &Chain,
        ws: &mut ChainWorkspace,
    ) -> Result<MasterSample, StreamError> {
        let mut c = Cdr::new(data).map_err(|r| self.bad(r))?;
        let (t_s, _frame) = self.header(&mut c)?;
        let count = c.count("name", 4).map_err(|r| self.bad(r))?;
        let mut same = count == self.names.len();
        let start = c.pos;
        for k in 0..count {
            let name = c.string("name").map_err(|r| self.bad(r))?;
            same = same && self.names[k] == name;
        }
        if !same {
            let end = c.pos;
            c.pos = start;
            let mut names = Vec::with_capacity(count);
            for _ in 0..count {
                names.push(c.string("name").map_err(|r| self.bad(r))?.to_string());
            }
            debug_assert_eq!(c.pos, end);
            self.set_names(names, chain)?;
        }
        let n = c.count("position", 8).map_err(|r| self.bad(r))?;
        if n != count {
            return Err(self.bad(format!("{n} positions for {count} names")));
        }
        // Read each chain joint's position where its name is: element k of the f64 array.
        let pos_start = c.pos;
        for (j, &k) in self.map.iter().enumerate() {
            c.pos = pos_start;
            c.align(8);
            c.pos += 8 * k;
            let raw = c.f64("position").map_err(|r| self.bad(r))?;
            self.q[j] = self.finite(&format!("position[{}]", self.names[k]), raw)?;
        }
        let pose = chain.forward(&self.q, ws);
        Ok(MasterSample {
            t_s,
            pose,
            buttons: Buttons::CLUTCH,
        })
    }

    fn set_names(&mut self, names: Vec<String>, chain: &Chain) -> Result<(), StreamError> {
        let mut map = Vec::with_capacity(chain.dof());
        for joint in chain.joint_names() {
            match names.iter().position(|n| n == joint) {
                Some(k) => map.push(k),
                None => {
                    return Err(StreamError::JointNames {
                        at: self.at(),
                        expected: chain.joint_names().iter().map(|s| s.to_string()).collect(),
                        found: names,
                        in_order: false,
                    })
                }
            }
        }
        let extra: Vec<String> = names
            .iter()
            .filter(|n| !chain.joint_names().contains(&n.as_str()))
            .cloned()
            .collect();
        if !extra.is_empty()
            && !self
                .warnings
                .iter()
                .any(|w| matches!(w, StreamWarning::ExtraJoints { .. }))
        {
            self.warnings.push(StreamWarning::ExtraJoints {
                topic: self.topic.clone(),
                names: extra,
            });
        }
        self.map = map;
        self.names = names;
        Ok(())
    }
}

/// A plain-CDR reader over one message.
struct Cdr<'a> {
    buf: &'a [u8],
    pos: usize,
    big_endian: bool,
}

impl<'a> Cdr<'a> {
    fn new(data: &'a [u8]) -> Result<Self, String> {
        let (head, buf) = data
            .split_first_chunk::<4>()
            .ok_or_else(|| "it is shorter than the 4-byte CDR header".to_string())?;
        let big_endian = match (head[0], head[1]) {
            (0, 0) => true,
            (0, 1) => false,
            (a, b) => {
                return Err(format!(
                    "its CDR header {a:02x}{b:02x} is not plain CDR (0000 big-endian, 0001 \
                     little-endian)"
                ))
            }
        };
        Ok(Self {
            buf,
            pos: 0,
            big_endian,
        })
    }

    fn align(&mut self, n: usize) {
        let r = self.pos % n;
        if r != 0 {
            self.pos = self.pos.saturating_add(n - r);
        }
    }

    fn take<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        self.align(N);
        let bytes = self
            .buf
            .get(self.pos..)
            .and_then(|rest| rest.first_chunk::<N>())
            .ok_or_else(|| format!("it ends inside `{what}`"))?;
        self.pos += N;
        Ok(*bytes)
    }

    fn u32(&mut self, what: &str) -> Result<u32, String> {
        let b = self.take::<4>(what)?;
        Ok(if self.big_endian {
            u32::from_be_bytes(b)
        } else {
            u32::from_le_bytes(b)
        })
    }

    fn i32(&mut self, what: &str) -> Result<i32, String> {
        let b = self.take::<4>(what)?;
        Ok(if self.big_endian {
            i32::from_be_bytes(b)
        } else {
            i32::from_le_bytes(b)
        })
    }

    fn f64(&mut self, what: &str) -> Result<f64, String> {
        let b = self.take::<8>(what)?;
        Ok(if self.big_endian {
            f64::from_be_bytes(b)
        } else {
            f64::from_le_bytes(b)
        })
    }

    /// A string: `u32` length counting the terminating NUL, then the bytes.
    fn string(&mut self, what: &str) -> Result<&'a str, String> {
        let len = self.u32(what)? as usize;
        let bytes = self
            .buf
            .get(self.pos..)
            .and_then(|rest| rest.get(..len))
            .ok_or_else(|| format!("it ends inside `{what}`"))?;
        self.pos += len;
        let bytes = match bytes.split_last() {
            None => bytes,
            Some((0, body)) => body,
            Some(_) => return Err(format!("`{what}` does not end with a NUL")),
        };
        std::str::from_utf8(bytes).map_err(|_| format!("`{what}` is not UTF-8"))
    }

    /// A sequence length whose elements take at least `min_size` bytes each.
    fn count(&mut self, what: &str, min_size: usize) -> Result<usize, String> {
        let n = self.u32(what)? as usize;
        let left = self.buf.len().saturating_sub(self.pos);
        if n.saturating_mul(min_size) > left {
            return Err(format!(
                "`{what}` claims {n} elements, more than the {left} bytes left hold"
            ));
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cdr_reads_aligned_little_and_big_endian() {
        // sec, nanosec, "ab\0", pad to 16, one f64.
        let mut le = vec![0, 1, 0, 0];
        le.extend(7i32.to_le_bytes());
        le.extend(9u32.to_le_bytes());
        le.extend(3u32.to_le_bytes());
        le.extend(b"ab\0");
        le.extend([0; 1]);
        le.extend(1.5f64.to_le_bytes());
        let mut c = Cdr::new(&le).unwrap();
        assert_eq!(c.i32("a").unwrap(), 7);
        assert_eq!(c.u32("b").unwrap(), 9);
        assert_eq!(c.string("s").unwrap(), "ab");
        assert_eq!(c.f64("x").unwrap(), 1.5);
        assert!(c.f64("y").is_err());

        let mut be = vec![0, 0, 0, 0];
        be.extend(7i32.to_be_bytes());
        be.extend([0; 4]);
        be.extend(2.5f64.to_be_bytes());
        let mut c = Cdr::new(&be).unwrap();
        assert_eq!(c.i32("a").unwrap(), 7);
        assert_eq!(c.f64("x").unwrap(), 2.5);
    }

    #[test]
    fn cdr_refuses_bad_headers_and_overlong_sequences() {
        assert!(Cdr::new(&[0, 1]).is_err());
        assert!(Cdr::new(&[0, 7, 0, 0]).is_err());
        let mut data = vec![0, 1, 0, 0];
        data.extend(u32::MAX.to_le_bytes());
        let mut c = Cdr::new(&data).unwrap();
        assert!(c.count("name", 4).is_err());
        let mut c = Cdr::new(&data).unwrap();
        assert!(c.string("s").is_err());
    }
}
