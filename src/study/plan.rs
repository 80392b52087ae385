//! The study file, the trial plan, seeds and shards.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use toml::Spanned;

use crate::intent::{Recognition, RecognizerKind};

/// How a trial is assisted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// No scaling at all.
    Unassisted,
    /// Scaling towards the maximum-projection recogniser's answer.
    MaxProjection,
    /// Scaling towards the HMM recogniser's answer.
    Hmm,
    /// Scaling towards the goal-inference recogniser's answer.
    Goal,
    /// Scaling towards the true target: the ceiling.
    Oracle,
}

impl Mode {
    /// Every mode, in the order results list them.
    pub const ALL: [Mode; 5] = [
        Mode::Unassisted,
        Mode::MaxProjection,
        Mode::Hmm,
        Mode::Goal,
        Mode::Oracle,
    ];

    /// The name used in files and on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Mode::Unassisted => "unassisted",
            Mode::MaxProjection => "max-projection",
            Mode::Hmm => "hmm",
            Mode::Goal => "goal",
            Mode::Oracle => "oracle",
        }
    }

    /// The target assistance scales towards this tick (an index into the scene's targets), or
    /// none: nothing when unassisted, the true target `truth` for the oracle, and otherwise the
    /// answer of the recogniser the mode follows (`follows`, [`AssistSettings::follows`]) when
    /// it is confident enough to act on. `answers` are every recogniser's, in
    /// [`RecognizerKind::ALL`] order.
    pub fn choose(
        &self,
        follows: Option<RecognizerKind>,
        truth: usize,
        answers: &[Recognition],
    ) -> Option<usize> {
        match self {
            Mode::Unassisted => None,
            Mode::Oracle => Some(truth),
            Mode::MaxProjection | Mode::Hmm | Mode::Goal => follows
                .and_then(|r| answers.get(r.index()))
                .and_then(Recognition::confident_target),
        }
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Mode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Mode::ALL
            .iter()
            .copied()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                format!("unknown mode `{s}` (modes: unassisted, max-projection, hmm, goal, oracle)")
            })
    }
}

/// When a trial is done.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TaskCriterion {
    /// The tool must be within this distance of the target preshape, mm.
    pub position_tolerance_mm: f64,
    /// ... and within this angle of its orientation, degrees.
    pub orientation_tolerance_deg: f64,
    /// ... for this long without a break, s.
    pub hold_s: f64,
    /// A trial that has not succeeded by then fails, s.
    pub timeout_s: f64,
}

impl Default for TaskCriterion {
    /// 10 mm, 5 degrees, held 0.5 s; timeout 120 s **(assumed)**.
    fn default() -> Self {
        Self {
            position_tolerance_mm: 10.0,
            orientation_tolerance_deg: 5.0,
            hold_s: 0.5,
            timeout_s: 120.0,
        }
    }
}

impl TaskCriterion {
    /// Whether a tool this far from the target preshape (m, rad) is within the tolerances.
    pub fn within(&self, position_error_m: f64, orientation_error_rad: f64) -> bool {
        position_error_m <= self.position_tolerance_mm * 1e-3
            && orientation_error_rad <= self.orientation_tolerance_deg.to_radians()
    }
}

/// The task's hold (SPEC section 11): done once the tool has been within the tolerances for
/// `hold_s` without a break.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldTimer {
    hold_s: f64,
    since: Option<f64>,
}

impl HoldTimer {
    /// A timer for holds of `hold_s` seconds.
    pub fn new(hold_s: f64) -> Self {
        Self {
            hold_s,
            since: None,
        }
    }

    /// At time `t_s` the tool is (`within`) or is not within the tolerances; returns whether it
    /// has now been within them for the hold time (with 1 ns of slack for the rounding of
    /// `t_s`).
    pub fn update(&mut self, t_s: f64, within: bool) -> bool {
        if !within {
            self.since = None;
            return false;
        }
        let since = *self.since.get_or_insert(t_s);
        t_s - since + 1e-9 >= self.hold_s
    }

    /// When the current run within the tolerances began, s.
    pub fn since_s(&self) -> Option<f64> {
        self.since
    }
}

