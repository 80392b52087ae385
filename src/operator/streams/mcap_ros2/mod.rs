//! ROS 2 MCAP: `geometry_msgs/msg/PoseStamped` and `sensor_msgs/msg/JointState` topics in CDR.
//!
//! The file is read front to back with the `mcap` crate's linear reader (chunks decompressed,
//! their CRCs checked before any record in them is used) up to the end of the data section.
//! Messages are decoded by hand: plain CDR, little- or big-endian as the 4-byte encapsulation
//! header says, each primitive aligned to its size counted from the end of that header, a
//! string as a `u32` length that counts its terminating NUL.
//!
//! # Files
//! - `mod.rs`: [`read_mcap`], [`mcap_topics`] and [`TopicInfo`];
//! - `reader.rs`: the linear read of the file up to the end of the data section;
//! - `scan.rs`: the schemas, channels and topics seen so far, and which are decoded;
//! - `decoder.rs`: a topic's messages turned into samples;
//! - `cdr.rs`: the plain-CDR reader of one message.

mod cdr;
mod decoder;
mod reader;
mod scan;

use std::fmt;
use std::io::Read;

use super::{
    summary::median_dt_or, ReadOptions, RecordedStream, StreamError, StreamFormat, StreamWarning,
};
use crate::kinematics::Chain;
use decoder::Kind;
use reader::{drive, End};
use scan::{Scan, Want};

/// The ROS 2 type name of a stamped pose.
pub const POSE_STAMPED_TYPE: &str = "geometry_msgs/msg/PoseStamped";
/// The ROS 2 type name of joint states.
pub const JOINT_STATE_TYPE: &str = "sensor_msgs/msg/JointState";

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
