//! Motor noise on the hand: the speed-proportional velocity noise integrated into its offset,
//! and the physiological tremor.

use nalgebra::{Rotation3, Vector3};

use super::SyntheticOperator;

/// A sinusoid along a fixed direction.
#[derive(Debug, Clone, Copy)]
pub(super) struct Tremor {
    pub(super) dir: Vector3<f64>,
    pub(super) omega: f64,
    pub(super) phase: f64,
}

impl SyntheticOperator {
    /// Integrates the speed-proportional velocity noise into the hand's offset.
    pub(super) fn apply_velocity_noise(&mut self, t: f64) {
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

    pub(super) fn tremor(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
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
}
