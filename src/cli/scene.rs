//! `intent-teleop scene`: check a scene file.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::Subcommand;
use intent_teleop::sim::check::{check_scene, ReachSettings, APPROACH_STANDOFF_M};
use intent_teleop::study::LoadedScene;

#[derive(Debug, Subcommand)]
pub enum SceneCommand {
    /// For every grasp of every object: is it reachable from home by the velocity IK within the
    /// joint limits, and is the preshape free of collisions? Exits 1 if any grasp fails.
    #[command(after_help = "Example:\n  intent-teleop scene check scenes/default.toml")]
    Check {
        /// The scene file (TOML).
        file: PathBuf,
    },
    /// Print every target's preshape in the arm's base frame as CSV: label, position (m),
    /// orientation quaternion (x, y, z, w), and the home pose's tool frame first.
    #[command(
        after_help = "Example:\n  intent-teleop scene targets scenes/default.toml > targets.csv"
    )]
    Targets {
        /// The scene file (TOML).
        file: PathBuf,
    },
}

/// Reads a scene file and its arm's URDF (relative to the scene file); errors name the file.
pub fn load(path: &Path) -> anyhow::Result<LoadedScene> {
    Ok(LoadedScene::load(path)?)
}

pub fn run(cmd: SceneCommand) -> anyhow::Result<ExitCode> {
    match cmd {
        SceneCommand::Targets { file } => {
            let loaded = load(&file)?;
            let home = loaded
                .chain
                .fk(&loaded.scene.arm.home_q)
                .with_context(|| format!("the home pose of {}", file.display()))?;
            let mut out = std::io::stdout().lock();
            writeln!(out, "label,x_m,y_m,z_m,qx,qy,qz,qw")?;
            let rows = std::iter::once(("home".to_string(), home)).chain(
                loaded
                    .scene
                    .targets()
                    .into_iter()
                    .map(|t| (t.label, t.pose_arm)),
            );
            for (label, pose) in rows {
                let q = pose.quaternion();
                let p = pose.translation;
                writeln!(
                    out,
                    "{label},{},{},{},{},{},{},{}",
                    p.x, p.y, p.z, q.i, q.j, q.k, q.w
                )?;
            }
            Ok(ExitCode::SUCCESS)
        }
        SceneCommand::Check { file } => {
            let loaded = load(&file)?;
            let checks = check_scene(
                &loaded.scene,
                &loaded.urdf_text,
                &loaded.chain,
                &ReachSettings::default(),
            )
            .with_context(|| format!("checking {}", file.display()))?;
            let mut out = std::io::stdout().lock();
            writeln!(
                out,
                "scene {} ({}): {} objects, {} grasps",
                loaded.scene.name,
                file.display(),
                loaded.scene.objects.len(),
                checks.len()
            )?;
            writeln!(
                out,
                "{:<14} {:>9} {:>22} {:>9} {:>9} {:>13} {:>15}  collisions",
                "grasp",
                "reachable",
                "approach",
                "err (mm)",
                "err (deg)",
                "joint margin",
                "clearance (mm)"
            )?;
            for c in &checks {
                let (margin, joint) = c.joint_margin;
                writeln!(
                    out,
                    "{:<14} {:>9} {:>22} {:>9.2} {:>9.2} {:>13} {:>15.1}  {}",
                    c.label,
                    if c.reachable { "yes" } else { "NO" },
                    c.approach,
                    c.position_error_m * 1e3,
                    c.orientation_error_rad.to_degrees(),
                    format!("q{} {:.0}%", joint + 1, margin * 100.0),
                    c.approach_clearance_m * 1e3,
                    if c.collisions.is_empty() {
                        "none".to_string()
                    } else {
                        c.collisions.join(", ")
                    }
                )?;
            }
            writeln!(
                out,
                "\njoint margin: the least any joint kept from its limits along the approach, as a \
                 share of its half range;\nclearance: the least distance from the arm to the table \
                 and the other objects as the tool goes in\nalong the grasp's approach from {:.0} mm \
                 short of the preshape",
                APPROACH_STANDOFF_M * 1e3
            )?;
            let failed = checks.iter().filter(|c| !c.ok()).count();
            if failed == 0 {
                writeln!(
                    out,
                    "\nall {} grasps reachable and collision-free",
                    checks.len()
                )?;
                Ok(ExitCode::SUCCESS)
            } else {
                writeln!(out, "\n{failed} of {} grasps fail", checks.len())?;
                Ok(ExitCode::FAILURE)
            }
        }
    }
}
