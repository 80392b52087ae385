//! The Baum-Welch refinement of a label-based shape model, how a model is fitted, and the checks
//! that its states stay the grasps.

use super::{is_own_grasp_approach, own_grasp_approach, Demonstration, TrainError};
use crate::intent::{baum_welch, BandedObservation, BaumWelchConfig, IntentError, ShapeModel};
use crate::scene::ShapeClass;

/// How a shape model is fitted to the demonstrations.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ShapeFit {
    /// From the labels alone ([`train_shape_model`]).
    ///
    /// [`train_shape_model`]: super::train_shape_model
    #[default]
    Labels,
    /// The label-based model refined by Baum-Welch on the demonstrations without their labels
    /// ([`refine_shape_model`]).
    BaumWelch {
        /// The largest number of EM iterations (at least 1).
        max_iter: usize,
        /// Stop after an iteration whose total log-likelihood gained less than this (0 or more).
        tol: f64,
    },
}

impl ShapeFit {
    /// Baum-Welch with its default settings **(assumed)**: at most 100 iterations, stopping
    /// when an iteration gains less than 0.01 in total log-likelihood (hmmlearn's default
    /// `tol`).
    pub const BAUM_WELCH: ShapeFit = ShapeFit::BaumWelch {
        max_iter: 100,
        tol: 0.01,
    };

    /// Whether this is the label fit (the default).
    pub fn is_labels(&self) -> bool {
        matches!(self, ShapeFit::Labels)
    }

    /// Its name in model files and on the command line: `labels` or `baum-welch`.
    pub fn name(&self) -> &'static str {
        match self {
            ShapeFit::Labels => "labels",
            ShapeFit::BaumWelch { .. } => "baum-welch",
        }
    }
}

/// Why a Baum-Welch refinement stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RefineStop {
    /// An iteration gained less than `tol`.
    Tol,
    /// `max_iter` iterations were run.
    MaxIter,
    /// The next update would have left a state nearer another grasp's label-based rates than
    /// its own; that update was not kept.
    Grasp,
}

/// What a Baum-Welch refinement did ([`refine_shape_model`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RefineReport {
    /// EM updates kept.
    pub iterations: usize,
    /// Why EM stopped.
    pub stopped_by: RefineStop,
    /// The total log-likelihood of the demonstrations before each iteration's update (the
    /// first is the label-based model's); with [`RefineStop::Grasp`] the last is the kept
    /// model's.
    pub log_likelihoods: Vec<f64>,
}

/// For each state of `model`, the state of `reference` whose rates are nearest its own
/// (Euclidean distance over the `2 K` rates; the lower index on a tie).
pub fn nearest_states(model: &ShapeModel, reference: &ShapeModel) -> Vec<usize> {
    let reference = reference.hmm().emission().rates();
    model
        .hmm()
        .emission()
        .rates()
        .iter()
        .map(|row| {
            let mut best = (0, f64::INFINITY);
            for (j, other) in reference.iter().enumerate() {
                let d: f64 = row.iter().zip(other).map(|(a, b)| (a - b) * (a - b)).sum();
                if d < best.1 {
                    best = (j, d);
                }
            }
            best.0
        })
        .collect()
}

/// Whether every state `i` of `model` is nearest state `i` of `reference` ([`nearest_states`]).
pub fn keeps_grasps(model: &ShapeModel, reference: &ShapeModel) -> bool {
    nearest_states(model, reference)
        .iter()
        .enumerate()
        .all(|(i, &j)| i == j)
}

/// How many demonstrations `model`'s Viterbi path labels mostly (its most frequent state, the
/// lower index on a tie) with their own grasp. A demonstration the model cannot decode counts
/// as not.
pub fn decoded_as_own(model: &ShapeModel, demonstrations: &[Demonstration]) -> usize {
    let mut count = vec![0usize; model.n_grasps()];
    demonstrations
        .iter()
        .filter(|d| {
            let Ok(path) = model.hmm().viterbi(&d.banded_sequence(model.n_grasps())) else {
                return false;
            };
            count.iter_mut().for_each(|c| *c = 0);
            for s in path.states {
                if let Some(c) = count.get_mut(s) {
                    *c += 1;
                }
            }
            let best = (0..count.len()).max_by_key(|&s| (count[s], usize::MAX - s));
            best == Some(d.grasp)
        })
        .count()
}

