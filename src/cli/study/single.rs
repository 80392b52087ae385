//! What `trial` and `replay` share: one trial, run with what shows it beside its CSV (an MCAP
//! file, a live view), and written with a manifest that says how to run it again, so that
//! `intent-teleop export` works on their folders as on a study's.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use intent_teleop::operator::streams::RecordedStream;
use intent_teleop::study::trial::TrialLabels;
use intent_teleop::study::{
    fnv1a64, CsvObserver, LoadedStudy, Manifest, Rerun, Shard, TrialObserver, TrialRecord,
    TrialSpec,
};
use intent_teleop::viz::FrameRecorder;
use serde::{Deserialize, Serialize};

use super::run::git_commit;
use super::write_single;

/// One trial ready to run: its one-trial study, its spec and, for a replay, the recording.
pub struct OneTrial {
    /// The study it runs in.
    pub loaded: LoadedStudy,
    /// The trial.
    pub spec: TrialSpec,
    /// A replay's labels and recording (none: the subject's simulated person).
    pub replay: Option<(TrialLabels, RecordedStream)>,
    /// The files the trial reads (the study file, or a one-trial command's inputs).
    pub files: Vec<PathBuf>,
    /// Their fingerprint.
    pub fingerprint: u64,
    /// How to make it again (none: from the study file).
    pub rerun: Option<Rerun>,
    /// A file beside which the program's commit is looked up.
    pub near: PathBuf,
}

impl OneTrial {
    /// The trial `spec` of the one-trial study `loaded` that the command `command` (`trial`,
    /// `replay`) made from `arguments` (its arguments with every path absolute), which read
    /// `files`; the program's commit is looked up beside `near`.
    pub fn of_command(
        loaded: LoadedStudy,
        spec: TrialSpec,
        replay: Option<(TrialLabels, RecordedStream)>,
        files: Vec<PathBuf>,
        command: &str,
        arguments: &impl Serialize,
        near: &Path,
    ) -> anyhow::Result<Self> {
        Ok(Self {
            loaded,
            spec,
            replay,
            fingerprint: fingerprint(&files)?,
            files,
            rerun: Some(Rerun {
                command: command.into(),
                arguments: serde_json::to_value(arguments)?,
            }),
            near: near.to_path_buf(),
        })
    }

    /// Runs the trial; `observer` sees every tick.
    pub fn run(&mut self, observer: &mut dyn TrialObserver) -> anyhow::Result<TrialRecord> {
        run_in(&self.loaded, &self.spec, &mut self.replay, observer)
    }

    /// Who the trial's person is: the subject's id, or the recording's name.
    pub fn subject(&self) -> &str {
        subject_of(&self.loaded, &self.spec, &self.replay)
    }

    /// The manifest of the folder the trial is written to.
    fn manifest(&self) -> Manifest {
        let mut m = Manifest::of(
            &self.loaded,
            Shard::ALL,
            &[&self.spec],
            true,
            git_commit(&self.near),
        );
        m.study_file = String::new();
        m.study_hash = format!("{:016x}", self.fingerprint);
        m.rerun = self.rerun.clone();
        m
    }
}

fn subject_of<'a>(
    loaded: &'a LoadedStudy,
    spec: &TrialSpec,
    replay: &'a Option<(TrialLabels, RecordedStream)>,
) -> &'a str {
    match replay {
        Some((labels, _)) => &labels.subject,
        None => loaded
            .subjects
            .get(spec.subject)
            .map_or("", |s| s.id.as_str()),
    }
}

/// Runs the trial `spec` of `loaded` (a replay of its recording if given).
fn run_in(
    loaded: &LoadedStudy,
    spec: &TrialSpec,
    replay: &mut Option<(TrialLabels, RecordedStream)>,
    observer: &mut dyn TrialObserver,
) -> anyhow::Result<TrialRecord> {
    let ran = match replay {
        Some((labels, stream)) => loaded.run_input(spec, labels, stream, observer),
        None => loaded.run_trial(spec, observer),
    };
    ran.with_context(|| super::which_trial(spec, subject_of(loaded, spec, replay)))
}

/// The fingerprint of the bytes of `files`, in order.
fn fingerprint(files: &[PathBuf]) -> anyhow::Result<u64> {
    let mut bytes = Vec::new();
    for f in files {
        bytes.extend(fs::read(f).with_context(|| format!("reading {}", f.display()))?);
        bytes.push(0);
    }
    Ok(fnv1a64(&bytes))
}

