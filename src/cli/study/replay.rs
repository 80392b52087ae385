//! `intent-teleop replay`: a recording through the trial loop.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use intent_teleop::operator::subject::Skill;
use intent_teleop::study::trial::TrialLabels;
use intent_teleop::study::{LoadedStudy, StudyBuilder, TargetSelection, TrialSpec};
use serde::{Deserialize, Serialize};

use super::super::output::absolute;
use super::super::scene::load as load_scene;
use super::single::{run_and_write, LiveArgs, OneTrial};
use super::*;

#[derive(Debug, Clone, Args, Serialize, Deserialize)]
// The manifest of a `replay` folder records these (`export` reads them back): an argument
// added later needs `#[serde(default)]`, or older folders no longer export.
#[serde(deny_unknown_fields)]
#[command(
    after_help = "Example:\n  intent-teleop replay data/recordings/wpi_geomagic_touch_pose.csv --target C1/top --mode hmm\n  \
    intent-teleop replay data/recordings/usf_omni_increments_trans.txt --rate 100 --mode unassisted --target B2/top"
)]
pub struct ReplayArgs {
    #[command(flatten)]
    input: super::super::stream::InputArgs,
    /// The scene file.
    #[arg(long, default_value = "scenes/default.toml")]
    scene: PathBuf,
    /// The trained model file.
    #[arg(long, default_value = "results/models/default.json")]
    model: PathBuf,
    /// The target the recording is taken to head for (for assistance in oracle mode and for
    /// the recognition metrics).
    #[arg(long)]
    target: String,
    /// unassisted, max-projection, hmm, goal or oracle.
    #[arg(long, default_value = "hmm")]
    mode: String,
    /// Where to write ticks.csv, trials.csv and manifest.json.
    #[arg(long, default_value = "results/replay")]
    #[serde(skip)]
    out: PathBuf,
    /// Also write the replay as MCAP for the Foxglove app (as `intent-teleop export` does).
    #[arg(long)]
    #[serde(skip)]
    mcap: Option<PathBuf>,
    #[command(flatten)]
    #[serde(skip)]
    live: LiveArgs,
}

/// Replays a recording open loop through the same trial loop: the recorded motion drives the
/// arm in every mode, and every recogniser reports what it saw.
pub fn replay(args: ReplayArgs) -> anyhow::Result<ExitCode> {
    let mut one = prepare(&args)?;
    run_and_write(&mut one, &args.out, args.mcap.as_deref(), &args.live)?;
    Ok(ExitCode::SUCCESS)
}

/// The replay `args` name, ready to run (by `replay`, and by `export` on its folder).
pub fn prepare(args: &ReplayArgs) -> anyhow::Result<OneTrial> {
    let mode = parse_mode(&args.mode)?;
    let scene = load_scene(&args.scene)?;
    let model = load_model(&args.model, &scene)?;
    check_target(&scene, &args.scene, &args.target)?;
    let urdf = intent_teleop::study::relative_to(&args.scene, &scene.scene.arm.urdf);
    let stream = super::super::stream::load_stream(&args.input)?;
    // The recording is the person and the scene is given: the study names neither file.
    let study = StudyBuilder::new("replay", 0)
        .scene("-")
        .subject("-")
        .targets(TargetSelection::All)
        .mode(Mode::Hmm)
        .build()?;
    let loaded = LoadedStudy::new(study, &args.scene, vec![scene], Vec::new(), vec![model], 0)?;
    let spec = TrialSpec {
        id: 0,
        scene: 0,
        subject: 0,
        target: args.target.clone(),
        mode,
        repetition: 0,
        seed: 0,
        first_target: None,
    };
    let labels = TrialLabels {
        trial_id: 0,
        subject: args.input_name(),
        skill: Skill::Recorded,
        target: args.target.clone(),
        mode,
        repetition: 0,
        seed: 0,
        change_of_mind: None,
    };
    let mut files = vec![args.scene.clone(), urdf, args.model.clone()];
    files.extend(args.input.files().into_iter().map(PathBuf::from));
    let absolute = ReplayArgs {
        input: args.input.absolute()?,
        scene: absolute(&args.scene)?,
        model: absolute(&args.model)?,
        ..args.clone()
    };
    OneTrial::of_command(
        loaded,
        spec,
        Some((labels, stream)),
        files,
        "replay",
        &absolute,
        &args.scene,
    )
}

impl ReplayArgs {
    fn input_name(&self) -> String {
        self.input.file_name()
    }
}
