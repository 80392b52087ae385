//! Training recovers a known model: demonstrations drawn from truncated exponentials with known
//! rates (one grasp per demonstration, a tenth of the values missing) give back every state's
//! rates within 4 standard errors, where the standard error of the MLE from `n` samples is
//! `1 / sqrt(n var(rate))` (the Fisher information of one sample is the density's variance);
//! the transition matrix is the given sticky one and the start uniform.

mod common;

use intent_teleop::intent::{
    train_shape_model, truncated_exponential_variance, Demonstration, FeatureMap, IntentError,
    SelfTransition,
};
use intent_teleop::scene::ShapeClass;
use rand::RngExt;

#[test]
fn rates_are_recovered_within_four_standard_errors() {
    let truth = [[6.0, 2.0, 5.0, 0.5], [1.5, 7.0, -0.5, 4.0]];
    let upper = FeatureMap::Deviation.upper();
    let mut rng = common::rng(11);
    let mut demos = Vec::new();
    let mut counts = [[0usize; 4]; 2];
    for seq in 0..60 {
        let grasp = seq % 2;
        let observations = (0..80)
            .map(|_| {
                (0..4)
                    .map(|d| {
                        if rng.random::<f64>() < 0.1 {
                            f64::NAN
                        } else {
                            counts[grasp][d] += 1;
                            common::truncated_exponential_draw(&mut rng, truth[grasp][d], upper)
                        }
                    })
                    .collect()
            })
            .collect();
        demos.push(Demonstration::new(grasp, observations));
    }
    let model = train_shape_model(
        ShapeClass::Sphere,
        vec!["top".into(), "side".into()],
        None,
        &demos,
        FeatureMap::Deviation,
        SelfTransition::default(),
    )
    .unwrap();
    let fitted = model.hmm().emission().rates();
    for s in 0..2 {
        for d in 0..4 {
            let (r, n) = (truth[s][d], counts[s][d] as f64);
            let se = 1.0 / (n * truncated_exponential_variance(r, upper)).sqrt();
            let err = (fitted[s][d] - r).abs();
            assert!(
                err < 4.0 * se,
                "state {s} dim {d}: {} vs {r}, se {se}",
                fitted[s][d]
            );
        }
    }
    assert_eq!(model.hmm().startprob(), &[0.5, 0.5]);
    assert_eq!(
        model.hmm().transmat(),
        intent_teleop::intent::sticky_transmat(2, 0.999).unwrap()
    );
    assert_eq!(model.grasps(), &["top".to_string(), "side".to_string()]);
}

#[test]
fn bad_demonstrations_are_named() {
    let names = || vec!["top".to_string(), "side".to_string()];
    let train = |demos: &[Demonstration]| {
        train_shape_model(
            ShapeClass::Sphere,
            names(),
            None,
            demos,
            FeatureMap::Deviation,
            SelfTransition::default(),
        )
    };
    let e = train(&[Demonstration::new(2, vec![vec![0.1; 4]])]).unwrap_err();
    assert!(matches!(
        e,
        IntentError::GraspOutOfRange {
            sequence: 0,
            grasp: 2,
            n_grasps: 2
        }
    ));
    let e = train(&[Demonstration::new(0, vec![vec![0.1; 4], vec![0.1; 3]])]).unwrap_err();
    assert!(matches!(
        e,
        IntentError::ObservationLength {
            tick: 1,
            expected: 4,
            got: 3,
            ..
        }
    ));
    // Another grasp's feature never observed: the uniform density, rate 0; the state's own
    // features are fitted.
    let mut other_missing = vec![0.3, f64::NAN, 0.2, f64::NAN];
    let mut demos = vec![Demonstration::new(0, vec![other_missing.clone(); 3])];
    other_missing = vec![f64::NAN, 0.3, f64::NAN, 0.2];
    demos.push(Demonstration::new(1, vec![other_missing; 3]));
    let model = train(&demos).unwrap();
    let rates = model.hmm().emission().rates();
    assert_eq!(
        (rates[0][1], rates[0][3], rates[1][0], rates[1][2]),
        (0.0, 0.0, 0.0, 0.0)
    );
    assert!(rates[0][0] > 0.0 && rates[0][2] > 0.0 && rates[1][1] > 0.0 && rates[1][3] > 0.0);
    // A state's own feature never observed is an error.
    let own_missing = vec![f64::NAN, 0.3, 0.2, 0.2];
    let e = train(&[
        Demonstration::new(0, vec![own_missing; 3]),
        Demonstration::new(1, vec![vec![0.1; 4]; 3]),
    ])
    .unwrap_err();
    assert!(e.to_string().contains("state 0 (top)"), "{e}");
    // Only grasp 0 demonstrated: grasp 1 has nothing to estimate from.
    let e = train(&[Demonstration::new(0, vec![vec![0.1; 4]])]).unwrap_err();
    assert!(e.to_string().contains("state 1 (side)"), "{e}");
    // Out of the feature's range.
    let e = train(&[Demonstration::new(0, vec![vec![2.5; 4]])]).unwrap_err();
    assert!(e.to_string().contains("outside the support"), "{e}");
}
