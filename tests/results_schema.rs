//! The results files' column tables: the headers keep the order results have always had, a
//! row read back is the row written (at its written precision), each recogniser's columns are
//! derived from its kind, the reader refuses what a column cannot hold, and the baseline
//! check's metrics are the tables' numeric columns.

use intent_teleop::intent::RecognizerKind;
use intent_teleop::operator::subject::Skill;
use intent_teleop::report::check::{find_metric, metrics};
use intent_teleop::study::schema::{
    score_table, tick_table, trial_table, Domain, Presence, Table, STATS,
};
use intent_teleop::study::{Mode, RecognizerStats, TickAnswer, TickRecord, TrialRecord};

/// `trials.csv`'s header as results have had it since goal inference and changes of mind.
const TRIALS_HEADER: &str = "trial_id,scene,subject,skill,target,mode,repetition,seed,success,completion_time_s,master_path_m,master_rotation_rad,slave_path_m,slave_rotation_rad,clutches,hmm_fluctuations,max_projection_fluctuations,hmm_accuracy,hmm_object_accuracy,max_projection_accuracy,max_projection_object_accuracy,hmm_time_to_stable_s,max_projection_time_to_stable_s,final_position_error_m,final_orientation_error_rad,contact_ticks,max_object_displacement_m,objects_knocked,target_object_displacement_m,hmm_coverage,max_projection_coverage,hmm_late_accuracy,hmm_late_object_accuracy,max_projection_late_accuracy,max_projection_late_object_accuracy,assisted_fraction,assist_follows_hmm,assist_follows_max_projection,goal_fluctuations,goal_accuracy,goal_object_accuracy,goal_time_to_stable_s,goal_coverage,goal_late_accuracy,goal_late_object_accuracy,assist_follows_goal,first_target,change_at_s,hmm_switch_time_s,max_projection_switch_time_s,goal_switch_time_s";

/// `ticks.csv`'s header for the 7-joint arm.
const TICKS_HEADER: &str = "trial_id,tick,t_s,clutch,x_m,y_m,z_m,qx,qy,qz,qw,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,q7_rad,position_error_m,orientation_error_rad,hmm_target,hmm_probability,hmm_confident,max_projection_target,assist_target,contact,hmm_posterior,max_projection_score,goal_target,goal_probability,goal_confident";

fn record() -> TrialRecord {
    let stats = |k: u32| RecognizerStats {
        fluctuations: 3 + k,
        accuracy: 0.123456 + 0.1 * k as f64,
        object_accuracy: 0.5,
        time_to_stable_s: 2.3456 + k as f64,
        coverage: 0.875,
        late_accuracy: 0.25,
        late_object_accuracy: f64::NAN,
        assist_follows: 0.0,
        switch_time_s: 1.25,
    };
    TrialRecord {
        trial_id: 41,
        scene: "default".into(),
        subject: "s4-unskilled".into(),
        skill: Skill::Unskilled,
        target: "B1/side".into(),
        mode: Mode::Goal,
        repetition: 1,
        seed: 0xdead_beef_0123,
        success: true,
        completion_time_s: 12.3456,
        master_path_m: 0.1234567,
        master_rotation_rad: 0.5,
        slave_path_m: 0.7,
        slave_rotation_rad: 1.5,
        clutches: 2,
        final_position_error_m: 0.0049,
        final_orientation_error_rad: 0.03,
        contact_ticks: 17,
        max_object_displacement_m: 0.002,
        objects_knocked: 0,
        target_object_displacement_m: 0.0,
        assisted_fraction: 0.9,
        first_target: "C1/top".into(),
        change_at_s: 3.0,
        recognizers: [stats(0), stats(1), stats(2)],
        recorded: [true; 3],
    }
}

/// Reads `line` (a row of a file whose header is `header`) into a record of `table`.
fn read_row<R>(table: &Table<R>, header: &str, line: &str, into: &mut R) -> Result<(), String> {
    let names: Vec<&str> = header.split(',').collect();
    let fields: Vec<&str> = line.trim_end().split(',').collect();
    let reader = table
        .reader(&names, None)
        .map_err(|m| format!("missing {:?}", m.0))?;
    reader
        .read(|i| fields.get(i).copied(), into)
        .map_err(|e| format!("{}: {}", e.column, e.message))
}

#[test]
fn headers_keep_the_order_results_have_always_had() {
    assert_eq!(trial_table().header(), TRIALS_HEADER);
    assert_eq!(tick_table(7).header(), TICKS_HEADER);
    assert_eq!(
        score_table().header(),
        "trial_id,tick,recognizer,target,score"
    );
    // A column name is used once.
    let names: Vec<&str> = TRIALS_HEADER.split(',').collect();
    let mut unique = names.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(unique.len(), names.len());
}

