//! Baum-Welch refinement keeps each state on its grasp. On demonstrations drawn from known
//! truncated exponentials (a tenth of the values missing), EM from the label-based model runs
//! until `tol`, never lowers the likelihood, leaves every state nearest its own grasp's
//! label-based rates and its true rates, and decodes each demonstration mostly as its own grasp;
//! a model with two states swapped fails the same check, so the check can fail. On the default
//! scene's skilled demonstrations, every refined model keeps its grasps by both measures (EM
//! stops before an update that would not): each state nearest its own grasp's label-based
//! rates, and Viterbi decoding labels at least as many demonstrations with their own grasp as
//! the label-based model does.

mod common;

use intent_teleop::intent::{
    baum_welch, decoded_as_own, is_own_grasp_approach, keeps_grasps, nearest_states,
    own_grasp_approach, refine_shape_model, train_shape_model, BaumWelchConfig, Demonstration,
    FeatureMap, RefineStop, SelfTransition, ShapeModel,
};
use intent_teleop::scene::ShapeClass;
use intent_teleop::study::training::{demonstrations, TrainingSettings};
use rand::RngExt;

/// The same model with states 0 and 1 swapped (names kept).
fn swapped(model: &ShapeModel, class: ShapeClass) -> ShapeModel {
    let hmm = model.hmm();
    let mut rates = hmm.emission().rates();
    rates.swap(0, 1);
    ShapeModel::new(
        class,
        model.grasps().to_vec(),
        hmm.startprob(),
        &hmm.transmat(),
        &rates,
        FeatureMap::Deviation,
    )
    .unwrap()
}

#[test]
fn synthetic_demonstrations_keep_their_grasps() {
    let truth = [[6.0, 2.0, 5.0, 0.5], [1.5, 7.0, -0.5, 4.0]];
    let upper = FeatureMap::Deviation.upper();
    let mut rng = common::rng(23);
    let demos: Vec<Demonstration> = (0..40)
        .map(|seq| {
            let grasp = seq % 2;
            let observations = (0..60)
                .map(|_| {
                    (0..4)
                        .map(|d| {
                            if rng.random::<f64>() < 0.1 {
                                f64::NAN
                            } else {
                                common::truncated_exponential_draw(&mut rng, truth[grasp][d], upper)
                            }
                        })
                        .collect()
                })
                .collect();
            Demonstration::new(grasp, observations)
        })
        .collect();
    let class = ShapeClass::Sphere;
    let labelled = train_shape_model(
        class,
        vec!["top".into(), "side".into()],
        None,
        &demos,
        FeatureMap::Deviation,
        SelfTransition::default(),
    )
    .unwrap();
    let (refined, report) = refine_shape_model(class, &labelled, &demos, 200, 1e-6).unwrap();
    assert_eq!(report.stopped_by, RefineStop::Tol, "{report:?}");
    assert!(report.iterations > 1);
    for w in report.log_likelihoods.windows(2) {
        assert!(
            w[1] >= w[0] - 1e-9 * w[0].abs(),
            "{:?}",
            report.log_likelihoods
        );
    }
    assert_eq!(nearest_states(&refined, &labelled), vec![0, 1]);
    let truth_model = ShapeModel::new(
        class,
        vec!["top".into(), "side".into()],
        &[0.5, 0.5],
        &[vec![0.5, 0.5], vec![0.5, 0.5]],
        &truth.map(|r| r.to_vec()),
        FeatureMap::Deviation,
    )
    .unwrap();
    assert_eq!(nearest_states(&refined, &truth_model), vec![0, 1]);
    assert_eq!(decoded_as_own(&refined, &demos), demos.len());
    // The check can fail: swapping two states is caught by both measures.
    let bad = swapped(&refined, class);
    assert!(!keeps_grasps(&bad, &labelled));
    assert_eq!(decoded_as_own(&bad, &demos), 0);
    // From a model whose approach states emit only their own grasp's features, the refinement
    // keeps the others' rates at 0, where one plain EM update would move them.
    let own = own_grasp_approach(class, &labelled).unwrap();
    assert!(is_own_grasp_approach(&own) && !is_own_grasp_approach(&labelled));
    let (refined_own, report) = refine_shape_model(class, &own, &demos, 200, 1e-6).unwrap();
    assert!(report.iterations >= 1, "{report:?}");
    assert!(is_own_grasp_approach(&refined_own));
    assert_eq!(nearest_states(&refined_own, &own), vec![0, 1]);
    let sequences: Vec<_> = demos.iter().map(|d| d.banded_sequence(2)).collect();
    let sequences: Vec<&[_]> = sequences.iter().map(Vec::as_slice).collect();
    let plain = baum_welch(
        own.hmm(),
        &sequences,
        &BaumWelchConfig {
            max_iter: 1,
            ..BaumWelchConfig::default()
        },
    )
    .unwrap();
    let moved = plain.model.emission().rates();
    assert!(moved[0][1] != 0.0 && moved[1][0] != 0.0, "{moved:?}");
}

#[test]
fn the_default_scenes_demonstrations_keep_their_grasps() {
    let scene = common::path("scenes/default.toml");
    let loaded = intent_teleop::study::LoadedScene::load(&scene).unwrap();
    let subject =
        intent_teleop::study::load_subject(&common::path("subjects/s1-skilled.toml")).unwrap();
    let settings = TrainingSettings {
        repetitions: 2,
        ..TrainingSettings::default()
    };
    let features = intent_teleop::intent::FeatureConfig::default();
    let (demos, _) = demonstrations(
        &loaded.scene,
        &loaded.chain,
        &subject,
        &intent_teleop::teleop::TeleopConfig::default(),
        features,
        &settings,
    )
    .unwrap();
    for (class, list) in &demos.shapes {
        let object = loaded
            .scene
            .objects
            .iter()
            .find(|o| o.shape.class() == *class)
            .unwrap();
        let grasps: Vec<String> = object.grasps.iter().map(|g| g.name.clone()).collect();
        let labelled = train_shape_model(
            *class,
            grasps,
            settings.fine_radius_for(&subject),
            list,
            features.map,
            SelfTransition::default(),
        )
        .unwrap();
        let (refined, report) = refine_shape_model(*class, &labelled, list, 100, 0.01).unwrap();
        let own = nearest_states(&refined, &labelled);
        let (by_labels, by_em) = (
            decoded_as_own(&labelled, list),
            decoded_as_own(&refined, list),
        );
        eprintln!(
            "{}: {} iterations, stopped by {:?}; nearest label states {own:?}; demonstrations \
             decoded as their own grasp: labels {by_labels}, Baum-Welch {by_em} of {}",
            class.name(),
            report.iterations,
            report.stopped_by,
            list.len()
        );
        assert!(
            keeps_grasps(&refined, &labelled),
            "{}: {own:?}",
            class.name()
        );
        assert!(
            by_em >= by_labels,
            "{}: {by_em} vs {by_labels}",
            class.name()
        );
    }
}
