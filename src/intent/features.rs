//! Observations for intention recognition (SPEC section 7): how well each tick's slave increment
//! points at every grasp of every object.
//!
//! For every scene target (object, grasp) the **reference vectors** are the unit translation
//! direction from the tool position to the grasp's preshape position and the unit rotation
//! vector from the tool orientation to the preshape's (Eqs. 11-13, with the 180-degree case
//! handled: [`desired_directions`]). Each tick gives, per target, the cosine between the
//! increment's translation and the reference translation, and between the increment's rotation
//! vector and the reference rotation ([`Cosines`]). Both the increment and the tool pose are in
//! the arm's base frame.
//!
//! An object with `K` grasps observes `2 K` values per tick, laid out as the `K` translation
//! features (grasp order) followed by the `K` rotation features, each the cosine through the
//! [`FeatureMap`]:
//! - [`FeatureMap::Deviation`] (default **(assumed)**): `1 - c` in `[0, 2]`, 0 when the motion
//!   points straight at the grasp;
//! - [`FeatureMap::AbsCos`]: the lab prototype's `|c|` in `[0, 1]`.
//!
//! **Missing channels (assumed).** A channel (translation or rotation) whose increment is below
//! its noise threshold that tick ([`FeatureConfig::min_translation_m`],
//! [`FeatureConfig::min_rotation_deg`]) carries no direction: its cosines are NaN, which the
//! per-dimension emission models read as missing (contributing nothing). A reference vector that
//! does not exist (the tool already at the grasp position, or orientation) makes that one
//! cosine missing too. Non-finite inputs make the whole tick missing.

use std::ops::Range;

use serde::{Deserialize, Serialize};

use nalgebra::{Unit, Vector3};

use super::IntentError;
use crate::kinematics::{desired_directions, rotation_increment, Pose, Twist, AT_GOAL};
use crate::scene::Target;

/// How a cosine becomes an observation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FeatureMap {
    /// `1 - c`, in `[0, 2]` (the default **(assumed)**).
    #[default]
    Deviation,
    /// `|c|`, in `[0, 1]` (the lab prototype's `|u . r_g|`).
    AbsCos,
}

impl FeatureMap {
    /// The name used in files: `deviation`, `abs-cos`.
    pub fn name(&self) -> &'static str {
        match self {
            FeatureMap::Deviation => "deviation",
            FeatureMap::AbsCos => "abs-cos",
        }
    }

    /// The map of a name used in files.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "deviation" => Some(FeatureMap::Deviation),
            "abs-cos" => Some(FeatureMap::AbsCos),
            _ => None,
        }
    }

    /// The feature of cosine `c` (NaN stays NaN: missing).
    #[inline]
    pub fn apply(&self, c: f64) -> f64 {
        match self {
            FeatureMap::Deviation => 1.0 - c,
            FeatureMap::AbsCos => c.abs(),
        }
    }

    /// The upper end of the feature's range (its lower end is 0): 2 for `deviation`, 1 for
    /// `abs-cos`. The truncated exponentials modelling the feature live on `[0, upper]`.
    pub fn upper(&self) -> f64 {
        match self {
            FeatureMap::Deviation => 2.0,
            FeatureMap::AbsCos => 1.0,
        }
    }

    /// The log-density of one feature under the null model of **undirected motion**: for a
    /// direction uniform on the sphere, the cosine with any fixed unit vector in 3-D is uniform
    /// on `[-1, 1]` (Archimedes), so `1 - c` is uniform on `[0, 2]` (log density `-ln 2`) and
    /// `|c|` uniform on `[0, 1]` (log density 0). Either way it is `-ln upper`.
    pub fn null_log_density(&self) -> f64 {
        -self.upper().ln()
    }
}

