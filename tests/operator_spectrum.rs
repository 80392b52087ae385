//! The synthetic operator's stylus has the steadiness of a real hand on a real device: the
//! power of its per-sample translation increments in the 8-12 Hz tremor band is at most 1% of
//! the total (the USF Omni and Geomagic Touch recordings have 0.5% and 0.2%), and no single
//! 10 ms sample moves the stylus more than 5 mm (the recordings' largest is 4.6 mm), for both
//! skill levels. The band fraction is Welch's estimate as `scipy.signal.welch` computes it,
//! checked here against scipy's numbers for the two recordings
//! (`tests/fixtures/spectra/make_band_power.py`).

mod common;

use std::f64::consts::TAU;

use common::closed_loop::{subject, Trial};
use intent_teleop::kinematics::pose_increment;
use intent_teleop::operator::streams::{read_pose_csv, read_usf, ReadOptions};
use intent_teleop::operator::MasterSample;
use nalgebra::Vector3;

const BAND_HZ: (f64, f64) = (8.0, 12.0);
const RATE_HZ: f64 = 100.0;
const SEGMENT: usize = 256;
/// The ceiling on the tremor band's share of the increments' power.
const BAND_FRACTION_MAX: f64 = 0.01;
/// The ceiling on one sample's stylus translation, mm.
const STEP_MAX_MM: f64 = 5.0;

/// Welch's one-sided power spectral density of `x` (Hann window of `SEGMENT` samples, half
/// overlap, each segment's mean removed), up to a constant factor: what `scipy.signal.welch`
/// returns with its defaults, per bin `k * RATE_HZ / SEGMENT`.
fn welch(x: &[f64]) -> Vec<f64> {
    let n = SEGMENT;
    let window: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (TAU * i as f64 / n as f64).cos())
        .collect();
    let mut psd = vec![0.0; n / 2 + 1];
    let mut start = 0;
    while start + n <= x.len() {
        let seg = &x[start..start + n];
        let mean = seg.iter().sum::<f64>() / n as f64;
        for (k, p) in psd.iter_mut().enumerate() {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, (v, w)) in seg.iter().zip(&window).enumerate() {
                let a = TAU * (k * i) as f64 / n as f64;
                re += (v - mean) * w * a.cos();
                im -= (v - mean) * w * a.sin();
            }
            let twice = if k == 0 || k == n / 2 { 1.0 } else { 2.0 };
            *p += twice * (re * re + im * im);
        }
        start += n / 2;
    }
    psd
}

/// The share of the summed three-axis power in the tremor band.
fn band_fraction(increments: &[Vector3<f64>]) -> f64 {
    let (mut total, mut band) = (0.0, 0.0);
    for axis in 0..3 {
        let x: Vec<f64> = increments.iter().map(|v| v[axis]).collect();
        for (k, p) in welch(&x).iter().enumerate() {
            let f = k as f64 * RATE_HZ / SEGMENT as f64;
            total += p;
            if f >= BAND_HZ.0 && f <= BAND_HZ.1 {
                band += p;
            }
        }
    }
    band / total
}

fn max_step_mm(increments: &[Vector3<f64>]) -> f64 {
    increments
        .iter()
        .map(|v| v.norm() * 1e3)
        .fold(0.0, f64::max)
}

/// The stylus translations the pipeline turns into increments: zero while the clutch is open.
fn clutched_increments(samples: &[MasterSample]) -> Vec<Vector3<f64>> {
    samples
        .windows(2)
        .map(|w| {
            if w[0].buttons.clutch() && w[1].buttons.clutch() {
                pose_increment(&w[0].pose, &w[1].pose)
                    .fixed_rows::<3>(0)
                    .into_owned()
            } else {
                Vector3::zeros()
            }
        })
        .collect()
}

fn reference(name: &str) -> (f64, f64) {
    let v = common::json("tests/fixtures/spectra/band_power.json");
    (
        v[name]["band_fraction_8_12_hz"].as_f64().unwrap(),
        v[name]["max_step_mm"].as_f64().unwrap(),
    )
}

#[test]
fn the_recordings_band_power_is_scipys() {
    let usf = read_usf(
        common::bytes(common::USF).as_slice(),
        &ReadOptions::default(),
    )
    .unwrap();
    let usf_inc: Vec<Vector3<f64>> = std::iter::once(usf.samples[0].pose.translation)
        .chain(
            usf.samples
                .windows(2)
                .map(|w| w[1].pose.translation - w[0].pose.translation),
        )
        .collect();
    let geo = read_pose_csv(
        common::bytes(common::POSE_CSV).as_slice(),
        &ReadOptions::default(),
    )
    .unwrap();
    let moving: Vec<_> = geo
        .samples
        .iter()
        .filter(|s| s.t_s > 2.92 && s.t_s < 25.2)
        .collect();
    let geo_inc: Vec<Vector3<f64>> = moving
        .windows(2)
        .map(|w| w[1].pose.translation - w[0].pose.translation)
        .collect();
    for (name, inc) in [("usf", &usf_inc), ("geomagic", &geo_inc)] {
        let (want_fraction, want_step) = reference(name);
        let (fraction, step) = (band_fraction(inc), max_step_mm(inc));
        println!("{name}: band {fraction:.5} (scipy {want_fraction:.5}), step {step:.3} mm");
        assert!(
            (fraction - want_fraction).abs() <= 1e-9 * want_fraction.max(1e-12) + 1e-12,
            "{name}: {fraction} vs scipy's {want_fraction}"
        );
        assert!(
            (step - want_step).abs() < 1e-9,
            "{name}: {step} vs {want_step}"
        );
        assert!(fraction < BAND_FRACTION_MAX && step < STEP_MAX_MM);
    }
}

#[test]
fn synthetic_subjects_are_as_steady_as_the_recordings() {
    let mut report = Vec::new();
    let mut worst = (0.0f64, 0.0f64);
    for name in [
        "s1-skilled",
        "s2-skilled",
        "s3-skilled",
        "s4-unskilled",
        "s5-unskilled",
        "s6-unskilled",
    ] {
        let p = subject(name);
        for (target, seed) in [("C1/top", 0), ("B2/side", 1), ("P2/front", 2)] {
            let run = Trial::new(&p, target, seed).run();
            let inc = clutched_increments(&run.samples);
            let (fraction, step) = (band_fraction(&inc), max_step_mm(&inc));
            report.push(format!(
                "{name} {target}: band {:.2}%, step {step:.2} mm",
                fraction * 100.0
            ));
            worst = (worst.0.max(fraction), worst.1.max(step));
        }
    }
    let report = report.join("\n");
    println!("{report}");
    assert!(
        worst.0 <= BAND_FRACTION_MAX,
        "band power over 1%:\n{report}"
    );
    assert!(worst.1 <= STEP_MAX_MM, "a step over 5 mm:\n{report}");
}
