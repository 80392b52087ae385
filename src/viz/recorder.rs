//! A trial recorded tick by tick: [`FrameRecorder`] (a [`TrialObserver`]) keeps every tick as
//! a [`FrameTick`], each recogniser's answer an [`Answer`], and the trial's record.

use crate::intent::Recognition;
use crate::kinematics::Pose;
use crate::study::{Tick, TrialObserver, TrialRecord};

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
    /// Every recogniser's answer, in
    /// [`RecognizerKind::ALL`](crate::intent::RecognizerKind::ALL) order.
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

/// Records every tick of a trial for [`write_mcap`](super::write_mcap), and the trial's record.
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
