//! Bayesian goal inference, as in shared-autonomy work (Dragan and Srinivasa, IJRR 2013; Javdani
//! et al., RSS 2015): the operator is noisily rational, so after a path from `S` to `U`
//!
//! `P(g | S -> U)  ~  P(g) exp(-beta (C(path) + V_g(U))) / exp(-beta V_g(S))`,
//!
//! with `C` the cost of the motion so far (the same for every goal: it cancels when the
//! posterior is normalised) and `V_g` the cost-to-go to goal `g`. What separates the goals is
//! the progress `V_g(S) - V_g(U)`, how much nearer each has come since the start.
//!
//! - Cost-to-go **(assumed)**: on poses, the translation distance from the tool to the target's
//!   preshape plus `rho` times the rotation angle between them, `V_g = d_g + rho theta_g`
//!   (`rho` in m per rad), from the observation's distances and angles (the slave tool pose, as
//!   the other recognisers see it).
//! - Online: each tick adds `V_g(previous) - V_g(now)` to goal `g`'s progress; the log posterior
//!   is `ln P(g) + beta progress_g`, normalised by log-sum-exp. Nothing is allocated per tick.
//! - Forgetting **(assumed)**: with `memory_m`, progress fades by `exp(-s / memory_m)` over
//!   `s` metres of the tool's pose path (`|v| + rho |w|` per tick), so the operator can change
//!   their mind; a tool that stands still forgets nothing, and so changes nothing. Without it,
//!   progress is exactly `V_g(start) - V_g(now)`.
//! - The answer is the most probable target; none while the two leading targets are tied
//!   (their log posteriors within 1e-12), and none before the first tick with a pose. It is
//!   confident at posterior `confidence` or more.

use serde::{Deserialize, Serialize};

use super::{FeatureConfig, FeatureExtractor, IntentError, Observation, Recognition, Recognizer};
use crate::scene::Scene;

/// The largest `beta` the settings accept, per m: beyond it one micrometre of progress decides.
pub const MAX_BETA_PER_M: f64 = 1e4;

/// Two leading log posteriors closer than this are a tie: no answer.
const TIE: f64 = 1e-12;

/// Settings of the goal-inference recogniser (`[recognizer.goal]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GoalInferenceConfig {
    /// The rationality `beta`, per m of cost (default 50 **(assumed)**: a goal that has come 2
    /// cm nearer than another is `e` times as likely), in `(0, MAX_BETA_PER_M]`.
    pub beta_per_m: f64,
    /// The rotation's weight in the cost-to-go, m per rad (default 0.1 **(assumed)**: a turn of
    /// 30 degrees costs as much as 5 cm), 0 or more.
    pub rho_m_per_rad: f64,
    /// Progress fades by `e` over this much of the tool's pose path, m (default 0.3
    /// **(assumed)**, about a reach); none: never.
    pub memory_m: Option<f64>,
    /// The posterior the answer needs to be confident (default 0.6, as the HMM's).
    pub confidence: f64,
}

impl Default for GoalInferenceConfig {
    fn default() -> Self {
        Self {
            beta_per_m: 50.0,
            rho_m_per_rad: 0.1,
            memory_m: Some(0.3),
            confidence: 0.6,
        }
    }
}

impl GoalInferenceConfig {
    /// Checks every setting.
    pub fn validate(&self) -> Result<(), IntentError> {
        let bad = |field, value, expected| {
            Err(IntentError::InvalidConfig {
                field,
                value,
                expected,
            })
        };
        if !(self.beta_per_m > 0.0 && self.beta_per_m <= MAX_BETA_PER_M) {
            return bad(
                "goal.beta_per_m",
                self.beta_per_m,
                "a rationality in (0, 10000] per m",
            );
        }
        if !(self.rho_m_per_rad.is_finite() && self.rho_m_per_rad >= 0.0) {
            return bad(
                "goal.rho_m_per_rad",
                self.rho_m_per_rad,
                "a finite weight, 0 or more m per rad",
            );
        }
        if let Some(m) = self.memory_m {
            if !(m.is_finite() && m > 0.0) {
                return bad("goal.memory_m", m, "a path length above 0 m");
            }
        }
        if !(self.confidence.is_finite() && (0.0..=1.0).contains(&self.confidence)) {
            return bad(
                "goal.confidence",
                self.confidence,
                "a probability in [0, 1]",
            );
        }
        Ok(())
    }
}

/// The goal-inference recogniser over every target of a scene.
#[derive(Debug, Clone)]
pub struct GoalInference {
    extractor: FeatureExtractor,
    config: GoalInferenceConfig,
    log_prior: Vec<f64>,
    cost: Vec<f64>,
    progress: Vec<f64>,
    started: bool,
    out: Recognition,
}

