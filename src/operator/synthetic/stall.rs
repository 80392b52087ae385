//! Stalls: whether the current submovement moved the seen tool much less than it aimed for.

use super::motion::min_jerk;
use super::SyntheticOperator;
use crate::kinematics::Pose;

/// A submovement due to have translated at least this far by now, m, ...
const STALL_MIN_M: f64 = 0.003;
/// ... or turned at least this far, rad (3 degrees), can stall.
const STALL_MIN_RAD: f64 = 0.052_359_877_559_829_89;

impl SyntheticOperator {
    /// Whether the current submovement (`expect`) has moved the seen tool by less than the
    /// stall fraction of what it should have by now (`t`), in every channel it aimed to move;
    /// judged once a tenth of it is due.
    pub(super) fn stalled(&self, t: f64, seen: &Pose) -> bool {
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
}
