//! Reading a results folder (`manifest.json`, `trials.csv`, `ticks.csv`) with errors that name
//! the file, the line and the column. `ticks.csv` is streamed one trial at a time: a study's
//! ticks never sit in memory together.

use std::collections::HashMap;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

use crate::intent::RecognizerKind;
use crate::study::schema::{
    tick_table, trial_table, FieldError, MissingColumns, TickRecord, TrialRecord, TICK_READ,
};
use crate::study::SceneLayout;
pub use crate::study::{Manifest, SubjectEntry};

use super::ReportError;

/// A results folder, read and checked: the manifest and every trial row; ticks on demand.
#[derive(Debug, Clone)]
pub struct Results {
    /// The folder.
    pub dir: PathBuf,
    /// Its manifest.
    pub manifest: Manifest,
    /// `trials.csv`, in file order.
    pub trials: Vec<TrialRecord>,
    /// Trials of `trials.csv` set aside ([`Results::split_changes_of_mind`]): their ticks are
    /// skipped.
    set_aside: std::collections::HashSet<u64>,
}

/// Opens a CSV the program wrote, refusing an empty file or one whose last line has no newline
/// (the writers end every row with one: a file without it was cut off).
fn open_csv(path: &Path) -> Result<csv::Reader<BufReader<File>>, ReportError> {
    use std::io::{Read, Seek, SeekFrom};
    let io = |cause| ReportError::Io {
        path: path.to_path_buf(),
        cause,
    };
    let mut file = File::open(path).map_err(io)?;
    let len = file.metadata().map_err(io)?.len();
    if len == 0 {
        return Err(ReportError::Field {
            path: path.to_path_buf(),
            line: 0,
            column: String::new(),
            message: "the file is empty (not even a header)".into(),
        });
    }
    let mut last = [0u8; 1];
    file.seek(SeekFrom::End(-1)).map_err(io)?;
    file.read_exact(&mut last).map_err(io)?;
    if last[0] != b'\n' {
        return Err(ReportError::Field {
            path: path.to_path_buf(),
            line: 0,
            column: String::new(),
            message: "the last line has no newline: the file was cut off".into(),
        });
    }
    file.seek(SeekFrom::Start(0)).map_err(io)?;
    Ok(csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(BufReader::with_capacity(1 << 16, file)))
}

/// A header without a required column.
fn missing(path: &Path, m: MissingColumns) -> ReportError {
    ReportError::MissingColumns {
        path: path.to_path_buf(),
        columns: m.0.join(", "),
    }
}

/// A malformed field of the row `rec` of `path`.
fn field_error(path: &Path, rec: &csv::StringRecord, e: FieldError) -> ReportError {
    ReportError::Field {
        path: path.to_path_buf(),
        line: rec.position().map_or(0, |p| p.line()),
        column: e.column,
        message: e.message,
    }
}

fn csv_error(path: &Path, e: csv::Error) -> ReportError {
    let line = e.position().map_or(0, |p| p.line());
    ReportError::Field {
        path: path.to_path_buf(),
        line,
        column: String::new(),
        message: e.to_string(),
    }
}

