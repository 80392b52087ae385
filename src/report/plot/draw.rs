//! Drawing the figures: each is a struct holding its data and implementing [`Figure`], so the
//! same code draws the SVG and the PNG.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::report::stats::MeanInterval;
use crate::report::Results;
use crate::scene::Shape;
use crate::study::{Mode, SceneLayout};

use super::data::{
    object_of, AccuracyCurve, AnswerRun, CompletionGroup, FluctuationGroup, PathSet, Timeline,
};
use super::{mode_colour, mode_label, Figure, HMM_COLOUR, MAX_PROJECTION_COLOUR};

type R<T = ()> = Result<T, String>;

trait OrText<T> {
    fn s(self) -> R<T>;
}

impl<T, E: std::fmt::Display> OrText<T> for Result<T, E> {
    fn s(self) -> R<T> {
        self.map_err(|e| e.to_string())
    }
}

const TITLE: f64 = 30.0;
const LABEL: f64 = 25.0;
const TICK: f64 = 20.0;
const LEGEND: f64 = 22.0;
const NOTE: f64 = 19.0;
const MARGIN: u32 = 16;

const GRID: RGBColor = RGBColor(0xe4, 0xe4, 0xe4);
const DARK: RGBColor = RGBColor(0x33, 0x33, 0x33);
const MID: RGBColor = RGBColor(0x88, 0x88, 0x88);
const TRUTH: RGBColor = RGBColor(0xf0, 0xe4, 0x42);

fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from(("sans-serif", size).into_font()).color(&BLACK)
}

fn aligned(size: f64, h: HPos, v: VPos) -> TextStyle<'static> {
    font(size).pos(Pos::new(h, v))
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A legend entry's symbol.
#[derive(Debug, Clone, Copy)]
enum Glyph {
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

const GLYPH_W: i32 = 40;

fn draw_glyph<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, g: Glyph, x: i32, y: i32) -> R {
    let (l, r, c) = (x, x + GLYPH_W, x + GLYPH_W / 2);
    match g {
        Glyph::Line(col) => area
            .draw(&PathElement::new(vec![(l, y), (r, y)], col.stroke_width(5)))
            .s(),
        Glyph::LineBand(col) => {
            area.draw(&Rectangle::new(
                [(l, y - 10), (r, y + 10)],
                col.mix(0.22).filled(),
            ))
            .s()?;
            area.draw(&PathElement::new(vec![(l, y), (r, y)], col.stroke_width(3)))
                .s()
        }
        Glyph::Band(col) => area
            .draw(&Rectangle::new(
                [(l, y - 11), (r, y + 11)],
                col.mix(0.55).filled(),
            ))
            .s(),
        Glyph::Dot(col) => area.draw(&Circle::new((c, y), 6, col.filled())).s(),
        Glyph::Hollow(col) => area.draw(&Circle::new((c, y), 6, col.stroke_width(2))).s(),
        Glyph::MeanBar(col) => {
            let st = col.stroke_width(3);
            area.draw(&PathElement::new(vec![(c, y - 12), (c, y + 12)], st))
                .s()?;
            area.draw(&PathElement::new(
                vec![(c - 7, y - 12), (c + 7, y - 12)],
                st,
            ))
            .s()?;
            area.draw(&PathElement::new(
                vec![(c - 7, y + 12), (c + 7, y + 12)],
                st,
            ))
            .s()?;
            mean_square(area, (c, y), col)
        }
        Glyph::Triangle(col) => area.draw(&TriangleMarker::new((c, y), 9, col.filled())).s(),
        Glyph::Cross(col, w) => area.draw(&Cross::new((c, y), 7, col.stroke_width(w))).s(),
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
            .s(),
    }
}

fn mean_square<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    col: RGBColor,
) -> R {
    area.draw(&Rectangle::new(
        [(x - 6, y - 6), (x + 6, y + 6)],
        col.filled(),
    ))
    .s()?;
    area.draw(&Rectangle::new(
        [(x - 6, y - 6), (x + 6, y + 6)],
        BLACK.stroke_width(1),
    ))
    .s()
}

/// Lays out a figure: white background, the title, a centred legend (wrapped to more rows when
/// wide), notes at the foot; returns the area left for the panels.
fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    legend: &[(String, Glyph)],
    notes: &[String],
) -> R<DrawingArea<DB, Shift>> {
    root.fill(&WHITE).s()?;
    let (w, h) = root.dim_in_pixel();
    let title_h = (TITLE * 1.8) as u32;
    root.draw(&Text::new(
        title.to_string(),
        (w as i32 / 2, (title_h / 2) as i32),
        aligned(TITLE, HPos::Center, VPos::Center),
    ))
    .s()?;
    // Legend rows.
    let style = aligned(LEGEND, HPos::Left, VPos::Center);
    let gap = 10;
    let spacing = 30;
    let mut rows: Vec<Vec<(i32, &(String, Glyph))>> = vec![Vec::new()];
    let mut row_w = 0;
    let max_w = w as i32 - 80;
    for entry in legend {
        let (tw, _) = root.estimate_text_size(&entry.0, &style).s()?;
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
            ))
            .s()?;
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
        ))
        .s()?;
    }
    let top = title_h as i32 + legend_h + if legend.is_empty() { 0 } else { 10 };
    Ok(root.margin(top, notes_h, 0, 0))
}

/// Draws a panel caption centred at the top of `area` and returns the area below it.
fn panel_caption<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
) -> R<DrawingArea<DB, Shift>> {
    let (w, _) = area.dim_in_pixel();
    let h = (LABEL * 1.5) as u32;
    area.draw(&Text::new(
        caption.to_string(),
        (w as i32 / 2, h as i32 / 2),
        aligned(LABEL, HPos::Center, VPos::Center),
    ))
    .s()?;
    Ok(area.margin(h, 0, 0, 0))
}

