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
//! **Memory (assumed).** The score forgets: [`Memory::Forgetting`] with factor 0.99 by default,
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

use serde::{Deserialize, Serialize};

use super::{
    fill_log_emissions, BandedObservation, BandedTruncatedExponential, Cosines, FeatureConfig,
    FeatureExtractor, IntentError, LazyChain, Memory, ModelBank, Observation, OnlineForward,
    OnlineViterbi,
};
use crate::scene::Scene;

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

    /// One tick. An observation for a different number of targets is ignored: the answer stays
    /// as it was.
    fn observe(&mut self, observation: &Observation) -> &Recognition;

    /// The answer and the posterior (or scores) over every target after the last tick.
    fn recognition(&self) -> &Recognition;
}

/// How the HMM recogniser makes objects with different numbers of grasps comparable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Fairness {
    /// The log-likelihood ratio against undirected motion, divided by the object's number of
    /// grasps: for models whose approach states score every grasp's features.
    PerGraspRatio,
    /// The log-likelihood ratio against undirected motion (the default).
    #[default]
    NullRatio,
    /// The raw log-likelihood (not comparable between shapes; for comparison only).
    Raw,
}

/// The smallest forgetting factor the recogniser's settings accept: a memory of two ticks.
/// Below it the HMM is all but memoryless, which is maximum projection's part.
pub const MIN_FORGETTING_FACTOR: f64 = 0.5;

/// Settings of the HMM recogniser.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HmmRecognizerConfig {
    /// The score's memory (default forgetting with factor 0.99 **(assumed)**).
    pub memory: Memory,
    /// How objects are compared.
    pub fairness: Fairness,
    /// The posterior the recognised target needs to be confident (default 0.6 **(assumed)**).
    pub confidence: f64,
    /// Ticks carrying a feature before an answer can be confident (default 10, 0.1 s at 100
    /// Hz **(assumed)**).
    pub min_informative_ticks: usize,
    /// The slave translation per tick, mm, from which a tick counts as a whole observation
    /// (default 0.5 mm, 50 mm/s at 100 Hz **(assumed)**). A slower tick counts as the fraction
    /// `|v| / full_evidence_mm` (or the rotation's, whichever is larger) of one: its
    /// log-emissions are scaled by it and the forgetting by its power
    /// ([`super::OnlineForward::update_weighted_log_emissions`]). The direction of a small
    /// motion is mostly the hand's noise, so fine positioning neither adds much evidence nor
    /// erases what the approach showed. 0 counts every tick whole.
    pub full_evidence_mm: f64,
    /// The same for the rotation, degrees per tick (default 0.3, 30 deg/s **(assumed)**).
    pub full_evidence_deg: f64,
}

impl Default for HmmRecognizerConfig {
    fn default() -> Self {
        Self {
            memory: Memory::Forgetting { factor: 0.99 },
            fairness: Fairness::NullRatio,
            confidence: 0.6,
            min_informative_ticks: 10,
            full_evidence_mm: 0.5,
            full_evidence_deg: 0.3,
        }
    }
}

impl HmmRecognizerConfig {
    /// Checks the confidence threshold and the memory.
    pub fn validate(&self) -> Result<(), IntentError> {
        for (field, value) in [
            ("full_evidence_mm", self.full_evidence_mm),
            ("full_evidence_deg", self.full_evidence_deg),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(IntentError::InvalidConfig {
                    field,
                    value,
                    expected: "a finite amount per tick, zero or above",
                });
            }
        }
        match self.memory {
            Memory::Forgetting { factor } if !(MIN_FORGETTING_FACTOR..=1.0).contains(&factor) => {
                return Err(IntentError::InvalidConfig {
                    field: "memory.factor",
                    value: factor,
                    expected: "a forgetting factor in [0.5, 1] (a memory of at least two ticks)",
                });
            }
            Memory::Window { ticks } if ticks < 2 => {
                return Err(IntentError::InvalidConfig {
                    field: "memory.ticks",
                    value: ticks as f64,
                    expected: "a window of at least two ticks",
                });
            }
            _ => {}
        }
        if !(self.confidence.is_finite() && (0.0..=1.0).contains(&self.confidence)) {
            return Err(IntentError::InvalidConfig {
                field: "confidence",
                value: self.confidence,
                expected: "a probability in [0, 1]",
            });
        }
        Ok(())
    }
}

