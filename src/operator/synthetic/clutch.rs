//! Clutching: the room the stylus has inside the workspace's clutch margin, and the release of
//! the clutch to carry the stylus back towards the centre.

use nalgebra::Vector3;

use super::{OperatorPhase, State, SyntheticOperator};

impl SyntheticOperator {
    /// Largest `lambda` in `[0, 1]` keeping `p + lambda d` inside the workspace shrunk by the
    /// clutch margin.
    pub(super) fn room(&self, p: &Vector3<f64>, d: &Vector3<f64>) -> f64 {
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

    pub(super) fn begin_clutch(&mut self, t: f64, dm_p: &Vector3<f64>) {
        // Stop the hand where it is (the current motion is cut short).
        self.hold_here(t);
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
}
