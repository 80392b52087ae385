//! The synthetic operator's increments look like a person's: at 100 Hz, while the clutch is held
//! and the stylus moves (translation step of at least 0.1 mm), the per-sample translation steps
//! of a skilled subject in the first 5.67 s (the recording's length) of the reaches that turn
//! the tool most have a median within a factor of two of the real USF Omni increments' and a
//! two-sample Kolmogorov-Smirnov distance below the bound stated here, and their net rotation
//! speed is within a factor of two of the recording's (whose per-sample rotation is gimbal
//! noise, shown here); during the reach its speed has a peak and a median within a factor of
//! three of the Geomagic Touch recording's, and its submovements have bell-shaped speed
//! profiles (the peak in the middle third, the ends slow).

mod common;

use common::closed_loop::{subject, Trial};
use intent_teleop::kinematics::{pose_increment, Pose};
use intent_teleop::operator::streams::{read_pose_csv, read_usf, ReadOptions};
use intent_teleop::operator::MasterSample;

/// A sample counts as moving when its translation step is at least this, mm.
const MOVING_MM: f64 = 0.1;
/// Bound on the two-sample KS distance of the translation steps (measured: see the assertion
/// messages).
const KS_TRANSLATION_MAX: f64 = 0.25;

/// The two-sample Kolmogorov-Smirnov statistic `sup |F_a - F_b|`.
fn ks_distance(a: &[f64], b: &[f64]) -> f64 {
    let mut a = a.to_vec();
    let mut b = b.to_vec();
    a.sort_by(f64::total_cmp);
    b.sort_by(f64::total_cmp);
    let (na, nb) = (a.len() as f64, b.len() as f64);
    let (mut i, mut j, mut d) = (0usize, 0usize, 0.0f64);
    while i < a.len() && j < b.len() {
        let x = a[i].min(b[j]);
        while i < a.len() && a[i] <= x {
            i += 1;
        }
        while j < b.len() && b[j] <= x {
            j += 1;
        }
        d = d.max((i as f64 / na - j as f64 / nb).abs());
    }
    d
}

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Translation (mm) and rotation (deg) magnitudes of successive clutched, moving samples.
fn moving_steps(samples: &[MasterSample]) -> (Vec<f64>, Vec<f64>) {
    let mut tr = Vec::new();
    let mut rot = Vec::new();
    for w in samples.windows(2) {
        if !(w[0].buttons.clutch() && w[1].buttons.clutch()) {
            continue;
        }
        let v = pose_increment(&w[0].pose, &w[1].pose);
        let t_mm = v.fixed_rows::<3>(0).norm() * 1e3;
        if t_mm >= MOVING_MM {
            tr.push(t_mm);
            rot.push(v.fixed_rows::<3>(3).norm().to_degrees());
        }
    }
    (tr, rot)
}

/// The default scene's reaches that turn the tool most (89-109 degrees from home), over their
/// first 5.67 s, the length of the USF recording (567 samples): a reach, not the fine
/// positioning that follows it.
const USF_DURATION_S: f64 = 5.67;
const TURNING_TARGETS: [&str; 4] = ["P1/right", "C1/side+60", "P2/right", "P2/top"];

/// The per-sample translation steps (mm) of those reaches, and each reach's net rotation
/// speed over them (the angle between its first and last stylus orientations over the time,
/// deg/s).
fn synthetic_steps() -> (Vec<f64>, Vec<f64>) {
    let p = subject("s1-skilled");
    let mut tr = Vec::new();
    let mut rates = Vec::new();
    for (seed, target) in TURNING_TARGETS.iter().enumerate() {
        let run = Trial::new(&p, target, seed as u64).run();
        let head: Vec<MasterSample> = run
            .samples
            .iter()
            .filter(|s| s.t_s < USF_DURATION_S)
            .copied()
            .collect();
        let (a, _) = moving_steps(&head);
        tr.extend(a);
        rates.push(net_rotation_deg_per_s(&head));
    }
    (tr, rates)
}

/// The angle between the first and the last stylus orientations over the time between them.
fn net_rotation_deg_per_s(samples: &[MasterSample]) -> f64 {
    let (first, last) = (samples[0], samples[samples.len() - 1]);
    (last.pose.rotation * first.pose.rotation.inverse())
        .angle()
        .to_degrees()
        / (last.t_s - first.t_s)
}

/// Lag-one autocorrelation.
fn lag1(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    let var: f64 = x.iter().map(|v| (v - m) * (v - m)).sum();
    let cov: f64 = x.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum();
    cov / var
}

#[test]
fn ks_distance_of_known_samples() {
    assert_eq!(ks_distance(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0]), 0.0);
    assert_eq!(ks_distance(&[1.0, 2.0], &[3.0, 4.0]), 1.0);
    assert!((ks_distance(&[1.0, 2.0, 3.0, 4.0], &[2.5, 3.5]) - 0.5).abs() < 1e-12);
}

