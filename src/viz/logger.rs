//! [`TrialLogger`]: the channels of a trial's topics on one Foxglove context, and a tick logged
//! on every per-tick topic (the arm's shapes with the first, the targets whenever they moved).

use std::sync::Arc;

use foxglove::messages::{
    line_primitive, FrameTransforms, LinePrimitive, Point3, PoseInFrame, SceneUpdate, TextPrimitive,
};
use foxglove::{Channel, Context};
use nalgebra::Vector3;

use super::convert::{
    add_primitive, colour, entity, fg_pose, recognizer_colour, shape_primitive, stamp, transform,
    triad,
};
use super::messages::{RecognizerMessage, TrialMessage};
use super::{log_time_ns, master_frame, FrameTick, Primitive, TrialScene, VizError, PATH_CHUNK};
use crate::intent::RecognizerKind;
use crate::kinematics::Pose;
use crate::scene::Target;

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