/// The target rule that takes one grasp of each object: object `j` (in the scene file's order)
/// its grasp `j mod K_j`, taking the objects' grasps in turn rather than always the first (on
/// the default scene `C1/top`, `B1/side`, `P1/right`, `P2/top`, `C2/top`, `B2/side`).
pub const ONE_GRASP_PER_OBJECT: &str = "one-grasp-per-object";

/// Which targets a study runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum TargetSelection {
    /// A rule: `"all"`, every grasp of every object of each scene, or
    /// `"one-grasp-per-object"` ([`ONE_GRASP_PER_OBJECT`]).
    All(String),
    /// Labels such as `C2/top`, which every scene must have.
    List(Vec<String>),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStudy {
    name: Spanned<String>,
    seed: u64,
    scenes: Spanned<Vec<String>>,
    subjects: Spanned<Vec<String>>,
    targets: Spanned<TargetSelection>,
    modes: Spanned<Vec<String>>,
    #[serde(default = "one")]
    repetitions: Spanned<u32>,
    #[serde(default)]
    model: Option<String>,
    #[serde(default)]
    task: TaskCriterion,
    #[serde(default)]
    teleop: crate::teleop::TeleopConfig,
    #[serde(default)]
    physics: crate::sim::SimConfig,
    #[serde(default = "default_recognizer")]
    recognizer: Spanned<crate::intent::RecognizerSettings>,
    #[serde(default)]
    output: OutputSettings,
    #[serde(default)]
    assist: AssistSettings,
    #[serde(default)]
    change_of_mind: Option<Spanned<ChangeOfMind>>,
}

/// The rule that picks what a simulated person who changes their mind heads for first: the
/// first of the study's targets on the next object (objects in the order the study's targets
/// first name them, after the last back to the first).
pub const NEXT_OBJECT: &str = "next-object";

/// Trials in which the simulated person changes their mind (`[change_of_mind]`): they set out
/// for a first target and, `after_s` into the trial, turn to the trial's own target, which is
/// what the trial must reach. With the section the plan holds, after every trial without a
/// change, one such trial for every (scene, subject, target, mode, repetition), so adding the
/// section changes none of the other trials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChangeOfMind {
    /// When the person changes their mind, s into the trial.
    pub after_s: f64,
    /// What they head for first: [`NEXT_OBJECT`] (the only rule, and the default).
    #[serde(default = "next_object")]
    pub first: String,
    /// The modes these trials run in, each one of the study's (default: all of them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes: Option<Vec<Mode>>,
}

fn next_object() -> String {
    NEXT_OBJECT.to_string()
}

/// Which recogniser each assisted mode follows (`[assist]`): by default each mode its own
/// namesake. A study may point one elsewhere (`hmm = "max-projection"`), which is how the
/// regression guard's test shows that the guard notices assistance that follows the wrong
/// recogniser.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default, rename_all = "kebab-case")]
pub struct AssistSettings {
    /// The recogniser `hmm` mode assists towards.
    pub hmm: RecognizerKind,
    /// The recogniser `max-projection` mode assists towards.
    pub max_projection: RecognizerKind,
    /// The recogniser `goal` mode assists towards.
    pub goal: RecognizerKind,
}

impl Default for AssistSettings {
    fn default() -> Self {
        Self {
            hmm: RecognizerKind::Hmm,
            max_projection: RecognizerKind::MaxProjection,
            goal: RecognizerKind::Goal,
        }
    }
}

impl AssistSettings {
    /// The recogniser `mode` assists towards (none: unassisted, or the oracle's truth).
    pub fn follows(&self, mode: Mode) -> Option<RecognizerKind> {
        match mode {
            Mode::Hmm => Some(self.hmm),
            Mode::MaxProjection => Some(self.max_projection),
            Mode::Goal => Some(self.goal),
            Mode::Unassisted | Mode::Oracle => None,
        }
    }

    /// Whether every assisted mode follows its namesake.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// What a study writes beyond `trials.csv`, `ticks.csv` and the manifest (`[output]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSettings {
    /// Write `scores.csv`: every recogniser's score over every target on every tick, long form
    /// (18 targets and three recognisers make 54 rows a tick: off by default).
    pub scores: bool,
}

fn default_recognizer() -> Spanned<crate::intent::RecognizerSettings> {
    Spanned::new(0..0, Default::default())
}

