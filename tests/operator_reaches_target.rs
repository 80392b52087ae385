//! In closed loop with the teleoperation pipeline and a kinematic arm (`q = q_target`), from the
//! default scene's home (about 0.86 m and 125-140 degrees from the targets used), a skilled
//! subject reaches the preshape criterion (10 mm, 5 degrees, held 0.5 s) unassisted in under
//! 30 s (median over seeds), and faster with oracle assistance; unskilled subjects take longer
//! than skilled ones (median over subjects, seeds and targets, a timeout counted as 120 s).

mod common;

use common::closed_loop::{subject, Trial};

const SEEDS: std::ops::Range<u64> = 0..6;
const TARGETS: [&str; 2] = ["C1/top", "B2/side"];

fn times(name: &str, target: &str, assisted: bool) -> Vec<f64> {
    let p = subject(name);
    SEEDS
        .map(|seed| {
            let mut t = Trial::new(&p, target, seed);
            t.assisted = assisted;
            t.run().completion_s.unwrap_or(120.0)
        })
        .collect()
}

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    0.5 * (v[(n - 1) / 2] + v[n / 2])
}

#[test]
fn skilled_reaches_in_plausible_time_and_faster_with_assistance() {
    for target in TARGETS {
        let plain = times("s1-skilled", target, false);
        let oracle = times("s1-skilled", target, true);
        let (m_plain, m_oracle) = (median(&plain), median(&oracle));
        println!("s1-skilled {target}: unassisted {plain:?} median {m_plain:.2} s; oracle {oracle:?} median {m_oracle:.2} s");
        assert!(m_plain < 30.0, "{target}: {plain:?}");
        let reached = plain.iter().filter(|t| **t < 120.0).count();
        assert!(
            reached >= 4,
            "{target}: only {reached} of 6 reached: {plain:?}"
        );
        assert!(oracle.iter().all(|t| *t < 30.0), "{target}: {oracle:?}");
        assert!(
            m_oracle < 0.8 * m_plain,
            "{target}: {m_oracle} against {m_plain}"
        );
    }
}

#[test]
fn unskilled_take_longer_than_skilled() {
    let group = |names: &[&str]| {
        let mut all = Vec::new();
        for n in names {
            for target in TARGETS {
                all.extend(times(n, target, false));
            }
        }
        all
    };
    let skilled = group(&["s1-skilled", "s2-skilled"]);
    let unskilled = group(&["s4-unskilled", "s5-unskilled"]);
    let (ms, mu) = (median(&skilled), median(&unskilled));
    println!("median completion: skilled {ms:.2} s, unskilled {mu:.2} s");
    println!("skilled {skilled:?}\nunskilled {unskilled:?}");
    assert!(mu > 1.1 * ms, "skilled {ms}, unskilled {mu}");
}
