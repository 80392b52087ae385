//! `intent-teleop export RESULTS --trial ID --to mcap OUT.mcap`: one trial of a results folder
//! (a study's, or that of `trial` or `replay`) as an MCAP file for Foxglove, re-run from what
//! the manifest records and checked against the results' `ticks.csv`.

use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::{Args, ValueEnum};
use intent_teleop::report::Results;
use intent_teleop::study::{LoadedScene, LoadedStudy, Rerun, TrialRecord};
use intent_teleop::viz::{write_mcap, ArmGeometry, FrameRecorder, TrialScene};

use super::output::write_atomic;
use super::study::{replay_prepare, trial_prepare, OneTrial, ReplayArgs, TrialArgs};

/// The file formats a trial exports to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExportFormat {
    /// MCAP with the Foxglove SDK's schemas (open it in the Foxglove app).
    Mcap,
}

/// `intent-teleop export`.
#[derive(Debug, Args)]
#[command(
    after_help = "Example:\n  intent-teleop run studies/guard.toml --out /tmp/guard\n  \
intent-teleop export /tmp/guard --trial 17 --to mcap /tmp/trial-17.mcap\n  \
intent-teleop trial --subject subjects/s1-skilled.toml --target C1/top --out /tmp/one\n  \
intent-teleop export /tmp/one --trial 0 /tmp/one.mcap\n\n\
The trial is run again from the study file the manifest names (its fingerprint must match) and \
the trial's seed, or for a `trial` or `replay` folder from the command its manifest records (the \
files it read unchanged); the re-run must give the tool positions of ticks.csv bit for bit, or nothing \
is written. Open the file in the Foxglove app: the 3D panel shows the arm, the table, the \
objects (a knocked one moves), every target preshape (the true one larger), a marker at each \
recogniser's answer and the tool's path; the Plot panel draws /recognizers/*.posterior[i] and \
/trial.position_error_m over the trial's clock."
)]
pub struct ExportArgs {
    /// A results folder (`manifest.json`, `trials.csv`, `ticks.csv`): a study's, or that of
    /// `trial` or `replay`.
    results: PathBuf,
    /// The trial's id (`trials.csv`'s `trial_id`).
    #[arg(long)]
    trial: u64,
    /// The format.
    #[arg(long, value_enum, default_value = "mcap")]
    to: ExportFormat,
    /// The study file, if not where the manifest says it was run from.
    #[arg(long)]
    study: Option<PathBuf>,
    /// The file to write (`trial-17.mcap`).
    out: PathBuf,
}

