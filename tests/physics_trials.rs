//! The synthetic operator drives the arm in the physics world and finishes the task as people
//! would: on a sample of the default scene's targets (a top, side and face grasp of each shape),
//! a skilled and an unskilled subject, unassisted and with oracle assistance, 120 s each
//! (`tests/fixtures/studies/physics-sample.toml`, a sample of `studies/quality.toml`). Every
//! skilled and oracle trial succeeds, at most one unskilled unassisted trial fails, no skilled
//! trial knocks an object, the skilled subject's unassisted median lies between 5 and 60 s, and
//! oracle assistance is faster than none on most pairs.

mod common;

use intent_teleop::study::{LoadedStudy, Mode, Tick, TrialObserver, TrialRecord};

struct Quiet;

impl TrialObserver for Quiet {
    fn observe_tick(&mut self, _tick: &Tick) -> std::io::Result<()> {
        Ok(())
    }
    fn observe_trial(&mut self, _trial: &TrialRecord) -> std::io::Result<()> {
        Ok(())
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    0.5 * (v[(n - 1) / 2] + v[n / 2])
}

#[test]
fn subjects_finish_the_task_with_the_arm_in_the_physics_world() {
    let study = LoadedStudy::load(&common::path("tests/fixtures/studies/physics-sample.toml"))
        .expect("the sample study loads");
    let records: Vec<TrialRecord> = study
        .plan()
        .unwrap()
        .iter()
        .map(|spec| study.run_trial(spec, &mut Quiet).expect("the trial runs"))
        .collect();
    let table: Vec<String> = records
        .iter()
        .map(|r| {
            format!(
                "{} {} {}: success {} in {:.1} s, {} knocked, final {:.1} mm {:.1} deg",
                r.subject,
                r.target,
                r.mode,
                r.success,
                r.completion_time_s,
                r.objects_knocked,
                r.final_position_error_m * 1e3,
                r.final_orientation_error_rad.to_degrees()
            )
        })
        .collect();
    let table = table.join("\n");
    println!("{table}");
    let of = |skill: &str, mode: Mode| -> Vec<&TrialRecord> {
        records
            .iter()
            .filter(|r| r.skill.name() == skill && r.mode == mode)
            .collect()
    };
    let failed = |v: &[&TrialRecord]| v.iter().filter(|r| !r.success).count();
    assert_eq!(records.len(), 24);
    assert_eq!(failed(&of("skilled", Mode::Unassisted)), 0, "{table}");
    assert_eq!(failed(&of("skilled", Mode::Oracle)), 0, "{table}");
    assert_eq!(failed(&of("unskilled", Mode::Oracle)), 0, "{table}");
    assert!(failed(&of("unskilled", Mode::Unassisted)) <= 1, "{table}");
    let knocked_skilled = records
        .iter()
        .filter(|r| r.skill.name() == "skilled" && r.objects_knocked > 0)
        .count();
    assert_eq!(knocked_skilled, 0, "{table}");
    let skilled = median(
        of("skilled", Mode::Unassisted)
            .iter()
            .map(|r| r.completion_time_s)
            .collect(),
    );
    assert!(
        (5.0..=60.0).contains(&skilled),
        "median {skilled} s\n{table}"
    );
    let faster = records
        .iter()
        .filter(|r| r.mode == Mode::Oracle)
        .filter(|o| {
            records.iter().any(|u| {
                u.mode == Mode::Unassisted
                    && u.subject == o.subject
                    && u.target == o.target
                    && u.success
                    && o.completion_time_s < u.completion_time_s
            })
        })
        .count();
    assert!(
        faster >= 9,
        "oracle faster on only {faster} of 12 pairs\n{table}"
    );
}
