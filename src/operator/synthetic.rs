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

use std::collections::VecDeque;
use std::f64::consts::TAU;

use nalgebra::{Rotation3, Unit, Vector3, Vector6};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};

use super::subject::{SubjectError, SubjectProfile};
use super::surroundings::Surroundings;
use super::{Buttons, InputSource, MasterSample, OperatorView};
use crate::kinematics::{ControlFrame, Pose};
use crate::teleop::{FrameMapping, OmniConfig};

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

/// A quintic (minimum-jerk when starting from rest) displacement of the six stylus
/// coordinates over `[0, T]`: `x(0) = 0`, `x'(0) = v0`, `x''(0) = a0`, `x(T) = D`,
/// `x'(T) = x''(T) = 0`.
#[derive(Debug, Clone, Copy)]
struct Quintic {
    c: [Vector6<f64>; 6],
    duration_s: f64,
}

impl Quintic {
    fn new(d: Vector6<f64>, v0: Vector6<f64>, a0: Vector6<f64>, t: f64) -> Self {
        let (t2, t3) = (t * t, t * t * t);
        let c3 = (d * 20.0 - v0 * (12.0 * t) - a0 * (3.0 * t2)) / (2.0 * t3);
        let c4 = (d * -30.0 + v0 * (16.0 * t) + a0 * (3.0 * t2)) / (2.0 * t3 * t);
        let c5 = (d * 12.0 - v0 * (6.0 * t) - a0 * t2) / (2.0 * t3 * t2);
        Self {
            c: [Vector6::zeros(), v0, a0 * 0.5, c3, c4, c5],
            duration_s: t,
        }
    }

    fn rest() -> Self {
        Self {
            c: [Vector6::zeros(); 6],
            duration_s: 0.0,
        }
    }

    /// Position, velocity and acceleration at `tau` (held at the end after `T`).
    fn eval(&self, tau: f64) -> (Vector6<f64>, Vector6<f64>, Vector6<f64>) {
        let s = tau.clamp(0.0, self.duration_s);
        let c = &self.c;
        let x = c[0] + (c[1] + (c[2] + (c[3] + (c[4] + c[5] * s) * s) * s) * s) * s;
        if tau >= self.duration_s {
            return (x, Vector6::zeros(), Vector6::zeros());
        }
        let v = c[1] + (c[2] * 2.0 + (c[3] * 3.0 + (c[4] * 4.0 + c[5] * (5.0 * s)) * s) * s) * s;
        let a = c[2] * 2.0 + (c[3] * 6.0 + (c[4] * 12.0 + c[5] * (20.0 * s)) * s) * s;
        (x, v, a)
    }
}

/// The minimum-jerk shape `10 s^3 - 15 s^4 + 6 s^5` on `[0, 1]`.
fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
}

/// The motion being executed: a quintic from a start hand pose.
#[derive(Debug, Clone, Copy)]
struct Motion {
    start_p: Vector3<f64>,
    start_r: Rotation3<f64>,
    traj: Quintic,
    t0: f64,
}

impl Motion {
    fn hold(p: Vector3<f64>, r: Rotation3<f64>, t0: f64) -> Self {
        Self {
            start_p: p,
            start_r: r,
            traj: Quintic::rest(),
            t0,
        }
    }

    fn end_s(&self) -> f64 {
        self.t0 + self.traj.duration_s
    }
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

/// The approach cone: the tool is on the grasp's approach within this lateral distance of its
/// axis at the grasp, m, ...
const APPROACH_CONE_M: f64 = 0.015;
/// ... widening by this much per metre back along the axis ...
const APPROACH_CONE_SLOPE: f64 = 0.25;
/// ... and turned within this of the grasp's orientation, rad (20 degrees).
const APPROACH_ANGLE_RAD: f64 = 0.349_065_850_398_865_9;
/// Holding still this long without the trial ending, the operator looks again and aims
/// tighter (a fraction 0.6 of its tolerance, down to 0.3), s.
const DONE_PATIENCE_S: f64 = 1.5;
/// The standoff is pulled in by steps of this much until it is clear of the other objects, m.
const STANDOFF_STEP_M: f64 = 0.005;
/// The least clearance the hand keeps from other objects near a grasp between close
/// neighbours, mm **(assumed)**: about the gripper's half width.
const MIN_CLEARANCE_MM: f64 = 20.0;
/// Within this of the grasp the tool aims at it whatever the approach, m.
const APPROACH_NEAR_M: f64 = 0.02;
/// A stall closer than this to the grasp is met by backing off first, m.
const BACKOFF_NEAR_M: f64 = 0.1;
/// A submovement due to have translated at least this far by now, m, ...
const STALL_MIN_M: f64 = 0.003;
/// ... or turned at least this far, rad (3 degrees), can stall.
const STALL_MIN_RAD: f64 = 0.052_359_877_559_829_89;

/// Where a submovement aims.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Aim {
    /// The grasp itself: the tool is on its approach (in line behind it, oriented).
    Grasp,
    /// The preshape standoff, short of the grasp along its approach, with its orientation.
    Standoff,
    /// Above the objects in the way to the standoff.
    Over,
}

