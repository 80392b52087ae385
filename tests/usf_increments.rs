//! The USF increment text integrates into 567 stylus poses (its cut 568th line is dropped with
//! a warning, or refused in strict mode), and Eqs. 8-14 applied to successive integrated poses
//! give the file's increments back: the translation exactly up to float rounding, the rotation
//! to second order in the angle.

mod common;

use intent_teleop::kinematics::{pose_increment, Pose};
use intent_teleop::operator::streams::{read_usf, ReadOptions, StreamError, StreamWarning};
use intent_teleop::operator::{InputSource, OperatorView};

fn file_increments() -> Vec<[f64; 6]> {
    let text = String::from_utf8(common::bytes(common::USF)).unwrap();
    text.lines()
        .filter_map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
            (v.len() == 6).then(|| [v[0], v[1], v[2], v[3], v[4], v[5]])
        })
        .collect()
}

#[test]
fn gives_567_samples_and_warns_about_the_cut_line() {
    let s = read_usf(&common::bytes(common::USF)[..], &ReadOptions::default()).unwrap();
    assert_eq!(s.len(), 567);
    assert_eq!(
        s.warnings,
        [StreamWarning::TruncatedLastLine {
            line: 568,
            expected: 6,
            found: 4
        }]
    );
    let text = s.warnings[0].to_string();
    assert!(
        text.contains("line 568") && text.contains("skipped"),
        "{text}"
    );
    assert!(s.samples.iter().all(|x| x.buttons.clutch()));
    // 100 Hz by default: t = k / 100.
    assert_eq!(s.samples[0].t_s, 0.0);
    assert_eq!(s.samples[566].t_s, 5.66);
    assert_eq!(s.sample_period_s(), 0.01);
}

#[test]
fn strict_mode_refuses_the_cut_line() {
    let opts = ReadOptions {
        strict: true,
        ..ReadOptions::default()
    };
    let err = read_usf(&common::bytes(common::USF)[..], &opts).unwrap_err();
    assert_eq!(
        err,
        StreamError::TruncatedLine {
            line: 568,
            expected: 6,
            found: 4
        }
    );
}

#[test]
fn the_rate_is_a_parameter() {
    let opts = ReadOptions {
        usf_rate_hz: 500.0,
        ..ReadOptions::default()
    };
    let mut s = read_usf(&common::bytes(common::USF)[..], &opts).unwrap();
    assert_eq!(s.sample_period_s(), 1.0 / 500.0);
    assert_eq!(s.samples[10].t_s, 10.0 / 500.0);
    let view = OperatorView {
        t_s: 0.0,
        tool: Pose::identity(),
        target: None,
        surroundings: None,
        changes_of_mind: 0,
    };
    let first = s.next_sample(&view).unwrap();
    assert_eq!(first, s.samples[0]);
}

#[test]
fn increments_of_integrated_poses_are_the_files() {
    let s = read_usf(&common::bytes(common::USF)[..], &ReadOptions::default()).unwrap();
    let inc = file_increments();
    assert_eq!(inc.len(), 567);
    let mut previous = Pose::identity();
    let (mut worst_v, mut worst_w_rel): (f64, f64) = (0.0, 0.0);
    for (k, (sample, d)) in s.samples.iter().zip(&inc).enumerate() {
        let v = pose_increment(&previous, &sample.pose);
        // Translation: millimetres to metres, exact up to the rounding of p_k - p_(k-1).
        for i in 0..3 {
            let want = d[i] * 1e-3;
            let scale = sample.pose.translation.abs().max() + previous.translation.abs().max();
            let err = (v[i] - want).abs();
            assert!(
                err <= 4.0 * f64::EPSILON * scale.max(1e-3),
                "line {}: v{i} {} vs {want}",
                k + 1,
                v[i]
            );
            worst_v = worst_v.max(err);
        }
        // Rotation: Eq. 14 gives sin|w| w/|w|, so |w_eq14 - w| <= |w|^3 / 6 (+ rounding).
        let w = nalgebra::Vector3::new(d[3], d[4], d[5]).map(f64::to_radians);
        let got = nalgebra::Vector3::new(v[3], v[4], v[5]);
        let bound = w.norm().powi(3) / 6.0 + 1e-13;
        assert!(
            (got - w).norm() <= bound,
            "line {}: {got:?} vs {w:?}",
            k + 1
        );
        if w.norm() > 0.0 {
            worst_w_rel = worst_w_rel.max((got - w).norm() / w.norm().powi(3));
        }
        previous = sample.pose;
    }
    eprintln!("largest translation error {worst_v:.2e} m; largest |w_eq14 - w| / |w|^3 = {worst_w_rel:.3}");
}