fn one() -> Spanned<u32> {
    Spanned::new(0..0, 1)
}

/// A parsed study file (also the study as a manifest records it).
///
/// Read from a manifest, every field but the name and seed may be missing (a hand-written or
/// older manifest) and takes its default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Study {
    /// The study's name: results go to `results/<name>/`.
    pub name: String,
    /// The study seed; each trial's seed derives from it and the simulated person the trial
    /// is for ([`person_seed`]).
    pub seed: u64,
    /// Scene files, as written (relative to the study file).
    #[serde(default)]
    pub scenes: Vec<String>,
    /// Subject files, as written (relative to the study file).
    #[serde(default)]
    pub subjects: Vec<String>,
    /// The targets.
    #[serde(default = "all_targets")]
    pub targets: TargetSelection,
    /// The modes.
    #[serde(default)]
    pub modes: Vec<Mode>,
    /// Repetitions of each (scene, subject, target, mode).
    #[serde(default = "one_repetition")]
    pub repetitions: u32,
    /// The trained model file, as written (relative to the study file), if given.
    #[serde(default)]
    pub model: Option<String>,
    /// When a trial is done.
    #[serde(default)]
    pub task: TaskCriterion,
    /// Teleoperation settings (frame, gains, device, IK).
    #[serde(default)]
    pub teleop: crate::teleop::TeleopConfig,
    /// Physics settings.
    #[serde(default)]
    pub physics: crate::sim::SimConfig,
    /// The recognisers' settings (`[recognizer.hmm]`).
    #[serde(default)]
    pub recognizer: crate::intent::RecognizerSettings,
    /// What the study writes besides trials and ticks (`[output]`).
    #[serde(default)]
    pub output: OutputSettings,
    /// Which recogniser each assisted mode follows (`[assist]`); written only when not the
    /// default.
    #[serde(default, skip_serializing_if = "AssistSettings::is_default")]
    pub assist: AssistSettings,
    /// Trials in which the person changes their mind (`[change_of_mind]`), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub change_of_mind: Option<ChangeOfMind>,
}

fn all_targets() -> TargetSelection {
    TargetSelection::All("all".into())
}

fn one_repetition() -> u32 {
    1
}

/// A study file that cannot be used.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum StudyError {
    /// Not TOML, or not a study's keys and types.
    #[error("line {line}, column {column}: {message}")]
    Parse {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the parser said.
        message: String,
    },
    /// A value is out of range.
    #[error("line {line}, field `{field}`: {message}")]
    Invalid {
        /// 1-based line.
        line: usize,
        /// The field.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A shard that does not exist.
    #[error("shard `{0}`: expected i/n with 0 <= i < n, such as 0/4")]
    Shard(String),
}

fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