impl Results {
    /// Reads `dir/manifest.json` and `dir/trials.csv`, and checks `dir/ticks.csv`'s header.
    pub fn load(dir: &Path) -> Result<Self, ReportError> {
        let manifest_path = dir.join("manifest.json");
        let text = std::fs::read_to_string(&manifest_path).map_err(|cause| ReportError::Io {
            path: manifest_path.clone(),
            cause,
        })?;
        let manifest: Manifest =
            serde_json::from_str(&text).map_err(|e| ReportError::Manifest {
                path: manifest_path.clone(),
                message: e.to_string(),
            })?;
        if !manifest.complete {
            return Err(ReportError::Manifest {
                path: manifest_path,
                message: "the study did not finish (`complete` is false); resume it with `intent-teleop run STUDY --resume`".into(),
            });
        }
        let trials_path = dir.join("trials.csv");
        let mut reader_csv = open_csv(&trials_path)?;
        let header = reader_csv
            .headers()
            .map_err(|e| csv_error(&trials_path, e))?
            .clone();
        let names: Vec<&str> = header.iter().collect();
        let table = trial_table();
        let reader = table
            .reader(&names, None)
            .map_err(|m| missing(&trials_path, m))?;
        let mut trials = Vec::new();
        for rec in reader_csv.records() {
            let rec = rec.map_err(|e| csv_error(&trials_path, e))?;
            let mut row = TrialRecord::blank();
            reader
                .read(|i| rec.get(i), &mut row)
                .map_err(|e| field_error(&trials_path, &rec, e))?;
            row.mark_recorded(&reader);
            trials.push(row);
        }
        if trials.is_empty() {
            return Err(ReportError::Empty { path: trials_path });
        }
        let mut seen: HashMap<u64, u64> = HashMap::new();
        for (i, t) in trials.iter().enumerate() {
            // Header is line 1; row i is line i + 2.
            let line = i as u64 + 2;
            if let Some(first) = seen.insert(t.trial_id, line) {
                return Err(ReportError::Field {
                    path: trials_path.clone(),
                    line,
                    column: "trial_id".into(),
                    message: format!("trial {} is also on line {first}", t.trial_id),
                });
            }
        }
        if trials.len() as u64 != manifest.trials {
            return Err(ReportError::Manifest {
                path: manifest_path,
                message: format!(
                    "it lists {} trials but {} has {}",
                    manifest.trials,
                    trials_path.display(),
                    trials.len()
                ),
            });
        }
        let results = Results {
            dir: dir.to_path_buf(),
            manifest,
            trials,
            set_aside: Default::default(),
        };
        for (i, t) in results.trials.iter().enumerate() {
            let targets = results.scene_targets(&t.scene)?;
            for (column, label) in [("target", &t.target), ("first_target", &t.first_target)] {
                if !(targets.contains(label) || column == "first_target" && label.is_empty()) {
                    return Err(ReportError::Field {
                        path: trials_path.clone(),
                        line: i as u64 + 2,
                        column: column.into(),
                        message: format!(
                            "`{label}` is not a target of scene `{}` in the manifest",
                            t.scene
                        ),
                    });
                }
            }
        }
        // The tick file's header is checked now, so a missing column fails before any work.
        let ticks_path = results.ticks_path();
        let mut ticks = open_csv(&ticks_path)?;
        let header = ticks.headers().map_err(|e| csv_error(&ticks_path, e))?;
        let names: Vec<&str> = header.iter().collect();
        tick_table(0)
            .reader(&names, Some(&TICK_READ))
            .map_err(|m| missing(&ticks_path, m))?;
        Ok(results)
    }

    /// `ticks.csv`'s path.
    pub fn ticks_path(&self) -> PathBuf {
        self.dir.join("ticks.csv")
    }

    /// The layout of the scene called `scene`, if the manifest has it.
    pub fn layout(&self, scene: &str) -> Option<&SceneLayout> {
        self.manifest
            .layout
            .as_ref()
            .and_then(|l| l.iter().find(|s| s.scene == scene))
    }

    /// The targets of the scene called `scene`, in posterior order (the manifest's `targets`,
    /// matched to scenes through `layout`, or the only list when there is one).
    pub fn scene_targets(&self, scene: &str) -> Result<&[String], ReportError> {
        let index = match &self.manifest.layout {
            Some(layout) => layout.iter().position(|l| l.scene == scene),
            None if self.manifest.targets.len() == 1 => Some(0),
            None => None,
        };
        index
            .and_then(|i| self.manifest.targets.get(i))
            .map(Vec::as_slice)
            .ok_or_else(|| {
                ReportError::Insufficient(format!(
                    "{}: no target list for scene `{scene}`",
                    self.dir.join("manifest.json").display()
                ))
            })
    }

    /// The trials without a change of mind, as results of their own (their ticks streamed as
    /// before, the others' skipped), and the trials with one: the report compares the modes on
    /// the first and gives the second a section of their own. Results with only one kind come
    /// back whole, with the trials that change their mind (all or none) beside them.
    pub fn split_changes_of_mind(&self) -> (Results, Vec<TrialRecord>) {
        let (changes, direct): (Vec<TrialRecord>, Vec<TrialRecord>) = self
            .trials
            .iter()
            .cloned()
            .partition(TrialRecord::changes_mind);
        if direct.is_empty() || changes.is_empty() {
            return (self.clone(), changes);
        }
        let mut set_aside = self.set_aside.clone();
        set_aside.extend(changes.iter().map(|t| t.trial_id));
        let results = Results {
            dir: self.dir.clone(),
            manifest: self.manifest.clone(),
            trials: direct,
            set_aside,
        };
        (results, changes)
    }

    /// The trial with id `id`.
    pub fn trial(&self, id: u64) -> Option<&TrialRecord> {
        self.trials.iter().find(|t| t.trial_id == id)
    }

