//! `intent-teleop hmm`: evaluating hidden Markov models on sequences.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{anyhow, bail, Context};
use clap::{Args, Subcommand};
use intent_teleop::intent::{
    Categorical, Emission, Evaluation, Exponential, Hmm, ModelBank, TruncatedExponential,
};
use intent_teleop::scene::ShapeClass;
use serde_json::{json, Map, Value};

use super::output::write_json;

#[derive(Debug, Subcommand)]
pub enum HmmCommand {
    /// Evaluate a model on sequences: log-likelihood, Viterbi path and posteriors, as JSON.
    #[command(after_help = EVAL_HELP)]
    Eval(EvalArgs),
}

const EVAL_HELP: &str = "\
Input (JSON): {\"model\": M, \"sequences\": [...]}; other top-level keys are ignored.
  M = {\"kind\": \"categorical\", \"startprob\": [S], \"transmat\": [S][S], \"emissionprob\": [S][K]}
      a sequence is a list of 0-based symbol indices;
  M = {\"kind\": \"exponential\", \"startprob\": [S], \"transmat\": [S][S], \"rates\": [S][D]}
      independent exponentials per dimension; a sequence is a list of observation vectors of
      length D, values >= 0, null for a missing value (it contributes nothing).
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

#[derive(Debug, Args)]
pub struct EvalArgs {
    /// The JSON file holding the model and the sequences.
    #[arg(value_name = "FILE")]
    file: PathBuf,
}

pub fn run(cmd: HmmCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        HmmCommand::Eval(args) => {
            let report = eval_file(&args.file)?;
            write_json(&mut std::io::stdout().lock(), &report)?;
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn eval_file(path: &Path) -> anyhow::Result<Value> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading the HMM input {}", path.display()))?;
    let base = path.parent().unwrap_or(Path::new(""));
    eval_text(&text, base).with_context(|| format!("{}", path.display()))
}

/// Evaluates every sequence; the whole input is checked before anything is returned. Model
/// file paths are relative to `base`.
fn eval_text(text: &str, base: &Path) -> anyhow::Result<Value> {
    let input: Value = serde_json::from_str(text).map_err(|e| anyhow!("not valid JSON: {e}"))?;
    let Value::Object(top) = input else {
        bail!(
            "expected a JSON object {{\"model\": ..., \"sequences\": [...]}}, got {}",
            kind_of(&input)
        );
    };
    let model = top.get("model").context("missing `model`")?;
    let sequences = top
        .get("sequences")
        .context("missing `sequences`")?
        .as_array()
        .context("`sequences` must be a list of sequences")?;
    let model = Model::from_json(model, base).context("model")?;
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
            .context("missing `kind` (categorical, exponential or file)")?;
        let kind = kind
            .as_str()
            .with_context(|| format!("`kind` must be a string, got {}", kind_of(kind)))?;
        match kind {
            "categorical" => {
                let f = fields(map, kind, &["startprob", "transmat", "emissionprob"])?;
                let emission = Categorical::new(&matrix(f[2], "emissionprob")?)?;
                Ok(Model::Categorical(Hmm::new(
                    &vector(f[0], "startprob")?,
                    &matrix(f[1], "transmat")?,
                    emission,
                )?))
            }
            "exponential" => {
                let f = fields(map, kind, &["startprob", "transmat", "rates"])?;
                let emission = Exponential::new(&matrix(f[2], "rates")?)?;
                Ok(Model::Exponential(Hmm::new(
                    &vector(f[0], "startprob")?,
                    &matrix(f[1], "transmat")?,
                    emission,
                )?))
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
                Ok(Model::TruncatedExponential(model.hmm().clone()))
            }
            other => bail!("unknown kind `{other}` (expected categorical, exponential or file)"),
        }
    }

    fn evaluate(&self, seq: &Value) -> anyhow::Result<Evaluation> {
        let items = seq
            .as_array()
            .with_context(|| format!("expected a list of observations, got {}", kind_of(seq)))?;
        match self {
            Model::Categorical(hmm) => {
                let symbols = items
                    .iter()
                    .enumerate()
                    .map(|(t, x)| {
                        x.as_u64()
                            .and_then(|s| usize::try_from(s).ok())
                            .with_context(|| {
                                format!(
                                    "observation {t}: expected a symbol index (a whole number \
                                     from 0), got {x}"
                                )
                            })
                    })
                    .collect::<anyhow::Result<Vec<usize>>>()?;
                evaluate(hmm, &symbols)
            }
            Model::Exponential(hmm) => {
                let vectors = items
                    .iter()
                    .enumerate()
                    .map(|(t, x)| observation_vector(t, x))
                    .collect::<anyhow::Result<Vec<Vec<f64>>>>()?;
                evaluate(hmm, &vectors)
            }
            Model::TruncatedExponential(hmm) => {
                let vectors = items
                    .iter()
                    .enumerate()
                    .map(|(t, x)| observation_vector(t, x))
                    .collect::<anyhow::Result<Vec<Vec<f64>>>>()?;
                evaluate(hmm, &vectors)
            }
        }
    }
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
