//! Baum-Welch re-estimation of a categorical HMM from several sequences reproduces hmmlearn
//! 0.3.3's `CategoricalHMM.fit` (`tests/fixtures/hmm/baum_welch_categorical.json`, 10
//! iterations, `tol = 0`): the log-likelihood history (`history[i]` under the parameters after
//! `i` M-steps) and the final startprob, transmat and emissionprob to 1e-8, and the final
//! model's log-likelihood (the one an 11th E-step would report).

mod common;

use intent_teleop::intent::{baum_welch, BaumWelchConfig};

#[test]
fn history_and_final_parameters_match_hmmlearn() {
    let fx = common::json("tests/fixtures/hmm/baum_welch_categorical.json");
    let start = common::categorical_hmm(&fx["model"]);
    let seqs: Vec<Vec<usize>> = fx["sequences"]
        .as_array()
        .unwrap()
        .iter()
        .map(common::symbols)
        .collect();
    let want = &fx["expected_baum_welch"];
    let n_iter = want["n_iter"].as_u64().unwrap() as usize;
    let cfg = BaumWelchConfig {
        max_iter: n_iter,
        tol: 0.0,
        ..BaumWelchConfig::default()
    };
    let fit = baum_welch(&start, &seqs, &cfg).unwrap();
    assert!(!fit.converged, "EM must run all {n_iter} iterations");

    let history = common::f64s(&want["history"]);
    assert_eq!(fit.history.len(), history.len());
    let d_hist = fit
        .history
        .iter()
        .zip(&history)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(d_hist < 1e-8, "history off by {d_hist}");

    let m = &fit.model;
    let d_start = m
        .startprob()
        .iter()
        .zip(common::f64s(&want["startprob"]))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let d_trans = common::max_abs_diff(&m.transmat(), &common::rows(&want["transmat"]));
    let d_emis = common::max_abs_diff(
        &m.emission().emissionprob(),
        &common::rows(&want["emissionprob"]),
    );
    assert!(d_start < 1e-8, "startprob off by {d_start}");
    assert!(d_trans < 1e-8, "transmat off by {d_trans}");
    assert!(d_emis < 1e-8, "emissionprob off by {d_emis}");

    let final_ll: f64 = seqs.iter().map(|s| m.log_likelihood(s).unwrap()).sum();
    let d_final = (final_ll - want["final_log_likelihood"].as_f64().unwrap()).abs();
    assert!(d_final < 1e-8, "final log-likelihood off by {d_final}");

    // history[0] is the starting model's own log-likelihood.
    let ll0: f64 = seqs.iter().map(|s| start.log_likelihood(s).unwrap()).sum();
    assert!((fit.history[0] - ll0).abs() < 1e-12);
    eprintln!(
        "largest |difference| from hmmlearn: history {d_hist:.2e}, startprob {d_start:.2e}, \
         transmat {d_trans:.2e}, emissionprob {d_emis:.2e}, final log-likelihood {d_final:.2e}"
    );
}

#[test]
fn stopping_early_keeps_hmmlearns_meaning_of_history() {
    // Refitting with fewer iterations gives the prefix of the history, and the model after i
    // M-steps scores history[i].
    let fx = common::json("tests/fixtures/hmm/baum_welch_categorical.json");
    let start = common::categorical_hmm(&fx["model"]);
    let seqs: Vec<Vec<usize>> = fx["sequences"]
        .as_array()
        .unwrap()
        .iter()
        .map(common::symbols)
        .collect();
    let history = common::f64s(&fx["expected_baum_welch"]["history"]);
    for (i, &want) in history.iter().enumerate().skip(1) {
        let cfg = BaumWelchConfig {
            max_iter: i,
            tol: 0.0,
            ..BaumWelchConfig::default()
        };
        let fit = baum_welch(&start, &seqs, &cfg).unwrap();
        assert_eq!(fit.history.len(), i);
        let ll: f64 = seqs
            .iter()
            .map(|s| fit.model.log_likelihood(s).unwrap())
            .sum();
        assert!((ll - want).abs() < 1e-8, "after {i} M-steps");
    }
}
