//! `intent-teleop hmm`: evaluating hidden Markov models on sequences, and fitting them by
//! Baum-Welch.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{anyhow, bail, Context};
use clap::{Args, Subcommand};
use intent_teleop::intent::{
    baum_welch, BaumWelchConfig, Categorical, Emission, Evaluation, Exponential, Hmm, HmmError,
    ModelBank, Reestimate, TruncatedExponential,
};
use intent_teleop::scene::ShapeClass;
use serde_json::{json, Map, Value};

use super::output::write_json;

#[derive(Debug, Subcommand)]
pub enum HmmCommand {
    /// Evaluate a model on sequences: log-likelihood, Viterbi path and posteriors, as JSON.
    #[command(after_help = EVAL_HELP)]
    Eval(EvalArgs),
    /// Fit a model to sequences by Baum-Welch (EM), starting from the given model, as JSON.
    #[command(after_help = FIT_HELP)]
    Fit(EvalArgs),
}

const EVAL_HELP: &str = "\
Input (JSON): {\"model\": M, \"sequences\": [...]}; other top-level keys are ignored.
  M = {\"kind\": \"categorical\", \"startprob\": [S], \"transmat\": [S][S], \"emissionprob\": [S][K]}
      a sequence is a list of 0-based symbol indices;
  M = {\"kind\": \"exponential\", \"startprob\": [S], \"transmat\": [S][S], \"rates\": [S][D]}
      independent exponentials per dimension; a sequence is a list of observation vectors of
      length D, values >= 0, null for a missing value (it contributes nothing).
  M = {\"kind\": \"truncated-exponential\", \"upper\": U, \"startprob\": [S], \"transmat\": [S][S],
       \"rates\": [S][D]}
      independent exponentials truncated to [0, U] per dimension (any finite rate); values in
      [0, U], null for a missing value;
  M = {\"kind\": \"file\", \"path\": P, \"shape\": \"cylinder\" | \"sphere\" | \"box\"}
      that shape's HMM from a trained model file (path relative to this JSON file); a sequence
      is a list of observation vectors of length 2K for its K grasps (the K translation
      features, then the K rotation features), null for a missing value.
  Unknown keys inside the model are errors; every probability row must sum to 1 within 1e-9.

Output (JSON): {\"results\": [{\"log_likelihood\", \"viterbi_path\", \"viterbi_log_prob\",
\"posteriors\"}]}, one result per sequence: ln P(x) by the forward algorithm, the Viterbi path
and its joint log-probability max_z ln P(x, z), and P(z_t = s | x) per step. Natural logs.

Example:
  intent-teleop hmm eval tests/fixtures/hmm/healthy_fever.json";

const FIT_HELP: &str = "\
Input (JSON): {\"model\": M, \"sequences\": [...], \"n_iter\": N, \"tol\": T}; other top-level keys
are ignored. M and the sequences are as for `hmm eval` (see `hmm eval --help`): the model to
start from, categorical, exponential, truncated-exponential or a shape model of a model file.
Every sequence needs at least 2 observations. N (at least 1) is the largest number of EM
iterations; T (0 or more) stops EM after an iteration whose total log-likelihood gained less
than T on the one before (hmmlearn's `tol`; with 0, EM runs until rounding makes the
likelihood fall, or to N).
The sequences are fitted jointly; each iteration's M-step is plain maximum likelihood:
startprob, transmat, and the emission matrix or, per state and dimension, the rate (posterior-
weighted, over the ticks where that dimension is present).

Output (JSON): {\"model\": M', \"log_likelihoods\": [...], \"iterations\": n, \"stopped_by_tol\": b,
\"final_log_likelihood\": f}: the fitted model in the input's format (a shape model comes back as
truncated-exponential), the total log-likelihood before each iteration's update (the first is
the starting model's), the iterations run, whether EM stopped by T rather than at N, and the
fitted model's total log-likelihood. Natural logs.

Example:
  intent-teleop hmm fit tests/fixtures/hmm/baum_welch_truncated_exponential.json";

#[derive(Debug, Args)]
pub struct EvalArgs {
    /// The JSON file holding the model and the sequences.
    #[arg(value_name = "FILE")]
    file: PathBuf,
}

pub fn run(cmd: HmmCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        HmmCommand::Eval(args) => {
            let report = read_and(&args.file, eval_text)?;
            write_json(&mut std::io::stdout().lock(), &report)?;
            Ok(ExitCode::SUCCESS)
        }
        HmmCommand::Fit(args) => {
            let report = read_and(&args.file, fit_text)?;
            write_json(&mut std::io::stdout().lock(), &report)?;
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// Reads the input file and runs `f` on its text, with model file paths relative to the file;
/// every error names the file.
fn read_and(path: &Path, f: fn(&str, &Path) -> anyhow::Result<Value>) -> anyhow::Result<Value> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading the HMM input {}", path.display()))?;
    let base = path.parent().unwrap_or(Path::new(""));
    f(&text, base).with_context(|| format!("{}", path.display()))
}

/// The top-level object of an input, its model and its sequences.
fn parse_input<'a>(
    text: &str,
    base: &Path,
    input: &'a mut Value,
) -> anyhow::Result<(Model, &'a Map<String, Value>, &'a [Value])> {
    *input = serde_json::from_str(text).map_err(|e| anyhow!("not valid JSON: {e}"))?;
    let Value::Object(top) = &*input else {
        bail!(
            "expected a JSON object {{\"model\": ..., \"sequences\": [...]}}, got {}",
            kind_of(input)
        );
    };
    let model = top.get("model").context("missing `model`")?;
    let sequences = top
        .get("sequences")
        .context("missing `sequences`")?
        .as_array()
        .context("`sequences` must be a list of sequences")?;
    let model = Model::from_json(model, base).context("model")?;
    Ok((model, top, sequences))
}

/// Evaluates every sequence; the whole input is checked before anything is returned. Model
/// file paths are relative to `base`.
fn eval_text(text: &str, base: &Path) -> anyhow::Result<Value> {
    let mut input = Value::Null;
    let (model, _, sequences) = parse_input(text, base, &mut input)?;
    let mut results = Vec::with_capacity(sequences.len());
    for (j, seq) in sequences.iter().enumerate() {
        let eval = model
            .evaluate(seq)
            .with_context(|| format!("sequences[{j}]"))?;
        results.push(json!({
            "log_likelihood": eval.log_likelihood,
            "viterbi_path": eval.viterbi.states,
            "viterbi_log_prob": eval.viterbi.log_prob,
            "posteriors": eval.posteriors,
        }));
    }
    Ok(json!({ "results": results }))
}

/// Fits the model to the sequences by Baum-Welch; the whole input (settings, model, every
/// sequence) is checked before EM starts. Model file paths are relative to `base`.
fn fit_text(text: &str, base: &Path) -> anyhow::Result<Value> {
    let mut input = Value::Null;
    let (model, top, sequences) = parse_input(text, base, &mut input)?;
    let config = fit_config(top)?;
    if sequences.is_empty() {
        bail!("`sequences` is empty: there is nothing to fit");
    }
    match &model {
        Model::Categorical(hmm) => {
            let seqs = sequences
                .iter()
                .enumerate()
                .map(|(j, seq)| symbols(seq).with_context(|| format!("sequences[{j}]")))
                .collect::<anyhow::Result<Vec<_>>>()?;
            fit_report(hmm, &seqs, &config)
        }
        Model::Exponential(hmm) => fit_report(hmm, &vector_sequences(sequences)?, &config),
        Model::TruncatedExponential(hmm) => fit_report(hmm, &vector_sequences(sequences)?, &config),
    }
}

/// Every sequence to fit has at least 2 observations (one transition).
fn at_least_two<T>(seqs: &[Vec<T>]) -> anyhow::Result<()> {
    for (j, seq) in seqs.iter().enumerate() {
        match seq.len() {
            0 => bail!("sequences[{j}]: the sequence is empty"),
            1 => bail!(
                "sequences[{j}] has 1 observation: a sequence to fit needs at least 2 (one \
                 transition)"
            ),
            _ => {}
        }
    }
    Ok(())
}

/// `n_iter` (a whole number, at least 1) and `tol` (a number, 0 or more) of a fit's input.
fn fit_config(top: &Map<String, Value>) -> anyhow::Result<BaumWelchConfig> {
    let n_iter = top
        .get("n_iter")
        .context("missing `n_iter` (the largest number of EM iterations, at least 1)")?;
    let n_iter = n_iter
        .as_u64()
        .and_then(|n| usize::try_from(n).ok())
        .with_context(|| format!("`n_iter` = {n_iter}: expected a whole number, at least 1"))?;
    if n_iter == 0 {
        bail!("`n_iter` = 0: expected at least 1 iteration");
    }
    let tol = top
        .get("tol")
        .context("missing `tol` (stop when an iteration gains less log-likelihood, 0 or more)")?;
    let tol = number(tol, &|| "`tol`".to_owned())?;
    if tol.is_nan() || tol < 0.0 {
        bail!("`tol` = {tol}: expected a number, 0 or more");
    }
    Ok(BaumWelchConfig {
        max_iter: n_iter,
        tol,
        ..BaumWelchConfig::default()
    })
}

/// Runs Baum-Welch and writes its result: the fitted model, the history, the iterations run,
/// whether `tol` stopped it, and the fitted model's total log-likelihood.
fn fit_report<E, O>(
    hmm: &Hmm<E>,
    seqs: &[Vec<O>],
    config: &BaumWelchConfig,
) -> anyhow::Result<Value>
where
    E: Reestimate + Clone + ModelJson,
    O: std::borrow::Borrow<E::Obs>,
{
    at_least_two(seqs)?;
    let fit = baum_welch(hmm, seqs, config).map_err(in_sequences)?;
    let mut final_ll = 0.0;
    for (j, seq) in seqs.iter().enumerate() {
        final_ll += fit
            .model
            .log_likelihood(seq)
            .with_context(|| format!("the fitted model on sequences[{j}]"))?;
    }
    Ok(json!({
        "model": model_json(&fit.model),
        "log_likelihoods": fit.history,
        "iterations": fit.history.len(),
        "stopped_by_tol": fit.converged,
        "final_log_likelihood": final_ll,
    }))
}

/// A problem with one sequence is named as `sequences[j]`, as `hmm eval` names it.
fn in_sequences(error: HmmError) -> anyhow::Error {
    match error {
        HmmError::InSequence { index, error } => anyhow!("sequences[{index}]: {error}"),
        other => anyhow!("fit: {other}"),
    }
}

/// How an emission model is written in the input format.
trait ModelJson: Emission {
    /// The model's `kind` and its emission fields.
    fn emission_json(&self, map: &mut Map<String, Value>);
}

impl ModelJson for Categorical {
    fn emission_json(&self, map: &mut Map<String, Value>) {
        map.insert("kind".into(), json!("categorical"));
        map.insert("emissionprob".into(), json!(self.emissionprob()));
    }
}

impl ModelJson for Exponential {
    fn emission_json(&self, map: &mut Map<String, Value>) {
        map.insert("kind".into(), json!("exponential"));
        map.insert("rates".into(), json!(self.rates()));
    }
}

impl ModelJson for TruncatedExponential {
    fn emission_json(&self, map: &mut Map<String, Value>) {
        map.insert("kind".into(), json!("truncated-exponential"));
        map.insert("upper".into(), json!(self.upper()));
        map.insert("rates".into(), json!(self.rates()));
    }
}

fn model_json<E: ModelJson>(hmm: &Hmm<E>) -> Value {
    let mut map = Map::new();
    hmm.emission().emission_json(&mut map);
    map.insert("startprob".into(), json!(hmm.startprob()));
    map.insert("transmat".into(), json!(hmm.transmat()));
    Value::Object(map)
}

enum Model {
    Categorical(Hmm<Categorical>),
    Exponential(Hmm<Exponential>),
    TruncatedExponential(Hmm<TruncatedExponential>),
}

fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "an object",
    }
}

/// Checks that `model` has exactly the keys `kind` and `fields`, returning them in order.
fn fields<'a>(
    model: &'a Map<String, Value>,
    kind: &str,
    names: &[&'static str],
) -> anyhow::Result<Vec<&'a Value>> {
    if let Some(key) = model
        .keys()
        .find(|k| k.as_str() != "kind" && !names.contains(&k.as_str()))
    {
        bail!(
            "unknown key `{key}` (a {kind} model has kind, {})",
            names.join(", ")
        );
    }
    names
        .iter()
        .map(|name| {
            model
                .get(*name)
                .with_context(|| format!("missing `{name}`"))
        })
        .collect()
}

fn number(v: &Value, at: &dyn Fn() -> String) -> anyhow::Result<f64> {
    v.as_f64()
        .with_context(|| format!("{}: expected a number, got {}", at(), kind_of(v)))
}

/// The model of `emission` with the start probabilities `startprob` and transition matrix
/// `transmat` of a model file.
fn hmm_of<E: Emission>(startprob: &Value, transmat: &Value, emission: E) -> anyhow::Result<Hmm<E>> {
    Ok(Hmm::new(
        &vector(startprob, "startprob")?,
        &matrix(transmat, "transmat")?,
        emission,
    )?)
}

fn vector(v: &Value, name: &str) -> anyhow::Result<Vec<f64>> {
    let items = v
        .as_array()
        .with_context(|| format!("`{name}` must be a list of numbers, got {}", kind_of(v)))?;
    items
        .iter()
        .enumerate()
        .map(|(i, x)| number(x, &|| format!("`{name}[{i}]`")))
        .collect()
}

fn matrix(v: &Value, name: &str) -> anyhow::Result<Vec<Vec<f64>>> {
    let rows = v
        .as_array()
        .with_context(|| format!("`{name}` must be a list of rows, got {}", kind_of(v)))?;
    rows.iter()
        .enumerate()
        .map(|(i, row)| {
            let items = row.as_array().with_context(|| {
                format!(
                    "`{name}[{i}]` must be a list of numbers, got {}",
                    kind_of(row)
                )
            })?;
            items
                .iter()
                .enumerate()
                .map(|(j, x)| number(x, &|| format!("`{name}[{i}][{j}]`")))
                .collect()
        })
        .collect()
}

impl Model {
    fn from_json(v: &Value, base: &Path) -> anyhow::Result<Self> {
        let map = v
            .as_object()
            .with_context(|| format!("expected an object, got {}", kind_of(v)))?;
        let kind = map
            .get("kind")
            .context("missing `kind` (categorical, exponential, truncated-exponential or file)")?;
        let kind = kind
            .as_str()
            .with_context(|| format!("`kind` must be a string, got {}", kind_of(kind)))?;
        match kind {
            "categorical" => {
                let f = fields(map, kind, &["startprob", "transmat", "emissionprob"])?;
                let emission = Categorical::new(&matrix(f[2], "emissionprob")?)?;
                Ok(Model::Categorical(hmm_of(f[0], f[1], emission)?))
            }
            "exponential" => {
                let f = fields(map, kind, &["startprob", "transmat", "rates"])?;
                let emission = Exponential::new(&matrix(f[2], "rates")?)?;
                Ok(Model::Exponential(hmm_of(f[0], f[1], emission)?))
            }
            "truncated-exponential" => {
                let f = fields(map, kind, &["upper", "startprob", "transmat", "rates"])?;
                let upper = number(f[0], &|| "`upper`".to_owned())?;
                let emission = TruncatedExponential::new(&matrix(f[3], "rates")?, upper)?;
                Ok(Model::TruncatedExponential(hmm_of(f[1], f[2], emission)?))
            }
            "file" => {
                let f = fields(map, kind, &["path", "shape"])?;
                let rel = f[0]
                    .as_str()
                    .with_context(|| format!("`path` must be a string, got {}", kind_of(f[0])))?;
                let shape_name = f[1]
                    .as_str()
                    .with_context(|| format!("`shape` must be a string, got {}", kind_of(f[1])))?;
                let shape: ShapeClass =
                    serde_json::from_value(Value::String(shape_name.to_owned())).map_err(|_| {
                        anyhow!("`shape` = `{shape_name}`: expected cylinder, sphere or box")
                    })?;
                let path = base.join(rel);
                let text = std::fs::read_to_string(&path)
                    .with_context(|| format!("reading the model file {}", path.display()))?;
                let bank = ModelBank::from_json_str(&text)
                    .with_context(|| format!("model file {}", path.display()))?;
                let model = bank.shape(shape).with_context(|| {
                    let have: Vec<&str> = bank.classes().iter().map(|c| c.name()).collect();
                    format!(
                        "model file {} has no {} model (it has: {})",
                        path.display(),
                        shape.name(),
                        have.join(", ")
                    )
                })?;
                let plain = model.plain_hmm().with_context(|| {
                    format!(
                        "model file {}: the {} model has a fine phase (within {} mm of a grasp), \
                         so each state's emission depends on the tool's distance to its grasp, \
                         which a sequence of features does not carry; models trained with \
                         `train --one-phase` have none",
                        path.display(),
                        shape.name(),
                        model.fine_radius_mm().unwrap_or(f64::NAN)
                    )
                })?;
                Ok(Model::TruncatedExponential(plain))
            }
            other => bail!(
                "unknown kind `{other}` (expected categorical, exponential, \
                 truncated-exponential or file)"
            ),
        }
    }

    fn evaluate(&self, seq: &Value) -> anyhow::Result<Evaluation> {
        match self {
            Model::Categorical(hmm) => evaluate(hmm, &symbols(seq)?),
            Model::Exponential(hmm) => evaluate(hmm, &vectors(seq)?),
            Model::TruncatedExponential(hmm) => evaluate(hmm, &vectors(seq)?),
        }
    }
}

fn observations(seq: &Value) -> anyhow::Result<&[Value]> {
    seq.as_array()
        .map(Vec::as_slice)
        .with_context(|| format!("expected a list of observations, got {}", kind_of(seq)))
}

/// A categorical sequence: symbol indices.
fn symbols(seq: &Value) -> anyhow::Result<Vec<usize>> {
    observations(seq)?
        .iter()
        .enumerate()
        .map(|(t, x)| {
            x.as_u64()
                .and_then(|s| usize::try_from(s).ok())
                .with_context(|| {
                    format!(
                        "observation {t}: expected a symbol index (a whole number from 0), got {x}"
                    )
                })
        })
        .collect()
}

/// A sequence of observation vectors.
fn vectors(seq: &Value) -> anyhow::Result<Vec<Vec<f64>>> {
    observations(seq)?
        .iter()
        .enumerate()
        .map(|(t, x)| observation_vector(t, x))
        .collect()
}

fn vector_sequences(sequences: &[Value]) -> anyhow::Result<Vec<Vec<Vec<f64>>>> {
    sequences
        .iter()
        .enumerate()
        .map(|(j, seq)| vectors(seq).with_context(|| format!("sequences[{j}]")))
        .collect()
}

fn evaluate<E: Emission, O: std::borrow::Borrow<E::Obs>>(
    hmm: &Hmm<E>,
    seq: &[O],
) -> anyhow::Result<Evaluation> {
    Ok(hmm.evaluate(seq)?)
}

/// An observation vector: numbers, with `null` for a missing value (NaN to the library).
fn observation_vector(t: usize, x: &Value) -> anyhow::Result<Vec<f64>> {
    let values = x.as_array().with_context(|| {
        format!(
            "observation {t}: expected a list of numbers, got {}",
            kind_of(x)
        )
    })?;
    values
        .iter()
        .enumerate()
        .map(|(d, v)| match v {
            Value::Null => Ok(f64::NAN),
            _ => number(v, &|| format!("observation {t}: x[{d}]")),
        })
        .collect()
}
