//! At and near singular configurations (arm stretched, elbow straight) the IK step stays finite
//! and bounded by the joint speed limits, the singularity-robust damping switches on as
//! `k0 (1 - w/w0)^2`, and the lab's millimetre constants are converted exactly: the step equals
//! the one computed in millimetres with the lab's numbers.

mod common;

use intent_teleop::kinematics::{
    manipulability, ControlFrame, DhTable, IkConfig, Twist, VelocityIk,
};
use nalgebra::{DMatrix, DVector};
use rand::RngExt;

fn singular_configs() -> Vec<[f64; 7]> {
    vec![
        [0.0; 7],                               // fully stretched
        [1.2, 0.4, 0.3, 0.0, 0.5, 0.6, 0.1],    // elbow straight
        [0.5, 0.0, 0.0, 0.0, 0.0, 0.6, 0.0],    // stretched with the wrist bent
        [0.0, 0.0, 1e-9, 1e-9, 0.0, 1e-9, 0.0], // a hair from q = 0 (clamped in limits)
    ]
}

#[test]
fn steps_are_finite_and_bounded_at_singularities() {
    let dh = DhTable::wmra7();
    let chain = dh.to_chain();
    let cfg = IkConfig::default();
    let mut rng = common::rng(21);
    for q in singular_configs() {
        let q: Vec<f64> = q
            .iter()
            .zip(&dh.limits)
            .map(|(v, l)| v.clamp(l.lower, l.upper))
            .collect();
        let (_, j0) = chain.jacobian(&q).unwrap();
        assert!(manipulability(&j0) < 0.01, "{q:?} is not near-singular");
        let mut ik = VelocityIk::new(&chain, cfg).unwrap();
        for scale in [1e-4, 1e-2, 1.0, 100.0] {
            for _ in 0..20 {
                let v = Twist::from_fn(|_, _| scale * rng.random_range(-1.0..1.0));
                let mut dq = [0.0; 7];
                let rep = ik
                    .solve(&chain, &q, &v, ControlFrame::Base, &mut dq)
                    .unwrap();
                assert!(
                    rep.damping_lab > 0.0,
                    "damping off at w = {}",
                    rep.manipulability
                );
                for (i, d) in dq.iter().enumerate() {
                    assert!(d.is_finite());
                    assert!(
                        d.abs() <= 0.9 * cfg.dt_s * (1.0 + 1e-12),
                        "joint {i} step {d}"
                    );
                }
            }
        }
    }
}

#[test]
fn damping_follows_the_sr_law() {
    let chain = DhTable::wmra7().to_chain();
    let cfg = IkConfig::default();
    let mut ik = VelocityIk::new(&chain, cfg).unwrap();
    let mut dq = [0.0; 7];
    let v = Twist::new(1e-3, 0.0, 0.0, 0.0, 0.0, 0.0);
    // Exactly singular: w = 0, so k = k0.
    let rep = ik
        .solve(&chain, &[0.0; 7], &v, ControlFrame::Base, &mut dq)
        .unwrap();
    assert_eq!(rep.manipulability, 0.0);
    assert_eq!(rep.damping_lab, cfg.k0_lab);
    // Well-conditioned: no damping.
    let q = [std::f64::consts::FRAC_PI_2, 0.5, 0.0, 1.2, 0.0, 0.8, 0.0];
    let rep = ik
        .solve(&chain, &q, &v, ControlFrame::Base, &mut dq)
        .unwrap();
    assert!(rep.manipulability > cfg.w0_m3);
    assert_eq!(rep.damping_lab, 0.0);
    // In between: k0 (1 - w/w0)^2, with w of J itself (the lab's rule, the default) or of the
    // weighted Jacobian when asked.
    let q = [0.6, 0.2, 0.1, 0.25, 0.1, 0.6, 0.0];
    let rep = ik
        .solve(&chain, &q, &v, ControlFrame::Base, &mut dq)
        .unwrap();
    let w = rep.manipulability;
    assert!(w > 0.0 && w < cfg.w0_m3, "w = {w}");
    let want = cfg.k0_lab * (1.0 - w / cfg.w0_m3).powi(2);
    assert!((rep.damping_lab - want).abs() < 1e-9 * want);
    let weighted = IkConfig {
        weighted_manipulability: true,
        ..cfg
    };
    let rep = VelocityIk::new(&chain, weighted)
        .unwrap()
        .solve(&chain, &q, &v, ControlFrame::Base, &mut dq)
        .unwrap();
    let w = rep.manipulability_weighted.unwrap();
    assert!(w > 0.0 && w <= rep.manipulability);
    let want = cfg.k0_lab * (1.0 - w / cfg.w0_m3).powi(2);
    assert!((rep.damping_lab - want).abs() < 1e-9 * want);
}

#[test]
fn si_step_equals_the_lab_millimetre_computation() {
    // dq = W^-1 J_mm^T (J_mm W^-1 J_mm^T + k I)^-1 V_mm with J_mm, V_mm in millimetres and the
    // lab's k, computed here independently with dense nalgebra.
    let chain = DhTable::wmra7().to_chain();
    let cfg = IkConfig {
        joint_limit_avoidance: true,
        dt_s: 10.0,
        null_space_centring: 0.0,
        ..IkConfig::default()
    };
    let q = [0.6, 0.2, 0.1, 0.25, 0.1, 0.6, 0.0];
    let v = Twist::new(4e-4, -2e-4, 1e-4, 2e-3, 1e-3, -1e-3);
    let mut ik = VelocityIk::new(&chain, cfg).unwrap();
    let mut dq = [0.0; 7];
    let rep = ik
        .solve(&chain, &q, &v, ControlFrame::Base, &mut dq)
        .unwrap();
    assert!(rep.damping_lab > 1.0 && rep.step_scale == 1.0 && rep.locked_joints == 0);
    let w_mm = rep.manipulability * 1e9;
    let k = 3.5e5 * (1.0 - w_mm / 2e7).powi(2);
    assert!((k - rep.damping_lab).abs() < 1e-6 * k);
    let (_, j0) = chain.jacobian(&q).unwrap();
    let mut j_mm = DMatrix::from_fn(6, 7, |r, c| j0[(r, c)]);
    let mut v_mm = DVector::from_fn(6, |r, _| v[r]);
    for r in 0..3 {
        j_mm.row_mut(r).scale_mut(1000.0);
        v_mm[r] *= 1000.0;
    }
    let winv = DMatrix::from_diagonal(&DVector::from_iterator(
        7,
        ik.weights().iter().map(|w| 1.0 / w),
    ));
    let a = &j_mm * &winv * j_mm.transpose() + DMatrix::identity(6, 6) * k;
    let x = a.lu().solve(&v_mm).unwrap();
    let want = &winv * j_mm.transpose() * x;
    for i in 0..7 {
        assert!(
            (dq[i] - want[i]).abs() < 1e-9 * want.amax(),
            "joint {i}: {} vs {}",
            dq[i],
            want[i]
        );
    }
}
