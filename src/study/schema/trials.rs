//! `trials.csv`: one row a trial, [`TrialRecord`], and its columns.

use std::sync::LazyLock;

use super::{Column, Domain, Format, RowReader, Table, Value};
use crate::intent::RecognizerKind;
use crate::operator::subject::Skill;
use crate::study::Mode;

/// One recogniser's figures for one trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecognizerStats {
    /// Changes of answer (a tick without an answer is none).
    pub fluctuations: u32,
    /// Fraction of its answered ticks on the true target (NaN: it never answered).
    pub accuracy: f64,
    /// Fraction of its answered ticks on the true object.
    pub object_accuracy: f64,
    /// Time from which it stayed on the true target to the end, s (NaN: never).
    pub time_to_stable_s: f64,
    /// Fraction of ticks on which it gave an answer.
    pub coverage: f64,
    /// `accuracy` over the second half of the trial's ticks.
    pub late_accuracy: f64,
    /// `object_accuracy` over the second half of the trial's ticks.
    pub late_object_accuracy: f64,
    /// Of the assisted ticks, the fraction whose target was its confident answer (NaN without
    /// an assisted tick).
    pub assist_follows: f64,
    /// From a change of mind to its first answer on the new target's object, s (NaN: no
    /// change, or it never named it).
    pub switch_time_s: f64,
}

impl RecognizerStats {
    /// Figures as a file without them reads: NaN, and no fluctuations.
    pub const NONE: RecognizerStats = RecognizerStats {
        fluctuations: 0,
        accuracy: f64::NAN,
        object_accuracy: f64::NAN,
        time_to_stable_s: f64::NAN,
        coverage: f64::NAN,
        late_accuracy: f64::NAN,
        late_object_accuracy: f64::NAN,
        assist_follows: f64::NAN,
        switch_time_s: f64::NAN,
    };
}

/// One trial's outcome (the `trials.csv` row).
#[derive(Debug, Clone, PartialEq)]
pub struct TrialRecord {
    /// Position in the plan.
    pub trial_id: u64,
    /// Scene name.
    pub scene: String,
    /// Subject id.
    pub subject: String,
    /// The person's skill.
    pub skill: Skill,
    /// True target label.
    pub target: String,
    /// Mode.
    pub mode: Mode,
    /// Repetition from 0.
    pub repetition: u32,
    /// The trial's seed.
    pub seed: u64,
    /// The task criterion was met.
    pub success: bool,
    /// Time to success (or the timeout), s.
    pub completion_time_s: f64,
    /// Stylus path length while clutched, m.
    pub master_path_m: f64,
    /// Stylus rotation travelled while clutched, rad.
    pub master_rotation_rad: f64,
    /// Tool path length, m.
    pub slave_path_m: f64,
    /// Tool rotation travelled, rad.
    pub slave_rotation_rad: f64,
    /// Times the clutch was opened.
    pub clutches: u32,
    /// Final distance to the target preshape, m.
    pub final_position_error_m: f64,
    /// Final angle to its orientation, rad.
    pub final_orientation_error_rad: f64,
    /// Ticks with the arm touching an object or the table.
    pub contact_ticks: u64,
    /// Largest displacement of any object from where it started, m.
    pub max_object_displacement_m: f64,
    /// Objects moved more than 5 mm.
    pub objects_knocked: u32,
    /// How far the true target's object moved from where it started, m (its grasps move with
    /// it).
    pub target_object_displacement_m: f64,
    /// The fraction of the trial's ticks on which assistance had a target to scale towards
    /// (with `s_u = s_d = 1` the scaling then changes nothing).
    pub assisted_fraction: f64,
    /// In a trial with a change of mind, the target the person headed for first (empty: none).
    pub first_target: String,
    /// When the person changed their mind, s (NaN: no change).
    pub change_at_s: f64,
    /// Every recogniser's figures, in [`RecognizerKind::ALL`] order.
    pub recognizers: [RecognizerStats; RecognizerKind::COUNT],
    /// Whether the row has each recogniser's columns (a file written before a recogniser ran
    /// has none of its columns); always true in a record the program makes.
    pub recorded: [bool; RecognizerKind::COUNT],
}

