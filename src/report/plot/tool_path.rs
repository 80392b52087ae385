//! Figure 5: the tool path from above and from the side, one subject and target, every mode,
//! with the table, objects and targets drawn to scale.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use crate::scene::silhouette;
use crate::study::{Mode, SceneLayout};

use super::data::{object_of, PathSet};
use super::layout::{frame, mesh, modes_shown, panel_caption, Chart, Glyph, R};
use super::style::{aligned, mode_colour, mode_label, DARK, MARGIN, MID, TICK};
use super::Figure;

/// Figure 5: the tool path from above and from the side.
pub(crate) struct PathFigure<'a> {
    set: &'a PathSet,
    /// The side view's horizontal axis: 0 (x) or 1 (y).
    side_axis: usize,
}

const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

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
        modes_shown(|m| self.set.paths.iter().any(|p| p.trial.mode == m))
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
            .build_cartesian_2d(x0..x1, y0..y1)?;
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
            chart.draw_series([
                Rectangle::new([p, q], RGBColor(0xf3, 0xf0, 0xe8).filled()),
                Rectangle::new([p, q], RGBColor(0xb8, 0xb0, 0xa0).stroke_width(1)),
            ])?;
            for o in &l.objects {
                let outline = silhouette(&o.shape, o.position_m, o.quaternion_xyzw, axes);
                let is_truth = object_of(truth) == o.id;
                let fill = if is_truth {
                    RGBColor(0xbb, 0xbb, 0xbb)
                } else {
                    RGBColor(0xd8, 0xd8, 0xd8)
                };
                chart.draw_series(std::iter::once(Polygon::new(
                    outline.clone(),
                    fill.filled(),
                )))?;
                let mut closed = outline;
                if let Some(first) = closed.first().copied() {
                    closed.push(first);
                }
                chart.draw_series(std::iter::once(PathElement::new(
                    closed,
                    DARK.stroke_width(1),
                )))?;
            }
            // Other targets faint, the true one bold; object ids on the top view.
            chart.draw_series(l.targets.iter().filter(|t| t.label != *truth).map(|t| {
                Cross::new(
                    (t.position_m[axes.0], t.position_m[axes.1]),
                    4,
                    MID.stroke_width(1),
                )
            }))?;
        }
        for mode in self.modes() {
            let col = mode_colour(mode);
            for p in self.set.paths.iter().filter(|p| p.trial.mode == mode) {
                chart.draw_series(LineSeries::new(
                    p.points.iter().map(|q| (q[axes.0], q[axes.1])),
                    col.mix(0.9).stroke_width(2),
                ))?;
            }
        }
        for p in &self.set.paths {
            if let Some(last) = p.points.last() {
                let pos = chart.backend_coord(&(last[axes.0], last[axes.1]));
                root.draw(&Circle::new(pos, 6, mode_colour(p.trial.mode).filled()))?;
                root.draw(&Circle::new(pos, 6, BLACK.stroke_width(1)))?;
            }
        }
        if let Some(first) = self.set.paths.first().and_then(|p| p.points.first()) {
            let pos = chart.backend_coord(&(first[axes.0], first[axes.1]));
            root.draw(&TriangleMarker::new(pos, 10, BLACK.filled()))?;
            let (x, h) = beside(&chart, pos, 14);
            root.draw(&Text::new(
                "start",
                (x, pos.1),
                aligned(TICK, h, VPos::Center),
            ))?;
        }
        if let Some(l) = &self.set.layout {
            for o in &l.objects {
                if axes == (0, 1) {
                    let pos = chart.backend_coord(&(o.position_m[0], o.position_m[1]));
                    root.draw(&Text::new(
                        o.id.clone(),
                        (pos.0, pos.1),
                        aligned(TICK * 0.8, HPos::Center, VPos::Center).color(&DARK),
                    ))?;
                }
            }
            if let Some(t) = l.targets.iter().find(|t| t.label == *truth) {
                let pos = chart.backend_coord(&(t.position_m[axes.0], t.position_m[axes.1]));
                root.draw(&Cross::new(pos, 9, BLACK.stroke_width(3)))?;
                let (x, h) = beside(&chart, pos, 14);
                root.draw(&Text::new(
                    t.label.clone(),
                    (x, pos.1 - 14),
                    aligned(TICK, h, VPos::Bottom),
                ))?;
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
