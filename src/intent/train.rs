//! Maximum-likelihood estimates for training the HMMs from labelled demonstrations (SPEC
//! section 7): exponential rates, truncated-exponential rates, and the self-transition
//! probability; and the Baum-Welch refinement of a shape model from the same demonstrations
//! without their labels.
//!
//! NaN samples are missing values (as in [`crate::intent::hmm`]) and are skipped.

/// Errors of the estimators.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum TrainError {
    /// There is nothing to estimate from.
    #[error("no samples to estimate {what} from")]
    NoSamples {
        /// The quantity.
        what: &'static str,
    },
    /// A sample lies outside the density's support (or is infinite).
    #[error("sample {index} = {value} is outside the support [{lower}, {upper}]")]
    SampleOutOfRange {
        /// The sample's index.
        index: usize,
        /// Its value.
        value: f64,
        /// The support's lower end.
        lower: f64,
        /// The support's upper end.
        upper: f64,
    },
    /// The sample mean sits at an end of the support, where the likelihood has no maximum.
    #[error("sample mean {mean}: {reason}")]
    DegenerateMean {
        /// The sample mean.
        mean: f64,
        /// Why no finite rate fits.
        reason: &'static str,
    },
    /// A parameter is out of range.
    #[error("`{field}` = {value}: expected {expected}")]
    InvalidParameter {
        /// The parameter.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
}

/// The mean of the present (non-NaN) samples, after checking each lies in `[lower, upper]`.
fn checked_mean(
    samples: &[f64],
    lower: f64,
    upper: f64,
    what: &'static str,
) -> Result<f64, TrainError> {
    let mut sum = 0.0;
    let mut n = 0usize;
    for (index, &value) in samples.iter().enumerate() {
        if value.is_nan() {
            continue;
        }
        if !(value.is_finite() && value >= lower && value <= upper) {
            return Err(TrainError::SampleOutOfRange {
                index,
                value,
                lower,
                upper,
            });
        }
        sum += value;
        n += 1;
    }
    if n == 0 {
        return Err(TrainError::NoSamples { what });
    }
    Ok(sum / n as f64)
}

/// The maximum-likelihood rate of an exponential density `rate exp(-rate x)` on `[0, inf)`:
/// `1 / mean` (the root of `d/d rate sum_i (ln rate - rate x_i) = n / rate - sum_i x_i = 0`).
pub fn exponential_rate_mle(samples: &[f64]) -> Result<f64, TrainError> {
    let mean = checked_mean(samples, 0.0, f64::INFINITY, "an exponential rate")?;
    if mean <= 0.0 {
        return Err(TrainError::DegenerateMean {
            mean,
            reason: "every sample is 0, so the rate would be infinite",
        });
    }
    Ok(1.0 / mean)
}

/// `phi(a) = 1/a - 1/(e^a - 1)`: the mean of the truncated exponential on `[0, 1]` with rate
/// `a`. `phi(0) = 1/2`, decreasing, `phi(-a) = 1 - phi(a)`.
fn unit_mean(a: f64) -> f64 {
    if a.abs() < 1e-2 {
        let a2 = a * a;
        0.5 - a / 12.0 + a * a2 / 720.0 - a * a2 * a2 / 30240.0
    } else if a > 0.0 {
        1.0 / a - 1.0 / a.exp_m1()
    } else {
        1.0 - unit_mean(-a)
    }
}

/// `v(a) = -phi'(a) = 1/a^2 - 1/(4 sinh^2(a/2))`: the variance of the truncated exponential on
/// `[0, 1]` with rate `a`. Even in `a`, `v(0) = 1/12`.
fn unit_variance(a: f64) -> f64 {
    let a = a.abs();
    if a < 0.1 {
        let a2 = a * a;
        1.0 / 12.0 - a2 / 240.0 + a2 * a2 / 6048.0 - a2 * a2 * a2 / 172800.0
    } else {
        let s = (a / 2.0).sinh();
        1.0 / (a * a) - 1.0 / (4.0 * s * s)
    }
}