/// Writes `labels` under the x axis at category centres 0, 1, ...
fn category_labels<DB: DrawingBackend>(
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
        ))
        .s()?;
    }
    Ok(())
}

/// The mean square and 95% error bar of `m` at `x` (the bar left out when there is no
/// interval; an end beyond the axis is cut there and drawn without its cap).
fn mean_with_bar<DB: DrawingBackend>(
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
        root.draw(&PathElement::new(vec![(px, bottom), (px, top)], style))
            .s()?;
        for (end, y) in [(m.low, bottom), (m.high, top)] {
            if (range.start..=range.end).contains(&end) {
                root.draw(&PathElement::new(vec![(px - 8, y), (px + 8, y)], style))
                    .s()?;
            }
        }
    }
    mean_square(root, chart.backend_coord(&(x, m.mean)), col)
}

fn mesh<DB: DrawingBackend>(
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
    m.draw().s()
}

/// A tick label: as few decimals as the value needs, up to three.
fn format_tick(v: f64) -> String {
    let v = if v.abs() < 1e-12 { 0.0 } else { v };
    for d in 0..=3 {
        let s = format!("{v:.d$}");
        if let Ok(back) = s.parse::<f64>() {
            if (back - v).abs() < 1e-9 * v.abs().max(1.0) {
                return s;
            }
        }
    }
    format!("{v:.3}")
}

/// A deterministic spread of `n` points over `[-half, half]` (the `i`-th).
fn spread(i: usize, n: usize, half: f64) -> f64 {
    if n <= 1 {
        0.0
    } else {
        -half + 2.0 * half * i as f64 / (n - 1) as f64
    }
}

fn nice_max(v: f64) -> f64 {
    if !v.is_finite() || v <= 0.0 {
        return 1.0;
    }
    v * 1.08
}

fn changes(n: u32) -> String {
    if n == 1 {
        "1 change of answer".into()
    } else {
        format!("{n} changes of answer")
    }
}

// ---------------------------------------------------------------------------------------------

/// Figure 1: the recognised target over time in one trial.
pub(crate) struct TimelineFigure<'a> {
    data: &'a Timeline,
}

impl<'a> TimelineFigure<'a> {
    pub(crate) fn new(data: &'a Timeline) -> Self {
        Self { data }
    }

    fn outcome(&self) -> String {
        let t = &self.data.trial;
        if t.success {
            format!("done in {:.1} s", t.completion_time_s)
        } else {
            format!("timed out at {:.0} s", t.completion_time_s)
        }
    }

    pub(crate) fn caption(&self) -> String {
        let t = &self.data.trial;
        format!(
            "Recognised target over time in trial {} ({}, {} mode, true target {}, {}): HMM left, maximum projection right; the true target's row is shaded.",
            t.trial_id, t.subject, t.mode, t.target, self.outcome()
        )
    }

    pub(crate) fn notes(&self) -> Vec<String> {
        let mut notes = Vec::new();
        for (name, runs) in [
            ("The HMM", &self.data.hmm),
            ("Maximum projection", &self.data.max_projection),
        ] {
            if runs.is_empty() {
                notes.push(format!("{name} gave no answer in this trial."));
            }
        }
        notes
    }

    fn panel<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
        caption: &str,
        runs: &[AnswerRun],
        colour: RGBColor,
        y_labels: bool,
    ) -> R {
        let d = self.data;
        let n = d.targets.len();
        let row = |i: usize| (n - 1 - i) as f64;
        let end = d.end_s.max(d.trial.completion_time_s).max(1e-3);
        let area = panel_caption(area, caption)?;
        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN)
            .x_label_area_size(70)
            .y_label_area_size(if y_labels { 175 } else { 10 })
            .build_cartesian_2d(0.0..end, -0.6..(n as f64 - 0.4))
            .s()?;
        mesh(
            &mut chart,
            "time (s)",
            if y_labels {
                "target (object/grasp)"
            } else {
                ""
            },
            true,
            false,
        )?;
        // The true target's row, and lines between objects.
        let y = row(d.true_target);
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(0.0, y - 0.45), (end, y + 0.45)],
                TRUTH.mix(0.55).filled(),
            )))
            .s()?;
        for i in 1..n {
            if object_of(&d.targets[i]) != object_of(&d.targets[i - 1]) {
                let y = row(i) + 0.5;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(0.0, y), (end, y)],
                        MID.mix(0.5).stroke_width(1),
                    )))
                    .s()?;
            }
        }
        // Jumps between answers, faint, then the answers.
        chart
            .draw_series(
                runs.windows(2)
                    .filter(|w| w[0].end_s == w[1].start_s)
                    .map(|w| {
                        PathElement::new(
                            vec![
                                (w[1].start_s, row(w[0].target)),
                                (w[1].start_s, row(w[1].target)),
                            ],
                            colour.mix(0.22).stroke_width(1),
                        )
                    }),
            )
            .s()?;
        chart
            .draw_series(runs.iter().map(|r| {
                PathElement::new(
                    vec![
                        (r.start_s, row(r.target)),
                        (r.end_s.max(r.start_s + 0.002 * end), row(r.target)),
                    ],
                    colour.stroke_width(5),
                )
            }))
            .s()?;
        if y_labels {
            for (i, label) in d.targets.iter().enumerate() {
                let (px, py) = chart.backend_coord(&(0.0, row(i)));
                root.draw(&Text::new(
                    label.clone(),
                    (px - 10, py),
                    aligned(TICK, HPos::Right, VPos::Center),
                ))
                .s()?;
            }
        }
        Ok(())
    }
}

