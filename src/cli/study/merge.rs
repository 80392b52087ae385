//! `intent-teleop merge`: the shards of a study joined into one results folder.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use intent_teleop::study::merge::merge_shards;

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
    let merged = merge_shards(&args.out, &args.shards)?;
    println!(
        "merged {} shards ({} trials) into {}",
        args.shards.len(),
        merged.trials,
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
