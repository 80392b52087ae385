//! Fed one observation at a time with no forgetting, the online forward filter's
//! log-likelihood after `t` observations equals the batch forward log-likelihood of the prefix
//! `x_1..t` (bit for bit: both run the same recursion), and its filtered distribution
//! `P(z_t | x_1..t)` equals the last row of the batch posteriors of that prefix, on every
//! fixture case.

mod common;

use std::borrow::Borrow;

use intent_teleop::intent::{Emission, Hmm, Memory, OnlineForward};

fn check<E: Emission, O: Borrow<E::Obs>>(label: &str, hmm: &Hmm<E>, seq: &[O]) -> f64 {
    let mut filter = OnlineForward::for_model(hmm, Memory::Full).unwrap();
    assert_eq!(filter.ticks(), 0);
    assert_eq!(filter.log_likelihood(), 0.0);
    assert!(filter.filtered_log().is_none());
    let mut worst: f64 = 0.0;
    let mut before = 0.0;
    for (t, x) in seq.iter().enumerate() {
        let c = filter.update(hmm, x.borrow()).unwrap();
        let prefix = &seq[..=t];
        let batch = hmm.log_likelihood(prefix).unwrap();
        assert_eq!(filter.log_likelihood(), batch, "{label} t={t}");
        assert_eq!(filter.total_log_likelihood(), batch, "{label} t={t}");
        assert_eq!(filter.last_log_predictive(), c);
        assert!(
            (before + c - batch).abs() < 1e-12 * batch.abs().max(1.0),
            "{label} t={t}"
        );
        before = batch;
        let post = hmm.posteriors(prefix).unwrap();
        let last = post.last().unwrap();
        for (s, &p) in last.iter().enumerate() {
            let q = filter.filtered_probability(s).unwrap();
            assert!((p - q).abs() < 1e-12, "{label} t={t} state {s}: {p} vs {q}");
            worst = worst.max((p - q).abs());
        }
        assert_eq!(filter.ticks(), t + 1);
    }
    // reset starts again from scratch.
    filter.reset();
    filter.update(hmm, seq[0].borrow()).unwrap();
    assert_eq!(
        filter.log_likelihood(),
        hmm.log_likelihood(&seq[..1]).unwrap()
    );
    worst
}

#[test]
fn online_filter_equals_batch_forward_at_every_prefix() {
    let mut worst: f64 = 0.0;
    for file in common::HMM_FIXTURES {
        for (c, case) in common::hmm_cases(file).iter().enumerate() {
            let model = &case["model"];
            for (j, seq) in case["sequences"].as_array().unwrap().iter().enumerate() {
                let label = format!("{file} case {c} sequence {j}");
                let w = match model["kind"].as_str().unwrap() {
                    "categorical" => check(
                        &label,
                        &common::categorical_hmm(model),
                        &common::symbols(seq),
                    ),
                    _ => check(&label, &common::exponential_hmm(model), &common::rows(seq)),
                };
                worst = worst.max(w);
            }
        }
    }
    eprintln!("largest |filtered - last batch posterior|: {worst:.2e}");
}
