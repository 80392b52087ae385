//! The numbers each figure draws, computed apart from the drawing so that tests can check them.
//!
//! Figures that need ticks (the recognition timeline, the accuracy curve, the tool paths) are
//! fed by accumulators that each see one trial's ticks at a time, so `plot_all` reads
//! `ticks.csv` once for all of them; the public functions here run a pass of their own.

use std::collections::{BTreeSet, HashMap, HashSet};

use crate::report::stats::MeanInterval;
use crate::report::{Results, TickRecord, TrialRecord};

use super::PlotError;
use crate::intent::RecognizerKind;
use crate::operator::subject::Skill;
use crate::study::{Mode, SceneLayout};

/// The object part of a target label (`C2` of `C2/top`).
pub fn object_of(label: &str) -> &str {
    label.split('/').next().unwrap_or(label)
}

/// The subjects in the manifest's order, then any others in `trials.csv` order.
pub fn subject_order(results: &Results) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = results
        .manifest
        .subjects
        .iter()
        .filter(|s| results.trials.iter().any(|t| t.subject == s.id))
        .map(|s| (s.id.clone(), s.skill.name().to_string()))
        .collect();
    for t in &results.trials {
        if !out.iter().any(|(id, _)| *id == t.subject) {
            out.push((t.subject.clone(), t.skill.name().to_string()));
        }
    }
    out
}

/// The skill levels present: `skilled`, then `unskilled`, then `recorded`.
pub fn skill_order(results: &Results) -> Vec<String> {
    Skill::LABELS
        .into_iter()
        .filter(|s| results.trials.iter().any(|t| t.skill == *s))
        .map(|s| s.name().to_string())
        .collect()
}

/// The modes present, in `Mode::ALL` order.
pub fn mode_order(results: &Results) -> Vec<Mode> {
    Mode::ALL
        .into_iter()
        .filter(|m| results.trials.iter().any(|t| t.mode == *m))
        .collect()
}

/// The recognisers whose answers the results hold, in [`RecognizerKind::ALL`] order: goal
/// inference only when every trial has its columns (results written before it ran have not).
pub fn recognizer_order(results: &Results) -> Vec<RecognizerKind> {
    RecognizerKind::ALL
        .into_iter()
        .filter(|k| results.trials.iter().all(|t| t.recognizer(*k).is_some()))
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Figure 1: recognised target over time.

/// A stretch of ticks over which a recogniser gave one answer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnswerRun {
    /// Time of the run's first tick, s.
    pub start_s: f64,
    /// Time of the tick after its last (or of its last tick, at the end of the trial), s.
    pub end_s: f64,
    /// The answer: an index into [`Timeline::targets`].
    pub target: usize,
}

/// One trial's recognised targets over time, every recogniser (the excerpt's Figure 44).
#[derive(Debug, Clone, PartialEq)]
pub struct Timeline {
    /// The trial.
    pub trial: TrialRecord,
    /// Its scene's targets in the manifest's order (the y axis).
    pub targets: Vec<String>,
    /// The true target's index in `targets`.
    pub true_target: usize,
    /// Each recogniser's answers, run by run (ticks without an answer leave gaps), in
    /// [`RecognizerKind::ALL`] order; goal inference only where the trial has its columns.
    pub answers: Vec<(RecognizerKind, Vec<AnswerRun>)>,
    /// Time of the last tick, s.
    pub end_s: f64,
}

impl Timeline {
    /// One recogniser's runs, if the timeline has them.
    pub fn runs(&self, kind: RecognizerKind) -> Option<&[AnswerRun]> {
        self.answers
            .iter()
            .find(|(k, _)| *k == kind)
            .map(|(_, r)| r.as_slice())
    }
}

fn target_index(targets: &[String], label: &str, trial: &TrialRecord) -> Result<usize, PlotError> {
    targets
        .iter()
        .position(|t| t == label)
        .ok_or_else(|| PlotError::UnknownTarget {
            trial: trial.trial_id,
            scene: trial.scene.clone(),
            label: label.to_string(),
        })
}

