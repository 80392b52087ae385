//! The report's statistics against scipy 1.17.1 (`tests/fixtures/stats/make_fixtures.py`).

use intent_teleop::report::stats::{
    student_t_quantile, wilcoxon_signed_rank, MeanInterval, WilcoxonMethod,
};

fn fixture() -> serde_json::Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/stats/stats.json"
    ))
    .expect("the stats fixture is committed");
    serde_json::from_str(&text).expect("the stats fixture is JSON")
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().expect("a number")
}

#[test]
fn student_t_quantiles_equal_scipy() {
    let fx = fixture();
    let cases = fx["t_quantiles"].as_array().expect("cases");
    assert!(cases.len() >= 20);
    for c in cases {
        let (p, dof, t) = (f(&c["p"]), f(&c["dof"]), f(&c["t"]));
        let ours = student_t_quantile(p, dof);
        assert!(
            (ours - t).abs() < 1e-9 * t.abs().max(1.0),
            "p {p} dof {dof}: {ours} vs scipy {t}"
        );
    }
}

#[test]
fn mean_intervals_equal_scipy() {
    for c in fixture()["intervals"].as_array().expect("cases") {
        let x: Vec<f64> = c["x"].as_array().expect("x").iter().map(f).collect();
        let ci = MeanInterval::of(&x);
        assert_eq!(ci.n, x.len());
        for (ours, theirs) in [
            (ci.mean, &c["mean"]),
            (ci.low, &c["low"]),
            (ci.high, &c["high"]),
        ] {
            assert!(
                (ours - f(theirs)).abs() < 1e-9,
                "n {}: {ours} vs {}",
                x.len(),
                theirs
            );
        }
    }
}

#[test]
fn wilcoxon_equals_scipy_for_every_method() {
    let mut methods = Vec::new();
    for c in fixture()["wilcoxon"].as_array().expect("cases") {
        let d: Vec<f64> = c["d"].as_array().expect("d").iter().map(f).collect();
        let w = wilcoxon_signed_rank(&d);
        let name = c["name"].as_str().unwrap_or("?");
        let method = match c["method"].as_str() {
            Some("exact") => WilcoxonMethod::Exact,
            Some("permutation") => WilcoxonMethod::Permutation,
            _ => WilcoxonMethod::Normal,
        };
        assert_eq!(w.method, method, "{name}");
        assert_eq!(w.statistic, f(&c["statistic"]), "{name}");
        let p = f(&c["p"]);
        assert!(
            (w.p_value - p).abs() < 1e-12 + 1e-9 * p,
            "{name}: p {} vs scipy {p}",
            w.p_value
        );
        methods.push(method);
    }
    for m in [
        WilcoxonMethod::Exact,
        WilcoxonMethod::Permutation,
        WilcoxonMethod::Normal,
    ] {
        assert!(methods.contains(&m), "the fixture covers {m:?}");
    }
}
