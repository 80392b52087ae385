//! `scores.csv` (only when a study asks for it): one row per tick, recogniser and target, long
//! form, [`ScoreRecord`], and its columns.

use std::sync::LazyLock;

use super::{Column, Domain, Format, Table};
use crate::intent::RecognizerKind;

/// One recogniser's score of one target on one tick (the `scores.csv` row).
#[derive(Debug, Clone, PartialEq)]
pub struct ScoreRecord {
    /// The trial.
    pub trial_id: u64,
    /// Tick number from 0.
    pub tick: u64,
    /// The recogniser.
    pub recognizer: RecognizerKind,
    /// The target's label.
    pub target: String,
    /// Its score: the HMM's and goal inference's posterior probability; maximum projection's
    /// translation cosine + rotation cosine (all 0 on a tick it does not answer).
    pub score: f64,
}

macro_rules! col {
    ($($column:tt)*) => { field_column!(ScoreRecord, $($column)*) };
}

static SCORE_TABLE: LazyLock<Table<ScoreRecord>> = LazyLock::new(|| {
    use Domain::Label;
    use Format::{Fixed, Shortest};
    Table::new(vec![
        col!("trial_id", trial_id, Shortest, Label, "the trial").expecting("a trial id"),
        col!("tick", tick, Shortest, Label, "tick number from 0").expecting("a tick number"),
        col!("recognizer", recognizer, Shortest, Label, "the recogniser"),
        col!("target", target, Shortest, Label, "the target's label"),
        col!(
            "score",
            score,
            Fixed(6),
            Label,
            "the recogniser's score of the target"
        ),
    ])
});

/// `scores.csv`'s columns.
pub fn score_table() -> &'static Table<ScoreRecord> {
    &SCORE_TABLE
}
