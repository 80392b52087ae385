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
}

impl GraspCheck {
    /// Reachable and collision-free.
    pub fn ok(&self) -> bool {
        self.reachable && self.collisions.is_empty()
    }
}

/// Closed-loop velocity IK from `q0` towards `goal` in straight steps; the final joints and errors.
pub fn approach(chain: &Chain, q0: &[f64], goal: &Pose, s: &ReachSettings) -> (Vec<f64>, f64, f64) {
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
    let ok = |pe: f64, oe: f64| pe < s.tolerance_m && oe < s.tolerance_rad;
    let (q, pe, oe) = approach(chain, home, goal, s);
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
        let (q1, _, _) = approach(chain, home, &via, s);
        let (q2, pe, oe) = approach(chain, &q1, goal, s);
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
        let (reachable, how, q, pe, oe) = reach(chain, &scene.arm.home_q, &t.pose_arm, settings);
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
        });
    }
    Ok(out)
}