impl Figure for TimelineFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let rows = self.data.targets.len().max(8) as u32;
        (1800, 330 + 34 * rows)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> R {
        let t = &self.data.trial;
        let title = format!(
            "Recognised target, trial {}: {}, {} mode, true target {} ({})",
            t.trial_id,
            t.subject,
            t.mode,
            t.target,
            self.outcome()
        );
        let legend = [
            ("HMM answer".to_string(), Glyph::Line(HMM_COLOUR)),
            (
                "maximum-projection answer".to_string(),
                Glyph::Line(MAX_PROJECTION_COLOUR),
            ),
            ("true target".to_string(), Glyph::Band(TRUTH)),
        ];
        let body = frame(root, &title, &legend, &self.notes())?;
        let (w, _) = body.dim_in_pixel();
        let plot_w = (w as i32 - 175 - 10 - 4 * MARGIN as i32) / 2;
        let (left, right) = body.split_horizontally(175 + 2 * MARGIN as i32 + plot_w);
        self.panel(
            root,
            &left,
            &format!("HMM ({})", changes(t.hmm_fluctuations)),
            &self.data.hmm,
            HMM_COLOUR,
            true,
        )?;
        self.panel(
            root,
            &right,
            &format!(
                "Maximum projection ({})",
                changes(t.max_projection_fluctuations)
            ),
            &self.data.max_projection,
            MAX_PROJECTION_COLOUR,
            false,
        )
    }
}

// ---------------------------------------------------------------------------------------------

/// Figure 2: completion time per subject and mode.
pub(crate) struct CompletionFigure<'a> {
    groups: &'a [CompletionGroup],
    subjects: Vec<String>,
    modes: Vec<Mode>,
    timeout_s: Option<f64>,
}

impl<'a> CompletionFigure<'a> {
    pub(crate) fn new(results: &Results, groups: &'a [CompletionGroup]) -> Self {
        let mut subjects: Vec<String> = Vec::new();
        for g in groups {
            if !subjects.contains(&g.subject) {
                subjects.push(g.subject.clone());
            }
        }
        let modes = Mode::ALL
            .into_iter()
            .filter(|m| groups.iter().any(|g| g.mode == *m))
            .collect();
        Self {
            groups,
            subjects,
            modes,
            timeout_s: results.manifest.study["task"]["timeout_s"].as_f64(),
        }
    }

    pub(crate) fn caption(&self) -> String {
        "Completion time per subject and mode: mean with its 95% confidence interval over every trial (a timed-out trial counts at the timeout), and each trial as a point (filled: success, hollow: timed out).".into()
    }

    pub(crate) fn notes(&self) -> Vec<String> {
        let mut notes = Vec::new();
        if self
            .groups
            .iter()
            .any(|g| g.trials.iter().any(|p| !p.success))
        {
            notes.push("Means and 95% t-intervals over every trial; a timed-out trial counts at the timeout, so a mean that includes one is a lower bound. k/n above a group: successful trials.".into());
        } else {
            notes.push(
                "Means and 95% t-intervals over every trial (all successful). k/n above a group: successful trials."
                    .into(),
            );
        }
        let single = self.groups.iter().filter(|g| g.all.n < 2).count();
        if single > 0 {
            notes.push(format!(
                "{single} group(s) with a single trial: mean drawn, no interval."
            ));
        }
        if self.groups.iter().any(|g| g.all.low < 0.0) {
            notes.push(
                "Intervals reaching below 0 s are cut at 0 s (drawn without a cap there).".into(),
            );
        }
        if let Some(t) = self.timeout_s {
            if self.groups.iter().any(|g| g.all.high > t * 1.05) {
                notes.push(format!(
                    "Intervals reaching above the {t:.0} s timeout are cut at the top of the plot \
                     (drawn without a cap there)."
                ));
            }
        }
        notes
    }
}

