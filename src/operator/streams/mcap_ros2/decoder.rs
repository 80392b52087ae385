//! A topic's messages turned into samples: `PoseStamped` poses as stored, `JointState` positions
//! through the chain's forward kinematics, with the stamps, the frame id and the checks.

use super::cdr::Cdr;
use super::{JOINT_STATE_TYPE, POSE_STAMPED_TYPE};
use crate::kinematics::{Chain, ChainWorkspace};
use crate::operator::streams::{pose_from_stored, Location, StreamError, StreamWarning};
use crate::operator::{Buttons, MasterSample};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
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

/// Turns the messages of one topic into samples.
pub(super) struct Decoder {
    pub(super) topic: String,
    pub(super) kind: Kind,
    pub(super) samples: Vec<MasterSample>,
    pub(super) warnings: Vec<StreamWarning>,
    pub(super) error: Option<StreamError>,
    failed: bool,
    index: usize,
    pub(super) first_ns: Option<i64>,
    previous_ns: Option<i64>,
    pub(super) frame_id: Option<String>,
    /// PoseStamped: each sample's quaternion as stored.
    pub(super) quaternions: Vec<[f64; 4]>,
    /// JointState: the names of the last message, and for each chain joint its index there.
    names: Vec<String>,
    map: Vec<usize>,
    q: Vec<f64>,
    ws: Option<ChainWorkspace>,
}

impl Decoder {
    pub(super) fn new(topic: &str, kind: Kind, chain: Option<&Chain>) -> Self {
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

    pub(super) fn message(&mut self, data: &[u8], chain: Option<&Chain>) {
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
