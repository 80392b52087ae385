//! The library's file reading for studies: every file a study names is read here, and every
//! error names the file.

use std::path::{Path, PathBuf};

/// A file could not be read, or what it holds is not valid.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FileError {
    /// The file could not be read.
    #[error("reading the {what} {}", path.display())]
    Read {
        /// What the file is (`scene`, `subject`, ...).
        what: &'static str,
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The file was read but what it holds is not valid.
    #[error("in the {what} {}", path.display())]
    Invalid {
        /// What the file is.
        what: &'static str,
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

impl FileError {
    /// An error in what `path` holds.
    pub fn invalid(
        what: &'static str,
        path: &Path,
        source: impl Into<Box<dyn std::error::Error + Send + Sync>>,
    ) -> Self {
        FileError::Invalid {
            what,
            path: path.to_path_buf(),
            source: source.into(),
        }
    }
}

/// The text of `path`, a `what` file.
pub fn read_text(path: &Path, what: &'static str) -> Result<String, FileError> {
    std::fs::read_to_string(path).map_err(|source| FileError::Read {
        what,
        path: path.to_path_buf(),
        source,
    })
}

/// `name` relative to the folder of the file `from` (as study and scene files name others).
pub fn relative_to(from: &Path, name: &str) -> PathBuf {
    from.parent().unwrap_or(Path::new(".")).join(name)
}