/// The runs of equal answers in `answers` (time, answer) in order.
fn runs(answers: impl Iterator<Item = (f64, Option<usize>)>) -> Vec<AnswerRun> {
    let mut out: Vec<AnswerRun> = Vec::new();
    let mut open = false;
    for (t, a) in answers {
        if open {
            if let Some(last) = out.last_mut() {
                last.end_s = t;
            }
        }
        match a {
            Some(x) if open && out.last().is_some_and(|r| r.target == x) => {}
            Some(x) => {
                out.push(AnswerRun {
                    start_s: t,
                    end_s: t,
                    target: x,
                });
                open = true;
            }
            None => open = false,
        }
    }
    out
}

/// The timeline of `trial` from its ticks.
pub fn timeline_of(
    results: &Results,
    trial: &TrialRecord,
    ticks: &[TickRecord],
) -> Result<Timeline, PlotError> {
    let targets = results.scene_targets(&trial.scene)?.to_vec();
    let true_target = target_index(&targets, &trial.target, trial)?;
    let answers = |kind: RecognizerKind| -> Result<Vec<AnswerRun>, PlotError> {
        let mut list = Vec::with_capacity(ticks.len());
        for tick in ticks {
            let label = tick.answer(kind).target.as_str();
            let a = if label.is_empty() {
                None
            } else {
                Some(target_index(&targets, label, trial)?)
            };
            list.push((tick.t_s, a));
        }
        Ok(runs(list.into_iter()))
    };
    let mut runs_of = Vec::new();
    for kind in RecognizerKind::ALL {
        if trial.recognizer(kind).is_some() {
            runs_of.push((kind, answers(kind)?));
        }
    }
    Ok(Timeline {
        trial: trial.clone(),
        targets,
        true_target,
        answers: runs_of,
        end_s: ticks.last().map_or(0.0, |t| t.t_s),
    })
}

/// The trials the timeline figure shows by default: from the first skilled subject (the first
/// subject if none is skilled), in `hmm` mode (the first mode present if there is none), the
/// first repetition of each true target, in `trials.csv` order.
pub fn default_timeline_trials(results: &Results) -> Vec<u64> {
    let subjects = subject_order(results);
    let Some((subject, _)) = subjects
        .iter()
        .find(|(_, skill)| skill == "skilled")
        .or(subjects.first())
    else {
        return Vec::new();
    };
    let modes = mode_order(results);
    let mode = if modes.contains(&Mode::Hmm) {
        Mode::Hmm
    } else {
        match modes.first() {
            Some(m) => *m,
            None => return Vec::new(),
        }
    };
    let mut seen = BTreeSet::new();
    let mut out = Vec::new();
    for t in &results.trials {
        if t.subject == *subject && t.mode == mode && seen.insert((t.scene.clone(), &t.target)) {
            out.push(t.trial_id);
        }
    }
    out
}

/// The timelines of the trials `ids` (one pass over `ticks.csv`), in the order of `ids`.
pub fn timelines(results: &Results, ids: &[u64]) -> Result<Vec<Timeline>, PlotError> {
    let mut acc = TimelineAccumulator::new(results, ids)?;
    results.for_each_trial_ticks(
        |t| ids.contains(&t.trial_id),
        |t, ticks| acc.visit(results, t, ticks),
    )?;
    acc.finish(results)
}

/// Collects timelines during a pass over the ticks.
#[derive(Debug)]
pub(crate) struct TimelineAccumulator {
    ids: Vec<u64>,
    found: Vec<Option<Timeline>>,
}

impl TimelineAccumulator {
    pub(crate) fn new(results: &Results, ids: &[u64]) -> Result<Self, PlotError> {
        for id in ids {
            if results.trial(*id).is_none() {
                return Err(unknown_trial(results, *id));
            }
        }
        Ok(Self {
            ids: ids.to_vec(),
            found: vec![None; ids.len()],
        })
    }
    pub(crate) fn visit(
        &mut self,
        results: &Results,
        t: &TrialRecord,
        ticks: &[TickRecord],
    ) -> Result<(), PlotError> {
        if let Some(i) = self.ids.iter().position(|id| *id == t.trial_id) {
            self.found[i] = Some(timeline_of(results, t, ticks)?);
        }
        Ok(())
    }
    pub(crate) fn finish(self, results: &Results) -> Result<Vec<Timeline>, PlotError> {
        self.found
            .into_iter()
            .zip(&self.ids)
            .map(|(f, id)| {
                f.ok_or_else(|| PlotError::NoTicks {
                    ticks: results.ticks_path(),
                    trial: *id,
                })
            })
            .collect()
    }
}

