//! The results files' columns, each defined once: its name, its type, how it is written, what
//! it means, the values it may hold, and whether files written before it existed lack it. The
//! header, the writer, the reader, the baseline check's metrics and the report all come from
//! these tables ([`trial_table`], [`tick_table`], [`score_table`]).
//!
//! To add a column: add the field to its record and one entry to its table, at the end of the
//! file's columns, with [`Presence::Later`] so that older results still load. A new recogniser
//! ([`RecognizerKind`]) gets its trial and tick columns appended by the tables themselves.

/// `Column::new` for a plain field of a record:
/// `field_column!(Record, "name", field, format, domain, "meaning")`.
macro_rules! field_column {
    ($record:ty, $name:literal, $field:ident, $format:expr, $domain:expr, $meaning:literal) => {
        Column::new(
            $name,
            $format,
            $domain,
            $meaning,
            |r: &$record| &r.$field,
            |r: &mut $record| &mut r.$field,
        )
    };
}

mod scores;
mod ticks;
mod trials;
mod value;

use std::collections::HashMap;
use std::io::{self, Write};

pub use scores::{score_table, ScoreRecord};
pub use ticks::{tick_read_columns, tick_table, TickAnswer, TickRecord, TICK_READ};
pub use trials::{trial_table, RecognizerStat, RecognizerStats, TrialRecord, STATS};
pub use value::{BadValue, Format, Value};

use crate::intent::RecognizerKind;

/// Whether a column is in every results file the program has written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Presence {
    /// In every file: a file without it is refused.
    Required,
    /// Added later: a file without it reads as the field's value when absent (NaN, 0, empty).
    Later,
}

/// The values a column may hold; the reader refuses others, and the baseline check takes a
/// numeric column's range from it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Domain {
    /// An identifier, a label or free text: not a measurement.
    Label,
    /// A finite non-negative amount (a time, a length, an angle).
    Amount,
    /// NaN (none) or a finite non-negative amount.
    AmountOrNone,
    /// NaN (none) or a fraction in [0, 1].
    Fraction,
    /// A non-negative count.
    Count,
    /// A yes/no (`0`, `1`).
    Flag,
}

impl Domain {
    /// The smallest and largest value a measurement of this domain can take (`None` for
    /// labels).
    pub fn range(self) -> Option<(f64, f64)> {
        match self {
            Domain::Label => None,
            Domain::Fraction | Domain::Flag => Some((0.0, 1.0)),
            Domain::Amount | Domain::AmountOrNone | Domain::Count => Some((0.0, f64::INFINITY)),
        }
    }

    /// Why `v` is not of this domain (`None`: it is).
    fn refuses(self, v: f64) -> Option<String> {
        match self {
            Domain::Amount if !(v.is_finite() && v >= 0.0) => {
                Some(format!("`{v}` is not a finite non-negative number"))
            }
            Domain::AmountOrNone if !(v.is_nan() || (v.is_finite() && v >= 0.0)) => {
                Some(format!("`{v}` is neither NaN nor a time"))
            }
            Domain::Fraction if !(v.is_nan() || (0.0..=1.0).contains(&v)) => Some(format!(
                "`{v}` is neither NaN nor a fraction between 0 and 1"
            )),
            _ => None,
        }
    }
}

type Get<R> = Box<dyn (Fn(&R) -> &dyn Value) + Send + Sync>;
type GetMut<R> = Box<dyn (Fn(&mut R) -> &mut dyn Value) + Send + Sync>;

/// One column of a results file of records `R`.
pub struct Column<R> {
    /// Its header name.
    pub name: String,
    /// How its values are written.
    pub format: Format,
    /// What it means (with its unit).
    pub meaning: String,
    /// The values it may hold.
    pub domain: Domain,
    /// Whether every file has it.
    pub presence: Presence,
    /// The recogniser whose column it is, if any.
    pub recognizer: Option<RecognizerKind>,
    /// What a malformed value should have been (`a trial id`), for the reader's message;
    /// `None`: the value type's own.
    pub expected: Option<&'static str>,
    get: Get<R>,
    get_mut: GetMut<R>,
}

impl<R> Column<R> {
    /// A column of the field `get` and `get_mut` reach.
    pub fn new(
        name: impl Into<String>,
        format: Format,
        domain: Domain,
        meaning: impl Into<String>,
        get: impl (Fn(&R) -> &dyn Value) + Send + Sync + 'static,
        get_mut: impl (Fn(&mut R) -> &mut dyn Value) + Send + Sync + 'static,
    ) -> Self {
        Column {
            name: name.into(),
            format,
            meaning: meaning.into(),
            domain,
            presence: Presence::Required,
            recognizer: None,
            expected: None,
            get: Box::new(get),
            get_mut: Box::new(get_mut),
        }
    }

    /// The same column, added after the first results were written.
    pub fn later(mut self) -> Self {
        self.presence = Presence::Later;
        self
    }

    /// The same column, whose malformed values the reader calls not `what`.
    pub fn expecting(mut self, what: &'static str) -> Self {
        self.expected = Some(what);
        self
    }

