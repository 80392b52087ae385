//! A missing observation dimension (NaN, or `false` in an explicit mask) contributes nothing:
//! a sequence whose dimension `d` is NaN gives exactly the log-likelihood, posteriors and
//! Viterbi path of the same sequence with `d` dropped from the model, batch and online, for the
//! exponential and the truncated exponential emissions; and an observation with every
//! dimension missing is a pure prediction step (scoring `x_1, -, x_3` equals scoring `x_1, x_3`
//! with the transition matrix squared).

mod common;

use intent_teleop::intent::{
    Emission, Exponential, Hmm, Memory, OnlineForward, PerDimension, TruncatedExponential,
};
use rand::rngs::ChaCha8Rng;
use rand::RngExt;

const PI: [f64; 3] = [0.5, 0.3, 0.2];
const A: [[f64; 3]; 3] = [[0.8, 0.15, 0.05], [0.1, 0.7, 0.2], [0.25, 0.25, 0.5]];

fn rates(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> Vec<Vec<f64>> {
    (0..3)
        .map(|_| (0..4).map(|_| rng.random_range(lo..hi)).collect())
        .collect()
}

fn drop_dim(m: &[Vec<f64>], d: usize) -> Vec<Vec<f64>> {
    m.iter()
        .map(|r| {
            r.iter()
                .enumerate()
                .filter(|(i, _)| *i != d)
                .map(|(_, x)| *x)
                .collect()
        })
        .collect()
}

fn sequence(rng: &mut ChaCha8Rng, upper: f64) -> Vec<Vec<f64>> {
    (0..40)
        .map(|_| (0..4).map(|_| rng.random_range(0.0..upper)).collect())
        .collect()
}

fn same_as_dropped<E: Emission<Obs = [f64]>>(
    full: &Hmm<E>,
    reduced: &Hmm<E>,
    seq: &[Vec<f64>],
    d: usize,
) {
    let with_nan: Vec<Vec<f64>> = seq
        .iter()
        .map(|x| {
            let mut x = x.clone();
            x[d] = f64::NAN;
            x
        })
        .collect();
    let dropped = drop_dim(seq, d);
    assert_eq!(
        full.evaluate(&with_nan).unwrap(),
        reduced.evaluate(&dropped).unwrap()
    );
    let mut a = OnlineForward::for_model(full, Memory::Full).unwrap();
    let mut b = OnlineForward::for_model(reduced, Memory::Full).unwrap();
    for (x, y) in with_nan.iter().zip(&dropped) {
        assert_eq!(a.update(full, x).unwrap(), b.update(reduced, y).unwrap());
    }
    assert_eq!(a.filtered_log(), b.filtered_log());
}

#[test]
fn a_nan_dimension_equals_dropping_it_from_the_model() {
    let mut rng = common::rng(11);
    for d in 0..4 {
        let r = rates(&mut rng, 0.5, 8.0);
        let full = Hmm::new(&PI, &A, Exponential::new(&r).unwrap()).unwrap();
        let reduced = Hmm::new(&PI, &A, Exponential::new(&drop_dim(&r, d)).unwrap()).unwrap();
        same_as_dropped(&full, &reduced, &sequence(&mut rng, 1.0), d);

        let r = rates(&mut rng, -4.0, 6.0);
        let full = Hmm::new(&PI, &A, TruncatedExponential::new(&r, 2.0).unwrap()).unwrap();
        let reduced = Hmm::new(
            &PI,
            &A,
            TruncatedExponential::new(&drop_dim(&r, d), 2.0).unwrap(),
        )
        .unwrap();
        same_as_dropped(&full, &reduced, &sequence(&mut rng, 2.0), d);
    }
}

#[test]
fn an_explicit_mask_equals_nan() {
    let mut rng = common::rng(12);
    let e = Exponential::new(&rates(&mut rng, 0.5, 8.0)).unwrap();
    let t = TruncatedExponential::new(&rates(&mut rng, -4.0, 6.0), 2.0).unwrap();
    for _ in 0..200 {
        let x: Vec<f64> = (0..4).map(|_| rng.random_range(0.0..2.0)).collect();
        let present: Vec<bool> = (0..4).map(|_| rng.random_bool(0.6)).collect();
        let nan: Vec<f64> = x
            .iter()
            .zip(&present)
            .map(|(&v, &p)| if p { v } else { f64::NAN })
            .collect();
        for s in 0..3 {
            assert_eq!(
                e.log_likelihood_masked(s, &x, &present),
                e.log_likelihood(s, &nan)
            );
            assert_eq!(
                t.log_likelihood_masked(s, &x, &present),
                t.log_likelihood(s, &nan)
            );
        }
    }
    let none = [f64::NAN; 4];
    assert_eq!(e.log_likelihood(0, &none), 0.0);
    assert_eq!(t.log_likelihood(2, &none), 0.0);
}

#[test]
fn an_all_missing_observation_is_a_pure_prediction() {
    let mut rng = common::rng(13);
    let r = rates(&mut rng, 0.5, 8.0);
    let a2: Vec<Vec<f64>> = (0..3)
        .map(|i| {
            (0..3)
                .map(|j| (0..3).map(|k| A[i][k] * A[k][j]).sum())
                .collect()
        })
        .collect();
    let hmm = Hmm::new(&PI, &A, Exponential::new(&r).unwrap()).unwrap();
    let squared = Hmm::new(&PI, &a2, Exponential::new(&r).unwrap()).unwrap();
    let (x1, x3) = (vec![0.1, 0.4, 0.05, 0.7], vec![0.3, 0.02, 0.9, 0.2]);
    let gap = vec![f64::NAN; 4];
    let ll = hmm.log_likelihood(&[x1.clone(), gap, x3.clone()]).unwrap();
    let want = squared.log_likelihood(&[x1, x3]).unwrap();
    assert!((ll - want).abs() < 1e-12, "{ll} vs {want}");
}
