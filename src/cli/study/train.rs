//! `intent-teleop train`: the HMM bank from synthetic demonstrations.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::Args;
use intent_teleop::intent::{ModelBank, ShapeFit};
use serde_json::json;

use super::super::output::write_atomic;
use super::super::scene::load as load_scene;
use super::*;

const TRAIN_HELP: &str = "\
Each demonstration runs until the tool has held the preshape for 0.5 s, as a trial ends. Each
grasp's state has two sets of rates: its approach, and its fine phase, used while the tool is
within --fine-radius-mm of the grasp's target (by default the demonstrator's coarse radius, 40 mm
for the shipped subjects), where the operator corrects small errors and the directions to the
object's other grasps and to the objects beyond are mostly those corrections; --one-phase keeps
one set per grasp. With the fine phase, each approach state emits only its own grasp's two
features, the other grasps' at the uniform density of undirected motion: from afar an object's
grasps lie in nearly one direction, and rates fitted to all of them read that agreement, which
any far object shows, as evidence for the object; --approach-all-grasps fits them all (study
those models with `[recognizer.hmm] fairness = \"per-grasp-ratio\"`).

Fits: `labels` (the default) estimates each state's rates from the demonstrations of its grasp,
in each phase (maximum likelihood; the approach rates on other grasps' features then 0), with the
self-transition 0.999; `baum-welch` starts there and refines the start probabilities,
transitions and rates (those held at 0 stay 0) by Baum-Welch on the same demonstrations without
their labels, for at most --fit-iterations iterations, stopping after one that gains less than
--fit-tol in total log-likelihood, or before an update that would cost a state its grasp (the
state nearer another grasp's label-based rates than its own, or fewer demonstrations decoded as
their own grasp than by the label fit). The model file's provenance records a Baum-Welch fit
under `fit` (each shape's iterations, why it stopped, the log-likelihoods); a file without it
was fitted from labels.

--fit-goal-inference also fits goal inference's rationality beta and rotation weight rho by
maximum likelihood of the true targets on the same demonstrations (the mean log posterior of the
true target per tick; memory and confidence at their defaults) and records them in the model
file under `goal_inference`. A study without a `[recognizer.goal]` table then uses them.

Examples:
  intent-teleop train --scene scenes/default.toml --subject subjects/s1-skilled.toml \\
    --out results/models/default.json
  intent-teleop train --out /tmp/bw-model.json --fit baum-welch
  intent-teleop train --out /tmp/goal-model.json --fit-goal-inference";

/// How the shape models are fitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FitArg {
    /// Rates from the labelled demonstrations, the self-transition fixed.
    Labels,
    /// The label fit refined by Baum-Welch on the demonstrations without their labels.
    BaumWelch,
}

#[derive(Debug, Args)]
#[command(after_help = TRAIN_HELP)]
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
    /// One set of rates per grasp, without a fine phase.
    #[arg(long, conflicts_with = "fine_radius_mm")]
    one_phase: bool,
    /// Each grasp's approach state also fits rates to the other grasps' features (by default,
    /// with the fine phase, it emits only its own grasp's, the others' at the uniform density).
    #[arg(long)]
    approach_all_grasps: bool,
    /// The fine phase's radius around each grasp's target, mm [default: the demonstrator's
    /// planning.coarse_radius_mm].
    #[arg(long, allow_negative_numbers = true)]
    fine_radius_mm: Option<f64>,
    /// How the shape models are fitted.
    #[arg(long, value_enum, default_value_t = FitArg::Labels)]
    fit: FitArg,
    /// Baum-Welch: the largest number of iterations (at least 1).
    #[arg(long, default_value_t = 100, allow_negative_numbers = true)]
    fit_iterations: usize,
    /// Baum-Welch: stop after an iteration that gains less than this in total log-likelihood
    /// (0 or more).
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
    fit_tol: f64,
    /// Also fit goal inference's beta and rho by maximum likelihood of the true targets on the
    /// same demonstrations, and record them in the model file.
    #[arg(long)]
    fit_goal_inference: bool,
}

pub fn train(args: TrainArgs) -> anyhow::Result<ExitCode> {
    let fit = shape_fit(&args)?;
    let summary = train_model(&TrainRequest {
        scene: &args.scene,
        subject: &args.subject,
        out: &args.out,
        repetitions: args.repetitions,
        seed: args.seed,
        fine_phase: (!args.one_phase).then_some(args.fine_radius_mm),
        own_grasp_approach: !args.approach_all_grasps,
        fit,
        fit_goal: args.fit_goal_inference,
    })?;
    println!("{summary}");
    Ok(ExitCode::SUCCESS)
}