impl TrialRecord {
    /// A record with every number NaN or 0 and every label empty: what a file without a column
    /// reads as there.
    pub fn blank() -> Self {
        TrialRecord {
            trial_id: 0,
            scene: String::new(),
            subject: String::new(),
            skill: Skill::Skilled,
            target: String::new(),
            mode: Mode::Unassisted,
            repetition: 0,
            seed: 0,
            success: false,
            completion_time_s: f64::NAN,
            master_path_m: f64::NAN,
            master_rotation_rad: f64::NAN,
            slave_path_m: f64::NAN,
            slave_rotation_rad: f64::NAN,
            clutches: 0,
            final_position_error_m: f64::NAN,
            final_orientation_error_rad: f64::NAN,
            contact_ticks: 0,
            max_object_displacement_m: f64::NAN,
            objects_knocked: 0,
            target_object_displacement_m: f64::NAN,
            assisted_fraction: f64::NAN,
            first_target: String::new(),
            change_at_s: f64::NAN,
            recognizers: [RecognizerStats::NONE; RecognizerKind::COUNT],
            recorded: [true; RecognizerKind::COUNT],
        }
    }

    /// One recogniser's figures; `None` in results written before it ran.
    pub fn recognizer(&self, kind: RecognizerKind) -> Option<&RecognizerStats> {
        let i = kind.index();
        self.recorded[i].then(|| &self.recognizers[i])
    }

    /// One recogniser's figures, NaN and 0 in results written before it ran (see
    /// [`TrialRecord::recognizer`]).
    pub fn stats(&self, kind: RecognizerKind) -> &RecognizerStats {
        &self.recognizers[kind.index()]
    }

    /// One recogniser's figures, to set.
    pub fn recognizer_mut(&mut self, kind: RecognizerKind) -> &mut RecognizerStats {
        &mut self.recognizers[kind.index()]
    }

    /// Writes the record as one `trials.csv` row.
    pub fn write_csv(&self, out: &mut dyn std::io::Write) -> std::io::Result<()> {
        trial_table().write_row(self, out)
    }

    /// Whether the simulated person changed their mind in this trial.
    pub fn changes_mind(&self) -> bool {
        !self.first_target.is_empty()
    }

    /// Whether `other` is a trial of the same simulated person (scene, subject, target, first
    /// target, repetition): the trials a paired comparison between modes matches.
    pub fn same_person(&self, other: &TrialRecord) -> bool {
        self.scene == other.scene
            && self.subject == other.subject
            && self.target == other.target
            && self.first_target == other.first_target
            && self.repetition == other.repetition
    }

    /// Marks the recognisers whose columns the file `reader` reads lacks as not recorded.
    pub fn mark_recorded(&mut self, reader: &RowReader<'_, TrialRecord>) {
        for kind in RecognizerKind::ALL {
            self.recorded[kind.index()] = reader.has(&STATS[1].column_name(kind));
        }
    }
}

/// One recogniser figure's columns (one per recogniser): `{prefix}_{name}`, or for
/// `assist_follows` `assist_follows_{prefix}`.
pub struct RecognizerStat {
    /// The column name, `{}` where the recogniser's prefix goes.
    pub pattern: &'static str,
    /// How its values are written.
    pub format: Format,
    /// The values it may hold.
    pub domain: Domain,
    /// What it means, `{}` where the recogniser's adjective goes.
    pub meaning: &'static str,
    /// Whether the first results files had it (for the recognisers they had).
    pub first: bool,
    get: fn(&RecognizerStats) -> &dyn Value,
    get_mut: fn(&mut RecognizerStats) -> &mut dyn Value,
}

impl RecognizerStat {
    /// Its column's name for `kind`.
    pub fn column_name(&self, kind: RecognizerKind) -> String {
        self.pattern.replace("{}", kind.column_prefix())
    }
}

const fn stat(
    pattern: &'static str,
    format: Format,
    domain: Domain,
    meaning: &'static str,
    first: bool,
    get: fn(&RecognizerStats) -> &dyn Value,
    get_mut: fn(&mut RecognizerStats) -> &mut dyn Value,
) -> RecognizerStat {
    RecognizerStat {
        pattern,
        format,
        domain,
        meaning,
        first,
        get,
        get_mut,
    }
}

