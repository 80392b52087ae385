//! `report` and `check`: the markdown report and the regression guard, from a results folder.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use intent_teleop::report::check::{check as run_checks, Baseline, METRICS};
use intent_teleop::report::markdown::{render, Figure, ReportInputs};
use intent_teleop::report::Results;

use super::output::write_atomic;

/// `intent-teleop report RESULTS`.
#[derive(Debug, Args)]
#[command(
    after_help = "Example:\n  intent-teleop run studies/demo.toml && intent-teleop report results/demo\n\n\
The report is written to RESULTS/report.md: the design from the manifest, a table per mode and \
subject, paired comparisons between modes (mean difference, 95% interval, Wilcoxon signed-rank \
p), HMM against maximum projection on the same motion, and the results held against the \
excerpt's findings. Figures in RESULTS/figures/ are embedded."
)]
pub struct ReportArgs {
    /// The results folder (`manifest.json`, `trials.csv`, `ticks.csv`).
    results: PathBuf,
    /// Where to write the report (default RESULTS/report.md).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn report(args: ReportArgs) -> anyhow::Result<ExitCode> {
    let results = Results::load(&args.results)
        .with_context(|| format!("reading the results in {}", args.results.display()))?;
    let figures = existing_figures(&results);
    let inputs = ReportInputs::new(&results, figures)
        .with_context(|| format!("reading {}", results.ticks_path().display()))?;
    let text = render(&inputs)?;
    let out = args.out.unwrap_or_else(|| args.results.join("report.md"));
    write_atomic(&out, |w| {
        w.write_all(text.as_bytes())?;
        Ok(())
    })?;
    println!("report: {}", out.display());
    Ok(ExitCode::SUCCESS)
}

/// The PNG figures already in `RESULTS/figures/`, in name order, as report links.
fn existing_figures(results: &Results) -> Vec<Figure> {
    let dir = results.dir.join("figures");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".png") && !n.starts_with('.'))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
        .into_iter()
        .map(|n| Figure {
            caption: n.trim_end_matches(".png").replace(['_', '-'], " "),
            path: format!("figures/{n}"),
        })
        .collect()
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