/// The fit the flags ask for; the Baum-Welch settings are checked even when unused, so a bad
/// value is never silently ignored.
fn shape_fit(args: &TrainArgs) -> anyhow::Result<ShapeFit> {
    if args.fit_iterations == 0 {
        bail!("--fit-iterations 0: expected at least 1 iteration");
    }
    if args.fit_tol.is_nan() || args.fit_tol < 0.0 {
        bail!("--fit-tol {}: expected a number, 0 or more", args.fit_tol);
    }
    Ok(match args.fit {
        FitArg::Labels => ShapeFit::Labels,
        FitArg::BaumWelch => ShapeFit::BaumWelch {
            max_iter: args.fit_iterations,
            tol: args.fit_tol,
        },
    })
}

/// What to train: the flags of `train`.
pub struct TrainRequest<'a> {
    /// The scene file.
    pub scene: &'a Path,
    /// The demonstrator's subject file.
    pub subject: &'a Path,
    /// Where the model goes.
    pub out: &'a Path,
    /// Demonstrations of each grasp.
    pub repetitions: usize,
    /// The seed.
    pub seed: u64,
    /// None: one phase; `Some(None)`: the demonstrator's fine radius; `Some(Some(mm))`.
    pub fine_phase: Option<Option<f64>>,
    /// Whether each approach state emits only its own grasp's features.
    pub own_grasp_approach: bool,
    /// How the shape models are fitted.
    pub fit: ShapeFit,
    /// Whether goal inference's `beta` and `rho` are fitted too.
    pub fit_goal: bool,
}

/// Trains a model and writes it; returns a one-line summary.
pub fn train_model(request: &TrainRequest) -> anyhow::Result<String> {
    let &TrainRequest {
        scene: scene_path,
        subject: subject_path,
        out,
        repetitions,
        seed,
        fine_phase,
        own_grasp_approach,
        fit,
        fit_goal,
    } = request;
    if let Some(Some(r)) = fine_phase {
        if !(r.is_finite() && r > 0.0) {
            bail!("--fine-radius-mm {r}: expected a distance above 0 mm");
        }
    }
    use intent_teleop::study::training::{train_bank, TrainingSettings};
    let scene = load_scene(scene_path)?;
    let subject = load_subject(subject_path)?;
    let settings = TrainingSettings {
        repetitions,
        seed,
        fit,
        fine_phase: fine_phase.is_some(),
        fine_radius_mm: fine_phase.flatten(),
        own_grasp_approach,
        fit_goal_inference: fit_goal,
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
        let phase_flag = match fine_phase {
            None => " --one-phase".to_string(),
            Some(None) => String::new(),
            Some(Some(r)) => format!(" --fine-radius-mm {r}"),
        };
        let approach_flag = if own_grasp_approach {
            ""
        } else {
            " --approach-all-grasps"
        };
        let fit_flags = match fit {
            ShapeFit::Labels => String::new(),
            ShapeFit::BaumWelch { max_iter, tol } => {
                format!(" --fit baum-welch --fit-iterations {max_iter} --fit-tol {tol}")
            }
        };
        let goal_flag = if fit_goal {
            " --fit-goal-inference"
        } else {
            ""
        };
        map.insert(
            "command".into(),
            json!(format!(
                "intent-teleop train --scene {} --subject {} --out {} --repetitions {repetitions} --seed {seed}{phase_flag}{approach_flag}{fit_flags}{goal_flag}",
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
    let goal = match bank.goal_fit() {
        Some(f) => format!(
            "; goal inference: beta {:.1} per m, rho {:.3} m per rad (mean log posterior of the true target {:.3} a tick, {:.3} at the defaults)",
            f.config.beta_per_m,
            f.config.rho_m_per_rad,
            f.mean_log_likelihood,
            f.start_mean_log_likelihood
        ),
        None => String::new(),
    };
    Ok(format!(
        "trained {} shape models ({}{goal}) on {} of {} demonstrations ({} reached and held the preshape in time; {} ticks); model: {}",
        bank.classes().len(),
        fit_summary(&bank),
        report.used,
        report.attempted,
        report.reached,
        report.ticks,
        out.display()
    ))
}

/// `fitted from labels`, or `Baum-Welch: box 12 iterations (stopped by tol), ...`.
fn fit_summary(bank: &ModelBank) -> String {
    let Some(shapes) = bank
        .provenance()
        .get("fit")
        .and_then(|f| f.get("shapes"))
        .and_then(serde_json::Value::as_object)
    else {
        return "fitted from labels".into();
    };
    let each: Vec<String> = shapes
        .iter()
        .map(|(class, r)| {
            let n = r
                .get("iterations")
                .and_then(serde_json::Value::as_u64)
                .unwrap_or(0);
            let how = r
                .get("stopped_by")
                .and_then(serde_json::Value::as_str)
                .unwrap_or("?");
            let noun = if n == 1 { "iteration" } else { "iterations" };
            format!("{class} {n} {noun} (stopped by {how})")
        })
        .collect();
    format!("Baum-Welch: {}", each.join(", "))
}
