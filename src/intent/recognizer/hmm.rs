//! The HMM recogniser: one HMM per shape class, one online filter and decoder per object (the
//! module's documentation, [`super`], says how it scores and compares objects).

use super::{
    check_observation, Fairness, HmmRecognizerConfig, Recognition, Recognizer, TargetIndex,
};
use crate::intent::{
    fill_log_emissions, BandedObservation, BandedTruncatedExponential, IntentError, LazyChain,
    ModelBank, Observation, OnlineForward, OnlineViterbi, TargetLayout,
};
use crate::scene::Scene;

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
    layout: TargetLayout,
    config: HmmRecognizerConfig,
    models: Vec<crate::intent::Hmm<BandedTruncatedExponential>>,
    /// Each model's shape class, for its errors.
    classes: Vec<&'static str>,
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
        let layout = TargetLayout::new(*bank.features(), &targets)?;
        let classes = bank.classes();
        let shapes: Vec<_> = classes.iter().filter_map(|c| bank.shape(*c)).collect();
        let models: Vec<_> = shapes.iter().map(|m| m.hmm().clone()).collect();
        let class_names = classes
            .iter()
            .filter(|c| bank.shape(**c).is_some())
            .map(|c| c.name())
            .collect();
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
        let n = layout.n_targets();
        let mut r = Self {
            null_log_density: bank.features().map.null_log_density(),
            layout,
            config,
            chains: models
                .iter()
                .map(|m| LazyChain::new(m.n_states()))
                .collect(),
            models,
            classes: class_names,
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
            let range = self.layout.object_targets(o);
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

    fn step(&mut self, observation: &Observation) -> Result<(), IntentError> {
        let weight = self.evidence_weight(observation);
        for ((chain, hmm), class) in self.chains.iter_mut().zip(&self.models).zip(&self.classes) {
            // The weight is in [0, 1] and the chain was made for the model: neither is refused.
            chain
                .set(hmm, weight)
                .map_err(|error| IntentError::Model { class, error })?;
        }
        let mut any = false;
        for (o, track) in self.objects.iter_mut().enumerate() {
            let present = self
                .layout
                .hmm_object_features(observation, o, &mut track.obs.values);
            if present == 0 {
                continue;
            }
            self.layout
                .object_phases(observation, o, track.fine_radius_mm, &mut track.obs.bands);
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
            return Ok(());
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
            return Ok(());
        }
        for t in &mut self.objects {
            t.relative = (t.score - max).exp();
        }
        let total: f64 = self.objects.iter().map(|t| t.relative).sum();
        let mut best: Option<(usize, f64)> = None;
        for (o, track) in self.objects.iter().enumerate() {
            let p_obj = track.relative / total;
            let range = self.layout.object_targets(o);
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
        let position = target.map(|t| self.layout.object_targets(t.object).start + t.grasp);
        let mass = position
            .and_then(|p| self.out.scores.get(p))
            .copied()
            .unwrap_or(0.0);
        self.out.target = target;
        self.out.target_position = position;
        self.out.confident =
            self.informative >= self.config.min_informative_ticks && mass >= self.config.confidence;
        Ok(())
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

    fn observe(&mut self, observation: &Observation) -> Result<&Recognition, IntentError> {
        check_observation(self.name(), self.layout.n_targets(), observation)?;
        self.step(observation)?;
        Ok(&self.out)
    }

    fn recognition(&self) -> &Recognition {
        &self.out
    }
}
