//! Recorded master-motion streams: readers for real haptic-device recordings.
//!
//! Four formats (see `data/recordings/README.md` for the shipped files and their faults):
//!
//! | format | reader | content |
//! |---|---|---|
//! | native pose CSV | [`read_pose_csv`] | `t,x,y,z,qx,qy,qz,qw,button`: s, m, unit quaternion scalar-last, 1 = clutch held |
//! | USF increment text | [`read_usf`] | `dx dy dz wx wy wz` per line: mm and degrees, no time, no clutch |
//! | device joint CSV | [`read_joint_csv`] | `t,<joint names>`: s and rad, with the device's [`Chain`] for FK |
//! | ROS 2 MCAP | [`read_mcap`] | a `geometry_msgs/msg/PoseStamped` or `sensor_msgs/msg/JointState` topic (CDR) |
//!
//! Each reader takes the whole input (`impl Read`), checks it, and returns a
//! [`RecordedStream`] of stylus poses in the device's base frame, which replays as an
//! [`InputSource`]. Bad input is a [`StreamError`] naming the line (or message) and field;
//! a fault the reader can step over (a cut last line) is a [`StreamWarning`] unless
//! [`ReadOptions::strict`] is set. No input makes a reader panic.

mod joint_csv;
mod mcap_ros2;
mod pose_csv;
mod summary;
mod text;
mod usf;

use std::fmt;
use std::io::Write;

use nalgebra::Vector3;

use crate::kinematics::{Chain, Pose};

use super::{InputSource, MasterSample, OperatorView};

pub use joint_csv::read_joint_csv;
pub use mcap_ros2::{mcap_topics, read_mcap, TopicInfo, JOINT_STATE_TYPE, POSE_STAMPED_TYPE};
pub use pose_csv::{read_pose_csv, write_pose_csv, POSE_CSV_HEADER};
pub use summary::{ClutchPeriod, DtStats, Gap, Step, StreamSummary, GAP_FACTOR};
pub use usf::read_usf;

/// The tolerance on `| |q| - 1 |` for a quaternion read from a file.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

/// The default sample rate of the USF increment text, Hz (the lab's pipeline).
pub const USF_DEFAULT_RATE_HZ: f64 = 100.0;

/// The formats of recorded master motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum StreamFormat {
    /// The native pose CSV, `t,x,y,z,qx,qy,qz,qw,button`.
    PoseCsv,
    /// The USF increment text, `dx dy dz wx wy wz` per line.
    Usf,
    /// Device joint angles, `t,<joint names>`, with the device's URDF.
    JointCsv,
    /// ROS 2 MCAP with CDR messages.
    Mcap,
}

impl StreamFormat {
    /// The format's name on the command line (`pose-csv`, `usf`, `joint-csv`, `mcap`).
    pub fn name(self) -> &'static str {
        match self {
            StreamFormat::PoseCsv => "pose-csv",
            StreamFormat::Usf => "usf",
            StreamFormat::JointCsv => "joint-csv",
            StreamFormat::Mcap => "mcap",
        }
    }
}

