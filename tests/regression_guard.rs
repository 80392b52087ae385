//! The recognition-accuracy regression guard: the small fixed-seed guard study, held to its
//! committed baseline (`results/baselines/guard.toml`, written by `make_guard.py` beside it).
//! A change that makes recognition or assistance worse than the baseline allows fails here.

mod common;

#[test]
fn the_guard_study_holds_its_committed_baseline() {
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("guard-study");
    let out_s = out.to_str().expect("utf-8 path");
    let (code, stdout, stderr) = common::run_cli(&[
        "run",
        "studies/guard.toml",
        "--out",
        out_s,
        "--force",
        "--quiet",
    ]);
    assert_eq!(code, 0, "the guard study runs: {stdout}{stderr}");
    let (code, stdout, stderr) =
        common::run_cli(&["check", out_s, "--baseline", "results/baselines/guard.toml"]);
    let baseline = std::fs::read_to_string(common::path("results/baselines/guard.toml"))
        .expect("the baseline is committed");
    let checks = baseline.matches("[[check]]").count();
    assert!(checks >= 10, "the baseline names {checks} checks");
    // Every check is printed with its measured value, and all hold.
    assert_eq!(
        stdout.lines().filter(|l| l.ends_with("  ok")).count(),
        checks,
        "{stdout}{stderr}"
    );
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(
        stdout.contains(&format!("all {checks} checks hold")),
        "{stdout}"
    );

    // The same results against a baseline asking for better recognition than measured fail.
    let accuracy = baseline
        .find("metric = \"hmm_accuracy\"")
        .expect("an HMM accuracy floor");
    let floor = accuracy + baseline[accuracy..].find("at_least = ").expect("a floor");
    let stricter = format!(
        "{}at_least = 0.99 # was {}",
        &baseline[..floor],
        &baseline[floor + "at_least = ".len()..]
    );
    let path = common::scratch_file("guard-stricter.toml", &stricter);
    let (code, stdout, stderr) = common::run_cli(&[
        "check",
        out_s,
        "--baseline",
        path.to_str().expect("utf-8 path"),
    ]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(
        stderr.contains(&format!("1 of {checks} checks failed")),
        "{stderr}"
    );
}
