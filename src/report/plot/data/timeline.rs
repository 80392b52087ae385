//! Figure 1, the recognised target over time: each recogniser's answers as runs of one
//! target, per trial, and the trials drawn by default.

use std::collections::BTreeSet;

use crate::report::{Results, TickRecord, TrialRecord};

use super::{mode_order, subject_order, unknown_trial};
use crate::intent::RecognizerKind;
use crate::report::plot::PlotError;
use crate::study::Mode;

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
}