pub fn export(args: ExportArgs) -> anyhow::Result<ExitCode> {
    let results = Results::load(&args.results)
        .with_context(|| format!("reading the results in {}", args.results.display()))?;
    let trials_csv = args.results.join("trials.csv");
    let Some(row) = results.trial(args.trial) else {
        let ids = results.trials.iter().map(|t| t.trial_id);
        let (lo, hi) = (ids.clone().min().unwrap_or(0), ids.max().unwrap_or(0));
        bail!(
            "{} has no trial {} (its trial ids run from {lo} to {hi})",
            trials_csv.display(),
            args.trial
        );
    };
    let manifest_path = args.results.join("manifest.json");
    let mut one = match &results.manifest.rerun {
        Some(rerun) => {
            if args.study.is_some() {
                bail!(
                    "{} was made by `intent-teleop {}`, not from a study file: drop --study",
                    args.results.display(),
                    rerun.command
                );
            }
            one_of_rerun(&results, rerun, &manifest_path)?
        }
        None => one_of_study(&results, &args, &manifest_path)?,
    };
    let spec = one.spec.clone();
    let subject = one.subject().to_string();
    let first = spec.first_target.as_deref().unwrap_or("");
    if spec.id != row.trial_id
        || spec.target != row.target
        || spec.mode != row.mode
        || subject != row.subject
        || first != row.first_target
        || spec.repetition != row.repetition
    {
        bail!(
            "trial {} run again is {subject} / {} / {} / first target `{first}` / repetition \
             {}, but {} says {} / {} / {} / first target `{}` / repetition {}",
            args.trial,
            spec.target,
            spec.mode,
            spec.repetition,
            trials_csv.display(),
            row.subject,
            row.target,
            row.mode,
            row.first_target,
            row.repetition
        );
    }
    let mut recorder = FrameRecorder::default();
    one.run(&mut recorder)
        .with_context(|| format!("running trial {} again", args.trial))?;
    check_rerun(&results, args.trial, &recorder)?;

    let record = recorder
        .record
        .as_ref()
        .context("the trial left no record")?;
    let mut labels = trial_labels(record);
    labels.insert("study".into(), results.manifest.name().to_string());
    labels.insert("trial_id".into(), spec.id.to_string());
    labels.insert("results_commit".into(), results.manifest.git_commit.clone());
    match args.to {
        ExportFormat::Mcap => write_recorded_mcap(
            &one.loaded,
            spec.scene,
            &spec.target,
            &recorder,
            labels,
            &args.out,
        )?,
    }
    println!(
        "trial {} ({} ticks, {:.2} s) in {}",
        args.trial,
        recorder.ticks.len(),
        record.completion_time_s,
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// The trial `args.trial` of a study's folder, from the study file the manifest names (or
/// `--study`), its fingerprint checked.
fn one_of_study(
    results: &Results,
    args: &ExportArgs,
    manifest_path: &Path,
) -> anyhow::Result<OneTrial> {
    let study_path = args
        .study
        .clone()
        .unwrap_or_else(|| PathBuf::from(&results.manifest.study_file));
    let study = LoadedStudy::load(&study_path).with_context(|| {
        format!(
            "reading the study {} that {} names (give it with --study if it moved)",
            study_path.display(),
            manifest_path.display()
        )
    })?;
    let hash = format!("{:016x}", study.hash);
    if hash != results.manifest.study_hash {
        bail!(
            "{} or a file it names has changed since {} was made (fingerprint {hash}, the \
             manifest says {}): the trial cannot be run again as it was",
            study_path.display(),
            results.dir.display(),
            results.manifest.study_hash
        );
    }
    let Some(spec) = study.plan()?.into_iter().find(|s| s.id == args.trial) else {
        bail!(
            "the plan of {} has no trial {}",
            study_path.display(),
            args.trial
        );
    };
    Ok(OneTrial {
        fingerprint: study.hash,
        loaded: study,
        spec,
        replay: None,
        rerun: None,
        files: vec![study_path.clone()],
        near: study_path,
    })
}

/// The trial of a one-trial folder (`intent-teleop trial`, `replay`), from the command and
/// arguments its manifest records, the files they read checked against its fingerprint.
fn one_of_rerun(
    results: &Results,
    rerun: &Rerun,
    manifest_path: &Path,
) -> anyhow::Result<OneTrial> {
    let bad = |e: serde_json::Error| {
        anyhow::anyhow!(
            "{}: `rerun.arguments` are not those of `intent-teleop {}`: {e}",
            manifest_path.display(),
            rerun.command
        )
    };
    let again = || {
        format!(
            "running `intent-teleop {}` again as {} records it",
            rerun.command,
            manifest_path.display()
        )
    };
    let one = match rerun.command.as_str() {
        "trial" => {
            let a: TrialArgs = serde_json::from_value(rerun.arguments.clone()).map_err(bad)?;
            trial_prepare(&a).with_context(again)?
        }
        "replay" => {
            let a: ReplayArgs = serde_json::from_value(rerun.arguments.clone()).map_err(bad)?;
            replay_prepare(&a).with_context(again)?
        }
        other => bail!(
            "{}: `rerun.command` is `{other}`; this program runs again `trial` and `replay`",
            manifest_path.display()
        ),
    };
    let hash = format!("{:016x}", one.fingerprint);
    if hash != results.manifest.study_hash {
        let files: Vec<String> = one.files.iter().map(|f| f.display().to_string()).collect();
        bail!(
            "a file the trial read ({}) has changed since {} was made (fingerprint {hash}, the \
             manifest says {}): the trial cannot be run again as it was",
            files.join(", "),
            results.dir.display(),
            results.manifest.study_hash
        );
    }
    Ok(one)
}

/// Refuses a re-run whose tool positions are not `ticks.csv`'s, bit for bit (another build, or
/// results that were edited).
fn check_rerun(results: &Results, id: u64, recorder: &FrameRecorder) -> anyhow::Result<()> {
    let ticks_csv = results.ticks_path();
    let mut outcome: anyhow::Result<()> = Ok(());
    let mut seen = false;
    results
        .for_each_trial_ticks(
            |t| t.trial_id == id,
            |_, rows| {
                seen = true;
                if rows.len() != recorder.ticks.len() {
                    outcome = Err(anyhow::anyhow!(
                        "the re-run of trial {id} has {} ticks, {} has {}: the results were made \
                         by another build, or changed",
                        recorder.ticks.len(),
                        ticks_csv.display(),
                        rows.len()
                    ));
                    return Ok(());
                }
                for (k, (row, tick)) in rows.iter().zip(&recorder.ticks).enumerate() {
                    let p = tick.tool.translation;
                    let same = row
                        .tool_xyz_m
                        .iter()
                        .zip([p.x, p.y, p.z])
                        .all(|(a, b)| a.to_bits() == b.to_bits());
                    if !same {
                        outcome = Err(anyhow::anyhow!(
                            "the re-run of trial {id} puts the tool at {:?} m on tick {k}, {} \
                             has {:?}: the results were made by another build, or changed",
                            [p.x, p.y, p.z],
                            ticks_csv.display(),
                            row.tool_xyz_m
                        ));
                        break;
                    }
                }
                Ok::<(), intent_teleop::report::ReportError>(())
            },
        )
        .with_context(|| format!("reading {}", ticks_csv.display()))?;
    if !seen {
        bail!(
            "{} has no ticks of trial {id}: the re-run cannot be checked",
            ticks_csv.display()
        );
    }
    outcome
}

/// The MCAP metadata of a trial from its record: scene, subject, skill, mode, target, first
/// target, repetition, seed, success, completion time and the program.
pub(super) fn trial_labels(record: &TrialRecord) -> BTreeMap<String, String> {
    [
        ("trial_id", record.trial_id.to_string()),
        ("scene", record.scene.clone()),
        ("subject", record.subject.clone()),
        ("skill", record.skill.name().to_string()),
        ("mode", record.mode.name().to_string()),
        ("target", record.target.clone()),
        ("first_target", record.first_target.clone()),
        ("repetition", record.repetition.to_string()),
        ("seed", record.seed.to_string()),
        ("success", record.success.to_string()),
        (
            "completion_time_s",
            format!("{:.3}", record.completion_time_s),
        ),
        (
            "program",
            format!("intent-teleop {}", env!("CARGO_PKG_VERSION")),
        ),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

/// Scene `scene` of `study`, its arm's shapes and the index of the target `target`: what a
/// [`TrialScene`] borrows.
pub(super) fn arm_and_truth<'a>(
    study: &'a LoadedStudy,
    scene: usize,
    target: &str,
) -> anyhow::Result<(&'a LoadedScene, ArmGeometry, usize)> {
    let loaded = study
        .scenes
        .get(scene)
        .context("the trial's scene is not loaded")?;
    let arm = ArmGeometry::from_urdf_str(&loaded.urdf_text, &loaded.chain)?;
    let truth = loaded
        .targets
        .iter()
        .position(|t| t.label == target)
        .with_context(|| format!("`{target}` is not one of the scene's targets"))?;
    Ok((loaded, arm, truth))
}

/// Writes the trial `recorder` kept (scene `scene` of `study`, true target `target`) as MCAP to
/// `out`, whole or not at all.
pub(super) fn write_recorded_mcap(
    study: &LoadedStudy,
    scene: usize,
    target: &str,
    recorder: &FrameRecorder,
    labels: BTreeMap<String, String>,
    out: &Path,
) -> anyhow::Result<()> {
    let (loaded, arm, truth) = arm_and_truth(study, scene, target)?;
    let trial = TrialScene {
        scene: &loaded.scene,
        targets: &loaded.targets,
        truth,
        chain: &loaded.chain,
        arm: &arm,
        labels,
    };
    let bytes = write_mcap(&trial, &recorder.ticks, Cursor::new(Vec::new()))?.into_inner();
    write_atomic(out, |w| {
        w.write_all(&bytes)?;
        Ok(())
    })
    .with_context(|| format!("writing {}", out.display()))
}