/// A recogniser's figures, in the order a recogniser added after the first three has its
/// columns appended to `trials.csv`.
pub static STATS: [RecognizerStat; 9] = [
    stat(
        "{}_fluctuations",
        Format::Shortest,
        Domain::Count,
        "{} changes of answer per trial",
        true,
        |s| &s.fluctuations,
        |s| &mut s.fluctuations,
    ),
    stat(
        "{}_accuracy",
        Format::Fixed(4),
        Domain::Fraction,
        "{} fraction of its answered ticks on the true target",
        true,
        |s| &s.accuracy,
        |s| &mut s.accuracy,
    ),
    stat(
        "{}_object_accuracy",
        Format::Fixed(4),
        Domain::Fraction,
        "{} fraction of its answered ticks on the true object",
        true,
        |s| &s.object_accuracy,
        |s| &mut s.object_accuracy,
    ),
    stat(
        "{}_time_to_stable_s",
        Format::Fixed(3),
        Domain::AmountOrNone,
        "{} time to its final stable correct answer (trials that have one), s",
        true,
        |s| &s.time_to_stable_s,
        |s| &mut s.time_to_stable_s,
    ),
    stat(
        "{}_coverage",
        Format::Fixed(4),
        Domain::Fraction,
        "{} fraction of ticks with an answer",
        false,
        |s| &s.coverage,
        |s| &mut s.coverage,
    ),
    stat(
        "{}_late_accuracy",
        Format::Fixed(4),
        Domain::Fraction,
        "{} accuracy over the second half of each trial's ticks",
        false,
        |s| &s.late_accuracy,
        |s| &mut s.late_accuracy,
    ),
    stat(
        "{}_late_object_accuracy",
        Format::Fixed(4),
        Domain::Fraction,
        "{} object accuracy over the second half of each trial's ticks",
        false,
        |s| &s.late_object_accuracy,
        |s| &mut s.late_object_accuracy,
    ),
    stat(
        "assist_follows_{}",
        Format::Fixed(4),
        Domain::Fraction,
        "of the assisted ticks, the fraction towards the {} recogniser's confident answer",
        false,
        |s| &s.assist_follows,
        |s| &mut s.assist_follows,
    ),
    stat(
        "{}_switch_time_s",
        Format::Fixed(3),
        Domain::AmountOrNone,
        "after a change of mind, time to the {} recogniser's first answer on the new target's \
         object (trials where it came), s",
        false,
        |s| &s.switch_time_s,
        |s| &mut s.switch_time_s,
    ),
];

/// The recognisers the first results files had columns for.
const FIRST_RECOGNIZERS: [RecognizerKind; 2] = [RecognizerKind::Hmm, RecognizerKind::MaxProjection];

/// The columns of `kinds` x `stats` (kinds outer), each stat by its index in [`STATS`].
fn recognizer_columns(kinds: &[RecognizerKind], stats: &[usize]) -> Vec<Column<TrialRecord>> {
    let mut columns = Vec::new();
    for &kind in kinds {
        for &s in stats {
            let st = &STATS[s];
            let (get, get_mut) = (st.get, st.get_mut);
            let i = kind.index();
            let mut column = Column::new(
                st.column_name(kind),
                st.format,
                st.domain,
                st.meaning.replace("{}", kind.adjective()),
                move |r: &TrialRecord| get(&r.recognizers[i]),
                move |r: &mut TrialRecord| get_mut(&mut r.recognizers[i]),
            );
            column.recognizer = Some(kind);
            if !(st.first && FIRST_RECOGNIZERS.contains(&kind)) {
                column = column.later();
            }
            columns.push(column);
        }
    }
    columns
}

/// `Column::new` for a field of [`TrialRecord`]: `col!("name", field, format, domain,
/// "meaning")`.
macro_rules! col {
    ($($column:tt)*) => { field_column!(TrialRecord, $($column)*) };
}

