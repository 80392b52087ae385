//! `intent-teleop merge`: the shards of a study joined into one results folder.

use std::fs;
use std::io::BufReader;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::Args;
use intent_teleop::study::merge::merge_csv;
use intent_teleop::study::{read_text, Manifest, Shard};

use super::super::output::write_atomic;

#[derive(Debug, Args)]
#[command(after_help = "Example:\n  intent-teleop merge results/pilot results/pilot/shard-*-of-4")]
pub struct MergeArgs {
    /// The folder for the merged result.
    out: PathBuf,
    /// The shards' results folders.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
}

pub fn merge(args: MergeArgs) -> anyhow::Result<ExitCode> {
    let mut manifests = Vec::new();
    for s in &args.shards {
        let p = s.join("manifest.json");
        let m: Manifest = serde_json::from_str(&read_text(&p, "shard manifest")?)
            .with_context(|| format!("{} is not a manifest", p.display()))?;
        if !m.complete {
            bail!("{} is not a finished shard", s.display());
        }
        manifests.push(m);
    }
    let Some(first) = manifests.first() else {
        bail!("merge needs at least one shard");
    };
    let count = first.shard.count;
    let mut seen = vec![false; count as usize];
    for (m, s) in manifests.iter().zip(&args.shards) {
        if m.study_hash != first.study_hash || m.shard.count != first.shard.count {
            bail!(
                "{} comes from another study or another sharding than {}",
                s.display(),
                args.shards[0].display()
            );
        }
        let i = m.shard.index as usize;
        match seen.get_mut(i) {
            Some(slot) if !*slot => *slot = true,
            _ => bail!(
                "shard {i} of {} is given twice or is out of range ({})",
                count,
                s.display()
            ),
        }
    }
    if let Some(missing) = seen.iter().position(|s| !s) {
        bail!("shard {missing}/{count} is missing: merge needs every shard");
    }
    let mut names = vec!["ticks.csv", "trials.csv"];
    if first.study.output.scores {
        names.push("scores.csv");
    }
    for name in names {
        let inputs = args
            .shards
            .iter()
            .map(|s| {
                let p = s.join(name);
                fs::File::open(&p)
                    .map(BufReader::new)
                    .with_context(|| format!("reading {}", p.display()))
            })
            .collect::<anyhow::Result<Vec<_>>>()?;
        write_atomic(&args.out.join(name), |w| {
            merge_csv(inputs, w).with_context(|| format!("merging the shards' {name}"))?;
            Ok(())
        })?;
    }
    let mut merged = first.clone();
    merged.shard = Shard::ALL;
    let total: u64 = manifests.iter().map(|m| m.trials).sum();
    merged.trials = total;
    merged.first_trial_id = manifests.iter().filter_map(|m| m.first_trial_id).min();
    merged.merged_from = args
        .shards
        .iter()
        .map(|s| s.display().to_string())
        .collect();
    write_atomic(&args.out.join("manifest.json"), |w| {
        serde_json::to_writer_pretty(&mut *w, &merged)?;
        writeln!(w)?;
        Ok(())
    })?;
    println!(
        "merged {} shards ({total} trials) into {}",
        args.shards.len(),
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
