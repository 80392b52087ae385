//! The project's Rapier computes the arm's body Jacobians and mass matrices faster than
//! upstream Rapier, the same equations summed in another order (`docs/RAPIER_PATCH.md`). These
//! tests hold it to upstream's code, which the fork keeps beside it:
//! - on a moving arm, both computations agree to f32 rounding;
//! - the arm pushing an object, pressing on the table and stopped at a joint limit, simulated
//!   with each, measure the same;
//! - an object off the table falls to the floor (a slab whose top face is z = 0) and rests on it;
//! - the project's parry bounds a cylinder in closed form: the same box as the support map's;
//! - the mass matrices' LU factorisation in place gives nalgebra's bits.
//!
//! Built against the published crates (without the cargo feature `rapier-fork`), there is only
//! upstream's code: the comparisons with the faster code and the tests of the fork's own API are
//! left out, and the push, the press and the joint limit are held to the same bounds with
//! upstream's dynamics alone.

mod common;

use intent_teleop::kinematics::{Chain, Pose};
use intent_teleop::scene::Scene;
use intent_teleop::sim::check::{approach, ReachSettings};
use intent_teleop::sim::{SimConfig, SimWorld};
use nalgebra::Vector3;

/// The scene's world, its arm's dynamics computed by upstream's code (`upstream`) or by the
/// project's Rapier's faster code; without the feature `rapier-fork` upstream's is the only one.
fn world(scene: &Scene, urdf: &str, chain: &Chain, upstream: bool) -> SimWorld {
    #[cfg(feature = "rapier-fork")]
    {
        let mut w = SimWorld::new(scene, urdf, chain, SimConfig::default()).unwrap();
        w.set_upstream_multibody_dynamics(upstream);
        w
    }
    #[cfg(not(feature = "rapier-fork"))]
    {
        assert!(upstream, "upstream Rapier has only upstream's dynamics");
        SimWorld::new(scene, urdf, chain, SimConfig::default()).unwrap()
    }
}

#[cfg(feature = "rapier-fork")]
#[test]
fn faster_dynamics_equal_upstream_on_a_moving_arm() {
    let (scene, urdf, chain) = common::default_scene();
    let mut w = world(&scene, &urdf, &chain, false);
    let home = scene.arm.home_q.clone();
    // Every joint swings 0.3 rad about home at its own period (1.3 s to 2.5 s), fast enough
    // that the gyroscopic and Coriolis terms are far from zero.
    let periods: Vec<f64> = (0..7).map(|j| 1.3 + 0.2 * j as f64).collect();
    let mut worst = [0.0_f64; 3];
    let mut checks = 0;
    for step in 1..=3000 {
        let t = step as f64 * 1e-3;
        let (q, qd): (Vec<f64>, Vec<f64>) = periods
            .iter()
            .zip(&home)
            .map(|(p, h)| {
                let w = std::f64::consts::TAU / p;
                (h + 0.3 * (w * t).sin(), 0.3 * w * (w * t).cos())
            })
            .unzip();
        w.set_joint_targets(&q, &qd).unwrap();
        w.step();
        if step % 50 == 0 {
            let d = w.multibody_dynamics_differences();
            for (worst, d) in worst.iter_mut().zip(d) {
                *worst = worst.max(d);
            }
            checks += 1;
        }
    }
    eprintln!(
        "over {checks} states: body Jacobians differ by at most {:.2e}, the mass matrix by \
         {:.2e}, the one with gyroscopic and Coriolis terms by {:.2e} (relative to the largest \
         entry)",
        worst[0], worst[1], worst[2]
    );
    // f32 has a relative epsilon of 1.2e-7; sums of a few dozen terms in another order differ
    // by a few of them.
    for (what, d) in ["body Jacobians", "mass matrix", "accelerated mass matrix"]
        .iter()
        .zip(worst)
    {
        assert!(d < 2e-6, "{what} differ by {d:e} of their largest entry");
    }
    assert_eq!(checks, 60);
    // Two computations were compared, not one twice: sums in another order round differently.
    assert!(
        worst[1] > 0.0 && worst[2] > 0.0,
        "the two computations are the same code"
    );
}

/// How far C1 moves when the gripper is driven 20 cm through it along its side approach, m.
fn push_distance_m(upstream: bool) -> f64 {
    let (scene, urdf, chain) = common::default_scene();
    let mut w = world(&scene, &urdf, &chain, upstream);
    let (moved, touched) = common::push_c1(&mut w, &scene, &chain);
    assert!(touched > 100, "C1 touched on {touched} steps only");
    moved
}