    /// Streams `ticks.csv`, calling `visit(trial, ticks)` once per trial whose id `wanted`
    /// accepts, with that trial's ticks in order. Checks that ticks come grouped by trial, in
    /// tick order, and only for trials `trials.csv` has. `visit`'s errors come back as they
    /// are; reading errors as `E::from` a [`ReportError`].
    pub fn for_each_trial_ticks<E: From<ReportError>>(
        &self,
        mut wanted: impl FnMut(&TrialRecord) -> bool,
        mut visit: impl FnMut(&TrialRecord, &[TickRecord]) -> Result<(), E>,
    ) -> Result<(), E> {
        let path = self.ticks_path();
        let mut reader = open_csv(&path)?;
        let header = reader.headers().map_err(|e| csv_error(&path, e))?.clone();
        let names: Vec<&str> = header.iter().collect();
        let table = tick_table(0);
        let cols = table
            .reader(&names, Some(&TICK_READ))
            .map_err(|m| missing(&path, m))?;
        let by_id: HashMap<u64, usize> = self
            .trials
            .iter()
            .enumerate()
            .map(|(i, t)| (t.trial_id, i))
            .collect();
        let mut current: Option<(usize, bool)> = None;
        let mut done = vec![false; self.trials.len()];
        let mut buffer: Vec<TickRecord> = Vec::new();
        let mut rec = csv::StringRecord::new();
        let mut labels: &[String] = &[];
        loop {
            let more = reader
                .read_record(&mut rec)
                .map_err(|e| csv_error(&path, e))?;
            let id: Option<u64> = if more {
                let mut id = TickRecord::default();
                cols.read_one("trial_id", |i| rec.get(i), &mut id)
                    .map_err(|e| field_error(&path, &rec, e))?;
                Some(id.trial_id)
            } else {
                None
            };
            let line = rec.position().map_or(0, |p| p.line());
            let aside = id.is_some_and(|id| self.set_aside.contains(&id));
            let index = match id {
                Some(_) if aside => None,
                Some(id) => Some(*by_id.get(&id).ok_or_else(|| ReportError::Field {
                    path: path.clone(),
                    line,
                    column: "trial_id".into(),
                    message: format!("trial {id} is not in trials.csv"),
                })?),
                None => None,
            };
            if let Some((ci, keep)) = current {
                if index != Some(ci) {
                    if keep {
                        visit(&self.trials[ci], &buffer)?;
                    }
                    buffer.clear();
                    done[ci] = true;
                    current = None;
                }
            }
            let Some(i) = index else {
                if aside {
                    continue;
                }
                break;
            };
            if current.is_none() {
                if done[i] {
                    return Err(ReportError::Field {
                        path: path.clone(),
                        line,
                        column: "trial_id".into(),
                        message: format!(
                            "trial {} appears again after other trials' ticks",
                            self.trials[i].trial_id
                        ),
                    }
                    .into());
                }
                current = Some((i, wanted(&self.trials[i])));
                labels = self.scene_targets(&self.trials[i].scene)?;
            }
            if current.is_some_and(|(_, keep)| keep) {
                let mut row = TickRecord::default();
                cols.read(|i| rec.get(i), &mut row)
                    .map_err(|e| field_error(&path, &rec, e))?;
                let answers = RecognizerKind::ALL.iter().map(|k| {
                    (
                        format!("{}_target", k.column_prefix()),
                        &row.answer(*k).target,
                    )
                });
                let assisted = ("assist_target".to_string(), &row.assist_target);
                for (column, answer) in answers.chain([assisted]) {
                    if !answer.is_empty() && !labels.contains(answer) {
                        return Err(ReportError::Field {
                            path: path.clone(),
                            line,
                            column,
                            message: format!(
                                "`{answer}` is not a target of scene `{}` in the manifest",
                                self.trials[i].scene
                            ),
                        }
                        .into());
                    }
                }
                if let Some(last) = buffer.last() {
                    if row.tick <= last.tick {
                        return Err(ReportError::Field {
                            path: path.clone(),
                            line,
                            column: "tick".into(),
                            message: format!(
                                "tick {} follows tick {} of the same trial",
                                row.tick, last.tick
                            ),
                        }
                        .into());
                    }
                }
                buffer.push(row);
            }
        }
        if let Some(missing) = done.iter().position(|d| !d) {
            return Err(ReportError::Field {
                path,
                line: 0,
                column: "trial_id".into(),
                message: format!("trial {} has no ticks", self.trials[missing].trial_id),
            }
            .into());
        }
        Ok(())
    }
}