impl fmt::Display for StreamFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The magic bytes that open every MCAP file.
const MCAP_MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// The format of a stream, from its file name (may be `None`) and its first bytes.
///
/// The content decides when it is unambiguous (MCAP magic, a known CSV header, a first line
/// of six numbers); otherwise the extension (`.mcap`, `.txt`, `.csv`) does, so that the reader
/// then reports what is wrong with the content. A ROS 1 bag is recognised and refused.
pub fn detect_format(file_name: Option<&str>, head: &[u8]) -> Result<StreamFormat, StreamError> {
    if head.starts_with(MCAP_MAGIC) {
        return Ok(StreamFormat::Mcap);
    }
    if head.starts_with(b"#ROSBAG") {
        return Err(StreamError::UnknownFormat {
            reason:
                "this is a ROS 1 bag; convert it to MCAP first (`mcap convert IN.bag OUT.mcap`)"
                    .into(),
        });
    }
    let ext = file_name
        .and_then(|n| n.rsplit_once('.'))
        .map(|(_, e)| e.to_ascii_lowercase());
    let text = head.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(head);
    let first_line = text
        .split(|&b| b == b'\n')
        .next()
        .map(|l| String::from_utf8_lossy(l).trim().to_string())
        .unwrap_or_default();
    let fields: Vec<&str> = first_line.split(',').map(str::trim).collect();
    if fields.iter().copied().eq(POSE_CSV_HEADER.split(',')) {
        return Ok(StreamFormat::PoseCsv);
    }
    if fields.len() > 1 && fields[0] == "t" {
        return Ok(StreamFormat::JointCsv);
    }
    let tokens: Vec<&str> = first_line.split_whitespace().collect();
    if tokens.len() == usf::FIELDS.len() && tokens.iter().all(|t| t.parse::<f64>().is_ok()) {
        return Ok(StreamFormat::Usf);
    }
    match ext.as_deref() {
        Some("mcap") => Ok(StreamFormat::Mcap),
        Some("txt") => Ok(StreamFormat::Usf),
        Some("csv") => Ok(StreamFormat::PoseCsv),
        _ => Err(StreamError::UnknownFormat {
            reason: "neither the name nor the first line says which format it is".into(),
        }),
    }
}

/// How the readers treat faults they can step over, and the parameters a format lacks.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadOptions {
    /// Refuse a cut last line (or a cut MCAP file) instead of dropping it with a warning.
    pub strict: bool,
    /// The sample rate of the USF increment text, which has no timestamps, Hz.
    pub usf_rate_hz: f64,
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self {
            strict: false,
            usf_rate_hz: USF_DEFAULT_RATE_HZ,
        }
    }
}

/// Where in the input a problem is.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum Location {
    /// A line of a text file, counted from 1.
    Line(usize),
    /// A message of an MCAP topic, counted from 0 in file order on that topic.
    Message {
        /// The topic.
        topic: String,
        /// The message's index on that topic.
        index: usize,
    },
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(n) => write!(f, "line {n}"),
            Location::Message { topic, index } => write!(f, "topic `{topic}` message {index}"),
        }
    }
}

