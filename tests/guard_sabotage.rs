//! The regression guard catches a program made worse. Each sabotage is a setting a user could
//! make, in the study file or the model file; the guard study runs with it, and `check` against
//! the committed baseline exits 1 naming the checks it fails:
//! 1. the HMM is never confident (`min_informative_ticks` beyond any trial): HMM mode never
//!    assists;
//! 2. no assistance at all (`s_u = s_d = 1`);
//! 3. HMM mode assists towards maximum projection's answer (`[assist] hmm = "max-projection"`);
//! 4. goal-inference mode assists towards the HMM's answer (`[assist] goal = "hmm"`);
//! 5. goal inference blind to rotation (`rho_m_per_rad = 0` at the fitted `beta`);
//! 6. the model's emission rates permuted among the grasps of each shape;
//! 7. the recogniser forgets nearly everything (forgetting factor 0.5, the smallest the settings
//!    accept), or nothing (factor 1).
//!
//! The unsabotaged study passes the same baseline. Forgetting nothing is caught only on the
//! guard's trials in which the simulated person changes their mind: on direct reaches a memory
//! of the whole trial is mostly better (skilled HMM accuracy 0.872 against 0.868), and a guard
//! that lets improvements pass lets it pass there.

mod common;

use std::path::{Path, PathBuf};

use serde_json::Value;

/// What a sabotaged guard run gave: `check`'s exit code, the names of the checks that failed,
/// its output, and the results folder.
struct Guarded {
    code: i32,
    failed: Vec<String>,
    output: String,
    results: PathBuf,
}

/// Runs the guard study with `extra` appended (and `model` in place of the committed model, if
/// given) and checks it against the committed baseline.
fn guard_with(name: &str, extra: &str, model: Option<&Path>) -> Guarded {
    let root = common::path("");
    let root = root.to_str().expect("utf-8 path").trim_end_matches('/');
    let mut study = std::fs::read_to_string(common::path("studies/guard.toml"))
        .expect("the guard study is committed")
        .replace("\"../", &format!("\"{root}/"));
    if let Some(m) = model {
        let m = m.to_str().expect("utf-8 path");
        study = study.replace(
            &format!("model = \"{root}/results/models/default.json\""),
            &format!("model = \"{m}\""),
        );
    }
    study.push_str(extra);
    let file = common::scratch_file(&format!("sabotage/{name}/guard.toml"), &study);
    let out = file.with_file_name("results");
    let out_s = out.to_str().expect("utf-8 path");
    let file_s = file.to_str().expect("utf-8 path");
    let (code, stdout, stderr) =
        common::run_cli(&["run", file_s, "--out", out_s, "--force", "--quiet"]);
    assert_eq!(code, 0, "{name}: the study runs: {stdout}{stderr}");
    let (code, stdout, stderr) =
        common::run_cli(&["check", out_s, "--baseline", "results/baselines/guard.toml"]);
    let failed = stdout
        .lines()
        .filter(|l| l.ends_with("FAILED") || l.contains("FAILED  ("))
        .map(|l| l.split("  ").next().unwrap_or("").trim().to_string())
        .collect();
    Guarded {
        code,
        failed,
        output: format!("{stdout}{stderr}"),
        results: out,
    }
}

/// The mean HMM accuracy of the skilled subjects' direct trials (no change of mind) in a
/// results folder.
fn skilled_hmm_accuracy(results: &Path) -> f64 {
    let text = std::fs::read_to_string(results.join("trials.csv")).expect("trials.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect("column");
    let (skill, acc, first) = (col("skill"), col("hmm_accuracy"), col("first_target"));
    let v: Vec<f64> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|c| c[skill] == "skilled" && c[first].is_empty())
        .filter_map(|c| c[acc].parse().ok())
        .collect();
    v.iter().sum::<f64>() / v.len() as f64
}

/// The committed model with each shape's rate rows permuted among its grasps (row `g` takes
/// row `g + 1 mod K`, in every phase), written to a scratch file.
fn permuted_model() -> PathBuf {
    let text = std::fs::read_to_string(common::path("results/models/default.json"))
        .expect("the model is committed");
    let mut v: Value = serde_json::from_str(&text).expect("the model is JSON");
    let shapes = v["shapes"].as_object_mut().expect("shapes");
    for shape in shapes.values_mut() {
        let k = shape["grasps"].as_array().expect("grasps").len();
        let rows = shape["rates"].as_array().expect("rates").clone();
        let permuted: Vec<Value> = (0..rows.len())
            .map(|r| {
                let (phase, g) = (r / k, r % k);
                rows[phase * k + (g + 1) % k].clone()
            })
            .collect();
        shape["rates"] = Value::Array(permuted);
    }
    common::scratch_file("sabotage/permuted-model.json", &v.to_string())
}

