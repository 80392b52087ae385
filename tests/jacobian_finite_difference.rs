//! The geometric Jacobians equal central finite differences of forward kinematics: the
//! translation rows the derivative of the tool position, the rotation rows the angular rate
//! `(w(q+h) - w(q-h)) / 2h` read through Eq. 14, for revolute and prismatic joints alike.

mod common;

use intent_teleop::kinematics::{rotation_increment, Chain, DhTable, Pose};
use nalgebra::Matrix6xX;
use rand::RngExt;

fn finite_difference(chain: &Chain, q: &[f64], h: f64) -> Matrix6xX<f64> {
    let mut j = Matrix6xX::zeros(chain.dof());
    for c in 0..chain.dof() {
        let mut qp = q.to_vec();
        let mut qm = q.to_vec();
        qp[c] += h;
        qm[c] -= h;
        let tp = chain.fk(&qp).unwrap();
        let tm = chain.fk(&qm).unwrap();
        let dp = (tp.translation - tm.translation) / (2.0 * h);
        // Rotation from tm to tp expressed in the base frame, divided by the step.
        let dw = rotation_increment(&tm, &tp) / (2.0 * h);
        for r in 0..3 {
            j[(r, c)] = dp[r];
            j[(r + 3, c)] = dw[r];
        }
    }
    j
}

fn check(chain: &Chain, seed: u64) {
    let mut rng = common::rng(seed);
    for _ in 0..50 {
        let q: Vec<f64> = chain
            .joints
            .iter()
            .map(|j| {
                let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
                rng.random_range(lo..hi)
            })
            .collect();
        let (tool, j0) = chain.jacobian(&q).unwrap();
        let fd = finite_difference(chain, &q, 1e-6);
        let err = (&j0 - &fd).abs().max();
        assert!(
            err < 1e-7,
            "J0 differs from finite differences by {err:e} at {q:?}"
        );
        // J_e = blockdiag(R^T, R^T) J_0, checked against FD in the tool frame.
        let (_, je) = chain.jacobian_tool(&q).unwrap();
        let rt = tool.rotation.inverse();
        for c in 0..chain.dof() {
            let v = rt * fd.fixed_view::<3, 1>(0, c).into_owned();
            let w = rt * fd.fixed_view::<3, 1>(3, c).into_owned();
            for r in 0..3 {
                assert!((je[(r, c)] - v[r]).abs() < 1e-7);
                assert!((je[(r + 3, c)] - w[r]).abs() < 1e-7);
            }
        }
    }
    let _ = Pose::identity();
}

#[test]
fn dh_arm() {
    check(&DhTable::wmra7().to_chain(), 1);
}

#[test]
fn panda_with_prismatic_finger() {
    let text =
        std::fs::read_to_string(common::path("tests/fixtures/kinematics/panda.urdf")).unwrap();
    check(
        &Chain::from_urdf_str(&text, "panda_link0", "panda_leftfinger").unwrap(),
        2,
    );
}
