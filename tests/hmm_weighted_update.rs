//! A weighted update of the online filter and decoder (an observation that counts a fraction
//! `w` of a tick): against the same computation done by hand in probability space, the
//! tempered emission `p(x | s)^w`, the lazy chain `w A + (1 - w) I` and the forgetting
//! `factor^w`; weight 1 is the plain update bit for bit, weight 0 changes nothing.

use intent_teleop::intent::{Categorical, Hmm, Memory, OnlineForward, OnlineViterbi};

fn model() -> Hmm<Categorical> {
    Hmm::new(
        &[0.6, 0.4],
        &[[0.9, 0.1], [0.3, 0.7]],
        Categorical::new(&[[0.8, 0.2], [0.25, 0.75]]).unwrap(),
    )
    .unwrap()
}

const B: [[f64; 2]; 2] = [[0.8, 0.2], [0.25, 0.75]];
const A: [[f64; 2]; 2] = [[0.9, 0.1], [0.3, 0.7]];

fn log_em(symbol: usize) -> [f64; 2] {
    [B[0][symbol].ln(), B[1][symbol].ln()]
}

#[test]
fn weight_one_is_the_plain_update_bit_for_bit() {
    let hmm = model();
    let memory = Memory::Forgetting { factor: 0.9 };
    let mut a = OnlineForward::for_model(&hmm, memory).unwrap();
    let mut b = OnlineForward::for_model(&hmm, memory).unwrap();
    let mut va = OnlineViterbi::for_model(&hmm).unwrap();
    let mut vb = OnlineViterbi::for_model(&hmm).unwrap();
    for &x in &[0, 1, 1, 0, 1, 1, 1, 0] {
        let e = log_em(x);
        let ca = a.update_log_emissions(&hmm, &e).unwrap();
        let cb = b.update_weighted_log_emissions(&hmm, &e, 1.0).unwrap();
        assert_eq!(ca.to_bits(), cb.to_bits());
        assert_eq!(a.log_likelihood().to_bits(), b.log_likelihood().to_bits());
        assert_eq!(a.filtered_log(), b.filtered_log());
        assert_eq!(
            va.update_log_emissions(&hmm, &e).unwrap(),
            vb.update_weighted_log_emissions(&hmm, &e, 1.0).unwrap()
        );
        assert_eq!(va.log_prob(), vb.log_prob());
    }
}

#[test]
fn a_weighted_step_is_the_tempered_lazy_step() {
    let hmm = model();
    let factor = 0.9;
    let mut f = OnlineForward::for_model(&hmm, Memory::Forgetting { factor }).unwrap();
    // By hand, in probability space.
    let mut p = [0.6, 0.4];
    let mut score = 0.0;
    let mut first = true;
    for (&x, &w) in [0usize, 1, 1, 0, 1].iter().zip(&[1.0, 0.5, 0.25, 0.0, 0.8]) {
        let c = f
            .update_weighted_log_emissions(&hmm, &log_em(x), w)
            .unwrap();
        let pred = if first {
            p
        } else {
            let moved = [
                p[0] * A[0][0] + p[1] * A[1][0],
                p[0] * A[0][1] + p[1] * A[1][1],
            ];
            [
                w * moved[0] + (1.0 - w) * p[0],
                w * moved[1] + (1.0 - w) * p[1],
            ]
        };
        let un = [pred[0] * B[0][x].powf(w), pred[1] * B[1][x].powf(w)];
        let total = un[0] + un[1];
        p = [un[0] / total, un[1] / total];
        let c_hand = total.ln();
        score = factor.powf(w) * score + c_hand;
        first = false;
        assert!((c - c_hand).abs() < 1e-14, "w = {w}: {c} against {c_hand}");
        assert!((f.log_likelihood() - score).abs() < 1e-14);
        for (s, want) in p.iter().enumerate() {
            let q = f.filtered_probability(s).unwrap();
            assert!(
                (q - want).abs() < 1e-14,
                "w = {w}, state {s}: {q} against {want}"
            );
        }
    }
}

#[test]
fn weight_zero_changes_nothing_and_bad_weights_are_refused() {
    let hmm = model();
    let mut f = OnlineForward::for_model(&hmm, Memory::Forgetting { factor: 0.5 }).unwrap();
    let mut v = OnlineViterbi::for_model(&hmm).unwrap();
    for &x in &[0, 0, 1] {
        f.update_log_emissions(&hmm, &log_em(x)).unwrap();
        v.update_log_emissions(&hmm, &log_em(x)).unwrap();
    }
    let (score, filtered) = (f.log_likelihood(), f.filtered_log().unwrap().to_vec());
    let (best, logp) = (v.best_state(), v.log_prob());
    for _ in 0..50 {
        let c = f
            .update_weighted_log_emissions(&hmm, &log_em(1), 0.0)
            .unwrap();
        assert!(c.abs() < 1e-15, "{c}");
        v.update_weighted_log_emissions(&hmm, &log_em(1), 0.0)
            .unwrap();
    }
    assert_eq!(f.log_likelihood(), score);
    for (a, b) in f.filtered_log().unwrap().iter().zip(&filtered) {
        assert!((a - b).abs() < 1e-15);
    }
    assert_eq!(v.best_state(), best);
    assert!((v.log_prob().unwrap() - logp.unwrap()).abs() < 1e-12);
    for bad in [-0.1, 1.5, f64::NAN] {
        assert!(f
            .update_weighted_log_emissions(&hmm, &log_em(0), bad)
            .is_err());
        assert!(v
            .update_weighted_log_emissions(&hmm, &log_em(0), bad)
            .is_err());
    }
    assert_eq!(
        f.log_likelihood(),
        score,
        "a refused update changed the filter"
    );
}
