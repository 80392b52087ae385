//! Joints never pass their limits, whatever the IK is asked; a joint driven into a limit stops
//! there; and the Chan-Dubey weight grows towards a limit and resets to 1 moving away.

mod common;

use intent_teleop::kinematics::{
    joint_limit_gradient, ControlFrame, DhTable, IkConfig, JointLimits, Twist, VelocityIk,
};
use rand::RngExt;

#[test]
fn random_commands_never_pass_a_limit() {
    let dh = DhTable::wmra7();
    let chain = dh.to_chain();
    let mut rng = common::rng(31);
    let mut locked_seen = 0;
    for frame in [ControlFrame::Base, ControlFrame::Tool] {
        let mut ik = VelocityIk::new(&chain, IkConfig::default()).unwrap();
        let mut q = vec![std::f64::consts::FRAC_PI_2, 0.5, 0.0, 1.2, 0.0, 0.8, 0.0];
        // A persistent direction, changed now and then, drives joints into their limits.
        let mut v = Twist::zeros();
        let mut dq = vec![0.0; 7];
        for tick in 0..20_000 {
            if tick % 400 == 0 {
                v = Twist::from_fn(
                    |r, _| if r < 3 { 0.01 } else { 0.05 } * rng.random_range(-1.0..1.0),
                );
            }
            let rep = ik.solve(&chain, &q, &v, frame, &mut dq).unwrap();
            locked_seen += rep.locked_joints;
            for (i, l) in dh.limits.iter().enumerate() {
                q[i] += dq[i];
                assert!(
                    q[i] >= l.lower && q[i] <= l.upper,
                    "joint {i} at {} left [{}, {}]",
                    q[i],
                    l.lower,
                    l.upper
                );
            }
        }
    }
    assert!(
        locked_seen > 0,
        "the walk never reached a limit: the test did not test"
    );
}

#[test]
fn a_joint_driven_into_its_limit_stops_there() {
    let dh = DhTable::wmra7();
    let chain = dh.to_chain();
    let cfg = IkConfig {
        joint_limit_avoidance: false,
        null_space_centring: 0.0,
        ..IkConfig::default()
    };
    let mut ik = VelocityIk::new(&chain, cfg).unwrap();
    // Joint 6's lower limit is 5 degrees; start just above it and push the wrist to straighten.
    let mut q = vec![std::f64::consts::FRAC_PI_2, 0.5, 0.0, 1.2, 0.0, 0.09, 0.0];
    let mut dq = vec![0.0; 7];
    let (_, j0) = chain.jacobian(&q).unwrap();
    // The motion that joint 6 alone would make going down.
    let v = Twist::from_fn(|r, _| -j0[(r, 5)] * 0.005);
    for _ in 0..200 {
        ik.solve(&chain, &q, &v, ControlFrame::Base, &mut dq)
            .unwrap();
        for i in 0..7 {
            q[i] += dq[i];
        }
    }
    assert!(
        (q[5] - dh.limits[5].lower).abs() < 1e-9,
        "joint 6 at {} not at its limit",
        q[5]
    );
}

#[test]
fn gradient_is_the_derivative_of_the_chan_dubey_criterion() {
    let l = JointLimits {
        lower: -0.5,
        upper: 2.0,
        velocity: 1.0,
    };
    let h = |q: f64| (l.upper - l.lower).powi(2) / (4.0 * (l.upper - q) * (q - l.lower));
    for q in [-0.4, 0.0, 0.75, 1.2, 1.9] {
        let fd = (h(q + 1e-6) - h(q - 1e-6)) / 2e-6;
        let g = joint_limit_gradient(q, &l);
        assert!(
            (g - fd).abs() < 1e-5 * fd.abs().max(1.0),
            "q {q}: {g} vs {fd}"
        );
    }
    assert_eq!(joint_limit_gradient(0.75, &l), 0.0, "zero at mid-range");
    assert_eq!(joint_limit_gradient(2.0, &l), f64::INFINITY);
    let free = JointLimits {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        velocity: 1.0,
    };
    assert_eq!(joint_limit_gradient(10.0, &free), 0.0);
}

#[test]
fn weight_grows_towards_a_limit_and_resets_moving_away() {
    let dh = DhTable::wmra7();
    let chain = dh.to_chain();
    let mut ik = VelocityIk::new(&chain, IkConfig::default()).unwrap();
    let mut dq = [0.0; 7];
    let v = Twist::new(1e-4, 0.0, 0.0, 0.0, 0.0, 0.0);
    let upper = dh.limits[3].upper;
    let mut q = [std::f64::consts::FRAC_PI_2, 0.5, 0.0, 1.2, 0.0, 0.8, 0.0];
    let mut last = 1.0;
    // Joint 4 towards its upper limit: the weight rises monotonically above 1.
    for step in 0..20 {
        q[3] = 1.2 + (upper - 0.01 - 1.2) * step as f64 / 19.0;
        ik.solve(&chain, &q, &v, ControlFrame::Base, &mut dq)
            .unwrap();
        let w = ik.weights()[3];
        assert!(
            w >= last,
            "step {step}: weight fell from {last} to {w} moving towards the limit"
        );
        last = w;
    }
    assert!(last > 100.0, "weight near the limit only {last}");
    let g = joint_limit_gradient(q[3], &dh.limits[3]).abs();
    assert!((last - (1.0 + g)).abs() < 1e-9 * last);
    // Moving away: the gradient falls, so the weight is 1 at once.
    for step in 0..5 {
        q[3] -= 0.05;
        ik.solve(&chain, &q, &v, ControlFrame::Base, &mut dq)
            .unwrap();
        assert_eq!(ik.weights()[3], 1.0, "step {step} away from the limit");
    }
    // And towards it again: above 1 again.
    q[3] += 0.01;
    ik.solve(&chain, &q, &v, ControlFrame::Base, &mut dq)
        .unwrap();
    assert!(ik.weights()[3] > 1.0);
}
