//! Figure 2: completion time per subject and mode, mean with its 95% interval and every trial
//! as a point.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use crate::report::Results;
use crate::study::Mode;

use super::data::CompletionGroup;
use super::layout::{
    categories, category_labels, frame, mean_with_bar, mesh, modes_shown, nice_max, spread, Glyph,
    R,
};
use super::style::{aligned, mode_colour, mode_label, DARK, MARGIN, MID, TICK};
use super::Figure;

/// Figure 2: completion time per subject and mode.
pub(crate) struct CompletionFigure<'a> {
    groups: &'a [CompletionGroup],
    subjects: Vec<String>,
    modes: Vec<Mode>,
    timeout_s: Option<f64>,
}

impl<'a> CompletionFigure<'a> {
    pub(crate) fn new(results: &Results, groups: &'a [CompletionGroup]) -> Self {
        Self {
            groups,
            subjects: categories(groups.iter().map(|g| &g.subject)),
            modes: modes_shown(|m| groups.iter().any(|g| g.mode == m)),
            timeout_s: Some(results.manifest.study.task.timeout_s),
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
            .build_cartesian_2d(-0.5..(ns as f64 - 0.5), 0.0..y_max)?;
        mesh(&mut chart, "subject", "completion time (s)", false, true)?;
        category_labels(root, &chart, &self.subjects)?;
        for i in 1..ns {
            let x = i as f64 - 0.5;
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(x, 0.0), (x, y_max)],
                MID.mix(0.4).stroke_width(1),
            )))?;
        }
        if let Some(t) = self.timeout_s {
            chart.draw_series(std::iter::once(DashedPathElement::new(
                vec![(-0.5, t), (ns as f64 - 0.5, t)],
                8,
                6,
                MID.stroke_width(2),
            )))?;
            let (px, py) = chart.backend_coord(&(ns as f64 - 0.5, t));
            for (dy, text) in [(-13, "timeout".to_string()), (13, format!("({t:.0} s)"))] {
                root.draw(&Text::new(
                    text,
                    (px + 8, py + dy),
                    aligned(TICK, HPos::Left, VPos::Center).color(&DARK),
                ))?;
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
                    root.draw(&Circle::new(pos, 6, col.mix(0.85).filled()))?;
                } else {
                    root.draw(&Circle::new(pos, 6, col.stroke_width(2)))?;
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
            ))?;
        }
        Ok(())
    }
}