impl Study {
    /// Reads a study file; errors name the line and field.
    pub fn from_toml_str(text: &str) -> Result<Self, StudyError> {
        let raw: RawStudy = toml::from_str(text).map_err(|e| {
            let offset = e.span().map_or(0, |s| s.start);
            let line = line_of(text, offset);
            let col_start = text[..offset.min(text.len())]
                .rfind('\n')
                .map_or(0, |p| p + 1);
            StudyError::Parse {
                line,
                column: offset.saturating_sub(col_start) + 1,
                message: e.message().trim().to_string(),
            }
        })?;
        let invalid =
            |s: std::ops::Range<usize>, field: &str, message: String| StudyError::Invalid {
                line: line_of(text, s.start),
                field: field.to_string(),
                message,
            };
        let name = raw.name.get_ref().trim().to_string();
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
            || name.starts_with('.')
        {
            return Err(invalid(raw.name.span(), "name", format!("`{name}` must be letters, digits, `-`, `_` or `.` (it names the results folder)")));
        }
        for (field, list) in [("scenes", &raw.scenes), ("subjects", &raw.subjects)] {
            if list.get_ref().is_empty() {
                return Err(invalid(
                    list.span(),
                    field,
                    "needs at least one file".into(),
                ));
            }
        }
        let mut modes = Vec::new();
        for m in raw.modes.get_ref() {
            let mode = m
                .parse::<Mode>()
                .map_err(|e| invalid(raw.modes.span(), "modes", e))?;
            if modes.contains(&mode) {
                return Err(invalid(
                    raw.modes.span(),
                    "modes",
                    format!("`{m}` is listed twice"),
                ));
            }
            modes.push(mode);
        }
        if modes.is_empty() {
            return Err(invalid(
                raw.modes.span(),
                "modes",
                "needs at least one mode".into(),
            ));
        }
        match raw.targets.get_ref() {
            TargetSelection::All(s) if s != "all" && s != ONE_GRASP_PER_OBJECT => {
                return Err(invalid(
                    raw.targets.span(),
                    "targets",
                    format!(
                        "`{s}`: give \"all\", \"{ONE_GRASP_PER_OBJECT}\" or a list of labels such as [\"C2/top\"]"
                    ),
                ));
            }
            TargetSelection::List(l) if l.is_empty() => {
                return Err(invalid(
                    raw.targets.span(),
                    "targets",
                    "the list is empty".into(),
                ));
            }
            _ => {}
        }
        if *raw.repetitions.get_ref() == 0 {
            return Err(invalid(
                raw.repetitions.span(),
                "repetitions",
                "must be at least 1".into(),
            ));
        }
        let t = raw.task;
        for (field, v) in [
            ("task.position_tolerance_mm", t.position_tolerance_mm),
            (
                "task.orientation_tolerance_deg",
                t.orientation_tolerance_deg,
            ),
            ("task.timeout_s", t.timeout_s),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(invalid(
                    0..0,
                    field,
                    format!("must be a finite number above zero, got {v}"),
                ));
            }
        }
        if !(t.hold_s >= 0.0 && t.hold_s < t.timeout_s) {
            return Err(invalid(
                0..0,
                "task.hold_s",
                format!(
                    "must be zero or more and below the timeout, got {}",
                    t.hold_s
                ),
            ));
        }
        raw.teleop
            .validate()
            .map_err(|e| invalid(0..0, "teleop", e.to_string()))?;
        if let Some(c) = &raw.change_of_mind {
            let span = c.span();
            let c = c.get_ref();
            if !(c.after_s > 0.0 && c.after_s < t.timeout_s) {
                return Err(invalid(
                    span,
                    "change_of_mind.after_s",
                    format!(
                        "must be above zero and below the timeout ({} s), got {}",
                        t.timeout_s, c.after_s
                    ),
                ));
            }
            if let Some(m) = c.modes.iter().flatten().find(|m| !modes.contains(m)) {
                return Err(invalid(
                    span,
                    "change_of_mind.modes",
                    format!("`{m}` is not one of the study's modes"),
                ));
            }
            if let Some(m) = c.modes.as_ref().and_then(|m| {
                m.iter()
                    .enumerate()
                    .find(|(i, x)| m[..*i].contains(x))
                    .map(|(_, x)| *x)
            }) {
                return Err(invalid(
                    span,
                    "change_of_mind.modes",
                    format!("`{m}` is listed twice"),
                ));
            }
            if c.modes.as_ref().is_some_and(|m| m.is_empty()) {
                return Err(invalid(
                    span,
                    "change_of_mind.modes",
                    "the list is empty".into(),
                ));
            }
            if c.first != NEXT_OBJECT {
                return Err(invalid(
                    span,
                    "change_of_mind.first",
                    format!("`{}`: the only rule is \"{NEXT_OBJECT}\"", c.first),
                ));
            }
        }
        raw.recognizer
            .get_ref()
            .validate()
            .map_err(|e| invalid(raw.recognizer.span(), "recognizer.hmm", e.to_string()))?;
        Ok(Self {
            name,
            seed: raw.seed,
            scenes: raw.scenes.into_inner(),
            subjects: raw.subjects.into_inner(),
            targets: raw.targets.into_inner(),
            modes,
            repetitions: raw.repetitions.into_inner(),
            model: raw.model,
            task: t,
            teleop: raw.teleop,
            physics: raw.physics,
            recognizer: raw.recognizer.into_inner(),
            output: raw.output,
            assist: raw.assist,
            change_of_mind: raw.change_of_mind.map(Spanned::into_inner),
        })
    }

    /// The plan: every (scene, subject, target, mode, repetition), scene-major, with ids from 0
    /// and seeds from the study seed and the simulated person ([`person_seed`]: the same in
    /// every mode of a (scene, subject, target, repetition)). `targets[s]` are the labels scene
    /// `s` offers, `scene_names[s]` its name and `subject_ids[j]` subject `j`'s id (from their
    /// files, so that the seeds do not change when the study's files move; a missing entry
    /// falls back to the path the study gives).
    pub fn plan(
        &self,
        targets: &[Vec<String>],
        scene_names: &[String],
        subject_ids: &[String],
    ) -> Result<Vec<TrialSpec>, StudyError> {
        let mut out = Vec::new();
        let mut selections = Vec::with_capacity(targets.len());
        for (si, scene_targets) in targets.iter().enumerate() {
            let labels: Vec<String> = match &self.targets {
                TargetSelection::All(rule) if rule == ONE_GRASP_PER_OBJECT => {
                    one_grasp_per_object(scene_targets)
                }
                TargetSelection::All(_) => scene_targets.clone(),
                TargetSelection::List(l) => {
                    for label in l {
                        if !scene_targets.contains(label) {
                            return Err(StudyError::Invalid {
                                line: 0,
                                field: "targets".into(),
                                message: format!(
                                    "scene `{}` has no target `{label}` (it has {})",
                                    self.scenes.get(si).map_or("?", |s| s.as_str()),
                                    scene_targets.join(", ")
                                ),
                            });
                        }
                    }
                    l.clone()
                }
            };
            let trials = Trials {
                scene: si,
                labels: &labels,
                firsts: None,
                modes: &self.modes,
            };
            self.push_trials(&mut out, &trials, scene_names, subject_ids);
            selections.push(labels);
        }
        if self.change_of_mind.is_some() {
            for (si, labels) in selections.iter().enumerate() {
                let modes = self
                    .change_of_mind
                    .as_ref()
                    .and_then(|c| c.modes.clone())
                    .unwrap_or_else(|| self.modes.clone());
                let firsts =
                    next_object_targets(labels).map_err(|message| StudyError::Invalid {
                        line: 0,
                        field: "change_of_mind.first".into(),
                        message: format!(
                            "scene `{}`: {message}",
                            self.scenes.get(si).map_or("?", |s| s.as_str())
                        ),
                    })?;
                let trials = Trials {
                    scene: si,
                    labels,
                    firsts: Some(&firsts),
                    modes: &modes,
                };
                self.push_trials(&mut out, &trials, scene_names, subject_ids);
            }
        }
        Ok(out)
    }

    /// Appends the trials of `trials` in (subject, target, mode, repetition) order.
    fn push_trials(
        &self,
        out: &mut Vec<TrialSpec>,
        trials: &Trials,
        scene_names: &[String],
        subject_ids: &[String],
    ) {
        let si = trials.scene;
        for subject in 0..self.subjects.len() {
            for (i, target) in trials.labels.iter().enumerate() {
                let first = trials.firsts.and_then(|f| f.get(i));
                for &mode in trials.modes {
                    for repetition in 0..self.repetitions {
                        let id = out.len() as u64;
                        let person = Person {
                            scene: scene_names
                                .get(si)
                                .or(self.scenes.get(si))
                                .map_or("", |s| s.as_str()),
                            subject: subject_ids
                                .get(subject)
                                .or(self.subjects.get(subject))
                                .map_or("", |s| s.as_str()),
                            target,
                            first_target: first.map(String::as_str),
                            repetition,
                        };
                        out.push(TrialSpec {
                            id,
                            scene: si,
                            subject,
                            target: target.clone(),
                            mode,
                            repetition,
                            seed: person_seed(self.seed, &person),
                            first_target: first.cloned(),
                        });
                    }
                }
            }
        }
    }
}

