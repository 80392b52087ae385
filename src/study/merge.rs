//! Joining the CSV files of several shards into the file an unsharded run writes.
//!
//! Every shard's file has the same header and its rows grouped by trial id, in increasing id
//! order; the merge is a streaming k-way merge on the first column, so memory stays flat however
//! large the study.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use super::{write_atomic, Manifest, RunError, Shard};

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

/// Shards' results folders that cannot be joined into one.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ShardMergeError {
    /// No shard was given.
    #[error("merge needs at least one shard")]
    NoShards,
    /// A shard's file could not be read.
    #[error("reading {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A shard's `manifest.json` is not a manifest.
    #[error("{} is not a manifest", path.display())]
    NotManifest {
        /// The manifest.
        path: PathBuf,
        /// Why.
        #[source]
        source: serde_json::Error,
    },
    /// A shard's run did not finish.
    #[error("{} is not a finished shard", shard.display())]
    Unfinished {
        /// The shard's folder.
        shard: PathBuf,
    },
    /// A shard of another study, another version of its files or another sharding.
    #[error("{} comes from another study or another sharding than {}", shard.display(), first.display())]
    OtherStudy {
        /// The shard's folder.
        shard: PathBuf,
        /// The first shard's.
        first: PathBuf,
    },
    /// A shard index given twice, or not below the shard count.
    #[error("shard {index} of {count} is given twice or is out of range ({})", shard.display())]
    Twice {
        /// Its index.
        index: u64,
        /// The shard count.
        count: u64,
        /// The shard's folder.
        shard: PathBuf,
    },
    /// A shard missing.
    #[error("shard {index}/{count} is missing: merge needs every shard")]
    Missing {
        /// Its index.
        index: u64,
        /// The shard count.
        count: u64,
    },
    /// The shards' rows of one results file could not be merged.
    #[error("merging the shards' {name}")]
    Rows {
        /// The results file (`trials.csv`).
        name: &'static str,
        /// Why.
        #[source]
        source: MergeError,
    },
    /// The merged folder could not be written.
    #[error(transparent)]
    Write(#[from] RunError),
}

/// Joins the finished shards of one study, `shards` their results folders, into `out`: the
/// results files merged by trial id, then a manifest of the whole (shard `0/1`, every trial,
/// the shards it came from), each written to a temporary name and renamed when whole. Returns
/// the merged manifest.
pub fn merge_shards(out: &Path, shards: &[PathBuf]) -> Result<Manifest, ShardMergeError> {
    let mut manifests = Vec::new();
    for s in shards {
        let path = s.join("manifest.json");
        let text = std::fs::read_to_string(&path).map_err(|source| ShardMergeError::Read {
            path: path.clone(),
            source,
        })?;
        let m: Manifest = serde_json::from_str(&text)
            .map_err(|source| ShardMergeError::NotManifest { path, source })?;
        if !m.complete {
            return Err(ShardMergeError::Unfinished { shard: s.clone() });
        }
        manifests.push(m);
    }
    let (Some(first), Some(first_dir)) = (manifests.first(), shards.first()) else {
        return Err(ShardMergeError::NoShards);
    };
    let count = first.shard.count;
    let mut seen = std::collections::BTreeSet::new();
    for (m, s) in manifests.iter().zip(shards) {
        if m.study_hash != first.study_hash || m.shard.count != count {
            return Err(ShardMergeError::OtherStudy {
                shard: s.clone(),
                first: first_dir.clone(),
            });
        }
        let index = m.shard.index;
        if index >= count || !seen.insert(index) {
            return Err(ShardMergeError::Twice {
                index,
                count,
                shard: s.clone(),
            });
        }
    }
    if let Some(missing) = (0..count).find(|i| !seen.contains(i)) {
        return Err(ShardMergeError::Missing {
            index: missing,
            count,
        });
    }
    let mut names = vec!["ticks.csv", "trials.csv"];
    if first.study.output.scores {
        names.push("scores.csv");
    }
    for name in names {
        let inputs = shards
            .iter()
            .map(|s| {
                let path = s.join(name);
                std::fs::File::open(&path)
                    .map(BufReader::new)
                    .map_err(|source| ShardMergeError::Read { path, source })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut merged = None;
        let written = write_atomic(&out.join(name), |w| match merge_csv(inputs, w) {
            Ok(_) => Ok(()),
            Err(e) => {
                merged = Some(e);
                Err(std::io::Error::other("the shards' rows cannot be merged"))
            }
        });
        if let Some(source) = merged {
            return Err(ShardMergeError::Rows { name, source });
        }
        written?;
    }
    let mut merged = first.clone();
    merged.shard = Shard::ALL;
    merged.trials = manifests.iter().map(|m| m.trials).sum();
    merged.first_trial_id = manifests.iter().filter_map(|m| m.first_trial_id).min();
    merged.merged_from = shards.iter().map(|s| s.display().to_string()).collect();
    write_atomic(&out.join("manifest.json"), |w| {
        serde_json::to_writer_pretty(&mut *w, &merged)?;
        writeln!(w)
    })?;
    Ok(merged)
}
