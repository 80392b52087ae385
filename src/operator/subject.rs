//! Subject profiles: the parameters of one simulated person at the master (`subjects/*.toml`).
//!
//! A profile is TOML with the sections `[perception]`, `[planning]`, `[mapping]`, `[motor]`,
//! `[clutch]` and `[task]`; every key has a default ([`SubjectProfile::default`], printed with
//! comments as [`DEFAULT_SUBJECT_TOML`]). Unknown keys and out-of-range values are errors
//! naming the line and the field.

use serde::{Deserialize, Serialize};

use crate::toml_error::{field_line, TomlError};

/// Whether the subject is practised with the master (a label; the numbers decide the behaviour).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Skill {
    /// Practised: an exact internal model of the mapping, fast, overlapping phases.
    #[default]
    Skilled,
    /// New to the device: a wrong internal model, slower, one thing at a time.
    Unskilled,
    /// A recorded person replayed (`intent-teleop replay`): no subject file says it.
    #[serde(skip_deserializing)]
    Recorded,
}

impl std::fmt::Display for Skill {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Skill {
    type Err = crate::toml_error::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "skilled" => Ok(Skill::Skilled),
            "unskilled" => Ok(Skill::Unskilled),
            "recorded" => Ok(Skill::Recorded),
            _ => Err(crate::toml_error::UnknownName {
                what: "skill",
                given: s.to_string(),
                known: "skilled, unskilled, recorded",
            }),
        }
    }
}

impl Skill {
    /// Both skill levels of simulated people, in the order results list them.
    pub const ALL: [Skill; 2] = [Skill::Skilled, Skill::Unskilled];

    /// Every label a trial's person has, in the order results list them: the simulated
    /// people's skills, then recorded people.
    pub const LABELS: [Skill; 3] = [Skill::Skilled, Skill::Unskilled, Skill::Recorded];

    /// The name used in files (`skilled`, `unskilled`).
    pub fn name(self) -> &'static str {
        match self {
            Skill::Skilled => "skilled",
            Skill::Unskilled => "unskilled",
            Skill::Recorded => "recorded",
        }
    }
}

/// What the subject sees, and how late.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Perception {
    /// Visual reaction delay: the subject acts on the tool pose this long ago, s (0.1 to 0.25).
    pub reaction_time_s: f64,
    /// Standard deviation of the error in the seen tool position, per axis, mm.
    pub position_noise_mm: f64,
    /// Standard deviation of the error in the seen tool orientation, per axis, degrees.
    pub orientation_noise_deg: f64,
    /// Correlation time of the perceptual error (a slowly wandering misjudgement), s.
    pub noise_time_constant_s: f64,
}

impl Default for Perception {
    fn default() -> Self {
        Self {
            reaction_time_s: 0.15,
            position_noise_mm: 1.0,
            orientation_noise_deg: 0.8,
            noise_time_constant_s: 0.3,
        }
    }
}

