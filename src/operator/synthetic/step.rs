//! One sample period of the operator: what it sees, the state machine of planning, moving,
//! clutching and holding, and the stylus sample it answers with.

use nalgebra::{Rotation3, Vector6};

use super::{OperatorPhase, State, SyntheticOperator};
use crate::kinematics::Pose;
use crate::operator::{Buttons, MasterSample, OperatorView};

/// Holding still this long without the trial ending, the operator looks again and aims
/// tighter (a fraction 0.6 of its tolerance, down to 0.3), s.
const DONE_PATIENCE_S: f64 = 1.5;

impl SyntheticOperator {
    pub(super) fn step(&mut self, view: &OperatorView<'_>) -> Option<MasterSample> {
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
        self.hold_here(t);
        self.done_since_s = t;
        self.state = State::Done;
        self.phase = OperatorPhase::Done;
    }
}
