//! The textbook example (Wikipedia's "Viterbi algorithm": start 0.6/0.4, transitions
//! 0.7/0.3 and 0.4/0.6, emissions normal/cold/dizzy 0.5/0.4/0.1 and 0.1/0.3/0.6) observed as
//! normal, cold, dizzy decodes as Healthy, Healthy, Fever with joint probability 0.01512, and
//! the observations have total probability 0.03628 (the sum over all eight paths).

use intent_teleop::intent::{Categorical, Hmm};

fn model() -> Hmm<Categorical> {
    let emission = Categorical::new(&[[0.5, 0.4, 0.1], [0.1, 0.3, 0.6]]).unwrap();
    Hmm::new(&[0.6, 0.4], &[[0.7, 0.3], [0.4, 0.6]], emission).unwrap()
}

#[test]
fn viterbi_path_is_healthy_healthy_fever_with_probability_0_01512() {
    let path = model().viterbi(&[0usize, 1, 2]).unwrap();
    assert_eq!(path.states, vec![0, 0, 1]);
    let p = path.log_prob.exp();
    assert!((p - 0.01512).abs() < 1e-15, "{p}");
}

#[test]
fn total_probability_is_the_sum_over_all_eight_paths() {
    let hmm = model();
    let obs = [0usize, 1, 2];
    let p = hmm.log_likelihood(&obs).unwrap().exp();
    assert!((p - 0.03628).abs() < 1e-15, "{p}");
    // By hand: every path's joint probability.
    let (pi, a, b) = (
        [0.6, 0.4],
        [[0.7, 0.3], [0.4, 0.6]],
        [[0.5, 0.4, 0.1], [0.1, 0.3, 0.6]],
    );
    let mut sum = 0.0;
    let mut best: (f64, [usize; 3]) = (0.0, [0; 3]);
    for z0 in 0..2 {
        for z1 in 0..2 {
            for z2 in 0..2 {
                let joint = pi[z0] * b[z0][0] * a[z0][z1] * b[z1][1] * a[z1][z2] * b[z2][2];
                sum += joint;
                if joint > best.0 {
                    best = (joint, [z0, z1, z2]);
                }
            }
        }
    }
    assert!((sum - p).abs() < 1e-15);
    assert_eq!(best.1, [0, 0, 1]);
}
