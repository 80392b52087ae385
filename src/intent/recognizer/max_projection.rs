//! The maximum-projection baseline: per tick, the argmax over targets of translation cosine +
//! rotation cosine; no memory.

use super::{check_observation, Recognition, Recognizer};
use crate::intent::{Cosines, FeatureConfig, IntentError, Observation, TargetLayout};
use crate::scene::Scene;

/// The maximum-projection baseline: per tick, the argmax over targets of translation cosine +
/// rotation cosine; no memory.
#[derive(Debug, Clone)]
pub struct MaxProjection {
    layout: TargetLayout,
    out: Recognition,
}

impl MaxProjection {
    /// The baseline for `scene`'s targets with the given noise thresholds (the map is unused).
    pub fn new(features: FeatureConfig, scene: &Scene) -> Result<Self, IntentError> {
        let layout = TargetLayout::new(features, &scene.targets())?;
        let n = layout.n_targets();
        Ok(Self {
            layout,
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
        self.out.target = position.and_then(|p| self.layout.target_index(p));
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

    fn observe(&mut self, observation: &Observation) -> Result<&Recognition, IntentError> {
        check_observation(self.name(), self.layout.n_targets(), observation)?;
        self.step(&observation.cosines);
        Ok(&self.out)
    }

    fn recognition(&self) -> &Recognition {
        &self.out
    }
}