/// How the subject plans submovements.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Planning {
    /// Fitts-like duration `T = a + b log2(1 + A / W)`: the intercept `a`, s.
    pub fitts_intercept_s: f64,
    /// The slope `b`, s per bit (A: the stylus amplitude, W: the tolerance at the stylus).
    pub fitts_slope_s_per_bit: f64,
    /// Seen distance to the target above which the subject is in the coarse approach, mm.
    pub coarse_radius_mm: f64,
    /// Fraction of the seen error a submovement aims to remove in the channel it attends to.
    pub aim_fraction: f64,
    /// How much the secondary channel moves along with the attended one in fine positioning
    /// and fine orienting, 0 (one at a time) to 1 (both together). (In the coarse approach
    /// both channels move together.)
    pub overlap: f64,
    /// Largest stylus rotation in one submovement (the wrist's comfortable range), degrees.
    pub max_rotation_deg: f64,
    /// Re-plan early when the seen tool departs from the expected path by this fraction of
    /// the planned displacement (plus the floors below).
    pub replan_deviation: f64,
    /// Translation floor of the departure that triggers re-planning, mm.
    pub replan_floor_mm: f64,
    /// Rotation floor of the departure that triggers re-planning, degrees.
    pub replan_floor_deg: f64,
    /// Extra pause after a submovement ends, on top of waiting one reaction time to see its
    /// result, s.
    pub dwell_s: f64,
    /// The preshape's standoff: the reach goes first to this far short of the grasp along its
    /// approach direction, with the grasp's orientation, and then in along it, mm.
    pub approach_standoff_mm: f64,
    /// How far the tool is kept from the objects it does not reach for (going over them, and
    /// above the table's top while it does), mm (the open gripper's half span and a margin).
    pub clearance_mm: f64,
    /// A submovement that moves the seen tool less than this fraction of what it aimed for has
    /// stalled (a locked arm, a contact); after two in a row the subject backs off and changes
    /// the order of its corrections.
    pub stall_fraction: f64,
    /// How far the subject backs the tool off a stall, away from the grasp and up, mm.
    pub backoff_mm: f64,
    /// The fastest the hand moves the stylus, at the peak of a submovement, mm/s.
    pub max_speed_mm_s: f64,
}

impl Default for Planning {
    fn default() -> Self {
        Self {
            fitts_intercept_s: 0.25,
            fitts_slope_s_per_bit: 0.12,
            coarse_radius_mm: 40.0,
            aim_fraction: 0.9,
            overlap: 0.3,
            max_rotation_deg: 30.0,
            replan_deviation: 0.35,
            replan_floor_mm: 4.0,
            replan_floor_deg: 3.0,
            dwell_s: 0.05,
            approach_standoff_mm: 60.0,
            clearance_mm: 50.0,
            stall_fraction: 0.25,
            backoff_mm: 30.0,
            max_speed_mm_s: 400.0,
        }
    }
}

/// What the subject believes the master-to-slave mapping to be.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MappingBelief {
    /// Error of the internal model of `R_ms`: a rotation by this angle about a fixed random
    /// axis (drawn from the seed), degrees; 0 for an exact model.
    pub error_deg: f64,
}

impl Default for MappingBelief {
    fn default() -> Self {
        Self { error_deg: 0.0 }
    }
}

/// Motor noise and tremor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Motor {
    /// Endpoint scatter of a submovement: standard deviation per axis as a fraction of its
    /// amplitude (signal-dependent noise).
    pub endpoint_noise: f64,
    /// Velocity noise during a movement: standard deviation per axis as a fraction of the
    /// current speed (signal-dependent noise).
    pub velocity_noise: f64,
    /// Time constant of each of the two low-pass stages the velocity noise passes through, s.
    pub velocity_noise_time_constant_s: f64,
    /// Physiological tremor: amplitude of each of two sinusoids along random directions, mm.
    pub tremor_amplitude_mm: f64,
    /// Tremor of the stylus orientation: amplitude of each sinusoid, degrees.
    pub tremor_rotation_deg: f64,
    /// The band the two tremor frequencies are drawn from (uniformly), Hz: `[low, high]`.
    pub tremor_frequency_hz: [f64; 2],
}

impl Default for Motor {
    fn default() -> Self {
        Self {
            endpoint_noise: 0.08,
            velocity_noise: 0.15,
            velocity_noise_time_constant_s: 0.06,
            tremor_amplitude_mm: 0.05,
            tremor_rotation_deg: 0.1,
            tremor_frequency_hz: [8.0, 12.0],
        }
    }
}

/// Clutching (indexing) near the edge of the master's workspace.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Clutch {
    /// Distance from the workspace's faces below which the subject stops and clutches, mm.
    pub margin_mm: f64,
    /// Time to carry the stylus back with the clutch open, s.
    pub recentre_time_s: f64,
    /// Time to close the clutch again and settle before the next submovement, s.
    pub regrip_time_s: f64,
    /// Where to re-centre: 0 at the workspace centre, up to 1 backed off as far as the margin
    /// allows opposite the direction still to go.
    pub recentre_backoff: f64,
}

