//! Planning a submovement from the seen tool: the stall recovery, the attended channel and its
//! gains, the believed mapping, the workspace cut or a clutch, the endpoint scatter and the
//! Fitts-like duration.

use nalgebra::{Vector3, Vector6};

use super::aim::Aim;
use super::noise::normal3;
use super::{Channel, Expectation, State, SyntheticOperator};
use crate::kinematics::{ControlFrame, Pose};
use crate::operator::surroundings::Surroundings;
use crate::operator::OperatorPhase;

/// A stall closer than this to the grasp is met by backing off first, m.
const BACKOFF_NEAR_M: f64 = 0.1;

impl SyntheticOperator {
    /// Plans the next submovement from the seen pose, or starts clutching, or stops.
    /// `ended`: the last submovement ran its course or was cut short by what the operator saw
    /// (not a resumption after a clutch or a hold), so whether it stalled can be judged.
    pub(super) fn plan(&mut self, t: f64, target: &Pose, sur: Option<&Surroundings>, ended: bool) {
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
}
