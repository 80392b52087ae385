//! What has been seen of the file: its schemas and channels, the topics with their message
//! counts, and a decoder for each channel that is to be read.

use std::collections::{BTreeMap, HashMap};

use mcap::records::{op, Record};

use super::decoder::{Decoder, Kind};
use super::{TopicInfo, JOINT_STATE_TYPE, POSE_STAMPED_TYPE};
use crate::kinematics::Chain;
use crate::operator::streams::StreamError;

#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum Want {
    Nothing,
    Topic(String),
    OnlyPose,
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
pub(super) struct Scan<'c> {
    want: Want,
    chain: Option<&'c Chain>,
    schemas: HashMap<u16, String>,
    channels: BTreeMap<u16, ChannelEntry>,
    pub(super) decoders: Vec<Decoder>,
}

impl<'c> Scan<'c> {
    pub(super) fn new(want: Want, chain: Option<&'c Chain>) -> Self {
        Self {
            want,
            chain,
            schemas: HashMap::new(),
            channels: BTreeMap::new(),
            decoders: Vec::new(),
        }
    }

    pub(super) fn topics(&self) -> Vec<TopicInfo> {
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

    pub(super) fn record(
        &mut self,
        opcode: u8,
        data: &[u8],
        records: usize,
    ) -> Result<(), StreamError> {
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
