//! The per-trial metrics on scripted ticks whose right answers are worked out by hand: the hold
//! and success, changes of answer and time to stable recognition through ticks without an answer
//! (SPEC section 11: such a tick neither counts nor breaks a run), accuracy over the answered
//! ticks beside coverage, the second half's accuracy, clutches, path lengths, contact ticks and
//! knocked objects.

use intent_teleop::intent::RecognizerKind;
use intent_teleop::intent::{Recognition, TargetIndex};
use intent_teleop::kinematics::{Pose, Twist};
use intent_teleop::scene::Target;
use intent_teleop::study::trial::{TrialLabels, TrialMetrics};
use intent_teleop::study::{Mode, TaskCriterion, Tick};
use intent_teleop::teleop::IncrementTrace;
use nalgebra::Vector3;

/// Two objects of two grasps each: T0 and T1 on object 0, T2 and T3 on object 1.
fn targets() -> Vec<Target> {
    (0..4)
        .map(|i| Target {
            object: i / 2,
            grasp: i % 2,
            label: format!("O{}/g{}", i / 2, i % 2),
            pose_arm: Pose::from_translation(Vector3::new(0.5, 0.1 * i as f64, 0.0)),
        })
        .collect()
}

fn answer(target: Option<usize>) -> Recognition {
    let mut scores = vec![0.0; 4];
    if let Some(t) = target {
        scores[t] = 1.0;
    }
    Recognition {
        target: target.map(|t| TargetIndex {
            object: t / 2,
            grasp: t % 2,
        }),
        target_position: target,
        scores,
        confident: target.is_some(),
    }
}

const N: Option<usize> = None;

/// The HMM's scripted answers, tick by tick (the truth is T0).
const HMM: [Option<usize>; 20] = [
    N,
    N,
    Some(2),
    Some(2),
    Some(1),
    Some(1),
    Some(0),
    Some(0),
    N,
    Some(0),
    Some(0),
    Some(3),
    Some(0),
    Some(0),
    N,
    N,
    Some(0),
    Some(0),
    Some(0),
    Some(0),
];

/// Maximum projection's: it answers in the first half only (it says nothing while the hand holds
/// still), and its last answer is right.
const MP: [Option<usize>; 20] = [
    Some(2),
    Some(0),
    Some(2),
    Some(0),
    Some(0),
    Some(0),
    Some(1),
    Some(0),
    Some(0),
    Some(0),
    N,
    N,
    N,
    N,
    N,
    N,
    N,
    N,
    N,
    N,
];

/// Distance to the goal at the end of each tick, m: within 10 mm on ticks 10-12 (0.03 s, short
/// of the 0.05 s hold), out on 13, within from 14 on.
fn error_m(k: usize) -> f64 {
    match k {
        0..=9 => 0.1,
        10..=12 => 0.005,
        13 => 0.02,
        _ => 0.004,
    }
}

struct Scripted {
    metrics: TrialMetrics,
    succeeded_at: Option<usize>,
    tool: Pose,
}

