//! `ticks.csv`: one row a tick, [`TickRecord`], and its columns.

use super::{Column, Domain, Format, Table, Value};
use crate::intent::RecognizerKind;
use crate::study::record::Tick;

/// One recogniser's answer on one tick.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TickAnswer {
    /// The target it named (`C2/top`, or empty: no answer).
    pub target: String,
    /// Its score of that answer: the posterior probability (maximum projection: translation
    /// cosine + rotation cosine).
    pub probability: f64,
    /// Whether it was confident enough to act on.
    pub confident: bool,
    /// Its score of every target, in the manifest's target order (empty if it gave none).
    pub posterior: Vec<f64>,
}

/// One tick of a trial (the `ticks.csv` row).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TickRecord {
    /// The trial.
    pub trial_id: u64,
    /// Tick number from 0.
    pub tick: u64,
    /// Time since the trial began (the end of the tick), s.
    pub t_s: f64,
    /// Clutch (button 2) held.
    pub clutch: bool,
    /// Tool position in the arm's base frame, m.
    pub tool_xyz_m: [f64; 3],
    /// Tool orientation, unit quaternion `x, y, z, w` with `w >= 0`.
    pub tool_quat: [f64; 4],
    /// Measured joint positions, rad.
    pub q_rad: Vec<f64>,
    /// Distance to the true target's preshape, m.
    pub position_error_m: f64,
    /// Angle to the true target's preshape orientation, rad.
    pub orientation_error_rad: f64,
    /// The target assistance scaled towards this tick (or empty: no assistance).
    pub assist_target: String,
    /// The arm or gripper touched an object or the table at the end of the tick (contacts are
    /// read once per tick, at its last physics step).
    pub contact: bool,
    /// Every recogniser's answer, in [`RecognizerKind::ALL`] order.
    pub answers: [TickAnswer; RecognizerKind::COUNT],
}

impl TickRecord {
    /// The `ticks.csv` row of a tick.
    pub fn of(tick: &Tick) -> Self {
        let tool = tick.tool;
        let q4 = tool.quaternion();
        let s = if q4.w < 0.0 { -1.0 } else { 1.0 };
        let label = |target: Option<usize>| {
            target
                .and_then(|i| tick.targets.get(i))
                .map_or(String::new(), |t| t.label.clone())
        };
        let answer = |kind: RecognizerKind| {
            let Some(a) = tick.answer(kind) else {
                // No recogniser of this kind ran: no answer, score 0.
                return TickAnswer::default();
            };
            TickAnswer {
                target: label(a.target_position),
                probability: a.probability(),
                confident: a.confident,
                posterior: if a.scores.len() == tick.targets.len() {
                    a.scores.clone()
                } else {
                    Vec::new()
                },
            }
        };
        TickRecord {
            trial_id: tick.labels.trial_id,
            tick: tick.tick,
            t_s: tick.end_s,
            clutch: tick.increment.clutch,
            tool_xyz_m: [tool.translation.x, tool.translation.y, tool.translation.z],
            tool_quat: [s * q4.i, s * q4.j, s * q4.k, s * q4.w],
            q_rad: tick.q_rad.to_vec(),
            position_error_m: tick.position_error_m,
            orientation_error_rad: tick.orientation_error_rad,
            assist_target: label(tick.assist_target),
            contact: tick.contact,
            answers: RecognizerKind::ALL.map(answer),
        }
    }

    /// One recogniser's answer.
    pub fn answer(&self, kind: RecognizerKind) -> &TickAnswer {
        &self.answers[kind.index()]
    }
}

static NAN: f64 = f64::NAN;

/// One column of a recogniser's answers.
#[derive(Clone, Copy)]
enum AnswerField {
    Target,
    Probability,
    Confident,
    Posterior,
}

fn answer_column(
    kind: RecognizerKind,
    field: AnswerField,
    name: String,
    format: Format,
) -> Column<TickRecord> {
    let i = kind.index();
    let who = kind.adjective();
    let (domain, meaning) = match field {
        AnswerField::Target => (Domain::Label, format!("the {who} recogniser's answer")),
        AnswerField::Probability => (Domain::Label, format!("its score of the {who} answer")),
        AnswerField::Confident => (Domain::Flag, format!("the {who} answer was confident")),
        AnswerField::Posterior => (
            Domain::Label,
            format!("the {who} score of every target, `;`-separated"),
        ),
    };
    let mut column = Column::new(
        name,
        format,
        domain,
        meaning,
        move |r: &TickRecord| -> &dyn Value {
            let a = &r.answers[i];
            match field {
                AnswerField::Target => &a.target,
                AnswerField::Probability => &a.probability,
                AnswerField::Confident => &a.confident,
                AnswerField::Posterior => &a.posterior,
            }
        },
        move |r: &mut TickRecord| -> &mut dyn Value {
            let a = &mut r.answers[i];
            match field {
                AnswerField::Target => &mut a.target,
                AnswerField::Probability => &mut a.probability,
                AnswerField::Confident => &mut a.confident,
                AnswerField::Posterior => &mut a.posterior,
            }
        },
    );
    column.recognizer = Some(kind);
    column
}