impl Default for Clutch {
    fn default() -> Self {
        Self {
            margin_mm: 10.0,
            recentre_time_s: 0.6,
            regrip_time_s: 0.15,
            recentre_backoff: 0.5,
        }
    }
}

/// When the subject considers the task done, or gives up.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Task {
    /// The subject stops when the seen tool is this close to the target position, mm.
    pub position_tolerance_mm: f64,
    /// ... and this close to the target orientation, degrees.
    pub orientation_tolerance_deg: f64,
    /// The subject gives up (the stream ends) after this long, s.
    pub timeout_s: f64,
    /// Let go of the clutch once done (otherwise hold it, still).
    pub release_clutch_when_done: bool,
}

impl Default for Task {
    fn default() -> Self {
        Self {
            position_tolerance_mm: 10.0,
            orientation_tolerance_deg: 5.0,
            timeout_s: 120.0,
            release_clutch_when_done: false,
        }
    }
}

/// One simulated person: every parameter of the synthetic operator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SubjectProfile {
    /// The subject's id (`s1-skilled`).
    pub id: String,
    /// Skilled or unskilled (a label for reports).
    pub skill: Skill,
    /// Free text.
    pub description: String,
    /// Visual feedback.
    pub perception: Perception,
    /// Submovement planning.
    pub planning: Planning,
    /// The internal model of the mapping.
    pub mapping: MappingBelief,
    /// Motor noise and tremor.
    pub motor: Motor,
    /// Clutching.
    pub clutch: Clutch,
    /// Stopping and giving up.
    pub task: Task,
}

impl Default for SubjectProfile {
    fn default() -> Self {
        Self {
            id: "default".into(),
            skill: Skill::Skilled,
            description: "A skilled subject with typical reaction, noise and tremor".into(),
            perception: Perception::default(),
            planning: Planning::default(),
            mapping: MappingBelief::default(),
            motor: Motor::default(),
            clutch: Clutch::default(),
            task: Task::default(),
        }
    }
}

/// A subject profile that cannot be used; every variant says where.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SubjectError {
    /// The text is not TOML, has an unknown key or a value of the wrong type, or a value out of
    /// range (the line of the value, or of its section when the value is a default).
    #[error(transparent)]
    Toml(#[from] TomlError),
    /// A value is out of range (a profile built in code).
    #[error("field `{field}`: {message}")]
    Invalid {
        /// The field's path.
        field: String,
        /// What is wrong.
        message: String,
    },
}

/// The default subject as commented TOML; it parses to [`SubjectProfile::default`].
pub const DEFAULT_SUBJECT_TOML: &str = r#"# A synthetic operator's profile: one simulated person at the PHANToM Omni.
# Every key is optional (the defaults are shown); unknown keys are errors.

id = "default"                # the subject's id, used in results
skill = "skilled"             # "skilled" or "unskilled": a label; the numbers below decide
description = "A skilled subject with typical reaction, noise and tremor"

[perception]
reaction_time_s = 0.15        # visual delay: acts on the tool pose seen this long ago (0.1-0.25 s)
position_noise_mm = 1.0       # sd of the misjudged tool position, per axis, mm
orientation_noise_deg = 0.8   # sd of the misjudged tool orientation, per axis, degrees
noise_time_constant_s = 0.3   # how slowly the misjudgement wanders, s

[planning]
fitts_intercept_s = 0.25      # submovement duration T = a + b log2(1 + A/W): a, s
fitts_slope_s_per_bit = 0.12  # b, s per bit (A: stylus amplitude, W: tolerance at the stylus)
coarse_radius_mm = 40.0       # farther than this from the target: coarse approach, mm
aim_fraction = 0.9            # fraction of the seen error one submovement aims to remove
overlap = 0.3                 # fine phases: 0 one channel at a time; 1 translate and rotate together
max_rotation_deg = 30.0       # largest stylus rotation in one submovement, degrees
replan_deviation = 0.35       # re-plan when the tool departs from the expected path by this
                              # fraction of the planned displacement ...
