//! `report` and `check`: the markdown report and the regression guard, from a results folder.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use intent_teleop::report::check::{check as run_checks, metrics, Baseline};
use intent_teleop::report::markdown::{render, Figure, PhaseCollector, ReportInputs};
use intent_teleop::report::plot::{draw_all_visiting, Figures, PlotOptions};
use intent_teleop::report::Results;

use super::output::write_atomic;
use super::plot::write_figures;

/// `intent-teleop report RESULTS`.
#[derive(Debug, Args)]
#[command(
    after_help = "Example:\n  intent-teleop run studies/demo.toml && intent-teleop report results/demo\n\n\
The figures are drawn into RESULTS/figures/ (as `intent-teleop plot` does) and the report is \
written to RESULTS/report.md: the design from the manifest, a table per mode and \
subject, paired comparisons between modes (mean difference, 95% interval, Wilcoxon signed-rank \
p), the HMM against maximum projection and against goal inference on the same motion (by \
skill, mode and phase), and the results held against the \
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
            f.drawn().count(),
            results.dir.join("figures").display()
        );
        for (figure, reason) in f.skipped() {
            println!("  skipped {figure}: {reason}");
        }
    }
    println!("report: {}", report.display());
    Ok(ExitCode::SUCCESS)
}

/// Draws the figures into `RESULTS/figures/` (if `draw`) and writes `RESULTS/report.md`
/// embedding them; returns what was drawn and the report's path.
pub fn figures_and_report(all: &Results, draw: bool) -> anyhow::Result<(Option<Figures>, PathBuf)> {
    // Trials with a change of mind get a section of their own, out of the comparisons.
    let (direct, changes) = all.split_changes_of_mind();
    let results = &direct;
    let (figures, phases) = if draw {
        let mut phases = PhaseCollector::new(results);
        let figures = draw_all_visiting(results, &PlotOptions::default(), &mut |t, ticks| {
            phases.visit(t, ticks)
        })
        .with_context(|| format!("drawing the figures of {}", results.dir.display()))?;
        write_figures(&results.dir.join("figures"), &figures, &mut |_| {})
            .with_context(|| format!("writing the figures of {}", results.dir.display()))?;
        (Some(figures), Some(phases.finish()))
    } else {
        (None, None)
    };
    let embedded = figures
        .iter()
        .flat_map(|f| f.drawn())
        .map(|f| Figure {
            path: format!("figures/{}", f.png_file_name()),
            caption: f.caption.clone(),
        })
        .collect();
    let mut inputs = match phases {
        Some(phases) => ReportInputs::with_phases(results, phases, embedded),
        None => ReportInputs::new(results, embedded)
            .with_context(|| format!("reading {}", results.ticks_path().display()))?,
    };
    inputs.changes_of_mind = changes;
    inputs.skipped = figures
        .iter()
        .flat_map(|f| f.skipped())
        .map(|(figure, reason)| (figure.to_string(), reason.to_string()))
        .collect();
    let text = render(&inputs)?;
    let out = results.dir.join("report.md");
    write_atomic(&out, |w| {
        w.write_all(text.as_bytes())?;
        Ok(())
    })?;
    Ok((figures, out))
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
    #[arg(required_unless_present = "list_metrics")]
    results: Option<PathBuf>,
    /// The baseline file (TOML): the floors, ceilings and tolerances to hold the results to.
    #[arg(long, required_unless_present = "list_metrics")]
    baseline: Option<PathBuf>,
    /// List the metrics a baseline can name, and stop.
    #[arg(long)]
    list_metrics: bool,
}

pub fn check(args: CheckArgs) -> anyhow::Result<ExitCode> {
    if args.list_metrics {
        for m in metrics() {
            println!("{:34} {}", m.name, m.meaning);
        }
        return Ok(ExitCode::SUCCESS);
    }
    let (Some(results_dir), Some(baseline_path)) = (&args.results, &args.baseline) else {
        anyhow::bail!("check needs RESULTS and --baseline FILE");
    };
    let baseline = Baseline::load(baseline_path)?;
    let results = Results::load(results_dir)
        .with_context(|| format!("reading the results in {}", results_dir.display()))?;
    let outcomes = run_checks(&results, &baseline)?;
    if let Some(note) = &baseline.note {
        println!("baseline {}: {note}", baseline_path.display());
    }
    let requirements: Vec<String> = outcomes.iter().map(|o| o.requirement()).collect();
    let width = requirements
        .iter()
        .map(|r| r.len())
        .max()
        .unwrap_or(11)
        .max(11);
    let names = outcomes
        .iter()
        .map(|o| o.check.name.len())
        .max()
        .unwrap_or(5)
        .max(5);
    println!(
        "{:names$}  {:>12} {:>width$} {:>9}  result",
        "check", "values", "requirement", "measured"
    );
    for (o, req) in outcomes.iter().zip(&requirements) {
        let why = if o.values == 0 {
            if o.trials == 0 {
                "  (selects no trials)"
            } else {
                "  (no trial has a value)"
            }
        } else {
            ""
        };
        println!(
            "{:names$}  {:>12} {req:>width$} {:>9.4}  {}{why}",
            o.check.name,
            format!("{}/{} {}", o.values, o.trials, o.unit()),
            o.measured,
            if o.passed { "ok" } else { "FAILED" }
        );
    }
    let args_baseline = baseline_path;
    let failed = outcomes.iter().filter(|o| !o.passed).count();
    if failed > 0 {
        eprintln!(
            "{failed} of {} checks failed against {}",
            outcomes.len(),
            args_baseline.display()
        );
        return Ok(ExitCode::FAILURE);
    }
    println!(
        "all {} checks hold against {}",
        outcomes.len(),
        args_baseline.display()
    );
    Ok(ExitCode::SUCCESS)
}
