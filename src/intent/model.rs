//! Model files: one HMM per shape class, with the features they were trained on.
//!
//! A model file is JSON (`*.json`):
//! ```json
//! {
//!   "format_version": 1,
//!   "features": {"map": "deviation", "min_translation_m": 5e-5, "min_rotation_deg": 0.05},
//!   "shapes": {
//!     "sphere": {
//!       "grasps": ["top", "side"],
//!       "startprob": [0.5, 0.5],
//!       "transmat": [[0.95, 0.05], [0.05, 0.95]],
//!       "rates": [[8.0, 1.0, 8.0, 1.0], [1.0, 8.0, 1.0, 8.0]]
//!     }
//!   },
//!   "provenance": {"sequences": 40, "ticks": 12000, "seed": 7}
//! }
//! ```
//! Per shape class: the grasp names (they must be the scene's grasp names of that class, in the
//! same order; one state per grasp), optionally `fine_radius_mm` (a grasp's state then emits by
//! a second set of rates, its fine phase, while the tool is within that distance of the grasp's
//! target, and by its approach rates elsewhere), the initial distribution, the transition
//! matrix, and per state and phase (row `p K + g`: grasp `g` in phase `p`, 0 the approach and 1
//! the fine phase; `K` rows without a fine radius) the truncated-exponential rate of each of the `2 K` feature dimensions (the `K`
//! translation features, then the `K` rotation features; [`crate::intent::features`]) on
//! `[0, upper]` of the feature map. The feature map and its noise thresholds are one setting
//! for the whole file, not per class: the recogniser compares objects of different classes,
//! which is only meaningful on the same features. `provenance` is free-form: what the models
//! were trained on; a model refined by Baum-Welch records it there as `"fit": {"method":
//! "baum-welch", "shapes": {class: {"iterations", "stopped_by_tol", "log_likelihoods"}}}`, and
//! a file without `fit` was fitted from labels ([`ModelBank::fit_method`]). Unknown keys are
//! errors.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::{
    BandedTruncatedExponential, FeatureConfig, FeatureMap, Hmm, IntentError, TruncatedExponential,
};
use crate::scene::{Scene, ShapeClass};

/// The model file format this program reads and writes.
pub const MODEL_FORMAT_VERSION: u64 = 1;

/// One shape class's model as written in a file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeModelFile {
    /// The grasp names, in grasp order.
    pub grasps: Vec<String>,
    /// With a value, each grasp has a second set of rates for the fine phase of a reach, used
    /// while the tool is within this distance of the grasp's target, mm: row `p K + g` of
    /// `rates` is grasp `g` in phase `p` (0 the approach, 1 the fine phase). Absent (and not
    /// written): one set of rates per grasp.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fine_radius_mm: Option<f64>,
    /// The initial distribution over grasps.
    pub startprob: Vec<f64>,
    /// The transition matrix.
    pub transmat: Vec<Vec<f64>>,
    /// Per phase and grasp (row `p K + g`), the rate of each of the `2 K` feature dimensions.
    pub rates: Vec<Vec<f64>>,
}

/// A model file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// [`MODEL_FORMAT_VERSION`].
    pub format_version: u64,
    /// The feature map and noise thresholds the models were trained on.
    pub features: FeatureConfig,
    /// One model per shape class.
    pub shapes: BTreeMap<ShapeClass, ShapeModelFile>,
    /// What the models were trained on (free-form).
    #[serde(default)]
    pub provenance: serde_json::Value,
    /// Goal inference's `beta` and `rho` fitted on the same demonstrations (`train
    /// --fit-goal-inference`); a study without a `[recognizer.goal]` table uses them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_inference: Option<super::GoalInferenceFit>,
}

/// One shape class's HMM over the `2 K` features: one state per grasp, emitting by the rates
/// of the phase the tool is in for that grasp on each tick. With a fine radius, a grasp's state
/// emits by its fine-phase rates while the tool is within the radius of the grasp's target and
/// by its approach rates elsewhere; without, by one set of rates.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeModel {
    grasps: Vec<String>,
    fine_radius_mm: Option<f64>,
    hmm: Hmm<BandedTruncatedExponential>,
}

impl ShapeModel {
    /// A model with one set of rates per grasp from its parts; the rates are on
    /// `[0, map.upper()]`.
    pub fn new(
        class: ShapeClass,
        grasps: Vec<String>,
        startprob: &[f64],
        transmat: &[Vec<f64>],
        rates: &[Vec<f64>],
        map: FeatureMap,
    ) -> Result<Self, IntentError> {
        Self::with_phases(class, grasps, None, startprob, transmat, rates, map)
    }

