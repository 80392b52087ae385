//! The synthetic operator is deterministic from its seed: the same seed gives identical samples
//! in closed loop, different seeds give different ones; a sample comes every increment period.

mod common;

use common::closed_loop::{subject, Trial};

#[test]
fn same_seed_same_samples_different_seed_different() {
    let p = subject("s4-unskilled");
    let run = |seed| {
        let mut t = Trial::new(&p, "C1/top", seed);
        t.max_s = 8.0;
        t.run()
    };
    let a = run(7);
    let b = run(7);
    let c = run(8);
    assert_eq!(a.samples.len(), b.samples.len());
    assert!(a.samples == b.samples, "same seed, different samples");
    assert!(a.samples != c.samples, "different seeds, same samples");
    for (k, s) in a.samples.iter().enumerate() {
        assert!(
            (s.t_s - k as f64 * 0.01).abs() < 1e-9,
            "sample {k} at {}",
            s.t_s
        );
    }
}
