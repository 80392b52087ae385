//! Every recogniser a trial runs, listed once: each runs in every trial on the same motion, and
//! answers are kept in [`RecognizerKind::ALL`] order.

use super::{
    HmmRecognizer, HmmRecognizerConfig, IntentError, MaxProjection, ModelBank, Recognizer,
};
use crate::scene::Scene;

/// The recognisers' settings, as a study's `[recognizer]` tables give them (every field
/// optional; the feature noise thresholds are the model file's, shared with training).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RecognizerSettings {
    /// `[recognizer.hmm]`.
    pub hmm: HmmRecognizerConfig,
    /// `[recognizer.goal]`: the goal-inference recogniser's settings.
    pub goal: super::GoalInferenceConfig,
}

impl RecognizerSettings {
    /// Checks every recogniser's settings.
    pub fn validate(&self) -> Result<(), IntentError> {
        self.hmm.validate()?;
        self.goal.validate()
    }
}

/// A recogniser of the trial.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum RecognizerKind {
    /// The per-shape HMM bank (SPEC section 7).
    Hmm,
    /// The maximum-projection baseline (SPEC section 8).
    MaxProjection,
}

impl RecognizerKind {
    /// Every recogniser, in the order a trial keeps their answers.
    pub const ALL: [RecognizerKind; 2] = [RecognizerKind::Hmm, RecognizerKind::MaxProjection];

    /// Its position in [`RecognizerKind::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The name used in files (`hmm`, `max-projection`).
    pub fn name(self) -> &'static str {
        match self {
            RecognizerKind::Hmm => "hmm",
            RecognizerKind::MaxProjection => "max-projection",
        }
    }

    /// A new recogniser of this kind for `scene`, with the model bank's models and feature
    /// thresholds and `settings`.
    pub fn build(
        self,
        bank: &ModelBank,
        scene: &Scene,
        settings: &RecognizerSettings,
    ) -> Result<Box<dyn Recognizer + Send>, IntentError> {
        Ok(match self {
            RecognizerKind::Hmm => Box::new(HmmRecognizer::new(bank, scene, settings.hmm)?),
            RecognizerKind::MaxProjection => Box::new(MaxProjection::new(*bank.features(), scene)?),
        })
    }
}

/// Every recogniser of [`RecognizerKind::ALL`] for `scene`, in that order, with `settings`.
pub fn build_recognizers(
    bank: &ModelBank,
    scene: &Scene,
    settings: &RecognizerSettings,
) -> Result<Vec<Box<dyn Recognizer + Send>>, IntentError> {
    RecognizerKind::ALL
        .iter()
        .map(|k| k.build(bank, scene, settings))
        .collect()
}