fn assert_fails(name: &str, extra: &str, model: Option<&Path>, must_fail: &[&str]) {
    let g = guard_with(name, extra, model);
    assert_eq!(g.code, 1, "{name}: the guard passed\n{}", g.output);
    for check in must_fail {
        assert!(
            g.failed.iter().any(|f| f == check),
            "{name}: `{check}` did not fail (failed: {:?})\n{}",
            g.failed,
            g.output
        );
    }
    eprintln!("{name}: failed {:?}", g.failed);
}

#[test]
fn the_guard_passes_the_program_and_fails_each_sabotage() {
    let clean = guard_with("none", "", None);
    assert_eq!(
        clean.code, 0,
        "the unsabotaged program fails {:?}\n{}",
        clean.failed, clean.output
    );

    assert_fails(
        "never-confident",
        "\n[recognizer.hmm]\nmin_informative_ticks = 1000000000\n",
        None,
        &[
            "assisted_fraction [hmm] [direct]",
            "completion_time_s [hmm] [direct]",
            "median completion_time_s - unassisted [hmm] [direct]",
        ],
    );
    assert_fails(
        "no-assistance",
        "\n[teleop.gains]\ns_u = 1.0\ns_d = 1.0\n",
        None,
        &[
            "completion_time_s [max-projection] [direct]",
            "completion_time_s [hmm] [direct]",
            "completion_time_s [goal] [direct]",
            "completion_time_s [oracle] [direct]",
            "median completion_time_s - unassisted [hmm] [direct]",
            "median completion_time_s - unassisted [max-projection] [direct]",
            "median completion_time_s - unassisted [goal] [direct]",
            "median completion_time_s - unassisted [oracle] [direct]",
        ],
    );
    assert_fails(
        "hmm-follows-max-projection",
        "\n[assist]\nhmm = \"max-projection\"\n",
        None,
        &[
            "assist_follows_hmm [hmm] [direct]",
            "completion_time_s [hmm] [direct]",
            "median completion_time_s - unassisted [hmm] [direct]",
        ],
    );
    assert_fails(
        "goal-follows-hmm",
        "\n[assist]\ngoal = \"hmm\"\n",
        None,
        &["assist_follows_goal [goal] [direct]"],
    );
    // Goal inference at the model's fitted rationality, but blind to rotation: grasps of one
    // object differ mostly in orientation.
    let beta = common::json("results/models/default.json")["goal_inference"]["config"]
        ["beta_per_m"]
        .as_f64()
        .expect("the shipped model fits goal inference");
    assert_fails(
        "goal-ignores-rotation",
        &format!("\n[recognizer.goal]\nbeta_per_m = {beta}\nrho_m_per_rad = 0.0\n"),
        None,
        &[
            "goal_accuracy [skilled] [direct]",
            "goal_accuracy [unskilled] [direct]",
            "goal_late_accuracy [direct]",
            "assisted_fraction [goal] [direct]",
            "completion_time_s [goal] [direct]",
        ],
    );
    let model = permuted_model();
    assert_fails(
        "permuted-emissions",
        "",
        Some(&model),
        &[
            "hmm_accuracy [skilled] [direct]",
            "hmm_accuracy [unskilled] [direct]",
            "hmm_accuracy [hmm] [direct]",
            "hmm_time_to_stable_s [direct]",
        ],
    );
    assert_fails(
        "forgets-nearly-everything",
        "\n[recognizer.hmm]\nmemory = { kind = \"forgetting\", factor = 0.5 }\n",
        None,
        &[
            "hmm_accuracy [skilled] [direct]",
            "hmm_object_accuracy [skilled] [direct]",
            "median hmm_fluctuations / max_projection_fluctuations [direct]",
            "assisted_fraction [hmm] [direct]",
        ],
    );
    // Forgetting nothing is not worse on direct reaches, where everything the HMM has seen
    // points the same way (skilled HMM accuracy 0.872 against 0.868 there): it shows on the
    // trials whose people change their mind, where the HMM follows the change later and names
    // the old target longer.
    let g = guard_with(
        "forgets-nothing",
        "\n[recognizer.hmm]\nmemory = { kind = \"forgetting\", factor = 1.0 }\n",
        None,
    );
    assert_eq!(g.code, 1, "forgets-nothing: the guard passed\n{}", g.output);
    for check in [
        "median hmm_switch_time_s [change-of-mind]",
        "hmm_accuracy [skilled] [change-of-mind]",
    ] {
        assert!(
            g.failed.iter().any(|f| f == check),
            "forgets-nothing: `{check}` did not fail (failed: {:?})\n{}",
            g.failed,
            g.output
        );
    }
    let (kept, forgot) = (
        skilled_hmm_accuracy(&g.results),
        skilled_hmm_accuracy(&clean.results),
    );
    assert!(
        kept >= forgot,
        "forgetting nothing lost skilled accuracy on direct reaches ({kept:.4} against \
         {forgot:.4}): the direct checks should then catch it"
    );
}
