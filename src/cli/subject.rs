//! `intent-teleop subject`: print the default subject profile, or check a subject file.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Subcommand};
use intent_teleop::kinematics::ControlFrame;
use intent_teleop::operator::{SubjectProfile, SyntheticOperator, DEFAULT_SUBJECT_TOML};
use intent_teleop::teleop::{FrameMapping, OmniConfig};

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SubjectArgs {
    /// Print the default subject profile as commented TOML (every parameter explained).
    #[arg(long)]
    print_config: bool,
    #[command(subcommand)]
    command: Option<SubjectCommand>,
}

#[derive(Debug, Subcommand)]
pub enum SubjectCommand {
    /// Check a subject file: it parses, has no unknown keys, and every value is in range.
    #[command(after_help = "Example:\n  intent-teleop subject check subjects/s1-skilled.toml")]
    Check {
        /// The subject file (TOML).
        file: PathBuf,
    },
}

pub fn run(args: SubjectArgs) -> anyhow::Result<ExitCode> {
    let mut out = std::io::stdout().lock();
    match (args.print_config, args.command) {
        (true, _) => {
            out.write_all(DEFAULT_SUBJECT_TOML.as_bytes())?;
            Ok(ExitCode::SUCCESS)
        }
        (false, Some(SubjectCommand::Check { file })) => {
            let text = std::fs::read_to_string(&file)
                .with_context(|| format!("reading the subject {}", file.display()))?;
            let profile = SubjectProfile::from_toml_str(&text)
                .with_context(|| format!("in the subject {}", file.display()))?;
            // It must also fit the default master and mapping.
            SyntheticOperator::new(
                &profile,
                &FrameMapping::new(ControlFrame::Base),
                &OmniConfig::default(),
                0,
            )
            .with_context(|| format!("in the subject {}", file.display()))?;
            writeln!(
                out,
                "subject {} ({}): {:?}, reaction {:.0} ms, mapping error {} deg, overlap {}: ok",
                profile.id,
                file.display(),
                profile.skill,
                profile.perception.reaction_time_s * 1e3,
                profile.mapping.error_deg,
                profile.planning.overlap
            )?;
            Ok(ExitCode::SUCCESS)
        }
        (false, None) => {
            anyhow::bail!("say what to do: `subject --print-config` or `subject check FILE`")
        }
    }
}
