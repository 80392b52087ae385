//! Figures, statistics, the markdown report and the regression check, from a results folder
//! alone (`manifest.json`, `trials.csv`, `ticks.csv`): nothing here runs a simulation.

pub mod check;
pub mod markdown;
pub mod plot;
pub mod results;
pub mod stats;

use std::path::PathBuf;

pub use crate::study::schema::{RecognizerStats, TickRecord, TrialRecord};
pub use results::{Manifest, Results};

/// What can go wrong reading results, and what a table or check finds missing in them.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file could not be read.
    #[error("{}: {cause}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause (shown in the message, so not chained again).
        cause: std::io::Error,
    },
    /// The manifest is malformed or disagrees with the CSVs.
    #[error("{}: {message}", path.display())]
    Manifest {
        /// The manifest.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A CSV lacks columns the reader needs.
    #[error("{}: missing column(s) {columns}", path.display())]
    MissingColumns {
        /// The file.
        path: PathBuf,
        /// The missing columns, comma-separated.
        columns: String,
    },
    /// A field could not be read.
    #[error("{}{}: {}{message}", path.display(), if *line > 0 { format!(":{line}") } else { String::new() }, if column.is_empty() { String::new() } else { format!("column `{column}`: ") })]
    Field {
        /// The file.
        path: PathBuf,
        /// The 1-based line (0: the file as a whole).
        line: u64,
        /// The column (empty: the row).
        column: String,
        /// What is wrong.
        message: String,
    },
    /// A file holds no rows.
    #[error("{}: holds no trials", path.display())]
    Empty {
        /// The file.
        path: PathBuf,
    },
    /// The results do not hold what a figure, table or check needs.
    #[error("{0}")]
    Insufficient(String),
    /// A baseline file is malformed.
    #[error(transparent)]
    Baseline(crate::toml_error::TomlError),
}
