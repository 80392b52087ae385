//! Velocity inverse kinematics of a redundant arm, as the USF lab's controller (SPEC section 4):
//! weighted least norm with joint-limit avoidance (Chan and Dubey 1995) and the
//! singularity-robust inverse (Nakamura), with joint-step limits and stopping at joint limits.
//!
//! # Units of the lab's constants
//! The lab's controller works in millimetres and radians. Its manipulability threshold
//! `w0 = 2e7` and damping gain `k0 = 3.5e5` are in those units. This module works in metres:
//! - `w = sqrt(det(J J^T))`: with three translation rows in mm, `J_mm = D J` where
//!   `D = diag(1000, 1000, 1000, 1, 1, 1)`, so `w_mm = det(D) w = 1e9 w`. Hence
//!   `w0 = 2e7 mm^3 = 2e-2 m^3` ([`IkConfig::w0_m3`]). The ratio `w / w0`, and so `k`, is
//!   the same in both unit systems.
//! - The lab solves `(J_mm W^-1 J_mm^T + k I) x = V_mm`. Substituting `J_mm = D J` and
//!   `V_mm = D V` gives exactly the same `dq` as `(J W^-1 J^T + k D^-2) x = V` in metres: the
//!   damping is `k * 1e-6 m^2` on the translation rows and `k rad^2` on the rotation rows.
//!   [`IkConfig::k0_lab`] keeps the lab's number; [`damping_si`] does the conversion.

use nalgebra::{Matrix6, Vector6};
use serde::{Deserialize, Serialize};

use super::chain::{
    manipulability, rotate_jacobian_in_place, sqrt_det_spd, Chain, ChainWorkspace, JointLimits,
};
use super::pose::{Pose, Twist};
use super::{ArmState, KinematicsError};

/// The frame in which the commanded increment `V_s` is expressed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControlFrame {
    /// The arm's base frame (Eq. 3's mapping); the base-frame Jacobian `J_0` is used.
    #[default]
    Base,
    /// The tool (end-effector) frame (Eq. 4's mapping); `J_e = blockdiag(R^T, R^T) J_0` is used.
    Tool,
}

/// Settings of the velocity IK.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IkConfig {
    /// Manipulability below which the singularity-robust damping switches on, m^3
    /// (the lab's `2e7 mm^3`).
    pub w0_m3: f64,
    /// Damping gain `k0` in the lab's units (mm^2 on translation rows); see the module docs.
    pub k0_lab: f64,
    /// Weighted least norm with the Chan-Dubey joint-limit weights (off: plain damped least squares).
    pub joint_limit_avoidance: bool,
    /// Length of one control interval, seconds: each joint moves at most its speed limit times this.
    pub dt_s: f64,
    /// Switch the damping on from the manipulability of the weighted Jacobian,
    /// `sqrt(det(J W^-1 J^T))`, instead of the lab's `sqrt(det(J J^T))` (default: off, as the
    /// lab). Near a joint limit the heavy weight all but removes that joint, and the rest of the
    /// arm can be singular while `J` is not: the lab's rule then asks the other joints for large
    /// steps and the speed limit slows the whole arm to a crawl. The weighted rule damps instead,
    /// but since `w` of the weighted Jacobian is always the smaller, it damps earlier everywhere,
    /// and the lab's damping (uniform in millimetre units) all but stops rotation once it is on.
    pub weighted_manipulability: bool,
    /// Self-motion towards mid-range **(assumed; the lab's controller had none)**: the
    /// redundant seventh degree of freedom pulls each joint towards the middle of its range at
    /// up to this fraction of its speed limit (at the limit; proportionally less nearer the
    /// middle), projected into the null space of the weighted task so that the tool's motion is
    /// unchanged; only on ticks with a commanded motion, so an idle arm stays still. Without it an operator's long reach drives joints into their limits, where
    /// the weighted least norm can only stop them. 0 switches it off.
    pub null_space_centring: f64,
}

impl Default for IkConfig {
    fn default() -> Self {
        Self {
            w0_m3: 2e7 * 1e-9,
            k0_lab: 3.5e5,
            joint_limit_avoidance: true,
            dt_s: 0.01,
            weighted_manipulability: false,
            null_space_centring: 0.5,
        }
    }
}