#[test]
fn the_arm_pushes_an_object_as_with_upstream_dynamics() {
    let upstream = push_distance_m(true);
    #[cfg(not(feature = "rapier-fork"))]
    eprintln!("push: with upstream dynamics C1 moved {upstream:.5} m");
    assert!(upstream > 0.02, "C1 moved only {upstream} m");
    #[cfg(feature = "rapier-fork")]
    {
        let fast = push_distance_m(false);
        eprintln!("push: C1 moved {fast:.5} m, with upstream dynamics {upstream:.5} m");
        assert!(
            (fast - upstream).abs() < 2e-3,
            "C1 moved {fast} m, with upstream dynamics {upstream} m"
        );
    }
}

/// The hand pointing down at C1's top preshape with only the table in the scene, driven over
/// 1 s from 10 cm above the table's top to 10 cm into it and held there for 1 s: the tool's
/// lowest and final height above the table's top, m, and the share of steps in contact.
fn press_on_table(upstream: bool) -> (f64, f64, f64) {
    let (full, urdf, chain) = common::default_scene();
    let mut scene = full.clone();
    scene.objects.truncate(1);
    scene.objects[0].pose.translation.x += 3.0;
    let up = scene.arm.mount.rotation.inverse() * Vector3::z();
    let top = scene.arm.mount.inverse();
    let top_base = top.rotation * scene.table.top_centre_m + top.translation;
    let c1 = full.target("C1/top").unwrap();
    let height = |p: &Pose| up.dot(&(p.translation - top_base));
    let at = |h: f64| {
        Pose::new(
            c1.pose_arm.rotation,
            c1.pose_arm.translation + up * (h - height(&c1.pose_arm)),
        )
    };
    let s = ReachSettings {
        max_ticks: 4000,
        ..ReachSettings::default()
    };
    let (q0, pe, _) = approach(&chain, &scene.arm.home_q, &at(0.1), &s);
    assert!(pe < 1e-3);
    let mut w = world(&scene, &urdf, &chain, upstream);
    w.set_joint_positions(&q0).unwrap();
    let mut q = q0;
    let (mut lowest, mut contact) = (f64::INFINITY, 0usize);
    for tick in 1..=200 {
        let h = 0.1 - 0.2 * (tick as f64 / 100.0).min(1.0);
        let (next, _, _) = approach(&chain, &q, &at(h), &ReachSettings { max_ticks: 50, ..s });
        let qd: Vec<f64> = next.iter().zip(&q).map(|(n, o)| (n - o) / 0.01).collect();
        q = next;
        for _ in 0..10 {
            w.set_joint_targets(&q, &qd).unwrap();
            w.step();
            contact += w.contacts().arm_table as usize;
            let tool = chain.fk(&w.joint_positions()).unwrap();
            lowest = lowest.min(height(&tool));
        }
    }
    let tool = chain.fk(&w.joint_positions()).unwrap();
    (lowest, height(&tool), contact as f64 / 2000.0)
}

#[test]
fn the_arm_presses_on_the_table_as_with_upstream_dynamics() {
    let upstream = press_on_table(true);
    #[cfg(not(feature = "rapier-fork"))]
    eprintln!(
        "press: with upstream dynamics tool lowest {:.5} m, final {:.5} m above the table, in \
         contact {:.3} of the steps",
        upstream.0, upstream.1, upstream.2
    );
    // The table stops the hand well above where it was sent (10 cm into the table).
    assert!(upstream.0 > -0.02, "the tool sank to {} m", upstream.0);
    assert!(
        upstream.2 > 0.3,
        "in contact on {} of the steps",
        upstream.2
    );
    #[cfg(feature = "rapier-fork")]
    {
        let fast = press_on_table(false);
        eprintln!(
            "press: tool lowest {:.5} m, final {:.5} m above the table, in contact {:.3} of the \
             steps; with upstream dynamics {:.5} m, {:.5} m, {:.3}",
            fast.0, fast.1, fast.2, upstream.0, upstream.1, upstream.2
        );
        assert!((fast.0 - upstream.0).abs() < 1e-3);
        assert!((fast.1 - upstream.1).abs() < 1e-3);
        assert!((fast.2 - upstream.2).abs() < 0.02);
    }
}

/// Joint 6 aimed 0.5 rad past each end, slowly and then at once: how far it went past, rad.
fn limit_overshoot_rad(upstream: bool) -> [f64; 2] {
    let (scene, urdf, chain) = common::open_space();
    let mut w = world(&scene, &urdf, &chain, upstream);
    common::aim_joint_6_past_its_limits(&mut w, &scene, &chain)
}