/// The error for a `--trial` id that `trials.csv` lacks.
pub fn unknown_trial(results: &Results, id: u64) -> PlotError {
    PlotError::UnknownTrial {
        id,
        trials: results.dir.join("trials.csv"),
        first: results.trials.first().map_or(0, |t| t.trial_id),
        last: results.trials.last().map_or(0, |t| t.trial_id),
    }
}

// ---------------------------------------------------------------------------------------------
// Figure 2: completion time.

/// One trial's completion time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompletionPoint {
    /// The trial.
    pub trial_id: u64,
    /// Time to success, or the timeout, s.
    pub time_s: f64,
    /// Whether the task criterion was met.
    pub success: bool,
}

/// Completion times of one subject in one mode.
#[derive(Debug, Clone, PartialEq)]
pub struct CompletionGroup {
    /// Subject id.
    pub subject: String,
    /// Subject's skill.
    pub skill: String,
    /// The mode.
    pub mode: Mode,
    /// Mean and 95% interval over every trial, a timed-out trial counting at the timeout (so
    /// the mean is a lower bound when any timed out). This is what the figure draws.
    pub all: MeanInterval,
    /// Mean and 95% interval over the successful trials alone.
    pub successful: MeanInterval,
    /// Every trial, in `trials.csv` order.
    pub trials: Vec<CompletionPoint>,
}

