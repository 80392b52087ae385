//! What a trial hands its observers: the borrowed [`Tick`] every observer receives, the
//! observers that write the results files' rows (the columns are [`super::schema`]'s), and the
//! scene's layout for the manifest.

use std::io::Write;

use serde::{Deserialize, Serialize};

use super::schema::{
    score_table, tick_table, trial_table, ScoreRecord, Table, TickRecord, TrialRecord,
};
use super::trial::TrialLabels;
use crate::intent::{Recognition, RecognizerKind};
use crate::kinematics::Pose;
use crate::scene::Target;
use crate::teleop::IncrementTrace;

/// One tick of a trial as it happens, for every [`TrialObserver`]: what the operator did, where
/// the arm went and what every recogniser said.
#[derive(Debug, Clone, Copy)]
pub struct Tick<'a> {
    /// Who the trial is for and what it is.
    pub labels: &'a TrialLabels,
    /// The scene's targets, in order (answers index into them).
    pub targets: &'a [Target],
    /// The index of the target the person heads for on this tick: the true target, or before a
    /// change of mind the first one.
    pub truth: usize,
    /// Tick number from 0.
    pub tick: u64,
    /// When the tick began, s since the trial began.
    pub start_s: f64,
    /// When it ended (the arm's state below is at that time), s.
    pub end_s: f64,
    /// The increment stage: clutch, `V_m`, `V_s`.
    pub increment: &'a IncrementTrace,
    /// The tool pose at the end of the tick, arm base frame.
    pub tool: &'a Pose,
    /// The measured joint positions at the end of the tick, rad.
    pub q_rad: &'a [f64],
    /// Distance from the tool to the true target's preshape at the end of the tick, m.
    pub position_error_m: f64,
    /// Angle from the tool to the true target's preshape orientation, rad.
    pub orientation_error_rad: f64,
    /// Every recogniser's answer, in [`crate::intent::RecognizerKind::ALL`] order.
    pub answers: &'a [Recognition],
    /// The target assistance scaled towards, if any.
    pub assist_target: Option<usize>,
    /// The arm or gripper touched an object or the table at the tick's last physics step.
    pub contact: bool,
    /// The stylus pose the tick began with, in the device's frame.
    pub stylus: &'a Pose,
    /// Every object's world pose at the end of the tick (empty where not known).
    pub objects_world: &'a [Pose],
}

impl Tick<'_> {
    /// One recogniser's answer.
    pub fn answer(&self, kind: RecognizerKind) -> Option<&Recognition> {
        self.answers.get(kind.index())
    }
}

/// Receives what a trial produces, as it happens: CSV writers, the trial's own metrics,
/// progress bars and viewers implement it; the trial only calls it.
pub trait TrialObserver {
    /// Called once per tick.
    fn observe_tick(&mut self, tick: &Tick) -> std::io::Result<()>;
    /// Called once at the end.
    fn observe_trial(&mut self, trial: &TrialRecord) -> std::io::Result<()>;
}

/// Writes ticks and trials as CSV rows through the results tables, and the scores when asked
/// for (headers are the caller's).
pub struct CsvObserver<W1: Write, W2: Write, W3: Write = Vec<u8>> {
    /// Where tick rows go.
    pub ticks: W1,
    /// Where the trial row goes.
    pub trials: W2,
    /// Where `scores.csv` rows go, if they are kept.
    pub scores: Option<W3>,
    /// The tick columns, for the arm's number of joints (made at the first tick).
    tick_table: Option<(usize, Table<TickRecord>)>,
    score: ScoreRecord,
}

impl<W1: Write, W2: Write, W3: Write> CsvObserver<W1, W2, W3> {
    /// Rows into `ticks` and `trials`, and `scores` if given.
    pub fn new(ticks: W1, trials: W2, scores: Option<W3>) -> Self {
        CsvObserver {
            ticks,
            trials,
            scores,
            tick_table: None,
            score: ScoreRecord {
                trial_id: 0,
                tick: 0,
                recognizer: RecognizerKind::Hmm,
                target: String::new(),
                score: 0.0,
            },
        }
    }
}

/// Writes one tick's `scores.csv` rows: every recogniser's score over every target, in
/// [`RecognizerKind::ALL`] and target order, reusing `row`.
fn write_scores(tick: &Tick, row: &mut ScoreRecord, out: &mut dyn Write) -> std::io::Result<()> {
    row.trial_id = tick.labels.trial_id;
    row.tick = tick.tick;
    for (kind, answer) in RecognizerKind::ALL.iter().zip(tick.answers) {
        row.recognizer = *kind;
        for (target, score) in tick.targets.iter().zip(&answer.scores) {
            row.target.clear();
            row.target.push_str(&target.label);
            row.score = *score;
            score_table().write_row(row, out)?;
        }
    }
    Ok(())
}