    /// A model with, given a fine radius (mm), a set of approach rates and a set of fine-phase
    /// rates per grasp (row `p K + g` of `rates`: grasp `g` in phase `p`), else one set.
    pub fn with_phases(
        class: ShapeClass,
        grasps: Vec<String>,
        fine_radius_mm: Option<f64>,
        startprob: &[f64],
        transmat: &[Vec<f64>],
        rates: &[Vec<f64>],
        map: FeatureMap,
    ) -> Result<Self, IntentError> {
        let model = |error| IntentError::Model {
            class: class.name(),
            error,
        };
        let k = grasps.len();
        let n_phases = 1 + usize::from(fine_radius_mm.is_some());
        if k == 0 || rates.len() != k * n_phases {
            return Err(IntentError::GraspCount {
                class: class.name(),
                rows: rates.len(),
                grasps: k,
                phases: n_phases,
            });
        }
        let emission = BandedTruncatedExponential::new(rates, k, map.upper()).map_err(model)?;
        let hmm = Hmm::new(startprob, transmat, emission).map_err(model)?;
        Self::from_hmm(class, grasps, fine_radius_mm, hmm)
    }

    /// A model from its grasp names, fine radius and an HMM of one state per grasp over the
    /// `2 K` features with one band per phase (as [`ShapeModel::with_phases`] checks them).
    pub fn from_hmm(
        class: ShapeClass,
        grasps: Vec<String>,
        fine_radius_mm: Option<f64>,
        hmm: Hmm<BandedTruncatedExponential>,
    ) -> Result<Self, IntentError> {
        let k = hmm.n_states();
        let bands = hmm.emission().n_bands();
        let n_phases = 1 + usize::from(fine_radius_mm.is_some());
        if grasps.len() != k || n_phases != bands {
            return Err(IntentError::GraspCount {
                class: class.name(),
                rows: k * bands,
                grasps: grasps.len(),
                phases: n_phases,
            });
        }
        if let Some(r) = fine_radius_mm {
            if !(r.is_finite() && r > 0.0) {
                return Err(IntentError::InvalidConfig {
                    field: "fine_radius_mm",
                    value: r,
                    expected: "a distance above 0 mm",
                });
            }
        }
        let dims = hmm.emission().n_dims();
        if dims != 2 * k {
            return Err(IntentError::Model {
                class: class.name(),
                error: super::HmmError::WrongLength {
                    at: super::Location::field("rates").child(0),
                    what: "entries (2 per grasp)",
                    expected: 2 * k,
                    got: dims,
                },
            });
        }
        Ok(Self {
            grasps,
            fine_radius_mm,
            hmm,
        })
    }

    /// The grasp names, in state order.
    pub fn grasps(&self) -> &[String] {
        &self.grasps
    }

    /// The number of grasps (states).
    pub fn n_grasps(&self) -> usize {
        self.grasps.len()
    }

    /// The fine phase's radius around each grasp's target, mm (none: one set of rates).
    pub fn fine_radius_mm(&self) -> Option<f64> {
        self.fine_radius_mm
    }

    /// The number of phases: 2 with a fine radius, else 1.
    pub fn n_phases(&self) -> usize {
        1 + usize::from(self.fine_radius_mm.is_some())
    }

    /// The HMM.
    pub fn hmm(&self) -> &Hmm<BandedTruncatedExponential> {
        &self.hmm
    }

    /// The HMM with plain truncated-exponential emissions, for a model without phases.
    pub fn plain_hmm(&self) -> Option<Hmm<TruncatedExponential>> {
        if self.n_phases() != 1 {
            return None;
        }
        Hmm::new(
            self.hmm.startprob(),
            &self.hmm.transmat(),
            self.hmm.emission().rows().clone(),
        )
        .ok()
    }

    fn to_file(&self) -> ShapeModelFile {
        ShapeModelFile {
            grasps: self.grasps.clone(),
            fine_radius_mm: self.fine_radius_mm,
            startprob: self.hmm.startprob().to_vec(),
            transmat: self.hmm.transmat(),
            rates: self.hmm.emission().rates(),
        }
    }
}

/// A checked set of per-shape models with their feature settings: what a model file holds.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelBank {
    features: FeatureConfig,
    shapes: BTreeMap<ShapeClass, ShapeModel>,
    provenance: serde_json::Value,
    goal_inference: Option<super::GoalInferenceFit>,
}

#[derive(Deserialize)]
struct VersionProbe {
    format_version: Option<u64>,
}

fn syntax(e: &serde_json::Error) -> IntentError {
    IntentError::ModelSyntax {
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    }
}

impl ModelBank {
    /// A bank from its models; every model's rates must be on the feature map's range.
    pub fn new(
        features: FeatureConfig,
        shapes: BTreeMap<ShapeClass, ShapeModel>,
        provenance: serde_json::Value,
    ) -> Result<Self, IntentError> {
        features.validate()?;
        for (class, m) in &shapes {
            let upper = m.hmm.emission().upper();
            if upper != features.map.upper() {
                return Err(IntentError::Model {
                    class: class.name(),
                    error: super::HmmError::InvalidParameter {
                        at: super::Location::field("upper"),
                        value: upper,
                        expected: "the feature map's upper end",
                    },
                });
            }
        }
        Ok(Self {
            features,
            shapes,
            provenance,
            goal_inference: None,
        })
    }

