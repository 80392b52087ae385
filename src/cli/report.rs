//! `report` and `check`: the markdown report and the regression guard, from a results folder.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use intent_teleop::report::check::{check as run_checks, Baseline, METRICS};
use intent_teleop::report::markdown::{render, Figure, ReportInputs};
use intent_teleop::report::plot::{plot_all, PlotOptions, PlotSummary};
use intent_teleop::report::Results;

use super::output::write_atomic;

/// `intent-teleop report RESULTS`.
#[derive(Debug, Args)]
#[command(
    after_help = "Example:\n  intent-teleop run studies/demo.toml && intent-teleop report results/demo\n\n\
The figures are drawn into RESULTS/figures/ (as `intent-teleop plot` does) and the report is \
written to RESULTS/report.md: the design from the manifest, a table per mode and \
subject, paired comparisons between modes (mean difference, 95% interval, Wilcoxon signed-rank \
p), HMM against maximum projection on the same motion, and the results held against the \
excerpt's findings, with the figures embedded."
)]
pub struct ReportArgs {
    /// The results folder (`manifest.json`, `trials.csv`, `ticks.csv`).
    results: PathBuf,
    /// Skip drawing the figures (the report then embeds none).
    #[arg(long)]
    no_figures: bool,
}

pub fn report(args: ReportArgs) -> anyhow::Result<ExitCode> {
    let results = Results::load(&args.results)
        .with_context(|| format!("reading the results in {}", args.results.display()))?;
    let (figures, report) = figures_and_report(&results, !args.no_figures)?;
    if let Some(f) = figures {
        println!(
            "figures: {} in {}",
            f.figures.len(),
            results.dir.join("figures").display()
        );
        for (figure, reason) in &f.skipped {
            println!("  skipped {figure}: {reason}");
        }
    }
    println!("report: {}", report.display());
    Ok(ExitCode::SUCCESS)
}

/// Draws the figures into `RESULTS/figures/` (if `draw`) and writes `RESULTS/report.md`
/// embedding them; returns what was drawn and the report's path.
pub fn figures_and_report(
    results: &Results,
    draw: bool,
) -> anyhow::Result<(Option<PlotSummary>, PathBuf)> {
    let summary = if draw {
        Some(
            plot_all(
                results,
                &results.dir.join("figures"),
                &PlotOptions::default(),
            )
            .with_context(|| format!("drawing the figures of {}", results.dir.display()))?,
        )
    } else {
        None
    };
    let figures = summary
        .iter()
        .flat_map(|s| &s.figures)
        .map(|f| Figure {
            path: format!(
                "figures/{}",
                f.png
                    .file_name()
                    .map_or_else(|| f.name.clone(), |n| n.to_string_lossy().into_owned())
            ),
            caption: f.caption.clone(),
        })
        .collect();
    let inputs = ReportInputs::new(results, figures)
        .with_context(|| format!("reading {}", results.ticks_path().display()))?;
    let text = render(&inputs)?;
    let out = results.dir.join("report.md");
    write_atomic(&out, |w| {
        w.write_all(text.as_bytes())?;
        Ok(())
    })?;
    Ok((summary, out))
}

/// `intent-teleop check RESULTS --baseline FILE`.
#[derive(Debug, Args)]
#[command(
    after_help = "Example:\n  intent-teleop run studies/guard.toml --out /tmp/guard\n  \
intent-teleop check /tmp/guard --baseline results/baselines/guard.toml\n\n\
Prints each check with the measured value and exits with status 1 if any fails."
)]
pub struct CheckArgs {
    /// The results folder.
    results: PathBuf,
    /// The baseline file (TOML): the floors, ceilings and tolerances to hold the results to.
    #[arg(long)]
    baseline: PathBuf,
    /// List the metrics a baseline can name, and stop.
    #[arg(long)]
    list_metrics: bool,
}

pub fn check(args: CheckArgs) -> anyhow::Result<ExitCode> {
    if args.list_metrics {
        for (name, what) in METRICS {
            println!("{name:34} {what}");
        }
        return Ok(ExitCode::SUCCESS);
    }
    let baseline = Baseline::load(&args.baseline)?;
    let results = Results::load(&args.results)
        .with_context(|| format!("reading the results in {}", args.results.display()))?;
    let outcomes = run_checks(&results, &baseline)?;
    println!(
        "{:44} {:>8} {:>28} {:>7}  result",
        "check", "trials", "requirement", "measured"
    );
    for o in &outcomes {
        println!(
            "{:44} {:>8} {:>28} {:>8.4}  {}",
            o.check.name,
            o.trials,
            o.requirement(),
            o.measured,
            if o.passed { "ok" } else { "FAILED" }
        );
    }
    let failed = outcomes.iter().filter(|o| !o.passed).count();
    if failed > 0 {
        eprintln!(
            "{failed} of {} checks failed against {}",
            outcomes.len(),
            args.baseline.display()
        );
        return Ok(ExitCode::FAILURE);
    }
    println!(
        "all {} checks hold against {}",
        outcomes.len(),
        args.baseline.display()
    );
    Ok(ExitCode::SUCCESS)
}
