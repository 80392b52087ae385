//! `scene check`: is every grasp of every object reachable from home by the velocity IK within
//! the joint limits, and is its preshape free of collisions with the table and the objects?

use crate::kinematics::{
    orientation_error_rad, pose_increment, position_error_m, Chain, ControlFrame, IkConfig, Pose,
    VelocityIk,
};
use crate::scene::Scene;

use super::{SimConfig, SimError, SimWorld};

/// Settings of the reachability check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachSettings {
    /// Largest commanded tool step per tick, m.
    pub step_m: f64,
    /// Largest commanded tool rotation per tick, rad.
    pub step_rad: f64,
    /// Ticks allowed for each leg of the approach.
    pub max_ticks: usize,
    /// Position tolerance, m.
    pub tolerance_m: f64,
    /// Orientation tolerance, rad.
    pub tolerance_rad: f64,
}

impl Default for ReachSettings {
    fn default() -> Self {
        Self {
            step_m: 0.003,
            step_rad: 1f64.to_radians(),
            max_ticks: 2000,
            tolerance_m: 1e-3,
            tolerance_rad: 0.5f64.to_radians(),
        }
    }
}

/// The verdict on one grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspCheck {
    /// `C2/top`.
    pub label: String,
    /// Whether the IK reached the preshape within the tolerances.
    pub reachable: bool,
    /// How the approach went: `direct`, `translate-then-rotate`, `rotate-then-translate`.
    pub approach: &'static str,
    /// Remaining position error, m.
    pub position_error_m: f64,
    /// Remaining orientation error, rad.
    pub orientation_error_rad: f64,
    /// The joint positions the IK ended at.
    pub q: Vec<f64>,
    /// What the arm and gripper intersect at that pose (`table`, object ids); empty if free.
    pub collisions: Vec<String>,
    /// The smallest margin any joint kept from its limits along the approach, as a fraction of
    /// its half range (1 at mid-range, 0 at a limit), and which joint (0-based).
    pub joint_margin: (f64, usize),
    /// The smallest distance between the arm (links and gripper) and the table or an object
    /// other than the target's as the tool goes in along the grasp's approach direction from
    /// [`APPROACH_STANDOFF_M`] short of the preshape to the preshape, m (0: they touch).
    pub approach_clearance_m: f64,
}

/// The standoff from which the in-leg of the approach is checked for clearance, m (the
/// synthetic operator's default `approach_standoff_mm`).
pub const APPROACH_STANDOFF_M: f64 = 0.06;

/// The margin of `q` from the limits of the most constrained bounded joint of `chain`, as a
/// fraction of its half range, and that joint.
pub fn joint_margin(chain: &Chain, q: &[f64]) -> (f64, usize) {
    let mut worst = (f64::INFINITY, 0);
    for (i, (j, qi)) in chain.joints.iter().zip(q).enumerate() {
        let l = &j.limits;
        if !(l.is_bounded() && l.upper > l.lower) {
            continue;
        }
        let half = 0.5 * (l.upper - l.lower);
        let m = ((qi - l.lower).min(l.upper - qi) / half).max(0.0);
        if m < worst.0 {
            worst = (m, i);
        }
    }
    worst
}

impl GraspCheck {
    /// Reachable and collision-free.
    pub fn ok(&self) -> bool {
        self.reachable && self.collisions.is_empty()
    }
}

/// Closed-loop velocity IK from `q0` towards `goal` in straight steps; the final joints and errors.
pub fn approach(chain: &Chain, q0: &[f64], goal: &Pose, s: &ReachSettings) -> (Vec<f64>, f64, f64) {
    approach_watched(chain, q0, goal, s, &mut |_| {})
}

/// [`approach`], showing `watch` the joints at every tick.
pub fn approach_watched(
    chain: &Chain,
    q0: &[f64],
    goal: &Pose,
    s: &ReachSettings,
    watch: &mut dyn FnMut(&[f64]),
) -> (Vec<f64>, f64, f64) {
    let mut q = q0.to_vec();
    let mut dq = vec![0.0; q.len()];
    let Ok(mut ik) = VelocityIk::new(chain, IkConfig::default()) else {
        return (q, f64::INFINITY, f64::INFINITY);
    };
    for _ in 0..s.max_ticks {
        let Ok(tool) = chain.fk(&q) else { break };
        let (pe, oe) = (
            position_error_m(&tool, goal),
            orientation_error_rad(&tool, goal),
        );
        if pe < s.tolerance_m && oe < s.tolerance_rad {
            return (q, pe, oe);
        }
        let mut v = pose_increment(&tool, goal);
        let (t, r) = (v.fixed_rows::<3>(0).norm(), v.fixed_rows::<3>(3).norm());
        v *= (s.step_m / t.max(1e-12))
            .min(s.step_rad / r.max(1e-12))
            .min(1.0);
        if ik
            .solve(chain, &q, &v, ControlFrame::Base, &mut dq)
            .is_err()
        {
            break;
        }
        for (qi, d) in q.iter_mut().zip(&dq) {
            *qi += d;
        }
        watch(&q);
    }
    let tool = chain.fk(&q).unwrap_or_default();
    let (pe, oe) = (
        position_error_m(&tool, goal),
        orientation_error_rad(&tool, goal),
    );
    (q, pe, oe)
}