impl Figure for CompletionFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1600, 950)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> R {
        let mut legend: Vec<(String, Glyph)> = self
            .modes
            .iter()
            .map(|m| (mode_label(*m).to_string(), Glyph::MeanBar(mode_colour(*m))))
            .collect();
        legend.push(("trial, success".into(), Glyph::Dot(DARK)));
        legend.push(("trial, timed out".into(), Glyph::Hollow(DARK)));
        let body = frame(
            root,
            "Completion time per subject and mode",
            &legend,
            &self.notes(),
        )?;
        // No trial takes longer than the timeout, so an interval reaching above it says
        // nothing about the trials: the axis stops just above the timeout and cuts it there.
        let y_max = nice_max(
            self.groups
                .iter()
                .flat_map(|g| {
                    let high = if self.timeout_s.is_some() {
                        f64::NAN
                    } else {
                        g.all.high
                    };
                    g.trials.iter().map(|p| p.time_s).chain([high])
                })
                .chain(self.timeout_s)
                .filter(|v| v.is_finite())
                .fold(0.0, f64::max),
        ) * 1.04;
        let ns = self.subjects.len();
        let mut chart = ChartBuilder::on(&body)
            .margin(MARGIN)
            .margin_right(110)
            .x_label_area_size(80)
            .y_label_area_size(100)
            .build_cartesian_2d(-0.5..(ns as f64 - 0.5), 0.0..y_max)
            .s()?;
        mesh(&mut chart, "subject", "completion time (s)", false, true)?;
        category_labels(root, &chart, &self.subjects)?;
        for i in 1..ns {
            let x = i as f64 - 0.5;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(x, 0.0), (x, y_max)],
                    MID.mix(0.4).stroke_width(1),
                )))
                .s()?;
        }
        if let Some(t) = self.timeout_s {
            chart
                .draw_series(std::iter::once(DashedPathElement::new(
                    vec![(-0.5, t), (ns as f64 - 0.5, t)],
                    8,
                    6,
                    MID.stroke_width(2),
                )))
                .s()?;
            let (px, py) = chart.backend_coord(&(ns as f64 - 0.5, t));
            for (dy, text) in [(-13, "timeout".to_string()), (13, format!("({t:.0} s)"))] {
                root.draw(&Text::new(
                    text,
                    (px + 8, py + dy),
                    aligned(TICK, HPos::Left, VPos::Center).color(&DARK),
                ))
                .s()?;
            }
        }
        let m = self.modes.len().max(1) as f64;
        let slot = 0.84 / m;
        for g in self.groups {
            let (Some(si), Some(mi)) = (
                self.subjects.iter().position(|s| *s == g.subject),
                self.modes.iter().position(|x| *x == g.mode),
            ) else {
                continue;
            };
            let centre = si as f64 - 0.42 + (mi as f64 + 0.5) * slot;
            let col = mode_colour(g.mode);
            let n = g.trials.len();
            for (j, p) in g.trials.iter().enumerate() {
                let x = centre - (0.18 * slot).min(0.045) + spread(j, n, (0.16 * slot).min(0.035));
                let pos = chart.backend_coord(&(x, p.time_s));
                if p.success {
                    root.draw(&Circle::new(pos, 6, col.mix(0.85).filled()))
                        .s()?;
                } else {
                    root.draw(&Circle::new(pos, 6, col.stroke_width(2))).s()?;
                }
            }
            mean_with_bar(root, &chart, centre + (0.2 * slot).min(0.05), &g.all, col)?;
            let ok = g.trials.iter().filter(|p| p.success).count();
            let (px, _) = chart.backend_coord(&(centre, y_max));
            let (_, py) = chart.backend_coord(&(centre, y_max));
            root.draw(&Text::new(
                format!("{ok}/{n}"),
                (px, py + 6),
                aligned(TICK * 0.85, HPos::Center, VPos::Top).color(&col),
            ))
            .s()?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------

/// Figure 3: recognition fluctuations per mode, both recognisers, per skill level.
pub(crate) struct FluctuationFigure<'a> {
    groups: &'a [FluctuationGroup],
    skills: Vec<String>,
    modes: Vec<Mode>,
}

impl<'a> FluctuationFigure<'a> {
    pub(crate) fn new(groups: &'a [FluctuationGroup]) -> Self {
        let mut skills: Vec<String> = Vec::new();
        for g in groups {
            if !skills.contains(&g.skill) {
                skills.push(g.skill.clone());
            }
        }
        let modes = Mode::ALL
            .into_iter()
            .filter(|m| groups.iter().any(|g| g.mode == *m))
            .collect();
        Self {
            groups,
            skills,
            modes,
        }
    }

    pub(crate) fn caption(&self) -> String {
        "Recognition fluctuations (changes of the recognised target per trial) per assistance mode, HMM and maximum projection on the same motion, skilled and unskilled subjects apart: mean with its 95% confidence interval and each trial as a point.".into()
    }

    pub(crate) fn notes(&self) -> Vec<String> {
        let single = self.groups.iter().filter(|g| g.hmm.n < 2).count();
        if single > 0 {
            vec![format!(
                "{single} group(s) with a single trial: mean drawn, no interval."
            )]
        } else {
            Vec::new()
        }
    }

    fn panel<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
        skill: &str,
        y_max: f64,
    ) -> R {
        let groups: Vec<&FluctuationGroup> =
            self.groups.iter().filter(|g| g.skill == skill).collect();
        let per_mode = groups.first().map_or(0, |g| g.hmm.n);
        let same = groups.iter().all(|g| g.hmm.n == per_mode);
        let caption = if same {
            format!("{skill} subjects ({per_mode} trials per mode)")
        } else {
            format!("{skill} subjects")
        };
        let area = panel_caption(area, &caption)?;
        let nm = self.modes.len();
        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN)
            .x_label_area_size(80)
            .y_label_area_size(100)
            .build_cartesian_2d(-0.5..(nm as f64 - 0.5), 0.0..y_max)
            .s()?;
        mesh(
            &mut chart,
            "assistance mode",
            "changes of recognised target per trial",
            false,
            true,
        )?;
        let labels: Vec<String> = self
            .modes
            .iter()
            .map(|m| match m {
                Mode::Unassisted => "unassisted".to_string(),
                Mode::MaxProjection => "max. projection".to_string(),
                Mode::Hmm => "HMM".to_string(),
                Mode::Oracle => "oracle".to_string(),
            })
            .collect();
        category_labels(root, &chart, &labels)?;
        for g in groups {
            let Some(mi) = self.modes.iter().position(|m| *m == g.mode) else {
                continue;
            };
            for (dx, values, m, col) in [
                (-0.19, &g.hmm_values, &g.hmm, HMM_COLOUR),
                (
                    0.19,
                    &g.max_projection_values,
                    &g.max_projection,
                    MAX_PROJECTION_COLOUR,
                ),
            ] {
                let x0 = mi as f64 + dx;
                let n = values.len();
                for (j, v) in values.iter().enumerate() {
                    let pos = chart.backend_coord(&(x0 - 0.07 + spread(j, n, 0.05), *v));
                    root.draw(&Circle::new(pos, 5, col.mix(0.7).stroke_width(2)))
                        .s()?;
                }
                mean_with_bar(root, &chart, x0 + 0.05, m, col)?;
            }
        }
        Ok(())
    }
}

