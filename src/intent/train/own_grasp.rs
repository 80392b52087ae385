//! Approach states that emit only their own grasp's features: a grasp's own features, the model
//! made so, and the check that a model is.

use crate::intent::{BandedTruncatedExponential, Hmm, IntentError, ShapeModel};
use crate::scene::ShapeClass;

/// Whether feature `d` of a shape with `k` grasps is grasp `g`'s own: its translation cosine
/// (`d = g`) or its rotation cosine (`d = k + g`).
pub(super) fn is_own_feature(k: usize, g: usize, d: usize) -> bool {
    d == g || d == k + g
}

/// The model with each grasp's approach state emitting only its own grasp's two features (its
/// translation and rotation cosines by their rates as fitted) and the other grasps' features at
/// rate 0, the uniform density of undirected motion **(assumed)**. From afar the grasps of one
/// object lie in nearly one direction, so on an approach every one of them is nearly as well
/// aimed at as the target: rates fitted to every feature of the demonstrations read that
/// agreement as evidence, and an object whose grasps cluster in the direction of motion (a far
/// one, or one with many grasps) outscores the nearer object the motion is aimed at. The fine
/// phase's rows are kept as they are: there the directions to the other grasps are those of
/// the corrections, which the fine rates were fitted to.
pub fn own_grasp_approach(
    class: ShapeClass,
    model: &ShapeModel,
) -> Result<ShapeModel, IntentError> {
    let k = model.n_grasps();
    let hmm = model.hmm();
    let mut rates = hmm.emission().rates();
    for (g, row) in rates.iter_mut().take(k).enumerate() {
        for (d, rate) in row.iter_mut().enumerate() {
            if !is_own_feature(k, g, d) {
                *rate = 0.0;
            }
        }
    }
    let invalid = |error| IntentError::Model {
        class: class.name(),
        error,
    };
    let emission =
        BandedTruncatedExponential::new(&rates, k, hmm.emission().upper()).map_err(invalid)?;
    let hmm = Hmm::new(hmm.startprob(), &hmm.transmat(), emission).map_err(invalid)?;
    ShapeModel::from_hmm(class, model.grasps().to_vec(), model.fine_radius_mm(), hmm)
}

/// Whether every approach state of `model` emits only its own grasp's features
/// ([`own_grasp_approach`]): rate 0 on every other grasp's.
pub fn is_own_grasp_approach(model: &ShapeModel) -> bool {
    let k = model.n_grasps();
    model
        .hmm()
        .emission()
        .rates()
        .iter()
        .take(k)
        .enumerate()
        .all(|(g, row)| {
            row.iter()
                .enumerate()
                .all(|(d, &rate)| is_own_feature(k, g, d) || rate == 0.0)
        })
}
