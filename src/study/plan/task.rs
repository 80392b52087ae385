//! When a trial is done: the task's tolerances and the hold timer.

use serde::{Deserialize, Serialize};

/// When a trial is done.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TaskCriterion {
    /// The tool must be within this distance of the target preshape, mm.
    pub position_tolerance_mm: f64,
    /// ... and within this angle of its orientation, degrees.
    pub orientation_tolerance_deg: f64,
    /// ... for this long without a break, s.
    pub hold_s: f64,
    /// A trial that has not succeeded by then fails, s.
    pub timeout_s: f64,
}

impl Default for TaskCriterion {
    /// 10 mm, 5 degrees, held 0.5 s; timeout 120 s **(assumed)**.
    fn default() -> Self {
        Self {
            position_tolerance_mm: 10.0,
            orientation_tolerance_deg: 5.0,
            hold_s: 0.5,
            timeout_s: 120.0,
        }
    }
}

impl TaskCriterion {
    /// Whether a tool this far from the target preshape (m, rad) is within the tolerances.
    pub fn within(&self, position_error_m: f64, orientation_error_rad: f64) -> bool {
        position_error_m <= self.position_tolerance_mm * 1e-3
            && orientation_error_rad <= self.orientation_tolerance_deg.to_radians()
    }

    /// The first setting that is not valid, as a study file names it (`task.timeout_s`), and
    /// what is wrong: tolerances and timeout finite and above zero, the hold zero or more and
    /// below the timeout.
    pub fn invalid_field(&self) -> Option<(&'static str, String)> {
        for (field, v) in [
            ("task.position_tolerance_mm", self.position_tolerance_mm),
            (
                "task.orientation_tolerance_deg",
                self.orientation_tolerance_deg,
            ),
            ("task.timeout_s", self.timeout_s),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Some((
                    field,
                    format!("must be a finite number above zero, got {v}"),
                ));
            }
        }
        if !(self.hold_s >= 0.0 && self.hold_s < self.timeout_s) {
            return Some((
                "task.hold_s",
                format!(
                    "must be zero or more and below the timeout, got {}",
                    self.hold_s
                ),
            ));
        }
        None
    }
}

/// The task's hold (SPEC section 11): done once the tool has been within the tolerances for
/// `hold_s` without a break.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldTimer {
    hold_s: f64,
    since: Option<f64>,
}

impl HoldTimer {
    /// A timer for holds of `hold_s` seconds.
    pub fn new(hold_s: f64) -> Self {
        Self {
            hold_s,
            since: None,
        }
    }

    /// At time `t_s` the tool is (`within`) or is not within the tolerances; returns whether it
    /// has now been within them for the hold time (with 1 ns of slack for the rounding of
    /// `t_s`).
    pub fn update(&mut self, t_s: f64, within: bool) -> bool {
        if !within {
            self.since = None;
            return false;
        }
        let since = *self.since.get_or_insert(t_s);
        t_s - since + 1e-9 >= self.hold_s
    }

    /// When the current run within the tolerances began, s.
    pub fn since_s(&self) -> Option<f64> {
        self.since
    }
}
