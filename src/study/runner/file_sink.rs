//! A results folder as a run writes it: while running, one file per chunk and results file in
//! `.partial/` (each renamed into place when whole) beside the draft manifest; when every chunk
//! is in, they are joined under the headers into `ticks.csv`, `trials.csv` (and `scores.csv`),
//! `manifest.json` last, and `.partial/` is removed. An interrupted run leaves only `.partial/`,
//! which a resumed run continues if the study is the same.

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use super::{ChunkRows, Headers, ResultSink, RunError};
use crate::study::Manifest;

/// Writes `path` through `write`, atomically: to a temporary name in the same folder, renamed
/// when complete, so that a reader never sees a half-written file (and a failed write leaves
/// nothing).
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), RunError> {
    let io_error = |action, path: &Path| {
        let path = path.to_path_buf();
        move |source| RunError::Io {
            action,
            path,
            source,
        }
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    fs::create_dir_all(dir).map_err(io_error("creating the folder", dir))?;
    let name = path.file_name().ok_or_else(|| RunError::Io {
        action: "writing",
        path: path.to_path_buf(),
        source: io::Error::new(io::ErrorKind::InvalidInput, "not a file path"),
    })?;
    let tmp = dir.join(format!(".{}.partial", name.to_string_lossy()));
    let written = (|| -> io::Result<()> {
        let mut out = BufWriter::new(fs::File::create(&tmp)?);
        write(&mut out)?;
        out.flush()?;
        out.into_inner().map_err(|e| e.into_error())?.sync_all()
    })();
    if let Err(source) = written {
        let _ = fs::remove_file(&tmp);
        return Err(io_error("writing", path)(source));
    }
    fs::rename(&tmp, path).map_err(|source| {
        let _ = fs::remove_file(&tmp);
        io_error("renaming into place", path)(source)
    })
}

/// The results folder `dir`.
#[derive(Debug, Clone)]
pub struct FileSink {
    dir: PathBuf,
    resume: bool,
    force: bool,
    scores: bool,
}

impl FileSink {
    /// Into `dir`, refusing a folder that holds a finished result or an interrupted run.
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self {
            dir: dir.into(),
            resume: false,
            force: false,
            scores: false,
        }
    }

    /// Continues an interrupted run of the same study in the folder (if there is one).
    pub fn resume(mut self, resume: bool) -> Self {
        self.resume = resume;
        self
    }

    /// Replaces a finished result in the folder (its manifest, report and figures go before
    /// any trial runs).
    pub fn force(mut self, force: bool) -> Self {
        self.force = force;
        self
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn partial(&self) -> PathBuf {
        self.dir.join(".partial")
    }

    fn chunk_path(&self, first_id: u64, kind: &str) -> PathBuf {
        self.partial()
            .join(format!("chunk-{first_id:09}.{kind}.csv"))
    }
}

fn remove_file(path: &Path) -> Result<(), RunError> {
    fs::remove_file(path).map_err(|source| RunError::Io {
        action: "removing",
        path: path.to_path_buf(),
        source,
    })
}

fn remove_dir(path: &Path) -> Result<(), RunError> {
    fs::remove_dir_all(path).map_err(|source| RunError::Io {
        action: "removing",
        path: path.to_path_buf(),
        source,
    })
}

fn create_dir(path: &Path) -> Result<(), RunError> {
    fs::create_dir_all(path).map_err(|source| RunError::Io {
        action: "creating",
        path: path.to_path_buf(),
        source,
    })
}

fn write_json(path: &Path, manifest: &Manifest, newline: bool) -> Result<(), RunError> {
    write_atomic(path, |w| {
        serde_json::to_writer_pretty(&mut *w, manifest)?;
        if newline {
            writeln!(w)?;
        }
        Ok(())
    })
}

impl ResultSink for FileSink {
    fn begin(&mut self, draft: &Manifest) -> Result<(), RunError> {
        self.scores = draft.study.output.scores;
        let dir = self.dir.clone();
        let (partial, manifest) = (self.partial(), dir.join("manifest.json"));
        // The folder is checked before any trial runs.
        fs::create_dir_all(&dir).map_err(|source| RunError::Io {
            action: "creating the results folder",
            path: dir.clone(),
            source,
        })?;
        if manifest.exists() && !self.force && !self.resume {
            return Err(RunError::Finished { dir });
        }
        if manifest.exists() && self.force && !self.resume {
            // The old result goes before any new file lands, so the folder never pairs an old
            // manifest, report or figures with new trials.
            remove_file(&manifest)?;
            let report = dir.join("report.md");
            if report.exists() {
                remove_file(&report)?;
            }
            let figures = dir.join("figures");
            if figures.is_dir() {
                remove_dir(&figures)?;
            }
        }
        if partial.exists() {
            if !self.resume {
                return Err(RunError::Interrupted { dir });
            }
            let path = partial.join("manifest.json");
            let text = fs::read_to_string(&path).map_err(|source| RunError::Io {
                action: "reading",
                path: path.clone(),
                source,
            })?;
            let old: Manifest = serde_json::from_str(&text)
                .map_err(|source| RunError::BadManifest { path, source })?;
            if old.study_hash != draft.study_hash || old.shard != draft.shard {
                return Err(RunError::Changed {
                    dir,
                    then: old.study_hash,
                    now: draft.study_hash.clone(),
                });
            }
        } else {
            create_dir(&partial)?;
            write_json(&partial.join("manifest.json"), draft, false)?;
        }
        Ok(())
    }

    fn has_chunk(&mut self, first_id: u64) -> Result<bool, RunError> {
        Ok(self.chunk_path(first_id, "trials").exists()
            && self.chunk_path(first_id, "ticks").exists()
            && (!self.scores || self.chunk_path(first_id, "scores").exists()))
    }

    fn chunk(&mut self, rows: ChunkRows) -> Result<(), RunError> {
        // Scores and ticks first: a chunk counts as done once its trials file exists.
        if let Some(scores) = &rows.scores {
            write_atomic(&self.chunk_path(rows.first_id, "scores"), |w| {
                w.write_all(scores)
            })?;
        }
        write_atomic(&self.chunk_path(rows.first_id, "ticks"), |w| {
            w.write_all(&rows.ticks)
        })?;
        write_atomic(&self.chunk_path(rows.first_id, "trials"), |w| {
            w.write_all(&rows.trials)
        })
    }

    fn finish(
        &mut self,
        headers: &Headers,
        chunks: &[u64],
        manifest: &Manifest,
    ) -> Result<(), RunError> {
        let mut outputs = vec![
            ("ticks.csv", "ticks", &headers.ticks),
            ("trials.csv", "trials", &headers.trials),
        ];
        match &headers.scores {
            Some(header) => outputs.push(("scores.csv", "scores", header)),
            None => {
                // A scores.csv left by an earlier run of the study with scores on belongs to it.
                let old = self.dir.join("scores.csv");
                if old.exists() {
                    remove_file(&old)?;
                }
            }
        }
        for (name, kind, header) in outputs {
            write_atomic(&self.dir.join(name), |w| {
                writeln!(w, "{header}")?;
                for &first_id in chunks {
                    let p = self.chunk_path(first_id, kind);
                    let mut f = fs::File::open(&p).map_err(|e| {
                        io::Error::new(e.kind(), format!("reading {}: {e}", p.display()))
                    })?;
                    io::copy(&mut f, w)?;
                }
                Ok(())
            })?;
        }
        write_json(&self.dir.join("manifest.json"), manifest, true)?;
        remove_dir(&self.partial())
    }
}