    /// The bank with goal inference's fitted settings recorded (checked).
    pub fn with_goal_fit(mut self, fit: super::GoalInferenceFit) -> Result<Self, IntentError> {
        fit.config.validate()?;
        self.goal_inference = Some(fit);
        Ok(self)
    }

    /// Goal inference's fit, if the model file has one.
    pub fn goal_fit(&self) -> Option<&super::GoalInferenceFit> {
        self.goal_inference.as_ref()
    }

    /// A bank from a model file's contents, checked (format version first).
    pub fn from_file(file: ModelFile) -> Result<Self, IntentError> {
        if file.format_version != MODEL_FORMAT_VERSION {
            return Err(IntentError::FormatVersion {
                found: file.format_version,
                expected: MODEL_FORMAT_VERSION,
            });
        }
        let mut shapes = BTreeMap::new();
        for (class, m) in file.shapes {
            let model = ShapeModel::with_phases(
                class,
                m.grasps,
                m.fine_radius_mm,
                &m.startprob,
                &m.transmat,
                &m.rates,
                file.features.map,
            )?;
            shapes.insert(class, model);
        }
        let bank = Self::new(file.features, shapes, file.provenance)?;
        match file.goal_inference {
            Some(fit) => bank.with_goal_fit(fit),
            None => Ok(bank),
        }
    }

    /// Reads a model file's JSON text. A file of another format version is rejected before
    /// anything else in it is read.
    pub fn from_json_str(text: &str) -> Result<Self, IntentError> {
        let probe: VersionProbe = serde_json::from_str(text).map_err(|e| syntax(&e))?;
        if let Some(found) = probe.format_version {
            if found != MODEL_FORMAT_VERSION {
                return Err(IntentError::FormatVersion {
                    found,
                    expected: MODEL_FORMAT_VERSION,
                });
            }
        }
        let file: ModelFile = serde_json::from_str(text).map_err(|e| syntax(&e))?;
        Self::from_file(file)
    }

    /// Reads a model file and checks it against a scene ([`ModelBank::check_scene`]).
    pub fn from_json_str_for_scene(text: &str, scene: &Scene) -> Result<Self, IntentError> {
        let bank = Self::from_json_str(text)?;
        bank.check_scene(scene)?;
        Ok(bank)
    }

    /// The file contents.
    pub fn to_file(&self) -> ModelFile {
        ModelFile {
            format_version: MODEL_FORMAT_VERSION,
            features: self.features,
            shapes: self.shapes.iter().map(|(c, m)| (*c, m.to_file())).collect(),
            provenance: self.provenance.clone(),
            goal_inference: self.goal_inference,
        }
    }

    /// The model file's JSON text (pretty-printed, ending in a newline).
    pub fn to_json_string(&self) -> String {
        let mut s = serde_json::to_string_pretty(&self.to_file()).unwrap_or_default();
        s.push('\n');
        s
    }

    /// The feature settings.
    pub fn features(&self) -> &FeatureConfig {
        &self.features
    }

    /// The model of a shape class, if the bank has one.
    pub fn shape(&self, class: ShapeClass) -> Option<&ShapeModel> {
        self.shapes.get(&class)
    }

    /// The shape classes the bank has models for.
    pub fn classes(&self) -> Vec<ShapeClass> {
        self.shapes.keys().copied().collect()
    }

    /// What the models were trained on.
    pub fn provenance(&self) -> &serde_json::Value {
        &self.provenance
    }

    /// Which fit made the models: the provenance's `fit.method` (`baum-welch`), or `labels`
    /// for a file that records no fit (every file from before Baum-Welch training, and every
    /// label fit since, which keeps label-trained files what their command makes).
    pub fn fit_method(&self) -> &str {
        self.provenance
            .get("fit")
            .and_then(|f| f.get("method"))
            .and_then(serde_json::Value::as_str)
            .unwrap_or("labels")
    }

    /// Checks that every object of the scene has a model of its shape class whose grasp names
    /// are the object's, in order.
    pub fn check_scene(&self, scene: &Scene) -> Result<(), IntentError> {
        for o in &scene.objects {
            let class = o.shape.class();
            let Some(m) = self.shapes.get(&class) else {
                return Err(IntentError::MissingModel {
                    object: o.id.clone(),
                    class: class.name(),
                    available: self.shapes.keys().map(ShapeClass::name).collect(),
                });
            };
            let names: Vec<String> = o.grasps.iter().map(|g| g.name.clone()).collect();
            if names != m.grasps {
                return Err(IntentError::GraspMismatch {
                    class: class.name(),
                    object: o.id.clone(),
                    model: m.grasps.clone(),
                    scene: names,
                });
            }
        }
        Ok(())
    }
}
