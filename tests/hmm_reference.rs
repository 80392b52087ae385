//! The batch HMM algorithms reproduce hmmlearn 0.3.3 on every case of every fixture in
//! `tests/fixtures/hmm/` (categorical and exponential models, 2 to 8 states, lengths 1 to 80):
//! the log-likelihood, the Viterbi joint log-probability and every posterior to 1e-9, and the
//! Viterbi path exactly, through `Hmm::evaluate` and through the separate `log_likelihood`,
//! `viterbi` and `posteriors` alike.

mod common;

use std::borrow::Borrow;

use intent_teleop::intent::{Emission, Hmm};
use serde_json::Value;

const TOL: f64 = 1e-9;

#[derive(Default)]
struct Worst {
    log_likelihood: f64,
    viterbi_log_prob: f64,
    posterior: f64,
    sequences: usize,
}

fn check<E: Emission, O: Borrow<E::Obs>>(
    label: &str,
    hmm: &Hmm<E>,
    seq: &[O],
    want: &Value,
    worst: &mut Worst,
) {
    let eval = hmm.evaluate(seq).unwrap_or_else(|e| panic!("{label}: {e}"));
    let want_ll = want["log_likelihood"].as_f64().unwrap();
    let want_vlp = want["viterbi_log_prob"].as_f64().unwrap();
    let want_path: Vec<usize> = common::symbols(&want["viterbi_path"]);
    let want_post = common::rows(&want["posteriors"]);

    let d_ll = (eval.log_likelihood - want_ll).abs();
    let d_vlp = (eval.viterbi.log_prob - want_vlp).abs();
    let d_post = common::max_abs_diff(&eval.posteriors, &want_post);
    assert!(d_ll < TOL, "{label}: log-likelihood off by {d_ll}");
    assert!(d_vlp < TOL, "{label}: Viterbi log prob off by {d_vlp}");
    assert!(d_post < TOL, "{label}: posteriors off by {d_post}");
    assert_eq!(eval.viterbi.states, want_path, "{label}: Viterbi path");

    // The separate entry points give the same numbers.
    assert_eq!(
        hmm.log_likelihood(seq).unwrap(),
        eval.log_likelihood,
        "{label}"
    );
    assert_eq!(hmm.viterbi(seq).unwrap(), eval.viterbi, "{label}");
    assert_eq!(hmm.posteriors(seq).unwrap(), eval.posteriors, "{label}");

    worst.log_likelihood = worst.log_likelihood.max(d_ll);
    worst.viterbi_log_prob = worst.viterbi_log_prob.max(d_vlp);
    worst.posterior = worst.posterior.max(d_post);
    worst.sequences += 1;
}

#[test]
fn every_fixture_case_matches_hmmlearn() {
    let mut worst = Worst::default();
    for file in common::HMM_FIXTURES {
        for (c, case) in common::hmm_cases(file).iter().enumerate() {
            let model = &case["model"];
            let seqs = case["sequences"].as_array().unwrap();
            let expected = case["expected"]["results"].as_array().unwrap();
            assert_eq!(seqs.len(), expected.len());
            for (j, (seq, want)) in seqs.iter().zip(expected).enumerate() {
                let label = format!("{file} case {c} sequence {j}");
                match model["kind"].as_str().unwrap() {
                    "categorical" => check(
                        &label,
                        &common::categorical_hmm(model),
                        &common::symbols(seq),
                        want,
                        &mut worst,
                    ),
                    "exponential" => check(
                        &label,
                        &common::exponential_hmm(model),
                        &common::rows(seq),
                        want,
                        &mut worst,
                    ),
                    other => panic!("{label}: kind {other}"),
                }
            }
        }
    }
    assert_eq!(worst.sequences, 18 + 15 + 1 + 5);
    eprintln!(
        "{} sequences; largest |difference| from hmmlearn: log-likelihood {:.2e}, \
         Viterbi log prob {:.2e}, posterior {:.2e}",
        worst.sequences, worst.log_likelihood, worst.viterbi_log_prob, worst.posterior
    );
}
