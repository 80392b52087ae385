//! The library's file reading for studies: every file a study names is read here, and every
//! error names the file.

use std::path::{Path, PathBuf};

/// A file could not be read.
#[derive(Debug, thiserror::Error)]
#[error("reading the {what} {}", path.display())]
pub struct FileError {
    /// What the file is (`shard manifest`, ...).
    pub what: &'static str,
    /// The file.
    pub path: PathBuf,
    /// Why.
    #[source]
    pub source: std::io::Error,
}

/// What went wrong with one file a study names: reading it, or what it holds.
#[derive(Debug, thiserror::Error)]
pub enum FileProblem<E: std::error::Error + 'static> {
    /// It could not be read.
    #[error(transparent)]
    Read(std::io::Error),
    /// What it holds is not valid.
    #[error(transparent)]
    Invalid(E),
}

impl<E: std::error::Error + 'static> FileProblem<E> {
    /// How an error about the file begins: `reading` it, or `in` it.
    pub(crate) fn verb(&self) -> &'static str {
        match self {
            FileProblem::Read(_) => "reading",
            FileProblem::Invalid(_) => "in",
        }
    }
}

/// The text of `path`, or why it could not be read.
pub(crate) fn read<E: std::error::Error + 'static>(path: &Path) -> Result<String, FileProblem<E>> {
    std::fs::read_to_string(path).map_err(FileProblem::Read)
}

/// The text of `path`, a `what` file.
pub fn read_text(path: &Path, what: &'static str) -> Result<String, FileError> {
    std::fs::read_to_string(path).map_err(|source| FileError {
        what,
        path: path.to_path_buf(),
        source,
    })
}

/// `name` relative to the folder of the file `from` (as study and scene files name others).
pub fn relative_to(from: &Path, name: &str) -> PathBuf {
    from.parent().unwrap_or(Path::new(".")).join(name)
}
