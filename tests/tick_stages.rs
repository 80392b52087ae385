//! The straight tick, stage by stage: the pipeline's increment and command stages compute what
//! one whole tick computes; one observation per tick holds every target's reference vectors,
//! cosines, distance and angle as the desired directions define them; the mode alone chooses the
//! target from the recognisers' answers; the hold timer needs an unbroken hold; and the physics
//! world advances from one joint command to the next over its substeps exactly as the steps
//! done one by one.

mod common;

const DEFAULT_SCENE_TOML: &str = include_str!("../scenes/default.toml");
const WMRA7_URDF: &str = include_str!("../scenes/robots/wmra7.urdf");
use intent_teleop::intent::{
    FeatureConfig, FeatureExtractor, Recognition, RecognizerKind, TargetIndex,
};
use intent_teleop::kinematics::{desired_directions, ArmState, ControlFrame, DhTable, Pose, Twist};
use intent_teleop::sim::{SimConfig, SimWorld};
use intent_teleop::study::{AssistSettings, HoldTimer, LoadedScene, Mode};
use intent_teleop::teleop::{TeleopConfig, TeleopPipeline};
use nalgebra::{Rotation3, Vector3};
use rand::RngExt;

#[test]
fn the_two_stages_compute_one_tick() {
    for frame in [ControlFrame::Base, ControlFrame::Tool] {
        let config = TeleopConfig {
            frame,
            ..TeleopConfig::default()
        };
        let chain = DhTable::wmra7().to_chain();
        let mut whole = TeleopPipeline::new(chain.clone(), config).unwrap();
        let mut staged = TeleopPipeline::new(chain.clone(), config).unwrap();
        let mut rng = common::rng(11);
        let mut q = vec![1.5, 0.5, 0.1, 1.2, -0.1, 0.8, 0.2];
        let goal = Pose::new(
            Rotation3::from_euler_angles(0.1, 2.9, 0.3),
            Vector3::new(0.5, 0.3, -0.1),
        );
        let mut stylus = Pose::identity();
        for k in 0..200 {
            let step = Vector3::from_fn(|_, _| rng.random_range(-1e-3..1e-3));
            let turn = Vector3::from_fn(|_, _| rng.random_range(-5e-3..5e-3));
            stylus = Pose::new(
                Rotation3::from_scaled_axis(turn) * stylus.rotation,
                stylus.translation + step,
            );
            let clutch = k % 50 < 45;
            let target = (k % 3 != 0).then_some(&goal);
            let a = whole.tick(&stylus, clutch, &q, target).unwrap().clone();
            let arm = ArmState::new(&chain, &q).unwrap();
            assert_eq!(*arm.tool(), chain.fk(&q).unwrap());
            let inc = staged.increment(&stylus, clutch, arm.tool()).unwrap();
            let cmd = staged.command(&inc, &arm, target).unwrap().clone();
            assert_eq!(a.increment, inc, "{frame:?} tick {k}");
            assert_eq!(a.command, cmd, "{frame:?} tick {k}");
            q.clone_from(&cmd.q_target);
        }
    }
}

#[test]
fn an_observation_holds_every_targets_directions_distance_and_angle() {
    let scene = common::cylinder_sphere_scene();
    let targets = scene.targets();
    let ex = FeatureExtractor::new(FeatureConfig::default(), &targets).unwrap();
    let mut rng = common::rng(5);
    for _ in 0..50 {
        let tool = Pose::new(
            Rotation3::from_scaled_axis(Vector3::from_fn(|_, _| rng.random_range(-3.0..3.0))),
            Vector3::from_fn(|_, _| rng.random_range(-0.2..0.6)),
        );
        let inc =
            Twist::from_fn(|r, _| (if r < 3 { 1e-3 } else { 1e-2 }) * rng.random_range(-1.0..1.0));
        let o = ex.observation_of(&tool, &inc);
        assert_eq!(o.tool, tool);
        assert_eq!(o.increment, inc);
        let v = inc.fixed_rows::<3>(0).into_owned();
        for (i, t) in targets.iter().enumerate() {
            let d = desired_directions(&tool, &t.pose_arm);
            assert_eq!(o.distance_m[i], d.distance_m, "{}", t.label);
            assert!((o.angle_rad[i] - d.angle_rad).abs() < 1e-12, "{}", t.label);
            let (a, b) = (o.translation_reference[i].unwrap(), d.translation.unwrap());
            assert!((a.into_inner() - b.into_inner()).norm() < 1e-12);
            let (a, b) = (o.rotation_reference[i].unwrap(), d.rotation.unwrap());
            assert!((a.into_inner() - b.into_inner()).norm() < 1e-9);
            // The translation cosine is that of the increment with the reference direction.
            let c = v.dot(&b_translation(&tool, &t.pose_arm)) / v.norm();
            assert!((o.cosines.translation[i] - c).abs() < 1e-12);
        }
    }
}