#[test]
fn a_joint_stops_at_its_limit_as_with_upstream_dynamics() {
    let upstream = limit_overshoot_rad(true);
    #[cfg(not(feature = "rapier-fork"))]
    eprintln!(
        "limit: with upstream dynamics joint 6 went {:.5} rad (slowly) and {:.5} rad (at once) \
         past an end",
        upstream[0], upstream[1]
    );
    for u in &upstream {
        assert!(*u > 0.0 && *u < 0.1, "overshoot {u} rad");
    }
    #[cfg(feature = "rapier-fork")]
    {
        let fast = limit_overshoot_rad(false);
        eprintln!(
            "limit: joint 6 went {:.5} rad (slowly) and {:.5} rad (at once) past an end; with \
             upstream dynamics {:.5} and {:.5}",
            fast[0], fast[1], upstream[0], upstream[1]
        );
        for (f, u) in fast.iter().zip(&upstream) {
            assert!((f - u).abs() < 1e-3, "overshoot {f} rad, upstream {u} rad");
        }
    }
}

#[test]
fn an_object_off_the_table_falls_to_the_floor_and_rests_on_it() {
    let (mut scene, urdf, chain) = common::default_scene();
    // B1 (a ball of radius 0.045 m) and P1 (a box 0.06 x 0.08 x 0.10 m), 3 m to the side of the
    // table, start at the table's height, 0.6 m above the floor.
    let keep = ["B1", "P1"];
    scene.objects.retain(|o| keep.contains(&o.id.as_str()));
    for o in &mut scene.objects {
        o.pose.translation.y += 3.0;
    }
    let start: Vec<Vector3<f64>> = scene.objects.iter().map(|o| o.pose.translation).collect();
    let mut w = SimWorld::new(&scene, &urdf, &chain, SimConfig::default()).unwrap();
    let home = scene.arm.home_q.clone();
    let zero = vec![0.0; 7];
    for _ in 0..3000 {
        w.set_joint_targets(&home, &zero).unwrap();
        w.step();
    }
    // The ball rests on its radius; the box on one of its faces (it may topple as it lands),
    // at half its size across that face.
    let rest: [&[f64]; 2] = [&[0.045], &[0.03, 0.04, 0.05]];
    for ((o, pose), (heights, s)) in scene
        .objects
        .iter()
        .zip(w.object_poses())
        .zip(rest.iter().zip(&start))
    {
        let p = pose.translation;
        eprintln!("floor: {} came to rest at {p:?}", o.id);
        assert!(
            heights.iter().any(|z| (p.z - z).abs() < 2e-3),
            "{} rests at z = {} m, not at any of {heights:?}",
            o.id,
            p.z
        );
        let slid = ((p.x - s.x).powi(2) + (p.y - s.y).powi(2)).sqrt();
        assert!(slid < 0.2, "{} slid {slid} m along the floor", o.id);
        assert!(w.kinetic_energy_j() < 1e-3, "still moving after 3 s");
    }
}

#[cfg(feature = "rapier-fork")]
#[test]
fn a_cylinders_closed_form_box_is_its_support_map_box() {
    use rand::RngExt;
    use rapier3d::math::{Pose, Vec3};
    use rapier3d::parry::shape::Cylinder;
    let mut rng = common::rng(29);
    let mut worst = 0.0_f32;
    for k in 0..2000 {
        let c = Cylinder::new(rng.random_range(0.005..0.3), rng.random_range(0.005..0.1));
        // Random orientations, and the axis along each world axis (where a rim term is 0).
        let rotation = match k % 4 {
            0 => rapier3d::math::Rot3::IDENTITY,
            1 => rapier3d::math::Rot3::from_rotation_x(std::f32::consts::FRAC_PI_2),
            2 => rapier3d::math::Rot3::from_rotation_z(std::f32::consts::FRAC_PI_2),
            _ => rapier3d::math::Rot3::from_xyzw(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
            .normalize(),
        };
        let t = Vec3::new(
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
            rng.random_range(0.0..2.0),
        );
        let pose = Pose::from_parts(t, rotation);
        let (fast, support) = (c.aabb(&pose), c.support_map_aabb(&pose));
        let d = (fast.mins - support.mins)
            .abs()
            .max((fast.maxs - support.maxs).abs())
            .max_element();
        worst = worst.max(d);
    }
    eprintln!("cylinder boxes: closed form and support map differ by at most {worst:e} m");
    // f32 rounding on coordinates of up to 2 m (a few units in the last place).
    assert!(worst < 1e-6, "the boxes differ by {worst} m");
}

/// The bits of a matrix's entries, for comparing two computations exactly (NaN included).
#[cfg(feature = "rapier-fork")]
fn bits<'a>(m: impl IntoIterator<Item = &'a f32>) -> Vec<u32> {
    m.into_iter().map(|x| x.to_bits()).collect()
}