fn build_trial_table() -> Table<TrialRecord> {
    use Domain::{Amount, AmountOrNone, Count, Flag, Fraction, Label};
    use Format::{Fixed, Shortest};
    use RecognizerKind::{Goal, Hmm, MaxProjection};
    const FLUCTUATIONS: usize = 0;
    const ACCURACY: usize = 1;
    const OBJECT_ACCURACY: usize = 2;
    const TIME_TO_STABLE: usize = 3;
    const COVERAGE: usize = 4;
    const LATE_ACCURACY: usize = 5;
    const LATE_OBJECT_ACCURACY: usize = 6;
    const ASSIST_FOLLOWS: usize = 7;
    const SWITCH_TIME: usize = 8;
    let first = [Hmm, MaxProjection];
    let mut c = vec![
        col!(
            "trial_id",
            trial_id,
            Shortest,
            Label,
            "position in the plan"
        )
        .expecting("a trial id"),
        col!("scene", scene, Shortest, Label, "scene name"),
        col!("subject", subject, Shortest, Label, "subject id"),
        col!("skill", skill, Shortest, Label, "the person's skill"),
        col!("target", target, Shortest, Label, "true target label"),
        col!("mode", mode, Shortest, Label, "mode"),
        col!(
            "repetition",
            repetition,
            Shortest,
            Label,
            "repetition from 0"
        )
        .expecting("a repetition number"),
        col!("seed", seed, Shortest, Label, "the trial's seed"),
        col!(
            "success",
            success,
            Shortest,
            Flag,
            "the task criterion was met"
        ),
        col!(
            "completion_time_s",
            completion_time_s,
            Fixed(3),
            Amount,
            "mean completion time, timeouts counted at the timeout, s"
        ),
        col!(
            "master_path_m",
            master_path_m,
            Fixed(6),
            Amount,
            "stylus path length per trial, m"
        ),
        col!(
            "master_rotation_rad",
            master_rotation_rad,
            Fixed(6),
            Amount,
            "stylus rotation travelled while clutched, rad"
        )
        .later(),
        col!(
            "slave_path_m",
            slave_path_m,
            Fixed(6),
            Amount,
            "tool path length per trial, m"
        ),
        col!(
            "slave_rotation_rad",
            slave_rotation_rad,
            Fixed(6),
            Amount,
            "tool rotation travelled, rad"
        )
        .later(),
        col!(
            "clutches",
            clutches,
            Shortest,
            Count,
            "clutch openings per trial"
        ),
    ];
    c.extend(recognizer_columns(&first, &[FLUCTUATIONS]));
    c.extend(recognizer_columns(&first, &[ACCURACY, OBJECT_ACCURACY]));
    c.extend(recognizer_columns(&first, &[TIME_TO_STABLE]));
    c.extend([
        col!(
            "final_position_error_m",
            final_position_error_m,
            Fixed(6),
            Amount,
            "final distance to the target, m"
        ),
        col!(
            "final_orientation_error_rad",
            final_orientation_error_rad,
            Fixed(6),
            Amount,
            "final angle to the target's orientation, rad"
        )
        .later(),
        col!(
            "contact_ticks",
            contact_ticks,
            Shortest,
            Count,
            "ticks with the arm touching an object or the table"
        ),
        col!(
            "max_object_displacement_m",
            max_object_displacement_m,
            Fixed(6),
            Amount,
            "largest displacement of any object from where it started, m"
        )
        .later(),
        col!(
            "objects_knocked",
            objects_knocked,
            Shortest,
            Count,
            "objects moved more than 5 mm per trial"
        ),
        col!(
            "target_object_displacement_m",
            target_object_displacement_m,
            Fixed(6),
            Amount,
            "how far the true target's object moved from where it started, m"
        )
        .later(),
    ]);
    c.extend(recognizer_columns(&first, &[COVERAGE]));
    c.extend(recognizer_columns(
        &first,
        &[LATE_ACCURACY, LATE_OBJECT_ACCURACY],
    ));
    c.push(
        col!(
            "assisted_fraction",
            assisted_fraction,
            Fixed(4),
            Fraction,
            "fraction of the ticks on which assistance acted"
        )
        .later(),
    );
    c.extend(recognizer_columns(&first, &[ASSIST_FOLLOWS]));
    c.extend(recognizer_columns(
        &[Goal],
        &[
            FLUCTUATIONS,
            ACCURACY,
            OBJECT_ACCURACY,
            TIME_TO_STABLE,
            COVERAGE,
            LATE_ACCURACY,
            LATE_OBJECT_ACCURACY,
            ASSIST_FOLLOWS,
        ],
    ));
    c.extend([
        col!(
            "first_target",
            first_target,
            Shortest,
            Label,
            "in a trial with a change of mind, the target the person headed for first"
        )
        .later(),
        col!(
            "change_at_s",
            change_at_s,
            Fixed(3),
            AmountOrNone,
            "when the person changed their mind, s"
        )
        .later(),
    ]);
    c.extend(recognizer_columns(
        &[Hmm, MaxProjection, Goal],
        &[SWITCH_TIME],
    ));
    // A recogniser added later: all its columns, in STATS order, after everything above.
    let all: Vec<usize> = (0..STATS.len()).collect();
    for kind in RecognizerKind::ALL {
        if ![Hmm, MaxProjection, Goal].contains(&kind) {
            c.extend(recognizer_columns(&[kind], &all));
        }
    }
    Table::new(c)
}

static TRIAL_TABLE: LazyLock<Table<TrialRecord>> = LazyLock::new(build_trial_table);

/// `trials.csv`'s columns.
pub fn trial_table() -> &'static Table<TrialRecord> {
    &TRIAL_TABLE
}
