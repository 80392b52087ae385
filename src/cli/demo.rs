//! `intent-teleop demo`: a small study on the default scene, end to end.
//!
//! Trains the HMM bank if no model exists, runs `studies/demo.toml` (skilled and unskilled
//! synthetic subjects, three targets, all four modes) in the physics world, and prints a summary
//! per mode and where the results are.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use clap::Args;

use super::study::{run_study_into, train_model};

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Where to write the results.
    #[arg(long, default_value = "results/demo", value_name = "DIR")]
    out: PathBuf,
    /// The demo study.
    #[arg(long, default_value = "studies/demo.toml", value_name = "FILE")]
    study: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
}

const MODEL: &str = "results/models/default.json";

#[derive(Default)]
struct ModeSummary {
    trials: usize,
    successes: usize,
    time_sum: f64,
    hmm_fluct: f64,
    mp_fluct: f64,
    hmm_acc: f64,
    mp_acc: f64,
}

pub fn run(args: DemoArgs) -> anyhow::Result<ExitCode> {
    let start = Instant::now();
    let mut stdout = std::io::stdout().lock();
    if !Path::new(MODEL).exists() {
        writeln!(
            stdout,
            "No model at {MODEL}: training one on the skilled subject's demonstrations..."
        )?;
        let summary = train_model(
            Path::new("scenes/default.toml"),
            Path::new("subjects/s1-skilled.toml"),
            Path::new(MODEL),
            4,
            2013,
        )?;
        writeln!(stdout, "{summary}")?;
    }
    writeln!(
        stdout,
        "Running {} (synthetic subjects at the Omni, the arm in Rapier at 1 kHz)...",
        args.study.display()
    )?;
    drop(stdout);
    let outcome = run_study_into(&args.study, &args.out, args.threads)?;
    let trials_path = outcome.dir.join("trials.csv");
    let mut reader = csv::Reader::from_path(&trials_path)
        .with_context(|| format!("reading {}", trials_path.display()))?;
    let headers = reader.headers()?.clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .with_context(|| format!("{} has no column {name}", trials_path.display()))
    };
    let (c_mode, c_succ, c_time) = (col("mode")?, col("success")?, col("completion_time_s")?);
    let (c_hf, c_mf, c_ha, c_ma) = (
        col("hmm_fluctuations")?,
        col("max_projection_fluctuations")?,
        col("hmm_accuracy")?,
        col("max_projection_accuracy")?,
    );
    let mut modes: BTreeMap<String, ModeSummary> = BTreeMap::new();
    for row in reader.records() {
        let row = row.with_context(|| format!("reading {}", trials_path.display()))?;
        let num = |i: usize| {
            row.get(i)
                .and_then(|v| v.parse::<f64>().ok())
                .unwrap_or(f64::NAN)
        };
        let m = modes
            .entry(row.get(c_mode).unwrap_or("?").to_string())
            .or_default();
        m.trials += 1;
        if row.get(c_succ) == Some("1") {
            m.successes += 1;
            m.time_sum += num(c_time);
        }
        m.hmm_fluct += num(c_hf);
        m.mp_fluct += num(c_mf);
        m.hmm_acc += num(c_ha);
        m.mp_acc += num(c_ma);
    }
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "\n{:<16} {:>8} {:>14} {:>12} {:>12} {:>10} {:>10}",
        "mode", "success", "mean time (s)", "HMM fluct.", "MP fluct.", "HMM acc.", "MP acc."
    )?;
    for name in ["unassisted", "max-projection", "hmm", "oracle"] {
        let Some(m) = modes.get(name) else { continue };
        let n = m.trials.max(1) as f64;
        let time = if m.successes > 0 {
            format!("{:.1}", m.time_sum / m.successes as f64)
        } else {
            "-".into()
        };
        writeln!(
            out,
            "{name:<16} {:>8} {time:>14} {:>12.1} {:>12.1} {:>10.2} {:>10.2}",
            format!("{}/{}", m.successes, m.trials),
            m.hmm_fluct / n,
            m.mp_fluct / n,
            m.hmm_acc / n,
            m.mp_acc / n
        )?;
    }
    writeln!(out, "\n(mean time over successful trials; fluctuations = changes of the recognised target per trial; accuracy = fraction of ticks on the true target)")?;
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
    writeln!(out, "  ticks.csv      one row per 10 ms tick: tool pose, joints, both recognisers' answers, the HMM posterior")?;
    writeln!(out, "Figures and a written report are not produced by this version yet; the CSVs hold everything they will be drawn from.")?;
    Ok(ExitCode::SUCCESS)
}
