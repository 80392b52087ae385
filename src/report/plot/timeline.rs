//! Figure 1: the recognised target over time in one trial, every recogniser side by side (HMM,
//! maximum projection, goal inference), the true target shaded.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::data::{object_of, AnswerRun, Timeline};
use super::layout::{frame, mesh, panel_caption, Glyph, R};
use super::style::{aligned, recognizer_colour, recognizer_label, MARGIN, MID, TICK, TRUTH};
use super::Figure;

fn changes(n: u32) -> String {
    if n == 1 {
        "1 change of answer".into()
    } else {
        format!("{n} changes of answer")
    }
}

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
            "Recognised target over time in trial {} ({}, {} mode, true target {}, {}): {}, left to right; the true target's row is shaded.",
            t.trial_id,
            t.subject,
            t.mode,
            t.target,
            self.outcome(),
            self.data
                .answers
                .iter()
                .map(|(k, _)| recognizer_label(*k))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }

    pub(crate) fn notes(&self) -> Vec<String> {
        let mut notes = Vec::new();
        for (kind, runs) in &self.data.answers {
            if runs.is_empty() {
                notes.push(format!(
                    "The {} recogniser gave no answer in this trial.",
                    recognizer_label(*kind)
                ));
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
            .build_cartesian_2d(0.0..end, -0.6..(n as f64 - 0.4))?;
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
        chart.draw_series(std::iter::once(Rectangle::new(
            [(0.0, y - 0.45), (end, y + 0.45)],
            TRUTH.mix(0.55).filled(),
        )))?;
        for i in 1..n {
            if object_of(&d.targets[i]) != object_of(&d.targets[i - 1]) {
                let y = row(i) + 0.5;
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(0.0, y), (end, y)],
                    MID.mix(0.5).stroke_width(1),
                )))?;
            }
        }
        // Jumps between answers, faint, then the answers.
        chart.draw_series(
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
        )?;
        chart.draw_series(runs.iter().map(|r| {
            PathElement::new(
                vec![
                    (r.start_s, row(r.target)),
                    (r.end_s.max(r.start_s + 0.002 * end), row(r.target)),
                ],
                colour.stroke_width(5),
            )
        }))?;
        if y_labels {
            for (i, label) in d.targets.iter().enumerate() {
                let (px, py) = chart.backend_coord(&(0.0, row(i)));
                root.draw(&Text::new(
                    label.clone(),
                    (px - 10, py),
                    aligned(TICK, HPos::Right, VPos::Center),
                ))?;
            }
        }
        Ok(())
    }
}

impl Figure for TimelineFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let rows = self.data.targets.len().max(8) as u32;
        let panels = self.data.answers.len().max(2) as u32;
        (1800 + 600 * (panels - 2), 330 + 34 * rows)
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
        let mut legend: Vec<(String, Glyph)> = self
            .data
            .answers
            .iter()
            .map(|(k, _)| {
                (
                    format!("{} answer", recognizer_label(*k)),
                    Glyph::Line(recognizer_colour(*k)),
                )
            })
            .collect();
        legend.push(("true target".to_string(), Glyph::Band(TRUTH)));
        let body = frame(root, &title, &legend, &self.notes())?;
        let (w, _) = body.dim_in_pixel();
        let k = self.data.answers.len().max(1) as i32;
        let labels_w = 175 + 2 * MARGIN as i32;
        let plot_w = (w as i32 - labels_w - 10 * (k - 1) - 2 * MARGIN as i32 * k) / k;
        let mut rest = body;
        for (i, (kind, runs)) in self.data.answers.iter().enumerate() {
            let width = if i == 0 {
                labels_w + plot_w
            } else {
                10 + 2 * MARGIN as i32 + plot_w
            };
            let (area, right) = rest.split_horizontally(width);
            let fluctuations = t.recognizer(*kind).map_or(0, |s| s.fluctuations);
            self.panel(
                root,
                &area,
                &format!(
                    "{} ({})",
                    title_case(recognizer_label(*kind)),
                    changes(fluctuations)
                ),
                runs,
                recognizer_colour(*kind),
                i == 0,
            )?;
            rest = right;
        }
        Ok(())
    }
}

/// `s` with its first letter capitalised.
fn title_case(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::super::render::testing::{inspect, rgb};
    use super::*;
    use crate::intent::RecognizerKind;
    use crate::report::{RecognizerStats, TrialRecord};
    use crate::study::Mode;

    fn trial() -> TrialRecord {
        let stats = |fluctuations, accuracy, time_to_stable_s| RecognizerStats {
            fluctuations,
            accuracy,
            object_accuracy: accuracy,
            time_to_stable_s,
            coverage: 1.0,
            late_accuracy: accuracy,
            late_object_accuracy: accuracy,
            assist_follows: 0.5,
            switch_time_s: f64::NAN,
        };
        TrialRecord {
            trial_id: 7,
            scene: "default".into(),
            subject: "s1".into(),
            target: "B1/top".into(),
            mode: Mode::Hmm,
            success: true,
            completion_time_s: 10.0,
            recognizers: [stats(1, 0.5, 5.0), stats(3, 0.2, 8.0), stats(2, 0.4, 6.0)],
            ..TrialRecord::blank()
        }
    }

    #[test]
    fn the_timeline_draws_every_recogniser_in_its_colour() {
        let run = |a: f64, b: f64, t: usize| AnswerRun {
            start_s: a,
            end_s: b,
            target: t,
        };
        let data = Timeline {
            trial: trial(),
            targets: vec!["C1/top".into(), "B1/top".into(), "B1/side".into()],
            true_target: 1,
            answers: vec![
                (
                    RecognizerKind::Hmm,
                    vec![run(0.0, 5.0, 0), run(5.0, 10.0, 1)],
                ),
                (
                    RecognizerKind::MaxProjection,
                    vec![run(0.0, 2.0, 2), run(2.0, 4.0, 0), run(4.0, 10.0, 1)],
                ),
                (
                    RecognizerKind::Goal,
                    vec![run(0.5, 3.0, 2), run(3.0, 10.0, 1)],
                ),
            ],
            end_s: 10.0,
        };
        let buf = rgb(&TimelineFigure::new(&data));
        let (colours, ink, hmm) = inspect(&buf, recognizer_colour(RecognizerKind::Hmm));
        assert!(colours > 50, "{colours} colours");
        assert!(ink > 0.03, "{ink} of the pixels drawn");
        assert!(hmm, "no pixel in the HMM colour");
        for kind in [RecognizerKind::MaxProjection, RecognizerKind::Goal] {
            assert!(
                inspect(&buf, recognizer_colour(kind)).2,
                "no {kind:?} pixel"
            );
        }
    }
}
