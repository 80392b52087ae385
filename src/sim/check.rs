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
    /// How the approach went.
    pub approach: Approach,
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

/// How a reach goes from home to the goal: straight there, or one channel first, as an
/// operator may.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Approach {
    /// Translation and rotation together (`direct`).
    Direct,
    /// To the goal's position at the start's orientation, then turning (`translate-then-rotate`).
    TranslateThenRotate,
    /// To the goal's orientation at the start's position, then moving (`rotate-then-translate`).
    RotateThenTranslate,
}

impl Approach {
    /// Its name in `scene check`'s table.
    pub fn name(self) -> &'static str {
        match self {
            Approach::Direct => "direct",
            Approach::TranslateThenRotate => "translate-then-rotate",
            Approach::RotateThenTranslate => "rotate-then-translate",
        }
    }
}

impl std::fmt::Display for Approach {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

/// Where a reach ended ([`reach`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Reach {
    /// Whether it got to the goal within the tolerances.
    pub reached: bool,
    /// The approach that got there, or else the one that ended nearest (position error plus
    /// orientation error).
    pub approach: Approach,
    /// The joint positions it ended at.
    pub q: Vec<f64>,
    /// Remaining position error, m.
    pub position_error_m: f64,
    /// Remaining orientation error, rad.
    pub orientation_error_rad: f64,
}

impl Reach {
    fn of(reached: bool, approach: Approach, (q, pe, oe): (Vec<f64>, f64, f64)) -> Self {
        Self {
            reached,
            approach,
            q,
            position_error_m: pe,
            orientation_error_rad: oe,
        }
    }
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
pub fn reach(chain: &Chain, home: &[f64], goal: &Pose, s: &ReachSettings) -> Reach {
    reach_watched(chain, home, goal, s, &mut |_, _| {})
}

/// [`reach`], showing `watch` the joints at every tick of the approach that is returned (and
/// of the ones tried before it).
pub fn reach_watched(
    chain: &Chain,
    home: &[f64],
    goal: &Pose,
    s: &ReachSettings,
    watch: &mut dyn FnMut(&[f64], Approach),
) -> Reach {
    let ok = |pe: f64, oe: f64| pe < s.tolerance_m && oe < s.tolerance_rad;
    let direct = approach_watched(chain, home, goal, s, &mut |q| watch(q, Approach::Direct));
    if ok(direct.1, direct.2) {
        return Reach::of(true, Approach::Direct, direct);
    }
    let mut best = Reach::of(false, Approach::Direct, direct);
    let Ok(start) = chain.fk(home) else {
        return best;
    };
    for (how, via) in [
        (
            Approach::TranslateThenRotate,
            Pose::new(start.rotation, goal.translation),
        ),
        (
            Approach::RotateThenTranslate,
            Pose::new(goal.rotation, start.translation),
        ),
    ] {
        let (q1, _, _) = approach_watched(chain, home, &via, s, &mut |q| watch(q, how));
        let end = approach_watched(chain, &q1, goal, s, &mut |q| watch(q, how));
        let (pe, oe) = (end.1, end.2);
        if ok(pe, oe) {
            return Reach::of(true, how, end);
        }
        if pe + oe < best.position_error_m + best.orientation_error_rad {
            best = Reach::of(false, how, end);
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
        let mut margins: Vec<(Approach, (f64, usize))> = Vec::new();
        let Reach {
            reached,
            approach: how,
            q,
            position_error_m,
            orientation_error_rad,
        } = reach_watched(
            chain,
            &scene.arm.home_q,
            &t.pose_arm,
            settings,
            &mut |q, way| {
                let m = joint_margin(chain, q);
                match margins.iter_mut().find(|(n, _)| *n == way) {
                    Some((_, worst)) if m.0 < worst.0 => *worst = m,
                    Some(_) => {}
                    None => margins.push((way, m)),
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
            reachable: reached,
            approach: how,
            position_error_m,
            orientation_error_rad,
            q,
            collisions,
            joint_margin,
            approach_clearance_m,
        });
    }
    Ok(out)
}
