//! What can go wrong drawing the figures.

use std::path::PathBuf;

use plotters::drawing::DrawingAreaErrorKind;

use crate::report::ReportError;

/// Why a figure, or every figure, could not be drawn.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The results could not be read.
    #[error(transparent)]
    Results(#[from] ReportError),
    /// The bundled font could not be registered.
    #[error("the bundled font assets/fonts/DejaVuSans.ttf could not be read")]
    Font,
    /// The plotting backend failed while drawing one of a figure's files.
    #[error("drawing {file}: {message}")]
    Backend {
        /// The file being drawn (`completion-time.svg`).
        file: String,
        /// The backend's message.
        message: String,
    },
    /// The PNG encoder failed.
    #[error("encoding {file}: {message}")]
    Encode {
        /// The file being encoded (`completion-time.png`).
        file: String,
        /// The encoder's message.
        message: String,
    },
    /// A trial asked for is not in `trials.csv`.
    #[error("trial {id} is not in {} (its trial ids run from {first} to {last})", trials.display())]
    UnknownTrial {
        /// The trial id asked for.
        id: u64,
        /// `trials.csv`.
        trials: PathBuf,
        /// The first trial id there is.
        first: u64,
        /// The last trial id there is.
        last: u64,
    },
    /// A trial's true target is not among its scene's targets in the manifest.
    #[error(
        "trial {trial}: target `{label}` is not among the manifest's targets of scene `{scene}`"
    )]
    UnknownTarget {
        /// The trial.
        trial: u64,
        /// Its scene.
        scene: String,
        /// The target.
        label: String,
    },
    /// A recogniser's answer in `ticks.csv` is not among the scene's targets in the manifest.
    #[error(
        "{}: trial {trial} tick {tick}: answer `{label}` is not among the manifest's targets of \
         scene `{scene}`",
        ticks.display()
    )]
    UnknownAnswer {
        /// `ticks.csv`.
        ticks: PathBuf,
        /// The trial.
        trial: u64,
        /// The tick.
        tick: u64,
        /// Its scene.
        scene: String,
        /// The answer.
        label: String,
    },
    /// A trial whose recognition timeline was asked for has no ticks.
    #[error("{}: trial {trial} has no ticks", ticks.display())]
    NoTicks {
        /// `ticks.csv`.
        ticks: PathBuf,
        /// The trial.
        trial: u64,
    },
    /// The accuracy figure was asked for zero time bins.
    #[error("the accuracy curve needs at least one time bin")]
    NoTimeBins,
    /// No trial has ticks to take the accuracy curve from.
    #[error("no trial has ticks: no accuracy curve")]
    NoAccuracyData,
    /// The results hold no trials to take tool paths from.
    #[error("no trials: no tool paths")]
    NoTrials,
    /// No trial matches the tool-path figure's selection.
    #[error("no trials of subject `{subject}` towards `{target}` in scene `{scene}`")]
    NoPathTrials {
        /// The subject.
        subject: String,
        /// The target.
        target: String,
        /// The scene.
        scene: String,
    },
    /// The selected trials have no finite tool positions.
    #[error("the trials of subject `{subject}` towards `{target}` have no tool positions")]
    NoToolPositions {
        /// The subject.
        subject: String,
        /// The target.
        target: String,
    },
}

/// A plotters backend's failure while a figure draws itself, before it is known which file
/// was being drawn (see [`PlotError::Backend`]).
#[derive(Debug)]
pub(crate) struct DrawError(pub(crate) String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for DrawError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        Self(e.to_string())
    }
}
