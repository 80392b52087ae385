//! Figure 4: recognition accuracy against normalised trial time, every recogniser, mean with a
//! 95% band; true target and true object.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::report::stats::MeanInterval;

use super::data::AccuracyCurve;
use super::layout::{frame, mesh, panel_caption, Glyph, R};
use super::style::{recognizer_colour, recognizer_label, MARGIN};
use super::Figure;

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
            "Each trial's accuracy per bin (fraction of its answered ticks in the bin whose answer is right; a tick without an answer is left out, and a bin without one leaves the trial out), averaged over {} trials of every mode; T: the trial's completion time.",
            self.curve.trials
        )]
    }

    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        caption: &str,
        series: Vec<(&[MeanInterval], RGBColor)>,
        y_desc: &str,
    ) -> R {
        let area = panel_caption(area, caption)?;
        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN)
            .margin_right(2 * MARGIN)
            .x_label_area_size(70)
            .y_label_area_size(95)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)?;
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
                chart.draw_series(std::iter::once(Polygon::new(band, col.mix(0.2).filled())))?;
            }
            chart.draw_series(LineSeries::new(
                pts.iter().map(|(x, m)| (*x, m.mean)),
                col.stroke_width(3),
            ))?;
            chart.draw_series(
                pts.iter()
                    .map(|(x, m)| Circle::new((*x, m.mean), 4, col.filled())),
            )?;
        }
        Ok(())
    }
}

impl Figure for AccuracyFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1700, 850)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> R {
        let legend: Vec<(String, Glyph)> = self
            .curve
            .recognizers
            .iter()
            .map(|r| {
                (
                    format!("{}: mean, 95% band", recognizer_label(r.kind)),
                    Glyph::LineBand(recognizer_colour(r.kind)),
                )
            })
            .collect();
        let body = frame(
            root,
            "Recognition accuracy over the trial",
            &legend,
            &self.notes(),
        )?;
        let panels = body.split_evenly((1, 2));
        let c = self.curve;
        let series = |object: bool| -> Vec<(&[MeanInterval], RGBColor)> {
            c.recognizers
                .iter()
                .map(|r| {
                    let bins = if object { &r.object } else { &r.target };
                    (bins.as_slice(), recognizer_colour(r.kind))
                })
                .collect()
        };
        self.panel(
            &panels[0],
            "true target (object and grasp)",
            series(false),
            "accuracy (fraction of ticks on the true target)",
        )?;
        self.panel(
            &panels[1],
            "true object (any grasp)",
            series(true),
            "accuracy (fraction of ticks on the true object)",
        )
    }
}

#[cfg(test)]
mod tests {
    use super::super::render::testing::{inspect, rgb};
    use super::*;
    use crate::intent::RecognizerKind;

    #[test]
    fn the_accuracy_figure_is_not_blank() {
        let m = |v: f64| MeanInterval {
            n: 3,
            mean: v,
            low: v - 0.1,
            high: v + 0.1,
        };
        let bins: Vec<MeanInterval> = (0..10).map(|b| m(0.05 * b as f64 + 0.2)).collect();
        let of = |kind, scale: f64| super::super::data::RecognizerAccuracy {
            kind,
            target: bins.iter().map(|x| m(x.mean * scale)).collect(),
            object: bins.clone(),
        };
        let curve = AccuracyCurve {
            bins: 10,
            trials: 3,
            recognizers: vec![
                of(RecognizerKind::Hmm, 1.0),
                of(RecognizerKind::MaxProjection, 0.5),
                of(RecognizerKind::Goal, 0.8),
            ],
        };
        let buf = rgb(&AccuracyFigure::new(&curve));
        let (colours, ink, hmm) = inspect(&buf, recognizer_colour(RecognizerKind::Hmm));
        assert!(
            colours > 50 && ink > 0.03 && hmm,
            "{colours} colours, {ink} ink"
        );
        for kind in [RecognizerKind::MaxProjection, RecognizerKind::Goal] {
            assert!(
                inspect(&buf, recognizer_colour(kind)).2,
                "no {kind:?} pixel"
            );
        }
    }
}
