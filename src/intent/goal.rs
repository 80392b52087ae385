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

use super::{FeatureConfig, IntentError, Observation, Recognition, Recognizer, TargetLayout};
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
    layout: TargetLayout,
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
        let layout = TargetLayout::new(features, &targets)?;
        let n = layout.n_targets();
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
            layout,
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
        self.out.target = position.and_then(|p| self.layout.target_index(p));
        let p = position
            .and_then(|i| self.out.scores.get(i))
            .copied()
            .unwrap_or(0.0);
        self.out.confident = position.is_some() && p >= self.config.confidence;
    }

    fn step(&mut self, observation: &Observation) {
        let (v_m, w_rad) = increment_norms(observation);
        self.step_costs(&observation.distance_m, &observation.angle_rad, v_m, w_rad);
    }

    /// One tick from what the recogniser reads of an observation: every target's distance (m)
    /// and angle (rad) from the tool, and the increment's translation (m) and rotation (rad).
    /// A tick with a distance or angle unknown changes nothing.
    fn step_costs(&mut self, distance_m: &[f64], angle_rad: &[f64], v_m: f64, w_rad: f64) {
        let rho = self.config.rho_m_per_rad;
        let known = distance_m
            .iter()
            .zip(angle_rad)
            .all(|(d, a)| d.is_finite() && a.is_finite());
        if !known || distance_m.len() != self.cost.len() || angle_rad.len() != self.cost.len() {
            return;
        }
        let path = v_m + rho * w_rad;
        let keep = match self.config.memory_m {
            Some(m) if path.is_finite() => (-path / m).exp(),
            _ => 1.0,
        };
        for ((c, a), (d, th)) in self
            .cost
            .iter_mut()
            .zip(self.progress.iter_mut())
            .zip(distance_m.iter().zip(angle_rad))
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

    /// The mean over every tick of `traces` of the log posterior of the trace's true target,
    /// each trace from a reset: the log-likelihood of the true targets, per tick.
    pub fn mean_log_likelihood(&mut self, traces: &[GoalTrace]) -> f64 {
        let (mut total, mut ticks) = (0.0, 0usize);
        let n = self.cost.len();
        for trace in traces {
            self.reset();
            for k in 0..trace.len() {
                let at = k * n..(k + 1) * n;
                self.step_costs(
                    &trace.distance_m[at.clone()],
                    &trace.angle_rad[at],
                    trace.v_m[k],
                    trace.w_rad[k],
                );
                let p = self.out.scores.get(trace.truth).copied().unwrap_or(0.0);
                total += p.max(f64::MIN_POSITIVE).ln();
                ticks += 1;
            }
        }
        if ticks == 0 {
            f64::NAN
        } else {
            total / ticks as f64
        }
    }
}

/// The increment's translation (m) and rotation (rad) this tick.
fn increment_norms(observation: &Observation) -> (f64, f64) {
    let inc = &observation.increment;
    (inc.fixed_rows::<3>(0).norm(), inc.fixed_rows::<3>(3).norm())
}

/// What goal inference reads of one demonstration, tick by tick, with its true target: the
/// input of [`fit_goal_inference`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GoalTrace {
    /// The true target's position in the scene's targets.
    pub truth: usize,
    n_targets: usize,
    distance_m: Vec<f64>,
    angle_rad: Vec<f64>,
    v_m: Vec<f64>,
    w_rad: Vec<f64>,
}

impl GoalTrace {
    /// An empty trace towards target `truth` of `n_targets`.
    pub fn new(truth: usize, n_targets: usize) -> Self {
        Self {
            truth,
            n_targets,
            ..Self::default()
        }
    }

    /// Takes one tick's observation in (one for a different number of targets is ignored).
    pub fn push(&mut self, observation: &Observation) {
        if observation.len() != self.n_targets {
            return;
        }
        let (v_m, w_rad) = increment_norms(observation);
        self.distance_m.extend_from_slice(&observation.distance_m);
        self.angle_rad.extend_from_slice(&observation.angle_rad);
        self.v_m.push(v_m);
        self.w_rad.push(w_rad);
    }

    /// Ticks held.
    pub fn len(&self) -> usize {
        self.v_m.len()
    }

    /// Whether it holds no tick.
    pub fn is_empty(&self) -> bool {
        self.v_m.is_empty()
    }
}

/// The largest `rho` the fit tries, m per rad: a turn of one radian as costly as a metre.
pub const MAX_FIT_RHO_M_PER_RAD: f64 = 1.0;

/// What [`fit_goal_inference`] found, as a model file records it (`goal_inference`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoalInferenceFit {
    /// The settings with the fitted `beta` and `rho` (memory and confidence as given).
    pub config: GoalInferenceConfig,
    /// The mean log posterior of the true target per tick at the fit.
    pub mean_log_likelihood: f64,
    /// The same at the settings the fit started from.
    pub start_mean_log_likelihood: f64,
    /// Demonstrations fitted on.
    pub demonstrations: usize,
    /// Ticks fitted on.
    pub ticks: usize,
}