impl Figure for FluctuationFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1700, 900)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> R {
        let legend = [
            (
                "HMM recogniser: mean, 95% CI".to_string(),
                Glyph::MeanBar(HMM_COLOUR),
            ),
            (
                "maximum projection: mean, 95% CI".to_string(),
                Glyph::MeanBar(MAX_PROJECTION_COLOUR),
            ),
            ("one trial".to_string(), Glyph::Hollow(MID)),
        ];
        let body = frame(
            root,
            "Recognition fluctuations per assistance mode",
            &legend,
            &self.notes(),
        )?;
        let y_max = nice_max(
            self.groups
                .iter()
                .flat_map(|g| {
                    g.hmm_values
                        .iter()
                        .chain(&g.max_projection_values)
                        .copied()
                        .chain([g.hmm.high, g.max_projection.high])
                })
                .filter(|v| v.is_finite())
                .fold(0.0, f64::max),
        );
        let k = self.skills.len().max(1);
        let panels = body.split_evenly((1, k));
        for (panel, skill) in panels.iter().zip(&self.skills) {
            self.panel(root, panel, skill, y_max)?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------

/// Figure 4: accuracy against normalised trial time.
pub(crate) struct AccuracyFigure<'a> {
    curve: &'a AccuracyCurve,
}

impl<'a> AccuracyFigure<'a> {
    pub(crate) fn new(curve: &'a AccuracyCurve) -> Self {
        Self { curve }
    }

    pub(crate) fn caption(&self) -> String {
        format!(
            "Recognition accuracy against normalised trial time (t / T, {} bins), mean over {} trials of every mode with its 95% confidence band: the true target (left) and the true object (right).",
            self.curve.bins, self.curve.trials
        )
    }

    pub(crate) fn notes(&self) -> Vec<String> {
        vec![format!(
            "Each trial's accuracy per bin (fraction of its ticks in the bin whose answer is right; no answer counts as wrong), averaged over {} trials of every mode; T: the trial's completion time.",
            self.curve.trials
        )]
    }

    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        caption: &str,
        series: [(&[MeanInterval], RGBColor); 2],
        y_desc: &str,
    ) -> R {
        let area = panel_caption(area, caption)?;
        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN)
            .margin_right(2 * MARGIN)
            .x_label_area_size(70)
            .y_label_area_size(95)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .s()?;
        mesh(&mut chart, "normalised time t / T", y_desc, true, true)?;
        let c = self.curve;
        for (bins, col) in series {
            let pts: Vec<(f64, &MeanInterval)> = bins
                .iter()
                .enumerate()
                .filter(|(_, m)| m.mean.is_finite())
                .map(|(b, m)| (c.bin_centre(b), m))
                .collect();
            let band: Vec<(f64, f64)> = pts
                .iter()
                .map(|(x, m)| {
                    (
                        *x,
                        if m.high.is_finite() {
                            m.high.min(1.0)
                        } else {
                            m.mean
                        },
                    )
                })
                .chain(pts.iter().rev().map(|(x, m)| {
                    (
                        *x,
                        if m.low.is_finite() {
                            m.low.max(0.0)
                        } else {
                            m.mean
                        },
                    )
                }))
                .collect();
            if band.len() >= 3 {
                chart
                    .draw_series(std::iter::once(Polygon::new(band, col.mix(0.2).filled())))
                    .s()?;
            }
            chart
                .draw_series(LineSeries::new(
                    pts.iter().map(|(x, m)| (*x, m.mean)),
                    col.stroke_width(3),
                ))
                .s()?;
            chart
                .draw_series(
                    pts.iter()
                        .map(|(x, m)| Circle::new((*x, m.mean), 4, col.filled())),
                )
                .s()?;
        }
        Ok(())
    }
}

impl Figure for AccuracyFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1700, 850)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> R {
        let legend = [
            (
                "HMM: mean, 95% band".to_string(),
                Glyph::LineBand(HMM_COLOUR),
            ),
            (
                "maximum projection: mean, 95% band".to_string(),
                Glyph::LineBand(MAX_PROJECTION_COLOUR),
            ),
        ];
        let body = frame(
            root,
            "Recognition accuracy over the trial",
            &legend,
            &self.notes(),
        )?;
        let panels = body.split_evenly((1, 2));
        let c = self.curve;
        self.panel(
            &panels[0],
            "true target (object and grasp)",
            [
                (&c.hmm, HMM_COLOUR),
                (&c.max_projection, MAX_PROJECTION_COLOUR),
            ],
            "accuracy (fraction of ticks on the true target)",
        )?;
        self.panel(
            &panels[1],
            "true object (any grasp)",
            [
                (&c.hmm_object, HMM_COLOUR),
                (&c.max_projection_object, MAX_PROJECTION_COLOUR),
            ],
            "accuracy (fraction of ticks on the true object)",
        )
    }
}

// ---------------------------------------------------------------------------------------------

/// Figure 5: the tool path from above and from the side.
pub(crate) struct PathFigure<'a> {
    set: &'a PathSet,
    /// The side view's horizontal axis: 0 (x) or 1 (y).
    side_axis: usize,
}

const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