impl IkConfig {
    /// Checks that every setting is finite and in range.
    pub fn validate(&self) -> Result<(), KinematicsError> {
        let bad = |field: &'static str, value: f64| KinematicsError::InvalidConfig {
            field,
            value,
            expected: "a finite number above zero",
        };
        if !(self.w0_m3 > 0.0 && self.w0_m3.is_finite()) {
            return Err(bad("w0_m3", self.w0_m3));
        }
        if !(self.k0_lab >= 0.0 && self.k0_lab.is_finite()) {
            return Err(KinematicsError::InvalidConfig {
                field: "k0_lab",
                value: self.k0_lab,
                expected: "a finite number, zero or above",
            });
        }
        if !(self.dt_s > 0.0 && self.dt_s.is_finite()) {
            return Err(bad("dt_s", self.dt_s));
        }
        if !(0.0..=1.0).contains(&self.null_space_centring) {
            return Err(KinematicsError::InvalidConfig {
                field: "null_space_centring",
                value: self.null_space_centring,
                expected: "a fraction from 0 to 1",
            });
        }
        Ok(())
    }
}

/// The singularity-robust damping `k = k0 (1 - w/w0)^2` for `w < w0`, else 0 (lab units).
pub fn sr_damping(w: f64, w0: f64, k0: f64) -> f64 {
    if w < w0 {
        let r = 1.0 - w / w0;
        k0 * r * r
    } else {
        0.0
    }
}

/// The lab's damping `k` (mm units) as the diagonal to add in metres: `k D^-2`.
pub fn damping_si(k_lab: f64) -> Vector6<f64> {
    let kt = k_lab * 1e-6;
    Vector6::new(kt, kt, kt, k_lab, k_lab, k_lab)
}

/// Chan and Dubey's joint-limit performance criterion gradient:
/// `dH/dq = (qmax-qmin)^2 (2q - qmax - qmin) / (4 (qmax-q)^2 (q-qmin)^2)`.
///
/// Zero at mid-range, growing without bound towards either limit; `inf` (with the sign of
/// the side) at or beyond a limit, and 0 for a joint without finite limits.
pub fn joint_limit_gradient(q: f64, limits: &JointLimits) -> f64 {
    if !limits.is_bounded() {
        return 0.0;
    }
    let (lo, hi) = (limits.lower, limits.upper);
    if q >= hi {
        return f64::INFINITY;
    }
    if q <= lo {
        return f64::NEG_INFINITY;
    }
    let range = hi - lo;
    let num = range * range * (2.0 * q - hi - lo);
    let den = 4.0 * (hi - q).powi(2) * (q - lo).powi(2);
    num / den
}

/// What one IK step did, for traces and tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkReport {
    /// The tool pose at the input joint positions.
    pub tool: Pose,
    /// Manipulability `sqrt(det(J J^T))`, m^3 (SI units).
    pub manipulability: f64,
    /// Manipulability of the weighted Jacobian, `sqrt(det(J W^-1 J^T))`, m^3, when the damping
    /// follows it ([`IkConfig::weighted_manipulability`]).
    pub manipulability_weighted: Option<f64>,
    /// The singularity-robust damping `k`, lab units (0 when `w >= w0`).
    pub damping_lab: f64,
    /// Factor (0, 1] by which the whole step was shrunk to respect joint speeds.
    pub step_scale: f64,
    /// How many joints were stopped at a limit they would have passed.
    pub locked_joints: usize,
}

/// The velocity IK with its state (the previous joint-limit gradients of the Chan-Dubey rule).
#[derive(Debug, Clone)]
pub struct VelocityIk {
    config: IkConfig,
    ws: ChainWorkspace,
    prev_grad_abs: Vec<Option<f64>>,
    weights: Vec<f64>,
    winv: Vec<f64>,
    locked: Vec<bool>,
    fixed: Vec<f64>,
    centre: Vec<f64>,
    z: Vec<f64>,
}

impl VelocityIk {
    /// An IK for `chain` with `config` (validated).
    pub fn new(chain: &Chain, config: IkConfig) -> Result<Self, KinematicsError> {
        config.validate()?;
        let n = chain.dof();
        Ok(Self {
            config,
            ws: ChainWorkspace::new(chain),
            prev_grad_abs: vec![None; n],
            weights: vec![1.0; n],
            winv: vec![1.0; n],
            locked: vec![false; n],
            fixed: vec![0.0; n],
            centre: vec![0.0; n],
            z: vec![0.0; n],
        })
    }

    /// The settings.
    pub fn config(&self) -> &IkConfig {
        &self.config
    }

    /// The joint weights `W_jj` used by the last step.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Forgets the joint-limit gradient history (after a jump in the joint state).
    pub fn reset(&mut self) {
        self.prev_grad_abs.iter_mut().for_each(|g| *g = None);
    }