/// One scene's block of a plan: its targets, each one's first target if the person changes
/// their mind, and the modes.
struct Trials<'a> {
    scene: usize,
    labels: &'a [String],
    firsts: Option<&'a [String]>,
    modes: &'a [Mode],
}

/// [`NEXT_OBJECT`] over a selection of target labels (`object/grasp`, each object's grasps
/// together): for each label, the first label of the next object of the selection, the last
/// object's being the first's. An error if the selection has one object only.
pub fn next_object_targets(labels: &[String]) -> Result<Vec<String>, String> {
    let object_of = |l: &str| l.split('/').next().unwrap_or_default().to_string();
    let objects = {
        let mut v: Vec<String> = Vec::new();
        for l in labels {
            let o = object_of(l);
            if !v.contains(&o) {
                v.push(o);
            }
        }
        v
    };
    if objects.len() < 2 {
        return Err(format!(
            "a change of mind needs targets on two objects or more, the study has {}",
            objects.len()
        ));
    }
    labels
        .iter()
        .map(|l| {
            let j = objects.iter().position(|o| *o == object_of(l)).unwrap_or(0);
            let next = &objects[(j + 1) % objects.len()];
            labels
                .iter()
                .find(|m| object_of(m) == *next)
                .cloned()
                .ok_or_else(|| format!("no target on `{next}`"))
        })
        .collect()
}

