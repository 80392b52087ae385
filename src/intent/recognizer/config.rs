//! The HMM recogniser's settings: its memory, how it compares objects and when it is confident.

use serde::{Deserialize, Serialize};

use crate::intent::{IntentError, Memory};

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
    /// ([`crate::intent::OnlineForward::update_weighted_log_emissions`]). The direction of a small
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
