//! `intent-teleop trial`: one trial, to debug.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use intent_teleop::study::{ChangeOfMind, FirstTarget, LoadedStudy, TrialSpec};
use serde::{Deserialize, Serialize};

use super::super::output::absolute;
use super::super::scene::load as load_scene;
use super::single::{run_and_write, LiveArgs, OneTrial};
use super::*;

#[derive(Debug, Clone, Args, Serialize, Deserialize)]
// The manifest of a `trial` folder records these (`export` reads them back): an argument added
// later needs `#[serde(default)]`, or older folders no longer export.
#[serde(deny_unknown_fields)]
#[command(
    after_help = "Example:\n  intent-teleop trial --scene scenes/default.toml --subject subjects/s1-skilled.toml \\\n    --model results/models/default.json --target C2/top --mode hmm\n\n\
A person who changes their mind (a study's [change_of_mind] trial; `intent-teleop plan` lists\n\
its first target and seed):\n  intent-teleop trial --subject subjects/s1-skilled.toml --target C1/top \\\n    \
--first-target B1/side --change-at-s 3 --mode hmm --seed 42\n\n\
Watch it in the Foxglove app while it runs (a build with `--features live`), or afterwards:\n  \
intent-teleop trial --subject subjects/s1-skilled.toml --target C1/top --live --speed 0.5\n  \
intent-teleop export results/trial --trial 0 --to mcap trial.mcap"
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
    /// The person heads for this target first (on another object) and changes their mind
    /// (`B1/side`).
    #[arg(long)]
    first_target: Option<String>,
    /// When they change their mind, s into the trial (with `--first-target`).
    #[arg(long, default_value_t = 3.0, requires = "first_target")]
    change_at_s: f64,
    /// Where to write ticks.csv, trials.csv and manifest.json.
    #[arg(long, default_value = "results/trial")]
    #[serde(skip)]
    out: PathBuf,
    /// Also write the trial as MCAP for the Foxglove app (as `intent-teleop export` does).
    #[arg(long)]
    #[serde(skip)]
    mcap: Option<PathBuf>,
    #[command(flatten)]
    #[serde(skip)]
    live: LiveArgs,
}

pub fn trial(args: TrialArgs) -> anyhow::Result<ExitCode> {
    let mut one = prepare(&args)?;
    run_and_write(&mut one, &args.out, args.mcap.as_deref(), &args.live)?;
    Ok(ExitCode::SUCCESS)
}

/// The trial `args` name, ready to run (by `trial`, and by `export` on its folder).
pub fn prepare(args: &TrialArgs) -> anyhow::Result<OneTrial> {
    let mode = parse_mode(&args.mode)?;
    let scene = load_scene(&args.scene)?;
    let subject = load_subject(&args.subject)?;
    let model = load_model(&args.model, &scene)?;
    check_target(&scene, &args.scene, &args.target)?;
    let urdf = intent_teleop::study::relative_to(&args.scene, &scene.scene.arm.urdf);
    if let Some(first) = &args.first_target {
        let object_of = |label: &str| {
            scene
                .targets
                .iter()
                .find(|t| t.label == label)
                .map(|t| t.object)
        };
        match (object_of(first), object_of(&args.target)) {
            (None, _) => {
                let all: Vec<&str> = scene.targets.iter().map(|t| t.label.as_str()).collect();
                anyhow::bail!(
                    "--first-target {first}: the scene {} has {}",
                    args.scene.display(),
                    all.join(", ")
                );
            }
            (a, b) if a == b => anyhow::bail!(
                "--first-target {first} is on the object of --target {}: a change of mind \
                 turns to another object",
                args.target
            ),
            _ => {}
        }
    }
    let study = single_study(
        &args.scene,
        &args.subject,
        &args.model,
        &args.target,
        mode,
        args.seed,
    )?;
    let mut loaded = LoadedStudy::new(
        study,
        &args.scene,
        vec![scene],
        vec![subject],
        vec![model],
        0,
    )?;
    // The change of mind is this trial's alone: set after the study is loaded, since the
    // study's own plan (one target) has no next object to change from.
    if args.first_target.is_some() {
        let timeout = loaded.study.task.timeout_s;
        if !(args.change_at_s > 0.0 && args.change_at_s < timeout) {
            anyhow::bail!(
                "--change-at-s must be above zero and below the {timeout} s timeout, got {}",
                args.change_at_s
            );
        }
        loaded.study.change_of_mind = Some(ChangeOfMind {
            after_s: args.change_at_s,
            first: FirstTarget::NextObject,
            modes: None,
        });
    }
    let spec = TrialSpec {
        id: 0,
        scene: 0,
        subject: 0,
        target: args.target.clone(),
        mode,
        repetition: 0,
        seed: args.seed,
        first_target: args.first_target.clone(),
    };
    let files = vec![
        args.scene.clone(),
        urdf,
        args.subject.clone(),
        args.model.clone(),
    ];
    let absolute = TrialArgs {
        scene: absolute(&args.scene)?,
        subject: absolute(&args.subject)?,
        model: absolute(&args.model)?,
        ..args.clone()
    };
    OneTrial::of_command(loaded, spec, None, files, "trial", &absolute, &args.scene)
}