/// Errors of the stream readers. Each names where the problem is and which field.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum StreamError {
    /// The input could not be read.
    #[error("reading the input failed: {message}")]
    Io {
        /// The I/O error's message.
        message: String,
    },
    /// The input holds no samples.
    #[error("the input holds no samples{}", if *.header_only { " (only a header)" } else { "" })]
    Empty {
        /// Whether a header was there but no data row.
        header_only: bool,
    },
    /// The format could not be told from the name and content.
    #[error("cannot tell the stream's format: {reason}; give it with --format")]
    UnknownFormat {
        /// Why not.
        reason: String,
    },
    /// A line is not UTF-8 text.
    #[error("line {line}: not UTF-8 text")]
    NotText {
        /// The line, from 1.
        line: usize,
    },
    /// The header line is not the format's.
    #[error("line 1: unknown header `{found}`; expected `{expected}`")]
    UnknownHeader {
        /// The header the format has.
        expected: String,
        /// The first line of the input.
        found: String,
    },
    /// A line has the wrong number of fields.
    #[error("line {line}: {found} fields, expected {expected}")]
    ColumnCount {
        /// The line, from 1.
        line: usize,
        /// The number of fields the format has.
        expected: usize,
        /// The number found.
        found: usize,
    },
    /// The last line is cut short (no final newline, too few fields), and `strict` is set.
    #[error(
        "line {line}: the last line is cut short ({found} of {expected} fields, no final newline)"
    )]
    TruncatedLine {
        /// The line, from 1.
        line: usize,
        /// The number of fields the format has.
        expected: usize,
        /// The number found.
        found: usize,
    },
    /// A field is not a number.
    #[error("{at}, field `{field}`: `{text}` is not a number")]
    NotANumber {
        /// Where.
        at: Location,
        /// The field's name.
        field: String,
        /// What is there.
        text: String,
    },
    /// A field is NaN or infinite.
    #[error("{at}, field `{field}`: {value} is not finite")]
    NonFinite {
        /// Where.
        at: Location,
        /// The field's name.
        field: String,
        /// The value.
        value: f64,
    },
    /// The button field is not 0 or 1.
    #[error("line {line}, field `button`: `{text}`, expected 0 (released) or 1 (clutch held)")]
    BadButton {
        /// The line, from 1.
        line: usize,
        /// What is there.
        text: String,
    },
    /// A timestamp is not after the one before it.
    #[error("{at}, field `t`: t = {t_s} s is not after the previous sample's t = {previous_s} s")]
    TimeNotIncreasing {
        /// Where.
        at: Location,
        /// The sample's time, s.
        t_s: f64,
        /// The previous sample's time, s.
        previous_s: f64,
    },
    /// A quaternion's norm is off 1 by more than [`QUATERNION_NORM_TOLERANCE`].
    #[error("{at}, fields `qx,qy,qz,qw`: the quaternion's norm is {norm}, not 1 (tolerance 1e-6)")]
    NonUnitQuaternion {
        /// Where.
        at: Location,
        /// Its norm.
        norm: f64,
    },
    /// The joint names in the input are not the chain's.
    #[error("{at}: joint names `{}` do not match the chain's joints `{}`{}", found.join(","), expected.join(","), if *.in_order { " (in order)" } else { "" })]
    JointNames {
        /// Where.
        at: Location,
        /// The chain's joint names, base to tip.
        expected: Vec<String>,
        /// The names in the input.
        found: Vec<String>,
        /// Whether the order matters too (CSV columns) or only the names (JointState).
        in_order: bool,
    },
    /// The stream's format needs the device's kinematic chain (its URDF), and none was given.
    #[error("{what} holds joint angles: give the device's URDF with its base and tip links")]
    NeedsChain {
        /// What holds them.
        what: String,
    },
    /// The MCAP file is unreadable.
    #[error("the MCAP file is unreadable after {records} records: {message}")]
    Mcap {
        /// Records read before the problem.
        records: usize,
        /// The MCAP library's message.
        message: String,
    },
    /// The MCAP file ends in the middle of a record, and `strict` is set (or nothing was read).
    #[error("the MCAP file ends in the middle of a record (cut short) after {messages} messages on the topic")]
    McapTruncated {
        /// Messages on the topic before the cut.
        messages: usize,
    },
    /// The topic has no messages.
    #[error("topic `{topic}` has no messages")]
    NoMessages {
        /// The topic.
        topic: String,
    },
    /// The topic asked for is not in the MCAP file.
    #[error(
        "no topic `{topic}` in the MCAP file; its topics: {}",
        topic_list(available)
    )]
    TopicNotFound {
        /// The topic asked for.
        topic: String,
        /// The topics present.
        available: Vec<TopicInfo>,
    },
    /// No topic was given and the file has no single pose topic to choose.
    #[error("give the topic to read (the file has {} PoseStamped topics); its topics: {}", available.iter().filter(|t| t.schema == POSE_STAMPED_TYPE).count(), topic_list(available))]
    TopicNotGiven {
        /// The topics present.
        available: Vec<TopicInfo>,
    },
    /// The topic's message type is not one the reader knows.
    #[error("topic `{topic}` has message type `{schema}`; readable types are {POSE_STAMPED_TYPE} and {JOINT_STATE_TYPE}")]
    UnsupportedMessageType {
        /// The topic.
        topic: String,
        /// Its schema name (empty if it has none).
        schema: String,
    },
    /// The topic's message encoding is not CDR.
    #[error("topic `{topic}` has message encoding `{encoding}`; only `cdr` (ROS 2) is readable")]
    UnsupportedEncoding {
        /// The topic.
        topic: String,
        /// Its encoding.
        encoding: String,
    },
    /// A message does not decode as its type.
    #[error("{at}: the {schema} message does not decode: {reason}")]
    BadMessage {
        /// Where.
        at: Location,
        /// The message type.
        schema: String,
        /// What is wrong.
        reason: String,
    },
    /// An option is out of range.
    #[error("`{field}` = {value}: expected {expected}")]
    InvalidOption {
        /// The option's name.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
}

