//! The hand's motion: minimum-jerk (quintic) plans of the six stylus coordinates, the motion
//! being executed, and the operator's planned hand pose and start of a new submovement.

use nalgebra::{Rotation3, Vector3, Vector6};

use super::SyntheticOperator;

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
pub(super) fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
}

/// The motion being executed: a quintic from a start hand pose.
#[derive(Debug, Clone, Copy)]
pub(super) struct Motion {
    pub(super) start_p: Vector3<f64>,
    pub(super) start_r: Rotation3<f64>,
    traj: Quintic,
    t0: f64,
}

impl Motion {
    pub(super) fn hold(p: Vector3<f64>, r: Rotation3<f64>, t0: f64) -> Self {
        Self {
            start_p: p,
            start_r: r,
            traj: Quintic::rest(),
            t0,
        }
    }

    pub(super) fn end_s(&self) -> f64 {
        self.t0 + self.traj.duration_s
    }
}

impl SyntheticOperator {
    /// The planned hand pose and velocity at `t` (without noise offset or tremor).
    pub(super) fn planned(
        &self,
        t: f64,
    ) -> (Vector3<f64>, Rotation3<f64>, Vector6<f64>, Vector6<f64>) {
        let (x, v, a) = self.motion.traj.eval(t - self.motion.t0);
        let p = self.motion.start_p + Vector3::new(x[0], x[1], x[2]);
        let r = Rotation3::from_scaled_axis(Vector3::new(x[3], x[4], x[5])) * self.motion.start_r;
        (p, r, v, a)
    }

    pub(super) fn hand(&self, t: f64) -> (Vector3<f64>, Rotation3<f64>) {
        let (p, r, _, _) = self.planned(t);
        (p + self.off_p, self.off_r * r)
    }

    /// Stops the hand where it is at `t` and holds it there (the noise offset taken into the
    /// held pose, no submovement expected).
    pub(super) fn hold_here(&mut self, t: f64) {
        let (p, r) = self.hand(t);
        self.motion = Motion::hold(p, r, t);
        self.off_p = Vector3::zeros();
        self.off_r = Rotation3::identity();
        self.expect = None;
    }

    /// Starts a new motion from the current hand state (position, velocity, acceleration
    /// kept) by the stylus displacement `d` (six coordinates) over `duration_s`.
    pub(super) fn start_motion(&mut self, t: f64, d: Vector6<f64>, duration_s: f64) {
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
}
