//! The HMM bank (SPEC section 7) and the maximum-projection baseline (SPEC section 8), one tick
//! at a time, behind the one trait every recogniser implements (goal inference, SPEC section
//! 7b, is in `goal.rs`).
//!
//! Both report a [`Recognition`]: the recognised target (object, grasp) or none, a score for
//! every scene target in [`crate::scene::Scene::targets`] order, and whether the answer is
//! confident. Both take the slave increment and the tool pose in the arm's base frame.
//!
//! # The HMM recogniser
//! One HMM per shape class (states: that class's grasps); one online forward filter and one
//! online Viterbi decoder per scene object, fed that object's `2 K` features and, for a model
//! with phases, the phase the tool is in for each grasp. The object is the one with the best
//! score, the grasp that object's current Viterbi end state, and the posterior over all targets
//! is `P(object) P(grasp | object)` with `P(object)` the softmax of the objects' scores and
//! `P(grasp | object)` the object's filtered state distribution.
//!
//! **Memory (assumed).** The score forgets: [`super::Memory::Forgetting`] with factor 0.99 by default,
//! a memory of about 100 whole ticks (1 s of brisk motion at 100 Hz), so a change of mind shows
//! within about a second. A tick on which both channels are missing changes nothing: the
//! recogniser keeps its answer through a pause.
//!
//! **Near the goal (assumed).** Two things keep the answer the approach gave while the hand
//! settles, where the features are mostly the hand's noise:
//! - a target nearer than [`super::FeatureConfig::min_reference_mm`] (20 mm) has no translation
//!   feature for the HMM, and one within [`super::FeatureConfig::min_reference_deg`] (5 degrees)
//!   of its orientation no rotation feature (the direction to a point a few millimetres away is
//!   set by the error the operator cannot see); maximum projection keeps them;
//! - with a model that has a fine phase ([`super::ShapeModel::fine_radius_mm`], 40 mm), a
//!   grasp's state emits by its fine-phase rates while the tool is within that radius of the
//!   grasp's target: the corrections there point on at whatever lies beyond the target, which
//!   the approach rates would read as heading there;
//! - a tick counts as the fraction of a whole observation its motion is of
//!   [`HmmRecognizerConfig::full_evidence_mm`] (0.5 mm) or `full_evidence_deg` (0.3 degrees),
//!   whichever is larger: its log-emissions are scaled by that weight, the chain takes a lazy
//!   step and the forgetting is raised to the weight's power
//!   ([`super::OnlineForward::update_weighted_log_emissions`]). One weight per tick, the same
//!   for every object, so their scores stay comparable.
//!
//! With the self-transition of 0.999 of the trained models and the 0.99 forgetting, these took
//! the HMM's final answer from 21% to 75% right and its changes of answer from 34% to 11% of
//! maximum projection's (median per trial) on the quality study's successful skilled
//! unassisted and oracle trials.
//!
//! **Fairness between objects.** Log-likelihoods of objects with different numbers of grasps
//! are not comparable as they stand: a cylinder with four grasps scores eight feature
//! dimensions, a sphere with two only four. The default, [`Fairness::NullRatio`], scores each
//! object by the log-likelihood **ratio against a null model of undirected motion**: under
//! undirected motion the cosine between the increment and any fixed reference is uniform on
//! `[-1, 1]`, so every feature has the null density `1 / upper`
//! ([`super::FeatureMap::null_log_density`]: `-ln 2` per present `deviation` value). Each tick's
//! emission log-likelihoods are shifted by `-(present dims) * null_log_density`, which moves
//! no filtered probability and no Viterbi state, and makes the filter's score the log ratio.
//! An uninformative dimension (a model density near the null's, as every other grasp's
//! feature is in a trained approach state: rate 0, [`super::own_grasp_approach`]) then
//! contributes 0 instead of `ln(density)` per dimension, which is what penalises (or rewards)
//! long vectors in a raw comparison. Equivalently, hypothesis "object `o`" explains every
//! object's features, `o`'s by its model and the others' by the null, so all hypotheses
//! explain the same numbers.
//!
//! [`Fairness::PerGraspRatio`] divides the ratio by the object's number of grasps `K`. It is
//! for models whose approach states score every grasp's features (`train
//! --approach-all-grasps`): there an object's `K` translation cosines are nearly one
//! measurement (its grasps lie close together, seen from the tool) and the product over
//! dimensions counts it `K` times. With own-grasp approach states each state scores its own
//! grasp's two features, whatever `K`, and dividing by `K` would weigh a cylinder's evidence at
//! half a sphere's. [`Fairness::Raw`] keeps the uncorrected log-likelihood (for comparison;
//! `tests/recognizer_fairness.rs` shows it fail).
//!
//! `confident` holds once at least `min_informative_ticks` ticks carried a feature and the
//! recognised target's posterior is at least `confidence`.
//!
//! # The maximum-projection recogniser
//! Every tick, every target: score = translation cosine + rotation cosine, a missing channel
//! contributing 0 **(assumed)**; the recognised target is the argmax (the first on a tie). No
//! memory and no smoothing. On a tick where both channels are missing it reports **none**
//! (scores all 0, not confident): it keeps nothing from earlier ticks. Otherwise it is always
//! `confident`: it has no other notion of confidence.
//!
//! One file each: the HMM recogniser's settings (`config.rs`), the HMM recogniser (`hmm.rs`),
//! maximum projection (`max_projection.rs`).

