//! The IK tick and the whole teleoperation tick.

use std::hint::black_box;

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use intent_teleop::kinematics::{Chain, ControlFrame, DhTable, IkConfig, Pose, Twist, VelocityIk};
use intent_teleop::teleop::{TeleopConfig, TeleopPipeline};

use super::*;

/// One IK tick of the 7-DOF arm: FK, Jacobian, manipulability, Chan-Dubey weights and the
/// WLN + SR solve, on a seeded stream of joint states and commanded increments.
pub struct IkTick {
    chain: Chain,
    ik: VelocityIk,
    qs: Vec<[f64; 7]>,
    vs: Vec<Twist>,
    dq: [f64; 7],
    i: usize,
}

impl IkTick {
    /// The workload, from `seed`.
    pub fn new(seed: u64) -> Self {
        let dh = DhTable::wmra7();
        let chain = dh.to_chain();
        let ik =
            VelocityIk::new(&chain, IkConfig::default()).expect("default IK settings are valid");
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let qs = joint_states(&dh, &mut rng);
        let vs = increments(&mut rng);
        Self {
            chain,
            ik,
            qs,
            vs,
            dq: [0.0; 7],
            i: 0,
        }
    }
}

impl Workload for IkTick {
    fn target(&self) -> Target {
        Target::new("ik_tick", 1000.0)
    }
    #[inline]
    fn run_once(&mut self) {
        let k = next_of_256(&mut self.i);
        let report = self.ik.solve(
            &self.chain,
            black_box(&self.qs[k]),
            black_box(&self.vs[k]),
            ControlFrame::Base,
            &mut self.dq,
        );
        black_box((&report, &self.dq));
    }
}

/// One teleoperation tick: clutched increment (Eqs. 8-14), mapping (Eq. 16), directions to the
/// target and scaling (Eqs. 18-39), and the IK step, on a seeded stylus random walk.
pub struct PipelineTick {
    pipeline: TeleopPipeline,
    qs: Vec<[f64; 7]>,
    stylus: Vec<Pose>,
    goal: Pose,
    i: usize,
}

impl PipelineTick {
    /// The workload, from `seed`.
    pub fn new(seed: u64) -> Self {
        let dh = DhTable::wmra7();
        let chain = dh.to_chain();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let qs = joint_states(&dh, &mut rng);
        let mut p = nalgebra::Vector3::zeros();
        let mut r = nalgebra::Rotation3::identity();
        let stylus = (0..256)
            .map(|_| {
                p += nalgebra::Vector3::from_fn(|_, _| rng.random_range(-1e-3..1e-3));
                r = nalgebra::Rotation3::from_scaled_axis(nalgebra::Vector3::from_fn(|_, _| {
                    rng.random_range(-5e-3..5e-3)
                })) * r;
                Pose::new(r, p)
            })
            .collect();
        let goal = chain
            .fk(&[1.2, 0.6, 0.1, 1.4, 0.2, 0.7, 0.1])
            .expect("seven joints");
        let pipeline = TeleopPipeline::new(chain, TeleopConfig::default())
            .expect("default teleoperation settings are valid");
        Self {
            pipeline,
            qs,
            stylus,
            goal,
            i: 0,
        }
    }
}

impl Workload for PipelineTick {
    fn target(&self) -> Target {
        Target::new("pipeline_tick", 1500.0)
    }
    #[inline]
    fn run_once(&mut self) {
        let k = next_of_256(&mut self.i);
        let trace = self.pipeline.tick(
            black_box(&self.stylus[k]),
            true,
            black_box(&self.qs[k]),
            Some(&self.goal),
        );
        let _ = black_box(trace.map(|t| t.command.dq[0]));
    }
}