/// The channel a submovement attends to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Channel {
    Position,
    Orientation,
}

/// A sinusoid along a fixed direction.
#[derive(Debug, Clone, Copy)]
struct Tremor {
    dir: Vector3<f64>,
    omega: f64,
    phase: f64,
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

/// The operator's random streams, one per purpose, all from the person's seed (ChaCha8 streams
/// [`Streams::PERSON`] to [`Streams::ENDPOINT`]): the `k`-th draw of a purpose is the same
/// whatever the other purposes drew, so two trials of one person in different modes see the same
/// perception and motor noise tick by tick, and the same endpoint scatter submovement by
/// submovement, however differently their arms moved.
#[derive(Debug)]
struct Streams {
    /// Per-tick perceptual error.
    perception: ChaCha8Rng,
    /// Per-tick velocity noise.
    motor: ChaCha8Rng,
    /// Per-submovement endpoint scatter.
    endpoint: ChaCha8Rng,
}

impl Streams {
    /// The person's constants: the mapping error's axis, the tremor.
    const PERSON: u64 = 0;
    /// [`Streams::perception`].
    const PERCEPTION: u64 = 1;
    /// [`Streams::motor`].
    const MOTOR: u64 = 2;
    /// [`Streams::endpoint`].
    const ENDPOINT: u64 = 3;

    fn stream(seed: u64, stream: u64) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        rng
    }

    fn new(seed: u64) -> Self {
        Self {
            perception: Self::stream(seed, Self::PERCEPTION),
            motor: Self::stream(seed, Self::MOTOR),
            endpoint: Self::stream(seed, Self::ENDPOINT),
        }
    }
}

/// The operator's noise processes after the last sample: what its per-tick perception and
/// motor draws made of them (equal draws give equal states).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseState {
    /// Perceptual position error, m.
    pub perception_position_m: Vector3<f64>,
    /// Perceptual orientation error (rotation vector), rad.
    pub perception_rotation_rad: Vector3<f64>,
    /// The velocity noise (unit variance, six axes).
    pub velocity: Vector6<f64>,
}

fn unit_vector(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::<f64>::from_fn(|_, _| StandardNormal.sample(rng));
        let n = v.norm();
        if n > 1e-6 {
            return v / n;
        }
    }
}

