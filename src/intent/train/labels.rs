//! Training a shape class's HMM from labelled demonstrations, and where its self-transition
//! probability comes from.

use super::own_grasp::is_own_feature;
use super::{
    self_transition_mle, sticky_transmat, truncated_exponential_rate_mle, Demonstration, TrainError,
};
use crate::intent::{FeatureMap, IntentError, ShapeModel};
use crate::scene::ShapeClass;

/// Where a shape model's self-transition probability comes from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum SelfTransition {
    /// A given probability of staying with the same grasp for one more tick.
    Fixed {
        /// The probability, in `[0, 1]`.
        p_stay: f64,
    },
    /// The maximum-likelihood estimate from the per-tick labels ([`self_transition_mle`]).
    /// Each demonstration heads for one grasp throughout, so this is 1 (a model that never
    /// changes grasp) unless the demonstrations are split where the operator changed their mind.
    FromLabels,
}

impl Default for SelfTransition {
    /// `Fixed { p_stay: 0.999 }` **(assumed)**: a mean dwell of 1000 ticks (10 s at 100 Hz,
    /// about a trial) before the decoder moves to another grasp of the same object without
    /// evidence. A person rarely changes the grasp they are heading for within a reach; at
    /// 0.95 (0.2 s) the grasp followed every few ticks of noisy fine-positioning motion. On the
    /// quality study's successful skilled unassisted trials, with the reference floor and the
    /// evidence weights of SPEC section 7, the HMM's final answer was right in 66% of them at
    /// 0.995 and 71% at 0.999.
    fn default() -> Self {
        SelfTransition::Fixed { p_stay: 0.999 }
    }
}

/// Fits one shape class's HMM from demonstrations labelled by their true grasp and, with a
/// fine radius, the phase the tool was in for each grasp on each tick
/// ([`crate::intent::FeatureExtractor::object_phases`] with the same radius). Per grasp, phase and dimension, the truncated-exponential rate on
/// `[0, map.upper()]` by maximum likelihood ([`truncated_exponential_rate_mle`]) over the ticks
/// of that grasp's demonstrations in that phase (missing values skipped); a dimension that no
/// tick observed gets rate 0, the uniform density, if it is of a later phase or of another
/// grasp (an approach state's own features must be observed; the fine phase's own
/// rotation feature: on the demonstrations the tool is within `min_reference_deg` of the
/// target's orientation by the time it is within the fine radius). The transition matrix
/// from `self_transition` ([`sticky_transmat`]); a uniform initial distribution.
pub fn train_shape_model(
    class: ShapeClass,
    grasps: Vec<String>,
    fine_radius_mm: Option<f64>,
    demonstrations: &[Demonstration],
    map: FeatureMap,
    self_transition: SelfTransition,
) -> Result<ShapeModel, IntentError> {
    let k = grasps.len();
    let param = |error| IntentError::TrainParameter {
        class: class.name(),
        error,
    };
    if k == 0 {
        return Err(param(TrainError::InvalidParameter {
            field: "grasps",
            value: 0.0,
            expected: "at least one grasp",
        }));
    }
    let n_phases = 1 + usize::from(fine_radius_mm.is_some());
    let rows = k * n_phases;
    let dims = 2 * k;
    // samples[row][dim]: every value of that dimension on the ticks of that grasp and phase.
    let mut samples = vec![vec![Vec::new(); dims]; rows];
    for (sequence, demo) in demonstrations.iter().enumerate() {
        if demo.grasp >= k {
            return Err(IntentError::GraspOutOfRange {
                sequence,
                grasp: demo.grasp,
                n_grasps: k,
            });
        }
        if !demo.phases.is_empty() && demo.phases.len() != demo.observations.len() {
            return Err(IntentError::PhaseLabels {
                sequence,
                what: format!(
                    "{} ticks of phase labels for {} ticks",
                    demo.phases.len(),
                    demo.observations.len()
                ),
            });
        }
        for (tick, labels) in demo.phases.iter().enumerate() {
            if labels.len() != k || labels.iter().any(|&p| p >= n_phases) {
                return Err(IntentError::PhaseLabels {
                    sequence,
                    what: format!(
                        "tick {tick}: phases {labels:?}, expected one per grasp ({k}), each below {n_phases}"
                    ),
                });
            }
        }
        for (tick, obs) in demo.observations.iter().enumerate() {
            if obs.len() != dims {
                return Err(IntentError::ObservationLength {
                    sequence,
                    tick,
                    expected: dims,
                    got: obs.len(),
                });
            }
            let per_dim = &mut samples[demo.phase(tick, demo.grasp) * k + demo.grasp];
            for (d, &x) in obs.iter().enumerate() {
                per_dim[d].push(x);
            }
        }
    }
    let mut rates = Vec::with_capacity(rows);
    for (row, per_dim) in samples.iter().enumerate() {
        let mut out = Vec::with_capacity(dims);
        for (dim, xs) in per_dim.iter().enumerate() {
            let rate = match truncated_exponential_rate_mle(xs, map.upper()) {
                Ok(rate) => rate,
                // Never observed: in a later phase, or another grasp's feature (which an
                // approach state then holds at the uniform density anyway).
                Err(TrainError::NoSamples { .. })
                    if row >= k || !is_own_feature(k, row % k, dim) =>
                {
                    0.0
                }
                Err(error) => {
                    return Err(IntentError::Train {
                        class: class.name(),
                        state: row % k,
                        grasp: grasps[row % k].clone(),
                        dim,
                        error,
                    })
                }
            };
            out.push(rate);
        }
        rates.push(out);
    }
    let p_stay = match self_transition {
        SelfTransition::Fixed { p_stay } => p_stay,
        SelfTransition::FromLabels => {
            let labels: Vec<Vec<usize>> = demonstrations
                .iter()
                .map(|d| vec![d.grasp; d.observations.len()])
                .collect();
            self_transition_mle(&labels).map_err(param)?.p_stay
        }
    };
    let transmat = sticky_transmat(k, p_stay).map_err(param)?;
    let startprob = vec![1.0 / k as f64; k];
    ShapeModel::with_phases(
        class,
        grasps,
        fine_radius_mm,
        &startprob,
        &transmat,
        &rates,
        map,
    )
}