#[derive(Debug, Clone)]
struct ObjectTrack {
    model: usize,
    n_grasps: usize,
    forward: OnlineForward,
    viterbi: OnlineViterbi,
    fine_radius_mm: Option<f64>,
    obs: BandedObservation,
    log_em: Vec<f64>,
    score: f64,
    /// `exp(score - max score)` on the last informative tick: the softmax's numerator.
    relative: f64,
}

/// The HMM recogniser: one HMM per shape class, one online filter and decoder per object.
#[derive(Debug, Clone)]
pub struct HmmRecognizer {
    extractor: FeatureExtractor,
    config: HmmRecognizerConfig,
    models: Vec<super::Hmm<BandedTruncatedExponential>>,
    /// Each model's lazy chain for the tick's evidence weight, shared by its objects' filters
    /// and decoders.
    chains: Vec<LazyChain>,
    objects: Vec<ObjectTrack>,
    informative: usize,
    null_log_density: f64,
    out: Recognition,
}

impl HmmRecognizer {
    /// A recogniser for `scene` with the models of `bank` (checked against the scene's grasps).
    pub fn new(
        bank: &ModelBank,
        scene: &Scene,
        config: HmmRecognizerConfig,
    ) -> Result<Self, IntentError> {
        config.validate()?;
        bank.check_scene(scene)?;
        let targets = scene.targets();
        let extractor = FeatureExtractor::new(*bank.features(), &targets)?;
        let classes = bank.classes();
        let shapes: Vec<_> = classes.iter().filter_map(|c| bank.shape(*c)).collect();
        let models: Vec<_> = shapes.iter().map(|m| m.hmm().clone()).collect();
        let mut objects = Vec::with_capacity(scene.objects.len());
        for o in &scene.objects {
            let class = o.shape.class();
            let model = classes.iter().position(|c| *c == class).ok_or_else(|| {
                IntentError::MissingModel {
                    object: o.id.clone(),
                    class: class.name(),
                    available: classes.iter().map(|c| c.name()).collect(),
                }
            })?;
            let hmm = &models[model];
            let err = |error| IntentError::Model {
                class: class.name(),
                error,
            };
            let k = shapes[model].n_grasps();
            objects.push(ObjectTrack {
                model,
                n_grasps: k,
                forward: OnlineForward::for_model(hmm, config.memory).map_err(err)?,
                viterbi: OnlineViterbi::for_model(hmm).map_err(err)?,
                fine_radius_mm: shapes[model].fine_radius_mm(),
                obs: BandedObservation {
                    values: Vec::with_capacity(2 * k),
                    bands: Vec::with_capacity(k),
                },
                log_em: vec![0.0; k],
                score: 0.0,
                relative: 1.0,
            });
        }
        let n = extractor.n_targets();
        let mut r = Self {
            null_log_density: bank.features().map.null_log_density(),
            extractor,
            config,
            chains: models
                .iter()
                .map(|m| LazyChain::new(m.n_states()))
                .collect(),
            models,
            objects,
            informative: 0,
            out: Recognition::none(n, 0.0),
        };
        r.reset();
        Ok(r)
    }

    /// The settings.
    pub fn config(&self) -> &HmmRecognizerConfig {
        &self.config
    }

