//! One labelled demonstration: a sequence heading for one grasp, with its per-tick features and
//! phases.

use crate::intent::BandedObservation;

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
