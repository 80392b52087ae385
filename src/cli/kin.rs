//! `intent-teleop kin`: forward kinematics, Jacobians and the arm's URDF.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::{Args, Subcommand};
use intent_teleop::kinematics::{manipulability, to_tool_frame, urdf_gen, Chain, DhTable};
use serde_json::json;

use super::output::write_json;

#[derive(Debug, Subcommand)]
pub enum KinCommand {
    /// Forward kinematics: the tool pose, every link's pose, and both Jacobians, as JSON.
    #[command(
        after_help = "Example:\n  intent-teleop kin fk --dh --q 0.1,0.2,0,1.2,0,0.5,0\n  \
        intent-teleop kin fk --urdf scenes/robots/wmra7.urdf --base base_link --tip tool --q=-0.1,0.3,0,1,0,0.5,0\n\n\
        Output: {\"T\": 4x4 row-major, \"J0\": 6xN, \"Je\": 6xN, ...}; rows vx vy vz wx wy wz; metres, radians."
    )]
    Fk(ChainArgs),
    /// The geometric Jacobian in the base frame (J0) and in the tool frame (Je), as JSON.
    #[command(
        after_help = "Example:\n  intent-teleop kin jacobian --dh --q 0.1,0.2,0,1.2,0,0.5,0"
    )]
    Jacobian(ChainArgs),
    /// Print the remote arm's URDF, generated from its DH table (scenes/robots/wmra7.urdf).
    #[command(after_help = "Example:\n  intent-teleop kin urdf > scenes/robots/wmra7.urdf")]
    Urdf,
}

#[derive(Debug, Args)]
pub struct ChainArgs {
    /// A URDF file describing the arm.
    #[arg(long, value_name = "FILE", conflicts_with = "dh", requires_all = ["base", "tip"])]
    urdf: Option<PathBuf>,
    /// The chain's base link (with --urdf).
    #[arg(long, value_name = "LINK")]
    base: Option<String>,
    /// The chain's tip link, the tool frame (with --urdf).
    #[arg(long, value_name = "LINK")]
    tip: Option<String>,
    /// Use the built-in DH table of the 7-DOF arm (the excerpt's Table 1).
    #[arg(long)]
    dh: bool,
    /// Joint positions, comma-separated, radians (metres for prismatic joints).
    #[arg(
        long,
        value_name = "Q1,Q2,...",
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true
    )]
    q: Vec<f64>,
}

fn load_chain(args: &ChainArgs) -> anyhow::Result<Chain> {
    match (&args.urdf, args.dh) {
        (Some(path), _) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading the URDF {}", path.display()))?;
            let (base, tip) = (
                args.base.as_deref().unwrap_or(""),
                args.tip.as_deref().unwrap_or(""),
            );
            Chain::from_urdf_str(&text, base, tip).with_context(|| {
                format!("building the chain {base} -> {tip} from {}", path.display())
            })
        }
        (None, true) => Ok(DhTable::wmra7().to_chain()),
        (None, false) => bail!("give the arm: --urdf FILE --base LINK --tip LINK, or --dh"),
    }
}

fn rows(m: &nalgebra::Matrix6xX<f64>) -> Vec<Vec<f64>> {
    (0..6).map(|r| m.row(r).iter().copied().collect()).collect()
}

fn report(args: &ChainArgs, with_links: bool) -> anyhow::Result<serde_json::Value> {
    let chain = load_chain(args)?;
    chain.check_q(&args.q).context("--q")?;
    let (tool, j0) = chain.jacobian(&args.q)?;
    let je = to_tool_frame(&tool, &j0);
    let mut out = json!({
        "base": chain.base_link,
        "tip": chain.tip_link,
        "joints": chain.joint_names(),
        "q": args.q,
        "T": tool.to_rows(),
        "J0": rows(&j0),
        "Je": rows(&je),
        "manipulability": manipulability(&j0),
    });
    if with_links {
        let links: serde_json::Map<String, serde_json::Value> = chain
            .link_poses(&args.q)?
            .into_iter()
            .map(|(name, p)| (name, json!(p.to_rows())))
            .collect();
        out["links"] = serde_json::Value::Object(links);
    }
    Ok(out)
}

pub fn run(cmd: KinCommand) -> anyhow::Result<ExitCode> {
    let mut stdout = std::io::stdout().lock();
    match cmd {
        KinCommand::Fk(args) => write_json(&mut stdout, &report(&args, true)?)?,
        KinCommand::Jacobian(args) => write_json(&mut stdout, &report(&args, false)?)?,
        KinCommand::Urdf => write!(stdout, "{}", urdf_gen::wmra7_urdf())?,
    }
    Ok(ExitCode::SUCCESS)
}
