//! Every recogniser a trial runs, listed once: each runs in every trial on the same motion, and
//! answers are kept in [`RecognizerKind::ALL`] order.

use super::{
    GoalInference, GoalInferenceConfig, HmmRecognizer, HmmRecognizerConfig, IntentError,
    MaxProjection, ModelBank, Recognizer,
};
use crate::scene::Scene;

/// The recognisers' settings, as a study's `[recognizer]` tables give them (every field
/// optional; the feature noise thresholds are the model file's, shared with training).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RecognizerSettings {
    /// `[recognizer.hmm]`.
    pub hmm: HmmRecognizerConfig,
    /// `[recognizer.goal]`: the goal-inference recogniser's settings; none: the model file's
    /// fit (`train --fit-goal-inference`), or the defaults without one. A table replaces the
    /// fit whole: the fields it leaves out take the defaults.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal: Option<GoalInferenceConfig>,
}

impl RecognizerSettings {
    /// Checks every recogniser's settings.
    pub fn validate(&self) -> Result<(), IntentError> {
        self.hmm.validate()?;
        match &self.goal {
            Some(g) => g.validate(),
            None => Ok(()),
        }
    }

    /// The goal-inference settings trials with `bank` run: the study's table, else the bank's
    /// fit, else the defaults.
    pub fn goal_for(&self, bank: &ModelBank) -> GoalInferenceConfig {
        self.goal
            .or_else(|| bank.goal_fit().map(|f| f.config))
            .unwrap_or_default()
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
    /// Bayesian goal inference (SPEC section 7b).
    Goal,
}

impl RecognizerKind {
    /// Every recogniser, in the order a trial keeps their answers.
    pub const ALL: [RecognizerKind; 3] = [
        RecognizerKind::Hmm,
        RecognizerKind::MaxProjection,
        RecognizerKind::Goal,
    ];

    /// How many there are.
    pub const COUNT: usize = RecognizerKind::ALL.len();

    /// Its position in [`RecognizerKind::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The name used in files (`hmm`, `max-projection`, `goal`).
    pub fn name(self) -> &'static str {
        match self {
            RecognizerKind::Hmm => "hmm",
            RecognizerKind::MaxProjection => "max-projection",
            RecognizerKind::Goal => "goal",
        }
    }

    /// The prefix of its columns in results files (`hmm`, `max_projection`, `goal`).
    pub fn column_prefix(self) -> &'static str {
        match self {
            RecognizerKind::Hmm => "hmm",
            RecognizerKind::MaxProjection => "max_projection",
            RecognizerKind::Goal => "goal",
        }
    }

    /// Its name as an adjective in prose (`HMM`, `maximum-projection`, `goal-inference`).
    pub fn adjective(self) -> &'static str {
        match self {
            RecognizerKind::Hmm => "HMM",
            RecognizerKind::MaxProjection => "maximum-projection",
            RecognizerKind::Goal => "goal-inference",
        }
    }

    /// Its abbreviation in tables (`HMM`, `MP`, `GI`).
    pub fn abbreviation(self) -> &'static str {
        match self {
            RecognizerKind::Hmm => "HMM",
            RecognizerKind::MaxProjection => "MP",
            RecognizerKind::Goal => "GI",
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
            RecognizerKind::Goal => Box::new(GoalInference::new(
                *bank.features(),
                scene,
                settings.goal_for(bank),
            )?),
        })
    }
}

impl std::str::FromStr for RecognizerKind {
    type Err = crate::toml_error::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        crate::toml_error::UnknownName::find(
            &RecognizerKind::ALL,
            RecognizerKind::name,
            s,
            "recogniser",
            "hmm, max-projection, goal",
        )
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
