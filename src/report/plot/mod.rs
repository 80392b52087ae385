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

pub mod data;
mod draw;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::study::Mode;

use super::{ReportError, Results, TickRow, TrialRow};

pub use data::{
    accuracy_curve, completion_summary, default_timeline_trials, fluctuation_summary, thin_path,
    timelines, tool_paths, trial_accuracy_bins, AccuracyCurve, AnswerRun, CompletionGroup,
    CompletionPoint, FluctuationGroup, PathSelection, PathSet, Timeline, ToolPath,
    TrialAccuracyBins,
};

/// DejaVu Sans (Debian's fonts-dejavu-core; licence in `assets/fonts/LICENSE-DejaVu.txt`).
static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font as `sans-serif`, once; later calls return the first outcome.
pub fn register_font() -> Result<(), ReportError> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| "the bundled DejaVu Sans font could not be read".to_string())
    })
    .clone()
    .map_err(|message| ReportError::Plot {
        path: PathBuf::from("assets/fonts/DejaVuSans.ttf"),
        message,
    })
}

/// The colour of a mode, the same in every figure (Okabe-Ito colours, safe for colour-blind
/// readers): unassisted grey, maximum projection vermilion, HMM blue, oracle bluish green.
pub fn mode_colour(mode: Mode) -> RGBColor {
    match mode {
        Mode::Unassisted => RGBColor(0x6e, 0x6e, 0x6e),
        Mode::MaxProjection => MAX_PROJECTION_COLOUR,
        Mode::Hmm => HMM_COLOUR,
        Mode::Oracle => RGBColor(0x00, 0x9e, 0x73),
    }
}

/// The HMM recogniser's colour (that of the `hmm` mode).
pub const HMM_COLOUR: RGBColor = RGBColor(0x00, 0x72, 0xb2);
/// The maximum-projection recogniser's colour (that of the `max-projection` mode).
pub const MAX_PROJECTION_COLOUR: RGBColor = RGBColor(0xd5, 0x5e, 0x00);

/// A mode's name on figures.
pub fn mode_label(mode: Mode) -> &'static str {
    match mode {
        Mode::Unassisted => "unassisted",
        Mode::MaxProjection => "max-projection assisted",
        Mode::Hmm => "HMM assisted",
        Mode::Oracle => "oracle assisted",
    }
}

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
        let fig = draw::TimelineFigure::new(&timeline);
        let name = format!("recognition-trial-{}", timeline.trial.trial_id);
        let files = write_figure(out_dir, &name, &fig, progress)?;
        written.push(FigureFiles::new(name, fig.caption(), fig.notes(), files));
    }
    let completion = completion_summary(results);
    let fig = draw::CompletionFigure::new(results, &completion);
    let files = write_figure(out_dir, "completion-time", &fig, progress)?;
    written.push(FigureFiles::new(
        "completion-time",
        fig.caption(),
        fig.notes(),
        files,
    ));

    let fluctuations = fluctuation_summary(results);
    let fig = draw::FluctuationFigure::new(&fluctuations);
    let files = write_figure(out_dir, "fluctuations", &fig, progress)?;
    written.push(FigureFiles::new(
        "fluctuations",
        fig.caption(),
        fig.notes(),
        files,
    ));

    match accuracy_acc.finish() {
        Ok(curve) => {
            let fig = draw::AccuracyFigure::new(&curve);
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
            let fig = draw::PathFigure::new(&paths);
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

fn io_error(path: &Path, cause: std::io::Error) -> ReportError {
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
mod tests {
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

    #[test]
    fn the_bundled_font_registers_and_draws_text() {
        struct Hello;
        impl Figure for Hello {
            fn size(&self) -> (u32, u32) {
                (200, 60)
            }
            fn draw<DB: DrawingBackend>(
                &self,
                root: &DrawingArea<DB, Shift>,
            ) -> Result<(), String> {
                root.fill(&WHITE).map_err(|e| e.to_string())?;
                root.draw(&Text::new("Hello", (10, 10), ("sans-serif", 30)))
                    .map_err(|e| e.to_string())
            }
        }
        let buf = rgb(&Hello);
        let dark = buf.chunks(3).filter(|p| p[0] < 128).count();
        assert!(dark > 100, "only {dark} dark pixels: no text drawn");
    }

    #[test]
    fn modes_and_recognisers_have_distinct_colours() {
        let colours: Vec<RGBColor> = Mode::ALL.iter().map(|m| mode_colour(*m)).collect();
        for i in 0..colours.len() {
            for j in i + 1..colours.len() {
                assert_ne!(colours[i], colours[j]);
            }
        }
        assert_eq!(mode_colour(Mode::Hmm), HMM_COLOUR);
        assert_ne!(HMM_COLOUR, MAX_PROJECTION_COLOUR);
    }
}
