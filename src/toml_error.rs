//! Where in a TOML file something is wrong: the one error scene, subject, study and baseline
//! files give, located by line (and column or field) in their text.

use std::fmt;
use std::path::PathBuf;

/// A TOML file's error: where it is (file, line, column or field) and what is wrong.
///
/// Shown as `line 3, field `task.timeout_s`: ...` (or `line 3, column 7: ...` for what the TOML
/// parser refuses); with a file, as `b.toml:3: ...`. Scene, subject and study text is parsed
/// without its file (the loader's error names it); baselines are parsed with theirs.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct TomlError {
    /// The file, when the text was parsed with it.
    pub file: Option<PathBuf>,
    /// 1-based line (0 where the error is about the file as a whole's values, not one line).
    pub line: usize,
    /// 1-based column, for what the TOML parser refused.
    pub column: Option<usize>,
    /// The field, as a path (`objects[2].radius`, `task.timeout_s`), for a value out of range.
    pub field: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for TomlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.file {
            Some(file) => write!(f, "{}:{}", file.display(), self.line)?,
            None => write!(f, "line {}", self.line)?,
        }
        if let Some(column) = self.column {
            write!(f, ", column {column}")?;
        }
        if let Some(field) = &self.field {
            write!(f, ", field `{field}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl TomlError {
    /// What the TOML parser (or serde, for an unknown key or a wrong type) refused in `text`.
    pub fn parse(text: &str, e: &toml::de::Error) -> Self {
        let (line, column) = line_column(text, e.span().map_or(0, |s| s.start));
        Self {
            file: None,
            line,
            column: Some(column),
            field: None,
            message: e.message().trim().to_string(),
        }
    }

    /// A value out of range: `field` on `line`.
    pub fn invalid(line: usize, field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            file: None,
            line,
            column: None,
            field: Some(field.into()),
            message: message.into(),
        }
    }

    /// Something wrong on `line` that is not one field's.
    pub fn at_line(line: usize, message: impl Into<String>) -> Self {
        Self {
            file: None,
            line,
            column: None,
            field: None,
            message: message.into(),
        }
    }

    /// The same error, located in `file`.
    pub fn in_file(self, file: impl Into<PathBuf>) -> Self {
        Self {
            file: Some(file.into()),
            ..self
        }
    }
}

/// A name that is not one of the names a value may have (a mode, a skill, a recogniser).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} `{given}` ({known})")]
pub struct UnknownName {
    /// What the name is for (`mode`, `skill`, `recogniser`).
    pub what: &'static str,
    /// The name given.
    pub given: String,
    /// The names it may have, as shown.
    pub known: &'static str,
}

impl UnknownName {
    /// The one of `all` whose `name` is `given`, else the error naming `what` it is for and
    /// the names it may have (`known`).
    pub fn find<T: Copy>(
        all: &[T],
        name: impl Fn(T) -> &'static str,
        given: &str,
        what: &'static str,
        known: &'static str,
    ) -> Result<T, Self> {
        all.iter()
            .copied()
            .find(|x| name(*x) == given)
            .ok_or_else(|| Self {
                what,
                given: given.to_string(),
                known,
            })
    }
}

/// 1-based line and column of a byte offset in `text`.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text.as_bytes()[..offset.min(text.len())];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let column = before.len()
        - before
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |p| p + 1)
        + 1;
    (line, column)
}

/// 1-based line of a byte offset in `text`.
pub fn line_of(text: &str, offset: usize) -> usize {
    line_column(text, offset).0
}

/// The line of a dotted field in the TOML text: of its value if the file sets it, else of the
/// innermost section the file has on the path, else 1.
pub fn field_line(text: &str, field: &str) -> usize {
    use toml::de::{DeTable, DeValue};
    let Ok(root) = DeTable::parse(text) else {
        return 1;
    };
    let mut table: &DeTable = root.get_ref();
    let mut offset = None;
    for part in field.split('.') {
        let Some((key, value)) = table.iter().find(|(k, _)| k.get_ref().as_ref() == part) else {
            break;
        };
        match value.get_ref() {
            DeValue::Table(inner) => {
                offset = Some(key.span().start);
                table = inner;
            }
            _ => {
                offset = Some(value.span().start);
                break;
            }
        }
    }
    offset.map_or(1, |o| line_of(text, o))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_columns_are_one_based() {
        let text = "a = 1\nbc = 2\n";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 6), (2, 1));
        assert_eq!(line_column(text, 8), (2, 3));
        assert_eq!(line_column(text, 1000), (3, 1));
    }

    #[test]
    fn shown_with_its_place() {
        let e = TomlError::invalid(3, "task.timeout_s", "must be above zero");
        assert_eq!(
            e.to_string(),
            "line 3, field `task.timeout_s`: must be above zero"
        );
        let e = TomlError::at_line(2, "unknown metric").in_file("b.toml");
        assert_eq!(e.to_string(), "b.toml:2: unknown metric");
        let parsed = toml::from_str::<toml::Table>("a = 1\nb = \n").unwrap_err();
        let e = TomlError::parse("a = 1\nb = \n", &parsed);
        assert!(e.to_string().starts_with("line 2, column "), "{e}");
    }
}