/// Fits `beta` (in `(0, MAX_BETA_PER_M]`) and `rho` (in `[0, MAX_FIT_RHO_M_PER_RAD]`) by
/// maximum likelihood of the true targets on `traces` (the mean log posterior of each trace's
/// true target over its ticks), the memory and confidence kept from `start` **(assumed)**. The
/// search: a grid of 21 values of `beta` evenly spaced in its logarithm from 0.1 to 10^4 by 8
/// of `rho` (0, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1), then golden-section search (30 steps) on
/// `ln beta` within a grid step of the best and on `rho` within half to twice it plus 0.001 (from
/// 0: up to 0.01), in turn, two rounds; a step is kept only if it raises the likelihood.
/// Deterministic.
pub fn fit_goal_inference(
    features: FeatureConfig,
    scene: &Scene,
    start: GoalInferenceConfig,
    traces: &[GoalTrace],
) -> Result<GoalInferenceFit, IntentError> {
    start.validate()?;
    let mut r = GoalInference::new(features, scene, start)?;
    let n = r.cost.len();
    if let Some(bad) = traces.iter().find(|t| t.n_targets != n || t.truth >= n) {
        return Err(IntentError::InvalidConfig {
            field: "goal.fit",
            value: bad.truth as f64,
            expected: "demonstrations over the scene's targets, each towards one of them",
        });
    }
    let ticks: usize = traces.iter().map(GoalTrace::len).sum();
    if ticks == 0 {
        return Err(IntentError::InvalidConfig {
            field: "goal.fit",
            value: 0.0,
            expected: "demonstrations with at least one tick",
        });
    }
    let mut score = |beta: f64, rho: f64| {
        r.config.beta_per_m = beta.clamp(f64::MIN_POSITIVE, MAX_BETA_PER_M);
        r.config.rho_m_per_rad = rho.clamp(0.0, MAX_FIT_RHO_M_PER_RAD);
        r.mean_log_likelihood(traces)
    };
    let start_ll = score(start.beta_per_m, start.rho_m_per_rad);
    let (lb_lo, lb_hi) = (0.1f64.ln(), MAX_BETA_PER_M.ln());
    const BETAS: usize = 21;
    let rhos = [0.0, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, MAX_FIT_RHO_M_PER_RAD];
    let mut best = (start_ll, start.beta_per_m, start.rho_m_per_rad);
    for i in 0..BETAS {
        let beta = (lb_lo + (lb_hi - lb_lo) * i as f64 / (BETAS - 1) as f64).exp();
        for &rho in &rhos {
            let ll = score(beta, rho);
            if ll > best.0 {
                best = (ll, beta, rho);
            }
        }
    }
    let golden = |lo: f64, hi: f64, f: &mut dyn FnMut(f64) -> f64| -> f64 {
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let (mut a, mut b) = (lo, hi);
        let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
        let (mut fc, mut fd) = (f(c), f(d));
        for _ in 0..30 {
            if fc > fd {
                b = d;
                d = c;
                fd = fc;
                c = b - g * (b - a);
                fc = f(c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + g * (b - a);
                fd = f(d);
            }
        }
        (a + b) / 2.0
    };
    let step_lb = (lb_hi - lb_lo) / (BETAS - 1) as f64;
    for _ in 0..2 {
        let (_, beta, rho) = best;
        let lb = golden(
            (beta.ln() - step_lb).max(lb_lo),
            (beta.ln() + step_lb).min(lb_hi),
            &mut |x| score(x.exp(), rho),
        );
        let ll = score(lb.exp(), rho);
        if ll > best.0 {
            best = (ll, lb.exp(), rho);
        }
        let (_, beta, rho) = best;
        // Half to twice it (plus 1 mm per rad); from 0, up to the grid's next value.
        let (lo, hi) = if rho > 0.0 {
            (
                (rho * 0.5).max(0.0),
                (rho * 2.0 + 1e-3).min(MAX_FIT_RHO_M_PER_RAD),
            )
        } else {
            (0.0, rhos[1])
        };
        let rr = golden(lo, hi, &mut |x| score(beta, x));
        let ll = score(beta, rr);
        if ll > best.0 {
            best = (ll, beta, rr);
        }
    }
    let (ll, beta, rho) = best;
    // The values the likelihood was computed at (exp(ln 10^4) may round above 10^4).
    let config = GoalInferenceConfig {
        beta_per_m: beta.clamp(f64::MIN_POSITIVE, MAX_BETA_PER_M),
        rho_m_per_rad: rho.clamp(0.0, MAX_FIT_RHO_M_PER_RAD),
        ..start
    };
    config.validate()?;
    Ok(GoalInferenceFit {
        config,
        mean_log_likelihood: ll,
        start_mean_log_likelihood: start_ll,
        demonstrations: traces.len(),
        ticks,
    })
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

    fn observe(&mut self, observation: &Observation) -> Result<&Recognition, IntentError> {
        super::recognizer::check_observation(self.name(), self.layout.n_targets(), observation)?;
        self.step(observation);
        Ok(&self.out)
    }

    fn recognition(&self) -> &Recognition {
        &self.out
    }
}
