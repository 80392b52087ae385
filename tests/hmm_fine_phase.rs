//! The shape models' fine phase: each grasp's state emits by a second set of rates while the
//! tool is within the model's fine radius of the grasp's target.
//!
//! - Training from labels recovers both sets of rates from ticks labelled by phase, and a
//!   dimension the fine phase never observed gets the uniform density.
//! - Baum-Welch re-estimates each row from the ticks its state spent in that band: with every
//!   tick in the fine band it is Baum-Welch on the fine rows alone.
//! - On the default scene, on held-out reaches of the skilled subject: read with one set of
//!   rates, learnt mostly on the approach, the last millimetres of correction look like an
//!   approach to the grasps and objects that lie on in their direction; with the fine phase the
//!   HMM keeps the grasp it found on the way in.

mod common;

use intent_teleop::intent::{
    baum_welch, train_shape_model, truncated_exponential_variance, BandedObservation,
    BandedTruncatedExponential, BaumWelchConfig, Demonstration, FeatureExtractor, FeatureMap, Hmm,
    HmmRecognizer, HmmRecognizerConfig, IntentError, ModelBank, Recognizer, SelfTransition,
    TruncatedExponential,
};
use intent_teleop::operator::SubjectProfile;
use intent_teleop::scene::ShapeClass;
use intent_teleop::study::training::{kinematic_reach, train_bank, Reach, TrainingSettings};
use intent_teleop::study::LoadedScene;
use intent_teleop::teleop::TeleopConfig;
use rand::RngExt;

#[test]
fn training_recovers_the_approach_and_the_fine_rates() {
    // Sphere: grasps top and side; rows 0-1 the approach, rows 2-3 the fine phase. In the fine
    // phase a grasp's own translation feature is missing (NaN), as near a target.
    let truth = [
        [6.0, 2.0, 5.0, 0.5],
        [1.5, 7.0, -0.5, 4.0],
        [0.0, 1.0, 0.5, -0.3],
        [0.8, 0.0, 0.2, 1.5],
    ];
    let upper = FeatureMap::Deviation.upper();
    let mut rng = common::rng(5);
    let mut counts = [[0usize; 4]; 4];
    let mut demos = Vec::new();
    for seq in 0..60 {
        let grasp = seq % 2;
        let (mut observations, mut phases) = (Vec::new(), Vec::new());
        for tick in 0..120 {
            // The last 40 ticks in the fine phase of the demonstrated grasp; the other grasp
            // stays in its approach phase.
            let phase = usize::from(tick >= 80);
            let row = phase * 2 + grasp;
            let obs: Vec<f64> = (0..4)
                .map(|d| {
                    if phase == 1 && d == grasp {
                        f64::NAN
                    } else {
                        counts[row][d] += 1;
                        common::truncated_exponential_draw(&mut rng, truth[row][d], upper)
                    }
                })
                .collect();
            observations.push(obs);
            let mut p = vec![0, 0];
            p[grasp] = phase;
            phases.push(p);
        }
        demos.push(Demonstration {
            grasp,
            observations,
            phases,
        });
    }
    let names = || vec!["top".to_string(), "side".to_string()];
    let model = train_shape_model(
        ShapeClass::Sphere,
        names(),
        Some(40.0),
        &demos,
        FeatureMap::Deviation,
        SelfTransition::default(),
    )
    .unwrap();
    assert_eq!(model.fine_radius_mm(), Some(40.0));
    assert_eq!(model.n_phases(), 2);
    let fitted = model.hmm().emission().rates();
    assert_eq!(fitted.len(), 4);
    for (row, want) in truth.iter().enumerate() {
        for (d, &r) in want.iter().enumerate() {
            if row >= 2 && d == row - 2 {
                assert_eq!(fitted[row][d], 0.0, "row {row} dim {d}: never observed");
                continue;
            }
            let n = counts[row][d] as f64;
            let se = 1.0 / (n * truncated_exponential_variance(r, upper)).sqrt();
            assert!(
                (fitted[row][d] - r).abs() < 4.0 * se,
                "row {row} dim {d}: {} vs {r} (se {se})",
                fitted[row][d]
            );
        }
    }
    // One set of rates from the same ticks is not the approach's: the fine ticks pull it.
    let one = train_shape_model(
        ShapeClass::Sphere,
        names(),
        None,
        &demos
            .iter()
            .map(|d| Demonstration::new(d.grasp, d.observations.clone()))
            .collect::<Vec<_>>(),
        FeatureMap::Deviation,
        SelfTransition::default(),
    )
    .unwrap();
    let pooled = one.hmm().emission().rates();
    assert!(
        (pooled[0][1] - truth[0][1]).abs() > 0.3,
        "pooled {pooled:?}"
    );

    // Phase labels that do not fit the demonstration are named.
    let refuse = |bad: Demonstration| {
        train_shape_model(
            ShapeClass::Sphere,
            names(),
            Some(40.0),
            &[bad],
            FeatureMap::Deviation,
            SelfTransition::default(),
        )
        .unwrap_err()
    };
    let mut bad = demos[0].clone();
    bad.phases.pop();
    let e = refuse(bad);
    assert!(
        matches!(e, IntentError::PhaseLabels { sequence: 0, .. }),
        "{e}"
    );
    let mut bad = demos[1].clone();
    bad.phases[3] = vec![0, 2];
    let e = refuse(bad);
    assert!(e.to_string().contains("tick 3"), "{e}");
}

