//! The arm at its measured joints, made once a tick: the joints (checked once), the tool pose
//! and the base-frame Jacobian from one forward pass, read by every stage that needs them.

use nalgebra::Matrix6xX;

use super::{Chain, ChainWorkspace, KinematicsError, Pose};

/// The arm at joint positions `q`: the tool pose (base frame) and the base-frame Jacobian
/// `J0`, both from one pass of forward kinematics.
///
/// ```
/// use intent_teleop::kinematics::{ArmState, DhTable};
/// let chain = DhTable::wmra7().to_chain();
/// let q = [0.1, 0.2, 0.0, 1.2, 0.0, 0.5, 0.0];
/// let arm = ArmState::new(&chain, &q)?;
/// assert_eq!(*arm.tool(), chain.fk(&q)?);
/// assert_eq!(arm.jacobian(), &chain.jacobian(&q)?.1);
/// # Ok::<(), intent_teleop::kinematics::KinematicsError>(())
/// ```
#[derive(Debug, Clone)]
pub struct ArmState {
    q: Vec<f64>,
    tool: Pose,
    ws: ChainWorkspace,
}

impl ArmState {
    /// The arm of `chain` at `q`.
    pub fn new(chain: &Chain, q: &[f64]) -> Result<Self, KinematicsError> {
        let mut arm = Self {
            q: Vec::with_capacity(chain.dof()),
            tool: Pose::identity(),
            ws: ChainWorkspace::new(chain),
        };
        arm.update(chain, q)?;
        Ok(arm)
    }

    /// An arm of no joints, a placeholder until [`ArmState::update`].
    pub(crate) fn empty() -> Self {
        Self {
            q: Vec::new(),
            tool: Pose::identity(),
            ws: ChainWorkspace {
                frames: Vec::new(),
                j0: Matrix6xX::zeros(0),
            },
        }
    }

    /// Moves the arm to `q` (the same chain's joints; the buffers are reused).
    pub fn update(&mut self, chain: &Chain, q: &[f64]) -> Result<(), KinematicsError> {
        chain.check_q(q)?;
        if self.ws.frames.len() != chain.dof() {
            self.ws = ChainWorkspace::new(chain);
        }
        self.q.clear();
        self.q.extend_from_slice(q);
        self.tool = chain.jacobian_into(q, &mut self.ws);
        Ok(())
    }

    /// The joint positions, rad (or m for a prismatic joint).
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// The tool pose, arm base frame.
    pub fn tool(&self) -> &Pose {
        &self.tool
    }

    /// The base-frame Jacobian `J0` (rows `vx vy vz wx wy wz`, a column per joint).
    pub fn jacobian(&self) -> &Matrix6xX<f64> {
        &self.ws.j0
    }

    /// Every joint's child frame, base frame, base first.
    pub fn frames(&self) -> &[Pose] {
        &self.ws.frames
    }
}
