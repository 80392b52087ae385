//! Device joint angles as CSV, `t,<joint names>`, turned into stylus poses by forward
//! kinematics through the device's chain (from its URDF).

use std::io::Read;

use super::pose_csv::split_fields_dyn;
use super::text;
use super::{
    check_time, read_all, Location, ReadOptions, RecordedStream, StreamError, StreamFormat,
};
use crate::kinematics::{Chain, ChainWorkspace};
use crate::operator::{Buttons, MasterSample};

/// Reads device joint angles (`t` in s, then one column per joint in rad, or m for a prismatic
/// joint) and computes the tip pose of `chain` for each row.
///
/// The header is `t` followed by the chain's joint names, base to tip, in that order (a
/// [`StreamError::JointNames`] error otherwise). The file has no button column: the clutch is
/// held throughout. Faults are treated as in [`super::read_pose_csv`].
pub fn read_joint_csv(
    reader: impl Read,
    chain: &Chain,
    options: &ReadOptions,
) -> Result<RecordedStream, StreamError> {
    let bytes = read_all(reader)?;
    let mut lines = text::lines(&bytes);
    let header = text::header(&mut lines)?;
    let expected: Vec<String> = chain.joint_names().iter().map(|s| s.to_string()).collect();
    let names = text::header_fields(header.text);
    if names.first().map(String::as_str) != Some("t") {
        return Err(text::unknown_header(
            format!("t,{}", expected.join(",")),
            &header,
        ));
    }
    if names[1..] != expected[..] {
        return Err(StreamError::JointNames {
            at: Location::Line(header.number),
            expected,
            found: names[1..].to_vec(),
            in_order: true,
        });
    }
    let width = names.len();
    let mut ws = ChainWorkspace::new(chain);
    let mut fields = Vec::with_capacity(width);
    let mut q = vec![0.0; chain.dof()];
    let mut samples = Vec::with_capacity(bytes.len() / 120);
    let mut warnings = Vec::new();
    let mut previous_t = None;
    for line in lines {
        let line = line?;
        if !split_fields_dyn(&line, width, &mut fields, options, &mut warnings)? {
            break;
        }
        let n = line.number;
        let t_s = text::number(n, "t", fields[0])?;
        for (j, value) in q.iter_mut().enumerate() {
            *value = text::number(n, &names[j + 1], fields[j + 1])?;
        }
        check_time(|| Location::Line(n), t_s, previous_t)?;
        previous_t = Some(t_s);
        let pose = chain.forward(&q, &mut ws);
        samples.push(MasterSample {
            t_s,
            pose,
            buttons: Buttons::CLUTCH,
        });
    }
    if samples.is_empty() {
        return Err(StreamError::Empty { header_only: true });
    }
    let mut stream = RecordedStream::from_samples(StreamFormat::JointCsv, samples);
    stream.warnings = warnings;
    Ok(stream)
}
