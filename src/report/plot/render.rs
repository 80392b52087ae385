//! Drawing a figure on a plotters backend and writing it as SVG and PNG.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::report::ReportError;

use super::{register_font, PlotEvent};

/// A figure that can draw itself on any plotters backend.
pub(crate) trait Figure {
    /// Canvas size in pixels (the SVG's too).
    fn size(&self) -> (u32, u32);
    /// Draws the whole figure on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

fn plot_error(path: &Path, message: impl std::fmt::Display) -> ReportError {
    ReportError::Plot {
        path: path.to_path_buf(),
        message: message.to_string(),
    }
}

pub(super) fn io_error(path: &Path, cause: std::io::Error) -> ReportError {
    ReportError::Io {
        path: path.to_path_buf(),
        cause,
    }
}

/// Writes `fig` as `out_dir/name.svg` and `out_dir/name.png`, each under a temporary name
/// first, and returns the two paths.
pub(crate) fn write_figure(
    out_dir: &Path,
    name: &str,
    fig: &impl Figure,
    progress: &mut dyn FnMut(PlotEvent<'_>),
) -> Result<(PathBuf, PathBuf), ReportError> {
    register_font()?;
    let size = fig.size();
    let svg_path = out_dir.join(format!("{name}.svg"));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        fig.draw(&root).map_err(|m| plot_error(&svg_path, m))?;
        root.present().map_err(|e| plot_error(&svg_path, e))?;
    }
    let pid = std::process::id();
    let svg_tmp = out_dir.join(format!(".{name}.{pid}.partial.svg"));
    let written = std::fs::write(&svg_tmp, svg.as_bytes())
        .map_err(|e| io_error(&svg_tmp, e))
        .and_then(|_| std::fs::rename(&svg_tmp, &svg_path).map_err(|e| io_error(&svg_path, e)));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&svg_tmp);
        return Err(e);
    }
    progress(PlotEvent::Written(&svg_path));

    let png_path = out_dir.join(format!("{name}.png"));
    // The bitmap encoder picks the format from the extension, so the temporary name ends in
    // `.png` too.
    let png_tmp = out_dir.join(format!(".{name}.{pid}.partial.png"));
    let drawn = (|| {
        let root = BitMapBackend::new(&png_tmp, size).into_drawing_area();
        fig.draw(&root)?;
        root.present().map_err(|e| e.to_string())
    })();
    if let Err(m) = drawn {
        let _ = std::fs::remove_file(&png_tmp);
        return Err(plot_error(&png_path, m));
    }
    if let Err(e) = std::fs::rename(&png_tmp, &png_path) {
        let _ = std::fs::remove_file(&png_tmp);
        return Err(io_error(&png_path, e));
    }
    progress(PlotEvent::Written(&png_path));
    Ok((svg_path, png_path))
}

#[cfg(test)]
pub(super) mod testing {
    use super::*;

    /// Draws `fig` into an RGB buffer.
    pub(crate) fn rgb(fig: &impl Figure) -> Vec<u8> {
        register_font().unwrap();
        let (w, h) = fig.size();
        let mut buf = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            fig.draw(&root).unwrap();
            root.present().unwrap();
        }
        buf
    }

    /// Distinct colours, the fraction of non-white pixels, and whether `colour` occurs.
    pub(crate) fn inspect(buf: &[u8], colour: RGBColor) -> (usize, f64, bool) {
        let mut seen = std::collections::HashSet::new();
        let mut ink = 0usize;
        let mut found = false;
        for p in buf.chunks(3) {
            seen.insert((p[0], p[1], p[2]));
            ink += usize::from(p != [255, 255, 255]);
            found |= p == [colour.0, colour.1, colour.2];
        }
        (seen.len(), ink as f64 / (buf.len() / 3) as f64, found)
    }
}
