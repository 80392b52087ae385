//! The synthetic operator's tick.

use std::hint::black_box;

use intent_teleop::kinematics::{ControlFrame, DhTable, Pose};

use super::*;

/// One tick of the synthetic operator (default subject) in closed loop with a kinematic arm
/// moving towards a fixed goal: delayed view, perception and motor noise, submovement
/// planning and clutching. The arm's poses are precomputed, so only the operator is timed.
pub struct OperatorTick {
    operator: intent_teleop::operator::SyntheticOperator,
    tools: Vec<Pose>,
    goal: Pose,
    seed: u64,
    i: usize,
}

impl OperatorTick {
    /// The workload, from `seed`.
    pub fn new(seed: u64) -> Self {
        let chain = DhTable::wmra7().to_chain();
        let start = chain
            .fk(&[1.2, 0.6, 0.1, 1.4, 0.2, 0.7, 0.1])
            .expect("seven joints");
        let goal = chain
            .fk(&[1.0, 0.7, 0.2, 1.2, 0.1, 0.9, 0.3])
            .expect("seven joints");
        // A tool sliding from start towards the goal and back, 1000 ticks each way.
        let tools = (0..2000)
            .map(|k| {
                let s = if k < 1000 { k } else { 2000 - k } as f64 / 1000.0;
                let rot = start.rotation
                    * nalgebra::Rotation3::from_scaled_axis(
                        (start.rotation.inverse() * goal.rotation).scaled_axis() * s,
                    );
                Pose::new(rot, start.translation.lerp(&goal.translation, s))
            })
            .collect();
        Self {
            operator: Self::operator(seed),
            tools,
            goal,
            seed,
            i: 0,
        }
    }

    fn operator(seed: u64) -> intent_teleop::operator::SyntheticOperator {
        intent_teleop::operator::SyntheticOperator::new(
            &intent_teleop::operator::SubjectProfile::default(),
            &intent_teleop::teleop::FrameMapping::new(ControlFrame::Base),
            &intent_teleop::teleop::OmniConfig::default(),
            seed,
        )
        .expect("the default subject is valid")
    }
}

impl Workload for OperatorTick {
    fn target(&self) -> Target {
        Target::new("operator_tick", 2000.0)
    }
    #[inline]
    fn run_once(&mut self) {
        use intent_teleop::operator::InputSource;
        let k = self.i % self.tools.len();
        self.i = self.i.wrapping_add(1);
        let view = intent_teleop::operator::OperatorView {
            t_s: self.i as f64 * 0.01,
            tool: self.tools[k],
            target: Some(self.goal),
            surroundings: None,
            changes_of_mind: 0,
        };
        if self.operator.next_sample(black_box(&view)).is_none() {
            // Gave up at the timeout: start a new trial.
            self.operator = Self::operator(self.seed);
        }
    }
}
