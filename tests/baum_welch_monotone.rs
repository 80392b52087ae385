//! Baum-Welch never lowers the likelihood: over many iterations, on the fixture's sequences and
//! on sequences drawn from random models (including length-1 sequences, a state that is never
//! visited, and zero probabilities, which stay zero), every history entry is at least the one
//! before it (up to rounding, 1e-9 relative), and the fitted model is a valid model.

mod common;

use intent_teleop::intent::{baum_welch, BaumWelchConfig, Categorical, Hmm};
use rand::rngs::ChaCha8Rng;
use rand::RngExt;

fn assert_non_decreasing(label: &str, history: &[f64]) {
    for (i, w) in history.windows(2).enumerate() {
        let slack = 1e-9 * w[0].abs().max(1.0);
        assert!(
            w[1] >= w[0] - slack,
            "{label}: iteration {}: {} < {}",
            i + 1,
            w[1],
            w[0]
        );
    }
}

fn random_rows(rng: &mut ChaCha8Rng, n: usize, k: usize) -> Vec<Vec<f64>> {
    (0..n)
        .map(|_| {
            let raw: Vec<f64> = (0..k).map(|_| rng.random_range(0.05..1.0)).collect();
            let s: f64 = raw.iter().sum();
            raw.iter().map(|x| x / s).collect()
        })
        .collect()
}

#[test]
fn fixture_fit_never_decreases() {
    let fx = common::json("tests/fixtures/hmm/baum_welch_categorical.json");
    let start = common::categorical_hmm(&fx["model"]);
    let seqs: Vec<Vec<usize>> = fx["sequences"]
        .as_array()
        .unwrap()
        .iter()
        .map(common::symbols)
        .collect();
    let cfg = BaumWelchConfig {
        max_iter: 200,
        tol: f64::NEG_INFINITY,
        ..BaumWelchConfig::default()
    };
    let fit = baum_welch(&start, &seqs, &cfg).unwrap();
    assert_eq!(fit.history.len(), 200);
    assert_non_decreasing("fixture", &fit.history);
}

#[test]
fn random_fits_never_decrease() {
    let mut rng = common::rng(99);
    for case in 0..12 {
        let (k, m) = (2 + case % 4, 2 + case % 5);
        let mut transmat = random_rows(&mut rng, k, k);
        let mut emission = random_rows(&mut rng, k, m);
        if case % 3 == 0 {
            // A zero transition and a zero emission.
            transmat[0][k - 1] = 0.0;
            let s: f64 = transmat[0].iter().sum();
            transmat[0].iter_mut().for_each(|x| *x /= s);
            emission[1][0] = 0.0;
            let s: f64 = emission[1].iter().sum();
            emission[1].iter_mut().for_each(|x| *x /= s);
        }
        let startprob = random_rows(&mut rng, 1, k).remove(0);
        let start = Hmm::new(&startprob, &transmat, Categorical::new(&emission).unwrap()).unwrap();
        let seqs: Vec<Vec<usize>> = (0..4)
            .map(|i| {
                let len = if i == 3 { 1 } else { rng.random_range(5..60) };
                (0..len).map(|_| rng.random_range(0..m)).collect()
            })
            .collect();
        let cfg = BaumWelchConfig {
            max_iter: 60,
            tol: f64::NEG_INFINITY,
            ..BaumWelchConfig::default()
        };
        let fit = baum_welch(&start, &seqs, &cfg).unwrap();
        assert_non_decreasing(&format!("case {case}"), &fit.history);
        if case % 3 == 0 {
            assert_eq!(fit.model.transmat_row(0)[k - 1], 0.0, "case {case}");
            assert_eq!(fit.model.emission().probability(1, 0), 0.0, "case {case}");
        }
        // The fit's parameters are a valid model.
        let again = Hmm::new(
            fit.model.startprob(),
            &fit.model.transmat(),
            Categorical::new(&fit.model.emission().emissionprob()).unwrap(),
        );
        assert!(again.is_ok(), "case {case}: {again:?}");
    }
}

#[test]
fn a_state_never_visited_keeps_its_rows() {
    // State 2 cannot be reached (zero start, zero in-transitions): its rows have no counts.
    let start = Hmm::new(
        &[0.5, 0.5, 0.0],
        &[[0.6, 0.4, 0.0], [0.3, 0.7, 0.0], [0.2, 0.2, 0.6]],
        Categorical::new(&[[0.6, 0.4], [0.1, 0.9], [0.5, 0.5]]).unwrap(),
    )
    .unwrap();
    let seqs = vec![vec![0, 1, 1, 0, 1], vec![1, 1, 0]];
    let fit = baum_welch(&start, &seqs, &BaumWelchConfig::default()).unwrap();
    assert_eq!(fit.model.transmat_row(2), &[0.2, 0.2, 0.6]);
    assert_eq!(fit.model.emission().emissionprob()[2], vec![0.5, 0.5]);
    assert_eq!(fit.model.startprob()[2], 0.0);
    assert_non_decreasing("unvisited", &fit.history);
    assert!(fit.converged);
}
