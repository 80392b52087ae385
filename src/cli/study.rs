//! `plan`, `run`, `merge`, `trial`, `replay`: studies from the command line.
//!
//! A run writes into `results/<study>/.partial/` one pair of chunk files (ticks and trials) per
//! chunk of trials, each renamed into place when complete; when every chunk is done they are
//! joined into `trials.csv` and `ticks.csv` and `manifest.json` is written last. An interrupted
//! run leaves only `.partial/`, which `--resume` continues (refusing if the study changed).

use std::fs;
use std::io::{BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use intent_teleop::intent::ModelBank;
use intent_teleop::operator::SubjectProfile;
use intent_teleop::study::merge::merge_csv;
use intent_teleop::study::trial::TrialLabels;
use intent_teleop::study::{
    read_text, tick_header, CsvObserver, LoadedScene, LoadedStudy, Mode, SceneLayout, Shard, Study,
    TrialSpec, TRIAL_HEADER,
};
use rayon::prelude::*;
use serde_json::json;

use super::output::write_atomic;
use super::scene::load as load_scene;

/// Trials per chunk file: the unit of resumption. Fixed, so chunking is the same for any
/// thread count.
const CHUNK: usize = 16;

/// Reads a subject file.
pub fn load_subject(path: &Path) -> anyhow::Result<SubjectProfile> {
    let text = read_text(path, "subject")?;
    SubjectProfile::from_toml_str(&text)
        .with_context(|| format!("in the subject {}", path.display()))
}

/// Reads a model file and checks it against a scene.
pub fn load_model(path: &Path, scene: &LoadedScene) -> anyhow::Result<ModelBank> {
    let text = read_text(path, "model")?;
    ModelBank::from_json_str_for_scene(&text, &scene.scene).with_context(|| {
        format!(
            "the model {} does not fit the scene `{}`",
            path.display(),
            scene.scene.name
        )
    })
}

pub fn load_study(path: &Path) -> anyhow::Result<LoadedStudy> {
    Ok(LoadedStudy::load(path)?)
}

/// Runs one trial; returns its tick rows and its trial row as CSV bytes.
fn run_one(loaded: &LoadedStudy, spec: &TrialSpec) -> anyhow::Result<(Vec<u8>, Vec<u8>)> {
    let mut obs = CsvObserver {
        ticks: Vec::new(),
        trials: Vec::new(),
    };
    loaded.run_trial(spec, &mut obs).with_context(|| {
        let subject = loaded
            .subjects
            .get(spec.subject)
            .map_or("?", |s| s.id.as_str());
        format!(
            "trial {} ({} / {} / {})",
            spec.id, subject, spec.target, spec.mode
        )
    })?;
    Ok((obs.ticks, obs.trials))
}

#[derive(Debug, Args)]
#[command(
    after_help = "Example:\n  intent-teleop plan studies/pilot.toml\n  intent-teleop plan studies/pilot.toml --shard 0/4"
)]
pub struct PlanArgs {
    /// The study file (TOML).
    study: PathBuf,
    /// Only this shard's trials, `i/n`.
    #[arg(long)]
    shard: Option<String>,
}