fn normal3(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    Vector3::from_fn(|_, _| StandardNormal.sample(rng))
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

    /// The planned hand pose and velocity at `t` (without noise offset or tremor).
    fn planned(&self, t: f64) -> (Vector3<f64>, Rotation3<f64>, Vector6<f64>, Vector6<f64>) {
        let (x, v, a) = self.motion.traj.eval(t - self.motion.t0);
        let p = self.motion.start_p + Vector3::new(x[0], x[1], x[2]);
        let r = Rotation3::from_scaled_axis(Vector3::new(x[3], x[4], x[5])) * self.motion.start_r;
        (p, r, v, a)
    }

    fn hand(&self, t: f64) -> (Vector3<f64>, Rotation3<f64>) {
        let (p, r, _, _) = self.planned(t);
        (p + self.off_p, self.off_r * r)
    }

    /// The seen tool pose: one reaction time old, misjudged.
    fn seen(&self) -> Option<Pose> {
        let tool = self.history.front()?;
        Some(Pose::new(
            Rotation3::from_scaled_axis(self.seen_err_r) * tool.rotation,
            tool.translation + self.seen_err_p,
        ))
    }

    fn tolerances(&self) -> (f64, f64) {
        (
            self.profile.task.position_tolerance_mm * 1e-3,
            self.profile.task.orientation_tolerance_deg.to_radians(),
        )
    }

    /// Errors from the seen pose to the target: translation (base frame, m) and rotation
    /// vector (base frame, rad).
    fn errors(seen: &Pose, target: &Pose) -> (Vector3<f64>, Vector3<f64>) {
        let d = target.translation - seen.translation;
        let r = (target.rotation * seen.rotation.inverse()).scaled_axis();
        (d, r)
    }

    fn within(&self, seen: &Pose, target: &Pose, factor: f64) -> bool {
        let (d, r) = Self::errors(seen, target);
        let (tp, tr) = self.tolerances();
        d.norm() <= tp * factor && r.norm() <= tr * factor
    }

    /// Starts a new motion from the current hand state (position, velocity, acceleration
    /// kept) by the stylus displacement `d` (six coordinates) over `duration_s`.
    fn start_motion(&mut self, t: f64, d: Vector6<f64>, duration_s: f64) {
        let (p, r, v, a) = self.planned(t);
        let p = p + self.off_p;
        let r = self.off_r * r;
        self.off_p = Vector3::zeros();
        self.off_r = Rotation3::identity();
        // A motion that starts while the hand still moves can overshoot its end; shorten its
        // translation, and its duration (less travel under the initial velocity) but never
        // below the subject's shortest movement (the Fitts intercept; a hurried motion is a
        // jump no hand makes), until it keeps clear of the workspace's faces by half the
        // clutch margin.
        let clear = 0.5 * self.profile.clutch.margin_mm * 1e-3;
        let shortest = self
            .profile
            .planning
            .fitts_intercept_s
            .max(10.0 * self.period_s);
        let mut duration = duration_s.max(self.period_s);
        let mut d = d;
        let mut traj = Quintic::new(d, v, a, duration);
        // A hand that starts closer to a face than that only has to come no closer.
        let clear = clear.min(self.omni.workspace.margin_m(&p));
        for _ in 0..4 {
            let fits = (1..=16).all(|i| {
                let (x, _, _) = traj.eval(duration * i as f64 / 16.0);
                let q = p + Vector3::new(x[0], x[1], x[2]);
                self.omni.workspace.margin_m(&q) >= clear
            });
            if fits {
                break;
            }
            for i in 0..3 {
                d[i] *= 0.6;
            }
            duration = (duration * 0.7).max(shortest.min(duration));
            traj = Quintic::new(d, v, a, duration);
        }
        self.motion = Motion {
            start_p: p,
            start_r: r,
            traj,
            t0: t,
        };
    }

    /// Largest `lambda` in `[0, 1]` keeping `p + lambda d` inside the workspace shrunk by the
    /// clutch margin.
    fn room(&self, p: &Vector3<f64>, d: &Vector3<f64>) -> f64 {
        let ws = &self.omni.workspace;
        let c = Vector3::from(ws.centre_m);
        let m = self.profile.clutch.margin_mm * 1e-3;
        let mut lambda: f64 = 1.0;
        for i in 0..3 {
            let h = ws.size_mm[i] * 0.5e-3 - m;
            let lim = if d[i] > 0.0 {
                c[i] + h
            } else if d[i] < 0.0 {
                c[i] - h
            } else {
                continue;
            };
            lambda = lambda.min(((lim - p[i]) / d[i]).max(0.0));
        }
        lambda.clamp(0.0, 1.0)
    }

    /// Where the next submovement aims, from the seen tool: the grasp once the tool is on its
    /// approach (within a narrow cone behind it along the approach direction, and oriented
    /// within a few tens of degrees), else the preshape standoff short of the grasp along the
    /// approach, raised above any object whose clearance the straight way there would cross.
    fn aim(&mut self, seen: &Pose, target: &Pose, sur: Option<&Surroundings>) -> (Pose, Aim) {
        let pl = self.profile.planning;
        let standoff = pl.approach_standoff_mm * 1e-3;
        if standoff <= 0.0 {
            return (*target, Aim::Grasp);
        }
        let z = target.rotation * Vector3::z();
        let r = seen.translation - target.translation;
        let along = r.dot(&z);
        let lateral = (r - z * along).norm();
        let angle = (target.rotation * seen.rotation.inverse()).angle();
        // Hysteresis: once on the approach, the tool leaves it only when clearly off.
        let widen = if self.on_approach { 2.0 } else { 1.0 };
        let cone = widen * (APPROACH_CONE_M + APPROACH_CONE_SLOPE * (-along).max(0.0));
        self.on_approach = r.norm() <= APPROACH_NEAR_M
            || (along <= APPROACH_CONE_M
                && along >= -(standoff + widen * APPROACH_CONE_M)
                && lateral <= cone
                && angle <= widen * APPROACH_ANGLE_RAD);
        if self.on_approach {
            return (*target, Aim::Grasp);
        }
        // Near the grasp the hand keeps only the clearance its neighbours leave: the largest,
        // in steps of 5 mm down to `MIN_CLEARANCE_MM`, at which the whole standoff is clear of
        // every other object (a grasp between close neighbours is approached closer to them
        // than the way there).
        let clearance = sur.map_or(pl.clearance_mm * 1e-3, |sur| {
            let full = target.translation - z * standoff;
            let floor = MIN_CLEARANCE_MM.min(pl.clearance_mm);
            let steps = ((pl.clearance_mm - floor) / 5.0).ceil() as usize;
            (0..=steps)
                .map(|k| (pl.clearance_mm - 5.0 * k as f64).max(floor) * 1e-3)
                .find(|c| sur.near(&full, *c).is_none())
                .unwrap_or(floor * 1e-3)
        });
        // The standoff is pulled in (to the grasp itself, at the most) until it keeps clear of
        // the other objects: nobody aims their hand into a neighbour.
        let standoff = sur.map_or(standoff, |sur| {
            let steps = (standoff / STANDOFF_STEP_M).ceil() as usize;
            (0..=steps)
                .map(|k| (standoff - k as f64 * STANDOFF_STEP_M).max(0.0))
                .find(|d| {
                    sur.near(&(target.translation - z * *d), clearance)
                        .is_none()
                })
                .unwrap_or(0.0)
        });
        let standoff_pose = Pose::new(target.rotation, target.translation - z * standoff);
        let Some(sur) = sur else {
            return (standoff_pose, Aim::Standoff);
        };
        let spare = [standoff_pose.translation, target.translation];
        let from = seen.translation;
        let blocking = sur.blocking(&from, &standoff_pose.translation, clearance, &spare);
        if blocking.is_empty() {
            return (standoff_pose, Aim::Standoff);
        }
        // Over the objects in the way: above the standoff if the way there is clear, else
        // straight up from here first.
        let height = sur.clear_height_m(&blocking, clearance);
        let lift = |p: &Vector3<f64>| p + sur.up * (height - sur.height_m(p)).max(0.0);
        let above = lift(&standoff_pose.translation);
        let aim_p = if sur.blocking(&from, &above, clearance, &spare).is_empty() {
            above
        } else {
            lift(&from)
        };
        (Pose::new(target.rotation, aim_p), Aim::Over)
    }

    /// Whether the current submovement (`expect`) has moved the seen tool by less than the
    /// stall fraction of what it should have by now (`t`), in every channel it aimed to move;
    /// judged once a tenth of it is due.
    fn stalled(&self, t: f64, seen: &Pose) -> bool {
        let Some(e) = &self.expect else {
            return false;
        };
        let due = min_jerk((t - e.t0) / e.duration_s.max(1e-9));
        if due < 0.1 {
            return false;
        }
        let f = self.profile.planning.stall_fraction * due;
        let mut aimed = false;
        let mut moved = false;
        if e.d_p.norm() * due >= STALL_MIN_M {
            aimed = true;
            let progress = (seen.translation - e.seen_p).dot(&e.d_p) / e.d_p.norm_squared();
            moved |= progress >= f;
        }
        if e.d_r.norm() * due >= STALL_MIN_RAD {
            aimed = true;
            let turned = (seen.rotation * e.seen_r.inverse()).scaled_axis();
            let progress = turned.dot(&e.d_r) / e.d_r.norm_squared();
            moved |= progress >= f;
        }
        aimed && !moved
    }

    /// Plans the next submovement from the seen pose, or starts clutching, or stops.
    /// `ended`: the last submovement ran its course or was cut short by what the operator saw
    /// (not a resumption after a clutch or a hold), so whether it stalled can be judged.
    fn plan(&mut self, t: f64, target: &Pose, sur: Option<&Surroundings>, ended: bool) {
        let Some(seen) = self.seen() else {
            return;
        };
        if self.within(&seen, target, self.strictness) {
            self.done_since_s = t;
            self.state = State::Done;
            self.phase = OperatorPhase::Done;
            self.expect = None;
            return;
        }
        let pl = self.profile.planning;
        let (tol_p, tol_r) = self.tolerances();
        let up = sur.map_or_else(Vector3::z, |s| s.up);
        // A stalled arm: after two stalls in a row, back off (away from the grasp along its
        // approach, and up), then attend first to the channel not attended before.
        if ended && self.stalled(t, &seen) {
            self.stats.stalls += 1;
            self.stalled_in_a_row += 1;
        } else if ended {
            self.stalled_in_a_row = 0;
        }
        // Near the grasp (where a stall is most likely a contact) the back-off comes first;
        // farther out only the order of the corrections changes.
        let recover = self.stalled_in_a_row >= 2;
        if recover {
            self.stalled_in_a_row = 0;
            self.flipped_plans = 2;
            self.stats.recoveries += 1;
        }
        let near = (target.translation - seen.translation).norm() <= BACKOFF_NEAR_M;
        let (mut want_p, mut want_r, phase) = if recover && near {
            let z = target.rotation * Vector3::z();
            let back = (up * 0.5 - z).normalize() * (pl.backoff_mm * 1e-3);
            (back, Vector3::zeros(), OperatorPhase::Coarse)
        } else {
            let (aim_pose, aim) = self.aim(&seen, target, sur);
            if aim == Aim::Over {
                self.stats.detours += 1;
            }
            let (d, r) = Self::errors(&seen, &aim_pose);
            let (dist, angle) = (d.norm(), r.norm());
            let flipping = self.flipped_plans > 0;
            let mut channel = if dist / tol_p >= angle / tol_r {
                Channel::Position
            } else {
                Channel::Orientation
            };
            if flipping {
                self.flipped_plans -= 1;
                channel = match self.attended {
                    Channel::Position if angle > tol_r => Channel::Orientation,
                    Channel::Orientation if dist > tol_p => Channel::Position,
                    _ => channel,
                };
            }
            // The reach: the hand turns to the grasp's orientation as it travels (people
            // preshape during transport), each channel by the same fraction of its error.
            let (gain_p, gain_r, phase) = if dist > pl.coarse_radius_mm * 1e-3 && !flipping {
                (pl.aim_fraction, pl.aim_fraction, OperatorPhase::Coarse)
            } else if channel == Channel::Position {
                let other = if angle > 0.5 * tol_r { pl.overlap } else { 0.0 };
                (
                    pl.aim_fraction,
                    pl.aim_fraction * other,
                    OperatorPhase::FinePosition,
                )
            } else {
                let other = if dist > 0.5 * tol_p { pl.overlap } else { 0.0 };
                (
                    pl.aim_fraction * other,
                    pl.aim_fraction,
                    OperatorPhase::FineOrient,
                )
            };
            self.attended = channel;
            (d * gain_p, r * gain_r, phase)
        };
        let max_r = pl.max_rotation_deg.to_radians();
        if want_r.norm() > max_r {
            want_r *= max_r / want_r.norm();
        }
        // In the control frame, then through the inverse of the believed mapping.
        let (vs_p, vs_r) = match self.frame {
            ControlFrame::Base => (want_p, want_r),
            ControlFrame::Tool => {
                let rt = seen.rotation.inverse();
                (rt * want_p, rt * want_r)
            }
        };
        let mut dm_p = self.r_believed_t * vs_p / self.translation_scale;
        let dm_r = self.r_believed_t * vs_r / self.rotation_scale;
        // The workspace: cut the translation at the clutch margin; clutch if little is left.
        // The rotation is not cut: the wrist turns within its own range (`max_rotation_deg`)
        // whatever room the stylus has, so the hand is oriented early in a long reach.
        let (hand_p, _) = self.hand(t);
        let lambda = self.room(&hand_p, &dm_p);
        let tol_stylus = tol_p / self.translation_scale;
        if lambda < 1.0 && dm_p.norm() * lambda < 0.3 * dm_p.norm().min(0.03) + tol_stylus * 0.2 {
            self.begin_clutch(t, &dm_p);
            return;
        }
        if lambda < 1.0 {
            dm_p *= lambda;
            want_p *= lambda;
        }
        // Signal-dependent endpoint scatter.
        let en = self.profile.motor.endpoint_noise;
        let noise_p = normal3(&mut self.streams.endpoint) * (en * dm_p.norm());
        let noise_r = normal3(&mut self.streams.endpoint) * (en * dm_r.norm());
        let mut exec_p = dm_p + noise_p;
        // Keep the scattered endpoint inside the margin too.
        let l2 = self.room(&hand_p, &exec_p);
        exec_p *= l2;
        let exec_r = dm_r + noise_r;
        // Fitts-like duration from the harder channel.
        let a_t = dm_p.norm() / tol_stylus.max(1e-9);
        let a_r = dm_r.norm() / (tol_r / self.rotation_scale).max(1e-9);
        let id_bits = (1.0 + a_t.max(a_r)).log2();
        // ... and never faster than the hand moves the stylus (a minimum-jerk motion peaks at
        // 1.875 times its mean speed).
        let duration = (pl.fitts_intercept_s + pl.fitts_slope_s_per_bit * id_bits)
            .max(1.875 * exec_p.norm() / (pl.max_speed_mm_s * 1e-3));
        let d6 = Vector6::new(exec_p.x, exec_p.y, exec_p.z, exec_r.x, exec_r.y, exec_r.z);
        self.start_motion(t, d6, duration);
        self.expect = Some(Expectation {
            seen_p: seen.translation,
            seen_r: seen.rotation,
            d_p: want_p,
            d_r: want_r,
            t0: t,
            duration_s: duration,
            tol_p: pl.replan_deviation * want_p.norm() + pl.replan_floor_mm * 1e-3,
            tol_r: pl.replan_deviation * want_r.norm() + pl.replan_floor_deg.to_radians(),
        });
        self.next_plan_s = t + duration + self.profile.perception.reaction_time_s + pl.dwell_s;
        self.state = State::Moving;
        self.phase = phase;
        self.stats.submovements += 1;
    }

    fn begin_clutch(&mut self, t: f64, dm_p: &Vector3<f64>) {
        // Stop the hand where it is (the current motion is cut short).
        let (p, r) = self.hand(t);
        self.motion = Motion::hold(p, r, t);
        self.off_p = Vector3::zeros();
        self.off_r = Rotation3::identity();
        self.expect = None;
        self.clutch = false;
        self.state = State::Release {
            until: t + 2.0 * self.period_s,
        };
        self.phase = OperatorPhase::Clutching;
        self.stats.clutches += 1;
        // Where to carry the stylus: backed off from the centre against the way still to go.
        let ws = &self.omni.workspace;
        let c = Vector3::from(ws.centre_m);
        let m = self.profile.clutch.margin_mm * 1e-3;
        let h = Vector3::from_fn(|i, _| ws.size_mm[i] * 0.5e-3 - m);
        let n = dm_p.norm();
        let dir = if n > 0.0 { dm_p / n } else { Vector3::zeros() };
        let back = c - h.component_mul(&dir) * self.profile.clutch.recentre_backoff;
        self.recentre_to = back;
    }

    fn update_noise(&mut self) {
        let dt = self.period_s;
        let pr = self.profile.perception;
        let a = (-dt / pr.noise_time_constant_s).exp();
        let b = (1.0 - a * a).sqrt();
        let np = normal3(&mut self.streams.perception);
        let nr = normal3(&mut self.streams.perception);
        self.seen_err_p = self.seen_err_p * a + np * (b * pr.position_noise_mm * 1e-3);
        self.seen_err_r = self.seen_err_r * a + nr * (b * pr.orientation_noise_deg.to_radians());
        // Two first-order stages of the same time constant (the limb's low-pass on the motor
        // command's noise), each of unit variance: a second stage of gain `(1 - a^2) /
        // sqrt(1 + a^2)` keeps its output at unit variance.
        let av = (-dt / self.profile.motor.velocity_noise_time_constant_s).exp();
        let bv = (1.0 - av * av).sqrt();
        let cv = (1.0 - av * av) / (1.0 + av * av).sqrt();
        let nv = Vector6::<f64>::from_fn(|_, _| StandardNormal.sample(&mut self.streams.motor));
        self.vel_noise_stage = self.vel_noise_stage * av + nv * bv;
        self.vel_noise = self.vel_noise * av + self.vel_noise_stage * cv;
    }

    /// Integrates the speed-proportional velocity noise into the hand's offset.
    fn apply_velocity_noise(&mut self, t: f64) {
        let (_, _, v, _) = self.planned(t);
        let sd = self.profile.motor.velocity_noise;
        let speed_p = Vector3::new(v[0], v[1], v[2]).norm();
        let speed_r = Vector3::new(v[3], v[4], v[5]).norm();
        let n = &self.vel_noise;
        let dp = Vector3::new(n[0], n[1], n[2]) * (sd * speed_p * self.period_s);
        let dr = Vector3::new(n[3], n[4], n[5]) * (sd * speed_r * self.period_s);
        self.off_p += dp;
        // The drift does not carry the hand into the device's stop: the planned motion keeps
        // half the clutch margin from every face (`start_motion`), and the drift is not let
        // take the hand closer than that either (the hand near the edge of its room holds back
        // from it, as it does when it plans a stroke there).
        let (plan_p, _, _, _) = self.planned(t);
        let ws = &self.omni.workspace;
        let keep = 0.5 * self.profile.clutch.margin_mm * 1e-3;
        for i in 0..3 {
            let h = ws.size_mm[i] * 0.5e-3 - keep;
            let x = plan_p[i] + self.off_p[i] - ws.centre_m[i];
            if x > h && self.off_p[i] > 0.0 {
                self.off_p[i] -= (x - h).min(self.off_p[i]);
            } else if x < -h && self.off_p[i] < 0.0 {
                self.off_p[i] += (-h - x).min(-self.off_p[i]);
            }
        }
        self.off_r = Rotation3::from_scaled_axis(dr) * self.off_r;
    }

    fn tremor(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let m = &self.profile.motor;
        let mut p = Vector3::zeros();
        let mut r = Vector3::zeros();
        for tr in &self.tremor_p {
            p += tr.dir * (m.tremor_amplitude_mm * 1e-3 * (tr.omega * t + tr.phase).sin());
        }
        for tr in &self.tremor_r {
            r += tr.dir * (m.tremor_rotation_deg.to_radians() * (tr.omega * t + tr.phase).sin());
        }
        (p, r)
    }

    /// Whether the seen tool departs from the path expected of the current submovement.
    fn departs(&self, t: f64, seen: &Pose) -> bool {
        let Some(e) = &self.expect else {
            return false;
        };
        if t - e.t0 < self.profile.perception.reaction_time_s {
            return false;
        }
        let s = min_jerk((t - e.t0) / e.duration_s);
        let want_p = e.seen_p + e.d_p * s;
        let want_r = Rotation3::from_scaled_axis(e.d_r * s) * e.seen_r;
        let dev_p = (seen.translation - want_p).norm();
        let dev_r = (seen.rotation * want_r.inverse()).angle();
        dev_p > e.tol_p || dev_r > e.tol_r
    }
}