/// Reaches `goal` from `home` directly, or by translating then rotating, or rotating then
/// translating (as an operator may); the first that gets there.
pub fn reach(
    chain: &Chain,
    home: &[f64],
    goal: &Pose,
    s: &ReachSettings,
) -> (bool, &'static str, Vec<f64>, f64, f64) {
    reach_watched(chain, home, goal, s, &mut |_, _| {})
}

/// [`reach`], showing `watch` the joints at every tick of the approach that is returned (and
/// of the ones tried before it).
pub fn reach_watched(
    chain: &Chain,
    home: &[f64],
    goal: &Pose,
    s: &ReachSettings,
    watch: &mut dyn FnMut(&[f64], &'static str),
) -> (bool, &'static str, Vec<f64>, f64, f64) {
    let ok = |pe: f64, oe: f64| pe < s.tolerance_m && oe < s.tolerance_rad;
    let (q, pe, oe) = approach_watched(chain, home, goal, s, &mut |q| watch(q, "direct"));
    if ok(pe, oe) {
        return (true, "direct", q, pe, oe);
    }
    let mut best = (false, "direct", q, pe, oe);
    let Ok(start) = chain.fk(home) else {
        return best;
    };
    for (name, via) in [
        (
            "translate-then-rotate",
            Pose::new(start.rotation, goal.translation),
        ),
        (
            "rotate-then-translate",
            Pose::new(goal.rotation, start.translation),
        ),
    ] {
        let (q1, _, _) = approach_watched(chain, home, &via, s, &mut |q| watch(q, name));
        let (q2, pe, oe) = approach_watched(chain, &q1, goal, s, &mut |q| watch(q, name));
        if ok(pe, oe) {
            return (true, name, q2, pe, oe);
        }
        if pe + oe < best.3 + best.4 {
            best = (false, name, q2, pe, oe);
        }
    }
    best
}

/// Checks every grasp of every object of `scene`.
pub fn check_scene(
    scene: &Scene,
    urdf_text: &str,
    chain: &Chain,
    settings: &ReachSettings,
) -> Result<Vec<GraspCheck>, SimError> {
    let mut world = SimWorld::new(scene, urdf_text, chain, SimConfig::default())?;
    let mut out = Vec::new();
    for t in scene.targets() {
        // The joint margin along the approach that is reported (the ones tried first are
        // forgotten when another is tried).
        let mut margins: Vec<(&'static str, (f64, usize))> = Vec::new();
        let (reachable, how, q, pe, oe) = reach_watched(
            chain,
            &scene.arm.home_q,
            &t.pose_arm,
            settings,
            &mut |q, name| {
                let m = joint_margin(chain, q);
                match margins.iter_mut().find(|(n, _)| *n == name) {
                    Some((_, worst)) if m.0 < worst.0 => *worst = m,
                    Some(_) => {}
                    None => margins.push((name, m)),
                }
            },
        );
        let joint_margin = margins
            .iter()
            .find(|(n, _)| *n == how)
            .map_or_else(|| self::joint_margin(chain, &q), |(_, m)| *m);
        // The in-leg: from the standoff along the approach back in to the preshape.
        let z = t.pose_arm.rotation * nalgebra::Vector3::z();
        let standoff = Pose::new(
            t.pose_arm.rotation,
            t.pose_arm.translation - z * APPROACH_STANDOFF_M,
        );
        let (q_out, _, _) = approach(chain, &q, &standoff, settings);
        let mut leg = vec![q_out.clone()];
        approach_watched(chain, &q_out, &t.pose_arm, settings, &mut |q| {
            leg.push(q.to_vec())
        });
        let mut approach_clearance_m = f64::INFINITY;
        for q in leg.iter().step_by(3) {
            world.set_joint_positions(q)?;
            approach_clearance_m = approach_clearance_m.min(world.arm_clearance_m(Some(t.object)));
        }
        world.set_joint_positions(&q)?;
        let hits = world.arm_intersections();
        let mut collisions = Vec::new();
        if hits.arm_table {
            collisions.push("table".to_string());
        }
        collisions.extend(
            hits.objects_touched
                .iter()
                .map(|&i| scene.objects[i].id.clone()),
        );
        out.push(GraspCheck {
            label: t.label,
            reachable,
            approach: how,
            position_error_m: pe,
            orientation_error_rad: oe,
            q,
            collisions,
            joint_margin,
            approach_clearance_m,
        });
    }
    Ok(out)
}
