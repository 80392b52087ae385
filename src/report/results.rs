//! Reading a results folder (`manifest.json`, `trials.csv`, `ticks.csv`) with errors that name
//! the file, the line and the column. `ticks.csv` is streamed one trial at a time: a study's
//! ticks never sit in memory together.

use std::collections::HashMap;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

use crate::intent::RecognizerKind;
use crate::operator::subject::Skill;
pub use crate::study::{Manifest, SubjectEntry};
use crate::study::{Mode, SceneLayout};

use super::ReportError;

/// One row of `trials.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialRow {
    /// Trial id.
    pub trial_id: u64,
    /// Scene name.
    pub scene: String,
    /// Subject id.
    pub subject: String,
    /// Skilled or unskilled.
    pub skill: Skill,
    /// True target label.
    pub target: String,
    /// Mode.
    pub mode: Mode,
    /// Repetition.
    pub repetition: u32,
    /// Task criterion met.
    pub success: bool,
    /// Time to success or timeout, s.
    pub completion_time_s: f64,
    /// Stylus path while clutched, m.
    pub master_path_m: f64,
    /// Tool path, m.
    pub slave_path_m: f64,
    /// Clutch openings.
    pub clutches: u32,
    /// HMM changes of answer.
    pub hmm_fluctuations: u32,
    /// Maximum-projection changes of answer.
    pub max_projection_fluctuations: u32,
    /// HMM fraction of its answered ticks on the true target (NaN: it never answered).
    pub hmm_accuracy: f64,
    /// HMM fraction of its answered ticks on the true object.
    pub hmm_object_accuracy: f64,
    /// Maximum-projection fraction of its answered ticks on the true target.
    pub max_projection_accuracy: f64,
    /// Maximum-projection fraction of its answered ticks on the true object.
    pub max_projection_object_accuracy: f64,
    /// HMM fraction of ticks answered (NaN in results written before the column).
    pub hmm_coverage: f64,
    /// Maximum-projection fraction of ticks answered.
    pub max_projection_coverage: f64,
    /// `hmm_accuracy` over the second half of the trial's ticks (NaN: not recorded).
    pub hmm_late_accuracy: f64,
    /// `hmm_object_accuracy` over the second half.
    pub hmm_late_object_accuracy: f64,
    /// `max_projection_accuracy` over the second half.
    pub max_projection_late_accuracy: f64,
    /// `max_projection_object_accuracy` over the second half.
    pub max_projection_late_object_accuracy: f64,
    /// The fraction of ticks assistance acted on (NaN in older results).
    pub assisted_fraction: f64,
    /// Of the assisted ticks, the fraction towards the HMM's confident answer.
    pub assist_follows_hmm: f64,
    /// The same for maximum projection's.
    pub assist_follows_max_projection: f64,
    /// HMM time to its final stable correct answer, s (NaN: none).
    pub hmm_time_to_stable_s: f64,
    /// The same for maximum projection, s.
    pub max_projection_time_to_stable_s: f64,
    /// Final position error, m.
    pub final_position_error_m: f64,
    /// Ticks in contact.
    pub contact_ticks: u64,
    /// Objects moved more than 5 mm.
    pub objects_knocked: u32,
    /// Goal-inference changes of answer (NaN-free; 0 in results written before the column).
    pub goal_fluctuations: u32,
    /// Goal-inference fraction of its answered ticks on the true target (NaN: never answered,
    /// or results written before the column).
    pub goal_accuracy: f64,
    /// Goal-inference fraction of its answered ticks on the true object.
    pub goal_object_accuracy: f64,
    /// Goal-inference time to its final stable correct answer, s (NaN: none).
    pub goal_time_to_stable_s: f64,
    /// Goal-inference fraction of ticks answered.
    pub goal_coverage: f64,
    /// `goal_accuracy` over the second half.
    pub goal_late_accuracy: f64,
    /// `goal_object_accuracy` over the second half.
    pub goal_late_object_accuracy: f64,
    /// Of the assisted ticks, the fraction towards goal inference's confident answer.
    pub assist_follows_goal: f64,
    /// Whether the file has the goal-inference columns.
    pub has_goal: bool,
    /// In a trial with a change of mind, the target the person headed for first (empty: none,
    /// or results written before the column).
    pub first_target: String,
    /// When the person changed their mind, s (NaN: no change).
    pub change_at_s: f64,
    /// From the change of mind to the HMM's first answer on the new target's object, s (NaN:
    /// no change, or it never named it).
    pub hmm_switch_time_s: f64,
    /// The same for maximum projection, s.
    pub max_projection_switch_time_s: f64,
    /// The same for goal inference, s.
    pub goal_switch_time_s: f64,
}

