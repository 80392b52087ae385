//! Line-oriented text input shared by the CSV and USF readers.

use super::{Location, StreamError};

/// One line of text.
#[derive(Debug, Clone, Copy)]
pub(super) struct Line<'a> {
    /// The line number, from 1.
    pub number: usize,
    /// The text without its line ending.
    pub text: &'a str,
    /// Whether the line ends with a newline (only the last line may not).
    pub terminated: bool,
}

/// The input's lines; a UTF-8 byte-order mark is dropped, `\r\n` endings are accepted, and
/// blank lines are skipped.
pub(super) fn lines(bytes: &[u8]) -> impl Iterator<Item = Result<Line<'_>, StreamError>> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let mut parts = bytes.split(|&b| b == b'\n').enumerate().peekable();
    std::iter::from_fn(move || loop {
        let (i, raw) = parts.next()?;
        let is_last = parts.peek().is_none();
        if is_last && raw.is_empty() {
            // The empty remainder after a final newline.
            return None;
        }
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        let number = i + 1;
        let text = match std::str::from_utf8(raw) {
            Ok(t) => t,
            Err(_) => return Some(Err(StreamError::NotText { line: number })),
        };
        if text.trim().is_empty() {
            continue;
        }
        return Some(Ok(Line {
            number,
            text,
            terminated: !is_last,
        }));
    })
}

/// Parses a finite number from a field.
#[inline]
pub(super) fn number(line: usize, field: &str, text: &str) -> Result<f64, StreamError> {
    let t = text.trim();
    let value: f64 = t.parse().map_err(|_| StreamError::NotANumber {
        at: Location::Line(line),
        field: field.to_string(),
        text: t.to_string(),
    })?;
    if !value.is_finite() {
        return Err(StreamError::NonFinite {
            at: Location::Line(line),
            field: field.to_string(),
            value,
        });
    }
    Ok(value)
}

/// The first of `lines`, the header: [`StreamError::Empty`] if there is none.
pub(super) fn header<'a>(
    lines: &mut impl Iterator<Item = Result<Line<'a>, StreamError>>,
) -> Result<Line<'a>, StreamError> {
    lines
        .next()
        .unwrap_or(Err(StreamError::Empty { header_only: false }))
}

/// The [`StreamError::UnknownHeader`] of a `header` that is not the `expected` one.
pub(super) fn unknown_header(expected: String, header: &Line) -> StreamError {
    StreamError::UnknownHeader {
        expected,
        found: header.text.trim().into(),
    }
}

/// Splits a comma-separated header line into trimmed names.
pub(super) fn header_fields(text: &str) -> Vec<String> {
    text.split(',').map(|f| f.trim().to_string()).collect()
}
