//! The goal-inference recogniser against an independent computation and known behaviour:
//! - `tests/fixtures/goal/make_goal_posterior.py` (numpy) computes the posterior over the
//!   default scene's 18 targets for scripted tool paths (straight at `C1/top`, a turn to
//!   `P2/top` halfway, a pure rotation, standing still), with and without forgetting; the
//!   recogniser matches it to 1e-9 on every tick;
//! - standing still changes nothing, whatever came before;
//! - heading straight at a target makes it the argmax, and the log-odds between two targets is
//!   `beta` times the difference of their progress (twice the `beta`, twice the log-odds);
//! - two targets on one line from the start stay tied (no answer) until the path leaves the
//!   line;
//! - the maximum-likelihood fit of `beta` and `rho`: the largest `beta` for paths that only ever
//!   near their target, a maximum (no nearby setting does better) where paths turn, and model
//!   files that carry it.

mod common;

use intent_teleop::intent::{
    fit_goal_inference, FeatureConfig, FeatureExtractor, GoalInference, GoalInferenceConfig,
    GoalTrace, Recognizer, MAX_BETA_PER_M, MAX_FIT_RHO_M_PER_RAD,
};
use intent_teleop::kinematics::{Pose, Twist};
use intent_teleop::study::LoadedScene;
use nalgebra::{Quaternion, Rotation3, UnitQuaternion, Vector3};

fn scene() -> LoadedScene {
    LoadedScene::load(&common::path("scenes/default.toml")).expect("the default scene")
}

fn pose_of(v: &[f64]) -> Pose {
    let q = UnitQuaternion::from_quaternion(Quaternion::new(v[6], v[3], v[4], v[5]));
    Pose::new(Rotation3::from(q), Vector3::new(v[0], v[1], v[2]))
}

