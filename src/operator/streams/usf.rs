//! The USF increment text (CARRTUSF/Master_Program `Trans.txt`): one line per increment,
//! `dx dy dz wx wy wz` separated by spaces, millimetres and degrees, in the Omni's base frame.
//!
//! The file has no timestamps and no clutch column: lines were written only while the clutch
//! (button 2) was held, at about 100 Hz.

use std::io::Read;

use nalgebra::{Rotation3, Vector3};

use super::pose_csv::truncated_or_wrong_count;
use super::text;
use super::{read_all, ReadOptions, RecordedStream, StreamError, StreamFormat};
use crate::kinematics::Pose;
use crate::operator::{Buttons, MasterSample};

/// The fields of a line.
pub(super) const FIELDS: [&str; 6] = ["dx", "dy", "dz", "wx", "wy", "wz"];

/// Reads the USF increment text and integrates it into stylus poses.
///
/// The stylus starts at the identity pose one sample period before the first sample; sample
/// `k` (at `t = k / rate`) is the pose after the first `k + 1` increments. Each increment
/// moves the position by `(dx, dy, dz)` mm and turns the orientation by the rotation vector
/// `(wx, wy, wz)` degrees, expressed in the base frame, through the exponential map
/// (`R_k = exp([w]x) R_{k-1}`). Eqs. 8-14 of successive poses give the increments back: the
/// translation exactly, the rotation to second order (`sin |w|` against `|w|`).
/// The clutch is held throughout.
///
/// A cut last line (no final newline, fewer than six fields; the shipped file has one) is
/// dropped with a warning, or refused when [`ReadOptions::strict`] is set.
pub fn read_usf(reader: impl Read, options: &ReadOptions) -> Result<RecordedStream, StreamError> {
    let rate = options.usf_rate_hz;
    if !(rate.is_finite() && rate > 0.0) {
        return Err(StreamError::InvalidOption {
            field: "usf_rate_hz",
            value: rate,
            expected: "a positive sample rate in Hz",
        });
    }
    let bytes = read_all(reader)?;
    let mut samples = Vec::with_capacity(bytes.len() / 50);
    let mut warnings = Vec::new();
    let mut pose = Pose::identity();
    for line in text::lines(&bytes) {
        let line = line?;
        let mut tokens = [""; 6];
        let mut found = 0;
        for token in line.text.split_whitespace() {
            if found < tokens.len() {
                tokens[found] = token;
            }
            found += 1;
        }
        if found != FIELDS.len() {
            // A cut last line may end inside a number: its fields are not parsed.
            truncated_or_wrong_count(&line, FIELDS.len(), found, options, &mut warnings)?;
            break;
        }
        let mut v = [0.0; 6];
        for (k, value) in v.iter_mut().enumerate() {
            *value = text::number(line.number, FIELDS[k], tokens[k])?;
        }
        let dp = Vector3::new(v[0], v[1], v[2]) * 1e-3;
        let w = Vector3::new(v[3], v[4], v[5]).map(f64::to_radians);
        let mut rotation = Rotation3::from_scaled_axis(w) * pose.rotation;
        rotation.renormalize();
        pose = Pose::new(rotation, pose.translation + dp);
        let k = samples.len();
        samples.push(MasterSample {
            t_s: k as f64 / rate,
            pose,
            buttons: Buttons::CLUTCH,
        });
    }
    if samples.is_empty() {
        return Err(StreamError::Empty { header_only: false });
    }
    let mut stream = RecordedStream::with_period(StreamFormat::Usf, samples, 1.0 / rate);
    stream.warnings = warnings;
    Ok(stream)
}
