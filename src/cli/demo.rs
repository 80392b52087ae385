//! `intent-teleop demo`: the end-to-end demonstration of what the program can do so far.
//!
//! Until the study runner lands, the demo drives the remote arm's velocity IK in closed loop
//! with forward kinematics through three reaches from the home pose (a straight line, a
//! rotation in place, and a combined approach), as the teleoperation loop will, and writes the
//! tool path and the solver's state to `ik_reaches.csv`.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use intent_teleop::kinematics::{
    orientation_error_rad, pose_increment, position_error_m, ControlFrame, DhTable, IkConfig, Pose,
    VelocityIk,
};
use nalgebra::{Rotation3, Unit, Vector3};

use super::output::write_atomic;

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Where to write the results.
    #[arg(long, default_value = "results/demo", value_name = "DIR")]
    out: PathBuf,
}

/// A home pose of the arm with the tool in front of it, well away from singularities.
pub const HOME_Q: [f64; 7] = [std::f64::consts::FRAC_PI_2, 0.5, 0.0, 1.2, 0.0, 0.8, 0.0];

struct Reach {
    name: &'static str,
    goal: Pose,
}

pub fn run(args: DemoArgs) -> anyhow::Result<ExitCode> {
    let chain = DhTable::wmra7().to_chain();
    let home = chain.fk(&HOME_Q)?;
    let reaches = [
        Reach {
            name: "line-20cm",
            goal: Pose::new(
                home.rotation,
                home.translation + Vector3::new(0.1, -0.15, -0.08),
            ),
        },
        Reach {
            name: "rotate-30deg",
            goal: Pose::new(
                Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(0.0, 0.0, 1.0)), 0.52)
                    * home.rotation,
                home.translation,
            ),
        },
        Reach {
            name: "approach",
            goal: Pose::new(
                Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(0.3, 1.0, -0.4)), 0.4)
                    * home.rotation,
                home.translation + Vector3::new(0.05, 0.1, -0.12),
            ),
        },
    ];
    let csv_path = args.out.join("ik_reaches.csv");
    let mut summary = Vec::new();
    write_atomic(&csv_path, |out| {
        writeln!(
            out,
            "reach,tick,t_s,x_m,y_m,z_m,position_error_m,orientation_error_rad,manipulability_m3,damping_lab,q1,q2,q3,q4,q5,q6,q7"
        )?;
        let cfg = IkConfig::default();
        for reach in &reaches {
            let mut ik = VelocityIk::new(&chain, cfg)?;
            let mut q = HOME_Q.to_vec();
            let mut dq = vec![0.0; 7];
            let mut done_at = None;
            let mut tool = home;
            for tick in 0..1000 {
                tool = chain.fk(&q)?;
                let (pe, oe) = (position_error_m(&tool, &reach.goal), orientation_error_rad(&tool, &reach.goal));
                if done_at.is_none() && pe < 1e-3 && oe < 1e-3 {
                    done_at = Some(tick);
                }
                // 3 mm and 1 degree per 10 ms tick at most: an operator's brisk motion.
                let mut v = pose_increment(&tool, &reach.goal);
                let (t, r) = (v.fixed_rows::<3>(0).norm(), v.fixed_rows::<3>(3).norm());
                v *= (0.003 / t.max(1e-12)).min(0.0175 / r.max(1e-12)).min(1.0);
                let rep = ik.solve(&chain, &q, &v, ControlFrame::Base, &mut dq)?;
                write!(
                    out,
                    "{},{tick},{:.2},{},{},{},{pe},{oe},{},{}",
                    reach.name,
                    tick as f64 * cfg.dt_s,
                    tool.translation.x,
                    tool.translation.y,
                    tool.translation.z,
                    rep.manipulability,
                    rep.damping_lab
                )?;
                for qi in &q {
                    write!(out, ",{qi}")?;
                }
                writeln!(out)?;
                for (qi, d) in q.iter_mut().zip(&dq) {
                    *qi += d;
                }
            }
            summary.push((
                reach.name,
                done_at,
                position_error_m(&tool, &reach.goal),
                orientation_error_rad(&tool, &reach.goal),
            ));
        }
        Ok(())
    })
    .context("writing the demo results")?;

    let mut stdout = std::io::stdout().lock();
    writeln!(
        stdout,
        "intent-teleop demo: the remote arm's velocity IK (WLN + SR) in closed loop with FK."
    )?;
    writeln!(stdout, "(The full study demo arrives with the study runner; this is the kinematics core it stands on.)\n")?;
    writeln!(
        stdout,
        "{:<14} {:>16} {:>18} {:>20}",
        "reach", "within 1 mm/mrad", "final error (mm)", "final error (mrad)"
    )?;
    for (name, done, pe, oe) in &summary {
        let done = done.map_or("not reached".to_string(), |t| {
            format!("{:.2} s", t as f64 * 0.01)
        });
        writeln!(
            stdout,
            "{name:<14} {done:>16} {:>18.4} {:>20.4}",
            pe * 1e3,
            oe * 1e3
        )?;
    }
    writeln!(
        stdout,
        "\nTool paths and solver state: {}",
        csv_path.display()
    )?;
    Ok(ExitCode::SUCCESS)
}
