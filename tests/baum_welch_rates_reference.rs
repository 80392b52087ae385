//! Baum-Welch of rate emissions with missing values reproduces an independent numpy/scipy EM
//! (`tests/fixtures/hmm/baum_welch_truncated_exponential.json` and `baum_welch_exponential.json`,
//! made by `make_baum_welch_rates.py`): for a
//! truncated-exponential model on `[0, 2]` with rates of both signs (4 iterations) and a plain
//! exponential model (3 iterations), on sequences with NaN values and a tick missing entirely,
//! the log-likelihood before each update, the first E-step's posteriors, and the fitted
//! startprob and transmat to 1e-9; the rates to 1e-8 (the reference finds each truncated rate
//! by Brent's method, the library by Newton's, both to about 1e-15).

mod common;

use intent_teleop::intent::{baum_welch, BaumWelchConfig, Exponential, Hmm, TruncatedExponential};
use serde_json::Value;

fn sequences(v: &Value) -> Vec<Vec<Vec<f64>>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|seq| {
            seq.as_array()
                .unwrap()
                .iter()
                .map(|obs| {
                    obs.as_array()
                        .unwrap()
                        .iter()
                        .map(|x| x.as_f64().unwrap_or(f64::NAN))
                        .collect()
                })
                .collect()
        })
        .collect()
}

fn config(case: &Value) -> BaumWelchConfig {
    BaumWelchConfig {
        max_iter: case["n_iter"].as_u64().unwrap() as usize,
        tol: case["tol"].as_f64().unwrap(),
        ..BaumWelchConfig::default()
    }
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Checks the history, the start and transition rows and the final log-likelihood; returns the
/// largest differences.
fn check_common<E>(
    label: &str,
    fit: &intent_teleop::intent::BaumWelchFit<E>,
    want: &Value,
    final_ll: f64,
) where
    E: intent_teleop::intent::Emission,
{
    assert!(!fit.converged, "{label}: tol 0 runs every iteration");
    let d_hist = max_diff(&fit.history, &common::f64s(&want["log_likelihoods"]));
    assert!(d_hist < 1e-9, "{label}: history off by {d_hist}");
    assert_eq!(
        fit.history.len() as u64,
        want["iterations"].as_u64().unwrap()
    );
    let d_start = max_diff(
        fit.model.startprob(),
        &common::f64s(&want["model"]["startprob"]),
    );
    let d_trans = common::max_abs_diff(
        &fit.model.transmat(),
        &common::rows(&want["model"]["transmat"]),
    );
    assert!(d_start < 1e-9, "{label}: startprob off by {d_start}");
    assert!(d_trans < 1e-9, "{label}: transmat off by {d_trans}");
    let d_final = (final_ll - want["final_log_likelihood"].as_f64().unwrap()).abs();
    assert!(
        d_final < 1e-9,
        "{label}: final log-likelihood off by {d_final}"
    );
    eprintln!(
        "{label}: history {d_hist:.1e}, startprob {d_start:.1e}, transmat {d_trans:.1e}, \
         final log-likelihood {d_final:.1e}"
    );
}

#[test]
fn truncated_exponential_em_matches_numpy() {
    let case = &common::json("tests/fixtures/hmm/baum_welch_truncated_exponential.json");
    let m = &case["model"];
    let upper = m["upper"].as_f64().unwrap();
    let start = Hmm::new(
        &common::f64s(&m["startprob"]),
        &common::rows(&m["transmat"]),
        TruncatedExponential::new(&common::rows(&m["rates"]), upper).unwrap(),
    )
    .unwrap();
    let seqs = sequences(&case["sequences"]);
    let want = &case["expected_fit"];

    // The first E-step: the starting model's posteriors.
    for (j, (seq, post)) in seqs
        .iter()
        .zip(want["first_iteration"]["posteriors"].as_array().unwrap())
        .enumerate()
    {
        let d = common::max_abs_diff(&start.posteriors(seq).unwrap(), &common::rows(post));
        assert!(d < 1e-9, "sequence {j}: posteriors off by {d}");
    }

    let fit = baum_welch(&start, &seqs, &config(case)).unwrap();
    let final_ll: f64 = seqs
        .iter()
        .map(|s| fit.model.log_likelihood(s).unwrap())
        .sum();
    check_common("truncated exponential", &fit, want, final_ll);
    let d_rates = common::max_abs_diff(
        &fit.model.emission().rates(),
        &common::rows(&want["model"]["rates"]),
    );
    assert!(d_rates < 1e-8, "rates off by {d_rates}");
    // The fit moved the rates: matching them is not matching the start.
    let moved = common::max_abs_diff(
        &start.emission().rates(),
        &common::rows(&want["model"]["rates"]),
    );
    assert!(moved > 0.1, "{moved}");
    eprintln!("truncated exponential: rates {d_rates:.1e}");
}

#[test]
fn one_iteration_gives_the_weighted_rate_of_the_first_m_step() {
    // After one iteration each rate is the one whose mean is W / S of the first E-step.
    let case = &common::json("tests/fixtures/hmm/baum_welch_truncated_exponential.json");
    let m = &case["model"];
    let upper = m["upper"].as_f64().unwrap();
    let start = Hmm::new(
        &common::f64s(&m["startprob"]),
        &common::rows(&m["transmat"]),
        TruncatedExponential::new(&common::rows(&m["rates"]), upper).unwrap(),
    )
    .unwrap();
    let seqs = sequences(&case["sequences"]);
    let cfg = BaumWelchConfig {
        max_iter: 1,
        tol: 0.0,
        ..BaumWelchConfig::default()
    };
    let fit = baum_welch(&start, &seqs, &cfg).unwrap();
    let first = &case["expected_fit"]["first_iteration"];
    let w = common::rows(&first["weights"]);
    let s = common::rows(&first["weighted_sums"]);
    for (state, (w_row, s_row)) in w.iter().zip(&s).enumerate() {
        for (dim, (w, s)) in w_row.iter().zip(s_row).enumerate() {
            let rate = fit.model.emission().rate(state, dim);
            let mean = intent_teleop::intent::truncated_exponential_mean(rate, upper);
            assert!(
                (mean - s / w).abs() < 1e-12,
                "state {state} dim {dim}: mean {mean} vs {}",
                s / w
            );
        }
    }
}

#[test]
fn exponential_em_matches_numpy() {
    let case = &common::json("tests/fixtures/hmm/baum_welch_exponential.json");
    let m = &case["model"];
    let start = Hmm::new(
        &common::f64s(&m["startprob"]),
        &common::rows(&m["transmat"]),
        Exponential::new(&common::rows(&m["rates"])).unwrap(),
    )
    .unwrap();
    let seqs = sequences(&case["sequences"]);
    let want = &case["expected_fit"];
    let fit = baum_welch(&start, &seqs, &config(case)).unwrap();
    let final_ll: f64 = seqs
        .iter()
        .map(|s| fit.model.log_likelihood(s).unwrap())
        .sum();
    check_common("exponential", &fit, want, final_ll);
    let d_rates = common::max_abs_diff(
        &fit.model.emission().rates(),
        &common::rows(&want["model"]["rates"]),
    );
    assert!(d_rates < 1e-9, "rates off by {d_rates}");
}
