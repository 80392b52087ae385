//! Running a whole study, or one shard of it: the plan cut into chunks of [`CHUNK`] trials, each
//! chunk's trials run in parallel and its rows handed to a [`ResultSink`] once the chunk is whole,
//! so that an interrupted run resumes from the chunks it had finished; the manifest comes last.
//!
//! [`FileSink`] writes a results folder (`.partial/` while running, then `trials.csv`,
//! `ticks.csv`, `scores.csv` and `manifest.json`); [`MemorySink`] keeps the rows in memory.
//!
//! ```no_run
//! use intent_teleop::study::{FileSink, LoadedStudy, Runner};
//! let study = LoadedStudy::load("studies/demo.toml".as_ref())?;
//! let mut sink = FileSink::new("results/demo");
//! let summary = Runner::new(&study)?.threads(2).run(&mut sink)?;
//! println!("{} trials in {}", summary.trials, sink.dir().display());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod file_sink;

use std::path::PathBuf;

use rayon::prelude::*;

pub use file_sink::{write_atomic, FileSink};

use super::schema::{score_table, tick_table, trial_table};
use super::{CsvObserver, LoadedStudy, Manifest, Shard, TrialSpec};
use crate::study::trial::TrialError;

/// Trials per chunk: the unit of resumption. Fixed, so that the chunks are the same for any
/// thread count.
pub const CHUNK: usize = 16;

/// A study that could not be run to the end.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RunError {
    /// A trial failed.
    #[error("trial {id} ({subject} / {target} / {mode})")]
    Trial {
        /// Its id.
        id: u64,
        /// Its subject's id.
        subject: String,
        /// Its target's label.
        target: String,
        /// Its mode.
        mode: super::Mode,
        /// Why.
        #[source]
        source: Box<TrialError>,
    },
    /// The study's plan could not be made.
    #[error("planning the study")]
    Plan(#[source] super::StudyError),
    /// The worker threads could not be started.
    #[error("starting the worker threads")]
    Threads(#[source] rayon::ThreadPoolBuildError),
    /// A file could not be read, written, renamed or removed.
    #[error("{action} {}", path.display())]
    Io {
        /// What was being done (`writing`, `removing`, ...).
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The results folder holds a finished result, and replacing it was not asked for.
    #[error("{} holds a finished result; use --force to replace it", dir.display())]
    Finished {
        /// The folder.
        dir: PathBuf,
    },
    /// The results folder holds an interrupted run, and continuing it was not asked for.
    #[error("{} holds an interrupted run: continue it with --resume, or delete {}", dir.display(), dir.join(".partial").display())]
    Interrupted {
        /// The folder.
        dir: PathBuf,
    },
    /// The interrupted run's manifest cannot be read.
    #[error("the interrupted run's manifest {}", path.display())]
    BadManifest {
        /// The manifest.
        path: PathBuf,
        /// Why.
        #[source]
        source: serde_json::Error,
    },
    /// The interrupted run was of another study, another version of its files or another
    /// shard.
    #[error("the study or one of its files changed since the interrupted run in {} (fingerprint {then} then, {now} now): rerun without --resume into a fresh folder", dir.display())]
    Changed {
        /// The folder.
        dir: PathBuf,
        /// The interrupted run's fingerprint.
        then: String,
        /// This run's.
        now: String,
    },
}

/// One finished chunk's rows, as CSV bytes without headers, its trials in id order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ChunkRows {
    /// The id of its first trial (which names it).
    pub first_id: u64,
    /// `ticks.csv` rows.
    pub ticks: Vec<u8>,
    /// `trials.csv` rows.
    pub trials: Vec<u8>,
    /// `scores.csv` rows, when the study asks for them (`[output] scores`).
    pub scores: Option<Vec<u8>>,
}

/// The results files' headers, each without its line end.
#[derive(Debug, Clone, PartialEq)]
pub struct Headers {
    /// `ticks.csv`'s.
    pub ticks: String,
    /// `trials.csv`'s.
    pub trials: String,
    /// `scores.csv`'s, when the study writes scores.
    pub scores: Option<String>,
}

/// Where a run's results go. The runner calls [`ResultSink::begin`] once, then for each chunk
/// [`ResultSink::has_chunk`] and, unless it is already there, [`ResultSink::chunk`] with its
/// rows, in id order, and [`ResultSink::finish`] once every chunk is in.
pub trait ResultSink {
    /// Before any trial runs, with the manifest the run will finish with (`complete: false`):
    /// refuses what cannot be continued or replaced.
    fn begin(&mut self, draft: &Manifest) -> Result<(), RunError>;
    /// Whether the chunk whose first trial is `first_id` is already kept (an interrupted
    /// run's); such a chunk is not run again.
    fn has_chunk(&mut self, first_id: u64) -> Result<bool, RunError>;
    /// Keeps one finished chunk.
    fn chunk(&mut self, rows: ChunkRows) -> Result<(), RunError>;
    /// Every chunk is kept: `chunks` are their first ids in order, `headers` the files'
    /// headers, `manifest` the finished manifest.
    fn finish(
        &mut self,
        headers: &Headers,
        chunks: &[u64],
        manifest: &Manifest,
    ) -> Result<(), RunError>;
}

/// What a run did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunSummary {
    /// Trials of the shard (run now or kept from an interrupted run).
    pub trials: usize,
    /// Trials run now.
    pub ran: usize,
}