#[test]
fn every_recognizer_has_every_figure_as_a_column_named_after_it() {
    for kind in RecognizerKind::ALL {
        for stat in &STATS {
            let name = stat.column_name(kind);
            let column = trial_table()
                .column(&name)
                .unwrap_or_else(|| panic!("no column {name}"));
            assert_eq!(column.recognizer, Some(kind), "{name}");
            assert!(name.contains(kind.column_prefix()), "{name}");
        }
        let target = format!("{}_target", kind.column_prefix());
        assert!(tick_table(7).column(&target).is_some(), "{target}");
    }
    assert_eq!(
        STATS[7].column_name(RecognizerKind::MaxProjection),
        "assist_follows_max_projection"
    );
    // The first results had the HMM's and maximum projection's first four figures; goal
    // inference's columns all came later.
    let presence = |n: &str| trial_table().column(n).map(|c| c.presence);
    assert_eq!(presence("hmm_accuracy"), Some(Presence::Required));
    assert_eq!(presence("hmm_coverage"), Some(Presence::Later));
    assert_eq!(presence("goal_accuracy"), Some(Presence::Later));
}

#[test]
fn a_row_read_back_is_the_row_written_at_its_precision() {
    let r = record();
    let mut line = Vec::new();
    r.write_csv(&mut line).expect("write");
    let line = String::from_utf8(line).expect("utf-8");
    assert!(line.ends_with('\n'));
    // Per-column precision: times to the millisecond, fractions to 4 places, lengths to 6.
    assert!(line.contains(",12.346,"), "{line}");
    assert!(line.contains(",0.123457,"), "{line}");
    assert!(line.contains(",0.1235,"), "{line}");
    assert!(line.contains(",NaN,"), "{line}");
    let mut back = TrialRecord::blank();
    read_row(trial_table(), TRIALS_HEADER, &line, &mut back).expect("read");
    assert_eq!(back.skill, Skill::Unskilled);
    assert_eq!(back.mode, Mode::Goal);
    assert_eq!(back.seed, r.seed);
    assert_eq!(back.completion_time_s, 12.346);
    assert_eq!(back.stats(RecognizerKind::MaxProjection).accuracy, 0.2235);
    assert_eq!(back.stats(RecognizerKind::Goal).fluctuations, 5);
    assert!(back
        .stats(RecognizerKind::Hmm)
        .late_object_accuracy
        .is_nan());
    // Writing what was read gives the same bytes.
    let mut again = Vec::new();
    back.write_csv(&mut again).expect("write");
    assert_eq!(String::from_utf8(again).expect("utf-8"), line);
}

#[test]
fn a_tick_row_round_trips_with_its_list_and_joint_columns() {
    let answer = |target: &str, p: f64| TickAnswer {
        target: target.into(),
        probability: p,
        confident: p > 0.5,
        posterior: vec![p, 1.0 - p],
    };
    let t = TickRecord {
        trial_id: 3,
        tick: 12,
        t_s: 0.13,
        clutch: true,
        tool_xyz_m: [0.5, -0.25, 0.125],
        tool_quat: [0.0, 0.0, 0.6, 0.8],
        q_rad: vec![0.1, 0.2, 0.3],
        position_error_m: 0.01,
        orientation_error_rad: 0.02,
        assist_target: "C1/top".into(),
        contact: false,
        answers: [
            answer("C1/top", 0.9),
            answer("", 1.25),
            answer("B1/top", 0.3),
        ],
    };
    let table = tick_table(3);
    let mut line = Vec::new();
    table.write_row(&t, &mut line).expect("write");
    let line = String::from_utf8(line).expect("utf-8");
    assert_eq!(
        line,
        "3,12,0.13,1,0.5,-0.25,0.125,0,0,0.6,0.8,0.1,0.2,0.3,0.01,0.02,C1/top,0.9,1,,C1/top,0,\
         0.9000;0.1000,1.2500,B1/top,0.3000,0\n"
    );
    let mut back = TickRecord::default();
    read_row(&table, &table.header(), &line, &mut back).expect("read");
    assert_eq!(back.q_rad, t.q_rad);
    assert_eq!(back.answer(RecognizerKind::Hmm).posterior, vec![0.9, 0.1]);
    assert_eq!(back.answer(RecognizerKind::Goal).target, "B1/top");
    // Maximum projection's confidence and posterior are not columns of the file.
    assert!(!back.answer(RecognizerKind::MaxProjection).confident);
    assert!(back
        .answer(RecognizerKind::MaxProjection)
        .posterior
        .is_empty());
}