/// One recogniser's columns of a trial row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecognizerStats {
    /// Changes of answer.
    pub fluctuations: u32,
    /// Fraction of its answered ticks on the true target.
    pub accuracy: f64,
    /// Fraction of its answered ticks on the true object.
    pub object_accuracy: f64,
    /// Fraction of ticks answered.
    pub coverage: f64,
    /// `accuracy` over the second half of the trial's ticks.
    pub late_accuracy: f64,
    /// `object_accuracy` over the second half.
    pub late_object_accuracy: f64,
    /// Time to its final stable correct answer, s (NaN: none).
    pub time_to_stable_s: f64,
    /// Of the assisted ticks, the fraction towards its confident answer.
    pub assist_follows: f64,
    /// From a change of mind to its first answer on the new target's object, s (NaN: none).
    pub switch_time_s: f64,
}

impl TrialRow {
    /// Whether the simulated person changed their mind in this trial.
    pub fn changes_mind(&self) -> bool {
        !self.first_target.is_empty()
    }

    /// Whether `other` is a trial of the same simulated person (scene, subject, target, first
    /// target, repetition): the trials a paired comparison between modes matches.
    pub fn same_person(&self, other: &TrialRow) -> bool {
        self.scene == other.scene
            && self.subject == other.subject
            && self.target == other.target
            && self.first_target == other.first_target
            && self.repetition == other.repetition
    }

    /// One recogniser's columns; `None` for goal inference in results written before it ran.
    pub fn recognizer(&self, kind: RecognizerKind) -> Option<RecognizerStats> {
        Some(match kind {
            RecognizerKind::Hmm => RecognizerStats {
                fluctuations: self.hmm_fluctuations,
                accuracy: self.hmm_accuracy,
                object_accuracy: self.hmm_object_accuracy,
                coverage: self.hmm_coverage,
                late_accuracy: self.hmm_late_accuracy,
                late_object_accuracy: self.hmm_late_object_accuracy,
                time_to_stable_s: self.hmm_time_to_stable_s,
                assist_follows: self.assist_follows_hmm,
                switch_time_s: self.hmm_switch_time_s,
            },
            RecognizerKind::MaxProjection => RecognizerStats {
                fluctuations: self.max_projection_fluctuations,
                accuracy: self.max_projection_accuracy,
                object_accuracy: self.max_projection_object_accuracy,
                coverage: self.max_projection_coverage,
                late_accuracy: self.max_projection_late_accuracy,
                late_object_accuracy: self.max_projection_late_object_accuracy,
                time_to_stable_s: self.max_projection_time_to_stable_s,
                assist_follows: self.assist_follows_max_projection,
                switch_time_s: self.max_projection_switch_time_s,
            },
            RecognizerKind::Goal if self.has_goal => RecognizerStats {
                fluctuations: self.goal_fluctuations,
                accuracy: self.goal_accuracy,
                object_accuracy: self.goal_object_accuracy,
                coverage: self.goal_coverage,
                late_accuracy: self.goal_late_accuracy,
                late_object_accuracy: self.goal_late_object_accuracy,
                time_to_stable_s: self.goal_time_to_stable_s,
                assist_follows: self.assist_follows_goal,
                switch_time_s: self.goal_switch_time_s,
            },
            RecognizerKind::Goal => return None,
        })
    }
}

/// One row of `ticks.csv` (the columns figures use).
#[derive(Debug, Clone, PartialEq)]
pub struct TickRow {
    /// Tick number.
    pub tick: u64,
    /// Time since the trial began, s.
    pub t_s: f64,
    /// Clutch held.
    pub clutch: bool,
    /// Tool position in the arm's base frame, m.
    pub xyz_m: [f64; 3],
    /// Distance to the true target's preshape, m.
    pub position_error_m: f64,
    /// HMM answer (empty: none).
    pub hmm_target: String,
    /// Its posterior probability.
    pub hmm_probability: f64,
    /// Maximum-projection answer (empty: none).
    pub max_projection_target: String,
    /// Goal-inference answer (empty: none, or results written before the column).
    pub goal_target: String,
    /// Target assisted towards (empty: none).
    pub assist_target: String,
    /// Arm touching something.
    pub contact: bool,
}