/// The 2-D outline of an object seen along the missing axis of `(a, b)`: the convex hull of
/// its points projected onto axes `a` and `b`.
pub(crate) fn silhouette(
    shape: &Shape,
    position: [f64; 3],
    quaternion_xyzw: [f64; 4],
    (a, b): (usize, usize),
) -> Vec<(f64, f64)> {
    let [qx, qy, qz, qw] = quaternion_xyzw;
    let q = UnitQuaternion::from_quaternion(Quaternion::new(qw, qx, qy, qz));
    let p = Vector3::from(position);
    let mut pts: Vec<Vector3<f64>> = Vec::new();
    let ring = |r: f64, z: f64, out: &mut Vec<Vector3<f64>>| {
        for k in 0..48 {
            let phi = k as f64 / 48.0 * std::f64::consts::TAU;
            out.push(Vector3::new(r * phi.cos(), r * phi.sin(), z));
        }
    };
    match *shape {
        Shape::Cylinder { radius_m, height_m } => {
            ring(radius_m, -height_m / 2.0, &mut pts);
            ring(radius_m, height_m / 2.0, &mut pts);
        }
        Shape::Sphere { radius_m } => {
            // A sphere's outline is a circle whatever its orientation.
            let mut out = Vec::new();
            for k in 0..64 {
                let phi = k as f64 / 64.0 * std::f64::consts::TAU;
                out.push((
                    position[a] + radius_m * phi.cos(),
                    position[b] + radius_m * phi.sin(),
                ));
            }
            return out;
        }
        Shape::Box { size_m } => {
            for i in 0..8 {
                let s = |bit: usize, k: usize| {
                    if i & bit == 0 {
                        -size_m[k] / 2.0
                    } else {
                        size_m[k] / 2.0
                    }
                };
                pts.push(Vector3::new(s(1, 0), s(2, 1), s(4, 2)));
            }
        }
    }
    let projected: Vec<(f64, f64)> = pts
        .iter()
        .map(|v| {
            let w = p + q * v;
            (w[a], w[b])
        })
        .collect();
    convex_hull(projected)
}