macro_rules! col {
    ($name:expr, |$r:ident| $place:expr, $format:expr, $domain:expr, $meaning:literal) => {
        Column::new(
            $name,
            $format,
            $domain,
            $meaning,
            move |$r: &TickRecord| &$place,
            move |$r: &mut TickRecord| &mut $place,
        )
    };
}

/// `ticks.csv`'s columns for an arm of `n_joints` joints.
pub fn tick_table(n_joints: usize) -> Table<TickRecord> {
    use AnswerField::{Confident, Posterior, Probability, Target};
    use Domain::{Amount, Flag, Label};
    use Format::{Fixed, Shortest};
    use RecognizerKind::{Goal, Hmm, MaxProjection};
    let prefixed = |kind: RecognizerKind, name: &str| format!("{}_{name}", kind.column_prefix());
    let mut c = vec![
        col!("trial_id", |r| r.trial_id, Shortest, Label, "the trial").expecting("a trial id"),
        col!("tick", |r| r.tick, Shortest, Label, "tick number from 0").expecting("a tick number"),
        col!(
            "t_s",
            |r| r.t_s,
            Shortest,
            Amount,
            "time since the trial began, s"
        ),
        col!("clutch", |r| r.clutch, Shortest, Flag, "clutch held"),
    ];
    for (i, axis) in ["x_m", "y_m", "z_m"].into_iter().enumerate() {
        c.push(col!(
            axis,
            |r| r.tool_xyz_m[i],
            Shortest,
            Label,
            "tool position in the arm's base frame, m"
        ));
    }
    for (i, axis) in ["qx", "qy", "qz", "qw"].into_iter().enumerate() {
        c.push(
            col!(
                axis,
                |r| r.tool_quat[i],
                Shortest,
                Label,
                "tool orientation (unit quaternion, w >= 0)"
            )
            .later(),
        );
    }
    for j in 0..n_joints {
        c.push(
            Column::new(
                format!("q{}_rad", j + 1),
                Shortest,
                Label,
                "measured joint position, rad",
                move |r: &TickRecord| -> &dyn Value { r.q_rad.get(j).unwrap_or(&NAN) },
                move |r: &mut TickRecord| -> &mut dyn Value {
                    if r.q_rad.len() <= j {
                        r.q_rad.resize(j + 1, f64::NAN);
                    }
                    &mut r.q_rad[j]
                },
            )
            .later(),
        );
    }
    c.extend([
        col!(
            "position_error_m",
            |r| r.position_error_m,
            Shortest,
            Amount,
            "distance to the true target's preshape, m"
        ),
        col!(
            "orientation_error_rad",
            |r| r.orientation_error_rad,
            Shortest,
            Amount,
            "angle to the true target's preshape orientation, rad"
        )
        .later(),
        answer_column(Hmm, Target, prefixed(Hmm, "target"), Shortest),
        answer_column(Hmm, Probability, prefixed(Hmm, "probability"), Shortest),
        answer_column(Hmm, Confident, prefixed(Hmm, "confident"), Shortest).later(),
        answer_column(
            MaxProjection,
            Target,
            prefixed(MaxProjection, "target"),
            Shortest,
        ),
        col!(
            "assist_target",
            |r| r.assist_target,
            Shortest,
            Label,
            "the target assistance scaled towards (empty: none)"
        ),
        col!(
            "contact",
            |r| r.contact,
            Shortest,
            Flag,
            "the arm touched an object or the table"
        ),
        answer_column(Hmm, Posterior, prefixed(Hmm, "posterior"), Fixed(4)).later(),
        answer_column(
            MaxProjection,
            Probability,
            prefixed(MaxProjection, "score"),
            Fixed(4),
        )
        .later(),
        answer_column(Goal, Target, prefixed(Goal, "target"), Shortest).later(),
        answer_column(Goal, Probability, prefixed(Goal, "probability"), Fixed(4)).later(),
        answer_column(Goal, Confident, prefixed(Goal, "confident"), Shortest).later(),
    ]);
    // A recogniser added later: its answer, score and confidence, after everything above.
    for kind in RecognizerKind::ALL {
        if ![Hmm, MaxProjection, Goal].contains(&kind) {
            c.extend([
                answer_column(kind, Target, prefixed(kind, "target"), Shortest).later(),
                answer_column(kind, Probability, prefixed(kind, "probability"), Fixed(4)).later(),
                answer_column(kind, Confident, prefixed(kind, "confident"), Shortest).later(),
            ]);
        }
    }
    Table::new(c)
}

/// The columns of `ticks.csv` the report reads (the rest are for other tools): the trial, the
/// tick, its time, the clutch, the tool position, the error, every recogniser's answer, the
/// HMM's probability, the assisted target and contact.
pub fn tick_read_columns() -> Vec<String> {
    let mut names: Vec<String> = [
        "trial_id",
        "tick",
        "t_s",
        "clutch",
        "x_m",
        "y_m",
        "z_m",
        "position_error_m",
        "hmm_probability",
        "assist_target",
        "contact",
    ]
    .map(String::from)
    .into();
    names.extend(
        RecognizerKind::ALL
            .iter()
            .map(|k| format!("{}_target", k.column_prefix())),
    );
    names
}

/// The same, as a list to hand to [`Table::reader`].
pub static TICK_READ: std::sync::LazyLock<Vec<String>> =
    std::sync::LazyLock::new(tick_read_columns);