    /// Each object's current score (log-likelihood ratio per grasp, by default), in scene order.
    pub fn object_scores(&self) -> impl Iterator<Item = f64> + '_ {
        self.objects.iter().map(|o| o.score)
    }

    /// The number of ticks so far that carried a feature.
    pub fn informative_ticks(&self) -> usize {
        self.informative
    }

    fn uniform_prior(&mut self) {
        let n_obj = self.objects.len().max(1) as f64;
        for (o, track) in self.objects.iter().enumerate() {
            let range = self.extractor.object_targets(o);
            let p = 1.0 / (n_obj * track.n_grasps.max(1) as f64);
            for s in self.out.scores.get_mut(range).unwrap_or(&mut []) {
                *s = p;
            }
        }
    }

    /// How much of a whole observation this tick's motion is
    /// ([`HmmRecognizerConfig::full_evidence_mm`]).
    fn evidence_weight(&self, observation: &Observation) -> f64 {
        let inc = &observation.increment;
        let part = |amount: f64, full: f64| {
            if full > 0.0 {
                amount / full
            } else {
                1.0
            }
        };
        let t = part(
            inc.fixed_rows::<3>(0).norm() * 1e3,
            self.config.full_evidence_mm,
        );
        let r = part(
            inc.fixed_rows::<3>(3).norm().to_degrees(),
            self.config.full_evidence_deg,
        );
        // An increment not known (a scripted observation) counts whole.
        let w = t.max(r);
        if w.is_nan() {
            1.0
        } else {
            w.clamp(0.0, 1.0)
        }
    }

    fn step(&mut self, observation: &Observation) {
        let weight = self.evidence_weight(observation);
        for (chain, hmm) in self.chains.iter_mut().zip(&self.models) {
            // A weight outside [0, 1] is refused and leaves the chain's old weight, which the
            // objects below then skip.
            let _ = chain.set(hmm, weight);
        }
        let mut any = false;
        for (o, track) in self.objects.iter_mut().enumerate() {
            let present = self
                .extractor
                .hmm_object_features(observation, o, &mut track.obs.values);
            if present == 0 {
                continue;
            }
            self.extractor.object_phases(
                observation,
                o,
                track.fine_radius_mm,
                &mut track.obs.bands,
            );
            let Some(hmm) = self.models.get(track.model) else {
                continue;
            };
            let (shift, divisor) = match self.config.fairness {
                Fairness::Raw => (0.0, 1.0),
                Fairness::NullRatio => (present as f64 * self.null_log_density, 1.0),
                Fairness::PerGraspRatio => (
                    present as f64 * self.null_log_density,
                    track.n_grasps.max(1) as f64,
                ),
            };
            if fill_log_emissions(hmm.emission(), 0, &track.obs, &mut track.log_em).is_err() {
                continue;
            }
            for slot in track.log_em.iter_mut() {
                *slot -= shift;
            }
            let Some(chain) = self
                .chains
                .get(track.model)
                .filter(|c| c.weight() == weight)
            else {
                continue;
            };
            if track
                .forward
                .update_lazy(hmm, &track.log_em, chain)
                .is_err()
            {
                continue;
            }
            let _ = track.viterbi.update_lazy(hmm, &track.log_em, chain);
            track.score = track.forward.log_likelihood() / divisor;
            any = true;
        }
        if !any {
            return;
        }
        self.informative += 1;
        // P(object) by softmax of the scores; objects not yet updated count as score 0.
        let max = self
            .objects
            .iter()
            .map(|t| t.score)
            .fold(f64::NEG_INFINITY, f64::max);
        if !max.is_finite() {
            self.uniform_prior();
            self.out.target = None;
            self.out.target_position = None;
            self.out.confident = false;
            return;
        }
        for t in &mut self.objects {
            t.relative = (t.score - max).exp();
        }
        let total: f64 = self.objects.iter().map(|t| t.relative).sum();
        let mut best: Option<(usize, f64)> = None;
        for (o, track) in self.objects.iter().enumerate() {
            let p_obj = track.relative / total;
            let range = self.extractor.object_targets(o);
            let filtered = track.forward.filtered_log();
            for (g, s) in self
                .out
                .scores
                .get_mut(range)
                .unwrap_or(&mut [])
                .iter_mut()
                .enumerate()
            {
                let p_g = match filtered {
                    Some(f) => f.get(g).map_or(0.0, |x| x.exp()),
                    None => 1.0 / track.n_grasps.max(1) as f64,
                };
                *s = p_obj * p_g;
            }
            if best.is_none_or(|(_, b)| track.score > b) {
                best = Some((o, track.score));
            }
        }
        let target = best.map(|(o, _)| {
            let grasp = self.objects[o].viterbi.best_state().unwrap_or(0);
            TargetIndex { object: o, grasp }
        });
        let position = target.map(|t| self.extractor.object_targets(t.object).start + t.grasp);
        let mass = position
            .and_then(|p| self.out.scores.get(p))
            .copied()
            .unwrap_or(0.0);
        self.out.target = target;
        self.out.target_position = position;
        self.out.confident =
            self.informative >= self.config.min_informative_ticks && mass >= self.config.confidence;
    }
}