fn topic_list(topics: &[TopicInfo]) -> String {
    if topics.is_empty() {
        return "none".into();
    }
    topics
        .iter()
        .map(|t| t.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// A fault a reader stepped over. [`ReadOptions::strict`] turns each into an error.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum StreamWarning {
    /// The last line was cut short (no final newline, too few fields) and was dropped.
    TruncatedLastLine {
        /// The line, from 1.
        line: usize,
        /// The number of fields the format has.
        expected: usize,
        /// The number found.
        found: usize,
    },
    /// The MCAP file ends in the middle of a record; the messages before the cut were kept.
    TruncatedFile {
        /// Messages kept on the topic.
        messages: usize,
    },
    /// JointState messages name joints the chain does not have; they were ignored.
    ExtraJoints {
        /// The topic.
        topic: String,
        /// The names not on the chain.
        names: Vec<String>,
    },
}

impl fmt::Display for StreamWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StreamWarning::TruncatedLastLine {
                line,
                expected,
                found,
            } => write!(
                f,
                "line {line}: the last line is cut short ({found} of {expected} fields, no final \
                 newline); it was skipped (strict mode makes this an error)"
            ),
            StreamWarning::TruncatedFile { messages } => write!(
                f,
                "the MCAP file ends in the middle of a record; the {messages} messages before the \
                 cut were kept (strict mode makes this an error)"
            ),
            StreamWarning::ExtraJoints { topic, names } => write!(
                f,
                "topic `{topic}` names joints the chain does not have ({}); they were ignored",
                names.join(", ")
            ),
        }
    }
}

/// A recorded stream of master motion, read whole, replayed as an [`InputSource`].
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedStream {
    /// The format it was read from.
    pub format: StreamFormat,
    /// The samples, in time order: stylus poses in the device's base frame, metres.
    pub samples: Vec<MasterSample>,
    /// Faults the reader stepped over.
    pub warnings: Vec<StreamWarning>,
    /// The MCAP topic it was read from.
    pub topic: Option<String>,
    /// The frame the source names for the poses (`header.frame_id` of an MCAP pose topic).
    pub frame_id: Option<String>,
    /// The first sample's absolute time (the message's `header.stamp`), nanoseconds since the
    /// UNIX epoch, when the source has one; `t_s` counts from it.
    pub start_stamp_ns: Option<i64>,
    period_s: f64,
    cursor: usize,
    /// The quaternion `(x, y, z, w)` of each sample exactly as the source stored it (pose CSV,
    /// PoseStamped), so that writing the stream back reproduces the numbers; empty otherwise.
    source_quaternions: Vec<[f64; 4]>,
}

impl RecordedStream {
    /// A stream of the given samples; the sample period is the median time step (or
    /// `1 / USF_DEFAULT_RATE_HZ` with fewer than two samples).
    pub fn from_samples(format: StreamFormat, samples: Vec<MasterSample>) -> Self {
        let period_s = summary::median_dt_or(&samples);
        Self::with_period(format, samples, period_s)
    }