replan_floor_mm = 4.0         # ... plus this much translation, mm
replan_floor_deg = 3.0        # ... or rotation, degrees
dwell_s = 0.05                # pause after a submovement, on top of one reaction time, s
approach_standoff_mm = 60.0   # reach first to this far short of the grasp along its approach, mm
clearance_mm = 50.0           # keep the tool this far from other objects (over them), mm
stall_fraction = 0.25         # a submovement moving the tool less than this fraction stalled
backoff_mm = 30.0             # after two stalls: back off this far, then change the order, mm
max_speed_mm_s = 400.0        # peak stylus speed of a submovement (recordings: at most 460), mm/s

[mapping]
error_deg = 0.0               # internal model of R_ms wrong by this rotation (random fixed axis), deg

[motor]
endpoint_noise = 0.08         # endpoint scatter, sd per axis as a fraction of the amplitude
velocity_noise = 0.15         # velocity noise, sd per axis as a fraction of the speed
velocity_noise_time_constant_s = 0.06  # time constant of each of the noise's two low-pass stages, s
                              # (a 2.7 Hz corner, as a limb's; at 0.04 s the noise put over 1%
                              # of the increments' power in the 8-12 Hz band: tests/operator_spectrum.rs)
tremor_amplitude_mm = 0.05    # amplitude of each of two tremor sinusoids, mm
tremor_rotation_deg = 0.1     # amplitude of each rotational tremor sinusoid, degrees
tremor_frequency_hz = [8.0, 12.0]  # band the tremor frequencies are drawn from, Hz

[clutch]
margin_mm = 10.0              # clutch when the stylus comes this close to a workspace face, mm
recentre_time_s = 0.6         # time to carry the stylus back with the clutch open, s
regrip_time_s = 0.15          # time to close the clutch and settle, s
recentre_backoff = 0.5        # 0: back to the centre; 1: as far back as the margin allows

[task]
position_tolerance_mm = 10.0  # done when the seen tool is this close to the target, mm
orientation_tolerance_deg = 5.0  # ... and this close in orientation, degrees
timeout_s = 120.0             # give up (the stream ends) after this long, s
release_clutch_when_done = false  # let go of the clutch once done
"#;

struct Check {
    field: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    lo_open: bool,
}

impl SubjectProfile {
    /// Reads a profile from TOML text; errors name the line and the field.
    pub fn from_toml_str(text: &str) -> Result<Self, SubjectError> {
        let profile: SubjectProfile =
            toml::from_str(text).map_err(|e| TomlError::parse(text, &e))?;
        if let Err(SubjectError::Invalid { field, message }) = profile.validate() {
            return Err(TomlError::invalid(field_line(text, &field), field, message).into());
        }
        Ok(profile)
    }

