//! `intent-teleop replay`: a recording through the trial loop.

use std::fs;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use intent_teleop::study::trial::TrialLabels;
use intent_teleop::study::{CsvObserver, LoadedStudy, Study, TrialSpec};

use super::super::scene::load as load_scene;
use super::*;

#[derive(Debug, Args)]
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
    /// Where to write ticks.csv and trials.csv.
    #[arg(long, default_value = "results/replay")]
    out: PathBuf,
    /// Also write the replay as MCAP for the Foxglove app (as `intent-teleop export` does).
    #[arg(long)]
    mcap: Option<PathBuf>,
}

/// Replays a recording open loop through the same trial loop: the recorded motion drives the
/// arm in every mode, and every recogniser reports what it saw.
pub fn replay(args: ReplayArgs) -> anyhow::Result<ExitCode> {
    let mode = parse_mode(&args.mode)?;
    let scene = load_scene(&args.scene)?;
    let model = load_model(&args.model, &scene)?;
    check_target(&scene, &args.scene, &args.target)?;
    let mut stream = super::super::stream::load_stream(&args.input)?;
    let study = Study::from_toml_str("name = \"replay\"\nseed = 0\nscenes = [\"-\"]\nsubjects = [\"-\"]\ntargets = \"all\"\nmodes = [\"hmm\"]\n")?;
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
        skill: "recorded".into(),
        target: args.target.clone(),
        mode,
        repetition: 0,
        seed: 0,
        change_of_mind: None,
    };
    let mut obs = CsvObserver {
        ticks: Vec::new(),
        trials: Vec::new(),
        scores: None::<Vec<u8>>,
    };
    let mut recorder = intent_teleop::viz::FrameRecorder::default();
    if args.mcap.is_some() {
        let mut both = intent_teleop::study::Tee(&mut obs, &mut recorder);
        loaded.run_input(&spec, &labels, &mut stream, &mut both)?;
    } else {
        loaded.run_input(&spec, &labels, &mut stream, &mut obs)?;
    }
    fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    write_single(
        &args.out,
        loaded.scenes[0].chain.dof(),
        &obs.ticks,
        &obs.trials,
    )?;
    if let (Some(out), Some(record)) = (&args.mcap, &recorder.record) {
        let labels = super::super::export::trial_labels(record);
        super::super::export::write_recorded_mcap(
            &loaded,
            0,
            &spec.target,
            &recorder,
            labels,
            out,
        )?;
        println!("MCAP: {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}

impl ReplayArgs {
    fn input_name(&self) -> String {
        self.input.file_name()
    }
}