mod config;
mod hmm;
mod max_projection;

use serde::{Deserialize, Serialize};

use super::{IntentError, Observation};

pub use config::{Fairness, HmmRecognizerConfig, MIN_FORGETTING_FACTOR};
pub use hmm::HmmRecognizer;
pub use max_projection::MaxProjection;

/// One target of a scene by index: object, and grasp within the object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct TargetIndex {
    /// The object's index in the scene.
    pub object: usize,
    /// The grasp's index in the object's grasps.
    pub grasp: usize,
}

/// A recogniser's answer after a tick.
#[derive(Debug, Clone, PartialEq)]
pub struct Recognition {
    /// The recognised target, or none.
    pub target: Option<TargetIndex>,
    /// The recognised target's position in the target list, or none.
    pub target_position: Option<usize>,
    /// One value per scene target, in target order: the posterior probability (HMM; sums to
    /// 1) or the score, translation cosine + rotation cosine (maximum projection).
    pub scores: Vec<f64>,
    /// Whether the answer is confident enough to act on.
    pub confident: bool,
}

impl Recognition {
    fn none(n_targets: usize, fill: f64) -> Self {
        Self {
            target: None,
            target_position: None,
            scores: vec![fill; n_targets],
            confident: false,
        }
    }
}

impl Recognition {
    /// The recognised target's score (its posterior probability for the HMM), 0 with no answer.
    pub fn probability(&self) -> f64 {
        self.target_position
            .and_then(|i| self.scores.get(i).copied())
            .unwrap_or(0.0)
    }

    /// The recognised target's position if the answer is confident enough to act on.
    pub fn confident_target(&self) -> Option<usize> {
        self.target_position.filter(|_| self.confident)
    }
}

/// A per-tick intention recogniser over every target of a scene. Every recogniser of a trial
/// observes the same [`Observation`], computed once per tick.
pub trait Recognizer {
    /// The recogniser's name (`hmm`, `max-projection`).
    fn name(&self) -> &'static str;

    /// Forgets every tick: back to no answer.
    fn reset(&mut self);

    /// One tick. An observation for a different number of targets than the scene has is an
    /// error ([`IntentError::ObservationTargets`]), and the answer stays as it was.
    fn observe(&mut self, observation: &Observation) -> Result<&Recognition, IntentError>;

    /// The answer and the posterior (or scores) over every target after the last tick.
    fn recognition(&self) -> &Recognition;
}

/// Whether `observation` is for the `expected` targets of `recognizer`'s scene.
pub(super) fn check_observation(
    recognizer: &'static str,
    expected: usize,
    observation: &Observation,
) -> Result<(), IntentError> {
    if observation.len() == expected {
        Ok(())
    } else {
        Err(IntentError::ObservationTargets {
            recognizer,
            expected,
            got: observation.len(),
        })
    }
}
