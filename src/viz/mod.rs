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

pub mod geometry;
#[cfg(feature = "live")]
pub mod live;

use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::sync::Arc;

use foxglove::messages::{
    line_primitive, ArrowPrimitive, Color, CubePrimitive, CylinderPrimitive, FrameTransform,
    FrameTransforms, LinePrimitive, Point3, Pose as FgPose, PoseInFrame, Quaternion, SceneEntity,
    SceneUpdate, SpherePrimitive, TextPrimitive, Timestamp, Vector3 as FgVector3,
};
use foxglove::{Channel, Context, Encode, McapWriteOptions, Schema};
use nalgebra::{Rotation3, Vector3};
use serde::Serialize;

use crate::intent::{Recognition, RecognizerKind};
use crate::kinematics::{Chain, Pose};
use crate::scene::{Scene, Shape, Target};
use crate::study::{Tick, TrialObserver, TrialRecord};

pub use geometry::{ArmGeometry, FixedLink, LinkGeometry, Primitive};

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

/// One recogniser's answer on a tick.
#[derive(Debug, Clone, PartialEq)]
pub struct Answer {
    /// The target it names (index into the scene's targets), if any.
    pub target: Option<usize>,
    /// Its probability (the HMM's and goal inference's posterior; maximum projection's score).
    pub probability: f64,
    /// Whether it is confident enough to act on.
    pub confident: bool,
    /// Its score of every target (empty when it kept none).
    pub scores: Vec<f64>,
}

impl Answer {
    fn of(r: &Recognition) -> Self {
        Self {
            target: r.target_position,
            probability: r.probability(),
            confident: r.confident,
            scores: r.scores.clone(),
        }
    }
}

/// One tick as the 3D view needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameTick {
    /// When the tick ended (the arm's state below is then), s since the trial began.
    pub t_s: f64,
    /// The measured joint positions, rad.
    pub q_rad: Vec<f64>,
    /// The tool pose, arm base frame.
    pub tool: Pose,
    /// The stylus pose, the device's frame.
    pub stylus: Pose,
    /// Every object's world pose.
    pub objects_world: Vec<Pose>,
    /// Every target's preshape where its object now stands, arm base frame (a knocked
    /// object's grasps move with it).
    pub targets_arm: Vec<Pose>,
    /// Every recogniser's answer, in [`RecognizerKind::ALL`] order.
    pub answers: Vec<Answer>,
    /// The target assistance scaled towards, if any.
    pub assist_target: Option<usize>,
    /// What the person heads for.
    pub intent: usize,
    /// Distance to the true target's preshape, m.
    pub position_error_m: f64,
    /// Angle to its orientation, rad.
    pub orientation_error_rad: f64,
    /// The arm touched something.
    pub contact: bool,
}

impl FrameTick {
    /// The tick as the 3D view needs it.
    pub fn of(tick: &Tick) -> Self {
        Self {
            t_s: tick.end_s,
            q_rad: tick.q_rad.to_vec(),
            tool: *tick.tool,
            stylus: *tick.stylus,
            objects_world: tick.objects_world.to_vec(),
            targets_arm: tick.targets.iter().map(|t| t.pose_arm).collect(),
            answers: tick.answers.iter().map(Answer::of).collect(),
            assist_target: tick.assist_target,
            intent: tick.truth,
            position_error_m: tick.position_error_m,
            orientation_error_rad: tick.orientation_error_rad,
            contact: tick.contact,
        }
    }
}

/// Records every tick of a trial for [`write_mcap`], and the trial's record.
#[derive(Debug, Default, Clone)]
pub struct FrameRecorder {
    /// The ticks, in order.
    pub ticks: Vec<FrameTick>,
    /// The trial's record, once it ended.
    pub record: Option<TrialRecord>,
}

impl TrialObserver for FrameRecorder {
    fn observe_tick(&mut self, tick: &Tick) -> std::io::Result<()> {
        self.ticks.push(FrameTick::of(tick));
        Ok(())
    }