/// One trial of a study.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct TrialSpec {
    /// Position in the plan, from 0.
    pub id: u64,
    /// Index into the study's scenes.
    pub scene: usize,
    /// Index into the study's subjects.
    pub subject: usize,
    /// The target label, `C2/top`.
    pub target: String,
    /// The mode.
    pub mode: Mode,
    /// The repetition, from 0.
    pub repetition: u32,
    /// The trial's seed: the simulated person's ([`person_seed`]), the same in every mode.
    pub seed: u64,
    /// In a trial with a change of mind ([`ChangeOfMind`]), the target the person heads for
    /// first.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_target: Option<String>,
}

/// The simulated person a trial is for: everything random about a trial that is not the mode's
/// own doing belongs to it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Person<'a> {
    /// The scene's name (its file's `name`).
    pub scene: &'a str,
    /// The subject's id (its file's `id`).
    pub subject: &'a str,
    /// The true target's label.
    pub target: &'a str,
    /// The target they head for first, if they change their mind.
    pub first_target: Option<&'a str>,
    /// The repetition, from 0.
    pub repetition: u32,
}

/// One step of SplitMix64 from state `z`: a well-mixed 64-bit value.
pub fn splitmix64(z: u64) -> u64 {
    let mut z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A trial's seed: SplitMix64 of the study seed, then of the FNV-1a hash of the person's scene,
/// subject and target (separated by NUL; then the first target and a NUL for a person who
/// changes their mind) and of the repetition. It does not depend on the mode
/// or on the trial's place in the plan, so the modes of a (scene, subject, target, repetition)
/// meet the same simulated person, and a trial can be run alone, on any machine, in any order,
/// and draw the same numbers. The operator splits it into one stream per purpose.
pub fn person_seed(study_seed: u64, person: &Person) -> u64 {
    let mut key = Vec::with_capacity(person.scene.len() + person.subject.len() + 40);
    for part in [person.scene, person.subject, person.target]
        .into_iter()
        .chain(person.first_target)
    {
        key.extend_from_slice(part.as_bytes());
        key.push(0);
    }
    let z = splitmix64(study_seed);
    let z = splitmix64(z ^ fnv1a64(&key));
    splitmix64(z ^ person.repetition as u64)
}

/// FNV-1a (64-bit) of some bytes: the study's fingerprint in its manifest.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// One shard of a plan: trials whose id modulo `count` is `index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// From 0.
    pub index: u64,
    /// How many shards.
    pub count: u64,
}

impl Shard {
    /// The whole plan.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Whether trial `id` belongs to this shard.
    pub fn contains(&self, id: u64) -> bool {
        id % self.count == self.index
    }
}

impl FromStr for Shard {
    type Err = StudyError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || StudyError::Shard(s.to_string());
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// [`ONE_GRASP_PER_OBJECT`] over a scene's target labels (`object/grasp`, objects in order, each
/// object's grasps together).
fn one_grasp_per_object(labels: &[String]) -> Vec<String> {
    let object_of = |l: &String| l.split('/').next().unwrap_or_default().to_string();
    let mut objects: Vec<(String, Vec<String>)> = Vec::new();
    for l in labels {
        let o = object_of(l);
        match objects.last_mut() {
            Some((last, grasps)) if *last == o => grasps.push(l.clone()),
            _ => objects.push((o, vec![l.clone()])),
        }
    }
    objects
        .iter()
        .enumerate()
        .filter_map(|(j, (_, grasps))| grasps.get(j % grasps.len().max(1)).cloned())
        .collect()
}
