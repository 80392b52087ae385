//! The synthetic operator: a model of a person at the PHANToM Omni, steering the remote tool
//! towards a grasp preshape by what they see.
//!
//! Each sample period the operator is shown the remote tool pose and the intended target
//! ([`OperatorView`]) and answers with a stylus pose and the clutch ([`MasterSample`]). Inside:
//!
//! - **Vision**: it acts on the view one reaction time old, misjudged by a slowly wandering
//!   perceptual error (an Ornstein-Uhlenbeck process per axis).
//! - **Submovements**: minimum-jerk (quintic) stylus motions, each planned from the seen error;
//!   duration `T = a + b log2(1 + A/W)` (Fitts-like; A the stylus amplitude, W the tolerance
//!   at the stylus, whichever of translation and rotation is harder). A submovement starting
//!   while the hand still moves keeps its velocity and acceleration (a blended re-plan).
//! - **Phases**: the coarse approach (far from the target) moves the position and the
//!   orientation together (the hand is preshaped during transport; the rotation capped per
//!   submovement, and not cut when the stylus runs out of room); fine positioning and fine
//!   orienting attend to the channel whose error is larger relative to its tolerance, the other
//!   moving by `overlap`.
//! - **Preshaping and clearance**: the reach aims first at a standoff short of the grasp along
//!   its approach direction (pulled in until it is clear of the other objects), above any object
//!   the straight way there would pass too close to, and goes in once the tool is on the
//!   approach (`OperatorView::surroundings` shows it the table and the objects).
//! - **Stalls**: a submovement that moved the seen tool much less than it aimed for stalled;
//!   after two in a row the operator backs off and attends first to the other channel.
//! - **Re-planning**: after a submovement ends the operator waits one reaction time (to see its
//!   result) and the dwell, then plans the next; if the seen tool departs from the path it
//!   expects (by `replan_deviation` of the planned displacement plus a floor) it re-plans at
//!   once. This is the only way assistance reaches it: the tool moves more or less than it
//!   expects, and it reacts.
//! - **Internal model**: the desired slave displacement becomes stylus motion through the
//!   inverse of the mapping it believes in, `V_m = R_b^T V_s / scale`, where
//!   `R_b = R_err R_ms` and `R_err` turns by `mapping.error_deg` about an axis drawn from the
//!   seed. In tool-frame control the desired displacement is first put in the seen tool frame.
//! - **Motor noise**: endpoint scatter proportional to the amplitude, velocity noise
//!   proportional to the speed (white noise through two first-order low-pass stages of time
//!   constant `velocity_noise_time_constant_s`, as a limb smooths its motor noise), and
//!   physiological tremor (two sinusoids in the 8-12 Hz band, random directions and phases).
//! - **Clutching**: when a submovement would take the stylus within `clutch.margin_mm` of a
//!   workspace face, it is cut there; if little of it is left, the operator releases button 2,
//!   carries the stylus back towards the centre, closes the clutch and plans again. The stylus
//!   is held inside the workspace by the device's mechanical stops (counted as edge hits).
//! - **Stopping**: when it sees the task criterion met it holds the stylus still (identical
//!   samples), resuming only if it later sees the error clearly out of tolerance, or if the
//!   trial goes on for 1.5 s while it holds (it then aims tighter: its seen error was within
//!   the tolerance and the true one was not); at the timeout it gives up and the stream ends
//!   (`None`).
//!
//! Every random draw comes from the caller's seed (the simulated person's), one `ChaCha8Rng`
//! stream per purpose: the person's constants (the mapping error's axis, the tremor), the
//! per-tick perception noise, the per-tick motor (velocity) noise and the per-submovement
//! endpoint scatter. A seed gives the same samples; and two trials of one person whose arms
//! move differently (two modes) still draw the same perception and motor noise on every tick.
//!
//! # Files
//! - `mod.rs`: [`SyntheticOperator`], its construction and state, [`OperatorPhase`] and
//!   [`OperatorStats`];
//! - `motion.rs`: the minimum-jerk plans and the motion being executed;
//! - `noise.rs`: the random streams and the perception and velocity noise processes
//!   ([`NoiseState`]);
//! - `perception.rs`: the seen tool, its errors to a target and departures from the expected path;
//! - `aim.rs`: where a submovement aims (the grasp, the standoff, or over the objects in the way);
//! - `stall.rs`: whether a submovement stalled;
//! - `plan.rs`: planning the next submovement;
//! - `clutch.rs`: the stylus's room in the workspace and the clutch;
//! - `motor.rs`: the velocity noise on the hand and the tremor;
//! - `step.rs`: one sample period, the operator's state machine.

mod aim;
mod clutch;
mod motion;
mod motor;
mod noise;
mod perception;
mod plan;
mod stall;
mod step;

pub use noise::NoiseState;

use std::collections::VecDeque;
use std::f64::consts::TAU;