#[test]
fn the_reader_refuses_what_a_column_cannot_hold_and_names_it() {
    let mut line = Vec::new();
    record().write_csv(&mut line).expect("write");
    let line = String::from_utf8(line).expect("utf-8");
    let names: Vec<&str> = TRIALS_HEADER.split(',').collect();
    let with = |column: &str, text: &str| {
        let i = names.iter().position(|n| *n == column).expect("column");
        let mut fields: Vec<&str> = line.trim_end().split(',').collect();
        fields[i] = text;
        let mut r = TrialRecord::blank();
        read_row(trial_table(), TRIALS_HEADER, &fields.join(","), &mut r)
    };
    let e = with("hmm_accuracy", "1.5").expect_err("a fraction above 1");
    assert!(
        e.starts_with("hmm_accuracy:") && e.contains("fraction"),
        "{e}"
    );
    let e = with("completion_time_s", "NaN").expect_err("a completion time must be a number");
    assert!(e.starts_with("completion_time_s:"), "{e}");
    let e = with("mode", "fast").expect_err("no such mode");
    assert!(e.contains("unknown mode `fast`"), "{e}");
    let e = with("trial_id", "x").expect_err("not an id");
    assert_eq!(e, "trial_id: `x` is not a trial id");
    let e = with("success", "yes").expect_err("not a flag");
    assert!(e.contains("not 0 or 1"), "{e}");
    assert!(with("goal_switch_time_s", "NaN").is_ok());
    // A required column missing is named; a later one is not required.
    let short: Vec<&str> = names.iter().copied().filter(|n| *n != "seed").collect();
    let missing = trial_table().reader(&short, None).err().expect("missing");
    assert_eq!(missing.0, vec!["seed".to_string()]);
    let old: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| trial_table().column(n).map(|c| c.presence) == Some(Presence::Required))
        .collect();
    assert!(trial_table().reader(&old, None).is_ok());
}

#[test]
fn a_file_without_a_recognizers_columns_reads_it_as_not_recorded() {
    let names: Vec<&str> = TRIALS_HEADER
        .split(',')
        .filter(|n| !n.starts_with("goal_") && *n != "assist_follows_goal")
        .filter(|n| !n.ends_with("_coverage"))
        .collect();
    let mut full = Vec::new();
    record().write_csv(&mut full).expect("write");
    let full = String::from_utf8(full).expect("utf-8");
    let all: Vec<&str> = TRIALS_HEADER.split(',').collect();
    let values: Vec<&str> = full.trim_end().split(',').collect();
    let line: Vec<&str> = names
        .iter()
        .map(|n| values[all.iter().position(|a| a == n).expect("column")])
        .collect();
    let reader = trial_table().reader(&names, None).expect("an older file");
    let mut r = TrialRecord::blank();
    reader.read(|i| line.get(i).copied(), &mut r).expect("read");
    r.mark_recorded(&reader);
    assert!(r.recognizer(RecognizerKind::Goal).is_none());
    let hmm = r.recognizer(RecognizerKind::Hmm).expect("the HMM ran");
    assert!(hmm.coverage.is_nan());
    assert_eq!(hmm.fluctuations, 3);
    // The check sees no goal-inference value in such a trial, not a zero.
    let m = find_metric("goal_fluctuations").expect("a metric");
    assert!(m.value(&r).is_nan());
    assert_eq!(
        find_metric("hmm_fluctuations").expect("a metric").value(&r),
        3.0
    );
}

#[test]
fn the_checks_metrics_are_the_numeric_columns_with_their_ranges() {
    for c in trial_table().columns() {
        let metric = find_metric(&c.name);
        match c.domain {
            Domain::Label | Domain::Flag => assert!(metric.is_none(), "{}", c.name),
            _ => {
                let m = metric.unwrap_or_else(|| panic!("{} is not a metric", c.name));
                assert_eq!(Some(m.range), c.domain.range(), "{}", c.name);
                assert_eq!(m.meaning, c.meaning);
            }
        }
    }
    for name in [
        "success_rate",
        "successful_time_s",
        "hmm_final_right",
        "goal_final_right",
    ] {
        assert!(find_metric(name).is_some(), "{name}");
    }
    let r = record();
    assert_eq!(find_metric("success_rate").expect("metric").value(&r), 1.0);
    assert_eq!(
        find_metric("goal_accuracy").expect("metric").value(&r),
        r.stats(RecognizerKind::Goal).accuracy
    );
    assert!(metrics().iter().all(|m| !m.meaning.is_empty()));
}
