//! The self-transition estimate from labelled sequences is the maximum-likelihood one for
//! geometric run lengths, `sum (L - 1) / (sum (L - 1) + completed runs)`, with each sequence's
//! last run censored: exact on a hand-counted example, and within 4 standard errors
//! (`sqrt(p (1 - p) / transitions)`) of the true value on sequences drawn from sticky chains;
//! and the sticky transition matrix it parametrises is a valid model.

mod common;

use intent_teleop::intent::train::{self_transition_mle, sticky_transmat, TrainError};
use intent_teleop::intent::{Categorical, Hmm};
use rand::RngExt;

#[test]
fn hand_counted_example() {
    let seqs = vec![
        vec!['a', 'a', 'a', 'b', 'b'],
        vec!['c'],
        vec!['d', 'd'],
        vec!['e', 'f', 'e'],
    ];
    let fit = self_transition_mle(&seqs).unwrap();
    // Runs: aaa (2 stays, ended), bb (1 stay, censored), c (censored), dd (1, censored),
    // e, f (ended, ended), e (censored).
    assert_eq!((fit.stays, fit.switches), (4, 3));
    assert_eq!(fit.p_stay, 4.0 / 7.0);
    let one_run = self_transition_mle(&[vec![3u8; 10]]).unwrap();
    assert_eq!(one_run.p_stay, 1.0);
}

#[test]
fn recovers_the_stay_probability_of_sticky_chains() {
    let mut rng = common::rng(41);
    for (k, p) in [(2usize, 0.5), (4, 0.93), (6, 0.99), (3, 0.75)] {
        let seqs: Vec<Vec<usize>> = (0..30)
            .map(|_| {
                let len = rng.random_range(50..300);
                let mut z = rng.random_range(0..k);
                (0..len)
                    .map(|_| {
                        let now = z;
                        if !rng.random_bool(p) {
                            // Move to one of the other states.
                            z = (z + rng.random_range(1..k)) % k;
                        }
                        now
                    })
                    .collect()
            })
            .collect();
        let fit = self_transition_mle(&seqs).unwrap();
        let n = (fit.stays + fit.switches) as f64;
        let transitions: usize = seqs.iter().map(|s| s.len() - 1).sum();
        assert_eq!(n as usize, transitions);
        let se = (p * (1.0 - p) / n).sqrt();
        assert!(
            (fit.p_stay - p).abs() < 4.0 * se,
            "K={k} p={p}: {} (se {se})",
            fit.p_stay
        );
    }
}

#[test]
fn no_transitions_is_an_error() {
    let seqs: Vec<Vec<u8>> = vec![vec![1], vec![], vec![2]];
    assert!(matches!(
        self_transition_mle(&seqs),
        Err(TrainError::NoSamples { .. })
    ));
}

#[test]
fn sticky_transition_matrix_is_a_valid_model() {
    for (k, p) in [(1, 0.3), (2, 0.9), (6, 0.97), (4, 0.0), (3, 1.0)] {
        let a = sticky_transmat(k, p).unwrap();
        let start = vec![1.0 / k as f64; k];
        let b = Categorical::new(&vec![vec![1.0]; k]).unwrap();
        let hmm = Hmm::new(&start, &a, b).unwrap();
        if k > 1 {
            assert_eq!(hmm.transmat_row(0)[0], p);
            assert!((hmm.transmat_row(0)[1] - (1.0 - p) / (k - 1) as f64).abs() < 1e-16);
        }
    }
    assert!(sticky_transmat(0, 0.5).is_err());
    assert!(sticky_transmat(3, 1.5).is_err());
    assert!(sticky_transmat(3, f64::NAN).is_err());
}
