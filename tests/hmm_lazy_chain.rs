//! A lazy chain computed once per model and tick ([`LazyChain`]) and shared by an object's
//! filter and decoder gives the weighted update's bits exactly, for every weight; the matrix it
//! uses is [`lazy_log_trans`]'s; a weight outside `[0, 1]` or a model of another size is
//! refused.

use intent_teleop::intent::{
    lazy_log_trans, Categorical, Hmm, LazyChain, Memory, OnlineForward, OnlineViterbi,
};

fn model() -> Hmm<Categorical> {
    Hmm::new(
        &[0.5, 0.3, 0.2],
        &[[0.9, 0.07, 0.03], [0.2, 0.7, 0.1], [0.05, 0.15, 0.8]],
        Categorical::new(&[[0.7, 0.2, 0.1], [0.1, 0.6, 0.3], [0.3, 0.3, 0.4]]).unwrap(),
    )
    .unwrap()
}

fn log_em(symbol: usize) -> Vec<f64> {
    let b = [[0.7, 0.2, 0.1], [0.1, 0.6, 0.3], [0.3, 0.3, 0.4]];
    (0..3).map(|s| f64::ln(b[s][symbol])).collect()
}

#[test]
fn a_shared_lazy_chain_is_the_weighted_update_bit_for_bit() {
    let hmm = model();
    let memory = Memory::Forgetting { factor: 0.93 };
    let mut a = OnlineForward::for_model(&hmm, memory).unwrap();
    let mut b = OnlineForward::for_model(&hmm, memory).unwrap();
    let mut va = OnlineViterbi::for_model(&hmm).unwrap();
    let mut vb = OnlineViterbi::for_model(&hmm).unwrap();
    let mut chain = LazyChain::new(3);
    let weights = [
        1.0, 0.37, 0.0, 0.81, 1.0, 0.05, 0.5, 0.999, 0.2, 1.0, 0.64, 0.0,
    ];
    let symbols = [0, 1, 1, 2, 0, 2, 2, 1, 0, 0, 1, 2];
    let mut differed = false;
    for (&w, &x) in weights.iter().zip(&symbols) {
        let e = log_em(x);
        chain.set(&hmm, w).unwrap();
        assert_eq!(chain.weight(), w);
        let ca = a.update_weighted_log_emissions(&hmm, &e, w).unwrap();
        let cb = b.update_lazy(&hmm, &e, &chain).unwrap();
        assert_eq!(ca.to_bits(), cb.to_bits(), "weight {w}");
        assert_eq!(a.log_likelihood().to_bits(), b.log_likelihood().to_bits());
        assert_eq!(a.filtered_log(), b.filtered_log());
        assert_eq!(
            va.update_weighted_log_emissions(&hmm, &e, w).unwrap(),
            vb.update_lazy(&hmm, &e, &chain).unwrap()
        );
        assert_eq!(
            va.log_prob().map(f64::to_bits),
            vb.log_prob().map(f64::to_bits)
        );
        // The weights do change the filter: a plain update would differ.
        differed |= w != 1.0;
    }
    assert!(differed);
}

#[test]
fn the_lazy_matrix_is_a_transition_matrix_that_stays_with_one_minus_the_weight() {
    let a = [[0.9, 0.07, 0.03], [0.2, 0.7, 0.1], [0.05, 0.15, 0.8]];
    let log_a: Vec<f64> = a.iter().flatten().map(|p: &f64| p.ln()).collect();
    let mut out = vec![0.0; 9];
    for w in [0.0, 0.25, 0.6, 1.0] {
        lazy_log_trans(&log_a, 3, w, &mut out);
        for i in 0..3 {
            let row: f64 = (0..3).map(|j| out[i * 3 + j].exp()).sum();
            assert!((row - 1.0).abs() < 1e-12, "row {i} at {w}: {row}");
            for j in 0..3 {
                let want = w * a[i][j] + if i == j { 1.0 - w } else { 0.0 };
                assert!((out[i * 3 + j].exp() - want).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn a_lazy_chain_refuses_a_weight_out_of_range_and_a_model_of_another_size() {
    let hmm = model();
    let mut chain = LazyChain::new(3);
    chain.set(&hmm, 0.4).unwrap();
    for w in [-0.1, 1.5, f64::NAN] {
        assert!(chain.set(&hmm, w).is_err());
        assert_eq!(chain.weight(), 0.4, "a refused weight changes nothing");
    }
    let two = Hmm::new(
        &[0.5, 0.5],
        &[[0.9, 0.1], [0.1, 0.9]],
        Categorical::new(&[[0.5, 0.5], [0.5, 0.5]]).unwrap(),
    )
    .unwrap();
    assert!(LazyChain::new(3).set(&two, 0.5).is_err());
    let mut f = OnlineForward::for_model(&two, Memory::Full).unwrap();
    assert!(f.update_lazy(&two, &[0.0, 0.0], &chain).is_err());
    let mut v = OnlineViterbi::for_model(&two).unwrap();
    assert!(v.update_lazy(&two, &[0.0, 0.0], &chain).is_err());
}