/// A study's run: which shard, on how many threads, and what is told of progress.
pub struct Runner<'a> {
    study: &'a LoadedStudy,
    plan: Vec<TrialSpec>,
    shard: Shard,
    threads: usize,
    git_commit: String,
    progress: Option<&'a (dyn Fn(usize) + Sync)>,
}

impl<'a> Runner<'a> {
    /// The whole study, on every core, its commit `unknown`.
    pub fn new(study: &'a LoadedStudy) -> Result<Self, RunError> {
        Ok(Self {
            study,
            plan: study.plan().map_err(RunError::Plan)?,
            shard: Shard::ALL,
            threads: 0,
            git_commit: "unknown".into(),
            progress: None,
        })
    }

    /// Only the trials of `shard`.
    pub fn shard(mut self, shard: Shard) -> Self {
        self.shard = shard;
        self
    }

    /// On `threads` worker threads (0: one a core).
    pub fn threads(mut self, threads: usize) -> Self {
        self.threads = threads;
        self
    }

    /// The program source's commit, for the manifest.
    pub fn git_commit(mut self, commit: impl Into<String>) -> Self {
        self.git_commit = commit.into();
        self
    }

    /// Tells `progress` of every trial done (with 1) and of every chunk kept from an
    /// interrupted run (with its number of trials).
    pub fn progress(mut self, progress: &'a (dyn Fn(usize) + Sync)) -> Self {
        self.progress = Some(progress);
        self
    }

    /// The shard's trials, in id order.
    pub fn trials(&self) -> Vec<&TrialSpec> {
        self.plan
            .iter()
            .filter(|t| self.shard.contains(t.id))
            .collect()
    }

    /// The manifest of the run (`complete` once every trial is in).
    pub fn manifest(&self, complete: bool) -> Manifest {
        Manifest::of(
            self.study,
            self.shard,
            &self.trials(),
            complete,
            self.git_commit.clone(),
        )
    }

