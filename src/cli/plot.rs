//! `intent-teleop plot RESULTS`: the study's figures, SVG and PNG, from a results folder.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use intent_teleop::report::plot::{draw_all, is_figure_file, FigureOutcome, Figures, PlotOptions};
use intent_teleop::report::Results;

use super::output::write_atomic;

/// `plot --help`: what the figures are and which trials they show by default.
pub const LONG_ABOUT: &str = "Draw the study's figures from a results folder (manifest.json, \
trials.csv, ticks.csv), each as SVG and PNG, into RESULTS/figures (or --out):

  recognition-trial-<id>  recognised target over time, HMM, maximum projection and goal inference
  completion-time         completion time per subject and mode: mean, 95% interval, every trial
  fluctuations            changes of the recognised target per mode, every recogniser, per skill
  accuracy                recognition accuracy against normalised trial time, with a 95% band
  tool-path               the tool path from above and from the side, every mode, objects to scale

Without --trial, the recognition figures show the first skilled subject's `hmm`-mode trials, one \
per true target (its first repetition), and the tool-path figure shows every trial of that \
subject towards its first target, in every mode. With --trial ID, the recognition figure shows \
that trial and the tool-path figure every trial of its subject towards its target.";

/// `plot --help`: examples.
pub const EXAMPLES: &str = "Example:
  intent-teleop plot results/demo
  intent-teleop plot results/demo --trial 13 --out /tmp/figures";

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// The results folder.
    results: PathBuf,
    /// Where to write the figures (default: RESULTS/figures).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// The trial whose recognition timeline (and subject and target's tool paths) to draw.
    #[arg(long, value_name = "ID", allow_negative_numbers = true)]
    trial: Option<u64>,
    /// Bins of normalised time in the accuracy figure.
    #[arg(
        long,
        default_value_t = 20,
        value_name = "N",
        allow_negative_numbers = true
    )]
    bins: usize,
}

pub fn run(args: PlotArgs) -> anyhow::Result<ExitCode> {
    if args.bins == 0 {
        anyhow::bail!("--bins must be at least 1");
    }
    let results = Results::load(&args.results)
        .with_context(|| format!("reading the results in {}", args.results.display()))?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| args.results.join("figures"));
    let options = PlotOptions {
        trial: args.trial,
        accuracy_bins: args.bins,
    };
    // The figures compare the modes on trials without a change of mind (when there are any),
    // unless the trial asked for is one with a change.
    let asked_changes = args
        .trial
        .and_then(|id| results.trial(id))
        .is_some_and(|t| t.changes_mind());
    let results = if asked_changes {
        results
    } else {
        results.split_changes_of_mind().0
    };
    let figures = draw_all(&results, &options)
        .with_context(|| format!("drawing the figures of {}", args.results.display()))?;
    let mut stdout = std::io::stdout().lock();
    let mut failed_write: Option<std::io::Error> = None;
    write_figures(&out, &figures, &mut |event| {
        let line = match event {
            Written::File(path) => writeln!(stdout, "{}", path.display()),
            Written::Skipped { figure, reason } => {
                writeln!(stdout, "skipped {figure}: {reason}")
            }
        };
        if let Err(e) = line {
            failed_write.get_or_insert(e);
        }
    })
    .with_context(|| format!("writing the figures of {}", args.results.display()))?;
    if let Some(e) = failed_write {
        return Err(e).context("writing to standard output");
    }
    let drawn = figures.drawn().count();
    for f in figures.drawn() {
        for note in &f.notes {
            writeln!(stdout, "note on {}: {note}", f.name)?;
        }
    }
    writeln!(
        stdout,
        "{} figures ({} files) in {}",
        drawn,
        2 * drawn,
        out.display()
    )?;
    Ok(ExitCode::SUCCESS)
}

/// What [`write_figures`] did, figure by figure.
#[derive(Debug, Clone, Copy)]
pub enum Written<'a> {
    /// A file was written.
    File(&'a Path),
    /// A figure was not drawn, and why.
    Skipped {
        /// The figure.
        figure: &'a str,
        /// Why.
        reason: &'a str,
    },
}

/// Writes every drawn figure into `dir` (created if missing) as `<name>.svg` and
/// `<name>.png`, each atomically, telling `progress` of every file written and figure skipped,
/// in order. First it removes the figure files an earlier run wrote there, so that a figure not
/// drawn this time (another trial, data now missing) cannot pass for one of these results;
/// other files are left alone.
pub fn write_figures(
    dir: &Path,
    figures: &Figures,
    progress: &mut dyn FnMut(Written<'_>),
) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    remove_stale_figures(dir)?;
    for outcome in &figures.outcomes {
        match outcome {
            FigureOutcome::Drawn(f) => {
                for (name, bytes) in [
                    (f.svg_file_name(), f.svg.as_bytes()),
                    (f.png_file_name(), f.png.as_slice()),
                ] {
                    let path = dir.join(name);
                    write_atomic(&path, |w| Ok(w.write_all(bytes)?))?;
                    progress(Written::File(&path));
                }
            }
            FigureOutcome::Skipped { figure, reason } => {
                progress(Written::Skipped { figure, reason })
            }
        }
    }
    Ok(())
}

/// Removes the figure files in `dir` ([`is_figure_file`]).
fn remove_stale_figures(dir: &Path) -> anyhow::Result<()> {
    let entries = std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))?;
    for entry in entries {
        let entry = entry.with_context(|| format!("reading {}", dir.display()))?;
        if is_figure_file(&entry.file_name().to_string_lossy()) {
            let path = entry.path();
            std::fs::remove_file(&path).with_context(|| format!("removing {}", path.display()))?;
        }
    }
    Ok(())
}