/// The feature settings: the map and the noise thresholds below which a channel is missing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FeatureConfig {
    /// The feature map (`deviation` or `abs-cos`).
    pub map: FeatureMap,
    /// A translation increment shorter than this (m per tick) is missing. Default `5e-5` (0.05
    /// mm per tick, 5 mm/s at 100 Hz) **(assumed)**: above the tremor's tenths of a millimetre
    /// spread over a 10 ms tick, below a slow deliberate fine-positioning motion.
    pub min_translation_m: f64,
    /// A rotation increment smaller than this (degrees per tick) is missing. Default 0.05
    /// degrees per tick (5 deg/s at 100 Hz) **(assumed)**.
    pub min_rotation_deg: f64,
    /// For the HMM (and its training): a target nearer than this, mm, has no translation
    /// reference, so its translation feature is missing. Near a grasp the direction to it is
    /// set by the last millimetres of error, which the operator sees only through its
    /// perceptual noise (about 1 mm): the cosine is noise there, and an HMM that scored it
    /// would drift to a neighbour while the hand settles. Maximum projection keeps every
    /// cosine (the excerpt's baseline). 0 turns it off.
    pub min_reference_mm: f64,
    /// The same for the rotation reference: a target whose orientation is nearer than this,
    /// degrees, has its rotation feature missing for the HMM.
    pub min_reference_deg: f64,
}

/// [`FeatureConfig::min_reference_mm`]'s default **(assumed)**.
pub const DEFAULT_MIN_REFERENCE_MM: f64 = 20.0;
/// [`FeatureConfig::min_reference_deg`]'s default **(assumed)**.
pub const DEFAULT_MIN_REFERENCE_DEG: f64 = 5.0;

impl Default for FeatureConfig {
    fn default() -> Self {
        Self {
            map: FeatureMap::Deviation,
            min_translation_m: 5e-5,
            min_rotation_deg: 0.05,
            min_reference_mm: DEFAULT_MIN_REFERENCE_MM,
            min_reference_deg: DEFAULT_MIN_REFERENCE_DEG,
        }
    }
}

impl FeatureConfig {
    /// Checks that both thresholds are finite and not negative.
    pub fn validate(&self) -> Result<(), IntentError> {
        for (field, value) in [
            ("min_translation_m", self.min_translation_m),
            ("min_rotation_deg", self.min_rotation_deg),
            ("min_reference_mm", self.min_reference_mm),
            ("min_reference_deg", self.min_reference_deg),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(IntentError::InvalidConfig {
                    field,
                    value,
                    expected: "a finite threshold, zero or above",
                });
            }
        }
        Ok(())
    }
}

/// One tick's cosines, one per scene target (object then grasp order); NaN where missing.
#[derive(Debug, Clone, PartialEq)]
pub struct Cosines {
    /// Cosine between the increment's translation and each target's reference translation.
    pub translation: Vec<f64>,
    /// Cosine between the increment's rotation vector and each target's reference rotation.
    pub rotation: Vec<f64>,
}

impl Cosines {
    /// All missing, for `n_targets` targets.
    pub fn missing(n_targets: usize) -> Self {
        Self {
            translation: vec![f64::NAN; n_targets],
            rotation: vec![f64::NAN; n_targets],
        }
    }

    /// The number of targets.
    pub fn len(&self) -> usize {
        self.translation.len()
    }

    /// Whether there are no targets.
    pub fn is_empty(&self) -> bool {
        self.translation.is_empty()
    }

    /// Whether any cosine is present this tick.
    pub fn any_present(&self) -> bool {
        self.translation
            .iter()
            .chain(&self.rotation)
            .any(|c| !c.is_nan())
    }
}

/// The angle between two orientations from the norm `sin_angle` of Eqs. 11-13's rotation
/// increment between them (`sin θ`) and the trace of `R_a^T R_b` (`1 + 2 cos θ`): the angle of
/// [`crate::kinematics::orientation_error_rad`] without its matrix product.
fn angle_from_increment_rad(a: &Pose, b: &Pose, sin_angle: f64) -> f64 {
    let (ra, rb) = (a.rotation.matrix(), b.rotation.matrix());
    let trace = (0..3).map(|c| ra.column(c).dot(&rb.column(c))).sum::<f64>();
    sin_angle.atan2(((trace - 1.0) * 0.5).clamp(-1.0, 1.0))
}