    /// The profile as TOML (without comments).
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Checks every value's range.
    pub fn validate(&self) -> Result<(), SubjectError> {
        let p = &self.perception;
        let pl = &self.planning;
        let m = &self.motor;
        let c = &self.clutch;
        let t = &self.task;
        let inf = f64::INFINITY;
        let closed = |field, value, lo, hi| Check {
            field,
            value,
            lo,
            hi,
            lo_open: false,
        };
        let positive = |field, value, hi| Check {
            field,
            value,
            lo: 0.0,
            hi,
            lo_open: true,
        };
        let checks = [
            closed("perception.reaction_time_s", p.reaction_time_s, 0.1, 0.25),
            closed(
                "perception.position_noise_mm",
                p.position_noise_mm,
                0.0,
                20.0,
            ),
            closed(
                "perception.orientation_noise_deg",
                p.orientation_noise_deg,
                0.0,
                20.0,
            ),
            positive(
                "perception.noise_time_constant_s",
                p.noise_time_constant_s,
                60.0,
            ),
            closed("planning.fitts_intercept_s", pl.fitts_intercept_s, 0.0, 5.0),
            positive(
                "planning.fitts_slope_s_per_bit",
                pl.fitts_slope_s_per_bit,
                5.0,
            ),
            closed("planning.coarse_radius_mm", pl.coarse_radius_mm, 0.0, inf),
            positive("planning.aim_fraction", pl.aim_fraction, 1.2),
            closed("planning.overlap", pl.overlap, 0.0, 1.0),
            positive("planning.max_rotation_deg", pl.max_rotation_deg, 180.0),
            positive("planning.replan_deviation", pl.replan_deviation, 10.0),
            closed("planning.replan_floor_mm", pl.replan_floor_mm, 0.0, inf),
            closed("planning.replan_floor_deg", pl.replan_floor_deg, 0.0, 180.0),
            closed("planning.dwell_s", pl.dwell_s, 0.0, 10.0),
            closed(
                "planning.approach_standoff_mm",
                pl.approach_standoff_mm,
                0.0,
                500.0,
            ),
            closed("planning.clearance_mm", pl.clearance_mm, 0.0, 500.0),
            closed("planning.stall_fraction", pl.stall_fraction, 0.0, 1.0),
            closed("planning.backoff_mm", pl.backoff_mm, 0.0, 500.0),
            positive("planning.max_speed_mm_s", pl.max_speed_mm_s, 10_000.0),
            closed("mapping.error_deg", self.mapping.error_deg, 0.0, 90.0),
            closed("motor.endpoint_noise", m.endpoint_noise, 0.0, 0.5),
            closed("motor.velocity_noise", m.velocity_noise, 0.0, 1.0),
            positive(
                "motor.velocity_noise_time_constant_s",
                m.velocity_noise_time_constant_s,
                10.0,
            ),
            closed("motor.tremor_amplitude_mm", m.tremor_amplitude_mm, 0.0, 2.0),
            closed("motor.tremor_rotation_deg", m.tremor_rotation_deg, 0.0, 2.0),
            positive("motor.tremor_frequency_hz", m.tremor_frequency_hz[0], 100.0),
            positive("motor.tremor_frequency_hz", m.tremor_frequency_hz[1], 100.0),
            positive("clutch.margin_mm", c.margin_mm, inf),
            positive("clutch.recentre_time_s", c.recentre_time_s, 10.0),
            closed("clutch.regrip_time_s", c.regrip_time_s, 0.0, 10.0),
            closed("clutch.recentre_backoff", c.recentre_backoff, 0.0, 1.0),
            positive("task.position_tolerance_mm", t.position_tolerance_mm, inf),
            positive(
                "task.orientation_tolerance_deg",
                t.orientation_tolerance_deg,
                180.0,
            ),
            positive("task.timeout_s", t.timeout_s, inf),
        ];
        for ch in &checks {
            let below = if ch.lo_open {
                ch.value <= ch.lo
            } else {
                ch.value < ch.lo
            };
            if !ch.value.is_finite() || below || ch.value > ch.hi {
                let lo = if ch.lo_open { "(" } else { "[" };
                return Err(SubjectError::Invalid {
                    field: ch.field.to_string(),
                    message: format!(
                        "{} is out of range: expected a number in {lo}{}, {}]",
                        ch.value, ch.lo, ch.hi
                    ),
                });
            }
        }
        if m.tremor_frequency_hz[0] > m.tremor_frequency_hz[1] {
            return Err(SubjectError::Invalid {
                field: "motor.tremor_frequency_hz".into(),
                message: format!(
                    "[{}, {}] is not a band: the low end is above the high end",
                    m.tremor_frequency_hz[0], m.tremor_frequency_hz[1]
                ),
            });
        }
        if self.id.trim().is_empty() {
            return Err(SubjectError::Invalid {
                field: "id".into(),
                message: "the subject needs a non-empty id".into(),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_toml_is_the_default() {
        let p = SubjectProfile::from_toml_str(DEFAULT_SUBJECT_TOML).unwrap();
        assert_eq!(p, SubjectProfile::default());
    }

    #[test]
    fn round_trip() {
        let p = SubjectProfile::default();
        let back = SubjectProfile::from_toml_str(&p.to_toml_string()).unwrap();
        assert_eq!(p, back);
    }
}