    /// One IK step: the joint increment `dq` (written into `dq`) that moves the tool by the
    /// small increment `v` (metres, radians) expressed in `frame`, from joint positions `q`.
    ///
    /// `dq = W^-1 J^T (J W^-1 J^T + k D^-2)^-1 V`; the whole step is scaled so that no joint
    /// exceeds its speed limit times `dt_s`; a joint that would pass a limit stops at it and the
    /// others are re-solved for the rest of the command. `q + dq` never leaves the limits.
    pub fn solve(
        &mut self,
        chain: &Chain,
        q: &[f64],
        v: &Twist,
        frame: ControlFrame,
        dq: &mut [f64],
    ) -> Result<IkReport, KinematicsError> {
        chain.check_q(q)?;
        let tool = chain.jacobian_into(q, &mut self.ws);
        self.solve_from(chain, q, tool, v, frame, dq)
    }

    /// [`VelocityIk::solve`] from the arm as a tick made it ([`ArmState`]: the joints already
    /// checked, the tool pose and Jacobian already computed), with no second pass of forward
    /// kinematics.
    pub fn solve_at(
        &mut self,
        chain: &Chain,
        arm: &ArmState,
        v: &Twist,
        frame: ControlFrame,
        dq: &mut [f64],
    ) -> Result<IkReport, KinematicsError> {
        if arm.q().len() != chain.dof() || self.ws.j0.ncols() != chain.dof() {
            return Err(KinematicsError::JointCount {
                expected: chain.dof(),
                got: arm.q().len(),
            });
        }
        self.ws.j0.copy_from(arm.jacobian());
        self.solve_from(chain, arm.q(), *arm.tool(), v, frame, dq)
    }

    /// The step, the Jacobian at `q` (whose tool pose is `tool`) in the workspace.
    fn solve_from(
        &mut self,
        chain: &Chain,
        q: &[f64],
        tool: Pose,
        v: &Twist,
        frame: ControlFrame,
        dq: &mut [f64],
    ) -> Result<IkReport, KinematicsError> {
        super::chain::check_joint_count(chain.dof(), dq.len())?;
        super::chain::check_finite("commanded increment", v.iter())?;
        let n = chain.dof();
        if frame == ControlFrame::Tool {
            rotate_jacobian_in_place(&tool.rotation.inverse(), &mut self.ws.j0);
        }
        let j = &self.ws.j0;
        let w = manipulability(j);

        // Chan-Dubey weights: 1 + |dH/dq| while |dH/dq| grows, 1 once it falls.
        for (i, joint) in chain.joints.iter().enumerate() {
            let weight = if self.config.joint_limit_avoidance && joint.limits.is_bounded() {
                let g = joint_limit_gradient(q[i], &joint.limits).abs();
                let rising = self.prev_grad_abs[i].is_none_or(|prev| g >= prev);
                self.prev_grad_abs[i] = Some(g);
                if !g.is_finite() {
                    // At or past a limit: free here; the lock loop below holds it if it
                    // would move further out.
                    1.0
                } else if rising {
                    1.0 + g
                } else {
                    1.0
                }
            } else {
                1.0
            };
            self.weights[i] = weight;
            self.winv[i] = 1.0 / weight;
            self.locked[i] = false;
            self.fixed[i] = 0.0;
        }

        let w_weighted = if self.config.weighted_manipulability {
            Some(sqrt_det_spd(weighted_gram(
                j,
                &self.winv,
                &Vector6::zeros(),
            )))
        } else {
            None
        };
        let w_damping = w_weighted.unwrap_or(w);
        let k_lab = sr_damping(w_damping, self.config.w0_m3, self.config.k0_lab);
        let damping = damping_si(k_lab);

        // The centring self-motion (zero for joints without finite limits), only while the tool
        // is commanded to move: with no command the arm stays still.
        let commanded = v.iter().any(|x| *x != 0.0);
        for (i, joint) in chain.joints.iter().enumerate() {
            let l = &joint.limits;
            self.centre[i] = if commanded
                && self.config.null_space_centring > 0.0
                && l.is_bounded()
                && l.upper > l.lower
            {
                let half = 0.5 * (l.upper - l.lower);
                let off = ((q[i] - (l.lower + half)) / half).clamp(-1.0, 1.0);
                -self.config.null_space_centring * off * l.velocity.min(1e3) * self.config.dt_s
            } else {
                0.0
            };
        }

        // Solve, shrink the whole step to the joint speeds (keeping the tool's direction of
        // motion), then hold at its limit any joint that would pass one and re-solve the rest
        // for what remains of the command.
        let mut locked_joints = 0;
        let mut step_scale: f64 = 1.0;
        for _ in 0..=n {
            let mut v_rem = *v;
            for (i, col) in j.column_iter().enumerate() {
                if self.locked[i] {
                    v_rem -= col * self.fixed[i];
                }
            }
            for (z, (c, locked)) in self.z.iter_mut().zip(self.centre.iter().zip(&self.locked)) {
                *z = if *locked { 0.0 } else { *c };
            }
            solve_weighted(j, &self.winv, &damping, &v_rem, &self.z, dq);
            step_scale = 1.0;
            for (i, joint) in chain.joints.iter().enumerate() {
                if self.locked[i] {
                    dq[i] = self.fixed[i];
                }
                let max_step = joint.limits.velocity * self.config.dt_s;
                let a = dq[i].abs();
                if a > max_step {
                    step_scale = step_scale.min(max_step / a);
                }
            }
            let mut newly_locked = false;
            for (i, joint) in chain.joints.iter().enumerate() {
                let next = q[i] + step_scale * dq[i];
                if self.locked[i] || joint.limits.contains(next) {
                    continue;
                }
                self.locked[i] = true;
                self.winv[i] = 0.0;
                self.fixed[i] = if next > joint.limits.upper {
                    (joint.limits.upper - q[i]).max(0.0)
                } else {
                    (joint.limits.lower - q[i]).min(0.0)
                };
                locked_joints += 1;
                newly_locked = true;
            }
            if !newly_locked {
                break;
            }
        }
        for (i, joint) in chain.joints.iter().enumerate() {
            dq[i] *= step_scale;
            // Never leave the limits, whatever rounding did; a joint already outside (measured
            // after a push) may move back in but not further out.
            let (lo, hi) = (joint.limits.lower, joint.limits.upper);
            if joint.limits.contains(q[i]) {
                dq[i] = (q[i] + dq[i]).clamp(lo, hi) - q[i];
            } else if (q[i] > hi && dq[i] > 0.0) || (q[i] < lo && dq[i] < 0.0) {
                dq[i] = 0.0;
            }
        }
        Ok(IkReport {
            tool,
            manipulability: w,
            manipulability_weighted: w_weighted,
            damping_lab: k_lab,
            step_scale,
            locked_joints,
        })
    }
}