/// Watching the trial while it runs (`--live`). (`trial` and `replay` record their other
/// arguments in the manifest for `export`; these are not recorded.)
#[derive(Debug, Clone, Default, Args, Serialize, Deserialize)]
pub struct LiveArgs {
    /// Serve the trial while it runs to the Foxglove app (open connection, Foxglove
    /// WebSocket, the address printed); the trial starts once the app subscribes.
    #[arg(long)]
    pub live: bool,
    /// The port to serve on, on 127.0.0.1 (0: any free port).
    #[arg(long, default_value_t = 8765, requires = "live")]
    pub live_port: u16,
    /// Trial seconds per wall-clock second (1: real time).
    #[arg(
        long,
        default_value_t = 1.0,
        requires = "live",
        allow_negative_numbers = true
    )]
    pub speed: f64,
}

/// Runs the trial, writes `ticks.csv`, `trials.csv` and `manifest.json` into `out`, and the
/// trial as MCAP to `mcap` if given; serves it live if asked.
pub(super) fn run_and_write(
    one: &mut OneTrial,
    out: &Path,
    mcap: Option<&Path>,
    live: &LiveArgs,
) -> anyhow::Result<()> {
    if live.live && !intent_teleop::viz::SPEEDS.contains(&live.speed) {
        anyhow::bail!(
            "--speed must be a number from {} to {}, got {}",
            intent_teleop::viz::SPEEDS.start(),
            intent_teleop::viz::SPEEDS.end(),
            live.speed
        );
    }
    // Made before the run, so that a bad folder is said at once, not after a live session.
    fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut csv = CsvObserver::new(Vec::new(), Vec::new(), None::<Vec<u8>>);
    let mut recorder = FrameRecorder::default();
    {
        let mut observers: Vec<&mut dyn TrialObserver> = vec![&mut csv];
        if mcap.is_some() {
            observers.push(&mut recorder);
        }
        run_observed(one, observers, live)?;
    }
    write_single(
        out,
        one.loaded.scenes[0].chain.dof(),
        &csv.ticks,
        &csv.trials,
        &one.manifest(),
    )?;
    if let (Some(path), Some(record)) = (mcap, &recorder.record) {
        let labels = super::super::export::trial_labels(record);
        super::super::export::write_recorded_mcap(
            &one.loaded,
            one.spec.scene,
            &one.spec.target,
            &recorder,
            labels,
            path,
        )?;
        println!("MCAP: {}", path.display());
    }
    Ok(())
}

/// Runs the trial with every observer of `observers`, and the live view if asked.
fn run_observed(
    one: &mut OneTrial,
    mut observers: Vec<&mut dyn TrialObserver>,
    live: &LiveArgs,
) -> anyhow::Result<()> {
    if live.live {
        return run_live(one, observers, live);
    }
    one.run(&mut observers).map(|_| ())
}

#[cfg(feature = "live")]
fn run_live(
    one: &mut OneTrial,
    mut observers: Vec<&mut dyn TrialObserver>,
    live: &LiveArgs,
) -> anyhow::Result<()> {
    use intent_teleop::viz::live::LiveView;
    let OneTrial {
        loaded,
        spec,
        replay,
        ..
    } = one;
    let (scene, arm, truth) =
        super::super::export::arm_and_truth(loaded, spec.scene, &spec.target)?;
    let trial = intent_teleop::viz::TrialScene {
        scene: &scene.scene,
        targets: &scene.targets,
        truth,
        chain: &scene.chain,
        arm: &arm,
        labels: Default::default(),
    };
    let mut view =
        LiveView::serve(&trial, live.live_port, live.speed).context("starting the live view")?;
    println!(
        "live view at {} (in Foxglove: Open connection, Foxglove WebSocket, that address; or \
         open {})",
        view.address(),
        view.app_url()
    );
    println!("the trial starts when the app subscribes to a topic (Ctrl-C to stop)");
    view.wait_for_subscriber();
    println!(
        "running; the view stays up until the app disconnects, at most {LINGER_S} s after the end"
    );
    let mut all: Vec<&mut dyn TrialObserver> = observers
        .iter_mut()
        .map(|o| &mut **o as &mut dyn TrialObserver)
        .collect();
    all.push(&mut view);
    let ran = run_in(loaded, spec, replay, &mut all).map(|_| ());
    drop(all);
    view.finish(std::time::Duration::from_secs(LINGER_S));
    ran
}

/// How long the live view stays up after the trial, for the app to be sent what remains, s.
#[cfg(feature = "live")]
const LINGER_S: u64 = 10;

#[cfg(not(feature = "live"))]
fn run_live(
    _one: &mut OneTrial,
    _observers: Vec<&mut dyn TrialObserver>,
    _live: &LiveArgs,
) -> anyhow::Result<()> {
    anyhow::bail!(
        "--live needs the program built with the `live` feature: \
         cargo run --release --features live -- trial ... --live"
    )
}
