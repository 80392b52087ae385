//! `intent-teleop train`: the HMM bank from synthetic demonstrations.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use serde_json::json;

use super::super::output::write_atomic;
use super::super::scene::load as load_scene;
use super::*;

#[derive(Debug, Args)]
#[command(
    after_help = "Example:\n  intent-teleop train --scene scenes/default.toml --subject subjects/s1-skilled.toml \\\n    --out results/models/default.json"
)]
pub struct TrainArgs {
    /// The scene whose objects and grasps are demonstrated.
    #[arg(long, default_value = "scenes/default.toml")]
    scene: PathBuf,
    /// The demonstrator: a skilled subject.
    #[arg(long, default_value = "subjects/s1-skilled.toml")]
    subject: PathBuf,
    /// Where to write the model (JSON).
    #[arg(long, default_value = "results/models/default.json")]
    out: PathBuf,
    /// Demonstrations of each grasp of each object.
    #[arg(long, default_value_t = 4, allow_negative_numbers = true)]
    repetitions: usize,
    /// Seed of the start poses and the demonstrator.
    #[arg(long, default_value_t = 2013, allow_negative_numbers = true)]
    seed: u64,
}

pub fn train(args: TrainArgs) -> anyhow::Result<ExitCode> {
    let summary = train_model(
        &args.scene,
        &args.subject,
        &args.out,
        args.repetitions,
        args.seed,
    )?;
    println!("{summary}");
    Ok(ExitCode::SUCCESS)
}

/// Trains a model and writes it; returns a one-line summary.
pub fn train_model(
    scene_path: &Path,
    subject_path: &Path,
    out: &Path,
    repetitions: usize,
    seed: u64,
) -> anyhow::Result<String> {
    use intent_teleop::study::training::{train_bank, TrainingSettings};
    let scene = load_scene(scene_path)?;
    let subject = load_subject(subject_path)?;
    let settings = TrainingSettings {
        repetitions,
        seed,
        ..TrainingSettings::default()
    };
    let (bank, report) = train_bank(
        &scene.scene,
        &scene.chain,
        &subject,
        &intent_teleop::teleop::TeleopConfig::default(),
        intent_teleop::intent::FeatureConfig::default(),
        &settings,
    )
    .with_context(|| {
        format!(
            "training on {} with {}",
            scene_path.display(),
            subject_path.display()
        )
    })?;
    let mut file = bank.to_file();
    // Say how it was made: the command that makes it again.
    if let serde_json::Value::Object(map) = &mut file.provenance {
        map.insert(
            "command".into(),
            json!(format!(
                "intent-teleop train --scene {} --subject {} --out {} --repetitions {repetitions} --seed {seed}",
                scene_path.display(),
                subject_path.display(),
                out.display()
            )),
        );
    }
    write_atomic(out, |w| {
        serde_json::to_writer_pretty(&mut *w, &file)?;
        writeln!(w)?;
        Ok(())
    })?;
    Ok(format!(
        "trained {} shape models on {} of {} demonstrations ({} reached the preshape in time; {} ticks); model: {}",
        bank.classes().len(),
        report.used,
        report.attempted,
        report.reached,
        report.ticks,
        out.display()
    ))
}