    /// Its value in `record`.
    pub fn value<'r>(&self, record: &'r R) -> &'r dyn Value {
        (self.get)(record)
    }

    /// Its value in `record`, to set.
    pub fn value_mut<'r>(&self, record: &'r mut R) -> &'r mut dyn Value {
        (self.get_mut)(record)
    }

    /// Parses `text` into `record`'s field, checking its domain; the error is the message.
    pub fn parse_into(&self, record: &mut R, text: &str) -> Result<(), BadValue> {
        let field = (self.get_mut)(record);
        field.parse(text).map_err(|own| match self.expected {
            Some(what) => BadValue(format!("`{}` is not {what}", text.trim())),
            None => own,
        })?;
        match field.as_f64().and_then(|v| self.domain.refuses(v)) {
            Some(message) => Err(BadValue(message)),
            None => Ok(()),
        }
    }
}

/// The columns of one results file, in file order.
pub struct Table<R> {
    columns: Vec<Column<R>>,
}

impl<R> Table<R> {
    /// A table of these columns.
    pub fn new(columns: Vec<Column<R>>) -> Self {
        Table { columns }
    }

    /// The columns, in file order.
    pub fn columns(&self) -> &[Column<R>] {
        &self.columns
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&Column<R>> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// The header line (without its newline).
    pub fn header(&self) -> String {
        let names: Vec<&str> = self.columns.iter().map(|c| c.name.as_str()).collect();
        names.join(",")
    }

    /// Writes `record` as one CSV row, newline included.
    pub fn write_row(&self, record: &R, out: &mut dyn Write) -> io::Result<()> {
        for (i, c) in self.columns.iter().enumerate() {
            if i > 0 {
                out.write_all(b",")?;
            }
            c.value(record).write(c.format, out)?;
        }
        out.write_all(b"\n")
    }

    /// Reads rows whose header is `header`: every column of the table the header has (only
    /// those named in `only`, if given). A required column the header lacks is an error naming
    /// every such column.
    pub fn reader(
        &self,
        header: &[&str],
        only: Option<&[String]>,
    ) -> Result<RowReader<'_, R>, MissingColumns> {
        let index: HashMap<&str, usize> = header.iter().enumerate().map(|(i, h)| (*h, i)).collect();
        let wanted = |c: &Column<R>| only.is_none_or(|o| o.contains(&c.name));
        let missing: Vec<String> = self
            .columns
            .iter()
            .filter(|c| wanted(c) && c.presence == Presence::Required)
            .filter(|c| !index.contains_key(c.name.as_str()))
            .map(|c| c.name.clone())
            .collect();
        if !missing.is_empty() {
            return Err(MissingColumns(missing));
        }
        let fields = self
            .columns
            .iter()
            .filter(|c| wanted(c))
            .filter_map(|c| index.get(c.name.as_str()).map(|&i| (c, i)))
            .collect();
        let absent = self
            .columns
            .iter()
            .filter(|c| !index.contains_key(c.name.as_str()))
            .map(|c| c.name.as_str())
            .collect();
        Ok(RowReader { fields, absent })
    }
}

/// A file's header lacks required columns (named, in table order).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MissingColumns(pub Vec<String>);

/// A malformed field of a row: the column and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldError {
    /// The column's name.
    pub column: String,
    /// What is wrong.
    pub message: String,
}

/// Parses rows of one file into records, through the table's columns found in its header.
pub struct RowReader<'t, R> {
    fields: Vec<(&'t Column<R>, usize)>,
    absent: Vec<&'t str>,
}

impl<R> RowReader<'_, R> {
    /// Whether the file has the column called `name`.
    pub fn has(&self, name: &str) -> bool {
        !self.absent.contains(&name)
    }

    /// Reads the column called `name` of one row into `record` (nothing if the file lacks it or
    /// the reader was not asked for it).
    pub fn read_one<'a>(
        &self,
        name: &str,
        row: impl Fn(usize) -> Option<&'a str>,
        record: &mut R,
    ) -> Result<(), FieldError> {
        match self.fields.iter().find(|(c, _)| c.name == name) {
            Some((column, i)) => read_field(column, *i, &row, record),
            None => Ok(()),
        }
    }

    /// Reads one row into `record` (columns the file lacks, or the reader was not asked for,
    /// are left as they are).
    pub fn read<'a>(
        &self,
        row: impl Fn(usize) -> Option<&'a str>,
        record: &mut R,
    ) -> Result<(), FieldError> {
        for (column, i) in &self.fields {
            read_field(column, *i, &row, record)?;
        }
        Ok(())
    }
}

fn read_field<'a, R>(
    column: &Column<R>,
    i: usize,
    row: &impl Fn(usize) -> Option<&'a str>,
    record: &mut R,
) -> Result<(), FieldError> {
    let error = |message: String| FieldError {
        column: column.name.clone(),
        message,
    };
    let text = row(i).ok_or_else(|| error("the row is shorter than the header".into()))?;
    column
        .parse_into(record, text)
        .map_err(|BadValue(message)| error(message))
}