impl GoalInference {
    /// A recogniser for `scene`'s targets with a uniform prior.
    pub fn new(
        features: FeatureConfig,
        scene: &Scene,
        config: GoalInferenceConfig,
    ) -> Result<Self, IntentError> {
        let n = scene.targets().len();
        Self::with_prior(features, scene, config, &vec![1.0; n])
    }

    /// A recogniser with prior weights over `scene`'s targets (in target order; any positive
    /// numbers, normalised here).
    pub fn with_prior(
        features: FeatureConfig,
        scene: &Scene,
        config: GoalInferenceConfig,
        weights: &[f64],
    ) -> Result<Self, IntentError> {
        config.validate()?;
        let targets = scene.targets();
        let extractor = FeatureExtractor::new(features, &targets)?;
        let n = extractor.n_targets();
        if weights.len() != n || weights.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
            return Err(IntentError::InvalidConfig {
                field: "goal.prior",
                value: weights.len() as f64,
                expected: "one positive weight per target",
            });
        }
        let total: f64 = weights.iter().sum();
        let log_prior = weights.iter().map(|w| (w / total).ln()).collect();
        let mut r = Self {
            extractor,
            config,
            log_prior,
            cost: vec![0.0; n],
            progress: vec![0.0; n],
            started: false,
            out: Recognition {
                target: None,
                target_position: None,
                scores: vec![1.0 / n.max(1) as f64; n],
                confident: false,
            },
        };
        r.reset();
        Ok(r)
    }

    /// The settings.
    pub fn config(&self) -> &GoalInferenceConfig {
        &self.config
    }

    /// Each target's progress so far, m of cost (`V_g(start) - V_g(now)` without forgetting).
    pub fn progress(&self) -> &[f64] {
        &self.progress
    }

    fn posterior(&mut self) {
        let beta = self.config.beta_per_m;
        let mut best = (f64::NEG_INFINITY, usize::MAX);
        let mut second = f64::NEG_INFINITY;
        for (i, (s, (&lp, &a))) in self
            .out
            .scores
            .iter_mut()
            .zip(self.log_prior.iter().zip(&self.progress))
            .enumerate()
        {
            *s = lp + beta * a;
            if *s > best.0 {
                second = best.0;
                best = (*s, i);
            } else if *s > second {
                second = *s;
            }
        }
        let max = best.0;
        let total: f64 = self.out.scores.iter().map(|s| (s - max).exp()).sum();
        let log_total = max + total.ln();
        for s in self.out.scores.iter_mut() {
            *s = (*s - log_total).exp();
        }
        let tied = best.0 - second <= TIE;
        let position = (!tied && best.1 != usize::MAX).then_some(best.1);
        self.out.target_position = position;
        self.out.target = position.and_then(|p| self.extractor.target_index(p));
        let p = position
            .and_then(|i| self.out.scores.get(i))
            .copied()
            .unwrap_or(0.0);
        self.out.confident = position.is_some() && p >= self.config.confidence;
    }

    fn step(&mut self, observation: &Observation) {
        let rho = self.config.rho_m_per_rad;
        let known = observation
            .distance_m
            .iter()
            .zip(&observation.angle_rad)
            .all(|(d, a)| d.is_finite() && a.is_finite());
        if !known {
            return;
        }
        let inc = &observation.increment;
        let path = inc.fixed_rows::<3>(0).norm() + rho * inc.fixed_rows::<3>(3).norm();
        let keep = match self.config.memory_m {
            Some(m) if path.is_finite() => (-path / m).exp(),
            _ => 1.0,
        };
        for ((c, a), (d, th)) in self
            .cost
            .iter_mut()
            .zip(self.progress.iter_mut())
            .zip(observation.distance_m.iter().zip(&observation.angle_rad))
        {
            let v = d + rho * th;
            if self.started {
                *a = keep * *a + (*c - v);
            }
            *c = v;
        }
        self.started = true;
        self.posterior();
    }
}

impl Recognizer for GoalInference {
    fn name(&self) -> &'static str {
        "goal"
    }

    fn reset(&mut self) {
        self.progress.iter_mut().for_each(|a| *a = 0.0);
        self.cost.iter_mut().for_each(|c| *c = 0.0);
        self.started = false;
        for (s, lp) in self.out.scores.iter_mut().zip(&self.log_prior) {
            *s = lp.exp();
        }
        self.out.target = None;
        self.out.target_position = None;
        self.out.confident = false;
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
