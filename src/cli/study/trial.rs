//! `intent-teleop trial`: one trial, to debug.

use std::fs;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use intent_teleop::study::{LoadedStudy, TrialSpec};

use super::super::scene::load as load_scene;
use super::*;

#[derive(Debug, Args)]
#[command(
    after_help = "Example:\n  intent-teleop trial --scene scenes/default.toml --subject subjects/s1-skilled.toml \\\n    --model results/models/default.json --target C2/top --mode hmm"
)]
pub struct TrialArgs {
    /// The scene file.
    #[arg(long, default_value = "scenes/default.toml")]
    scene: PathBuf,
    /// The subject file.
    #[arg(long)]
    subject: PathBuf,
    /// The trained model file.
    #[arg(long, default_value = "results/models/default.json")]
    model: PathBuf,
    /// The target, `C2/top`.
    #[arg(long)]
    target: String,
    /// unassisted, max-projection, hmm, goal or oracle.
    #[arg(long, default_value = "hmm")]
    mode: String,
    /// The trial's seed.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    seed: u64,
    /// Where to write ticks.csv and trials.csv.
    #[arg(long, default_value = "results/trial")]
    out: PathBuf,
}

pub fn trial(args: TrialArgs) -> anyhow::Result<ExitCode> {
    let mode = parse_mode(&args.mode)?;
    let scene = load_scene(&args.scene)?;
    let subject = load_subject(&args.subject)?;
    let model = load_model(&args.model, &scene)?;
    check_target(&scene, &args.scene, &args.target)?;
    let study = single_study(
        &args.scene,
        &args.subject,
        &args.model,
        &args.target,
        mode,
        args.seed,
    )?;
    let loaded = LoadedStudy::new(
        study,
        &args.scene,
        vec![scene],
        vec![subject],
        vec![model],
        0,
    )?;
    let spec = TrialSpec {
        id: 0,
        scene: 0,
        subject: 0,
        target: args.target.clone(),
        mode,
        repetition: 0,
        seed: args.seed,
    };
    fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let bytes = run_one(&loaded, &spec)?;
    write_single(
        &args.out,
        loaded.scenes[0].chain.dof(),
        &bytes.ticks,
        &bytes.trial,
    )?;
    Ok(ExitCode::SUCCESS)
}