fn check_upper(upper: f64) -> Result<(), TrainError> {
    if upper.is_finite() && upper > 0.0 {
        Ok(())
    } else {
        Err(TrainError::InvalidParameter {
            field: "upper",
            value: upper,
            expected: "a finite upper bound above zero",
        })
    }
}

/// The mean of the truncated exponential `rate exp(-rate x) / (1 - exp(-rate upper))` on
/// `[0, upper]`: `1/rate - upper / (exp(rate upper) - 1)`, continuous through `rate = 0`
/// (`upper / 2`). NaN for an invalid `upper`.
pub fn truncated_exponential_mean(rate: f64, upper: f64) -> f64 {
    if check_upper(upper).is_err() {
        return f64::NAN;
    }
    upper * unit_mean(rate * upper)
}

/// The variance of the same truncated exponential: `1/rate^2 - upper^2 / (4 sinh^2(rate upper /
/// 2))`, `upper^2 / 12` at `rate = 0`. It is also the Fisher information of one sample about
/// `rate`, so the rate MLE from `n` samples has standard error about `1 / sqrt(n variance)`.
pub fn truncated_exponential_variance(rate: f64, upper: f64) -> f64 {
    if check_upper(upper).is_err() {
        return f64::NAN;
    }
    upper * upper * unit_variance(rate * upper)
}

/// Solves `phi(a) = mu` for `mu` in `(0, 1/2]`, `a >= 0`, by Newton's method safeguarded with
/// bisection on the bracket `[0, 1/mu]` (`phi(1/mu) < mu`).
fn solve_unit_mean(mu: f64) -> f64 {
    if mu >= 0.5 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0_f64, 1.0 / mu);
    let mut a = (12.0 * (0.5 - mu)).clamp(lo, hi);
    for _ in 0..200 {
        let f = unit_mean(a) - mu;
        if f == 0.0 {
            return a;
        }
        // phi is decreasing: f > 0 means the root is above a.
        if f > 0.0 {
            lo = a;
        } else {
            hi = a;
        }
        let slope = -unit_variance(a);
        let newton = a - f / slope;
        let next = if slope < 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - a).abs() <= 2.0 * f64::EPSILON * next.abs() || hi - lo <= 4.0 * f64::EPSILON * hi
        {
            return next;
        }
        a = next;
    }
    a
}

/// The truncated-exponential rate on `[0, upper]` whose mean is `mean`: the root of
/// `mean = 1/rate - upper / (exp(rate upper) - 1)` (the maximum-likelihood equation), for
/// `mean` strictly inside `(0, upper)`. The rate is positive for `mean < upper / 2`, zero at
/// `mean = upper / 2` (uniform) and negative above. Solved in `a = rate upper` by bracketed
/// Newton iteration to full double precision; the symmetry `phi(-a) = 1 - phi(a)` handles
/// `mean > upper / 2`.
pub fn truncated_exponential_rate_for_mean(mean: f64, upper: f64) -> Result<f64, TrainError> {
    check_upper(upper)?;
    if mean.is_nan() || mean <= 0.0 {
        return Err(TrainError::DegenerateMean {
            mean,
            reason: "at or below 0, the rate would be +infinity",
        });
    }
    if mean >= upper {
        return Err(TrainError::DegenerateMean {
            mean,
            reason: "at or above the upper bound, the rate would be -infinity",
        });
    }
    let mu = mean / upper;
    let a = if mu <= 0.5 {
        solve_unit_mean(mu)
    } else {
        -solve_unit_mean(1.0 - mu)
    };
    Ok(a / upper)
}