fn run_script() -> Scripted {
    let targets = targets();
    let labels = TrialLabels {
        trial_id: 3,
        subject: "s".into(),
        skill: intent_teleop::operator::subject::Skill::Skilled,
        target: targets[0].label.clone(),
        mode: Mode::Hmm,
        repetition: 0,
        seed: 1,
        change_of_mind: None,
    };
    let task = TaskCriterion {
        position_tolerance_mm: 10.0,
        orientation_tolerance_deg: 5.0,
        hold_s: 0.05,
        timeout_s: 1.0,
    };
    let start = Pose::from_translation(Vector3::new(0.2, 0.0, 0.0));
    let mut metrics = TrialMetrics::new(task, start);
    let mut succeeded_at = None;
    let mut tool = start;
    let q = [0.0; 7];
    for k in 0..20 {
        // The tool moves 1 mm along x each tick, the stylus 2 mm and 0.01 rad.
        tool = Pose::from_translation(Vector3::new(0.2 + 0.001 * (k + 1) as f64, 0.0, 0.0));
        let increment = IncrementTrace {
            // Clutch held except on ticks 5, 6 and 15: two openings.
            clutch: !matches!(k, 5 | 6 | 15),
            v_m: Twist::new(0.002, 0.0, 0.0, 0.0, 0.01, 0.0),
            v_s: Twist::zeros(),
            v_s_base: Twist::zeros(),
            tool,
        };
        let answers = [answer(HMM[k]), answer(MP[k])];
        let tick = Tick {
            labels: &labels,
            targets: &targets,
            truth: 0,
            tick: k as u64,
            start_s: k as f64 * 0.01,
            end_s: (k + 1) as f64 * 0.01,
            increment: &increment,
            tool: &tool,
            q_rad: &q,
            position_error_m: error_m(k),
            orientation_error_rad: 0.01,
            answers: &answers,
            assist_target: None,
            contact: matches!(k, 3..=5 | 17),
            stylus: &tool,
            objects_world: &[],
        };
        metrics.add(&tick);
        if metrics.success() && succeeded_at.is_none() {
            succeeded_at = Some(k);
        }
    }
    Scripted {
        metrics,
        succeeded_at,
        tool,
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

#[test]
fn the_hold_ends_the_task_only_after_an_unbroken_half_second() {
    let s = run_script();
    // Within from the end of tick 14 (0.15 s): held 0.05 s at the end of tick 19 (0.20 s). The
    // first run (ticks 10-12) was 0.03 s and broken by tick 13.
    assert_eq!(s.succeeded_at, Some(19));
}

#[test]
fn gaps_in_the_answers_neither_count_nor_break_a_run() {
    let s = run_script();
    let goal = targets()[0].pose_arm;
    let r = s.metrics.record(
        &TrialLabels {
            trial_id: 3,
            subject: "s".into(),
            skill: intent_teleop::operator::subject::Skill::Skilled,
            target: "O0/g0".into(),
            mode: Mode::Hmm,
            repetition: 0,
            seed: 1,
            change_of_mind: None,
        },
        "scripted",
        &s.tool,
        &goal,
        &[0.001, 0.006, 0.0049],
    );
    assert!(r.success);
    assert!(close(r.completion_time_s, 0.2));
    // HMM: 15 of 20 ticks answered; right on 10 of them, on the true object on 12 (T1 twice);
    // changes T2 -> T1 -> T0 -> T3 -> T0, the gaps not counting.
    assert!(close(r.stats(RecognizerKind::Hmm).coverage, 0.75));
    assert!(close(r.stats(RecognizerKind::Hmm).accuracy, 10.0 / 15.0));
    assert!(close(r.stats(RecognizerKind::Hmm).object_accuracy, 0.8));
    assert_eq!(r.stats(RecognizerKind::Hmm).fluctuations, 4);
    // The last run on the truth began at tick 12 (0.12 s) and went on through the gaps at 14
    // and 15.
    assert!(close(r.stats(RecognizerKind::Hmm).time_to_stable_s, 0.12));
    // Second half (ticks 10-19): 8 answered, 7 right, T3 once.
    assert!(close(r.stats(RecognizerKind::Hmm).late_accuracy, 0.875));
    assert!(close(
        r.stats(RecognizerKind::Hmm).late_object_accuracy,
        0.875
    ));
    // Maximum projection: 10 answered, 7 right, 8 on the object; 5 changes; its run on the truth
    // from tick 7 (0.07 s) lasts to the end although it stops answering at tick 10.
    assert!(close(r.stats(RecognizerKind::MaxProjection).coverage, 0.5));
    assert!(close(r.stats(RecognizerKind::MaxProjection).accuracy, 0.7));
    assert!(close(
        r.stats(RecognizerKind::MaxProjection).object_accuracy,
        0.8
    ));
    assert_eq!(r.stats(RecognizerKind::MaxProjection).fluctuations, 5);
    assert!(close(
        r.stats(RecognizerKind::MaxProjection).time_to_stable_s,
        0.07
    ));
    // No answer in the second half: no accuracy there, not zero.
    assert!(r
        .stats(RecognizerKind::MaxProjection)
        .late_accuracy
        .is_nan());
    assert!(r
        .stats(RecognizerKind::MaxProjection)
        .late_object_accuracy
        .is_nan());
    // Clutch opened twice (ticks 5 and 15); contact on ticks 3, 4, 5 and 17.
    assert_eq!(r.clutches, 2);
    assert_eq!(r.contact_ticks, 4);
    // 20 ticks of 2 mm and 0.01 rad at the stylus; 20 mm of tool path.
    assert!(close(r.master_path_m, 0.04));
    assert!(close(r.master_rotation_rad, 0.2));
    assert!(close(r.slave_path_m, 0.02));
    // One object moved more than 5 mm.
    assert_eq!(r.objects_knocked, 1);
    assert!(close(r.max_object_displacement_m, 0.006));
    // The tool ends at x = 0.22, the goal at x = 0.5.
    assert!(close(r.final_position_error_m, 0.28));
}

#[test]
fn a_wrong_last_answer_leaves_no_time_to_stable() {
    let targets = targets();
    let labels = TrialLabels {
        trial_id: 0,
        subject: "s".into(),
        skill: intent_teleop::operator::subject::Skill::Skilled,
        target: targets[0].label.clone(),
        mode: Mode::Unassisted,
        repetition: 0,
        seed: 0,
        change_of_mind: None,
    };
    let tool = Pose::identity();
    let mut m = TrialMetrics::new(TaskCriterion::default(), tool);
    let increment = IncrementTrace {
        clutch: true,
        v_m: Twist::zeros(),
        v_s: Twist::zeros(),
        v_s_base: Twist::zeros(),
        tool,
    };
    // Right, right, a gap, then wrong, then gaps to the end.
    for (k, a) in [Some(0), Some(0), None, Some(1), None, None]
        .into_iter()
        .enumerate()
    {
        let answers = [answer(a), answer(None)];
        m.add(&Tick {
            labels: &labels,
            targets: &targets,
            truth: 0,
            tick: k as u64,
            start_s: k as f64 * 0.01,
            end_s: (k + 1) as f64 * 0.01,
            increment: &increment,
            tool: &tool,
            q_rad: &[],
            position_error_m: 1.0,
            orientation_error_rad: 1.0,
            answers: &answers,
            assist_target: None,
            contact: false,
            stylus: &tool,
            objects_world: &[],
        });
    }
    let r = m.record(&labels, "scripted", &tool, &tool, &[]);
    assert!(!r.success);
    assert!(r.stats(RecognizerKind::Hmm).time_to_stable_s.is_nan());
    assert_eq!(r.stats(RecognizerKind::Hmm).fluctuations, 1);
    assert!(close(r.stats(RecognizerKind::Hmm).coverage, 0.5));
    assert!(close(r.stats(RecognizerKind::Hmm).accuracy, 2.0 / 3.0));
    // T1 is on the true object.
    assert!(close(r.stats(RecognizerKind::Hmm).object_accuracy, 1.0));
    // A recogniser that never answered has no accuracy and no coverage.
    assert!(r.stats(RecognizerKind::MaxProjection).accuracy.is_nan());
    assert!(close(r.stats(RecognizerKind::MaxProjection).coverage, 0.0));
    assert!(r
        .stats(RecognizerKind::MaxProjection)
        .time_to_stable_s
        .is_nan());
    assert_eq!(r.stats(RecognizerKind::MaxProjection).fluctuations, 0);
}

#[test]
fn after_a_change_of_mind_answers_are_judged_against_the_new_target_and_the_switch_timed() {
    // The person heads for T2 (object 1) until 0.05 s, then for T0 (object 0).
    let targets = targets();
    let labels = TrialLabels {
        trial_id: 0,
        subject: "s".into(),
        skill: intent_teleop::operator::subject::Skill::Skilled,
        target: targets[0].label.clone(),
        mode: Mode::Unassisted,
        repetition: 0,
        seed: 0,
        change_of_mind: Some(intent_teleop::study::trial::MindChange {
            first_target: targets[2].label.clone(),
            at_s: 0.05,
        }),
    };
    let tool = Pose::identity();
    let mut m = TrialMetrics::new(TaskCriterion::default(), tool).with_change_of_mind(0.05);
    let increment = IncrementTrace {
        clutch: true,
        v_m: Twist::zeros(),
        v_s: Twist::zeros(),
        v_s_base: Twist::zeros(),
        tool,
    };
    // HMM: on T2 through the change and two ticks after it, a gap, then T1 (the new target's
    // object, another grasp) at 0.08 s, then T0. Maximum projection: T3 before, T0 from the
    // change. Goal inference never leaves T2.
    let hmm = [2, 2, 2, 2, 2, 2, 2, 9, 1, 0, 0, 0];
    let mp = [3, 3, 3, 3, 3, 0, 0, 0, 0, 0, 0, 0];
    let some = |t: usize| (t < 4).then_some(t);
    for k in 0..12 {
        let start_s = k as f64 * 0.01;
        let answers = [answer(some(hmm[k])), answer(some(mp[k])), answer(Some(2))];
        m.add(&Tick {
            labels: &labels,
            targets: &targets,
            // What the person heads for on this tick.
            truth: if start_s < 0.05 { 2 } else { 0 },
            tick: k as u64,
            start_s,
            end_s: start_s + 0.01,
            increment: &increment,
            tool: &tool,
            q_rad: &[],
            position_error_m: 1.0,
            orientation_error_rad: 1.0,
            answers: &answers,
            assist_target: None,
            contact: false,
            stylus: &tool,
            objects_world: &[],
        });
    }
    let r = m.record(&labels, "scripted", &tool, &tool, &[]);
    assert_eq!(r.first_target, "O1/g0");
    assert!(close(r.change_at_s, 0.05));
    // The HMM's first answer on object 0 after the change is T1 at tick 8: 0.03 s.
    assert!(close(r.stats(RecognizerKind::Hmm).switch_time_s, 0.03));
    // Maximum projection is on T0 at the change itself.
    assert!(close(
        r.stats(RecognizerKind::MaxProjection).switch_time_s,
        0.0
    ));
    // Goal inference never switched.
    assert!(r.stats(RecognizerKind::Goal).switch_time_s.is_nan());
    // HMM: 11 answered; right on ticks 0-4 (T2 while heading for T2) and 9-11 (T0): 8; on the
    // object also tick 8: 9.
    assert!(close(r.stats(RecognizerKind::Hmm).accuracy, 8.0 / 11.0));
    assert!(close(
        r.stats(RecognizerKind::Hmm).object_accuracy,
        9.0 / 11.0
    ));
    // T3 is on the first target's object but not the first target; T0 from the change is right.
    assert!(close(
        r.stats(RecognizerKind::MaxProjection).accuracy,
        7.0 / 12.0
    ));
    assert!(close(
        r.stats(RecognizerKind::MaxProjection).object_accuracy,
        1.0
    ));
    // Goal inference's T2 was right before the change only; its last run is not on T0.
    assert!(close(r.stats(RecognizerKind::Goal).accuracy, 5.0 / 12.0));
    assert!(r.stats(RecognizerKind::Goal).time_to_stable_s.is_nan());
    // The HMM's last run on the truth began at tick 9 (0.09 s).
    assert!(close(r.stats(RecognizerKind::Hmm).time_to_stable_s, 0.09));
}

#[test]
fn a_trial_without_a_change_of_mind_has_no_switch() {
    let s = run_script();
    let goal = targets()[0].pose_arm;
    let labels = TrialLabels {
        trial_id: 3,
        subject: "s".into(),
        skill: intent_teleop::operator::subject::Skill::Skilled,
        target: "O0/g0".into(),
        mode: Mode::Hmm,
        repetition: 0,
        seed: 1,
        change_of_mind: None,
    };
    let r = s.metrics.record(&labels, "scripted", &s.tool, &goal, &[]);
    assert_eq!(r.first_target, "");
    assert!(r.change_at_s.is_nan());
    assert!(
        r.stats(RecognizerKind::Hmm).switch_time_s.is_nan()
            && r.stats(RecognizerKind::MaxProjection)
                .switch_time_s
                .is_nan()
    );
}

#[test]
fn a_run_on_the_first_target_does_not_carry_over_a_gap_to_the_new_one() {
    // Heading for T2 until 0.03 s, then T0. The HMM names T2 (right) on ticks 0-2, says nothing
    // on ticks 3 and 4 (the change comes in the gap) and names T0 from tick 5: its run on the
    // truth begins at 0.05 s, not at 0.
    let targets = targets();
    let labels = TrialLabels {
        trial_id: 0,
        subject: "s".into(),
        skill: intent_teleop::operator::subject::Skill::Skilled,
        target: targets[0].label.clone(),
        mode: Mode::Unassisted,
        repetition: 0,
        seed: 0,
        change_of_mind: Some(intent_teleop::study::trial::MindChange {
            first_target: targets[2].label.clone(),
            at_s: 0.03,
        }),
    };
    let tool = Pose::identity();
    let mut m = TrialMetrics::new(TaskCriterion::default(), tool).with_change_of_mind(0.03);
    let increment = IncrementTrace {
        clutch: true,
        v_m: Twist::zeros(),
        v_s: Twist::zeros(),
        v_s_base: Twist::zeros(),
        tool,
    };
    let hmm = [
        Some(2),
        Some(2),
        Some(2),
        None,
        None,
        Some(0),
        Some(0),
        Some(0),
    ];
    for (k, a) in hmm.into_iter().enumerate() {
        let start_s = k as f64 * 0.01;
        let answers = [answer(a), answer(None), answer(None)];
        m.add(&Tick {
            labels: &labels,
            targets: &targets,
            truth: if start_s < 0.03 { 2 } else { 0 },
            tick: k as u64,
            start_s,
            end_s: start_s + 0.01,
            increment: &increment,
            tool: &tool,
            q_rad: &[],
            position_error_m: 1.0,
            orientation_error_rad: 1.0,
            answers: &answers,
            assist_target: None,
            contact: false,
            stylus: &tool,
            objects_world: &[],
        });
    }
    let r = m.record(&labels, "scripted", &tool, &tool, &[]);
    assert!(
        close(r.stats(RecognizerKind::Hmm).time_to_stable_s, 0.05),
        "{}",
        r.stats(RecognizerKind::Hmm).time_to_stable_s
    );
    assert!(close(r.stats(RecognizerKind::Hmm).switch_time_s, 0.02));
    assert!(close(r.stats(RecognizerKind::Hmm).accuracy, 1.0));
    assert_eq!(r.stats(RecognizerKind::Hmm).fluctuations, 1);
}