/// Nothing: a trial run for its record alone.
impl TrialObserver for () {
    fn observe_tick(&mut self, _tick: &Tick) -> std::io::Result<()> {
        Ok(())
    }
    fn observe_trial(&mut self, _trial: &TrialRecord) -> std::io::Result<()> {
        Ok(())
    }
}

/// Observers as one: every tick and the trial's record go to each in turn, in order (the
/// first error stops the rest).
///
/// ```
/// use intent_teleop::study::{CsvObserver, TrialObserver};
/// let mut csv = CsvObserver::new(Vec::new(), Vec::new(), None::<Vec<u8>>);
/// let mut nothing = ();
/// let mut both: Vec<&mut dyn TrialObserver> = vec![&mut csv, &mut nothing];
/// let _as_one: &mut dyn TrialObserver = &mut both;
/// ```
impl TrialObserver for Vec<&mut dyn TrialObserver> {
    fn observe_tick(&mut self, tick: &Tick) -> std::io::Result<()> {
        self.iter_mut().try_for_each(|o| o.observe_tick(tick))
    }
    fn observe_trial(&mut self, trial: &TrialRecord) -> std::io::Result<()> {
        self.iter_mut().try_for_each(|o| o.observe_trial(trial))
    }
}

impl<W1: Write, W2: Write, W3: Write> TrialObserver for CsvObserver<W1, W2, W3> {
    fn observe_tick(&mut self, tick: &Tick) -> std::io::Result<()> {
        if let Some(scores) = &mut self.scores {
            write_scores(tick, &mut self.score, scores)?;
        }
        let n_joints = tick.q_rad.len();
        let table = match &mut self.tick_table {
            Some((n, table)) if *n == n_joints => table,
            slot => &mut slot.insert((n_joints, tick_table(n_joints))).1,
        };
        table.write_row(&TickRecord::of(tick), &mut self.ticks)
    }
    fn observe_trial(&mut self, trial: &TrialRecord) -> std::io::Result<()> {
        trial_table().write_row(trial, &mut self.trials)
    }
}

/// Where a scene's table, objects and targets are, in the arm's base frame (the frame of the
/// tool poses in `ticks.csv`): written into the manifest so that figures need no scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneLayout {
    /// Scene name (the `scene` column of `trials.csv`).
    pub scene: String,
    /// The table: centre of its top face and its size, m.
    pub table: TableLayout,
    /// The objects, in scene-file order.
    pub objects: Vec<ObjectLayout>,
    /// Every target, in the manifest's target order.
    pub targets: Vec<TargetLayout>,
}

/// The table in the arm's base frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableLayout {
    /// Centre of the top face, m.
    pub top_centre_m: [f64; 3],
    /// Size along the world axes, m.
    pub size_m: [f64; 3],
}

/// One object in the arm's base frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectLayout {
    /// Object id (`C1`).
    pub id: String,
    /// Shape and dimensions.
    #[serde(flatten)]
    pub shape: crate::scene::Shape,
    /// Centre, m.
    pub position_m: [f64; 3],
    /// Orientation, unit quaternion `x, y, z, w`.
    pub quaternion_xyzw: [f64; 4],
}

/// One target preshape in the arm's base frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetLayout {
    /// Label (`C1/top`).
    pub label: String,
    /// Tool position at the preshape, m.
    pub position_m: [f64; 3],
    /// Approach direction (the tool's z axis) at the preshape.
    pub approach: [f64; 3],
}

impl SceneLayout {
    /// The layout of `scene`.
    pub fn of(scene: &crate::scene::Scene) -> Self {
        let arm = |p: &crate::kinematics::Pose| scene.world_to_arm(p);
        let v3 = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
        let table_top = arm(&crate::kinematics::Pose::from_translation(
            scene.table.top_centre_m,
        ))
        .translation;
        SceneLayout {
            scene: scene.name.clone(),
            table: TableLayout {
                top_centre_m: v3(&table_top),
                size_m: scene.table.size_m,
            },
            objects: scene
                .objects
                .iter()
                .map(|o| {
                    let p = arm(&o.pose);
                    let q = p.quaternion();
                    ObjectLayout {
                        id: o.id.clone(),
                        shape: o.shape,
                        position_m: v3(&p.translation),
                        quaternion_xyzw: [q.i, q.j, q.k, q.w],
                    }
                })
                .collect(),
            targets: scene
                .targets()
                .into_iter()
                .map(|t| TargetLayout {
                    label: t.label,
                    position_m: v3(&t.pose_arm.translation),
                    approach: v3(&t.pose_arm.rotation.matrix().column(2).into_owned()),
                })
                .collect(),
        }
    }
}
