//! `intent-teleop run`: a whole study (or one shard of it), in chunks that an interrupted run
//! resumes, the manifest last.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use intent_teleop::study::{read_text, schema, Manifest, Shard, TrialSpec};
use rayon::prelude::*;

use super::super::output::write_atomic;
use super::*;

/// Trials per chunk file: the unit of resumption. Fixed, so chunking is the same for any
/// thread count.
const CHUNK: usize = 16;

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
    #[arg(long, allow_negative_numbers = true)]
    threads: Option<usize>,
    /// Run only this shard, `i/n` (default from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT).
    #[arg(long, allow_hyphen_values = true)]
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

pub(super) fn git_commit(near: &Path) -> String {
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
    let commit = git_commit(&loaded.path);
    let draft = Manifest::of(&loaded, shard, &trials, false, commit.clone());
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
        let old: Manifest =
            serde_json::from_str(&text).context("the interrupted run's manifest")?;
        if old.study_hash != draft.study_hash || old.shard != draft.shard {
            bail!(
                "the study or one of its files changed since the interrupted run in {} (fingerprint {} then, {} now): rerun without --resume into a fresh folder",
                dir.display(),
                old.study_hash,
                draft.study_hash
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
    let with_scores = loaded.study.output.scores;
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
        let scores_path = chunk_name(c, "scores");
        if trials_path.exists() && ticks_path.exists() && (!with_scores || scores_path.exists()) {
            bar.inc(c.len() as u64);
            continue;
        }
        let results: Vec<anyhow::Result<TrialBytes>> = pool.install(|| {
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
        let mut scores = Vec::new();
        for r in results {
            let bytes = r?;
            ticks.extend(bytes.ticks);
            rows.extend(bytes.trial);
            scores.extend(bytes.scores.unwrap_or_default());
        }
        // Scores and ticks first: a chunk counts as done once its trials file exists.
        if with_scores {
            write_atomic(&scores_path, |w| Ok(w.write_all(&scores)?))?;
        }
        write_atomic(&ticks_path, |w| Ok(w.write_all(&ticks)?))?;
        write_atomic(&trials_path, |w| Ok(w.write_all(&rows)?))?;
    }
    bar.finish_and_clear();

    // Join the chunks, in order, under the headers.
    let n_joints = loaded.scenes.first().map_or(0, |s| s.chain.dof());
    let mut outputs = vec![
        ("ticks.csv", "ticks", schema::tick_table(n_joints).header()),
        ("trials.csv", "trials", schema::trial_table().header()),
    ];
    if with_scores {
        outputs.push(("scores.csv", "scores", schema::score_table().header()));
    } else {
        // A scores.csv left by an earlier run of the study with scores on belongs to it.
        let old = dir.join("scores.csv");
        if old.exists() {
            fs::remove_file(&old).with_context(|| format!("removing {}", old.display()))?;
        }
    }
    for (name, kind, header) in outputs {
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
        serde_json::to_writer_pretty(
            &mut *w,
            &Manifest::of(&loaded, shard, &trials, true, commit),
        )?;
        writeln!(w)?;
        Ok(())
    })?;
    fs::remove_dir_all(&partial).with_context(|| format!("removing {}", partial.display()))?;
    Ok(RunOutcome {
        dir,
        trials: trials.len(),
    })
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