    /// Runs the shard's trials into `sink`.
    pub fn run(&self, sink: &mut dyn ResultSink) -> Result<RunSummary, RunError> {
        let trials = self.trials();
        sink.begin(&self.manifest(false))?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads)
            .build()
            .map_err(RunError::Threads)?;
        let tell = |n: usize| {
            if let Some(p) = self.progress {
                p(n)
            }
        };
        let chunks: Vec<&[&TrialSpec]> = trials.chunks(CHUNK).collect();
        let first_ids: Vec<u64> = chunks
            .iter()
            .map(|c| c.first().map_or(0, |t| t.id))
            .collect();
        let mut ran = 0;
        for (c, &first_id) in chunks.iter().zip(&first_ids) {
            if sink.has_chunk(first_id)? {
                tell(c.len());
                continue;
            }
            let results: Vec<Result<ChunkRows, RunError>> = pool.install(|| {
                c.par_iter()
                    .map(|t| {
                        let r = self.trial_rows(t);
                        tell(1);
                        r
                    })
                    .collect()
            });
            let mut rows = ChunkRows {
                first_id,
                scores: self.study.study.output.scores.then(Vec::new),
                ..ChunkRows::default()
            };
            for r in results {
                let one = r?;
                rows.ticks.extend(one.ticks);
                rows.trials.extend(one.trials);
                if let (Some(all), Some(these)) = (&mut rows.scores, one.scores) {
                    all.extend(these);
                }
            }
            ran += c.len();
            sink.chunk(rows)?;
        }
        sink.finish(&self.headers(), &first_ids, &self.manifest(true))?;
        Ok(RunSummary {
            trials: trials.len(),
            ran,
        })
    }

    /// The results files' headers for this study (its arm's joints, whether it writes scores).
    pub fn headers(&self) -> Headers {
        let n_joints = self.study.scenes.first().map_or(0, |s| s.chain.dof());
        Headers {
            ticks: tick_table(n_joints).header(),
            trials: trial_table().header(),
            scores: self
                .study
                .study
                .output
                .scores
                .then(|| score_table().header()),
        }
    }

    /// One trial's rows.
    fn trial_rows(&self, spec: &TrialSpec) -> Result<ChunkRows, RunError> {
        let mut obs = CsvObserver::new(
            Vec::new(),
            Vec::new(),
            self.study.study.output.scores.then(Vec::new),
        );
        self.study
            .run_trial(spec, &mut obs)
            .map_err(|source| RunError::Trial {
                id: spec.id,
                subject: self
                    .study
                    .subjects
                    .get(spec.subject)
                    .map_or("?", |s| s.id.as_str())
                    .to_string(),
                target: spec.target.clone(),
                mode: spec.mode,
                source: Box::new(source),
            })?;
        Ok(ChunkRows {
            first_id: spec.id,
            ticks: obs.ticks,
            trials: obs.trials,
            scores: obs.scores,
        })
    }
}

/// A sink that keeps every chunk's rows in memory, and the headers and manifest once the run
/// finishes; [`MemorySink::file`] gives a results file's bytes as a run to disk writes them.
#[derive(Debug, Default)]
pub struct MemorySink {
    /// The chunks, in the order they came.
    pub chunks: Vec<ChunkRows>,
    /// The headers, once finished.
    pub headers: Option<Headers>,
    /// The finished manifest.
    pub manifest: Option<Manifest>,
}

impl MemorySink {
    /// The bytes of `trials.csv`, `ticks.csv` or `scores.csv` (`None`: unfinished, another
    /// name, or no scores).
    pub fn file(&self, name: &str) -> Option<Vec<u8>> {
        let headers = self.headers.as_ref()?;
        let header = match name {
            "trials.csv" => &headers.trials,
            "ticks.csv" => &headers.ticks,
            "scores.csv" => headers.scores.as_deref()?,
            _ => return None,
        };
        let mut out = format!("{header}\n").into_bytes();
        for c in &self.chunks {
            let rows = match name {
                "trials.csv" => &c.trials[..],
                "ticks.csv" => &c.ticks[..],
                _ => c.scores.as_deref()?,
            };
            out.extend_from_slice(rows);
        }
        Some(out)
    }
}

impl ResultSink for MemorySink {
    fn begin(&mut self, _draft: &Manifest) -> Result<(), RunError> {
        self.chunks.clear();
        self.headers = None;
        self.manifest = None;
        Ok(())
    }
    fn has_chunk(&mut self, _first_id: u64) -> Result<bool, RunError> {
        Ok(false)
    }
    fn chunk(&mut self, rows: ChunkRows) -> Result<(), RunError> {
        self.chunks.push(rows);
        Ok(())
    }
    fn finish(
        &mut self,
        headers: &Headers,
        _chunks: &[u64],
        manifest: &Manifest,
    ) -> Result<(), RunError> {
        self.headers = Some(headers.clone());
        self.manifest = Some(manifest.clone());
        Ok(())
    }
}