impl Recognizer for HmmRecognizer {
    fn name(&self) -> &'static str {
        "hmm"
    }

    fn reset(&mut self) {
        for t in &mut self.objects {
            t.forward.reset();
            t.viterbi.reset();
            t.score = 0.0;
        }
        self.informative = 0;
        self.out.target = None;
        self.out.target_position = None;
        self.out.confident = false;
        self.uniform_prior();
    }

    fn observe(&mut self, observation: &Observation) -> &Recognition {
        if observation.len() == self.extractor.n_targets() {
            self.step(observation);
        }
        &self.out
    }

    fn recognition(&self) -> &Recognition {
        &self.out
    }
}

/// The maximum-projection baseline: per tick, the argmax over targets of translation cosine +
/// rotation cosine; no memory.
#[derive(Debug, Clone)]
pub struct MaxProjection {
    extractor: FeatureExtractor,
    out: Recognition,
}

impl MaxProjection {
    /// The baseline for `scene`'s targets with the given noise thresholds (the map is unused).
    pub fn new(features: FeatureConfig, scene: &Scene) -> Result<Self, IntentError> {
        let extractor = FeatureExtractor::new(features, &scene.targets())?;
        let n = extractor.n_targets();
        Ok(Self {
            extractor,
            out: Recognition::none(n, 0.0),
        })
    }

    fn step(&mut self, cosines: &Cosines) {
        let mut best: Option<(usize, f64)> = None;
        let mut any = false;
        for (i, ((s, &t), &r)) in self
            .out
            .scores
            .iter_mut()
            .zip(&cosines.translation)
            .zip(&cosines.rotation)
            .enumerate()
        {
            any |= !(t.is_nan() && r.is_nan());
            let zero_if_missing = |c: f64| if c.is_nan() { 0.0 } else { c };
            *s = zero_if_missing(t) + zero_if_missing(r);
            if best.is_none_or(|(_, b)| *s > b) {
                best = Some((i, *s));
            }
        }
        let position = if any { best.map(|(i, _)| i) } else { None };
        self.out.target_position = position;
        self.out.target = position.and_then(|p| self.extractor.target_index(p));
        self.out.confident = self.out.target.is_some();
    }
}

impl Recognizer for MaxProjection {
    fn name(&self) -> &'static str {
        "max-projection"
    }

    fn reset(&mut self) {
        self.out.scores.iter_mut().for_each(|s| *s = 0.0);
        self.out.target = None;
        self.out.target_position = None;
        self.out.confident = false;
    }

    fn observe(&mut self, observation: &Observation) -> &Recognition {
        if observation.len() == self.extractor.n_targets() {
            self.step(&observation.cosines);
        }
        &self.out
    }

    fn recognition(&self) -> &Recognition {
        &self.out
    }
}
