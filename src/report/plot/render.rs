//! Drawing a figure on a plotters backend: as an SVG document and as the bytes of a PNG file.

use image::codecs::png::PngEncoder;
use image::{ColorType, ImageEncoder};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::error::DrawError;
use super::{register_font, PlotError};

/// A figure that can draw itself on any plotters backend.
pub(crate) trait Figure {
    /// Canvas size in pixels (the SVG's too).
    fn size(&self) -> (u32, u32);
    /// Draws the whole figure on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>;
}

/// Draws `fig` into an RGB buffer, three bytes a pixel, row by row.
pub(super) fn draw_rgb(fig: &impl Figure) -> Result<Vec<u8>, DrawError> {
    let (w, h) = fig.size();
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        fig.draw(&root)?;
        root.present()?;
    }
    Ok(rgb)
}

/// Draws `fig` as an SVG document and as a PNG file's bytes (the bytes plotters' bitmap
/// backend would save to `<name>.png`).
pub(crate) fn render(name: &str, fig: &impl Figure) -> Result<(String, Vec<u8>), PlotError> {
    register_font()?;
    let failed = |file: &str| {
        let file = file.to_string();
        move |e: DrawError| PlotError::Backend { file, message: e.0 }
    };
    let svg_name = format!("{name}.svg");
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, fig.size()).into_drawing_area();
        fig.draw(&root)
            .and_then(|()| Ok(root.present()?))
            .map_err(failed(&svg_name))?;
    }
    let png_name = format!("{name}.png");
    let rgb = draw_rgb(fig).map_err(failed(&png_name))?;
    let (w, h) = fig.size();
    let mut png = Vec::new();
    PngEncoder::new(&mut png)
        .write_image(&rgb, w, h, ColorType::Rgb8)
        .map_err(|e| PlotError::Encode {
            file: png_name,
            message: e.to_string(),
        })?;
    Ok((svg, png))
}

#[cfg(test)]
pub(super) mod testing {
    use super::*;

    /// Draws `fig` into an RGB buffer.
    pub(crate) fn rgb(fig: &impl Figure) -> Vec<u8> {
        register_font().unwrap();
        draw_rgb(fig).unwrap()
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