#[cfg(feature = "rapier-fork")]
#[test]
fn the_mass_matrix_factorization_gives_nalgebras_bits() {
    use nalgebra::{DMatrix, LU};
    use rand::RngExt;
    use rapier3d::dynamics::DenseLu;
    let mut rng = common::rng(31);
    let mut lu = DenseLu::default();
    let (mut cases, mut singular, mut pivoted) = (0, 0, 0);
    // Every dimension with its own unrolled code (1 to 8) and two without; mass-matrix-like
    // symmetric positive definite matrices, general ones that pivot, and singular ones with a
    // zero column (a zero pivot is skipped) or a zero on U's diagonal (the solve stops).
    for dim in 1..=10 {
        for kind in 0..4 {
            for _ in 0..25 {
                let general = DMatrix::<f32>::from_fn(dim, dim, |_, _| rng.random_range(-2.0..2.0));
                let mut m = match kind {
                    0 => &general * general.transpose() + DMatrix::identity(dim, dim) * 0.01,
                    _ => general,
                };
                if kind == 2 {
                    m.column_mut(rng.random_range(0..dim)).fill(0.0);
                }
                if kind == 3 && dim > 1 {
                    let r = rng.random_range(1..dim);
                    let copy = m.row(0).clone_owned();
                    m.row_mut(r).copy_from(&copy);
                }
                // The block factorized sits in a larger matrix, as the kinematic dofs do.
                let mut padded = DMatrix::<f32>::from_element(dim + 2, dim + 2, 7.0);
                padded.view_mut((0, 0), (dim, dim)).copy_from(&m);
                let reference = LU::new(m.clone());
                for source in [&m, &padded] {
                    lu.factorize(source, dim);
                    assert_eq!(lu.dim(), dim);
                    assert_eq!(
                        bits(lu.packed()),
                        bits(reference.lu_internal()),
                        "{dim}x{dim} kind {kind}: the factors"
                    );
                    let rhs = DMatrix::<f32>::from_fn(dim, 2, |_, _| rng.random_range(-3.0..3.0));
                    let (mut ours, mut theirs) = (rhs.clone(), rhs.clone());
                    let solved = lu.solve_mut(&mut ours);
                    assert_eq!(solved, reference.solve_mut(&mut theirs));
                    singular += usize::from(!solved);
                    pivoted += usize::from(!lu.swaps().is_empty());
                    assert_eq!(
                        bits(&ours),
                        bits(&theirs),
                        "{dim}x{dim} kind {kind}: the solve"
                    );
                    // Two columns of a taller matrix: a column stride past `dim`.
                    let mut block = DMatrix::<f32>::from_element(dim + 2, 3, 9.0);
                    block.view_mut((0, 0), (dim, 2)).copy_from(&rhs);
                    let mut theirs = rhs.clone();
                    assert_eq!(
                        lu.solve_mut(&mut block.view_mut((0, 0), (dim, 2))),
                        reference.solve_mut(&mut theirs)
                    );
                    assert_eq!(
                        bits(block.view((0, 0), (dim, 2)).iter()),
                        bits(&theirs),
                        "{dim}x{dim} kind {kind}: the solve in a block"
                    );
                    assert!(block.rows(dim, 2).iter().all(|&x| x == 9.0));
                    assert!(block.column(2).iter().all(|&x| x == 9.0));
                    // A strided right-hand side: every other entry of a longer vector.
                    let mut spread = nalgebra::DVector::<f32>::from_element(2 * dim, -5.0);
                    let mut theirs = rhs.column(0).clone_owned();
                    spread.rows_with_step_mut(0, dim, 1).copy_from(&theirs);
                    assert_eq!(
                        lu.solve_mut(&mut spread.rows_with_step_mut(0, dim, 1)),
                        reference.solve_mut(&mut theirs)
                    );
                    assert_eq!(
                        bits(spread.rows_with_step(0, dim, 1).iter()),
                        bits(&theirs),
                        "{dim}x{dim} kind {kind}: the strided solve"
                    );
                    assert!(spread.rows_with_step(1, dim, 1).iter().all(|&x| x == -5.0));
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 10 * 4 * 25 * 2);
    eprintln!("{cases} factorizations: {pivoted} pivoted, {singular} singular");
    assert!(
        pivoted > cases / 2 && singular > 100,
        "the cases must pivot and stop"
    );
}
