//! The file read front to back through mcap's linear reader, every record of the data section
//! handed to the scan, up to the data end record.

use std::io::Read;

use mcap::records::op;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use mcap::McapError;

use super::scan::Scan;
use crate::operator::streams::StreamError;

/// The largest record (a message, or the records of a decompressed chunk) the reader accepts.
const RECORD_LIMIT_BYTES: usize = 64 << 20;
/// The most bytes asked of the reader at a time.
const READ_BLOCK_BYTES: usize = 1 << 20;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum End {
    Complete,
    Truncated,
}

/// Feeds `reader` through mcap's linear reader, handing every record of the data section to
/// `scan`, and stops at the data end record.
pub(super) fn drive(mut reader: impl Read, scan: &mut Scan<'_>) -> Result<End, StreamError> {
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