fn b_translation(tool: &Pose, goal: &Pose) -> Vector3<f64> {
    (goal.translation - tool.translation).normalize()
}

fn answer(target: Option<usize>, confident: bool) -> Recognition {
    Recognition {
        target: target.map(|g| TargetIndex {
            object: 0,
            grasp: g,
        }),
        target_position: target,
        scores: vec![0.0; 6],
        confident,
    }
}

#[test]
fn the_mode_and_the_recogniser_it_follows_choose_the_target() {
    let mut answers = vec![answer(None, false); RecognizerKind::ALL.len()];
    answers[RecognizerKind::Hmm.index()] = answer(Some(2), false);
    answers[RecognizerKind::MaxProjection.index()] = answer(Some(4), true);
    let assist = AssistSettings::default();
    let choose = |m: Mode, a: &[_]| m.choose(assist.follows(m), 1, a);
    assert_eq!(choose(Mode::Unassisted, &answers), None);
    assert_eq!(choose(Mode::Oracle, &answers), Some(1));
    assert_eq!(choose(Mode::MaxProjection, &answers), Some(4));
    // The HMM's answer counts only once it is confident.
    assert_eq!(choose(Mode::Hmm, &answers), None);
    answers[RecognizerKind::Hmm.index()].confident = true;
    assert_eq!(choose(Mode::Hmm, &answers), Some(2));
    assert_eq!(assist.follows(Mode::Hmm), Some(RecognizerKind::Hmm));
    assert_eq!(assist.follows(Mode::Oracle), None);
    // A study's `[assist]` may make `hmm` mode follow maximum projection.
    let swapped = AssistSettings {
        hmm: RecognizerKind::MaxProjection,
        ..AssistSettings::default()
    };
    assert_eq!(
        Mode::Hmm.choose(swapped.follows(Mode::Hmm), 1, &answers),
        Some(4)
    );
    assert_eq!(swapped.follows(Mode::Oracle), None);
}

#[test]
fn the_hold_must_be_unbroken() {
    let mut h = HoldTimer::new(0.5);
    let dt = 0.01;
    // Within for 0.4 s, out for one tick, then within again: done 0.5 s after the return.
    let mut done_at = None;
    for k in 1..=200 {
        let t = k as f64 * dt;
        let within = !(41..=41).contains(&k);
        if h.update(t, within) && done_at.is_none() {
            done_at = Some(k);
        }
    }
    assert_eq!(
        done_at,
        Some(92),
        "back within at tick 42, held 0.5 s at tick 92"
    );
    assert!(!h.update(2.5, false));
    assert_eq!(h.since_s(), None);
}

#[test]
fn the_world_advances_over_its_substeps() {
    let scene = LoadedScene::from_strs(DEFAULT_SCENE_TOML, WMRA7_URDF).unwrap();
    let config = SimConfig::default();
    let mut a = SimWorld::new(&scene.scene, WMRA7_URDF, &scene.chain, config).unwrap();
    let mut b = SimWorld::new(&scene.scene, WMRA7_URDF, &scene.chain, config).unwrap();
    let dt = 0.01;
    let substeps = (dt * config.physics_rate_hz).round() as usize;
    assert_eq!(substeps, 10);
    let home = scene.scene.arm.home_q.clone();
    let mut from = home.clone();
    for k in 1..=30 {
        let to: Vec<f64> = home
            .iter()
            .enumerate()
            .map(|(j, h)| h + 0.05 * ((k as f64) * 0.2 + j as f64).sin())
            .collect();
        a.advance(&to, dt).unwrap();
        let qd: Vec<f64> = to.iter().zip(&from).map(|(t, c)| (t - c) / dt).collect();
        for s in 1..=substeps {
            let f = s as f64 / substeps as f64;
            let step: Vec<f64> = to.iter().zip(&from).map(|(t, c)| c + (t - c) * f).collect();
            b.set_joint_targets(&step, &qd).unwrap();
            b.step();
        }
        from = to;
        assert_eq!(a.joint_positions(), b.joint_positions(), "tick {k}");
    }
    // It moved: the arm follows its commands.
    let moved: f64 = a
        .joint_positions()
        .iter()
        .zip(&home)
        .map(|(q, h)| (q - h).abs())
        .sum();
    assert!(moved > 0.01, "{moved}");
    assert!(a.advance(&home[..6], dt).is_err());
}