    fn observe_trial(&mut self, trial: &TrialRecord) -> std::io::Result<()> {
        self.record = Some(trial.clone());
        Ok(())
    }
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

/// Implements [`Encode`] as JSON with a JSON schema of the given name.
macro_rules! json_encode {
    ($t:ty, $name:expr, $schema:expr) => {
        impl Encode for $t {
            type Error = serde_json::Error;
            fn get_schema() -> Option<Schema> {
                Some(Schema::new($name, "jsonschema", $schema.as_bytes()))
            }
            fn get_message_encoding() -> String {
                "json".into()
            }
            fn encode(&self, buf: &mut impl foxglove::bytes::BufMut) -> Result<(), Self::Error> {
                let bytes = serde_json::to_vec(self)?;
                buf.put_slice(&bytes);
                Ok(())
            }
        }
    };
}

/// A recogniser's answer on a tick (`/recognizers/*`).
#[derive(Serialize)]
struct RecognizerMessage {
    t_s: f64,
    target: String,
    probability: f64,
    confident: bool,
    posterior: Vec<f64>,
    labels: Vec<String>,
}

const RECOGNIZER_SCHEMA: &str = r#"{"type":"object","properties":{"t_s":{"type":"number"},"target":{"type":"string"},"probability":{"type":"number"},"confident":{"type":"boolean"},"posterior":{"type":"array","items":{"type":"number"}},"labels":{"type":"array","items":{"type":"string"}}}}"#;

/// The trial's state on a tick (`/trial`).
#[derive(Serialize)]
struct TrialMessage {
    t_s: f64,
    heading_for: String,
    position_error_m: f64,
    orientation_error_deg: f64,
    assist_target: String,
    contact: bool,
}

const TRIAL_SCHEMA: &str = r#"{"type":"object","properties":{"t_s":{"type":"number"},"heading_for":{"type":"string"},"position_error_m":{"type":"number"},"orientation_error_deg":{"type":"number"},"assist_target":{"type":"string"},"contact":{"type":"boolean"}}}"#;

json_encode!(
    RecognizerMessage,
    "intent_teleop.RecognizerAnswer",
    RECOGNIZER_SCHEMA
);
json_encode!(TrialMessage, "intent_teleop.TrialState", TRIAL_SCHEMA);

/// How a trial ended (`/trial_result`, live only; a file has it as metadata).
#[cfg(feature = "live")]
#[derive(Serialize)]
pub(crate) struct ResultMessage {
    pub t_s: f64,
    pub success: bool,
    pub completion_time_s: f64,
    pub target: String,
    pub mode: String,
}

#[cfg(feature = "live")]
const RESULT_SCHEMA: &str = r#"{"type":"object","properties":{"t_s":{"type":"number"},"success":{"type":"boolean"},"completion_time_s":{"type":"number"},"target":{"type":"string"},"mode":{"type":"string"}}}"#;

#[cfg(feature = "live")]
json_encode!(ResultMessage, "intent_teleop.TrialResult", RESULT_SCHEMA);

/// A time on the trial's clock as a log time, ns.
pub fn log_time_ns(t_s: f64) -> u64 {
    (t_s.max(0.0) * 1e9).round() as u64
}

fn stamp(ns: u64) -> Timestamp {
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

fn fg_vector(v: &Vector3<f64>) -> FgVector3 {
    FgVector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

fn fg_quaternion(r: &Rotation3<f64>) -> Quaternion {
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(r);
    Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

fn fg_pose(p: &Pose) -> FgPose {
    FgPose {
        position: Some(fg_vector(&p.translation)),
        orientation: Some(fg_quaternion(&p.rotation)),
    }
}

fn transform(ns: u64, parent: &str, child: &str, p: &Pose) -> FrameTransform {
    FrameTransform {
        timestamp: Some(stamp(ns)),
        parent_frame_id: parent.into(),
        child_frame_id: child.into(),
        translation: Some(fg_vector(&p.translation)),
        rotation: Some(fg_quaternion(&p.rotation)),
    }
}

fn colour(rgb: u32, a: f64) -> Color {
    let c = |s: u32| ((rgb >> s) & 0xff) as f64 / 255.0;
    Color {
        r: c(16),
        g: c(8),
        b: c(0),
        a,
    }
}

/// The recognisers' colours in the 3D view: the figures' (Okabe-Ito).
fn recognizer_colour(kind: RecognizerKind) -> Color {
    match kind {
        RecognizerKind::Hmm => colour(0x0072B2, 0.8),
        RecognizerKind::MaxProjection => colour(0xE69F00, 0.8),
        RecognizerKind::Goal => colour(0xCC79A7, 0.8),
    }
}

fn entity(ns: u64, frame: &str, id: &str) -> SceneEntity {
    SceneEntity {
        timestamp: Some(stamp(ns)),
        frame_id: frame.into(),
        id: id.into(),
        ..Default::default()
    }
}

fn add_primitive(e: &mut SceneEntity, pose: &Pose, p: &Primitive, color: Color) {
    let pose = Some(fg_pose(pose));
    match *p {
        Primitive::Box { size_m } => e.cubes.push(CubePrimitive {
            pose,
            size: Some(FgVector3 {
                x: size_m[0],
                y: size_m[1],
                z: size_m[2],
            }),
            color: Some(color),
        }),
        Primitive::Cylinder { radius_m, length_m } => e.cylinders.push(CylinderPrimitive {
            pose,
            size: Some(FgVector3 {
                x: 2.0 * radius_m,
                y: 2.0 * radius_m,
                z: length_m,
            }),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: Some(color),
        }),
        Primitive::Sphere { radius_m } => e.spheres.push(SpherePrimitive {
            pose,
            size: Some(FgVector3 {
                x: 2.0 * radius_m,
                y: 2.0 * radius_m,
                z: 2.0 * radius_m,
            }),
            color: Some(color),
        }),
    }
}

fn shape_primitive(shape: &Shape) -> Primitive {
    match *shape {
        Shape::Cylinder { radius_m, height_m } => Primitive::Cylinder {
            radius_m,
            length_m: height_m,
        },
        Shape::Sphere { radius_m } => Primitive::Sphere { radius_m },
        Shape::Box { size_m } => Primitive::Box { size_m },
    }
}

/// An axes triad (x red, y green, z blue) of arrows `length_m` long at `pose`.
fn triad(e: &mut SceneEntity, pose: &Pose, length_m: f64) {
    for (axis, rgb) in [
        (Vector3::x(), 0xD55E00),
        (Vector3::y(), 0x009E73),
        (Vector3::z(), 0x0072B2),
    ] {
        // An arrow points along its pose's x axis.
        let dir = pose.rotation * axis;
        let turn = Rotation3::rotation_between(&Vector3::x(), &dir).unwrap_or_else(|| {
            Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
        });
        e.arrows.push(ArrowPrimitive {
            pose: Some(fg_pose(&Pose::new(turn, pose.translation))),
            shaft_length: 0.75 * length_m,
            shaft_diameter: 0.05 * length_m,
            head_length: 0.25 * length_m,
            head_diameter: 0.12 * length_m,
            color: Some(colour(rgb, 1.0)),
        });
    }
}

fn label_of(targets: &[Target], i: Option<usize>) -> &str {
    i.and_then(|i| targets.get(i))
        .map_or("", |t| t.label.as_str())
}

/// The channels of a trial's topics on one [`Context`], and what they have sent so far: the
/// sink (an MCAP file, a live view) is the context's.
pub struct TrialLogger<'a> {
    trial: &'a TrialScene<'a>,
    tf: Channel<FrameTransforms>,
    arm: Channel<SceneUpdate>,
    scene: Channel<SceneUpdate>,
    targets: Channel<SceneUpdate>,
    answers: Channel<SceneUpdate>,
    path: Channel<SceneUpdate>,
    stylus: Channel<PoseInFrame>,
    recognizers: Vec<Channel<RecognizerMessage>>,
    state: Channel<TrialMessage>,
    labels: Vec<String>,
    master: Pose,
    /// The targets' poses last sent on `/targets`.
    shown_targets: Option<Vec<Pose>>,
    /// The tool's path so far.
    tool_path: Vec<Point3>,
    /// Ticks logged.
    ticks: usize,
}

impl<'a> TrialLogger<'a> {
    /// Every topic's channel on `ctx`, for `trial`.
    pub fn new(ctx: &Arc<Context>, trial: &'a TrialScene<'a>) -> Self {
        Self {
            trial,
            tf: ctx.channel_builder("/tf").build(),
            arm: ctx.channel_builder("/arm").build(),
            scene: ctx.channel_builder("/scene").build(),
            targets: ctx.channel_builder("/targets").build(),
            answers: ctx.channel_builder("/answers").build(),
            path: ctx.channel_builder("/tool_path").build(),
            stylus: ctx.channel_builder("/stylus").build(),
            recognizers: RecognizerKind::ALL
                .iter()
                .map(|k| {
                    let topic = format!("/recognizers/{}", k.name().replace('-', "_"));
                    ctx.channel_builder(topic).build()
                })
                .collect(),
            state: ctx.channel_builder("/trial").build(),
            labels: trial.targets.iter().map(|t| t.label.clone()).collect(),
            master: master_frame(trial.scene),
            shown_targets: None,
            tool_path: Vec::new(),
            ticks: 0,
        }
    }

    /// The arm's shapes on `/arm`, each locked to its link's frame (once in a file; again now
    /// and then for a viewer that joins late).
    pub fn log_arm(&self, ns: u64) {
        let mut update = SceneUpdate::default();
        for g in &self.trial.arm.links {
            let mut e = entity(ns, &g.link, &format!("arm/{}", g.link));
            e.frame_locked = true;
            for (pose, p) in &g.shapes {
                add_primitive(&mut e, pose, p, colour(0x999999, 0.9));
            }
            update.entities.push(e);
        }
        self.arm.log_with_time(&update, ns);
    }

    /// Every target where its object stands (`poses`, arm base frame) on `/targets`.
    pub fn log_targets(&self, ns: u64, poses: &[Pose]) {
        let trial = self.trial;
        let base = trial.chain.base_link.as_str();
        let mut update = SceneUpdate::default();
        for (i, (t, pose)) in trial.targets.iter().zip(poses).enumerate() {
            let mut e = entity(ns, base, &format!("target/{}", t.label));
            let true_one = i == trial.truth;
            triad(&mut e, pose, if true_one { 0.06 } else { 0.03 });
            e.texts.push(TextPrimitive {
                pose: Some(fg_pose(&Pose::from_translation(
                    pose.translation + Vector3::new(0.0, 0.0, 0.02),
                ))),
                billboard: true,
                font_size: if true_one { 16.0 } else { 10.0 },
                scale_invariant: true,
                color: Some(colour(if true_one { 0x000000 } else { 0x555555 }, 1.0)),
                text: if true_one {
                    format!("{} (true)", t.label)
                } else {
                    t.label.clone()
                },
            });
            update.entities.push(e);
        }
        self.targets.log_with_time(&update, ns);
    }

    /// The targets as last sent, again (for a viewer that joins late).
    pub fn log_targets_again(&self, ns: u64) {
        if let Some(poses) = &self.shown_targets {
            self.log_targets(ns, poses);
        }
    }

    /// One tick on every per-tick topic; the arm's shapes with the first, the targets with the
    /// first and whenever a knocked object moved them.
    pub fn log_tick(&mut self, tick: &FrameTick) -> Result<(), VizError> {
        let ns = log_time_ns(tick.t_s);
        let k = self.ticks;
        if k == 0 {
            self.log_arm(ns);
        }
        if self.shown_targets.as_deref() != Some(tick.targets_arm.as_slice()) {
            self.log_targets(ns, &tick.targets_arm);
            self.shown_targets = Some(tick.targets_arm.clone());
        }
        let trial = self.trial;
        let scene = trial.scene;
        let base = trial.chain.base_link.as_str();
        // Frames: the mount, the chain link by link, the fixed links, the master and stylus.
        let links = trial
            .chain
            .link_poses(&tick.q_rad)
            .map_err(|e| VizError::Kinematics {
                tick: k,
                message: e.to_string(),
            })?;
        let mut transforms = vec![transform(ns, "world", base, &scene.arm.mount)];
        for pair in links.windows(2) {
            let ((parent, a), (child, b)) = (&pair[0], &pair[1]);
            transforms.push(transform(ns, parent, child, &a.inverse().compose(b)));
        }
        for f in &trial.arm.fixed {
            transforms.push(transform(ns, &f.parent, &f.link, &f.origin));
        }
        transforms.push(transform(ns, "world", "master", &self.master));
        transforms.push(transform(ns, "master", "stylus", &tick.stylus));
        self.tf.log_with_time(&FrameTransforms { transforms }, ns);
        self.stylus.log_with_time(
            &PoseInFrame {
                timestamp: Some(stamp(ns)),
                frame_id: "master".into(),
                pose: Some(fg_pose(&tick.stylus)),
            },
            ns,
        );

        // The table and the objects where they stand.
        let mut update = SceneUpdate::default();
        let mut table = entity(ns, "world", "table");
        let [sx, sy, sz] = scene.table.size_m;
        add_primitive(
            &mut table,
            &Pose::from_translation(scene.table.top_centre_m - Vector3::new(0.0, 0.0, 0.5 * sz)),
            &Primitive::Box {
                size_m: [sx, sy, sz],
            },
            colour(0xC8B48C, 1.0),
        );
        update.entities.push(table);
        let true_object = trial
            .targets
            .get(trial.truth)
            .and_then(|t| scene.objects.get(t.object))
            .map(|o| o.id.as_str());
        for (o, pose) in scene.objects.iter().zip(&tick.objects_world) {
            let mut e = entity(ns, "world", &format!("object/{}", o.id));
            let c = if true_object == Some(o.id.as_str()) {
                colour(0x56B4E9, 0.9)
            } else {
                colour(0xBBBBBB, 0.9)
            };
            add_primitive(&mut e, pose, &shape_primitive(&o.shape), c);
            update.entities.push(e);
        }
        self.scene.log_with_time(&update, ns);

        // Where each recogniser (and assistance) points.
        let mut update = SceneUpdate::default();
        for (j, (kind, a)) in RecognizerKind::ALL.iter().zip(&tick.answers).enumerate() {
            let mut e = entity(ns, base, &format!("answer/{}", kind.name()));
            if let Some(t) = a.target.and_then(|i| tick.targets_arm.get(i)) {
                let r = 0.012 + 0.004 * j as f64;
                add_primitive(
                    &mut e,
                    &Pose::from_translation(t.translation),
                    &Primitive::Sphere { radius_m: r },
                    recognizer_colour(*kind),
                );
            }
            update.entities.push(e);
        }
        let mut e = entity(ns, base, "assist");
        if let Some(t) = tick.assist_target.and_then(|i| tick.targets_arm.get(i)) {
            add_primitive(
                &mut e,
                &Pose::from_translation(t.translation),
                &Primitive::Box {
                    size_m: [0.035, 0.035, 0.035],
                },
                colour(0x009E73, 0.35),
            );
        }
        update.entities.push(e);
        self.answers.log_with_time(&update, ns);

        // The path so far: the current chunk's strip grows each tick.
        let p = tick.tool.translation;
        self.tool_path.push(Point3 {
            x: p.x,
            y: p.y,
            z: p.z,
        });
        let chunk = k / PATH_CHUNK;
        let from = (chunk * PATH_CHUNK).saturating_sub(1);
        let mut e = entity(ns, base, &format!("tool_path/{chunk}"));
        e.lines.push(LinePrimitive {
            r#type: line_primitive::Type::LineStrip as i32,
            thickness: 0.003,
            points: self.tool_path[from..].to_vec(),
            color: Some(colour(0x000000, 0.8)),
            ..Default::default()
        });
        self.path.log_with_time(
            &SceneUpdate {
                deletions: Vec::new(),
                entities: vec![e],
            },
            ns,
        );

        for (ch, a) in self.recognizers.iter().zip(&tick.answers) {
            ch.log_with_time(
                &RecognizerMessage {
                    t_s: tick.t_s,
                    target: label_of(trial.targets, a.target).to_string(),
                    probability: a.probability,
                    confident: a.confident,
                    posterior: a.scores.clone(),
                    labels: self.labels.clone(),
                },
                ns,
            );
        }
        self.state.log_with_time(
            &TrialMessage {
                t_s: tick.t_s,
                heading_for: label_of(trial.targets, Some(tick.intent)).to_string(),
                position_error_m: tick.position_error_m,
                orientation_error_deg: tick.orientation_error_rad.to_degrees(),
                assist_target: label_of(trial.targets, tick.assist_target).to_string(),
                contact: tick.contact,
            },
            ns,
        );
        self.ticks += 1;
        Ok(())
    }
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
