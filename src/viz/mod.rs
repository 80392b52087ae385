//! Watching a trial in 3D: one trial as an MCAP file that the Foxglove app opens with nothing
//! else installed (the Foxglove SDK's well-known schemas), its log times on the trial's clock.
//!
//! A trial is recorded tick by tick by a [`FrameRecorder`] (a [`TrialObserver`]), from a run or
//! a re-run of the trial, and written by [`write_mcap`]. The topics (`docs/ARCHITECTURE.md`
//! lists them with their schemas):
//! - `/tf` (`foxglove.FrameTransforms`, every tick): `world` -> the arm's base link (its mount;
//!   `base_link` on the default scene),
//!   each link of the chain on the one before it (forward kinematics of the measured joints, so
//!   the chain reproduces the tool pose of `ticks.csv`), the links off the chain (the fingers)
//!   fixed on their parent, and `world` -> `master` -> `stylus` (the stylus in the device's
//!   frame, the device drawn beside the arm);
//! - `/arm` (`foxglove.SceneUpdate`, once): every link's URDF collision shapes, locked to its
//!   frame;
//! - `/scene` (`foxglove.SceneUpdate`, every tick): the table and the objects where they stand
//!   (a knocked object moves);
//! - `/targets` (`foxglove.SceneUpdate`, on the first tick and whenever a knocked object moved
//!   its grasps): every target preshape as an axes triad with its label, the true target's drawn
//!   larger;
//! - `/answers` (`foxglove.SceneUpdate`, every tick): a marker at the target each recogniser
//!   names (and at the target assistance scales towards);
//! - `/tool_path` (`foxglove.SceneUpdate`, every tick): the tool's path so far, as line strips of
//!   up to [`PATH_CHUNK`] ticks;
//! - `/stylus` (`foxglove.PoseInFrame`, every tick): the stylus pose in the `master` frame;
//! - `/recognizers/hmm`, `/recognizers/max_projection`, `/recognizers/goal` (JSON, every
//!   tick): the answer, its probability, whether it is confident, and the score of every target
//!   (`posterior[i]` for the Plot panel, in `labels` order);
//! - `/trial` (JSON, every tick): time, what the person heads for, the errors to the goal, the
//!   assisted target, contact.
//!
//! The trial's labels (study, trial id, subject, skill, mode, target, first target, seed,
//! success, completion time, program and commit) are the MCAP metadata record `trial`.
//!
//! # Files
//! - `mod.rs`: [`VizError`], [`TrialScene`], [`master_frame`], [`log_time_ns`] and
//!   [`write_mcap`];
//! - `recorder.rs`: [`FrameRecorder`] and the ticks it keeps ([`FrameTick`], [`Answer`]);
//! - `logger.rs`: [`TrialLogger`], a tick on every topic;
//! - `messages.rs`: the JSON messages (`/recognizers/*`, `/trial`, `/trial_result`) and their
//!   schemas;
//! - `convert.rs`: poses, colours, shapes and stamps as the Foxglove SDK's messages;
//! - `geometry.rs`: the arm's URDF collision shapes;
//! - `live.rs`: the live view (the cargo feature `live`).
//!
//! [`TrialObserver`]: crate::study::TrialObserver

mod convert;
pub mod geometry;
#[cfg(feature = "live")]
pub mod live;
mod logger;
mod messages;
mod recorder;

use std::collections::BTreeMap;
use std::io::{Seek, Write};

use foxglove::{Context, McapWriteOptions};
use nalgebra::Vector3;

use crate::kinematics::{Chain, Pose};
use crate::scene::{Scene, Target};

pub use geometry::{ArmGeometry, FixedLink, LinkGeometry, Primitive};
pub use logger::TrialLogger;
#[cfg(feature = "live")]
use messages::ResultMessage;
pub use recorder::{Answer, FrameRecorder, FrameTick};

/// Errors of watching a trial.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VizError {
    /// The arm's URDF could not be read for its geometry.
    #[error("reading the arm's geometry: {0}")]
    Urdf(String),
    /// The MCAP file could not be written.
    #[error("writing MCAP: {0}")]
    Mcap(String),
    /// A joint vector that the chain refuses.
    #[error("forward kinematics of tick {tick}: {message}")]
    Kinematics {
        /// The tick.
        tick: usize,
        /// What the chain said.
        message: String,
    },
    /// Nothing to write.
    #[error("the trial has no ticks")]
    Empty,
    /// The live view could not be served.
    #[error("live view: {0}")]
    Live(String),
}

/// The speeds a live view runs at, trial seconds per wall-clock second.
pub const SPEEDS: std::ops::RangeInclusive<f64> = 1e-3..=1e3;

/// Ticks a line strip of the tool path covers before the next begins.
pub const PATH_CHUNK: usize = 50;

/// Where the master device's frame is drawn, in the world: beside the arm, 0.8 m along `-y` of
/// its base **(assumed)**; the stylus moves in it as the recording or the operator moved it.
pub fn master_frame(scene: &Scene) -> Pose {
    scene
        .arm
        .mount
        .compose(&Pose::from_translation(Vector3::new(0.0, -0.8, 0.0)))
}

/// What stays the same through a trial: the scene, its targets and which is true, the arm.
pub struct TrialScene<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// Its targets, in order (arm base frame, where the scene places them).
    pub targets: &'a [Target],
    /// The true target's index.
    pub truth: usize,
    /// The arm's chain.
    pub chain: &'a Chain,
    /// The arm's shapes.
    pub arm: &'a ArmGeometry,
    /// The MCAP metadata record `trial`: the trial's labels.
    pub labels: BTreeMap<String, String>,
}

/// A time on the trial's clock as a log time, ns.
pub fn log_time_ns(t_s: f64) -> u64 {
    (t_s.max(0.0) * 1e9).round() as u64
}

/// Writes the trial's ticks as MCAP into `out` (any `Write + Seek`: a file, a buffer) and
/// returns it, finished.
pub fn write_mcap<W: Write + Seek + Send + 'static>(
    trial: &TrialScene,
    ticks: &[FrameTick],
    out: W,
) -> Result<W, VizError> {
    if ticks.is_empty() {
        return Err(VizError::Empty);
    }
    let mcap_err = |e: foxglove::FoxgloveError| VizError::Mcap(e.to_string());
    let ctx = Context::new();
    let options = McapWriteOptions::new()
        .compression(Some(foxglove::McapCompression::Zstd))
        .compression_threads(0);
    let writer = ctx
        .mcap_writer_with_options(options)
        .create(out)
        .map_err(mcap_err)?;
    let mut logger = TrialLogger::new(&ctx, trial);
    for tick in ticks {
        logger.log_tick(tick)?;
    }
    writer
        .write_metadata("trial", trial.labels.clone())
        .map_err(mcap_err)?;
    writer.close().map_err(mcap_err)
}