impl SyntheticOperator {
    fn step(&mut self, view: &OperatorView<'_>) -> Option<MasterSample> {
        let t = self.now();
        if t >= self.profile.task.timeout_s {
            self.state = State::GaveUp;
            self.phase = OperatorPhase::GaveUp;
        }
        if self.state == State::GaveUp {
            return None;
        }
        self.history.push_back(view.tool);
        while self.history.len() > self.delay_ticks + 1 {
            self.history.pop_front();
        }
        self.update_noise();
        let target = view.target;
        let sur = view.surroundings;
        // A change of mind: what the operator knew of the old target's approach no longer
        // holds, and the reach is planned afresh from here (the decision is the person's own;
        // what they see of the tool is still one reaction time old).
        let changed = view.changes_of_mind != self.changes_of_mind;
        if changed {
            self.changes_of_mind = view.changes_of_mind;
            self.stats.changes_of_mind += 1;
            self.on_approach = false;
            self.strictness = 1.0;
            self.stalled_in_a_row = 0;
            self.flipped_plans = 0;
        }
        match (self.state, target) {
            (State::Done, Some(goal)) => {
                if let Some(seen) = self.seen() {
                    // Hysteresis: resume only when clearly out of tolerance.
                    if changed {
                        self.plan(t, &goal, sur, false);
                    } else if t - self.done_since_s > DONE_PATIENCE_S {
                        // Holding, and yet the trial goes on: look again, and aim tighter.
                        self.strictness = (self.strictness * 0.6).max(0.3);
                        self.plan(t, &goal, sur, false);
                    } else if !self.within(&seen, &goal, 1.3) {
                        self.plan(t, &goal, sur, false);
                    }
                }
            }
            (State::Done, None) => {}
            (State::Start, Some(goal)) => {
                if t >= self.next_plan_s {
                    self.plan(t, &goal, sur, false);
                }
            }
            (State::Moving, Some(goal)) => {
                if let Some(seen) = self.seen() {
                    if self.within(&seen, &goal, self.strictness) {
                        self.stop_here(t);
                    } else if changed {
                        self.plan(t, &goal, sur, false);
                    } else if t >= self.next_plan_s {
                        self.plan(t, &goal, sur, true);
                    } else if self.departs(t, &seen) {
                        self.stats.early_replans += 1;
                        self.plan(t, &goal, sur, true);
                    }
                }
            }
            (State::Release { until }, _) => {
                if t >= until {
                    let (p, _) = self.hand(t);
                    let d = self.recentre_to - p;
                    let d6 = Vector6::new(d.x, d.y, d.z, 0.0, 0.0, 0.0);
                    self.start_motion(t, d6, self.profile.clutch.recentre_time_s);
                    self.state = State::Recentre;
                }
            }
            (State::Recentre, _) => {
                if t >= self.motion.end_s() {
                    self.clutch = true;
                    self.state = State::Regrip {
                        until: t + self.profile.clutch.regrip_time_s,
                    };
                }
            }
            (State::Regrip { until }, Some(goal)) => {
                if t >= until {
                    self.plan(t, &goal, sur, false);
                }
            }
            (_, None) => {
                self.phase = OperatorPhase::Waiting;
            }
            (State::GaveUp, _) => return None,
        }
        if self.state == State::Done {
            self.clutch = !self.profile.task.release_clutch_when_done;
            let mut s = self.last.unwrap_or(MasterSample {
                t_s: t,
                pose: Pose::new(self.motion.start_r, self.motion.start_p),
                buttons: Buttons::CLUTCH,
            });
            s.t_s = t;
            s.buttons = if self.clutch {
                Buttons::CLUTCH
            } else {
                Buttons::RELEASED
            };
            return Some(s);
        }
        self.apply_velocity_noise(t);
        let (hp, hr) = self.hand(t);
        let (tp, tr) = self.tremor(t);
        let mut p = hp + tp;
        if !self.omni.workspace.contains(&p) {
            p = self.omni.workspace.clamp(&p);
            self.stats.edge_hits += 1;
        }
        let r = Rotation3::from_scaled_axis(tr) * hr;
        Some(MasterSample {
            t_s: t,
            pose: Pose::new(r, p),
            buttons: if self.clutch {
                Buttons::CLUTCH
            } else {
                Buttons::RELEASED
            },
        })
    }

    /// Stops the hand where it is and holds (the task criterion is seen met).
    fn stop_here(&mut self, t: f64) {
        let (p, r) = self.hand(t);
        self.motion = Motion::hold(p, r, t);
        self.off_p = Vector3::zeros();
        self.off_r = Rotation3::identity();
        self.expect = None;
        self.done_since_s = t;
        self.state = State::Done;
        self.phase = OperatorPhase::Done;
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