#[test]
fn increments_match_the_usf_recording() {
    let usf = read_usf(
        common::bytes(common::USF).as_slice(),
        &ReadOptions::default(),
    )
    .unwrap();
    let mut first = usf.samples.clone();
    // The stylus starts at the identity one period before the first sample.
    first.insert(
        0,
        MasterSample {
            t_s: -0.01,
            pose: Pose::identity(),
            buttons: first[0].buttons,
        },
    );
    let (real_t, real_r) = moving_steps(&first);
    let (syn_t, syn_rates) = synthetic_steps();
    let (mt_real, mt_syn) = (median(&real_t), median(&syn_t));
    let ks_t = ks_distance(&real_t, &syn_t);
    // The recording's rotation increments are mostly white noise (the gimbal's readings: lag-one
    // autocorrelation 0.01-0.42 per axis, where its translation's is 0.98-0.99, and 0.3-0.8
    // degrees per sample against a net turn of about 113 degrees in 5.67 s). The synthetic
    // stylus has no such noise, so its rotation is held to the recording's net rotation speed,
    // not to its per-sample steps.
    let increments: Vec<nalgebra::Vector3<f64>> = first
        .windows(2)
        .map(|w| {
            pose_increment(&w[0].pose, &w[1].pose)
                .fixed_rows::<3>(3)
                .into_owned()
        })
        .collect();
    let noisy = (0..3).all(|a| lag1(&increments.iter().map(|v| v[a]).collect::<Vec<_>>()) < 0.5);
    let smooth = (0..3).all(|a| {
        let t: Vec<f64> = first
            .windows(2)
            .map(|w| pose_increment(&w[0].pose, &w[1].pose)[a])
            .collect();
        lag1(&t) > 0.95
    });
    assert!(
        noisy && smooth,
        "the recording's rotation is noise, its translation smooth"
    );
    let rate_real = net_rotation_deg_per_s(&first);
    let rate_syn = median(&syn_rates);
    let report = format!(
        "translation median real {mt_real:.3} mm, synthetic {mt_syn:.3} mm, KS {ks_t:.3}; \
         net rotation real {rate_real:.1} deg/s, synthetic {rate_syn:.1} deg/s (median of \
         {syn_rates:.1?}); rotation steps median real {:.3} deg; n real {}, synthetic {}",
        median(&real_r),
        real_t.len(),
        syn_t.len()
    );
    println!("{report}");
    assert!(mt_syn / mt_real < 2.0 && mt_real / mt_syn < 2.0, "{report}");
    assert!(ks_t < KS_TRANSLATION_MAX, "{report}");
    assert!(
        rate_syn / rate_real < 2.0 && rate_real / rate_syn < 2.0,
        "{report}"
    );
}

#[test]
fn speed_profile_matches_the_geomagic_recording() {
    let geo = read_pose_csv(
        common::bytes(common::POSE_CSV).as_slice(),
        &ReadOptions::default(),
    )
    .unwrap();
    // Speeds (mm/s) between successive samples while the device moves (2.92 s to 25.20 s, see
    // the recordings' README).
    let real: Vec<f64> = geo
        .samples
        .windows(2)
        .filter(|w| w[0].t_s > 2.92 && w[1].t_s < 25.2)
        .map(|w| {
            (w[1].pose.translation - w[0].pose.translation).norm() * 1e3 / (w[1].t_s - w[0].t_s)
        })
        .collect();
    let p = subject("s1-skilled");
    let run = Trial::new(&p, "C1/top", 0).run();
    let dt = 0.01;
    let syn: Vec<f64> = run
        .samples
        .windows(2)
        .filter(|w| w[0].buttons.clutch() && w[1].buttons.clutch())
        .map(|w| (w[1].pose.translation - w[0].pose.translation).norm() * 1e3 / dt)
        .filter(|v| *v >= MOVING_MM / dt)
        .collect();
    let real_moving: Vec<f64> = real
        .iter()
        .copied()
        .filter(|v| *v >= MOVING_MM / dt)
        .collect();
    let peak = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    let (pk_r, pk_s) = (peak(&real_moving), peak(&syn));
    let (md_r, md_s) = (median(&real_moving), median(&syn));
    let report = format!(
        "speed peak real {pk_r:.1} mm/s, synthetic {pk_s:.1} mm/s; median real {md_r:.1} mm/s, \
         synthetic {md_s:.1} mm/s"
    );
    println!("{report}");
    assert!(pk_s / pk_r < 3.0 && pk_r / pk_s < 3.0, "{report}");
    assert!(md_s / md_r < 3.0 && md_r / md_s < 3.0, "{report}");

    // Bell shape: split the clutched speed trace into movements (runs above 10 mm/s between
    // pauses) and look at the longer ones.
    let speeds: Vec<(bool, f64)> = run
        .samples
        .windows(2)
        .map(|w| {
            (
                w[0].buttons.clutch() && w[1].buttons.clutch(),
                (w[1].pose.translation - w[0].pose.translation).norm() * 1e3 / dt,
            )
        })
        .collect();
    let mut segments: Vec<Vec<f64>> = Vec::new();
    let mut cur: Vec<f64> = Vec::new();
    for (clutched, v) in speeds {
        if clutched && v > 10.0 {
            cur.push(v);
        } else if !cur.is_empty() {
            segments.push(std::mem::take(&mut cur));
        }
    }
    let long: Vec<&Vec<f64>> = segments.iter().filter(|s| s.len() >= 20).collect();
    assert!(long.len() >= 3, "{} long movements", long.len());
    let mut bell = 0;
    for s in &long {
        let n = s.len();
        let (imax, vmax) =
            s.iter().enumerate().fold(
                (0, 0.0),
                |acc, (i, v)| if *v > acc.1 { (i, *v) } else { acc },
            );
        let mid = imax >= n / 5 && imax <= n - n / 5;
        let ends_slow = s[0] < 0.5 * vmax && s[n - 1] < 0.5 * vmax;
        if mid && ends_slow {
            bell += 1;
        }
    }
    let frac = bell as f64 / long.len() as f64;
    println!("bell-shaped: {bell} of {} movements", long.len());
    assert!(
        frac >= 0.6,
        "only {bell} of {} movements are bell-shaped",
        long.len()
    );
}
