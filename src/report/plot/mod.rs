//! The study's figures, as SVG and PNG, from a results folder alone.
//!
//! 1. `recognition-trial-<id>`: the recognised target over time in one trial, HMM and maximum
//!    projection side by side, the true target shaded (the excerpt's Figure 44).
//! 2. `completion-time`: completion time per subject and mode, mean with its 95% interval and
//!    every trial as a point (filled: success, hollow: timed out).
//! 3. `fluctuations`: changes of the recognised target per trial, per mode, both recognisers,
//!    skilled and unskilled subjects apart.
//! 4. `accuracy`: recognition accuracy against normalised trial time, both recognisers, mean
//!    with a 95% band; true target and true object.
//! 5. `tool-path`: the tool path from above and from the side, one subject and target, every
//!    mode, with the table, objects and targets drawn to scale.
//!
//! Every figure uses one palette: a colour per mode ([`mode_colour`]) and a colour per
//! recogniser ([`HMM_COLOUR`], [`MAX_PROJECTION_COLOUR`], the colours of the modes that assist
//! with them). Text is drawn in DejaVu Sans, bundled and registered once as `sans-serif`; no
//! system font is ever looked up. Files are written under a temporary name and renamed, so a
//! figure on disk is always whole.
//!
//! Each figure is a struct holding its data and implementing `Figure`, so the same code draws
//! the SVG and the PNG; its numbers come from [`data`]. The files:
//! - `data.rs`: the figures' numbers, gathered in one pass over `ticks.csv`;
//! - `style.rs`: the bundled font, the palette, text sizes and tick labels;
//! - `layout.rs`: the frame (title, legend, notes), panel captions, axes and interval marks;
//! - `render.rs`: drawing a figure on a backend and writing it;
//! - `timeline.rs`, `completion.rs`, `fluctuations.rs`, `accuracy.rs`, `tool_path.rs`: one
//!   figure each (the objects' outlines in the tool-path figure come from `scene`).

mod accuracy;
mod completion;
pub mod data;
mod fluctuations;
mod layout;
mod render;
mod style;
mod timeline;
mod tool_path;

use std::path::{Path, PathBuf};

use super::{ReportError, Results, TickRow, TrialRow};

use render::io_error;
pub(crate) use render::{write_figure, Figure};
pub use style::{mode_colour, mode_label, register_font, HMM_COLOUR, MAX_PROJECTION_COLOUR};

pub use data::{
    accuracy_curve, completion_summary, default_timeline_trials, fluctuation_summary, thin_path,
    timelines, tool_paths, trial_accuracy_bins, AccuracyCurve, AnswerRun, CompletionGroup,
    CompletionPoint, FluctuationGroup, PathSelection, PathSet, Timeline, ToolPath,
    TrialAccuracyBins,
};

/// What to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOptions {
    /// The trial of the recognition timeline and whose subject and target the tool-path
    /// figure shows (None: the defaults of [`default_timeline_trials`] and
    /// [`PathSelection::default_for`]).
    pub trial: Option<u64>,
    /// Bins of normalised time in the accuracy figure.
    pub accuracy_bins: usize,
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self {
            trial: None,
            accuracy_bins: 20,
        }
    }
}

/// One figure as written.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureFiles {
    /// File stem (`completion-time`).
    pub name: String,
    /// A one-sentence caption for reports.
    pub caption: String,
    /// The SVG file.
    pub svg: PathBuf,
    /// The PNG file.
    pub png: PathBuf,
    /// What the figure says about data it could not draw (also printed on the figure).
    pub notes: Vec<String>,
}

impl FigureFiles {
    fn new(
        name: impl Into<String>,
        caption: String,
        notes: Vec<String>,
        (svg, png): (PathBuf, PathBuf),
    ) -> Self {
        Self {
            name: name.into(),
            caption,
            svg,
            png,
            notes,
        }
    }
}

/// What `plot_all` made.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlotSummary {
    /// The figures written, in order.
    pub figures: Vec<FigureFiles>,
    /// Figures not drawn, with the reason.
    pub skipped: Vec<(String, String)>,
}

impl PlotSummary {
    /// Every file written (SVG then PNG, figure by figure).
    pub fn paths(&self) -> Vec<PathBuf> {
        self.figures
            .iter()
            .flat_map(|f| [f.svg.clone(), f.png.clone()])
            .collect()
    }
}

/// Progress of `plot_all_with`.
#[derive(Debug, Clone, Copy)]
pub enum PlotEvent<'a> {
    /// A file was written.
    Written(&'a Path),
    /// A figure was not drawn, and why.
    Skipped {
        /// The figure.
        figure: &'a str,
        /// Why.
        reason: &'a str,
    },
}

/// Draws every figure of `results` into `out_dir` (created if missing). See the module
/// documentation for the figures.
pub fn plot_all(
    results: &Results,
    out_dir: &Path,
    options: &PlotOptions,
) -> Result<PlotSummary, ReportError> {
    plot_all_with(results, out_dir, options, &mut |_| {})
}

