//! Figure 5, the tool paths: which trials are shown, and each one's path thinned to a step.

use crate::report::{Results, TickRecord, TrialRecord};

use super::{subject_order, unknown_trial};
use crate::report::plot::PlotError;
use crate::study::SceneLayout;

/// Which trials the tool-path figure shows: every trial (every mode and repetition) of one
/// subject towards one target in one scene.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PathSelection {
    /// Scene name.
    pub scene: String,
    /// Subject id.
    pub subject: String,
    /// True target label.
    pub target: String,
}

impl PathSelection {
    /// The trials of the same scene, subject and target as trial `id`.
    pub fn like_trial(results: &Results, id: u64) -> Result<Self, PlotError> {
        let t = results
            .trial(id)
            .ok_or_else(|| unknown_trial(results, id))?;
        Ok(Self {
            scene: t.scene.clone(),
            subject: t.subject.clone(),
            target: t.target.clone(),
        })
    }

    /// The default: the first skilled subject (the first subject if none is skilled) and the
    /// first target that subject has in `trials.csv`.
    pub fn default_for(results: &Results) -> Result<Self, PlotError> {
        let subjects = subject_order(results);
        let (subject, _) = subjects
            .iter()
            .find(|(_, s)| s == "skilled")
            .or(subjects.first())
            .ok_or(PlotError::NoTrials)?;
        let t = results
            .trials
            .iter()
            .find(|t| t.subject == *subject)
            .ok_or(PlotError::NoTrials)?;
        Ok(Self {
            scene: t.scene.clone(),
            subject: subject.clone(),
            target: t.target.clone(),
        })
    }

    /// Whether `t` is one of the selected trials.
    pub fn matches(&self, t: &TrialRecord) -> bool {
        t.scene == self.scene && t.subject == self.subject && t.target == self.target
    }
}

/// One trial's tool path.
#[derive(Debug, Clone, PartialEq)]
pub struct ToolPath {
    /// The trial.
    pub trial: TrialRecord,
    /// Tool positions in the arm's base frame, m, thinned to points at least
    /// [`PATH_STEP_M`] apart (the first and last tick always kept).
    pub points: Vec<[f64; 3]>,
}

/// The spacing the tool paths are thinned to, m.
pub const PATH_STEP_M: f64 = 0.001;

/// The tool paths of the selected trials, with their scene's layout.
#[derive(Debug, Clone, PartialEq)]
pub struct PathSet {
    /// What was selected.
    pub selection: PathSelection,
    /// The scene's table, objects and targets (None: the manifest has no layout).
    pub layout: Option<SceneLayout>,
    /// One path per trial, in `trials.csv` order.
    pub paths: Vec<ToolPath>,
}

/// `ticks`' tool positions thinned to points at least `step_m` apart.
pub fn thin_path(ticks: &[TickRecord], step_m: f64) -> Vec<[f64; 3]> {
    let mut out: Vec<[f64; 3]> = Vec::new();
    for (i, tick) in ticks.iter().enumerate() {
        let p = tick.tool_xyz_m;
        if !p.iter().all(|v| v.is_finite()) {
            continue;
        }
        let far = out.last().is_none_or(|q| {
            let d2: f64 = (0..3).map(|k| (p[k] - q[k]).powi(2)).sum();
            d2 >= step_m * step_m
        });
        if far || i + 1 == ticks.len() {
            out.push(p);
        }
    }
    out
}

/// The tool paths of `selection` (one pass over `ticks.csv`).
pub fn tool_paths(results: &Results, selection: &PathSelection) -> Result<PathSet, PlotError> {
    let mut acc = PathAccumulator::new(results, selection.clone())?;
    results.for_each_trial_ticks(
        |t| selection.matches(t),
        |t, ticks| {
            acc.visit(t, ticks);
            Ok::<(), PlotError>(())
        },
    )?;
    acc.finish()
}

/// Collects tool paths during a pass over the ticks.
#[derive(Debug)]
pub(crate) struct PathAccumulator {
    set: PathSet,
}

impl PathAccumulator {
    pub(crate) fn new(results: &Results, selection: PathSelection) -> Result<Self, PlotError> {
        if !results.trials.iter().any(|t| selection.matches(t)) {
            return Err(PlotError::NoPathTrials {
                subject: selection.subject,
                target: selection.target,
                scene: selection.scene,
            });
        }
        Ok(Self {
            set: PathSet {
                layout: results.layout(&selection.scene).cloned(),
                selection,
                paths: Vec::new(),
            },
        })
    }
    pub(crate) fn wants(&self, t: &TrialRecord) -> bool {
        self.set.selection.matches(t)
    }
    pub(crate) fn visit(&mut self, t: &TrialRecord, ticks: &[TickRecord]) {
        if self.wants(t) {
            self.set.paths.push(ToolPath {
                trial: t.clone(),
                points: thin_path(ticks, PATH_STEP_M),
            });
        }
    }
    pub(crate) fn finish(mut self) -> Result<PathSet, PlotError> {
        self.set.paths.retain(|p| !p.points.is_empty());
        if self.set.paths.is_empty() {
            return Err(PlotError::NoToolPositions {
                subject: self.set.selection.subject,
                target: self.set.selection.target,
            });
        }
        Ok(self.set)
    }
}