use nalgebra::{Rotation3, Unit, Vector3, Vector6};
use rand::rngs::ChaCha8Rng;
use rand::RngExt;

use super::subject::{SubjectError, SubjectProfile};
use super::{InputSource, MasterSample, OperatorView};
use crate::kinematics::{ControlFrame, Pose};
use crate::teleop::{FrameMapping, OmniConfig};
use motion::Motion;
use motor::Tremor;
use noise::{unit_vector, Streams};

/// What the operator is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum OperatorPhase {
    /// No target yet, or waiting one reaction time at the start.
    Waiting,
    /// Far from the target: moving the position (and a little of the orientation).
    Coarse,
    /// Close: correcting mainly the position.
    FinePosition,
    /// Close: correcting mainly the orientation.
    FineOrient,
    /// Clutch open, carrying the stylus back, or closing the clutch again.
    Clutching,
    /// The seen tool meets the task criterion: holding still.
    Done,
    /// The timeout passed: the stream has ended.
    GaveUp,
}

/// Counters of what the operator did, for tests and trial metrics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OperatorStats {
    /// Submovements planned (including early re-plans).
    pub submovements: usize,
    /// Of those, re-planned early because the seen tool departed from the expected path.
    pub early_replans: usize,
    /// Times the clutch was released to re-centre the stylus.
    pub clutches: usize,
    /// Samples where the stylus was held back by the workspace's mechanical limits.
    pub edge_hits: usize,
    /// Samples produced.
    pub samples: usize,
    /// Submovements aimed above objects in the way rather than at the grasp's standoff.
    pub detours: usize,
    /// Submovements that moved the seen tool less than the stall fraction of their aim.
    pub stalls: usize,
    /// Times the subject backed off after two stalls and changed the order of its corrections.
    pub recoveries: usize,
    /// Times the subject changed their mind and planned afresh for the new target.
    pub changes_of_mind: usize,
}

/// What the operator expects to see during a submovement.
#[derive(Debug, Clone, Copy)]
struct Expectation {
    seen_p: Vector3<f64>,
    seen_r: Rotation3<f64>,
    d_p: Vector3<f64>,
    d_r: Vector3<f64>,
    t0: f64,
    duration_s: f64,
    tol_p: f64,
    tol_r: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum State {
    Start,
    Moving,
    Release { until: f64 },
    Recentre,
    Regrip { until: f64 },
    Done,
    GaveUp,
}

/// The channel a submovement attends to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Channel {
    Position,
    Orientation,
}

/// A synthetic operator at the Omni, closed loop: see the module documentation.
#[derive(Debug)]
pub struct SyntheticOperator {
    profile: SubjectProfile,
    frame: ControlFrame,
    r_believed_t: nalgebra::Matrix3<f64>,
    translation_scale: f64,
    rotation_scale: f64,
    omni: OmniConfig,
    period_s: f64,
    streams: Streams,
    k: u64,
    delay_ticks: usize,
    history: VecDeque<Pose>,
    // Perceptual error (OU), metres and radians.
    seen_err_p: Vector3<f64>,
    seen_err_r: Vector3<f64>,
    // Velocity noise (second-order low-passed white noise, unit variance), six axes, and its
    // first stage.
    vel_noise: Vector6<f64>,
    vel_noise_stage: Vector6<f64>,
    // The hand: the executed motion plus the accumulated noise offset.
    motion: Motion,
    off_p: Vector3<f64>,
    off_r: Rotation3<f64>,
    expect: Option<Expectation>,
    next_plan_s: f64,
    state: State,
    phase: OperatorPhase,
    clutch: bool,
    tremor_p: [Tremor; 2],
    tremor_r: [Tremor; 2],
    last: Option<MasterSample>,
    recentre_to: Vector3<f64>,
    on_approach: bool,
    strictness: f64,
    done_since_s: f64,
    stalled_in_a_row: u32,
    flipped_plans: u32,
    attended: Channel,
    changes_of_mind: u32,
    stats: OperatorStats,
}

fn invalid(field: &str, message: String) -> SubjectError {
    SubjectError::Invalid {
        field: field.into(),
        message,
    }
}