pub fn plan(args: PlanArgs) -> anyhow::Result<ExitCode> {
    let loaded = load_study(&args.study)?;
    let shard = parse_shard(args.shard.as_deref())?;
    let mut out = std::io::stdout().lock();
    writeln!(out, "trial_id,scene,subject,target,mode,repetition,seed")?;
    for t in loaded.plan().iter().filter(|t| shard.contains(t.id)) {
        writeln!(
            out,
            "{},{},{},{},{},{},{}",
            t.id,
            loaded.scenes[t.scene].scene.name,
            loaded.subjects[t.subject].id,
            t.target,
            t.mode,
            t.repetition,
            t.seed
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

fn parse_shard(arg: Option<&str>) -> anyhow::Result<Shard> {
    if let Some(s) = arg {
        return s.parse::<Shard>().context("--shard");
    }
    // A Slurm job array gives the shard through its environment.
    match (
        std::env::var("SLURM_ARRAY_TASK_ID"),
        std::env::var("SLURM_ARRAY_TASK_COUNT"),
    ) {
        (Ok(i), Ok(n)) => format!("{i}/{n}")
            .parse::<Shard>()
            .context("SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT"),
        _ => Ok(Shard::ALL),
    }
}

#[derive(Debug, Args)]
#[command(
    after_help = "Example:\n  intent-teleop run studies/pilot.toml --threads 2\n  \
    intent-teleop run studies/pilot.toml --shard 3/16   # one task of a job array\n  \
    intent-teleop run studies/pilot.toml --resume       # after an interruption"
)]
pub struct RunArgs {
    /// The study file (TOML).
    study: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Run only this shard, `i/n` (default from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT).
    #[arg(long)]
    shard: Option<String>,
    /// Continue an interrupted run, skipping finished trials.
    #[arg(long)]
    resume: bool,
    /// Replace a finished result.
    #[arg(long)]
    force: bool,
    /// Results folder (default `results/<study>`, or `results/<study>/shard-i-of-n`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

pub struct RunOutcome {
    pub dir: PathBuf,
    pub trials: usize,
}

pub fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let outcome = run_study(&args)?;
    println!(
        "{} trials; results in {}",
        outcome.trials,
        outcome.dir.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn manifest(
    loaded: &LoadedStudy,
    shard: Shard,
    trials: &[&TrialSpec],
    complete: bool,
) -> serde_json::Value {
    json!({
        "format": 1,
        "program": "intent-teleop",
        "version": env!("CARGO_PKG_VERSION"),
        "git_commit": git_commit(&loaded.path),
        "study_file": loaded.path.display().to_string(),
        "study_hash": format!("{:016x}", loaded.hash),
        "study": loaded.study,
        "shard": shard,
        "trials": trials.len(),
        "first_trial_id": trials.first().map(|t| t.id),
        "targets": loaded.target_labels(),
        "subjects": loaded.subjects.iter().map(|s| json!({"id": s.id, "skill": s.skill.name()})).collect::<Vec<_>>(),
        "layout": loaded.scenes.iter().map(|s| SceneLayout::of(&s.scene)).collect::<Vec<_>>(),
        "complete": complete,
    })
}

fn git_commit(near: &Path) -> String {
    let dir = near
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(dir)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into())
}

pub fn run_study(args: &RunArgs) -> anyhow::Result<RunOutcome> {
    let loaded = load_study(&args.study)?;
    let shard = parse_shard(args.shard.as_deref())?;
    let plan = loaded.plan();
    let trials: Vec<&TrialSpec> = plan.iter().filter(|t| shard.contains(t.id)).collect();
    let dir = match &args.out {
        Some(d) => d.clone(),
        None if shard == Shard::ALL => PathBuf::from("results").join(&loaded.study.name),
        None => PathBuf::from("results")
            .join(&loaded.study.name)
            .join(format!("shard-{}-of-{}", shard.index, shard.count)),
    };
    let partial = dir.join(".partial");
    let final_manifest = dir.join("manifest.json");
    let draft = manifest(&loaded, shard, &trials, false);
    // Check the output folder before any trial runs.
    fs::create_dir_all(&dir)
        .with_context(|| format!("creating the results folder {}", dir.display()))?;
    if final_manifest.exists() && !args.force && !args.resume {
        bail!(
            "{} holds a finished result; use --force to replace it",
            dir.display()
        );
    }
    if final_manifest.exists() && args.force && !args.resume {
        // The old result goes before any new file lands, so the folder never pairs an old
        // manifest, report or figures with new trials.
        fs::remove_file(&final_manifest)
            .with_context(|| format!("removing {}", final_manifest.display()))?;
        let report = dir.join("report.md");
        if report.exists() {
            fs::remove_file(&report).with_context(|| format!("removing {}", report.display()))?;
        }
        let figures = dir.join("figures");
        if figures.is_dir() {
            fs::remove_dir_all(&figures)
                .with_context(|| format!("removing {}", figures.display()))?;
        }
    }
    if partial.exists() {
        if !args.resume {
            bail!(
                "{} holds an interrupted run: continue it with --resume, or delete {}",
                dir.display(),
                partial.display()
            );
        }
        let text = read_text(&partial.join("manifest.json"), "interrupted run's manifest")?;
        let old: serde_json::Value =
            serde_json::from_str(&text).context("the interrupted run's manifest")?;
        if old["study_hash"] != draft["study_hash"] || old["shard"] != draft["shard"] {
            bail!(
                "the study or one of its files changed since the interrupted run in {} (fingerprint {} then, {} now): rerun without --resume into a fresh folder",
                dir.display(),
                old["study_hash"],
                draft["study_hash"]
            );
        }
    } else {
        fs::create_dir_all(&partial).with_context(|| format!("creating {}", partial.display()))?;
        write_atomic(&partial.join("manifest.json"), |w| {
            serde_json::to_writer_pretty(&mut *w, &draft)?;
            Ok(())
        })?;
    }

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .context("starting the worker threads")?;
    let chunks: Vec<&[&TrialSpec]> = trials.chunks(CHUNK).collect();
    let chunk_name = |c: &[&TrialSpec], kind: &str| {
        partial.join(format!(
            "chunk-{:09}.{kind}.csv",
            c.first().map_or(0, |t| t.id)
        ))
    };
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(trials.len() as u64)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} trials  {elapsed} elapsed, about {eta} to go",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    for c in &chunks {
        let (ticks_path, trials_path) = (chunk_name(c, "ticks"), chunk_name(c, "trials"));
        if trials_path.exists() && ticks_path.exists() {
            bar.inc(c.len() as u64);
            continue;
        }
        let results: Vec<anyhow::Result<(Vec<u8>, Vec<u8>)>> = pool.install(|| {
            c.par_iter()
                .map(|t| {
                    let r = run_one(&loaded, t);
                    bar.inc(1);
                    r
                })
                .collect()
        });
        let mut ticks = Vec::new();
        let mut rows = Vec::new();
        for r in results {
            let (t, row) = r?;
            ticks.extend(t);
            rows.extend(row);
        }
        // Ticks first: a chunk counts as done once its trials file exists.
        write_atomic(&ticks_path, |w| Ok(w.write_all(&ticks)?))?;
        write_atomic(&trials_path, |w| Ok(w.write_all(&rows)?))?;
    }
    bar.finish_and_clear();

    // Join the chunks, in order, under the headers.
    let n_joints = loaded.scenes.first().map_or(0, |s| s.chain.dof());
    for (name, kind, header) in [
        ("ticks.csv", "ticks", tick_header(n_joints)),
        ("trials.csv", "trials", TRIAL_HEADER.to_string()),
    ] {
        write_atomic(&dir.join(name), |w| {
            writeln!(w, "{header}")?;
            for c in &chunks {
                let p = chunk_name(c, kind);
                let mut f =
                    fs::File::open(&p).with_context(|| format!("reading {}", p.display()))?;
                std::io::copy(&mut f, w)?;
            }
            Ok(())
        })?;
    }
    write_atomic(&final_manifest, |w| {
        serde_json::to_writer_pretty(&mut *w, &manifest(&loaded, shard, &trials, true))?;
        writeln!(w)?;
        Ok(())
    })?;
    fs::remove_dir_all(&partial).with_context(|| format!("removing {}", partial.display()))?;
    Ok(RunOutcome {
        dir,
        trials: trials.len(),
    })
}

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
        let m: serde_json::Value = serde_json::from_str(&read_text(&p, "shard manifest")?)
            .with_context(|| format!("{} is not a manifest", p.display()))?;
        if m["complete"] != json!(true) {
            bail!("{} is not a finished shard", s.display());
        }
        manifests.push(m);
    }
    let first = &manifests[0];
    let count = first["shard"]["count"].as_u64().unwrap_or(0);
    let mut seen = vec![false; count as usize];
    for (m, s) in manifests.iter().zip(&args.shards) {
        if m["study_hash"] != first["study_hash"] || m["shard"]["count"] != first["shard"]["count"]
        {
            bail!(
                "{} comes from another study or another sharding than {}",
                s.display(),
                args.shards[0].display()
            );
        }
        let i = m["shard"]["index"].as_u64().unwrap_or(u64::MAX) as usize;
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
    for name in ["ticks.csv", "trials.csv"] {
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
    merged["shard"] = json!(Shard::ALL);
    let total: u64 = manifests
        .iter()
        .map(|m| m["trials"].as_u64().unwrap_or(0))
        .sum();
    merged["trials"] = json!(total);
    merged["first_trial_id"] = json!(0);
    merged["merged_from"] = json!(args
        .shards
        .iter()
        .map(|s| s.display().to_string())
        .collect::<Vec<_>>());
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

fn parse_mode(text: &str) -> anyhow::Result<Mode> {
    text.parse()
        .map_err(|e: String| anyhow::anyhow!(e))
        .context("--mode")
}

/// Refuses a `--target` the scene does not have, naming those it has.
fn check_target(scene: &LoadedScene, path: &Path, label: &str) -> anyhow::Result<()> {
    if !scene.targets.iter().any(|t| t.label == label) {
        let all: Vec<&str> = scene.targets.iter().map(|t| t.label.as_str()).collect();
        bail!(
            "--target {label}: the scene {} has {}",
            path.display(),
            all.join(", ")
        );
    }
    Ok(())
}

/// Writes one trial's rows under headers into `dir` and prints its summary.
fn write_single(dir: &Path, n_joints: usize, ticks: &[u8], trial: &[u8]) -> anyhow::Result<()> {
    write_atomic(&dir.join("ticks.csv"), |w| {
        writeln!(w, "{}", tick_header(n_joints))?;
        Ok(w.write_all(ticks)?)
    })?;
    write_atomic(&dir.join("trials.csv"), |w| {
        writeln!(w, "{TRIAL_HEADER}")?;
        Ok(w.write_all(trial)?)
    })?;
    let row = String::from_utf8_lossy(trial);
    let mut out = std::io::stdout().lock();
    for (k, v) in TRIAL_HEADER.split(',').zip(row.trim_end().split(',')) {
        writeln!(out, "{k:>32}  {v}")?;
    }
    writeln!(out, "\nticks and trial: {}", dir.display())?;
    Ok(())
}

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
    /// unassisted, max-projection, hmm or oracle.
    #[arg(long, default_value = "hmm")]
    mode: String,
    /// The trial's seed.
    #[arg(long, default_value_t = 1)]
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
    let (ticks, row) = run_one(&loaded, &spec)?;
    write_single(&args.out, loaded.scenes[0].chain.dof(), &ticks, &row)?;
    Ok(ExitCode::SUCCESS)
}

/// A one-trial study with default settings, for `trial` and `replay`.
fn single_study(
    scene: &Path,
    subject: &Path,
    model: &Path,
    target: &str,
    mode: Mode,
    seed: u64,
) -> anyhow::Result<Study> {
    let text = format!(
        "name = \"trial\"\nseed = {seed}\nscenes = [{:?}]\nsubjects = [{:?}]\ntargets = [{target:?}]\nmodes = [{:?}]\nmodel = {:?}\n",
        scene.display().to_string(),
        subject.display().to_string(),
        mode.name(),
        model.display().to_string()
    );
    Ok(Study::from_toml_str(&text)?)
}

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
    #[arg(long, default_value_t = 4)]
    repetitions: usize,
    /// Seed of the start poses and the demonstrator.
    #[arg(long, default_value_t = 2013)]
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

/// Runs a whole study into `out`, replacing what is there (the demo's use).
pub fn run_study_into(
    study: &Path,
    out: &Path,
    threads: Option<usize>,
) -> anyhow::Result<RunOutcome> {
    let partial = out.join(".partial");
    if partial.exists() {
        fs::remove_dir_all(&partial).with_context(|| format!("removing {}", partial.display()))?;
    }
    run_study(&RunArgs {
        study: study.to_path_buf(),
        threads,
        shard: Some("0/1".into()),
        resume: false,
        force: true,
        out: Some(out.to_path_buf()),
        quiet: false,
    })
}

#[derive(Debug, Args)]
#[command(
    after_help = "Example:\n  intent-teleop replay data/recordings/wpi_geomagic_touch_pose.csv --target C1/top --mode hmm\n  \
    intent-teleop replay data/recordings/usf_omni_increments_trans.txt --rate 100 --mode unassisted --target B2/top"
)]
pub struct ReplayArgs {
    #[command(flatten)]
    input: super::stream::InputArgs,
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
    /// unassisted, max-projection, hmm or oracle.
    #[arg(long, default_value = "hmm")]
    mode: String,
    /// Where to write ticks.csv and trials.csv.
    #[arg(long, default_value = "results/replay")]
    out: PathBuf,
}

/// Replays a recording open loop through the same trial loop: the recorded motion drives the
/// arm in every mode, and both recognisers report what they saw.
pub fn replay(args: ReplayArgs) -> anyhow::Result<ExitCode> {
    let mode = parse_mode(&args.mode)?;
    let scene = load_scene(&args.scene)?;
    let model = load_model(&args.model, &scene)?;
    check_target(&scene, &args.scene, &args.target)?;
    let mut stream = super::stream::load_stream(&args.input)?;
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
    };
    let labels = TrialLabels {
        trial_id: 0,
        subject: args.input_name(),
        skill: "recorded".into(),
        target: args.target.clone(),
        mode,
        repetition: 0,
        seed: 0,
    };
    let mut obs = CsvObserver {
        ticks: Vec::new(),
        trials: Vec::new(),
    };
    loaded.run_input(&spec, &labels, &mut stream, &mut obs)?;
    fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    write_single(
        &args.out,
        loaded.scenes[0].chain.dof(),
        &obs.ticks,
        &obs.trials,
    )?;
    Ok(ExitCode::SUCCESS)
}

impl ReplayArgs {
    fn input_name(&self) -> String {
        self.input.file_name()
    }
}
