//! The native pose CSV: `t,x,y,z,qx,qy,qz,qw,button`.
//!
//! `t` in seconds (strictly increasing), `x,y,z` the stylus position in the device's base frame
//! in metres, `qx,qy,qz,qw` its orientation as a unit Hamilton quaternion with the scalar last,
//! and `button` 1 while the clutch (button 2) is held, 0 otherwise.

use std::io::{Read, Write};

use super::text::{self, Line};
use super::{
    check_time, pose_from_stored, read_all, stored_pose, Location, ReadOptions, RecordedStream,
    StreamError, StreamFormat, StreamWarning,
};
use crate::operator::{Buttons, MasterSample};

/// The header line of the native pose CSV.
pub const POSE_CSV_HEADER: &str = "t,x,y,z,qx,qy,qz,qw,button";

const FIELDS: [&str; 9] = ["t", "x", "y", "z", "qx", "qy", "qz", "qw", "button"];

/// Reads the native pose CSV.
///
/// A last line without a final newline and with too few fields is dropped with a warning
/// ([`ReadOptions::strict`]: an error). Wrong column counts elsewhere, numbers that do not
/// parse or are not finite, times that do not increase, quaternions whose norm is off 1 by more
/// than 1e-6 and buttons other than 0 or 1 are errors naming the line and field.
pub fn read_pose_csv(
    reader: impl Read,
    options: &ReadOptions,
) -> Result<RecordedStream, StreamError> {
    let bytes = read_all(reader)?;
    let mut lines = text::lines(&bytes);
    let header = text::header(&mut lines)?;
    if text::header_fields(header.text) != FIELDS {
        return Err(text::unknown_header(POSE_CSV_HEADER.into(), &header));
    }
    let mut samples = Vec::with_capacity(bytes.len() / 150);
    let mut warnings = Vec::new();
    let mut quaternions = Vec::with_capacity(samples.capacity());
    let mut previous_t = None;
    for line in lines {
        let line = line?;
        let Some(fields) = split_fields::<9>(&line, options, &mut warnings)? else {
            break;
        };
        let n = line.number;
        let mut v = [0.0; 8];
        for (k, value) in v.iter_mut().enumerate() {
            *value = text::number(n, FIELDS[k], fields[k])?;
        }
        let t_s = v[0];
        check_time(|| Location::Line(n), t_s, previous_t)?;
        previous_t = Some(t_s);
        let q = [v[4], v[5], v[6], v[7]];
        let pose = pose_from_stored(|| Location::Line(n), [v[1], v[2], v[3]], q)?;
        let buttons = match fields[8].trim() {
            "1" => Buttons::CLUTCH,
            "0" => Buttons::RELEASED,
            other => {
                return Err(StreamError::BadButton {
                    line: n,
                    text: other.into(),
                })
            }
        };
        samples.push(MasterSample { t_s, pose, buttons });
        quaternions.push(q);
    }
    if samples.is_empty() {
        return Err(StreamError::Empty { header_only: true });
    }
    let mut stream = RecordedStream::from_samples(StreamFormat::PoseCsv, samples);
    stream.warnings = warnings;
    stream.source_quaternions = quaternions;
    Ok(stream)
}

/// Splits a comma-separated data line into exactly `N` fields. A cut last line gives
/// `Ok(None)` with a warning (or an error when strict).
pub(super) fn split_fields<'a, const N: usize>(
    line: &Line<'a>,
    options: &ReadOptions,
    warnings: &mut Vec<StreamWarning>,
) -> Result<Option<[&'a str; N]>, StreamError> {
    let mut fields = [""; N];
    let mut found = 0;
    for field in line.text.split(',') {
        if found < N {
            fields[found] = field;
        }
        found += 1;
    }
    if found == N {
        return Ok(Some(fields));
    }
    truncated_or_wrong_count(line, N, found, options, warnings).map(|()| None)
}