/// What every recogniser observes in one tick, computed once by
/// [`FeatureExtractor::observe`]: the tool pose and the slave increment (arm base frame), and
/// for every scene target (object then grasp order) its reference vectors, cosines, distance
/// and angle.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// The tool pose, arm base frame.
    pub tool: Pose,
    /// The slave increment `V_s = [v; w]`, arm base frame, m and rad per tick.
    pub increment: Twist,
    /// Per target: the cosines of the increment's channels with the reference vectors (NaN
    /// where missing).
    pub cosines: Cosines,
    /// Per target: the unit direction from the tool position to the preshape's (`None` at it).
    pub translation_reference: Vec<Option<Unit<Vector3<f64>>>>,
    /// Per target: the unit rotation vector from the tool orientation to the preshape's
    /// (Eqs. 11-13; `None` when aligned).
    pub rotation_reference: Vec<Option<Unit<Vector3<f64>>>>,
    /// Per target: the distance from the tool position to the preshape's, m.
    pub distance_m: Vec<f64>,
    /// Per target: the angle from the tool orientation to the preshape's, rad.
    pub angle_rad: Vec<f64>,
}

impl Observation {
    /// Nothing observed, for `n_targets` targets: cosines, distances and angles NaN.
    pub fn missing(n_targets: usize) -> Self {
        Self {
            tool: Pose::identity(),
            increment: Twist::zeros(),
            cosines: Cosines::missing(n_targets),
            translation_reference: vec![None; n_targets],
            rotation_reference: vec![None; n_targets],
            distance_m: vec![f64::NAN; n_targets],
            angle_rad: vec![f64::NAN; n_targets],
        }
    }

    /// An observation of these cosines alone (scripted inputs): the increment, distances,
    /// angles and reference vectors unknown (NaN, none).
    pub fn from_cosines(cosines: Cosines) -> Self {
        let mut o = Self::missing(cosines.len());
        o.cosines = cosines;
        o.increment = Twist::from_element(f64::NAN);
        o
    }

    /// The number of targets.
    pub fn len(&self) -> usize {
        self.cosines.len()
    }

    /// Whether there are no targets.
    pub fn is_empty(&self) -> bool {
        self.cosines.is_empty()
    }

    fn resize(&mut self, n: usize) {
        self.cosines.translation.resize(n, f64::NAN);
        self.cosines.rotation.resize(n, f64::NAN);
        self.translation_reference.resize(n, None);
        self.rotation_reference.resize(n, None);
        self.distance_m.resize(n, f64::NAN);
        self.angle_rad.resize(n, f64::NAN);
    }
}

/// How a scene's targets group into objects (grasps numbered from 0 within each), with the
/// feature settings: all a recogniser needs of the targets besides the tick's [`Observation`].
/// It holds no target's pose, so nothing in it goes stale when an object is knocked.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetLayout {
    config: FeatureConfig,
    objects: Vec<Range<usize>>,
    n_targets: usize,
}

impl TargetLayout {
    /// The layout of a scene's targets ([`crate::scene::Scene::targets`]): grouped by object,
    /// grasps numbered from 0 within each.
    pub fn new(config: FeatureConfig, targets: &[Target]) -> Result<Self, IntentError> {
        config.validate()?;
        if targets.is_empty() {
            return Err(IntentError::NoTargets);
        }
        let mut objects: Vec<Range<usize>> = Vec::new();
        for (index, t) in targets.iter().enumerate() {
            let n = objects.len();
            let next_grasp = objects.last().map_or(0, |r| r.len());
            let in_order = if n > 0 && t.object == n - 1 && t.grasp == next_grasp {
                if let Some(r) = objects.last_mut() {
                    r.end = index + 1;
                }
                true
            } else if t.object == n && t.grasp == 0 {
                objects.push(index..index + 1);
                true
            } else {
                false
            };
            if !in_order {
                return Err(IntentError::TargetOrder {
                    index,
                    label: t.label.clone(),
                });
            }
        }
        Ok(Self {
            config,
            objects,
            n_targets: targets.len(),
        })
    }

    /// The settings.
    pub fn config(&self) -> &FeatureConfig {
        &self.config
    }

