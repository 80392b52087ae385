//! Joining the CSV files of several shards into the file an unsharded run writes.
//!
//! Every shard's file has the same header and its rows grouped by trial id, in increasing id
//! order; the merge is a streaming k-way merge on the first column, so memory stays flat however
//! large the study.

use std::io::{BufRead, Write};

/// A shard file that cannot be merged.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MergeError {
    /// Reading or writing failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// A shard's header differs from the first shard's.
    #[error("input {input}: header `{found}` differs from `{expected}`")]
    Header {
        /// Which input (0-based).
        input: usize,
        /// The first input's header.
        expected: String,
        /// This input's.
        found: String,
    },
    /// A row whose first field is not a trial id, or ids out of order.
    #[error("input {input}, line {line}: {message}")]
    Row {
        /// Which input.
        input: usize,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Two inputs hold rows of the same trial.
    #[error("trial {id} appears in inputs {first} and {second}")]
    Duplicate {
        /// The trial id.
        id: u64,
        /// One input.
        first: usize,
        /// The other.
        second: usize,
    },
}

struct Cursor<R> {
    reader: R,
    line: String,
    line_no: usize,
    id: Option<u64>,
}

impl<R: BufRead> Cursor<R> {
    fn advance(&mut self, input: usize) -> Result<(), MergeError> {
        self.line.clear();
        let n = self.reader.read_line(&mut self.line)?;
        self.line_no += 1;
        if n == 0 {
            self.id = None;
            return Ok(());
        }
        if !self.line.ends_with('\n') {
            return Err(MergeError::Row {
                input,
                line: self.line_no,
                message: "the last line is cut short (a run that did not finish?)".into(),
            });
        }
        let first = self.line.split(',').next().unwrap_or("");
        let id: u64 = first.trim().parse().map_err(|_| MergeError::Row {
            input,
            line: self.line_no,
            message: format!("`{first}` is not a trial id"),
        })?;
        if let Some(prev) = self.id {
            if id < prev {
                return Err(MergeError::Row {
                    input,
                    line: self.line_no,
                    message: format!("trial {id} after trial {prev}: rows are not in id order"),
                });
            }
        }
        self.id = Some(id);
        Ok(())
    }
}

/// Merges CSV inputs (same header, rows grouped by increasing trial id) into `out`; returns the
/// number of rows written.
pub fn merge_csv<R: BufRead>(inputs: Vec<R>, out: &mut dyn Write) -> Result<u64, MergeError> {
    let mut cursors = Vec::new();
    let mut header: Option<String> = None;
    for (i, mut r) in inputs.into_iter().enumerate() {
        let mut h = String::new();
        r.read_line(&mut h)?;
        match &header {
            None => header = Some(h.clone()),
            Some(expected) if *expected != h => {
                return Err(MergeError::Header {
                    input: i,
                    expected: expected.trim_end().to_string(),
                    found: h.trim_end().to_string(),
                })
            }
            _ => {}
        }
        let mut c = Cursor {
            reader: r,
            line: String::new(),
            line_no: 1,
            id: None,
        };
        c.advance(i)?;
        cursors.push(c);
    }
    if let Some(h) = &header {
        out.write_all(h.as_bytes())?;
    }
    let mut rows = 0;
    let mut last: Option<(u64, usize)> = None;
    loop {
        let next = cursors
            .iter()
            .enumerate()
            .filter_map(|(i, c)| c.id.map(|id| (id, i)))
            .min();
        let Some((id, i)) = next else { break };
        if let Some((prev_id, prev_input)) = last {
            if prev_id == id && prev_input != i {
                return Err(MergeError::Duplicate {
                    id,
                    first: prev_input,
                    second: i,
                });
            }
        }
        // Copy every row of this trial from this input.
        while cursors[i].id == Some(id) {
            out.write_all(cursors[i].line.as_bytes())?;
            rows += 1;
            cursors[i].advance(i)?;
        }
        last = Some((id, i));
    }
    Ok(rows)
}
