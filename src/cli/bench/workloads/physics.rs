//! The physics step of the default scene, and how closely its arm follows its motors' targets.

use std::hint::black_box;

use intent_teleop::kinematics::Chain;

use super::*;

/// The most a joint of [`PhysicsStep`]'s arm lags its moving target, rad: `max |q(t) - q*(t)|`
/// over every joint and step from 0.5 s to `duration_s`, the joints at the end of a step
/// against the target at that time (as the MuJoCo peer script, `physics_mujoco.py`, measures
/// MuJoCo on the same workload).
pub fn physics_tracking_rad(duration_s: f64) -> f64 {
    let mut w = PhysicsStep::new();
    let steps = (duration_s * 1e3).round() as usize;
    let mut worst: f64 = 0.0;
    for k in 0..steps {
        let q_target = w.target(k + 1);
        w.run_once();
        if k >= 500 {
            for (q, t) in w.world.joint_positions().iter().zip(&q_target) {
                worst = worst.max((q - t).abs());
            }
        }
    }
    worst
}

/// One physics step of the default scene (arm, gripper, table, six objects) at 1 kHz, the arm's
/// motors following home plus slow sinusoids.
pub struct PhysicsStep {
    world: intent_teleop::sim::SimWorld,
    home: Vec<f64>,
    k: usize,
}

/// The default scene and the arm, for workloads and tests that need a whole world.
pub const DEFAULT_SCENE_TOML: &str = include_str!("../../../../scenes/default.toml");
/// The remote arm's URDF as shipped.
pub const WMRA7_URDF: &str = include_str!("../../../../scenes/robots/wmra7.urdf");

impl PhysicsStep {
    /// The workload (deterministic: no random inputs).
    pub fn new() -> Self {
        let scene = intent_teleop::scene::Scene::from_toml_str(DEFAULT_SCENE_TOML)
            .expect("the shipped default scene parses");
        let chain = Chain::from_urdf_str(WMRA7_URDF, &scene.arm.base_link, &scene.arm.tip_link)
            .expect("the shipped arm loads");
        let world = intent_teleop::sim::SimWorld::new(
            &scene,
            WMRA7_URDF,
            &chain,
            intent_teleop::sim::SimConfig::default(),
        )
        .expect("the shipped scene builds");
        Self {
            world,
            home: scene.arm.home_q.clone(),
            k: 0,
        }
    }
}

impl Default for PhysicsStep {
    fn default() -> Self {
        Self::new()
    }
}

impl Workload for PhysicsStep {
    fn target(&self) -> Target {
        // Ahead of MuJoCo on the same workload (its C rollout measured 6.6-9.7 us a step here).
        Target::new("physics_step", 8_000.0)
    }
    fn run_once(&mut self) {
        // A slow 4-second cycle, so the arm keeps moving but stays near home.
        let t = (self.k % 4000) as f64 * 1e-3;
        self.k += 1;
        let w = 2.0 * std::f64::consts::PI / 4.0;
        let q: Vec<f64> = self.home.iter().map(|h| h + 0.1 * (w * t).sin()).collect();
        let qd: Vec<f64> = self.home.iter().map(|_| 0.1 * w * (w * t).cos()).collect();
        let _ = self.world.set_joint_targets(&q, &qd);
        self.world.step();
        black_box(self.world.contacts());
    }
    fn quality(&self) -> Option<Quality> {
        Some(Quality {
            name: "physics_step_tracking",
            value: physics_tracking_rad(8.0) * 1e3,
            at_most: 0.4,
            unit: "mrad",
        })
    }
}

impl PhysicsStep {
    /// The joint targets of step `k`, as `run_once` commands them.
    fn target(&self, k: usize) -> Vec<f64> {
        let t = (k % 4000) as f64 * 1e-3;
        let w = 2.0 * std::f64::consts::PI / 4.0;
        self.home.iter().map(|h| h + 0.1 * (w * t).sin()).collect()
    }
}