/// The maximum-likelihood rate of the truncated exponential on `[0, upper]` from samples in
/// `[0, upper]`: the log-likelihood `n ln(rate / (1 - e^{-rate upper})) - rate sum x` is
/// concave in `rate`, and its stationary point is where the model mean
/// `1/rate - upper / (exp(rate upper) - 1)` equals the sample mean
/// ([`truncated_exponential_rate_for_mean`]). Negative when the samples crowd towards `upper`.
pub fn truncated_exponential_rate_mle(samples: &[f64], upper: f64) -> Result<f64, TrainError> {
    check_upper(upper)?;
    let mean = checked_mean(samples, 0.0, upper, "a truncated exponential rate")?;
    truncated_exponential_rate_for_mean(mean, upper)
}

/// The self-transition estimate of [`self_transition_mle`], with the counts it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelfTransitionFit {
    /// The maximum-likelihood probability of staying in the same state for one more tick.
    pub p_stay: f64,
    /// Ticks on which the label stayed: `sum over runs of (length - 1)`.
    pub stays: u64,
    /// Ticks on which the label changed: the number of runs that ended before their sequence
    /// did.
    pub switches: u64,
}

/// The maximum-likelihood self-transition probability from labelled sequences, for a chain
/// that stays with probability `p` each tick (so run lengths are geometric):
/// `p = sum_runs (L - 1) / (sum_runs (L - 1) + completed runs)`. The last run of each sequence
/// is censored (it did not end within the sequence) and contributes its stays only. This is the
/// same as counting same-label and changed-label transitions between consecutive ticks.
pub fn self_transition_mle<L: PartialEq, S: AsRef<[L]>>(
    sequences: &[S],
) -> Result<SelfTransitionFit, TrainError> {
    let (mut stays, mut switches) = (0u64, 0u64);
    for seq in sequences {
        let seq = seq.as_ref();
        let mut run = 0u64;
        for (i, label) in seq.iter().enumerate() {
            run += 1;
            let ends = seq.get(i + 1).is_some_and(|next| next != label);
            if ends {
                stays += run - 1;
                switches += 1;
                run = 0;
            }
        }
        stays += run.saturating_sub(1);
    }
    if stays + switches == 0 {
        return Err(TrainError::NoSamples {
            what: "a self-transition probability (every sequence is shorter than 2 ticks)",
        });
    }
    Ok(SelfTransitionFit {
        p_stay: stays as f64 / (stays + switches) as f64,
        stays,
        switches,
    })
}

/// A transition matrix that stays with probability `p_stay` and moves to each other state with
/// probability `(1 - p_stay) / (K - 1)`. With one state the matrix is `[[1]]` whatever `p_stay`.
pub fn sticky_transmat(n_states: usize, p_stay: f64) -> Result<Vec<Vec<f64>>, TrainError> {
    if n_states == 0 {
        return Err(TrainError::InvalidParameter {
            field: "n_states",
            value: 0.0,
            expected: "at least one state",
        });
    }
    if !(0.0..=1.0).contains(&p_stay) {
        return Err(TrainError::InvalidParameter {
            field: "p_stay",
            value: p_stay,
            expected: "a probability in [0, 1]",
        });
    }
    if n_states == 1 {
        return Ok(vec![vec![1.0]]);
    }
    let off = (1.0 - p_stay) / (n_states - 1) as f64;
    Ok((0..n_states)
        .map(|i| {
            (0..n_states)
                .map(|j| if i == j { p_stay } else { off })
                .collect()
        })
        .collect())
}

// ---------------------------------------------------------------------------------------------
// Training a shape class's HMM from labelled demonstrations.

use super::{baum_welch, BandedObservation, BaumWelchConfig, FeatureMap, IntentError, ShapeModel};
use crate::scene::ShapeClass;

/// One demonstration: a sequence heading for one grasp of one object, with that object's
/// features per tick ([`crate::intent::FeatureExtractor::observation`]: `2 K` values, NaN where
/// missing) and, for a model with phases, the phase the tool is in for each grasp on each tick.
#[derive(Debug, Clone, PartialEq)]
pub struct Demonstration {
    /// The true grasp index.
    pub grasp: usize,
    /// The per-tick observations.
    pub observations: Vec<Vec<f64>>,
    /// Per tick, the phase index of each of the `K` grasps (one entry per observation), or
    /// empty: every grasp in phase 0 throughout.
    pub phases: Vec<Vec<usize>>,
}