#[test]
fn baum_welch_updates_the_rows_of_the_bands_the_states_were_in() {
    let rates = vec![
        vec![4.0, 1.0, 2.0],
        vec![1.0, 5.0, 0.5],
        vec![0.5, 2.0, -1.0],
        vec![3.0, 0.2, 1.5],
    ];
    let start = [0.6, 0.4];
    let trans = [vec![0.9, 0.1], vec![0.2, 0.8]];
    let banded = Hmm::new(
        &start,
        &trans,
        BandedTruncatedExponential::new(&rates, 2, 2.0).unwrap(),
    )
    .unwrap();
    let fine_only = Hmm::new(
        &start,
        &trans,
        TruncatedExponential::new(&rates[2..], 2.0).unwrap(),
    )
    .unwrap();
    let mut rng = common::rng(9);
    let sequences: Vec<Vec<Vec<f64>>> = (0..6)
        .map(|_| {
            (0..50)
                .map(|_| {
                    (0..3)
                        .map(|_| {
                            if rng.random::<f64>() < 0.1 {
                                f64::NAN
                            } else {
                                rng.random_range(0.0..2.0)
                            }
                        })
                        .collect()
                })
                .collect()
        })
        .collect();
    let in_fine: Vec<Vec<BandedObservation>> = sequences
        .iter()
        .map(|s| {
            s.iter()
                .map(|v| BandedObservation {
                    values: v.clone(),
                    bands: vec![1, 1],
                })
                .collect()
        })
        .collect();
    let config = BaumWelchConfig {
        max_iter: 5,
        tol: 0.0,
        ..BaumWelchConfig::default()
    };
    let a = baum_welch(&banded, &in_fine, &config).unwrap();
    let b = baum_welch(&fine_only, &sequences, &config).unwrap();
    let got = a.model.emission().rates();
    let want = b.model.emission().rates();
    assert_eq!(&got[..2], &rates[..2], "no tick was in the approach band");
    for (g, w) in got[2..].iter().zip(&want) {
        for (x, y) in g.iter().zip(w) {
            assert!((x - y).abs() < 1e-12, "{got:?} vs {want:?}");
        }
    }
    assert_eq!(a.history, b.history);
    assert_eq!(a.model.transmat(), b.model.transmat());
}

/// Held-out reaches (seeds training never used) of the skilled subject on the kinematic arm to
/// every target of the default scene, each ending once held: how many of them the HMM's last
/// answer names rightly, and how many of them it named rightly on entering the fine radius
/// (40 mm) of the target for the last time.
fn held_out_reaches(
    bank: &ModelBank,
    loaded: &LoadedScene,
    subject: &SubjectProfile,
) -> (usize, usize, usize) {
    let scene = &loaded.scene;
    let targets = scene.targets();
    let fx = FeatureExtractor::new(*bank.features(), &targets).unwrap();
    let teleop = TeleopConfig::default();
    let (mut reaches, mut last_right, mut entry_right) = (0, 0, 0);
    for ti in 0..targets.len() {
        for rep in 0..2u64 {
            let mut r = HmmRecognizer::new(bank, scene, HmmRecognizerConfig::default()).unwrap();
            let reach = Reach {
                scene,
                chain: &loaded.chain,
                subject,
                teleop: &teleop,
                target_index: ti,
                q0: scene.arm.home_q.clone(),
                seed: 9000 + 10 * ti as u64 + rep,
                hold_s: 0.5,
                timeout_s: 30.0,
            };
            let (mut inside, mut at_entry, mut last) = (false, None, None);
            let reached = kinematic_reach(&reach, &fx, |o| {
                let near = o.distance_m[ti] < 0.04;
                if near && !inside {
                    at_entry = last;
                }
                inside = near;
                last = r.observe(o).unwrap().target_position;
            })
            .unwrap();
            if !reached {
                continue;
            }
            reaches += 1;
            last_right += usize::from(last == Some(ti));
            entry_right += usize::from(at_entry == Some(ti));
        }
    }
    (reaches, last_right, entry_right)
}

#[test]
fn fine_positioning_keeps_the_grasp_the_approach_found() {
    let loaded = LoadedScene::load(&common::path("scenes/default.toml")).unwrap();
    let subject =
        intent_teleop::study::load_subject(&common::path("subjects/s1-skilled.toml")).unwrap();
    let train = |fine_phase| {
        let settings = TrainingSettings {
            fine_phase,
            ..TrainingSettings::default()
        };
        train_bank(
            &loaded.scene,
            &loaded.chain,
            &subject,
            &TeleopConfig::default(),
            intent_teleop::intent::FeatureConfig::default(),
            &settings,
        )
        .unwrap()
        .0
    };
    let with_fine = train(true);
    let cylinder = with_fine.shape(ShapeClass::Cylinder).unwrap();
    assert_eq!(
        cylinder.fine_radius_mm(),
        Some(subject.planning.coarse_radius_mm)
    );
    // The file says so and reads back the same.
    let text = with_fine.to_json_string();
    assert!(text.contains("\"fine_radius_mm\": 40.0"));
    assert_eq!(ModelBank::from_json_str(&text).unwrap(), with_fine);
    let one = train(false);
    assert_eq!(one.shape(ShapeClass::Box).unwrap().fine_radius_mm(), None);

    let (n, fine_last, fine_entry) = held_out_reaches(&with_fine, &loaded, &subject);
    let (n_one, one_last, one_entry) = held_out_reaches(&one, &loaded, &subject);
    eprintln!(
        "{n} reaches: last answer right {fine_last} with the fine phase, {one_last} without; \
         right on entering the fine radius {fine_entry} and {one_entry}"
    );
    assert_eq!(n, n_one, "the motion does not depend on the model");
    assert!(n >= 30, "{n} of 36 reaches held the target");
    assert!(
        fine_last as f64 >= 0.9 * n as f64,
        "the fine phase's last answer right in {fine_last} of {n}"
    );
    assert!(
        fine_last > one_last,
        "fine phase {fine_last}, one set of rates {one_last} of {n}"
    );
}