/// Refines a label-based shape model ([`train_shape_model`]) by Baum-Welch on the
/// demonstrations' observations, their labels unused: each iteration re-estimates the initial
/// distribution, the transition matrix and every state's truncated-exponential rates by plain
/// maximum likelihood ([`baum_welch`]; a missing value adds nothing to the likelihood nor to its
/// dimension's rate), except that a model whose approach states emit only their own grasp's
/// features ([`is_own_grasp_approach`]) keeps the other grasps' approach rates at 0 (the
/// constrained M-step: the likelihood factorises over rows and dimensions). EM stops after an iteration that gains less than `tol`, after `max_iter`,
/// or, without keeping it, before an update after which some state would no longer be nearest
/// its own grasp's label-based rates ([`keeps_grasps`]) or fewer demonstrations would decode as
/// their own grasp than under the label-based model ([`decoded_as_own`]; the labels check the
/// fit, they do not enter it). The states are the grasps, and unlabelled EM is free to turn
/// them into something else: on the default scene's demonstrations it turns two cylinder states
/// into "fast approach" states within a few iterations.
///
/// [`train_shape_model`]: super::train_shape_model
pub fn refine_shape_model(
    class: ShapeClass,
    labelled: &ShapeModel,
    demonstrations: &[Demonstration],
    max_iter: usize,
    tol: f64,
) -> Result<(ShapeModel, RefineReport), IntentError> {
    let param = |field, value, expected| IntentError::TrainParameter {
        class: class.name(),
        error: TrainError::InvalidParameter {
            field,
            value,
            expected,
        },
    };
    if max_iter == 0 {
        return Err(param("max_iter", 0.0, "at least 1 iteration"));
    }
    if tol.is_nan() || tol < 0.0 {
        return Err(param("tol", tol, "a number, 0 or more"));
    }
    let banded: Vec<Vec<BandedObservation>> = demonstrations
        .iter()
        .map(|d| d.banded_sequence(labelled.n_grasps()))
        .collect();
    let sequences: Vec<&[BandedObservation]> = banded.iter().map(Vec::as_slice).collect();
    // One iteration at a time, so that an update that loses a grasp can be refused; the
    // history is the same as one run's.
    let one = BaumWelchConfig {
        max_iter: 1,
        tol,
        ..BaumWelchConfig::default()
    };
    let refine = |error| IntentError::Refine {
        class: class.name(),
        error,
    };
    let decoded = decoded_as_own(labelled, demonstrations);
    let own_approach = is_own_grasp_approach(labelled);
    let mut model = labelled.clone();
    let mut history = Vec::new();
    let mut stopped_by = RefineStop::MaxIter;
    let mut kept = 0;
    while kept < max_iter {
        let fit = baum_welch(model.hmm(), &sequences, &one).map_err(refine)?;
        history.extend(fit.history);
        let next = ShapeModel::from_hmm(
            class,
            labelled.grasps().to_vec(),
            labelled.fine_radius_mm(),
            fit.model,
        )?;
        // The approach rates a model holds at 0 outside each state's own grasp stay there.
        let next = if own_approach {
            own_grasp_approach(class, &next)?
        } else {
            next
        };
        if !keeps_grasps(&next, labelled) || decoded_as_own(&next, demonstrations) < decoded {
            stopped_by = RefineStop::Grasp;
            break;
        }
        model = next;
        kept += 1;
        if let [.., previous, last] = history[..] {
            if last - previous < tol {
                stopped_by = RefineStop::Tol;
                break;
            }
        }
    }
    Ok((
        model,
        RefineReport {
            iterations: kept,
            stopped_by,
            log_likelihoods: history,
        },
    ))
}
