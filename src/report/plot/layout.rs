//! The parts every figure is laid out with: the frame (title, legend, notes), panel captions,
//! axes and category labels, and the mean-with-interval mark.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use crate::report::stats::MeanInterval;
use crate::study::Mode;

use super::error::DrawError;

use super::style::{
    aligned, font, format_tick, DARK, GRID, LABEL, LEGEND, MARGIN, NOTE, TICK, TITLE,
};

/// What drawing a part of a figure returns.
pub(super) type R<T = ()> = Result<T, DrawError>;

pub(super) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A legend entry's symbol.
#[derive(Debug, Clone, Copy)]
pub(super) enum Glyph {
    /// A thick line.
    Line(RGBColor),
    /// A line over a pale band.
    LineBand(RGBColor),
    /// A pale band.
    Band(RGBColor),
    /// A filled dot.
    Dot(RGBColor),
    /// A hollow dot.
    Hollow(RGBColor),
    /// A mean square with an error bar.
    MeanBar(RGBColor),
    /// A filled triangle.
    Triangle(RGBColor),
    /// A diagonal cross.
    Cross(RGBColor, u32),
    /// A grey filled shape with an outline.
    Object,
}

pub(super) const GLYPH_W: i32 = 40;

pub(super) fn draw_glyph<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    g: Glyph,
    x: i32,
    y: i32,
) -> R {
    let (l, r, c) = (x, x + GLYPH_W, x + GLYPH_W / 2);
    match g {
        Glyph::Line(col) => area
            .draw(&PathElement::new(vec![(l, y), (r, y)], col.stroke_width(5)))
            .map_err(DrawError::from),
        Glyph::LineBand(col) => {
            area.draw(&Rectangle::new(
                [(l, y - 10), (r, y + 10)],
                col.mix(0.22).filled(),
            ))?;
            area.draw(&PathElement::new(vec![(l, y), (r, y)], col.stroke_width(3)))
                .map_err(DrawError::from)
        }
        Glyph::Band(col) => area
            .draw(&Rectangle::new(
                [(l, y - 11), (r, y + 11)],
                col.mix(0.55).filled(),
            ))
            .map_err(DrawError::from),
        Glyph::Dot(col) => area
            .draw(&Circle::new((c, y), 6, col.filled()))
            .map_err(DrawError::from),
        Glyph::Hollow(col) => area
            .draw(&Circle::new((c, y), 6, col.stroke_width(2)))
            .map_err(DrawError::from),
        Glyph::MeanBar(col) => {
            let st = col.stroke_width(3);
            area.draw(&PathElement::new(vec![(c, y - 12), (c, y + 12)], st))?;
            area.draw(&PathElement::new(
                vec![(c - 7, y - 12), (c + 7, y - 12)],
                st,
            ))?;
            area.draw(&PathElement::new(
                vec![(c - 7, y + 12), (c + 7, y + 12)],
                st,
            ))?;
            mean_square(area, (c, y), col)
        }
        Glyph::Triangle(col) => area
            .draw(&TriangleMarker::new((c, y), 9, col.filled()))
            .map_err(DrawError::from),
        Glyph::Cross(col, w) => area
            .draw(&Cross::new((c, y), 7, col.stroke_width(w)))
            .map_err(DrawError::from),
        Glyph::Object => area
            .draw(&Rectangle::new(
                [(l + 6, y - 10), (r - 6, y + 10)],
                RGBColor(0xd0, 0xd0, 0xd0).filled(),
            ))
            .and_then(|_| {
                area.draw(&Rectangle::new(
                    [(l + 6, y - 10), (r - 6, y + 10)],
                    DARK.stroke_width(1),
                ))
            })
            .map_err(DrawError::from),
    }
}

pub(super) fn mean_square<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    col: RGBColor,
) -> R {
    area.draw(&Rectangle::new(
        [(x - 6, y - 6), (x + 6, y + 6)],
        col.filled(),
    ))?;
    area.draw(&Rectangle::new(
        [(x - 6, y - 6), (x + 6, y + 6)],
        BLACK.stroke_width(1),
    ))
    .map_err(DrawError::from)
}

