//! `intent-teleop plan`: a study's trials, their ids and seeds (and, for a person who changes
//! their mind, the target they head for first).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::*;

#[derive(Debug, Args)]
#[command(
    after_help = "Example:\n  intent-teleop plan studies/pilot.toml\n  intent-teleop plan studies/pilot.toml --shard 0/4"
)]
pub struct PlanArgs {
    /// The study file (TOML).
    study: PathBuf,
    /// Only this shard's trials, `i/n`.
    #[arg(long, allow_hyphen_values = true)]
    shard: Option<String>,
}

pub fn plan(args: PlanArgs) -> anyhow::Result<ExitCode> {
    let loaded = load_study(&args.study)?;
    let shard = parse_shard(args.shard.as_deref())?;
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "trial_id,scene,subject,target,mode,repetition,seed,first_target"
    )?;
    for t in loaded.plan()?.iter().filter(|t| shard.contains(t.id)) {
        writeln!(
            out,
            "{},{},{},{},{},{},{},{}",
            t.id,
            loaded.scenes[t.scene].scene.name,
            loaded.subjects[t.subject].id,
            t.target,
            t.mode,
            t.repetition,
            t.seed,
            t.first_target.as_deref().unwrap_or("")
        )?;
    }
    Ok(ExitCode::SUCCESS)
}