/// [`plot_all`], telling `progress` of every file written and figure skipped.
pub fn plot_all_with(
    results: &Results,
    out_dir: &Path,
    options: &PlotOptions,
    progress: &mut dyn FnMut(PlotEvent<'_>),
) -> Result<PlotSummary, ReportError> {
    plot_all_visiting(results, out_dir, options, progress, &mut |_, _| {})
}

/// [`plot_all_with`], also handing every trial's ticks to `also` in the same pass over
/// `ticks.csv` (so a report drawn with the figures reads the ticks once).
pub fn plot_all_visiting(
    results: &Results,
    out_dir: &Path,
    options: &PlotOptions,
    progress: &mut dyn FnMut(PlotEvent<'_>),
    also: &mut dyn FnMut(&TrialRow, &[TickRow]),
) -> Result<PlotSummary, ReportError> {
    register_font()?;
    let timeline_ids = match options.trial {
        Some(id) => {
            if results.trial(id).is_none() {
                return Err(data::unknown_trial(results, id));
            }
            vec![id]
        }
        None => default_timeline_trials(results),
    };
    let selection = match options.trial {
        Some(id) => PathSelection::like_trial(results, id)?,
        None => PathSelection::default_for(results)?,
    };
    // One pass over ticks.csv feeds the three figures that need ticks.
    let mut timeline_acc = data::TimelineAccumulator::new(results, &timeline_ids)?;
    let mut accuracy_acc = data::AccuracyAccumulator::new(options.accuracy_bins)?;
    let mut path_acc = data::PathAccumulator::new(results, selection)?;
    results.for_each_trial_ticks(
        |_| true,
        |t, ticks| {
            timeline_acc.visit(results, t, ticks)?;
            accuracy_acc.visit(results, t, ticks)?;
            path_acc.visit(t, ticks);
            also(t, ticks);
            Ok(())
        },
    )?;
    std::fs::create_dir_all(out_dir).map_err(|cause| ReportError::Io {
        path: out_dir.to_path_buf(),
        cause,
    })?;
    remove_stale_figures(out_dir)?;
    let mut summary = PlotSummary::default();
    fn skip(
        summary: &mut PlotSummary,
        progress: &mut dyn FnMut(PlotEvent<'_>),
        figure: &str,
        reason: String,
    ) {
        progress(PlotEvent::Skipped {
            figure,
            reason: &reason,
        });
        summary.skipped.push((figure.to_string(), reason));
    }
    let mut written: Vec<FigureFiles> = Vec::new();

    for timeline in timeline_acc.finish(results)? {
        let fig = timeline::TimelineFigure::new(&timeline);
        let name = format!("recognition-trial-{}", timeline.trial.trial_id);
        let files = write_figure(out_dir, &name, &fig, progress)?;
        written.push(FigureFiles::new(name, fig.caption(), fig.notes(), files));
    }
    let completion = completion_summary(results);
    let fig = completion::CompletionFigure::new(results, &completion);
    let files = write_figure(out_dir, "completion-time", &fig, progress)?;
    written.push(FigureFiles::new(
        "completion-time",
        fig.caption(),
        fig.notes(),
        files,
    ));

    let fluctuations = fluctuation_summary(results);
    let fig = fluctuations::FluctuationFigure::new(&fluctuations);
    let files = write_figure(out_dir, "fluctuations", &fig, progress)?;
    written.push(FigureFiles::new(
        "fluctuations",
        fig.caption(),
        fig.notes(),
        files,
    ));

    match accuracy_acc.finish() {
        Ok(curve) => {
            let fig = accuracy::AccuracyFigure::new(&curve);
            let files = write_figure(out_dir, "accuracy", &fig, progress)?;
            written.push(FigureFiles::new(
                "accuracy",
                fig.caption(),
                fig.notes(),
                files,
            ));
        }
        Err(e) => skip(&mut summary, progress, "accuracy", e.to_string()),
    }
    match path_acc.finish() {
        Ok(paths) => {
            let fig = tool_path::PathFigure::new(&paths);
            let files = write_figure(out_dir, "tool-path", &fig, progress)?;
            written.push(FigureFiles::new(
                "tool-path",
                fig.caption(),
                fig.notes(),
                files,
            ));
        }
        Err(e) => skip(&mut summary, progress, "tool-path", e.to_string()),
    }
    summary.figures = written;
    Ok(summary)
}

/// The figures `plot_all` writes, by file stem (and `recognition-trial-<id>`).
const FIGURE_STEMS: [&str; 4] = ["completion-time", "fluctuations", "accuracy", "tool-path"];

/// Removes the figure files an earlier `plot` wrote into `out_dir`, so a figure that is not
/// drawn this time (another trial, data now missing) cannot pass for one of these results.
/// Other files are left alone.
fn remove_stale_figures(out_dir: &Path) -> Result<(), ReportError> {
    let entries = std::fs::read_dir(out_dir).map_err(|e| io_error(out_dir, e))?;
    for entry in entries {
        let entry = entry.map_err(|e| io_error(out_dir, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(stem) = name
            .strip_suffix(".svg")
            .or_else(|| name.strip_suffix(".png"))
        else {
            continue;
        };
        let ours = FIGURE_STEMS.contains(&stem)
            || stem
                .strip_prefix("recognition-trial-")
                .is_some_and(|id| !id.is_empty() && id.bytes().all(|b| b.is_ascii_digit()));
        if ours {
            let path = entry.path();
            std::fs::remove_file(&path).map_err(|e| io_error(&path, e))?;
        }
    }
    Ok(())
}
