//! `intent-teleop bench`: times every hot path briefly and prints a table against its target.

use std::io::Write;
use std::process::ExitCode;
use std::time::Duration;

use clap::Args;
use serde_json::json;

use workloads::{all_workloads, measure};

use super::output::write_json;

pub mod workloads;

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Print JSON: [{"name", "median_ns", "target_ns"}].
    #[arg(long)]
    json: bool,
    /// Time spent on each hot path, seconds.
    #[arg(
        long,
        default_value_t = 1.0,
        value_name = "S",
        allow_negative_numbers = true
    )]
    seconds: f64,
    /// Seed of the benchmark inputs.
    #[arg(long, default_value_t = 7, allow_negative_numbers = true)]
    seed: u64,
    /// Only the hot paths whose names contain this (e.g. `tick`, `study`).
    #[arg(long, value_name = "TEXT")]
    only: Option<String>,
}

pub fn run(args: BenchArgs) -> anyhow::Result<ExitCode> {
    if !(args.seconds > 0.0 && args.seconds.is_finite()) {
        anyhow::bail!("--seconds must be a positive number, got {}", args.seconds);
    }
    let budget = Duration::from_secs_f64(args.seconds);
    // Memory first (text only; the JSON lists times): the high-water mark is then the study's.
    let wants = |name: &str| args.only.as_deref().is_none_or(|o| name.contains(o));
    let memory = if !args.json && wants("study_1000_trials_peak_memory") {
        workloads::study_peak_memory_bytes(1000, 2, args.seed)
    } else {
        None
    };
    let mut rows = Vec::new();
    let mut qualities = Vec::new();
    for mut w in all_workloads(args.seed) {
        if args.only.as_deref().is_some_and(|o| !w.name().contains(o)) {
            continue;
        }
        let median = measure(w.as_mut(), budget);
        rows.push((w.name(), median, w.target_ns(), w.simulated_s()));
        qualities.extend(w.quality().map(|q| (w.name(), q)));
    }
    let mut out = std::io::stdout().lock();
    if args.json {
        let v: Vec<_> = rows
            .iter()
            .map(|(n, m, t, _)| {
                let mut row = json!({"name": n, "median_ns": m, "target_ns": t});
                if let Some((_, q)) = qualities.iter().find(|(name, _)| name == n) {
                    row[q.name] = json!({"value": q.value, "at_most": q.at_most, "unit": q.unit});
                }
                row
            })
            .collect();
        write_json(&mut out, &serde_json::Value::Array(v))?;
    } else {
        writeln!(
            out,
            "{:<28} {:>14} {:>14}  verdict",
            "hot path", "median", "target"
        )?;
        for (n, m, t, sim) in &rows {
            let verdict = if m <= t { "ok" } else { "SLOWER THAN TARGET" };
            let factor = sim.map_or(String::new(), |s| {
                format!(
                    " ({:.0}x real time; target {:.0}x)",
                    s * 1e9 / m,
                    s * 1e9 / t
                )
            });
            writeln!(
                out,
                "{n:<28} {:>14} {:>14}  {verdict}{factor}",
                fmt_ns(*m),
                fmt_ns(*t)
            )?;
        }
        for (_, q) in &qualities {
            let verdict = if q.value <= q.at_most {
                "ok"
            } else {
                "ABOVE TARGET"
            };
            writeln!(
                out,
                "{:<28} {:>9.3} {:<4} {:>9.3} {:<4}  {verdict}",
                q.name, q.value, q.unit, q.at_most, q.unit
            )?;
        }
        let median_of = |name: &str| rows.iter().find(|r| r.0 == name).map(|r| r.1);
        if let (Some(one), Some(two)) = (
            median_of("study_100_trials_1_thread"),
            median_of("study_100_trials_2_threads"),
        ) {
            let speedup = one / two;
            let verdict = if speedup >= 1.8 { "ok" } else { "BELOW TARGET" };
            writeln!(
                out,
                "{:<28} {:>13.2}x {:>13.2}x  {verdict}",
                "study_2_thread_speedup", speedup, 1.8
            )?;
        }
        if let Some(bytes) = memory {
            let mb = bytes as f64 / 1e6;
            let verdict = if mb <= 300.0 { "ok" } else { "ABOVE TARGET" };
            writeln!(
                out,
                "{:<28} {:>11.1} MB {:>11} MB  {verdict}",
                "study_1000_trials_peak_memory", mb, 300
            )?;
        }
        writeln!(
            out,
            "\nWhole trials and studies take a minute or two; `--only tick` skips them."
        )?;
        writeln!(out, "\nMedians of ~1 ms batches over {:.1} s each; the criterion benchmarks (`cargo bench`) measure the same workloads.", args.seconds)?;
    }
    Ok(ExitCode::SUCCESS)
}

fn fmt_ns(ns: f64) -> String {
    if ns < 1e3 {
        format!("{ns:.0} ns")
    } else if ns < 1e6 {
        format!("{:.2} us", ns / 1e3)
    } else if ns < 1e9 {
        format!("{:.2} ms", ns / 1e6)
    } else {
        format!("{:.2} s", ns / 1e9)
    }
}