/// The convex hull of `pts` in counter-clockwise order (Andrew's monotone chain).
pub(crate) fn convex_hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.retain(|p| p.0.is_finite() && p.1.is_finite());
    pts.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * pts.len());
    for &p in &pts {
        while hull.len() >= 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    let lower = hull.len() + 1;
    for &p in pts.iter().rev().skip(1) {
        while hull.len() >= lower && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    // The chain ends where it began.
    hull.pop();
    hull
}

/// Where a label beside the point `pos` goes: right of it, unless the point is in the right
/// quarter of the plot, so that it stays inside the plot.
fn beside<DB: DrawingBackend>(chart: &Chart<'_, DB>, pos: (i32, i32), gap: i32) -> (i32, HPos) {
    let (xs, _) = chart.plotting_area().get_pixel_range();
    if pos.0 > xs.start + 3 * (xs.end - xs.start) / 4 {
        (pos.0 - gap, HPos::Right)
    } else {
        (pos.0 + gap, HPos::Left)
    }
}

/// The table as a rectangle on axes `(a, b)`.
fn table_outline(layout: &SceneLayout, (a, b): (usize, usize)) -> [(f64, f64); 2] {
    let c = layout.table.top_centre_m;
    let s = layout.table.size_m;
    let lo = |k: usize| {
        if k == 2 {
            c[2] - s[2]
        } else {
            c[k] - s[k] / 2.0
        }
    };
    let hi = |k: usize| if k == 2 { c[2] } else { c[k] + s[k] / 2.0 };
    [(lo(a), lo(b)), (hi(a), hi(b))]
}

impl<'a> PathFigure<'a> {
    pub(crate) fn new(set: &'a PathSet) -> Self {
        let extent = |k: usize| {
            let (lo, hi) = set
                .paths
                .iter()
                .flat_map(|p| p.points.iter().map(move |q| q[k]))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                });
            hi - lo
        };
        let side_axis = if extent(1) > extent(0) { 1 } else { 0 };
        Self { set, side_axis }
    }

    fn modes(&self) -> Vec<Mode> {
        Mode::ALL
            .into_iter()
            .filter(|m| self.set.paths.iter().any(|p| p.trial.mode == *m))
            .collect()
    }

    pub(crate) fn caption(&self) -> String {
        let s = &self.set.selection;
        format!(
            "Tool path of subject {} towards {} in every mode, from above (x-y) and from the side ({}-z), in the arm's base frame, with the table, objects and targets to scale.",
            s.subject, s.target, AXIS_NAMES[self.side_axis]
        )
    }

    pub(crate) fn notes(&self) -> Vec<String> {
        let mut notes = Vec::new();
        if self.set.layout.is_none() {
            notes.push(
                "The manifest has no scene layout: the table, objects and targets are not drawn."
                    .into(),
            );
        }
        let reps = self
            .set
            .paths
            .iter()
            .filter(|p| p.trial.mode == self.set.paths[0].trial.mode)
            .count();
        let mut outcome: Vec<String> = Vec::new();
        for p in &self.set.paths {
            outcome.push(format!(
                "{} {}",
                mode_label(p.trial.mode),
                if p.trial.success {
                    format!("done in {:.1} s", p.trial.completion_time_s)
                } else {
                    format!("timed out ({:.0} s)", p.trial.completion_time_s)
                }
            ));
        }
        if reps <= 1 {
            notes.push(format!("Trials: {}.", outcome.join("; ")));
        } else {
            notes.push(format!(
                "{reps} repetitions per mode, drawn in the mode's colour."
            ));
        }
        notes
    }

    /// Data bounds on axes `(a, b)`: paths, targets, objects, the table.
    fn bounds(&self, (a, b): (usize, usize)) -> (f64, f64, f64, f64) {
        let mut pts: Vec<(f64, f64)> = self
            .set
            .paths
            .iter()
            .flat_map(|p| p.points.iter().map(|q| (q[a], q[b])))
            .collect();
        if let Some(l) = &self.set.layout {
            for o in &l.objects {
                pts.extend(silhouette(
                    &o.shape,
                    o.position_m,
                    o.quaternion_xyzw,
                    (a, b),
                ));
            }
            pts.extend(l.targets.iter().map(|t| (t.position_m[a], t.position_m[b])));
            pts.extend(table_outline(l, (a, b)));
        }
        let mut bx = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for (x, y) in pts {
            if x.is_finite() && y.is_finite() {
                bx = (bx.0.min(x), bx.1.max(x), bx.2.min(y), bx.3.max(y));
            }
        }
        if !bx.0.is_finite() {
            return (0.0, 1.0, 0.0, 1.0);
        }
        bx
    }

    #[allow(clippy::too_many_arguments)]
    fn panel<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
        caption: &str,
        axes: (usize, usize),
    ) -> R {
        let area = panel_caption(area, caption)?;
        let (w, h) = area.dim_in_pixel();
        let (xl, yl) = (70u32, 110u32);
        let pw = w.saturating_sub(yl + 2 * MARGIN).max(10) as f64;
        let ph = h.saturating_sub(xl + 2 * MARGIN).max(10) as f64;
        let (x0, x1, y0, y1) = self.bounds(axes);
        // Equal scale on both axes: widen the narrower range about its centre.
        let pad = 0.04 * (x1 - x0).max(y1 - y0).max(0.05);
        let (mut x0, mut x1, mut y0, mut y1) = (x0 - pad, x1 + pad, y0 - pad, y1 + pad);
        let scale = ((x1 - x0) / pw).max((y1 - y0) / ph);
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        x0 = cx - scale * pw / 2.0;
        x1 = cx + scale * pw / 2.0;
        y0 = cy - scale * ph / 2.0;
        y1 = cy + scale * ph / 2.0;
        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN)
            .x_label_area_size(xl)
            .y_label_area_size(yl)
            .build_cartesian_2d(x0..x1, y0..y1)
            .s()?;
        mesh(
            &mut chart,
            &format!("{} (m)", AXIS_NAMES[axes.0]),
            &format!("{} (m)", AXIS_NAMES[axes.1]),
            true,
            true,
        )?;
        let truth = &self.set.selection.target;
        if let Some(l) = &self.set.layout {
            let [p, q] = table_outline(l, axes);
            chart
                .draw_series([
                    Rectangle::new([p, q], RGBColor(0xf3, 0xf0, 0xe8).filled()),
                    Rectangle::new([p, q], RGBColor(0xb8, 0xb0, 0xa0).stroke_width(1)),
                ])
                .s()?;
            for o in &l.objects {
                let outline = silhouette(&o.shape, o.position_m, o.quaternion_xyzw, axes);
                let is_truth = object_of(truth) == o.id;
                let fill = if is_truth {
                    RGBColor(0xbb, 0xbb, 0xbb)
                } else {
                    RGBColor(0xd8, 0xd8, 0xd8)
                };
                chart
                    .draw_series(std::iter::once(Polygon::new(
                        outline.clone(),
                        fill.filled(),
                    )))
                    .s()?;
                let mut closed = outline;
                if let Some(first) = closed.first().copied() {
                    closed.push(first);
                }
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        closed,
                        DARK.stroke_width(1),
                    )))
                    .s()?;
            }
            // Other targets faint, the true one bold; object ids on the top view.
            chart
                .draw_series(l.targets.iter().filter(|t| t.label != *truth).map(|t| {
                    Cross::new(
                        (t.position_m[axes.0], t.position_m[axes.1]),
                        4,
                        MID.stroke_width(1),
                    )
                }))
                .s()?;
        }
        for mode in self.modes() {
            let col = mode_colour(mode);
            for p in self.set.paths.iter().filter(|p| p.trial.mode == mode) {
                chart
                    .draw_series(LineSeries::new(
                        p.points.iter().map(|q| (q[axes.0], q[axes.1])),
                        col.mix(0.9).stroke_width(2),
                    ))
                    .s()?;
            }
        }
        for p in &self.set.paths {
            if let Some(last) = p.points.last() {
                let pos = chart.backend_coord(&(last[axes.0], last[axes.1]));
                root.draw(&Circle::new(pos, 6, mode_colour(p.trial.mode).filled()))
                    .s()?;
                root.draw(&Circle::new(pos, 6, BLACK.stroke_width(1))).s()?;
            }
        }
        if let Some(first) = self.set.paths.first().and_then(|p| p.points.first()) {
            let pos = chart.backend_coord(&(first[axes.0], first[axes.1]));
            root.draw(&TriangleMarker::new(pos, 10, BLACK.filled()))
                .s()?;
            let (x, h) = beside(&chart, pos, 14);
            root.draw(&Text::new(
                "start",
                (x, pos.1),
                aligned(TICK, h, VPos::Center),
            ))
            .s()?;
        }
        if let Some(l) = &self.set.layout {
            for o in &l.objects {
                if axes == (0, 1) {
                    let pos = chart.backend_coord(&(o.position_m[0], o.position_m[1]));
                    root.draw(&Text::new(
                        o.id.clone(),
                        (pos.0, pos.1),
                        aligned(TICK * 0.8, HPos::Center, VPos::Center).color(&DARK),
                    ))
                    .s()?;
                }
            }
            if let Some(t) = l.targets.iter().find(|t| t.label == *truth) {
                let pos = chart.backend_coord(&(t.position_m[axes.0], t.position_m[axes.1]));
                root.draw(&Cross::new(pos, 9, BLACK.stroke_width(3))).s()?;
                let (x, h) = beside(&chart, pos, 14);
                root.draw(&Text::new(
                    t.label.clone(),
                    (x, pos.1 - 14),
                    aligned(TICK, h, VPos::Bottom),
                ))
                .s()?;
            }
        }
        Ok(())
    }
}

