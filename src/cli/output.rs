//! Writing result files safely: to a temporary name in the same folder, renamed when complete.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;

/// A path made absolute against the working directory, so that what a folder records of it
/// can be found from anywhere.
pub fn absolute(p: &Path) -> anyhow::Result<PathBuf> {
    std::path::absolute(p).with_context(|| format!("resolving {}", p.display()))
}

/// Writes a file through `write`, atomically (the library's `write_atomic`): a reader never
/// sees a half-written file, and a failed write leaves nothing.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let mut failed = None;
    let written = intent_teleop::study::write_atomic(path, |w| {
        write(w).map_err(|e| {
            let message = format!("{e:#}");
            failed = Some(e);
            std::io::Error::other(message)
        })
    });
    if let Some(e) = failed {
        return Err(e.context(format!("writing {}", path.display())));
    }
    Ok(written?)
}

/// Writes JSON for people and programs alike: objects one key a line, rows of numbers on one
/// line each (a 4x4 matrix reads as four lines).
pub fn write_json(out: &mut dyn Write, value: &serde_json::Value) -> std::io::Result<()> {
    fn is_flat(v: &serde_json::Value) -> bool {
        match v {
            serde_json::Value::Array(items) => {
                items.iter().all(|x| !x.is_array() && !x.is_object())
            }
            serde_json::Value::Object(_) => false,
            _ => true,
        }
    }
    fn go(out: &mut dyn Write, v: &serde_json::Value, indent: usize) -> std::io::Result<()> {
        let pad = "  ".repeat(indent + 1);
        match v {
            serde_json::Value::Object(map) if !map.is_empty() => {
                writeln!(out, "{{")?;
                for (i, (k, x)) in map.iter().enumerate() {
                    write!(out, "{pad}{}: ", serde_json::Value::String(k.clone()))?;
                    go(out, x, indent + 1)?;
                    writeln!(out, "{}", if i + 1 < map.len() { "," } else { "" })?;
                }
                write!(out, "{}}}", "  ".repeat(indent))
            }
            serde_json::Value::Array(items) if !is_flat(v) => {
                writeln!(out, "[")?;
                for (i, x) in items.iter().enumerate() {
                    write!(out, "{pad}")?;
                    go(out, x, indent + 1)?;
                    writeln!(out, "{}", if i + 1 < items.len() { "," } else { "" })?;
                }
                write!(out, "{}]", "  ".repeat(indent))
            }
            other => write!(out, "{other}"),
        }
    }
    go(out, value, 0)?;
    writeln!(out)
}
