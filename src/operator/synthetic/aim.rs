//! Where a submovement aims: the grasp once the tool is on its approach, else the preshape
//! standoff (pulled in clear of the other objects), or above the objects in the way there.

use nalgebra::Vector3;

use super::SyntheticOperator;
use crate::kinematics::Pose;
use crate::operator::surroundings::Surroundings;

/// The approach cone: the tool is on the grasp's approach within this lateral distance of its
/// axis at the grasp, m, ...
const APPROACH_CONE_M: f64 = 0.015;
/// ... widening by this much per metre back along the axis ...
const APPROACH_CONE_SLOPE: f64 = 0.25;
/// ... and turned within this of the grasp's orientation, rad (20 degrees).
const APPROACH_ANGLE_RAD: f64 = 0.349_065_850_398_865_9;
/// The standoff is pulled in by steps of this much until it is clear of the other objects, m.
const STANDOFF_STEP_M: f64 = 0.005;
/// The least clearance the hand keeps from other objects near a grasp between close
/// neighbours, mm **(assumed)**: about the gripper's half width.
const MIN_CLEARANCE_MM: f64 = 20.0;
/// Within this of the grasp the tool aims at it whatever the approach, m.
const APPROACH_NEAR_M: f64 = 0.02;

/// Where a submovement aims.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Aim {
    /// The grasp itself: the tool is on its approach (in line behind it, oriented).
    Grasp,
    /// The preshape standoff, short of the grasp along its approach, with its orientation.
    Standoff,
    /// Above the objects in the way to the standoff.
    Over,
}

impl SyntheticOperator {
    /// Where the next submovement aims, from the seen tool: the grasp once the tool is on its
    /// approach (within a narrow cone behind it along the approach direction, and oriented
    /// within a few tens of degrees), else the preshape standoff short of the grasp along the
    /// approach, raised above any object whose clearance the straight way there would cross.
    pub(super) fn aim(
        &mut self,
        seen: &Pose,
        target: &Pose,
        sur: Option<&Surroundings>,
    ) -> (Pose, Aim) {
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
}