/// Splits a comma-separated data line into exactly `width` fields, into `fields`. A cut last
/// line gives `Ok(false)` with a warning (or an error when strict).
pub(super) fn split_fields_dyn<'a>(
    line: &Line<'a>,
    width: usize,
    fields: &mut Vec<&'a str>,
    options: &ReadOptions,
    warnings: &mut Vec<StreamWarning>,
) -> Result<bool, StreamError> {
    fields.clear();
    fields.extend(line.text.split(','));
    if fields.len() == width {
        return Ok(true);
    }
    truncated_or_wrong_count(line, width, fields.len(), options, warnings).map(|()| false)
}

/// A line with `found` instead of `expected` fields: a cut last line (dropped with a warning,
/// or an error when strict) or a column-count error.
pub(super) fn truncated_or_wrong_count(
    line: &Line<'_>,
    expected: usize,
    found: usize,
    options: &ReadOptions,
    warnings: &mut Vec<StreamWarning>,
) -> Result<(), StreamError> {
    if !line.terminated && found < expected {
        if options.strict {
            return Err(StreamError::TruncatedLine {
                line: line.number,
                expected,
                found,
            });
        }
        warnings.push(StreamWarning::TruncatedLastLine {
            line: line.number,
            expected,
            found,
        });
        return Ok(());
    }
    Err(StreamError::ColumnCount {
        line: line.number,
        expected,
        found,
    })
}

/// Writes samples as the native pose CSV: full-precision (shortest round-trip) numbers, the
/// quaternion's sign chosen so that `qw >= 0`, `button` 1 while the clutch is held.
///
/// Only the clutch survives: the format has no column for button 1.
pub fn write_pose_csv(samples: &[MasterSample], out: impl Write) -> std::io::Result<()> {
    write_rows(samples, None, out)
}

/// Writes the rows, using `stored[k]` as sample `k`'s quaternion where it still gives that
/// sample's rotation exactly.
pub(super) fn write_rows(
    samples: &[MasterSample],
    stored: Option<&[[f64; 4]]>,
    mut out: impl Write,
) -> std::io::Result<()> {
    writeln!(out, "{POSE_CSV_HEADER}")?;
    for (k, s) in samples.iter().enumerate() {
        let from_file = stored.and_then(|qs| qs.get(k)).copied().filter(|q| {
            let q = nalgebra::Quaternion::new(q[3], q[0], q[1], q[2]);
            stored_pose([0.0; 3], q).rotation == s.pose.rotation
        });
        let mut c = match from_file {
            Some(q) => q,
            None => {
                let q = s.pose.quaternion().coords; // (x, y, z, w)
                [q.x, q.y, q.z, q.w]
            }
        };
        if c[3] < 0.0 {
            c = c.map(|v| -v);
        }
        let p = &s.pose.translation;
        writeln!(
            out,
            "{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{}",
            s.t_s,
            p.x,
            p.y,
            p.z,
            c[0],
            c[1],
            c[2],
            c[3] + 0.0,
            u8::from(s.buttons.clutch())
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_qw_is_flipped_and_reads_back_identical() {
        let text = "t,x,y,z,qx,qy,qz,qw,button\n\
                    0,0.1,0.2,0.3,0.1,0.2,0.3,-0.92736184954957,1\n\
                    0.5,-0.0,1e-9,2,0.6,0,0,0.8,0\n";
        let opts = ReadOptions::default();
        let a = read_pose_csv(text.as_bytes(), &opts).unwrap();
        let mut out = Vec::new();
        a.write_pose_csv(&mut out).unwrap();
        let written = String::from_utf8(out.clone()).unwrap();
        assert!(
            written.contains(",-0.1,-0.2,-0.3,0.92736184954957,1\n"),
            "{written}"
        );
        let b = read_pose_csv(&out[..], &opts).unwrap();
        assert_eq!(a.samples, b.samples);
        // From the matrix alone (no stored quaternion) it agrees to rounding.
        let mut out = Vec::new();
        write_pose_csv(&a.samples, &mut out).unwrap();
        let c = read_pose_csv(&out[..], &opts).unwrap();
        for (x, y) in a.samples.iter().zip(&c.samples) {
            assert!(
                (x.pose.rotation.matrix() - y.pose.rotation.matrix())
                    .abs()
                    .max()
                    < 1e-15
            );
            assert_eq!(x.pose.translation, y.pose.translation);
            assert_eq!(x.buttons, y.buttons);
        }
    }
}