    /// The number of objects.
    pub fn n_objects(&self) -> usize {
        self.objects.len()
    }

    /// The number of targets (all grasps of all objects).
    pub fn n_targets(&self) -> usize {
        self.n_targets
    }

    /// The targets of object `object` as indices into the target list (empty if unknown).
    pub fn object_targets(&self, object: usize) -> Range<usize> {
        self.objects.get(object).cloned().unwrap_or(0..0)
    }

    /// Object `object`'s features from a tick's cosines, written into `out` (resized to
    /// `2 K`): the `K` mapped translation cosines, then the `K` mapped rotation cosines, NaN
    /// where missing. Returns the number of present values.
    pub fn object_features(&self, cosines: &Cosines, object: usize, out: &mut Vec<f64>) -> usize {
        let range = self.object_targets(object);
        out.clear();
        let map = self.config.map;
        let (t, r) = (
            cosines.translation.get(range.clone()).unwrap_or(&[]),
            cosines.rotation.get(range).unwrap_or(&[]),
        );
        out.extend(t.iter().chain(r).map(|&c| map.apply(c)));
        out.iter().filter(|x| !x.is_nan()).count()
    }

    /// The (object, grasp) of the target at `position` in the target list, if there is one.
    pub fn target_index(&self, position: usize) -> Option<super::TargetIndex> {
        (0..self.n_objects()).find_map(|o| {
            let r = self.object_targets(o);
            r.contains(&position).then(|| super::TargetIndex {
                object: o,
                grasp: position - r.start,
            })
        })
    }

    /// The phase of the reach the tool is in for each of object `object`'s grasps, written into
    /// `out` (one per grasp): 1 (fine) while the tool is within `fine_radius_mm` of the grasp's
    /// target, 0 (approach) elsewhere, where the distance is not known, or with no fine radius.
    pub fn object_phases(
        &self,
        observation: &Observation,
        object: usize,
        fine_radius_mm: Option<f64>,
        out: &mut Vec<usize>,
    ) {
        let near_m = fine_radius_mm.map_or(f64::NEG_INFINITY, |r| r * 1e-3);
        out.clear();
        out.extend(self.object_targets(object).map(|i| {
            let d = observation.distance_m.get(i).copied().unwrap_or(f64::NAN);
            usize::from(d < near_m)
        }));
    }

    /// Object `object`'s features as the HMM observes them: [`FeatureExtractor::object_features`]
    /// with a target's translation feature missing while the tool is within
    /// [`FeatureConfig::min_reference_mm`] of it, and its rotation feature missing while within
    /// [`FeatureConfig::min_reference_deg`] of its orientation (a distance or angle not known,
    /// as in a scripted observation, leaves the feature as it is). Returns the number of present
    /// values.
    pub fn hmm_object_features(
        &self,
        observation: &Observation,
        object: usize,
        out: &mut Vec<f64>,
    ) -> usize {
        let range = self.object_targets(object);
        let k = range.len();
        let mut present = self.object_features(&observation.cosines, object, out);
        let near_m = self.config.min_reference_mm * 1e-3;
        let near_rad = self.config.min_reference_deg.to_radians();
        for (g, i) in range.enumerate() {
            let d = observation.distance_m.get(i).copied().unwrap_or(f64::NAN);
            let a = observation.angle_rad.get(i).copied().unwrap_or(f64::NAN);
            for (slot, near) in [(g, d < near_m), (k + g, a < near_rad)] {
                if near && out.get(slot).is_some_and(|x| !x.is_nan()) {
                    out[slot] = f64::NAN;
                    present -= 1;
                }
            }
        }
        present
    }
}

/// A [`TargetLayout`] with the targets' preshapes where the scene placed them (arm base frame):
/// what turns a tick's tool pose and increment into the [`Observation`] every recogniser reads.
/// It reads as its layout too ([`std::ops::Deref`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureExtractor {
    layout: TargetLayout,
    min_rotation_rad: f64,
    targets: Vec<Pose>,
}

