//! `intent-teleop demo`: a small study on the default scene, end to end.
//!
//! Trains the HMM bank if no model exists, runs `studies/demo.toml` (skilled and unskilled
//! synthetic subjects, three targets, all five modes) in the physics world, draws the figures,
//! writes the report, and prints a summary per mode and where everything is.

use intent_teleop::intent::RecognizerKind;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use intent_teleop::report::stats::mean;
use intent_teleop::report::{Results, TrialRecord};
use intent_teleop::study::Mode;

use super::report::figures_and_report;
use super::study::{run_study_into, train_model, TrainRequest};

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Where to write the results.
    #[arg(long, default_value = "results/demo", value_name = "DIR")]
    out: PathBuf,
    /// The demo study.
    #[arg(long, default_value = "studies/demo.toml", value_name = "FILE")]
    study: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long, allow_negative_numbers = true)]
    threads: Option<usize>,
}

const MODEL: &str = "results/models/default.json";

pub fn run(args: DemoArgs) -> anyhow::Result<ExitCode> {
    let start = Instant::now();
    let mut stdout = std::io::stdout().lock();
    if !Path::new(MODEL).exists() {
        writeln!(
            stdout,
            "No model at {MODEL}: training one on the skilled subject's demonstrations..."
        )?;
        let summary = train_model(&TrainRequest {
            scene: Path::new("scenes/default.toml"),
            subject: Path::new("subjects/s1-skilled.toml"),
            out: Path::new(MODEL),
            repetitions: 4,
            seed: 2013,
            fine_phase: Some(None),
            own_grasp_approach: true,
            fit: intent_teleop::intent::ShapeFit::Labels,
            fit_goal: true,
        })?;
        writeln!(stdout, "{summary}")?;
    }
    writeln!(
        stdout,
        "Running {} (synthetic subjects at the Omni, the arm in Rapier at 1 kHz)...",
        args.study.display()
    )?;
    drop(stdout);
    let outcome = run_study_into(&args.study, &args.out, args.threads)?;
    let results = Results::load(&outcome.dir)
        .with_context(|| format!("reading the results in {}", outcome.dir.display()))?;
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "\n{:<16} {:>8} {:>14} {:>11} {:>10} {:>10} {:>9} {:>8} {:>8}",
        "mode",
        "success",
        "mean time (s)",
        "HMM fluct.",
        "MP fluct.",
        "GI fluct.",
        "HMM acc.",
        "MP acc.",
        "GI acc."
    )?;
    for mode in Mode::ALL {
        let sel: Vec<_> = results.trials.iter().filter(|t| t.mode == mode).collect();
        if sel.is_empty() {
            continue;
        }
        let ok: Vec<f64> = sel
            .iter()
            .filter(|t| t.success)
            .map(|t| t.completion_time_s)
            .collect();
        let avg = |f: fn(&TrialRecord) -> f64| mean(&sel.iter().map(|t| f(t)).collect::<Vec<_>>());
        let time = if ok.is_empty() {
            "-".into()
        } else {
            format!("{:.1}", mean(&ok))
        };
        writeln!(
            out,
            "{:<16} {:>8} {time:>14} {:>11.1} {:>10.1} {:>10.1} {:>9.2} {:>8.2} {:>8.2}",
            mode.name(),
            format!("{}/{}", ok.len(), sel.len()),
            avg(|t| t.stats(RecognizerKind::Hmm).fluctuations as f64),
            avg(|t| t.stats(RecognizerKind::MaxProjection).fluctuations as f64),
            avg(|t| t.stats(RecognizerKind::Goal).fluctuations as f64),
            avg(|t| t.stats(RecognizerKind::Hmm).accuracy),
            avg(|t| t.stats(RecognizerKind::MaxProjection).accuracy),
            avg(|t| t.stats(RecognizerKind::Goal).accuracy),
        )?;
    }
    writeln!(out, "\n(mean time over successful trials; MP = maximum projection, GI = goal inference; fluctuations = changes of the recognised target per trial; accuracy = fraction of the answered ticks on the true target)")?;
    drop(out);
    let (figures, report) = figures_and_report(&results, true)?;
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "\n{} trials in {:.0} s. Results: {}",
        outcome.trials,
        start.elapsed().as_secs_f64(),
        outcome.dir.display()
    )?;
    writeln!(
        out,
        "  manifest.json  the resolved study, seeds, program version and git commit"
    )?;
    writeln!(out, "  trials.csv     one row per trial: success, times, path lengths, clutches, recognition metrics")?;
    writeln!(out, "  ticks.csv      one row per 10 ms tick: tool pose, joints, the three recognisers' answers, the HMM posterior")?;
    writeln!(
        out,
        "  figures/       {} figures, SVG and PNG: recognised target over time, completion time, fluctuations, accuracy, tool path",
        figures.map_or(0, |f| f.drawn().count())
    )?;
    writeln!(
        out,
        "  report.md      design, tables per mode and subject, paired comparisons, the excerpt's findings held against these results"
    )?;
    writeln!(out, "\nRead the report: {}", report.display())?;
    Ok(ExitCode::SUCCESS)
}
