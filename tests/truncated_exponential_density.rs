//! The truncated exponential `rate exp(-rate x) / (1 - exp(-rate upper))` on `[0, upper]` is a
//! proper density for every finite rate: it integrates to 1 for positive, negative, tiny and
//! zero rates, equals the closed form where that is well conditioned, is the uniform
//! `1 / upper` at rate 0 and continuous through it, and is zero outside `[0, upper]`.

use intent_teleop::intent::{
    hmm::truncated_exponential_log_normaliser, PerDimension, TruncatedExponential,
};

const RATES: [f64; 14] = [
    -60.0, -7.5, -1.0, -0.01, -1e-7, -1e-13, 0.0, 1e-13, 1e-7, 0.004, 0.5, 3.0, 25.0, 60.0,
];

/// Simpson's rule on `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        s += w * f(a + i as f64 * h);
    }
    s * h / 3.0
}

#[test]
fn integrates_to_one_for_every_rate() {
    for upper in [1.0, 2.0, 0.3] {
        let model = TruncatedExponential::new(&[RATES], upper).unwrap();
        for (d, rate) in RATES.iter().enumerate() {
            let total = simpson(|x| model.log_density(0, d, x).exp(), 0.0, upper, 40_000);
            assert!(
                (total - 1.0).abs() < 1e-9,
                "rate {rate}, upper {upper}: integral {total}"
            );
        }
    }
}

#[test]
fn equals_the_closed_form_and_is_uniform_at_zero() {
    let upper: f64 = 2.0;
    for rate in [-10.0_f64, -2.0, -0.3, 0.3, 2.0, 10.0] {
        let direct = (rate / (1.0 - (-rate * upper).exp())).ln();
        let ours = truncated_exponential_log_normaliser(rate, upper);
        assert!(
            (ours - direct).abs() < 1e-13,
            "rate {rate}: {ours} vs {direct}"
        );
    }
    let uniform = -upper.ln();
    assert_eq!(truncated_exponential_log_normaliser(0.0, upper), uniform);
    for rate in [1e-300_f64, 1e-12, -1e-12, 1e-9, -1e-9] {
        let v = truncated_exponential_log_normaliser(rate, upper);
        assert!(
            (v - uniform).abs() < 2.0 * rate.abs() * upper,
            "rate {rate}: {v}"
        );
    }
    // Both sides of the series cut-off (|rate upper| = 0.01) agree.
    for a in [0.01_f64, -0.01] {
        let below = truncated_exponential_log_normaliser(a * (1.0 - 1e-14) / upper, upper);
        let above = truncated_exponential_log_normaliser(a * (1.0 + 1e-14) / upper, upper);
        assert!((below - above).abs() < 1e-14, "{a}: {below} vs {above}");
    }
    // Huge rates of either sign stay finite: the density piles up at one end.
    let model = TruncatedExponential::new(&[[800.0, -800.0]], upper).unwrap();
    assert!((model.log_density(0, 0, 0.0) - 800.0_f64.ln()).abs() < 1e-12);
    assert!((model.log_density(0, 1, upper) - 800.0_f64.ln()).abs() < 1e-12);
}

#[test]
fn zero_outside_the_support() {
    let model = TruncatedExponential::new(&[[2.0, -2.0]], 2.0).unwrap();
    for d in 0..2 {
        assert_eq!(model.log_density(0, d, -1e-12), f64::NEG_INFINITY);
        assert_eq!(model.log_density(0, d, 2.0 + 1e-12), f64::NEG_INFINITY);
        assert!(model.log_density(0, d, 0.0).is_finite());
        assert!(model.log_density(0, d, 2.0).is_finite());
    }
    // Unknown states or dimensions are not an error and not a panic.
    assert_eq!(model.log_density(1, 0, 1.0), f64::NEG_INFINITY);
    assert_eq!(model.log_density(0, 2, 1.0), f64::NEG_INFINITY);
}
