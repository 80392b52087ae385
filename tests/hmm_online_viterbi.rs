//! After every observation, the online Viterbi decoder's best end state equals the last state
//! of the batch Viterbi path of the prefix seen so far, and its log-probability equals that
//! path's joint log-probability, on every fixture case (the same recursion and tie rule).

mod common;

use std::borrow::Borrow;

use intent_teleop::intent::{Emission, Hmm, OnlineViterbi};

fn check<E: Emission, O: Borrow<E::Obs>>(label: &str, hmm: &Hmm<E>, seq: &[O]) -> usize {
    let mut online = OnlineViterbi::for_model(hmm).unwrap();
    assert_eq!(online.best_state(), None);
    assert_eq!(online.log_prob(), None);
    let mut jumps = 0;
    let mut previous_path: Option<Vec<usize>> = None;
    for (t, x) in seq.iter().enumerate() {
        let end = online.update(hmm, x.borrow()).unwrap();
        let batch = hmm.viterbi(&seq[..=t]).unwrap();
        assert_eq!(Some(end), online.best_state());
        assert_eq!(end, *batch.states.last().unwrap(), "{label} t={t}");
        assert_eq!(online.log_prob(), Some(batch.log_prob), "{label} t={t}");
        // Count the ticks where the new best path rewrites the past (why a tick-by-tick end
        // state is not a path).
        if let Some(prev) = &previous_path {
            if prev[..] != batch.states[..t] {
                jumps += 1;
            }
        }
        previous_path = Some(batch.states);
    }
    jumps
}

#[test]
fn online_end_state_equals_batch_viterbi_at_every_prefix() {
    let mut prefixes = 0;
    let mut rewrites = 0;
    for file in common::HMM_FIXTURES {
        for case in common::hmm_cases(file) {
            let model = &case["model"];
            for (j, seq) in case["sequences"].as_array().unwrap().iter().enumerate() {
                let label = format!("{file} sequence {j}");
                rewrites += match model["kind"].as_str().unwrap() {
                    "categorical" => check(
                        &label,
                        &common::categorical_hmm(model),
                        &common::symbols(seq),
                    ),
                    _ => check(&label, &common::exponential_hmm(model), &common::rows(seq)),
                };
                prefixes += seq.as_array().unwrap().len();
            }
        }
    }
    eprintln!("{prefixes} prefixes checked; the best path rewrote its past at {rewrites} ticks");
}