impl Figure for PathFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1800, 950)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> R {
        let s = &self.set.selection;
        let mut legend: Vec<(String, Glyph)> = self
            .modes()
            .into_iter()
            .map(|m| (mode_label(m).to_string(), Glyph::Line(mode_colour(m))))
            .collect();
        legend.push(("start".into(), Glyph::Triangle(BLACK)));
        legend.push(("end".into(), Glyph::Dot(DARK)));
        if self.set.layout.is_some() {
            legend.push(("true target".into(), Glyph::Cross(BLACK, 3)));
            legend.push(("other targets".into(), Glyph::Cross(MID, 1)));
            legend.push(("objects".into(), Glyph::Object));
        }
        let body = frame(
            root,
            &format!("Tool path of {} towards {}", s.subject, s.target),
            &legend,
            &self.notes(),
        )?;
        let panels = body.split_evenly((1, 2));
        self.panel(root, &panels[0], "from above (x-y)", (0, 1))?;
        let side = AXIS_NAMES[self.side_axis];
        self.panel(
            root,
            &panels[1],
            &format!("from the side ({side}-z)"),
            (self.side_axis, 2),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::rgb;
    use super::*;
    use crate::report::TrialRow;

    fn trial() -> TrialRow {
        TrialRow {
            trial_id: 7,
            scene: "default".into(),
            subject: "s1".into(),
            skill: "skilled".into(),
            target: "B1/top".into(),
            mode: Mode::Hmm,
            repetition: 0,
            success: true,
            completion_time_s: 10.0,
            master_path_m: 0.0,
            slave_path_m: 0.0,
            clutches: 0,
            hmm_fluctuations: 1,
            max_projection_fluctuations: 3,
            hmm_accuracy: 0.5,
            hmm_object_accuracy: 0.5,
            max_projection_accuracy: 0.2,
            max_projection_object_accuracy: 0.2,
            hmm_time_to_stable_s: 5.0,
            max_projection_time_to_stable_s: 8.0,
            final_position_error_m: 0.0,
            contact_ticks: 0,
            objects_knocked: 0,
        }
    }

    /// Distinct colours, the fraction of non-white pixels, and whether `colour` occurs.
    fn inspect(buf: &[u8], colour: RGBColor) -> (usize, f64, bool) {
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

    #[test]
    fn the_timeline_draws_both_recognisers_in_their_colours() {
        let run = |a: f64, b: f64, t: usize| AnswerRun {
            start_s: a,
            end_s: b,
            target: t,
        };
        let data = Timeline {
            trial: trial(),
            targets: vec!["C1/top".into(), "B1/top".into(), "B1/side".into()],
            true_target: 1,
            hmm: vec![run(0.0, 5.0, 0), run(5.0, 10.0, 1)],
            max_projection: vec![run(0.0, 2.0, 2), run(2.0, 4.0, 0), run(4.0, 10.0, 1)],
            end_s: 10.0,
        };
        let buf = rgb(&TimelineFigure::new(&data));
        let (colours, ink, hmm) = inspect(&buf, HMM_COLOUR);
        assert!(colours > 50, "{colours} colours");
        assert!(ink > 0.03, "{ink} of the pixels drawn");
        assert!(hmm, "no pixel in the HMM colour");
        assert!(
            inspect(&buf, MAX_PROJECTION_COLOUR).2,
            "no maximum-projection pixel"
        );
    }

    #[test]
    fn the_accuracy_figure_is_not_blank() {
        let m = |v: f64| MeanInterval {
            n: 3,
            mean: v,
            low: v - 0.1,
            high: v + 0.1,
        };
        let bins: Vec<MeanInterval> = (0..10).map(|b| m(0.05 * b as f64 + 0.2)).collect();
        let curve = AccuracyCurve {
            bins: 10,
            trials: 3,
            hmm: bins.clone(),
            hmm_object: bins.clone(),
            max_projection: bins.iter().map(|x| m(x.mean / 2.0)).collect(),
            max_projection_object: bins,
        };
        let buf = rgb(&AccuracyFigure::new(&curve));
        let (colours, ink, hmm) = inspect(&buf, HMM_COLOUR);
        assert!(
            colours > 50 && ink > 0.03 && hmm,
            "{colours} colours, {ink} ink"
        );
    }

    #[test]
    fn a_rotated_box_seen_from_above_is_its_rotated_rectangle() {
        // A 0.2 x 0.1 box turned 90 degrees about z: 0.1 wide in x, 0.2 in y.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let outline = silhouette(
            &Shape::Box {
                size_m: [0.2, 0.1, 0.05],
            },
            [1.0, 2.0, 0.0],
            [0.0, 0.0, h, h],
            (0, 1),
        );
        assert_eq!(outline.len(), 4);
        let xs: Vec<f64> = outline.iter().map(|p| p.0).collect();
        let ys: Vec<f64> = outline.iter().map(|p| p.1).collect();
        let span = |v: &[f64]| {
            v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                - v.iter().cloned().fold(f64::INFINITY, f64::min)
        };
        assert!((span(&xs) - 0.1).abs() < 1e-12);
        assert!((span(&ys) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn an_upright_cylinder_from_the_side_is_a_rectangle() {
        let outline = silhouette(
            &Shape::Cylinder {
                radius_m: 0.03,
                height_m: 0.1,
            },
            [0.0, 0.0, 0.5],
            [0.0, 0.0, 0.0, 1.0],
            (0, 2),
        );
        assert_eq!(outline.len(), 4, "{outline:?}");
        let zs: Vec<f64> = outline.iter().map(|p| p.1).collect();
        assert!(zs
            .iter()
            .all(|z| (z - 0.45).abs() < 1e-12 || (z - 0.55).abs() < 1e-12));
    }

    #[test]
    fn tick_labels_use_the_decimals_they_need() {
        assert_eq!(format_tick(10.0), "10");
        assert_eq!(format_tick(0.5), "0.5");
        assert_eq!(format_tick(0.25), "0.25");
        assert_eq!(format_tick(-0.0), "0");
    }
}