impl SyntheticOperator {
    /// An operator with `profile` (validated), believing in `mapping` (its model is wrong by
    /// the profile's `mapping.error_deg`), at the master `omni`, from `seed`. The stylus
    /// starts at the workspace centre with the identity orientation, clutch held.
    pub fn new(
        profile: &SubjectProfile,
        mapping: &FrameMapping,
        omni: &OmniConfig,
        seed: u64,
    ) -> Result<Self, SubjectError> {
        profile.validate()?;
        omni.validate()
            .map_err(|e| invalid("omni", e.to_string()))?;
        let period_s = omni.increment_period_s;
        let nyquist = 0.5 / period_s;
        if profile.motor.tremor_frequency_hz[1] >= nyquist {
            return Err(invalid(
                "motor.tremor_frequency_hz",
                format!(
                    "{} Hz is at or above the sampling's Nyquist frequency {nyquist} Hz",
                    profile.motor.tremor_frequency_hz[1]
                ),
            ));
        }
        let half_min = omni
            .workspace
            .size_mm
            .iter()
            .fold(f64::INFINITY, |a, b| a.min(*b))
            * 0.5;
        if profile.clutch.margin_mm >= 0.8 * half_min {
            return Err(invalid(
                "clutch.margin_mm",
                format!(
                    "{} mm leaves no room: the workspace's smallest half-extent is {half_min} mm",
                    profile.clutch.margin_mm
                ),
            ));
        }
        for (field, v) in [
            ("translation_scale", mapping.translation_scale),
            ("rotation_scale", mapping.rotation_scale),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(
                    field,
                    format!("the mapping's {field} {v} is not a finite number above zero"),
                ));
            }
        }
        let mut rng = Streams::stream(seed, Streams::PERSON);
        let axis = unit_vector(&mut rng);
        let r_err = Rotation3::from_axis_angle(
            &Unit::new_unchecked(axis),
            profile.mapping.error_deg.to_radians(),
        );
        let r_believed = r_err.matrix() * mapping.r_ms();
        let [f_lo, f_hi] = profile.motor.tremor_frequency_hz;
        let tremor = |rng: &mut ChaCha8Rng| Tremor {
            dir: unit_vector(rng),
            omega: TAU * (f_lo + (f_hi - f_lo) * rng.random::<f64>()),
            phase: TAU * rng.random::<f64>(),
        };
        let tremor_p = [tremor(&mut rng), tremor(&mut rng)];
        let tremor_r = [tremor(&mut rng), tremor(&mut rng)];
        let delay_ticks = (profile.perception.reaction_time_s / period_s).round() as usize;
        let centre = Vector3::from(omni.workspace.centre_m);
        Ok(Self {
            profile: profile.clone(),
            frame: mapping.frame,
            r_believed_t: r_believed.transpose(),
            translation_scale: mapping.translation_scale,
            rotation_scale: mapping.rotation_scale,
            omni: *omni,
            period_s,
            streams: Streams::new(seed),
            k: 0,
            delay_ticks,
            history: VecDeque::with_capacity(delay_ticks + 2),
            seen_err_p: Vector3::zeros(),
            seen_err_r: Vector3::zeros(),
            vel_noise: Vector6::zeros(),
            vel_noise_stage: Vector6::zeros(),
            motion: Motion::hold(centre, Rotation3::identity(), 0.0),
            off_p: Vector3::zeros(),
            off_r: Rotation3::identity(),
            expect: None,
            next_plan_s: profile.perception.reaction_time_s,
            state: State::Start,
            phase: OperatorPhase::Waiting,
            clutch: true,
            tremor_p,
            tremor_r,
            last: None,
            recentre_to: centre,
            on_approach: false,
            strictness: 1.0,
            done_since_s: 0.0,
            stalled_in_a_row: 0,
            flipped_plans: 0,
            attended: Channel::Position,
            changes_of_mind: 0,
            stats: OperatorStats::default(),
        })
    }

    /// The same operator with the stylus starting at `pose` (device base frame; its position
    /// is moved inside the workspace if it is not).
    pub fn with_start_pose(mut self, pose: &Pose) -> Self {
        let p = self.omni.workspace.clamp(&pose.translation);
        self.motion = Motion::hold(p, pose.rotation, 0.0);
        self
    }

    /// The profile.
    pub fn profile(&self) -> &SubjectProfile {
        &self.profile
    }

    /// What the operator is doing now.
    pub fn phase(&self) -> OperatorPhase {
        self.phase
    }

    /// Counters of what it did so far.
    pub fn stats(&self) -> OperatorStats {
        self.stats
    }

    /// The noise processes after the last sample.
    pub fn noise_state(&self) -> NoiseState {
        NoiseState {
            perception_position_m: self.seen_err_p,
            perception_rotation_rad: self.seen_err_r,
            velocity: self.vel_noise,
        }
    }

    /// The operator's internal model of `R_ms` (with its error).
    pub fn believed_r_ms(&self) -> nalgebra::Matrix3<f64> {
        self.r_believed_t.transpose()
    }

    fn now(&self) -> f64 {
        self.k as f64 * self.period_s
    }
}

impl InputSource for SyntheticOperator {
    /// The next stylus sample given what the operator sees now; `None` once it has given up.
    fn next_sample(&mut self, view: &OperatorView<'_>) -> Option<MasterSample> {
        let sample = self.step(view)?;
        self.k += 1;
        self.stats.samples += 1;
        self.last = Some(sample);
        Some(sample)
    }

    fn sample_period_s(&self) -> f64 {
        self.period_s
    }
}