impl TickRow {
    /// One recogniser's answer on this tick (empty: none, or results written before its
    /// column).
    pub fn answer(&self, kind: RecognizerKind) -> &str {
        match kind {
            RecognizerKind::Hmm => &self.hmm_target,
            RecognizerKind::MaxProjection => &self.max_projection_target,
            RecognizerKind::Goal => &self.goal_target,
        }
    }
}

/// A results folder, read and checked: the manifest and every trial row; ticks on demand.
#[derive(Debug, Clone)]
pub struct Results {
    /// The folder.
    pub dir: PathBuf,
    /// Its manifest.
    pub manifest: Manifest,
    /// `trials.csv`, in file order.
    pub trials: Vec<TrialRow>,
    /// Trials of `trials.csv` set aside ([`Results::split_changes_of_mind`]): their ticks are
    /// skipped.
    set_aside: std::collections::HashSet<u64>,
}

/// Column positions found from a CSV header, for errors that name the column.
struct Columns {
    path: PathBuf,
    index: HashMap<String, usize>,
}

impl Columns {
    fn new(
        path: &Path,
        header: &csv::StringRecord,
        required: &[&str],
    ) -> Result<Self, ReportError> {
        let index: HashMap<String, usize> = header
            .iter()
            .enumerate()
            .map(|(i, h)| (h.to_string(), i))
            .collect();
        let missing: Vec<&str> = required
            .iter()
            .copied()
            .filter(|c| !index.contains_key(*c))
            .collect();
        if !missing.is_empty() {
            return Err(ReportError::MissingColumns {
                path: path.to_path_buf(),
                columns: missing.join(", "),
            });
        }
        Ok(Self {
            path: path.to_path_buf(),
            index,
        })
    }

    fn raw<'r>(&self, rec: &'r csv::StringRecord, column: &str) -> Result<&'r str, ReportError> {
        let line = rec.position().map_or(0, |p| p.line());
        self.index
            .get(column)
            .and_then(|&i| rec.get(i))
            .ok_or_else(|| ReportError::Field {
                path: self.path.clone(),
                line,
                column: column.into(),
                message: "the row is shorter than the header".into(),
            })
    }

    fn parse<T: std::str::FromStr>(
        &self,
        rec: &csv::StringRecord,
        column: &str,
        what: &str,
    ) -> Result<T, ReportError> {
        let text = self.raw(rec, column)?;
        text.trim().parse().map_err(|_| ReportError::Field {
            path: self.path.clone(),
            line: rec.position().map_or(0, |p| p.line()),
            column: column.into(),
            message: format!("`{text}` is not {what}"),
        })
    }

    fn number(&self, rec: &csv::StringRecord, column: &str) -> Result<f64, ReportError> {
        self.parse(rec, column, "a number")
    }

    /// A column added after the first results were written: NaN where the file has none.
    fn later_number(&self, rec: &csv::StringRecord, column: &str) -> Result<f64, ReportError> {
        if self.index.contains_key(column) {
            self.number(rec, column)
        } else {
            Ok(f64::NAN)
        }
    }

    /// A count column added after the first results were written: 0 where the file has none.
    fn later_count(&self, rec: &csv::StringRecord, column: &str) -> Result<u32, ReportError> {
        if self.index.contains_key(column) {
            self.parse(rec, column, "a count")
        } else {
            Ok(0)
        }
    }

    /// A text column added after the first results were written: empty where the file has
    /// none.
    fn later_raw<'r>(
        &self,
        rec: &'r csv::StringRecord,
        column: &str,
    ) -> Result<&'r str, ReportError> {
        if self.index.contains_key(column) {
            self.raw(rec, column)
        } else {
            Ok("")
        }
    }

    fn has(&self, column: &str) -> bool {
        self.index.contains_key(column)
    }

    fn flag(&self, rec: &csv::StringRecord, column: &str) -> Result<bool, ReportError> {
        match self.raw(rec, column)?.trim() {
            "0" => Ok(false),
            "1" => Ok(true),
            other => Err(ReportError::Field {
                path: self.path.clone(),
                line: rec.position().map_or(0, |p| p.line()),
                column: column.into(),
                message: format!("`{other}` is not 0 or 1"),
            }),
        }
    }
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