    fn with_period(format: StreamFormat, samples: Vec<MasterSample>, period_s: f64) -> Self {
        Self {
            format,
            samples,
            warnings: Vec::new(),
            topic: None,
            frame_id: None,
            start_stamp_ns: None,
            period_s,
            cursor: 0,
            source_quaternions: Vec::new(),
        }
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Time from the first sample to the last, seconds.
    pub fn duration_s(&self) -> f64 {
        match (self.samples.first(), self.samples.last()) {
            (Some(a), Some(b)) => b.t_s - a.t_s,
            _ => 0.0,
        }
    }

    /// Starts the replay over from the first sample.
    pub fn rewind(&mut self) {
        self.cursor = 0;
    }

    /// What a user checks first: rate and jitter, gaps, clutch periods, ranges.
    pub fn summary(&self) -> StreamSummary {
        summary::summarize(self)
    }

    /// Writes the stream as the native pose CSV (see [`write_pose_csv`]).
    ///
    /// Where the source stored a quaternion and the sample's pose is still the one read, that
    /// quaternion is written (sign chosen so that `qw >= 0`), so that a pose CSV or a
    /// PoseStamped topic converts without touching its numbers and reads back identical.
    pub fn write_pose_csv(&self, out: impl Write) -> std::io::Result<()> {
        let stored = (self.source_quaternions.len() == self.samples.len())
            .then_some(&self.source_quaternions[..]);
        pose_csv::write_rows(&self.samples, stored, out)
    }
}

impl InputSource for RecordedStream {
    /// The next recorded sample; the view is ignored (replay is open loop).
    fn next_sample(&mut self, _view: &OperatorView) -> Option<MasterSample> {
        let sample = self.samples.get(self.cursor).copied()?;
        self.cursor += 1;
        Some(sample)
    }

    fn sample_period_s(&self) -> f64 {
        self.period_s
    }
}

/// Reads a stream of any format; `topic` applies to MCAP, `chain` to joint angles.
pub fn read_stream(
    format: StreamFormat,
    reader: impl std::io::Read,
    topic: Option<&str>,
    chain: Option<&Chain>,
    options: &ReadOptions,
) -> Result<RecordedStream, StreamError> {
    match format {
        StreamFormat::PoseCsv => read_pose_csv(reader, options),
        StreamFormat::Usf => read_usf(reader, options),
        StreamFormat::JointCsv => match chain {
            Some(chain) => read_joint_csv(reader, chain, options),
            None => Err(StreamError::NeedsChain {
                what: "a joint CSV".into(),
            }),
        },
        StreamFormat::Mcap => read_mcap(reader, topic, chain, options),
    }
}

fn read_all(mut reader: impl std::io::Read) -> Result<Vec<u8>, StreamError> {
    let mut bytes = Vec::new();
    reader
        .read_to_end(&mut bytes)
        .map_err(|e| StreamError::Io {
            message: e.to_string(),
        })?;
    Ok(bytes)
}

/// Checks that `t_s` comes after `previous` (if any).
fn check_time(
    at: impl FnOnce() -> Location,
    t_s: f64,
    previous: Option<f64>,
) -> Result<(), StreamError> {
    match previous {
        Some(p) if t_s <= p => Err(StreamError::TimeNotIncreasing {
            at: at(),
            t_s,
            previous_s: p,
        }),
        _ => Ok(()),
    }
}

/// The stylus pose from a position and a quaternion `(x, y, z, w)` as a file stores them,
/// refusing a quaternion whose norm is off 1 by more than [`QUATERNION_NORM_TOLERANCE`].
fn pose_from_stored(
    at: impl FnOnce() -> Location,
    position: [f64; 3],
    q: [f64; 4],
) -> Result<Pose, StreamError> {
    let q = nalgebra::Quaternion::new(q[3], q[0], q[1], q[2]);
    let norm = q.norm();
    // Written so that a NaN norm is refused too.
    let within = (norm - 1.0).abs() <= QUATERNION_NORM_TOLERANCE;
    if !within {
        return Err(StreamError::NonUnitQuaternion { at: at(), norm });
    }
    Ok(stored_pose(position, q))
}

/// The pose of a stored quaternion of acceptable norm (the one path from stored numbers to a
/// pose, so that the writer can tell whether a pose is still the stored one).
fn stored_pose(position: [f64; 3], q: nalgebra::Quaternion<f64>) -> Pose {
    let unit = nalgebra::UnitQuaternion::new_unchecked(q / q.norm());
    Pose::from_quaternion(&unit, Vector3::from(position))
}
