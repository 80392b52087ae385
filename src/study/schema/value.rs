//! A results column's value: how it is written and read back.

use std::io::{self, Write};

use crate::intent::RecognizerKind;
use crate::operator::subject::Skill;
use crate::study::Mode;

/// How a number is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// The shortest decimal that reads back as the same number (`{}`); also integers, flags
    /// (`0`, `1`) and text as they are.
    Shortest,
    /// This many decimals (`{:.n}`); for a list, each element.
    Fixed(usize),
}

/// Why a column's text is not a value of its field: what is wrong, as shown.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct BadValue(pub String);

/// A field of a record that a column writes and reads.
pub trait Value {
    /// Writes it in `format`.
    fn write(&self, format: Format, out: &mut dyn Write) -> io::Result<()>;
    /// Reads it from `text`; the error says what is wrong.
    fn parse(&mut self, text: &str) -> Result<(), BadValue>;
    /// Its value as a number, if it is one (flags as 0 or 1).
    fn as_f64(&self) -> Option<f64>;
    /// Its text, if it is a label.
    fn as_text(&self) -> Option<&str> {
        None
    }
}

impl Value for f64 {
    fn write(&self, format: Format, out: &mut dyn Write) -> io::Result<()> {
        match format {
            Format::Shortest => write!(out, "{self}"),
            Format::Fixed(n) => write!(out, "{self:.n$}"),
        }
    }
    fn parse(&mut self, text: &str) -> Result<(), BadValue> {
        *self = parse_as(text, "a number")?;
        Ok(())
    }
    fn as_f64(&self) -> Option<f64> {
        Some(*self)
    }
}

/// `text` (trimmed) as a `T`, or what it is not (`a number`).
fn parse_as<T: std::str::FromStr>(text: &str, what: &str) -> Result<T, BadValue> {
    let text = text.trim();
    text.parse()
        .map_err(|_| BadValue(format!("`{text}` is not {what}")))
}

macro_rules! count_value {
    ($t:ty) => {
        impl Value for $t {
            fn write(&self, _: Format, out: &mut dyn Write) -> io::Result<()> {
                write!(out, "{self}")
            }
            fn parse(&mut self, text: &str) -> Result<(), BadValue> {
                *self = parse_as(text, "a count")?;
                Ok(())
            }
            fn as_f64(&self) -> Option<f64> {
                Some(*self as f64)
            }
        }
    };
}
count_value!(u32);
count_value!(u64);

impl Value for bool {
    fn write(&self, _: Format, out: &mut dyn Write) -> io::Result<()> {
        out.write_all(if *self { b"1" } else { b"0" })
    }
    fn parse(&mut self, text: &str) -> Result<(), BadValue> {
        *self = match text.trim() {
            "0" => false,
            "1" => true,
            other => return Err(BadValue(format!("`{other}` is not 0 or 1"))),
        };
        Ok(())
    }
    fn as_f64(&self) -> Option<f64> {
        Some(f64::from(u8::from(*self)))
    }
}

impl Value for String {
    fn write(&self, _: Format, out: &mut dyn Write) -> io::Result<()> {
        out.write_all(self.as_bytes())
    }
    fn parse(&mut self, text: &str) -> Result<(), BadValue> {
        self.clear();
        self.push_str(text);
        Ok(())
    }
    fn as_f64(&self) -> Option<f64> {
        None
    }
    fn as_text(&self) -> Option<&str> {
        Some(self)
    }
}

/// A list of numbers, `;`-separated (empty: none).
impl Value for Vec<f64> {
    fn write(&self, format: Format, out: &mut dyn Write) -> io::Result<()> {
        for (i, v) in self.iter().enumerate() {
            if i > 0 {
                out.write_all(b";")?;
            }
            v.write(format, out)?;
        }
        Ok(())
    }
    fn parse(&mut self, text: &str) -> Result<(), BadValue> {
        self.clear();
        if text.trim().is_empty() {
            return Ok(());
        }
        for part in text.split(';') {
            let mut v = 0.0;
            v.parse(part)?;
            self.push(v);
        }
        Ok(())
    }
    fn as_f64(&self) -> Option<f64> {
        None
    }
}

macro_rules! named_value {
    ($t:ty) => {
        impl Value for $t {
            fn write(&self, _: Format, out: &mut dyn Write) -> io::Result<()> {
                out.write_all(self.name().as_bytes())
            }
            fn parse(&mut self, text: &str) -> Result<(), BadValue> {
                *self = text
                    .trim()
                    .parse()
                    .map_err(|e: crate::toml_error::UnknownName| BadValue(e.to_string()))?;
                Ok(())
            }
            fn as_f64(&self) -> Option<f64> {
                None
            }
            fn as_text(&self) -> Option<&str> {
                Some(self.name())
            }
        }
    };
}
named_value!(Mode);
named_value!(Skill);
named_value!(RecognizerKind);