/// Completion time per subject (manifest order) and mode (`Mode::ALL` order); groups without
/// trials are left out.
pub fn completion_summary(results: &Results) -> Vec<CompletionGroup> {
    let mut out = Vec::new();
    for (subject, skill) in subject_order(results) {
        for mode in Mode::ALL {
            let trials: Vec<CompletionPoint> = results
                .trials
                .iter()
                .filter(|t| t.subject == subject && t.mode == mode)
                .map(|t| CompletionPoint {
                    trial_id: t.trial_id,
                    time_s: t.completion_time_s,
                    success: t.success,
                })
                .collect();
            if trials.is_empty() {
                continue;
            }
            let all: Vec<f64> = trials.iter().map(|p| p.time_s).collect();
            let ok: Vec<f64> = trials
                .iter()
                .filter(|p| p.success)
                .map(|p| p.time_s)
                .collect();
            out.push(CompletionGroup {
                subject: subject.clone(),
                skill: skill.clone(),
                mode,
                all: MeanInterval::of(&all),
                successful: MeanInterval::of(&ok),
                trials,
            });
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Figure 3: recognition fluctuations.

/// One recogniser's changes of answer over a group of trials.
#[derive(Debug, Clone, PartialEq)]
pub struct RecognizerFluctuations {
    /// The recogniser.
    pub kind: RecognizerKind,
    /// Changes of answer per trial: mean and 95% interval.
    pub mean: MeanInterval,
    /// Changes of answer of each trial, in `trials.csv` order.
    pub values: Vec<f64>,
}

/// Recognition fluctuations of every recogniser in one mode at one skill level.
#[derive(Debug, Clone, PartialEq)]
pub struct FluctuationGroup {
    /// Skill level.
    pub skill: String,
    /// The mode.
    pub mode: Mode,
    /// Each recogniser's, in [`recognizer_order`].
    pub recognizers: Vec<RecognizerFluctuations>,
}

impl FluctuationGroup {
    /// One recogniser's, if the group has it.
    pub fn of(&self, kind: RecognizerKind) -> Option<&RecognizerFluctuations> {
        self.recognizers.iter().find(|r| r.kind == kind)
    }

    /// The number of trials in the group.
    pub fn trials(&self) -> usize {
        self.recognizers.first().map_or(0, |r| r.values.len())
    }
}

/// Fluctuations (changes of the recognised target per trial) per skill level and mode.
pub fn fluctuation_summary(results: &Results) -> Vec<FluctuationGroup> {
    let kinds = recognizer_order(results);
    let mut out = Vec::new();
    for skill in skill_order(results) {
        for mode in Mode::ALL {
            let rows: Vec<&TrialRecord> = results
                .trials
                .iter()
                .filter(|t| t.skill.name() == skill && t.mode == mode)
                .collect();
            if rows.is_empty() {
                continue;
            }
            let recognizers = kinds
                .iter()
                .map(|&kind| {
                    let values: Vec<f64> = rows
                        .iter()
                        .filter_map(|t| t.recognizer(kind))
                        .map(|s| s.fluctuations as f64)
                        .collect();
                    RecognizerFluctuations {
                        kind,
                        mean: MeanInterval::of(&values),
                        values,
                    }
                })
                .collect();
            out.push(FluctuationGroup {
                skill: skill.clone(),
                mode,
                recognizers,
            });
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Figure 4: accuracy against normalised time.

/// One trial's accuracy per normalised-time bin: the fraction of the bin's answered ticks whose
/// answer is the true target or on the true object, as in `trials.csv`; `None` for a bin in
/// which the recogniser never answered.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialAccuracyBins {
    /// Per recogniser (in the order asked for): the true target's bins, then the true object's.
    pub recognizers: Vec<(RecognizerKind, Bins, Bins)>,
}

/// One value per bin of normalised time; `None` where the bin has none.
pub type Bins = Vec<Option<f64>>;

/// The bin of a tick at `t_s` in a trial lasting `duration_s`: `floor(bins t / duration)`,
/// the end of the trial falling in the last bin.
pub fn time_bin(t_s: f64, duration_s: f64, bins: usize) -> usize {
    if duration_s.is_nan() || duration_s <= 0.0 || !t_s.is_finite() || bins == 0 {
        return 0;
    }
    let b = (t_s / duration_s * bins as f64).floor();
    if b < 0.0 {
        0
    } else {
        (b as usize).min(bins - 1)
    }
}

/// `trial`'s accuracy in `bins` bins of normalised time `t / completion_time_s`, for each of
/// `kinds`.
pub fn trial_accuracy_bins(
    trial: &TrialRecord,
    ticks: &[TickRecord],
    bins: usize,
    kinds: &[RecognizerKind],
) -> TrialAccuracyBins {
    let duration = if trial.completion_time_s > 0.0 {
        trial.completion_time_s
    } else {
        ticks.last().map_or(0.0, |t| t.t_s)
    };
    let truth_object = object_of(&trial.target);
    let recognizers = kinds
        .iter()
        .map(|&kind| {
            // Per bin: answered ticks, right on the target, right on the object (a tick
            // without an answer is left out).
            let mut n = vec![[0u64; 3]; bins];
            for tick in ticks {
                let answer = tick.answer(kind).target.as_str();
                if answer.is_empty() {
                    continue;
                }
                let b = &mut n[time_bin(tick.t_s, duration, bins)];
                b[0] += 1;
                b[1] += u64::from(answer == trial.target);
                b[2] += u64::from(object_of(answer) == truth_object);
            }
            let column = |k: usize| -> Vec<Option<f64>> {
                n.iter()
                    .map(|c| (c[0] > 0).then(|| c[k] as f64 / c[0] as f64))
                    .collect()
            };
            (kind, column(1), column(2))
        })
        .collect();
    TrialAccuracyBins { recognizers }
}

/// Accuracy against normalised trial time: per bin, the mean over trials of each trial's
/// accuracy in that bin, with its 95% interval (trials without ticks in a bin leave it out).
#[derive(Debug, Clone, PartialEq)]
pub struct AccuracyCurve {
    /// Number of bins of `t / trial duration` over [0, 1].
    pub bins: usize,
    /// Trials averaged.
    pub trials: usize,
    /// Each recogniser's curves, in [`recognizer_order`].
    pub recognizers: Vec<RecognizerAccuracy>,
}

/// One recogniser's accuracy per bin.
#[derive(Debug, Clone, PartialEq)]
pub struct RecognizerAccuracy {
    /// The recogniser.
    pub kind: RecognizerKind,
    /// True target, per bin.
    pub target: Vec<MeanInterval>,
    /// True object, per bin.
    pub object: Vec<MeanInterval>,
}

impl AccuracyCurve {
    /// One recogniser's curves, if the curve has them.
    pub fn of(&self, kind: RecognizerKind) -> Option<&RecognizerAccuracy> {
        self.recognizers.iter().find(|r| r.kind == kind)
    }

    /// The centre of bin `b` in normalised time.
    pub fn bin_centre(&self, b: usize) -> f64 {
        (b as f64 + 0.5) / self.bins as f64
    }
}

/// The accuracy curve of every trial (one pass over `ticks.csv`).
pub fn accuracy_curve(results: &Results, bins: usize) -> Result<AccuracyCurve, PlotError> {
    let mut acc = AccuracyAccumulator::new(bins, recognizer_order(results))?;
    results.for_each_trial_ticks(|_| true, |t, ticks| acc.visit(results, t, ticks))?;
    acc.finish()
}

/// Collects per-trial bins during a pass over the ticks, checking that every answer is one
/// of the manifest's targets.
#[derive(Debug)]
pub(crate) struct AccuracyAccumulator {
    bins: usize,
    kinds: Vec<RecognizerKind>,
    trials: Vec<TrialAccuracyBins>,
    known: HashMap<String, HashSet<String>>,
}

impl AccuracyAccumulator {
    pub(crate) fn new(bins: usize, kinds: Vec<RecognizerKind>) -> Result<Self, PlotError> {
        if bins == 0 {
            return Err(PlotError::NoTimeBins);
        }
        Ok(Self {
            bins,
            kinds,
            trials: Vec::new(),
            known: HashMap::new(),
        })
    }
    pub(crate) fn visit(
        &mut self,
        results: &Results,
        t: &TrialRecord,
        ticks: &[TickRecord],
    ) -> Result<(), PlotError> {
        if !self.known.contains_key(&t.scene) {
            let labels = results.scene_targets(&t.scene)?.iter().cloned().collect();
            self.known.insert(t.scene.clone(), labels);
        }
        if let Some(known) = self.known.get(&t.scene) {
            for tick in ticks {
                for label in self.kinds.iter().map(|k| tick.answer(*k).target.as_str()) {
                    if !label.is_empty() && !known.contains(label) {
                        return Err(PlotError::UnknownAnswer {
                            ticks: results.ticks_path(),
                            trial: t.trial_id,
                            tick: tick.tick,
                            scene: t.scene.clone(),
                            label: label.to_string(),
                        });
                    }
                }
            }
        }
        if !ticks.is_empty() {
            self.trials
                .push(trial_accuracy_bins(t, ticks, self.bins, &self.kinds));
        }
        Ok(())
    }
    pub(crate) fn finish(self) -> Result<AccuracyCurve, PlotError> {
        if self.trials.is_empty() {
            return Err(PlotError::NoAccuracyData);
        }
        let per_bin = |pick: &dyn Fn(&TrialAccuracyBins) -> Option<&Vec<Option<f64>>>| {
            (0..self.bins)
                .map(|b| {
                    let v: Vec<f64> = self
                        .trials
                        .iter()
                        .filter_map(|t| pick(t).and_then(|c| c.get(b).copied().flatten()))
                        .collect();
                    MeanInterval::of(&v)
                })
                .collect::<Vec<MeanInterval>>()
        };
        let recognizers = self
            .kinds
            .iter()
            .enumerate()
            .map(|(i, &kind)| RecognizerAccuracy {
                kind,
                target: per_bin(&|t| t.recognizers.get(i).map(|r| &r.1)),
                object: per_bin(&|t| t.recognizers.get(i).map(|r| &r.2)),
            })
            .collect();
        Ok(AccuracyCurve {
            bins: self.bins,
            trials: self.trials.len(),
            recognizers,
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Figure 5: tool paths.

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_break_at_changes_and_gaps() {
        let r = runs(
            [
                (0.1, Some(1)),
                (0.2, Some(1)),
                (0.3, Some(2)),
                (0.4, None),
                (0.5, Some(2)),
                (0.6, Some(2)),
            ]
            .into_iter(),
        );
        assert_eq!(
            r,
            vec![
                AnswerRun {
                    start_s: 0.1,
                    end_s: 0.3,
                    target: 1
                },
                AnswerRun {
                    start_s: 0.3,
                    end_s: 0.4,
                    target: 2
                },
                AnswerRun {
                    start_s: 0.5,
                    end_s: 0.6,
                    target: 2
                },
            ]
        );
    }

    #[test]
    fn time_bins_put_the_end_in_the_last_bin() {
        assert_eq!(time_bin(0.01, 1.0, 20), 0);
        assert_eq!(time_bin(0.05, 1.0, 20), 1);
        assert_eq!(time_bin(0.5, 1.0, 20), 10);
        assert_eq!(time_bin(1.0, 1.0, 20), 19);
        assert_eq!(time_bin(1.2, 1.0, 20), 19);
        assert_eq!(time_bin(0.3, 0.0, 20), 0);
    }
}