/// Lays out a figure: white background, the title, a centred legend (wrapped to more rows when
/// wide), notes at the foot; returns the area left for the panels.
pub(super) fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    legend: &[(String, Glyph)],
    notes: &[String],
) -> R<DrawingArea<DB, Shift>> {
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let title_h = (TITLE * 1.8) as u32;
    root.draw(&Text::new(
        title.to_string(),
        (w as i32 / 2, (title_h / 2) as i32),
        aligned(TITLE, HPos::Center, VPos::Center),
    ))?;
    // Legend rows.
    let style = aligned(LEGEND, HPos::Left, VPos::Center);
    let gap = 10;
    let spacing = 30;
    let mut rows: Vec<Vec<(i32, &(String, Glyph))>> = vec![Vec::new()];
    let mut row_w = 0;
    let max_w = w as i32 - 80;
    for entry in legend {
        let (tw, _) = root.estimate_text_size(&entry.0, &style)?;
        let ew = GLYPH_W + gap + tw as i32;
        if row_w > 0 && row_w + spacing + ew > max_w {
            rows.push(Vec::new());
            row_w = 0;
        }
        if row_w > 0 {
            row_w += spacing;
        }
        if let Some(row) = rows.last_mut() {
            row.push((ew, entry));
        }
        row_w += ew;
    }
    let row_h = (LEGEND * 1.6) as i32;
    let legend_h = if legend.is_empty() {
        0
    } else {
        rows.len() as i32 * row_h + 6
    };
    for (i, row) in rows.iter().enumerate() {
        let total: i32 =
            row.iter().map(|(ew, _)| *ew).sum::<i32>() + spacing * (row.len() as i32 - 1).max(0);
        let mut x = (w as i32 - total) / 2;
        let y = title_h as i32 + i as i32 * row_h + row_h / 2;
        for (ew, (label, glyph)) in row {
            draw_glyph(root, *glyph, x, y)?;
            root.draw(&Text::new(
                label.clone(),
                (x + GLYPH_W + gap, y),
                style.clone(),
            ))?;
            x += ew + spacing;
        }
    }
    let note_h = (NOTE * 1.45) as i32;
    let notes_h = if notes.is_empty() {
        0
    } else {
        notes.len() as i32 * note_h + 12
    };
    for (i, note) in notes.iter().enumerate() {
        root.draw(&Text::new(
            note.clone(),
            (
                MARGIN as i32 + 8,
                h as i32 - notes_h + 4 + i as i32 * note_h + note_h / 2,
            ),
            aligned(NOTE, HPos::Left, VPos::Center).color(&DARK),
        ))?;
    }
    let top = title_h as i32 + legend_h + if legend.is_empty() { 0 } else { 10 };
    Ok(root.margin(top, notes_h, 0, 0))
}

/// Draws a panel caption centred at the top of `area` and returns the area below it.
pub(super) fn panel_caption<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
) -> R<DrawingArea<DB, Shift>> {
    let (w, _) = area.dim_in_pixel();
    let h = (LABEL * 1.5) as u32;
    area.draw(&Text::new(
        caption.to_string(),
        (w as i32 / 2, h as i32 / 2),
        aligned(LABEL, HPos::Center, VPos::Center),
    ))?;
    Ok(area.margin(h, 0, 0, 0))
}

/// Writes `labels` under the x axis at category centres 0, 1, ...
pub(super) fn category_labels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Chart<'_, DB>,
    labels: &[String],
) -> R {
    let y0 = chart.y_range().start;
    for (i, label) in labels.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(i as f64, y0));
        root.draw(&Text::new(
            label.clone(),
            (px, py + 10),
            aligned(TICK, HPos::Center, VPos::Top),
        ))?;
    }
    Ok(())
}

/// The mean square and 95% error bar of `m` at `x` (the bar left out when there is no
/// interval; an end beyond the axis is cut there and drawn without its cap).
pub(super) fn mean_with_bar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Chart<'_, DB>,
    x: f64,
    m: &MeanInterval,
    col: RGBColor,
) -> R {
    if !m.mean.is_finite() {
        return Ok(());
    }
    if m.low.is_finite() && m.high.is_finite() {
        let range = chart.y_range();
        let low = m.low.max(range.start);
        let high = m.high.min(range.end);
        let (px, bottom) = chart.backend_coord(&(x, low));
        let (_, top) = chart.backend_coord(&(x, high));
        let style = col.stroke_width(3);
        root.draw(&PathElement::new(vec![(px, bottom), (px, top)], style))?;
        for (end, y) in [(m.low, bottom), (m.high, top)] {
            if (range.start..=range.end).contains(&end) {
                root.draw(&PathElement::new(vec![(px - 8, y), (px + 8, y)], style))?;
            }
        }
    }
    mean_square(root, chart.backend_coord(&(x, m.mean)), col)
}

pub(super) fn mesh<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    x_desc: &str,
    y_desc: &str,
    x_labels: bool,
    y_labels: bool,
) -> R {
    let fmt = |v: &f64| format_tick(*v);
    let mut m = chart.configure_mesh();
    m.x_desc(x_desc)
        .y_desc(y_desc)
        .axis_desc_style(font(LABEL))
        .label_style(font(TICK))
        .bold_line_style(GRID)
        .light_line_style(TRANSPARENT)
        .axis_style(DARK.stroke_width(1))
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt);
    if !x_labels {
        m.disable_x_mesh().x_labels(0);
    }
    if !y_labels {
        m.disable_y_mesh().y_labels(0);
    }
    m.draw().map_err(DrawError::from)
}

/// A deterministic spread of `n` points over `[-half, half]` (the `i`-th).
pub(super) fn spread(i: usize, n: usize, half: f64) -> f64 {
    if n <= 1 {
        0.0
    } else {
        -half + 2.0 * half * i as f64 / (n - 1) as f64
    }
}

pub(super) fn nice_max(v: f64) -> f64 {
    if !v.is_finite() || v <= 0.0 {
        return 1.0;
    }
    v * 1.08
}

/// The modes that `has` holds, in `Mode::ALL` order: the modes a figure shows.
pub(super) fn modes_shown(has: impl Fn(Mode) -> bool) -> Vec<Mode> {
    Mode::ALL.into_iter().filter(|m| has(*m)).collect()
}

/// The distinct `values`, in the order they first come: a figure's categories.
pub(super) fn categories<'v>(values: impl Iterator<Item = &'v String>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for v in values {
        if !out.contains(v) {
            out.push(v.clone());
        }
    }
    out
}