impl FeatureExtractor {
    /// An extractor for the targets of a scene ([`crate::scene::Scene::targets`]): grouped by
    /// object, grasps numbered from 0 within each.
    pub fn new(config: FeatureConfig, targets: &[Target]) -> Result<Self, IntentError> {
        Ok(Self {
            layout: TargetLayout::new(config, targets)?,
            min_rotation_rad: config.min_rotation_deg.to_radians(),
            targets: targets.iter().map(|t| t.pose_arm).collect(),
        })
    }

    /// How its targets group into objects.
    pub fn layout(&self) -> &TargetLayout {
        &self.layout
    }

    /// What the recognisers observe this tick, written into `out` (resized to the number of
    /// targets): `increment` is the slave increment `[v; w]` and `tool` the tool pose, both in
    /// the arm's base frame. Every target's reference vectors, distance and angle are filled
    /// whatever the increment; its cosines only for the channels above their noise thresholds.
    pub fn observe(&self, tool: &Pose, increment: &Twist, out: &mut Observation) {
        self.observe_poses(tool, increment, self.targets.iter(), out);
    }

    /// [`FeatureExtractor::observe`] towards `targets` where they stand now (a knocked object's
    /// grasps moved with it; the same targets, in the same order, as the extractor was made
    /// for), rather than where the scene placed them.
    pub fn observe_at(
        &self,
        tool: &Pose,
        increment: &Twist,
        targets: &[Target],
        out: &mut Observation,
    ) {
        self.observe_poses(tool, increment, targets.iter().map(|t| &t.pose_arm), out);
    }

    fn observe_poses<'p>(
        &self,
        tool: &Pose,
        increment: &Twist,
        targets: impl ExactSizeIterator<Item = &'p Pose>,
        out: &mut Observation,
    ) {
        let n = targets.len();
        out.resize(n);
        out.tool = *tool;
        out.increment = *increment;
        let v = increment.fixed_rows::<3>(0).into_owned();
        let w = increment.fixed_rows::<3>(3).into_owned();
        let (vn, wn) = (v.norm(), w.norm());
        let finite = tool.is_finite() && vn.is_finite() && wn.is_finite();
        // `>=` and `> 0` so that a zero threshold still leaves a zero increment missing.
        let has_v = finite && vn >= self.layout.config.min_translation_m && vn > 0.0;
        let has_w = finite && wn >= self.min_rotation_rad && wn > 0.0;
        for (i, pose) in targets.enumerate() {
            let d = pose.translation - tool.translation;
            let dist = d.norm();
            out.distance_m[i] = dist;
            out.translation_reference[i] = (dist > AT_GOAL).then(|| Unit::new_unchecked(d / dist));
            // Eqs. 11-13's vector is the direction whenever it is clearly non-zero; near zero
            // (aligned, or turned 180 degrees) `desired_directions` decides.
            let r = rotation_increment(tool, pose);
            let rn = r.norm();
            out.angle_rad[i] = angle_from_increment_rad(tool, pose, rn);
            let k = if rn > 1e-6 {
                Some(Unit::new_unchecked(r / rn))
            } else {
                desired_directions(tool, pose).rotation
            };
            out.rotation_reference[i] = k;
            let (mut tc, mut rc) = (f64::NAN, f64::NAN);
            if has_v && dist > AT_GOAL {
                tc = (v.dot(&d) / (vn * dist)).clamp(-1.0, 1.0);
            }
            if has_w {
                if let Some(k) = k {
                    rc = (w.dot(&k) / wn).clamp(-1.0, 1.0);
                }
            }
            out.cosines.translation[i] = tc;
            out.cosines.rotation[i] = rc;
        }
    }

    /// [`FeatureExtractor::observe`] into a new [`Observation`].
    pub fn observation_of(&self, tool: &Pose, increment: &Twist) -> Observation {
        let mut out = Observation::missing(self.targets.len());
        self.observe(tool, increment, &mut out);
        out
    }
}

impl std::ops::Deref for FeatureExtractor {
    type Target = TargetLayout;
    fn deref(&self) -> &TargetLayout {
        &self.layout
    }
}
