//! The rate estimators recover the rates of the distributions their samples were drawn from,
//! within 4 standard errors of the maximum-likelihood estimate (`rate / sqrt(n)` for the
//! exponential, `1 / sqrt(n Var X)` for the truncated exponential, whose Fisher information is
//! the variance): positive, zero and negative truncated-exponential rates alike. The truncated
//! solver inverts the mean equation `mean = 1/rate - upper / (exp(rate upper) - 1)` to full
//! precision (rate 0 exactly at `mean = upper / 2`, negative above), its mean and variance
//! match numerical integration, and degenerate samples are refused.

mod common;

use intent_teleop::intent::train::{
    exponential_rate_mle, truncated_exponential_mean, truncated_exponential_rate_for_mean,
    truncated_exponential_rate_mle, truncated_exponential_variance, TrainError,
};
use rand::rngs::ChaCha8Rng;
use rand::RngExt;
use rand_distr::{Distribution, Exp};

/// A draw from the truncated exponential on `[0, upper]` by inverting its CDF.
fn truncated_sample(rng: &mut ChaCha8Rng, rate: f64, upper: f64) -> f64 {
    let u: f64 = rng.random();
    if rate == 0.0 {
        u * upper
    } else {
        (-(u * (-rate * upper).exp_m1()).ln_1p() / rate).clamp(0.0, upper)
    }
}

#[test]
fn exponential_rate_is_recovered_within_four_standard_errors() {
    let mut rng = common::rng(31);
    let n = 20_000;
    for rate in [0.5, 3.0, 20.0] {
        let exp = Exp::new(rate).unwrap();
        let xs: Vec<f64> = (0..n).map(|_| exp.sample(&mut rng)).collect();
        let est = exponential_rate_mle(&xs).unwrap();
        let se = rate / (n as f64).sqrt();
        assert!(
            (est - rate).abs() < 4.0 * se,
            "rate {rate}: {est} (se {se})"
        );
    }
}

#[test]
fn truncated_rate_is_recovered_within_four_standard_errors() {
    let mut rng = common::rng(32);
    let n = 20_000;
    for upper in [2.0, 1.0] {
        for rate in [-4.0, -0.7, 0.0, 0.7, 3.0, 15.0] {
            let xs: Vec<f64> = (0..n)
                .map(|_| truncated_sample(&mut rng, rate, upper))
                .collect();
            let est = truncated_exponential_rate_mle(&xs, upper).unwrap();
            let se = 1.0 / (n as f64 * truncated_exponential_variance(rate, upper)).sqrt();
            assert!(
                (est - rate).abs() < 4.0 * se,
                "rate {rate} on [0, {upper}]: {est} (se {se})"
            );
        }
    }
}

#[test]
fn solver_inverts_the_mean_equation() {
    for upper in [0.5, 1.0, 2.0, 7.0] {
        for rate in [
            -300.0, -20.0, -1.0, -0.02, -1e-3, -1e-8, 1e-8, 1e-3, 0.02, 1.0, 20.0, 300.0,
        ] {
            let mean = truncated_exponential_mean(rate, upper);
            let back = truncated_exponential_rate_for_mean(mean, upper).unwrap();
            // The mean moves by about Var X per unit rate, so the rate is determined to about
            // eps * mean / Var X.
            let tol = 1e-12 * (1.0 + rate.abs())
                + 8.0 * f64::EPSILON * mean / truncated_exponential_variance(rate, upper);
            assert!(
                (back - rate).abs() < tol,
                "rate {rate} on [0, {upper}]: mean {mean}, back {back}"
            );
            // The root solves the equation.
            let again = truncated_exponential_mean(back, upper);
            assert!((again - mean).abs() < 4.0 * f64::EPSILON * upper, "{rate}");
        }
        assert_eq!(
            truncated_exponential_rate_for_mean(upper / 2.0, upper).unwrap(),
            0.0
        );
        assert!(truncated_exponential_rate_for_mean(0.6 * upper, upper).unwrap() < 0.0);
        assert!(truncated_exponential_rate_for_mean(0.4 * upper, upper).unwrap() > 0.0);
        // Means near the ends: rate about +-1/distance from the end.
        let near0 = truncated_exponential_rate_for_mean(1e-9 * upper, upper).unwrap();
        assert!((near0 * 1e-9 * upper - 1.0).abs() < 1e-9, "{near0}");
        let near_top = truncated_exponential_rate_for_mean(upper * (1.0 - 1e-9), upper).unwrap();
        assert!((near_top * 1e-9 * upper + 1.0).abs() < 1e-6, "{near_top}");
    }
}

#[test]
fn mean_and_variance_match_numerical_integration() {
    let upper = 2.0;
    let n = 20_000;
    let h = upper / n as f64;
    for rate in [-6.0, -1.0, 0.0, 1e-6, 0.05, 1.0, 6.0] {
        let density = |x: f64| {
            if rate == 0.0 {
                1.0 / upper
            } else {
                rate * (-rate * x).exp() / -(-rate * upper).exp_m1()
            }
        };
        let simpson = |f: &dyn Fn(f64) -> f64| {
            let mut s = f(0.0) + f(upper);
            for i in 1..n {
                s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i as f64 * h);
            }
            s * h / 3.0
        };
        let mean = simpson(&|x| x * density(x));
        let var = simpson(&|x| (x - mean).powi(2) * density(x));
        assert!(
            (mean - truncated_exponential_mean(rate, upper)).abs() < 1e-10,
            "rate {rate}: mean {mean}"
        );
        assert!(
            (var - truncated_exponential_variance(rate, upper)).abs() < 1e-10,
            "rate {rate}: variance {var}"
        );
    }
}

#[test]
fn missing_samples_are_skipped_and_degenerate_ones_refused() {
    assert_eq!(exponential_rate_mle(&[0.5, f64::NAN, 1.5]).unwrap(), 1.0);
    assert!(matches!(
        exponential_rate_mle(&[]),
        Err(TrainError::NoSamples { .. })
    ));
    assert!(matches!(
        exponential_rate_mle(&[f64::NAN]),
        Err(TrainError::NoSamples { .. })
    ));
    assert!(matches!(
        exponential_rate_mle(&[0.0, 0.0]),
        Err(TrainError::DegenerateMean { .. })
    ));
    let err = exponential_rate_mle(&[1.0, -0.1]).unwrap_err();
    assert!(matches!(err, TrainError::SampleOutOfRange { index: 1, .. }));
    assert!(err.to_string().contains("sample 1 = -0.1"), "{err}");
    assert!(matches!(
        truncated_exponential_rate_mle(&[0.5, 2.5], 2.0),
        Err(TrainError::SampleOutOfRange { index: 1, .. })
    ));
    assert!(matches!(
        truncated_exponential_rate_mle(&[2.0, 2.0], 2.0),
        Err(TrainError::DegenerateMean { .. })
    ));
    assert!(matches!(
        truncated_exponential_rate_mle(&[0.0], 2.0),
        Err(TrainError::DegenerateMean { .. })
    ));
    for upper in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            truncated_exponential_rate_mle(&[0.5], upper),
            Err(TrainError::InvalidParameter { field: "upper", .. })
        ));
    }
    assert!(truncated_exponential_rate_for_mean(f64::NAN, 2.0).is_err());
}
