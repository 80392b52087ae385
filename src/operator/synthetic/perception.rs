//! What the operator sees: the tool one reaction time old and misjudged, its errors to a target
//! against the tolerances, and whether the seen tool departs from the expected path.

use nalgebra::{Rotation3, Vector3};

use super::motion::min_jerk;
use super::SyntheticOperator;
use crate::kinematics::Pose;

impl SyntheticOperator {
    /// The seen tool pose: one reaction time old, misjudged.
    pub(super) fn seen(&self) -> Option<Pose> {
        let tool = self.history.front()?;
        Some(Pose::new(
            Rotation3::from_scaled_axis(self.seen_err_r) * tool.rotation,
            tool.translation + self.seen_err_p,
        ))
    }

    pub(super) fn tolerances(&self) -> (f64, f64) {
        (
            self.profile.task.position_tolerance_mm * 1e-3,
            self.profile.task.orientation_tolerance_deg.to_radians(),
        )
    }

    /// Errors from the seen pose to the target: translation (base frame, m) and rotation
    /// vector (base frame, rad).
    pub(super) fn errors(seen: &Pose, target: &Pose) -> (Vector3<f64>, Vector3<f64>) {
        let d = target.translation - seen.translation;
        let r = (target.rotation * seen.rotation.inverse()).scaled_axis();
        (d, r)
    }

    pub(super) fn within(&self, seen: &Pose, target: &Pose, factor: f64) -> bool {
        let (d, r) = Self::errors(seen, target);
        let (tp, tr) = self.tolerances();
        d.norm() <= tp * factor && r.norm() <= tr * factor
    }

    /// Whether the seen tool departs from the path expected of the current submovement.
    pub(super) fn departs(&self, t: f64, seen: &Pose) -> bool {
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