fn csv_error(path: &Path, e: csv::Error) -> ReportError {
    let line = e.position().map_or(0, |p| p.line());
    ReportError::Field {
        path: path.to_path_buf(),
        line,
        column: String::new(),
        message: e.to_string(),
    }
}

const TRIAL_COLUMNS: [&str; 24] = [
    "trial_id",
    "scene",
    "subject",
    "skill",
    "target",
    "mode",
    "repetition",
    "success",
    "completion_time_s",
    "master_path_m",
    "slave_path_m",
    "clutches",
    "hmm_fluctuations",
    "max_projection_fluctuations",
    "hmm_accuracy",
    "hmm_object_accuracy",
    "max_projection_accuracy",
    "max_projection_object_accuracy",
    "hmm_time_to_stable_s",
    "max_projection_time_to_stable_s",
    "final_position_error_m",
    "contact_ticks",
    "objects_knocked",
    "seed",
];

const TICK_COLUMNS: [&str; 13] = [
    "trial_id",
    "tick",
    "t_s",
    "clutch",
    "x_m",
    "y_m",
    "z_m",
    "position_error_m",
    "hmm_target",
    "hmm_probability",
    "max_projection_target",
    "assist_target",
    "contact",
];

/// Values a trial row cannot hold: times and lengths negative or not finite, fractions outside
/// [0, 1], a success without a time.
fn check_values(path: &Path, line: u64, t: &TrialRow) -> Result<(), ReportError> {
    let bad = |column: &str, message: String| ReportError::Field {
        path: path.to_path_buf(),
        line,
        column: column.into(),
        message,
    };
    for (column, v) in [
        ("completion_time_s", t.completion_time_s),
        ("master_path_m", t.master_path_m),
        ("slave_path_m", t.slave_path_m),
        ("final_position_error_m", t.final_position_error_m),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(bad(
                column,
                format!("`{v}` is not a finite non-negative number"),
            ));
        }
    }
    for (column, v) in [
        ("hmm_accuracy", t.hmm_accuracy),
        ("hmm_object_accuracy", t.hmm_object_accuracy),
        ("max_projection_accuracy", t.max_projection_accuracy),
        (
            "max_projection_object_accuracy",
            t.max_projection_object_accuracy,
        ),
        ("hmm_coverage", t.hmm_coverage),
        ("max_projection_coverage", t.max_projection_coverage),
        ("hmm_late_accuracy", t.hmm_late_accuracy),
        ("hmm_late_object_accuracy", t.hmm_late_object_accuracy),
        (
            "max_projection_late_accuracy",
            t.max_projection_late_accuracy,
        ),
        (
            "max_projection_late_object_accuracy",
            t.max_projection_late_object_accuracy,
        ),
        ("assisted_fraction", t.assisted_fraction),
        ("assist_follows_hmm", t.assist_follows_hmm),
        (
            "assist_follows_max_projection",
            t.assist_follows_max_projection,
        ),
        ("goal_accuracy", t.goal_accuracy),
        ("goal_object_accuracy", t.goal_object_accuracy),
        ("goal_coverage", t.goal_coverage),
        ("goal_late_accuracy", t.goal_late_accuracy),
        ("goal_late_object_accuracy", t.goal_late_object_accuracy),
        ("assist_follows_goal", t.assist_follows_goal),
    ] {
        // NaN: no answered tick (or a column older results do not have).
        if !(v.is_nan() || (0.0..=1.0).contains(&v)) {
            return Err(bad(
                column,
                format!("`{v}` is neither NaN nor a fraction between 0 and 1"),
            ));
        }
    }
    for (column, v) in [
        ("hmm_time_to_stable_s", t.hmm_time_to_stable_s),
        (
            "max_projection_time_to_stable_s",
            t.max_projection_time_to_stable_s,
        ),
        ("goal_time_to_stable_s", t.goal_time_to_stable_s),
        ("change_at_s", t.change_at_s),
        ("hmm_switch_time_s", t.hmm_switch_time_s),
        (
            "max_projection_switch_time_s",
            t.max_projection_switch_time_s,
        ),
        ("goal_switch_time_s", t.goal_switch_time_s),
    ] {
        // NaN: never stable on the true target (no change of mind, never switched).
        if !(v.is_nan() || (v.is_finite() && v >= 0.0)) {
            return Err(bad(column, format!("`{v}` is neither NaN nor a time")));
        }
    }
    Ok(())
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
        let mut reader = open_csv(&trials_path)?;
        let header = reader
            .headers()
            .map_err(|e| csv_error(&trials_path, e))?
            .clone();
        let cols = Columns::new(&trials_path, &header, &TRIAL_COLUMNS)?;
        let mut trials = Vec::new();
        for rec in reader.records() {
            let rec = rec.map_err(|e| csv_error(&trials_path, e))?;
            let mode_text = cols.raw(&rec, "mode")?;
            let mode: Mode = mode_text.parse().map_err(|m: String| ReportError::Field {
                path: trials_path.clone(),
                line: rec.position().map_or(0, |p| p.line()),
                column: "mode".into(),
                message: m,
            })?;
            let row = TrialRow {
                trial_id: cols.parse(&rec, "trial_id", "a trial id")?,
                scene: cols.raw(&rec, "scene")?.to_string(),
                subject: cols.raw(&rec, "subject")?.to_string(),
                skill: cols.parse(&rec, "skill", "`skilled`, `unskilled` or `recorded`")?,
                target: cols.raw(&rec, "target")?.to_string(),
                mode,
                repetition: cols.parse(&rec, "repetition", "a repetition number")?,
                success: cols.flag(&rec, "success")?,
                completion_time_s: cols.number(&rec, "completion_time_s")?,
                master_path_m: cols.number(&rec, "master_path_m")?,
                slave_path_m: cols.number(&rec, "slave_path_m")?,
                clutches: cols.parse(&rec, "clutches", "a count")?,
                hmm_fluctuations: cols.parse(&rec, "hmm_fluctuations", "a count")?,
                max_projection_fluctuations: cols.parse(
                    &rec,
                    "max_projection_fluctuations",
                    "a count",
                )?,
                hmm_accuracy: cols.number(&rec, "hmm_accuracy")?,
                hmm_object_accuracy: cols.number(&rec, "hmm_object_accuracy")?,
                max_projection_accuracy: cols.number(&rec, "max_projection_accuracy")?,
                max_projection_object_accuracy: cols
                    .number(&rec, "max_projection_object_accuracy")?,
                hmm_coverage: cols.later_number(&rec, "hmm_coverage")?,
                max_projection_coverage: cols.later_number(&rec, "max_projection_coverage")?,
                hmm_late_accuracy: cols.later_number(&rec, "hmm_late_accuracy")?,
                hmm_late_object_accuracy: cols.later_number(&rec, "hmm_late_object_accuracy")?,
                max_projection_late_accuracy: cols
                    .later_number(&rec, "max_projection_late_accuracy")?,
                max_projection_late_object_accuracy: cols
                    .later_number(&rec, "max_projection_late_object_accuracy")?,
                assisted_fraction: cols.later_number(&rec, "assisted_fraction")?,
                assist_follows_hmm: cols.later_number(&rec, "assist_follows_hmm")?,
                assist_follows_max_projection: cols
                    .later_number(&rec, "assist_follows_max_projection")?,
                hmm_time_to_stable_s: cols.number(&rec, "hmm_time_to_stable_s")?,
                max_projection_time_to_stable_s: cols
                    .number(&rec, "max_projection_time_to_stable_s")?,
                final_position_error_m: cols.number(&rec, "final_position_error_m")?,
                contact_ticks: cols.parse(&rec, "contact_ticks", "a count")?,
                objects_knocked: cols.parse(&rec, "objects_knocked", "a count")?,
                goal_fluctuations: cols.later_count(&rec, "goal_fluctuations")?,
                goal_accuracy: cols.later_number(&rec, "goal_accuracy")?,
                goal_object_accuracy: cols.later_number(&rec, "goal_object_accuracy")?,
                goal_time_to_stable_s: cols.later_number(&rec, "goal_time_to_stable_s")?,
                goal_coverage: cols.later_number(&rec, "goal_coverage")?,
                goal_late_accuracy: cols.later_number(&rec, "goal_late_accuracy")?,
                goal_late_object_accuracy: cols.later_number(&rec, "goal_late_object_accuracy")?,
                assist_follows_goal: cols.later_number(&rec, "assist_follows_goal")?,
                has_goal: cols.has("goal_accuracy"),
                first_target: cols.later_raw(&rec, "first_target")?.to_string(),
                change_at_s: cols.later_number(&rec, "change_at_s")?,
                hmm_switch_time_s: cols.later_number(&rec, "hmm_switch_time_s")?,
                max_projection_switch_time_s: cols
                    .later_number(&rec, "max_projection_switch_time_s")?,
                goal_switch_time_s: cols.later_number(&rec, "goal_switch_time_s")?,
            };
            check_values(&trials_path, rec.position().map_or(0, |p| p.line()), &row)?;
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
        Columns::new(&ticks_path, header, &TICK_COLUMNS)?;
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
    pub fn split_changes_of_mind(&self) -> (Results, Vec<TrialRow>) {
        let (changes, direct): (Vec<TrialRow>, Vec<TrialRow>) = self
            .trials
            .iter()
            .cloned()
            .partition(TrialRow::changes_mind);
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
    pub fn trial(&self, id: u64) -> Option<&TrialRow> {
        self.trials.iter().find(|t| t.trial_id == id)
    }

    /// Streams `ticks.csv`, calling `visit(trial, ticks)` once per trial whose id `wanted`
    /// accepts, with that trial's ticks in order. Checks that ticks come grouped by trial, in
    /// tick order, and only for trials `trials.csv` has. `visit`'s errors come back as they
    /// are; reading errors as `E::from` a [`ReportError`].
    pub fn for_each_trial_ticks<E: From<ReportError>>(
        &self,
        mut wanted: impl FnMut(&TrialRow) -> bool,
        mut visit: impl FnMut(&TrialRow, &[TickRow]) -> Result<(), E>,
    ) -> Result<(), E> {
        let path = self.ticks_path();
        let mut reader = open_csv(&path)?;
        let header = reader.headers().map_err(|e| csv_error(&path, e))?.clone();
        let cols = Columns::new(&path, &header, &TICK_COLUMNS)?;
        let by_id: HashMap<u64, usize> = self
            .trials
            .iter()
            .enumerate()
            .map(|(i, t)| (t.trial_id, i))
            .collect();
        let mut current: Option<(usize, bool)> = None;
        let mut done = vec![false; self.trials.len()];
        let mut buffer: Vec<TickRow> = Vec::new();
        let mut rec = csv::StringRecord::new();
        let mut labels: &[String] = &[];
        loop {
            let more = reader
                .read_record(&mut rec)
                .map_err(|e| csv_error(&path, e))?;
            let id: Option<u64> = if more {
                Some(cols.parse(&rec, "trial_id", "a trial id")?)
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
                let row = TickRow {
                    tick: cols.parse(&rec, "tick", "a tick number")?,
                    t_s: cols.number(&rec, "t_s")?,
                    clutch: cols.flag(&rec, "clutch")?,
                    xyz_m: [
                        cols.number(&rec, "x_m")?,
                        cols.number(&rec, "y_m")?,
                        cols.number(&rec, "z_m")?,
                    ],
                    position_error_m: cols.number(&rec, "position_error_m")?,
                    hmm_target: cols.raw(&rec, "hmm_target")?.to_string(),
                    hmm_probability: cols.number(&rec, "hmm_probability")?,
                    max_projection_target: cols.raw(&rec, "max_projection_target")?.to_string(),
                    goal_target: cols.later_raw(&rec, "goal_target")?.to_string(),
                    assist_target: cols.raw(&rec, "assist_target")?.to_string(),
                    contact: cols.flag(&rec, "contact")?,
                };
                for (column, answer) in [
                    ("hmm_target", &row.hmm_target),
                    ("max_projection_target", &row.max_projection_target),
                    ("goal_target", &row.goal_target),
                    ("assist_target", &row.assist_target),
                ] {
                    if !answer.is_empty() && !labels.contains(answer) {
                        return Err(ReportError::Field {
                            path: path.clone(),
                            line,
                            column: column.into(),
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
