//! The online filter's forgetting and window scores are exactly what `Memory` documents, in
//! terms of the batch log-likelihoods `L_t = ln P(x_1..t)` and `ln c_t = L_t - L_{t-1}`:
//! a window of `W` scores `L_t - L_{t-W}` (`L_t` while `t <= W`), a forgetting factor `f`
//! scores `sum_u f^(t-u) ln c_u`, and `f = 1` is the full log-likelihood; and with either, the
//! better-scoring of two models changes within a few ticks of the operator changing their
//! mind, where the full log-likelihood stays with the old model.

mod common;

use std::borrow::Borrow;

use intent_teleop::intent::{Categorical, Emission, Hmm, Memory, OnlineForward};

fn prefix_log_likelihoods<E: Emission, O: Borrow<E::Obs>>(hmm: &Hmm<E>, seq: &[O]) -> Vec<f64> {
    (1..=seq.len())
        .map(|t| hmm.log_likelihood(&seq[..t]).unwrap())
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

fn check<E: Emission, O: Borrow<E::Obs>>(label: &str, hmm: &Hmm<E>, seq: &[O]) {
    let l = prefix_log_likelihoods(hmm, seq);
    for w in [1, 3, 10] {
        let mut f = OnlineForward::for_model(hmm, Memory::Window { ticks: w }).unwrap();
        for (t, x) in seq.iter().enumerate() {
            f.update(hmm, x.borrow()).unwrap();
            let want = if t >= w { l[t] - l[t - w] } else { l[t] };
            assert!(
                close(f.log_likelihood(), want),
                "{label} W={w} t={t}: {} vs {want}",
                f.log_likelihood()
            );
            assert_eq!(f.total_log_likelihood(), l[t]);
        }
    }
    for factor in [0.5, 0.9, 0.99] {
        let mut f = OnlineForward::for_model(hmm, Memory::Forgetting { factor }).unwrap();
        for (t, x) in seq.iter().enumerate() {
            f.update(hmm, x.borrow()).unwrap();
            let want: f64 = (0..=t)
                .map(|u| {
                    let c = if u == 0 { l[0] } else { l[u] - l[u - 1] };
                    factor.powi((t - u) as i32) * c
                })
                .sum();
            assert!(close(f.log_likelihood(), want), "{label} f={factor} t={t}");
        }
    }
    let mut one = OnlineForward::for_model(hmm, Memory::Forgetting { factor: 1.0 }).unwrap();
    for (t, x) in seq.iter().enumerate() {
        one.update(hmm, x.borrow()).unwrap();
        assert_eq!(one.log_likelihood(), l[t]);
    }
}

#[test]
fn window_and_forgetting_scores_are_the_documented_sums() {
    for file in common::HMM_FIXTURES {
        for case in common::hmm_cases(file) {
            let model = &case["model"];
            for (j, seq) in case["sequences"].as_array().unwrap().iter().enumerate() {
                let label = format!("{file} sequence {j}");
                match model["kind"].as_str().unwrap() {
                    "categorical" => check(
                        &label,
                        &common::categorical_hmm(model),
                        &common::symbols(seq),
                    ),
                    _ => check(&label, &common::exponential_hmm(model), &common::rows(seq)),
                }
            }
        }
    }
}

#[test]
fn a_long_window_stays_exact() {
    // Many laps of the ring buffer: the running sum is re-summed every lap.
    let b = Categorical::new(&[[0.7, 0.3], [0.2, 0.8]]).unwrap();
    let hmm = Hmm::new(&[0.5, 0.5], &[[0.95, 0.05], [0.05, 0.95]], b).unwrap();
    let mut rng = common::rng(5);
    let seq: Vec<usize> = (0..20_000)
        .map(|_| usize::from(rand::RngExt::random_bool(&mut rng, 0.4)))
        .collect();
    let w = 37;
    let mut f = OnlineForward::for_model(&hmm, Memory::Window { ticks: w }).unwrap();
    let mut full = OnlineForward::for_model(&hmm, Memory::Full).unwrap();
    let mut cs = Vec::new();
    for x in &seq {
        cs.push(full.update(&hmm, x).unwrap());
        f.update(&hmm, x).unwrap();
        let want: f64 = cs[cs.len().saturating_sub(w)..].iter().sum();
        assert!((f.log_likelihood() - want).abs() < 1e-9);
    }
}

/// Two "objects": A emits symbol 0 with probability 0.8, B with 0.3 (one state each, so the
/// score is the whole story).
fn object(p0: f64) -> Hmm<Categorical> {
    Hmm::new(
        &[1.0],
        &[[1.0]],
        Categorical::new(&[[p0, 1.0 - p0]]).unwrap(),
    )
    .unwrap()
}

/// The first tick (after the switch at tick 200) from which B scores above A to the end.
fn switch_tick(memory: Memory) -> Option<usize> {
    let (a, b) = (object(0.8), object(0.3));
    let mut fa = OnlineForward::for_model(&a, memory).unwrap();
    let mut fb = OnlineForward::for_model(&b, memory).unwrap();
    let seq: Vec<usize> = [vec![0; 200], vec![1; 60]].concat();
    let mut since = None;
    for (t, x) in seq.iter().enumerate() {
        fa.update(&a, x).unwrap();
        fb.update(&b, x).unwrap();
        if fb.log_likelihood() > fa.log_likelihood() {
            since.get_or_insert(t);
        } else {
            since = None;
        }
    }
    since.map(|t| t - 200)
}

#[test]
fn forgetting_or_a_window_lets_the_operator_change_their_mind() {
    assert_eq!(switch_tick(Memory::Full), None);
    // A window of 20: B wins once it holds n ones with n ln(0.7/0.2) > (20-n) ln(0.8/0.3),
    // i.e. n >= 9, on the ninth tick after the switch.
    assert_eq!(switch_tick(Memory::Window { ticks: 20 }), Some(8));
    let f = switch_tick(Memory::Forgetting { factor: 0.9 }).unwrap();
    assert!(f <= 10, "{f}");
}