impl Demonstration {
    /// A demonstration whose every grasp is in phase 0 throughout.
    pub fn new(grasp: usize, observations: Vec<Vec<f64>>) -> Self {
        Self {
            grasp,
            observations,
            phases: Vec::new(),
        }
    }

    /// The phase of grasp `grasp` on tick `tick` (0 without phase labels).
    pub fn phase(&self, tick: usize, grasp: usize) -> usize {
        self.phases
            .get(tick)
            .and_then(|p| p.get(grasp))
            .copied()
            .unwrap_or(0)
    }

    /// Tick `tick` as an observation of a shape model with `n_grasps` grasps.
    pub fn banded(&self, tick: usize, n_grasps: usize) -> BandedObservation {
        BandedObservation {
            values: self.observations.get(tick).cloned().unwrap_or_default(),
            bands: (0..n_grasps).map(|g| self.phase(tick, g)).collect(),
        }
    }

    /// Every tick as observations of a shape model with `n_grasps` grasps.
    pub fn banded_sequence(&self, n_grasps: usize) -> Vec<BandedObservation> {
        (0..self.observations.len())
            .map(|t| self.banded(t, n_grasps))
            .collect()
    }
}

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

/// Whether feature `d` of a shape with `k` grasps is grasp `g`'s own: its translation cosine
/// (`d = g`) or its rotation cosine (`d = k + g`).
fn is_own_feature(k: usize, g: usize, d: usize) -> bool {
    d == g || d == k + g
}

/// The model with each grasp's approach state emitting only its own grasp's two features (its
/// translation and rotation cosines by their rates as fitted) and the other grasps' features at
/// rate 0, the uniform density of undirected motion **(assumed)**. From afar the grasps of one
/// object lie in nearly one direction, so on an approach every one of them is nearly as well
/// aimed at as the target: rates fitted to every feature of the demonstrations read that
/// agreement as evidence, and an object whose grasps cluster in the direction of motion (a far
/// one, or one with many grasps) outscores the nearer object the motion is aimed at. The fine
/// phase's rows are kept as they are: there the directions to the other grasps are those of
/// the corrections, which the fine rates were fitted to.
pub fn own_grasp_approach(
    class: ShapeClass,
    model: &ShapeModel,
) -> Result<ShapeModel, IntentError> {
    let k = model.n_grasps();
    let hmm = model.hmm();
    let mut rates = hmm.emission().rates();
    for (g, row) in rates.iter_mut().take(k).enumerate() {
        for (d, rate) in row.iter_mut().enumerate() {
            if !is_own_feature(k, g, d) {
                *rate = 0.0;
            }
        }
    }
    let invalid = |error| IntentError::Model {
        class: class.name(),
        error,
    };
    let emission = super::BandedTruncatedExponential::new(&rates, k, hmm.emission().upper())
        .map_err(invalid)?;
    let hmm = super::Hmm::new(hmm.startprob(), &hmm.transmat(), emission).map_err(invalid)?;
    ShapeModel::from_hmm(class, model.grasps().to_vec(), model.fine_radius_mm(), hmm)
}

/// Whether every approach state of `model` emits only its own grasp's features
/// ([`own_grasp_approach`]): rate 0 on every other grasp's.
pub fn is_own_grasp_approach(model: &ShapeModel) -> bool {
    let k = model.n_grasps();
    model
        .hmm()
        .emission()
        .rates()
        .iter()
        .take(k)
        .enumerate()
        .all(|(g, row)| {
            row.iter()
                .enumerate()
                .all(|(d, &rate)| is_own_feature(k, g, d) || rate == 0.0)
        })
}

/// How a shape model is fitted to the demonstrations.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ShapeFit {
    /// From the labels alone ([`train_shape_model`]).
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
