//! The three recognisers' tick on a scene of six objects with four grasps each.

use std::hint::black_box;

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use intent_teleop::kinematics::{Pose, Twist};

use super::*;

/// Six objects with four grasps each (three cylinders: top and three sides; three boxes: top,
/// front, left and right), for the recogniser workload.
pub const SIX_BY_FOUR_SCENE_TOML: &str = include_str!("../../../../scenes/six-by-four.toml");

/// A model bank for `scene` in which every state `s` of a shape with `K` grasps has, on its
/// approach, rate 6 on every translation dimension and on its own rotation dimension and rate 1
/// on the other rotation dimensions, and rate 1 everywhere in its fine phase (within 40 mm, as
/// the trained models have): a stand-in for trained models, for timing.
pub fn synthetic_model_bank(
    scene: &intent_teleop::scene::Scene,
) -> Result<intent_teleop::intent::ModelBank, intent_teleop::intent::IntentError> {
    use intent_teleop::intent::{sticky_transmat, FeatureConfig, ModelBank, ShapeModel};
    let features = FeatureConfig::default();
    let mut shapes = std::collections::BTreeMap::new();
    for o in &scene.objects {
        let class = o.shape.class();
        if shapes.contains_key(&class) {
            continue;
        }
        let k = o.grasps.len();
        let rates: Vec<Vec<f64>> = (0..2 * k)
            .map(|row| {
                (0..2 * k)
                    .map(|d| {
                        if row < k && (d < k || d == k + row) {
                            6.0
                        } else {
                            1.0
                        }
                    })
                    .collect()
            })
            .collect();
        let transmat = sticky_transmat(k, 0.95).map_err(|error| {
            intent_teleop::intent::IntentError::TrainParameter {
                class: class.name(),
                error,
            }
        })?;
        let model = ShapeModel::with_phases(
            class,
            o.grasps.iter().map(|g| g.name.clone()).collect(),
            Some(40.0),
            &vec![1.0 / k.max(1) as f64; k],
            &transmat,
            &rates,
            features.map,
        )?;
        shapes.insert(class, model);
    }
    ModelBank::new(features, shapes, serde_json::json!({"synthetic": true}))
}

/// One recognition tick of the three recognisers (the HMM bank, maximum projection and goal
/// inference) for six objects with four grasps each: features to all 24 targets, six online
/// forward and Viterbi updates, the posteriors; on a seeded stream of tool poses and increments.
pub struct RecognizerUpdate {
    features: intent_teleop::intent::FeatureExtractor,
    observation: intent_teleop::intent::Observation,
    hmm: intent_teleop::intent::HmmRecognizer,
    max_projection: intent_teleop::intent::MaxProjection,
    goal: intent_teleop::intent::GoalInference,
    tools: Vec<Pose>,
    increments: Vec<Twist>,
    i: usize,
}

impl RecognizerUpdate {
    /// The workload, from `seed`.
    pub fn new(seed: u64) -> Self {
        use intent_teleop::intent::{HmmRecognizer, HmmRecognizerConfig, MaxProjection};
        let scene = intent_teleop::scene::Scene::from_toml_str(SIX_BY_FOUR_SCENE_TOML)
            .expect("the benchmark scene parses");
        let bank = synthetic_model_bank(&scene).expect("the synthetic models are valid");
        let hmm = HmmRecognizer::new(&bank, &scene, HmmRecognizerConfig::default())
            .expect("the synthetic models fit the scene");
        let max_projection =
            MaxProjection::new(*bank.features(), &scene).expect("the scene has targets");
        let goal = intent_teleop::intent::GoalInference::new(
            *bank.features(),
            &scene,
            intent_teleop::intent::GoalInferenceConfig::default(),
        )
        .expect("the default settings are valid");
        let targets = scene.targets();
        let features = intent_teleop::intent::FeatureExtractor::new(*bank.features(), &targets)
            .expect("the scene has targets");
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let tools = (0..256)
            .map(|_| {
                let p = nalgebra::Vector3::new(
                    rng.random_range(0.35..0.6),
                    rng.random_range(0.2..0.7),
                    rng.random_range(-0.25..0.0),
                );
                let r =
                    nalgebra::Rotation3::from_scaled_axis(nalgebra::Vector3::from_fn(|_, _| {
                        rng.random_range(-3.0..3.0)
                    }));
                Pose::new(r, p)
            })
            .collect();
        let increments = increments(&mut rng);
        Self {
            observation: intent_teleop::intent::Observation::missing(targets.len()),
            features,
            hmm,
            max_projection,
            goal,
            tools,
            increments,
            i: 0,
        }
    }
}

impl Workload for RecognizerUpdate {
    fn target(&self) -> Target {
        Target::new("recognizer_update", 3000.0)
    }
    #[inline]
    fn run_once(&mut self) {
        use intent_teleop::intent::Recognizer;
        let k = next_of_256(&mut self.i);
        let tool = black_box(&self.tools[k]);
        let inc = black_box(&self.increments[k]);
        self.features.observe(tool, inc, &mut self.observation);
        // The observations are the workload's own, for its scene's targets.
        let fits = "the observation is for the scene's targets";
        black_box(self.hmm.observe(&self.observation).expect(fits).target);
        black_box(
            self.max_projection
                .observe(&self.observation)
                .expect(fits)
                .target,
        );
        black_box(self.goal.observe(&self.observation).expect(fits).target);
    }
}