/// `J W^-1 J^T + diag(damping)`.
#[inline]
fn weighted_gram(
    j: &nalgebra::Matrix6xX<f64>,
    winv: &[f64],
    damping: &Vector6<f64>,
) -> Matrix6<f64> {
    let mut a = Matrix6::from_diagonal(damping);
    for (c, col) in j.column_iter().enumerate() {
        let wi = winv[c];
        if wi == 0.0 {
            continue;
        }
        for r in 0..6 {
            let s = wi * col[r];
            for cc in r..6 {
                a[(r, cc)] += s * col[cc];
            }
        }
    }
    for r in 0..6 {
        for cc in 0..r {
            a[(r, cc)] = a[(cc, r)];
        }
    }
    a
}

/// `dq = W^-1 J^T A^-1 v + (z - W^-1 J^T A^-1 J z)` with `A = J W^-1 J^T + diag(damping)`: the
/// weighted least-norm step plus the self-motion `z` projected into the task's null space; a
/// tiny extra damping if `A` is not positive definite (every joint held, or an exact
/// singularity with `k = 0`).
fn solve_weighted(
    j: &nalgebra::Matrix6xX<f64>,
    winv: &[f64],
    damping: &Vector6<f64>,
    v: &Twist,
    z: &[f64],
    dq: &mut [f64],
) {
    let mut a = weighted_gram(j, winv, damping);
    let mut eps = 1e-12 * (a.trace().abs() + 1.0);
    let jz: Vector6<f64> = j
        .column_iter()
        .zip(z)
        .fold(Vector6::zeros(), |acc, (col, zi)| acc + col * *zi);
    let rhs = v - jz;
    let x = loop {
        if let Some(ch) = a.cholesky() {
            break ch.solve(&rhs);
        }
        if !eps.is_finite() || eps > 1e6 {
            break Vector6::zeros();
        }
        for i in 0..6 {
            a[(i, i)] += eps;
        }
        eps *= 100.0;
    };
    // W^-1 J^T A^-1 (v - J z) + z: the task step and the projected self-motion together.
    for (c, col) in j.column_iter().enumerate() {
        dq[c] = winv[c] * col.dot(&x) + z[c];
    }
}