#[test]
fn matches_the_numpy_posterior_on_every_tick() {
    let loaded = scene();
    let fx_json = common::json("tests/fixtures/goal/goal_posterior.json");
    let labels: Vec<String> = loaded
        .scene
        .targets()
        .iter()
        .map(|t| t.label.clone())
        .collect();
    let want_labels: Vec<String> = fx_json["labels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_str().unwrap().to_string())
        .collect();
    assert_eq!(
        labels, want_labels,
        "the fixture is for the default scene's targets"
    );
    let features = FeatureConfig::default();
    let fx = FeatureExtractor::new(features, &loaded.scene.targets()).unwrap();
    let mut worst: f64 = 0.0;
    for case in fx_json["cases"].as_array().unwrap() {
        let config = GoalInferenceConfig {
            beta_per_m: fx_json["beta_per_m"].as_f64().unwrap(),
            rho_m_per_rad: fx_json["rho_m_per_rad"].as_f64().unwrap(),
            memory_m: case["memory_m"].as_f64(),
            ..GoalInferenceConfig::default()
        };
        let mut r = GoalInference::new(features, &loaded.scene, config).unwrap();
        let poses = common::rows(&case["poses"]);
        let incs = common::rows(&case["increments"]);
        let want = common::rows(&case["posterior"]);
        assert!(!poses.is_empty());
        for ((p, i), w) in poses.iter().zip(&incs).zip(&want) {
            let o = fx.observation_of(&pose_of(p), &Twist::new(i[0], i[1], i[2], i[3], i[4], i[5]));
            let got = &r.observe(&o).unwrap().scores;
            for (g, w) in got.iter().zip(w) {
                worst = worst.max((g - w).abs());
            }
        }
        eprintln!(
            "{} (memory {:?}): last answer {:?}",
            case["path"],
            config.memory_m,
            r.recognition().target_position
        );
    }
    assert!(worst < 1e-9, "largest difference from numpy {worst:e}");
}

#[test]
fn standing_still_changes_nothing() {
    let loaded = scene();
    let targets = loaded.scene.targets();
    let fx = FeatureExtractor::new(FeatureConfig::default(), &targets).unwrap();
    let mut r = GoalInference::new(
        FeatureConfig::default(),
        &loaded.scene,
        GoalInferenceConfig::default(),
    )
    .unwrap();
    let home = loaded.chain.fk(&loaded.scene.arm.home_q).unwrap();
    let still = Twist::zeros();
    let first = r
        .observe(&fx.observation_of(&home, &still))
        .unwrap()
        .clone();
    assert!(
        first.target.is_none(),
        "a uniform prior is a tie: no answer"
    );
    for _ in 0..50 {
        assert_eq!(
            r.observe(&fx.observation_of(&home, &still)).unwrap(),
            &first
        );
    }
    // After a reach, standing still keeps the posterior as the reach left it, forgetting or not.
    let goal = targets[7].pose_arm.translation;
    let mut p = home.translation;
    for _ in 0..40 {
        let v = (goal - p).normalize() * 0.002;
        r.observe(&fx.observation_of(
            &Pose::new(home.rotation, p),
            &Twist::new(v.x, v.y, v.z, 0.0, 0.0, 0.0),
        ))
        .unwrap();
        p += v;
    }
    let at = Pose::new(home.rotation, p);
    let after = r.observe(&fx.observation_of(&at, &still)).unwrap().clone();
    for _ in 0..50 {
        assert_eq!(r.observe(&fx.observation_of(&at, &still)).unwrap(), &after);
    }
}

/// The posterior after heading straight at target `goal` from home for `ticks` ticks.
fn straight(beta: f64, goal: usize, ticks: usize) -> (Vec<f64>, Vec<f64>, Option<usize>) {
    let loaded = scene();
    let targets = loaded.scene.targets();
    let fx = FeatureExtractor::new(FeatureConfig::default(), &targets).unwrap();
    let config = GoalInferenceConfig {
        beta_per_m: beta,
        memory_m: None,
        ..GoalInferenceConfig::default()
    };
    let mut r = GoalInference::new(FeatureConfig::default(), &loaded.scene, config).unwrap();
    let home = loaded.chain.fk(&loaded.scene.arm.home_q).unwrap();
    let target = targets[goal].pose_arm;
    let mut p = home.translation;
    for _ in 0..ticks {
        let v = (target.translation - p).normalize() * 0.002;
        r.observe(&fx.observation_of(
            &Pose::new(target.rotation, p),
            &Twist::new(v.x, v.y, v.z, 0.0, 0.0, 0.0),
        ))
        .unwrap();
        p += v;
    }
    let rec = r.recognition();
    (
        rec.scores.clone(),
        r.progress().to_vec(),
        rec.target_position,
    )
}

#[test]
fn heading_straight_at_a_target_makes_it_the_answer_at_the_rate_beta_sets() {
    // P1/front (index 7), in the target's own orientation so the rotation costs nothing.
    let (post, progress, answer) = straight(50.0, 7, 80);
    assert_eq!(answer, Some(7));
    // Progress towards it is the path since the first tick: 79 steps of 2 mm.
    assert!((progress[7] - 0.158).abs() < 1e-9, "{}", progress[7]);
    let other = 0;
    let log_odds = (post[7] / post[other]).ln();
    assert!(
        (log_odds - 50.0 * (progress[7] - progress[other])).abs() < 1e-9,
        "log-odds {log_odds}"
    );
    let (post2, _, _) = straight(100.0, 7, 80);
    let log_odds2 = (post2[7] / post2[other]).ln();
    assert!(
        (log_odds2 - 2.0 * log_odds).abs() < 1e-8,
        "{log_odds2} vs {log_odds}"
    );
    assert!(post2[7] > post[7], "a larger beta is surer");
}

#[test]
fn two_targets_on_one_line_stay_tied_until_the_path_leaves_it() {
    let loaded = scene();
    let targets = loaded.scene.targets();
    let fx = FeatureExtractor::new(FeatureConfig::default(), &targets).unwrap();
    // P1/top and P1/front share nothing special; put the start on the line through their
    // positions, beyond P1/top, and count rotation as nothing (rho = 0).
    let (a, b) = (6, 7);
    let (pa, pb) = (
        targets[a].pose_arm.translation,
        targets[b].pose_arm.translation,
    );
    let dir = (pa - pb).normalize();
    let start = pa + dir * 0.2;
    let config = GoalInferenceConfig {
        rho_m_per_rad: 0.0,
        memory_m: None,
        ..GoalInferenceConfig::default()
    };
    let mut r = GoalInference::new(FeatureConfig::default(), &loaded.scene, config).unwrap();
    let rot = targets[a].pose_arm.rotation;
    let mut p = start;
    for _ in 0..50 {
        let v = -dir * 0.002;
        let rec = r
            .observe(&fx.observation_of(
                &Pose::new(rot, p),
                &Twist::new(v.x, v.y, v.z, 0.0, 0.0, 0.0),
            ))
            .unwrap();
        assert_eq!(
            rec.target_position, None,
            "tied on the line, {:?}",
            rec.scores
        );
        p += v;
    }
    let rec = r.recognition();
    assert!((rec.scores[a] - rec.scores[b]).abs() < 1e-12);
    // Off the line, sideways: P1/top is nearer, so it gains more.
    let side = dir.cross(&Vector3::z()).normalize();
    for _ in 0..20 {
        let v = (pa - p).normalize() * 0.001 + side * 0.001;
        r.observe(&fx.observation_of(
            &Pose::new(rot, p),
            &Twist::new(v.x, v.y, v.z, 0.0, 0.0, 0.0),
        ))
        .unwrap();
        p += v;
    }
    let rec = r.recognition();
    assert!(rec.target_position.is_some(), "the path left the line");
    assert!(rec.scores[a] != rec.scores[b]);
}

#[test]
fn bad_settings_are_refused() {
    let loaded = scene();
    for config in [
        GoalInferenceConfig {
            beta_per_m: 0.0,
            ..GoalInferenceConfig::default()
        },
        GoalInferenceConfig {
            beta_per_m: 2e4,
            ..GoalInferenceConfig::default()
        },
        GoalInferenceConfig {
            rho_m_per_rad: -0.1,
            ..GoalInferenceConfig::default()
        },
        GoalInferenceConfig {
            memory_m: Some(0.0),
            ..GoalInferenceConfig::default()
        },
        GoalInferenceConfig {
            confidence: 1.5,
            ..GoalInferenceConfig::default()
        },
    ] {
        assert!(GoalInference::new(FeatureConfig::default(), &loaded.scene, config).is_err());
    }
    let n = loaded.scene.targets().len();
    let mut w = vec![1.0; n];
    w[3] = 0.0;
    assert!(GoalInference::with_prior(
        FeatureConfig::default(),
        &loaded.scene,
        GoalInferenceConfig::default(),
        &w
    )
    .is_err());
}

/// A trace of `ticks` 2 mm steps from the home position straight at `via`, then `turn_ticks`
/// steps on towards `truth`, the tool turning from the home orientation towards `truth`'s by
/// 0.01 rad a tick throughout.
fn trace(via: usize, truth: usize, ticks: usize, turn_ticks: usize) -> GoalTrace {
    let loaded = scene();
    let targets = loaded.scene.targets();
    let fx = FeatureExtractor::new(FeatureConfig::default(), &targets).unwrap();
    let home = loaded.chain.fk(&loaded.scene.arm.home_q).unwrap();
    let goal_rotation = targets[truth].pose_arm.rotation;
    let mut rotation = home.rotation;
    let mut p = home.translation;
    let mut t = GoalTrace::new(truth, targets.len());
    for k in 0..ticks + turn_ticks {
        let aim = if k < ticks { via } else { truth };
        let to = targets[aim].pose_arm.translation - p;
        let v = if to.norm() > 1e-12 {
            to.normalize() * 0.002f64.min(to.norm())
        } else {
            Vector3::zeros()
        };
        let w = match (goal_rotation * rotation.inverse()).axis_angle() {
            Some((axis, angle)) => axis.into_inner() * angle.min(0.01),
            None => Vector3::zeros(),
        };
        t.push(&fx.observation_of(
            &Pose::new(rotation, p),
            &Twist::new(v.x, v.y, v.z, w.x, w.y, w.z),
        ));
        p += v;
        rotation = Rotation3::new(w) * rotation;
    }
    t
}

fn likelihood(traces: &[GoalTrace], beta: f64, rho: f64) -> f64 {
    let loaded = scene();
    let config = GoalInferenceConfig {
        beta_per_m: beta,
        rho_m_per_rad: rho,
        ..GoalInferenceConfig::default()
    };
    GoalInference::new(FeatureConfig::default(), &loaded.scene, config)
        .unwrap()
        .mean_log_likelihood(traces)
}

#[test]
fn a_path_only_ever_nearing_its_target_fits_the_largest_beta() {
    // Straight at P1/front, turning straight to its orientation: no target comes nearer than
    // it does, so the log posterior of the truth, `beta a_truth - logsumexp(beta a)`, only
    // grows with beta.
    let loaded = scene();
    let traces = [trace(7, 7, 120, 0)];
    let fit = fit_goal_inference(
        FeatureConfig::default(),
        &loaded.scene,
        GoalInferenceConfig::default(),
        &traces,
    )
    .unwrap();
    assert!(
        fit.config.beta_per_m > 0.99 * MAX_BETA_PER_M,
        "beta {}",
        fit.config.beta_per_m
    );
    assert!(fit.mean_log_likelihood > fit.start_mean_log_likelihood);
    assert_eq!((fit.demonstrations, fit.ticks), (1, 120));
    let again = fit_goal_inference(
        FeatureConfig::default(),
        &loaded.scene,
        GoalInferenceConfig::default(),
        &traces,
    )
    .unwrap();
    assert_eq!(fit, again, "the same traces give the same fit");
    // Traces that are not over the scene's targets, or towards none of them, are refused.
    for bad in [GoalTrace::new(7, 5), GoalTrace::new(18, 18)] {
        let err = fit_goal_inference(
            FeatureConfig::default(),
            &loaded.scene,
            GoalInferenceConfig::default(),
            &[traces[0].clone(), bad],
        )
        .unwrap_err();
        assert!(err.to_string().contains("goal.fit"), "{err}");
    }
}

#[test]
fn the_fit_is_a_maximum_of_the_likelihood_where_paths_turn() {
    // Half the demonstrations head for one target first and turn to another (C1/top then
    // P2/top, P2/top then P1/front); the other half go straight. A large beta is punished on
    // the turns, a small one everywhere. The tool turns towards the true grasp's orientation
    // from the start, so the rotation tells the truth where the translation misleads: the fit
    // weighs it.
    let loaded = scene();
    let traces = [
        trace(0, 9, 80, 120),
        trace(0, 0, 150, 0),
        trace(9, 7, 60, 150),
        trace(7, 7, 150, 0),
    ];
    let start = GoalInferenceConfig::default();
    let fit = fit_goal_inference(FeatureConfig::default(), &loaded.scene, start, &traces).unwrap();
    let (beta, rho) = (fit.config.beta_per_m, fit.config.rho_m_per_rad);
    assert!(beta > 0.2 && beta < 0.9 * MAX_BETA_PER_M, "beta {beta}");
    assert!(rho > 0.01, "rho {rho}: the rotation was not weighed");
    assert!(likelihood(&traces, beta, 0.0) < fit.mean_log_likelihood);
    assert_eq!(fit.config.memory_m, start.memory_m);
    assert_eq!(fit.config.confidence, start.confidence);
    let at = likelihood(&traces, beta, rho);
    assert!((at - fit.mean_log_likelihood).abs() < 1e-12);
    assert!((likelihood(&traces, 50.0, 0.1) - fit.start_mean_log_likelihood).abs() < 1e-12);
    // A maximum over the box the fit searches: a neighbour outside it is taken at its edge.
    for (b, r) in [
        (beta * 1.05, rho),
        (beta / 1.05, rho),
        (beta, rho * 1.1 + 1e-3),
        (beta, rho / 1.1),
    ] {
        let (b, r) = (b.min(MAX_BETA_PER_M), r.min(MAX_FIT_RHO_M_PER_RAD));
        let ll = likelihood(&traces, b, r);
        assert!(
            ll <= at + 1e-9,
            "beta {b}, rho {r}: {ll} above the fit's {at}"
        );
    }
}

#[test]
fn a_model_file_carries_the_fit_and_a_study_table_overrides_it() {
    use intent_teleop::intent::{ModelBank, RecognizerSettings};
    let text = std::fs::read_to_string(common::path("results/models/default.json")).unwrap();
    let bank = ModelBank::from_json_str(&text).unwrap();
    let fit = *bank
        .goal_fit()
        .expect("the shipped model fits goal inference");
    assert_eq!(
        bank.to_json_string(),
        text,
        "the file round-trips byte for byte"
    );
    assert!(fit.mean_log_likelihood > fit.start_mean_log_likelihood);
    let settings = RecognizerSettings::default();
    assert_eq!(settings.goal_for(&bank), fit.config);
    let table = GoalInferenceConfig {
        beta_per_m: 7.0,
        ..GoalInferenceConfig::default()
    };
    let settings = RecognizerSettings {
        goal: Some(table),
        ..RecognizerSettings::default()
    };
    assert_eq!(settings.goal_for(&bank), table);
    // A fit that could not be run is refused when the file is read.
    let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
    value["goal_inference"]["config"]["beta_per_m"] = serde_json::json!(-1.0);
    let err = ModelBank::from_json_str(&value.to_string()).unwrap_err();
    assert!(err.to_string().contains("goal.beta_per_m"), "{err}");
}
