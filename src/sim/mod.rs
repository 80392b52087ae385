//! The physics world (Rapier): the arm loaded from its URDF as a multibody with a fixed root and
//! joint motors, a static table, and the objects as dynamic bodies resting on it.
//!
//! The arm is driven by acceleration-based joint motors towards position targets with velocity
//! feed-forward, set every physics step; the joints' measured positions come back from the
//! simulation, so the arm really lags and contacts really push it. This is the only module that
//! sees Rapier's glam `f32` types (through [`convert`]).

pub mod check;
pub mod convert;

use std::path::Path;

use nalgebra::Vector3;
use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};
use serde::{Deserialize, Serialize};

use crate::kinematics::{Chain, JointKind, Pose};
use crate::scene::{Scene, Shape};
use convert::{pose_from_glam, pose_to_glam, vec_from_glam};

/// Errors of the physics world.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SimError {
    /// Rapier's URDF loader refused the arm.
    #[error("the physics engine could not load the arm's URDF: {0}")]
    Urdf(String),
    /// A chain joint has no counterpart among the loaded multibody joints.
    #[error("joint `{0}` of the chain is not a movable joint of the loaded arm")]
    MissingJoint(String),
    /// A setting is out of range.
    #[error("`{field}` = {value}: expected {expected}")]
    InvalidConfig {
        /// The setting's name.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// Wrong number of joint values.
    #[error("expected {expected} joint values, got {got}")]
    JointCount {
        /// The arm's joints.
        expected: usize,
        /// Given.
        got: usize,
    },
}

/// Settings of the physics world.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Physics steps per second.
    pub physics_rate_hz: f64,
    /// Joint motor stiffness (acceleration-based: 1/s^2).
    pub motor_stiffness: f64,
    /// Joint motor damping (1/s); `None`: critical, `2 sqrt(stiffness)`.
    pub motor_damping: Option<f64>,
    /// Solver iterations per step.
    pub solver_iterations: usize,
    /// Gravity, m/s^2, along the world's `-z`.
    pub gravity_m_s2: f64,
    /// How far each jaw stands open from the centre line during a preshape, m.
    pub jaw_opening_m: f64,
    /// Friction coefficient of objects and table.
    pub friction: f64,
    /// Simulate the fingers' prismatic joints under motors; off, they are fixed at the preshape
    /// opening, which the trials never change, and the arm simulates a quarter faster.
    pub driven_fingers: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            physics_rate_hz: 1000.0,
            motor_stiffness: 2.0e5,
            motor_damping: None,
            solver_iterations: 1,
            gravity_m_s2: 9.81,
            jaw_opening_m: 0.05,
            friction: 0.7,
            driven_fingers: false,
        }
    }
}

impl SimConfig {
    fn validate(&self) -> Result<(), SimError> {
        let check = |field: &'static str, value: f64, ok: bool| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(SimError::InvalidConfig {
                    field,
                    value,
                    expected: "a finite number in range",
                })
            }
        };
        check(
            "physics_rate_hz",
            self.physics_rate_hz,
            self.physics_rate_hz > 0.0,
        )?;
        check(
            "motor_stiffness",
            self.motor_stiffness,
            self.motor_stiffness > 0.0,
        )?;
        if let Some(d) = self.motor_damping {
            check("motor_damping", d, d >= 0.0)?;
        }
        check(
            "solver_iterations",
            self.solver_iterations as f64,
            self.solver_iterations >= 1,
        )?;
        check("gravity_m_s2", self.gravity_m_s2, self.gravity_m_s2 >= 0.0)?;
        check(
            "jaw_opening_m",
            self.jaw_opening_m,
            self.jaw_opening_m >= 0.0,
        )?;
        check("friction", self.friction, self.friction >= 0.0)?;
        Ok(())
    }

    /// One physics step, seconds.
    pub fn dt_s(&self) -> f64 {
        1.0 / self.physics_rate_hz
    }
}

/// What touched what during the last step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactReport {
    /// The arm or gripper touches at least one object.
    pub arm_object: bool,
    /// The arm or gripper touches the table.
    pub arm_table: bool,
    /// Which objects the arm touches (indices into the scene's objects).
    pub objects_touched: Vec<usize>,
}

/// Two shapes closer than this count as touching, m (contact reports, contact ticks).
pub const TOUCH_DISTANCE_M: f32 = 1e-3;

#[derive(Debug, Clone, Copy)]
struct ArmJoint {
    handle: MultibodyJointHandle,
    kind: JointKind,
}

/// A joint limit of the arm, handed to the solver only while the joint could reach it.
///
/// Rapier builds and solves a limit constraint for every limited joint every step, active or
/// not; away from both ends that constraint's impulse is bound to zero, and the motor's
/// feed-forward velocity, which the limit also clamps, is far inside the clamp, so it changes
/// nothing. Before every step the limit is switched on if the joint, its motor's target or one
/// step at its speed comes within [`LIMIT_WATCH_SPEED_PER_S`]` * dt` of an end: the solver sees
/// it in every step in which it could act, and the arm moves exactly as with it always on.
#[derive(Debug, Clone, Copy)]
struct WatchedLimit {
    handle: MultibodyJointHandle,
    axis: JointAxis,
    limits: [f32; 2],
    on: bool,
}

/// How fast (rad/s or m/s) a joint would have to move in one step to cross the band in which its
/// limit is watched; the arm's motors move it at about 1 rad/s.
const LIMIT_WATCH_SPEED_PER_S: f64 = 100.0;

/// The collision group of the arm's colliders. The arm's self-contacts are off, so a pair of
/// two of its colliders is dropped by the narrow phase every step; outside the group's filter,
/// the broad phase never makes such a pair.
const ARM_GROUP: Group = Group::GROUP_1;

#[derive(Debug, Clone)]
struct ObjectBody {
    body: RigidBodyHandle,
    start: Vector3<f64>,
}

/// The physics world of one trial.
pub struct SimWorld {
    world: PhysicsWorld,
    config: SimConfig,
    joints: Vec<ArmJoint>,
    fingers: Vec<ArmJoint>,
    links: Vec<(String, RigidBodyHandle)>,
    arm_colliders: Vec<ColliderHandle>,
    objects: Vec<ObjectBody>,
    object_colliders: Vec<(ColliderHandle, usize)>,
    table_collider: ColliderHandle,
    contacts: ContactReport,
    stiffness: f32,
    damping: f32,
    limits: Vec<WatchedLimit>,
    limit_margin: f32,
    /// The last joint command, where [`SimWorld::advance`] interpolates from.
    command: Vec<f64>,
    /// Scratch of [`SimWorld::advance`]: feed-forward velocities and one substep's targets.
    command_velocity: Vec<f64>,
    substep_target: Vec<f64>,
}

fn axis_of(kind: JointKind) -> JointAxis {
    match kind {
        JointKind::Revolute => JointAxis::AngX,
        JointKind::Prismatic => JointAxis::LinX,
    }
}

impl SimWorld {
    /// Builds the world of `scene`, with the arm from `urdf_text` (whose chain is `chain`) at its
    /// home pose.
    pub fn new(
        scene: &Scene,
        urdf_text: &str,
        chain: &Chain,
        config: SimConfig,
    ) -> Result<Self, SimError> {
        config.validate()?;
        let mut world = PhysicsWorld::new();
        world.gravity = Vec3::new(0.0, 0.0, -config.gravity_m_s2 as f32);
        world.integration_parameters.dt = config.dt_s() as f32;
        world.integration_parameters.num_solver_iterations = config.solver_iterations;

        let options = UrdfLoaderOptions {
            make_roots_fixed: true,
            shift: pose_to_glam(&scene.arm.mount),
            // The arm is driven every step; it must never be put to sleep.
            rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
            ..UrdfLoaderOptions::default()
        };
        let mut urdf =
            urdf_rs::read_from_string(urdf_text).map_err(|e| SimError::Urdf(e.to_string()))?;
        if !config.driven_fingers {
            hold_fingers_open(&mut urdf, chain, config.jaw_opening_m);
        }
        let robot = UrdfRobot::from_robot(&urdf, options, Path::new("."));
        let link_names: Vec<String> = robot
            .links
            .iter()
            .map(|l| urdf.links[l.urdf_link_index].name.clone())
            .collect();
        let joint_names: Vec<String> = robot
            .joints
            .iter()
            .map(|j| urdf.joints[j.urdf_joint_index].name.clone())
            .collect();
        let handles = robot.insert_using_multibody_joints(
            &mut world.bodies,
            &mut world.colliders,
            &mut world.multibody_joints,
            UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
        );
        let links: Vec<(String, RigidBodyHandle)> = link_names
            .into_iter()
            .zip(&handles.links)
            .map(|(n, l)| (n, l.body))
            .collect();
        let arm_colliders: Vec<ColliderHandle> = handles
            .links
            .iter()
            .flat_map(|l| l.colliders.iter().map(|c| c.handle))
            .collect();

        let find = |name: &str| -> Option<MultibodyJointHandle> {
            joint_names
                .iter()
                .position(|n| n == name)
                .and_then(|i| handles.joints[i].joint)
        };
        let mut joints = Vec::new();
        for j in &chain.joints {
            let handle = find(&j.name).ok_or_else(|| SimError::MissingJoint(j.name.clone()))?;
            joints.push(ArmJoint {
                handle,
                kind: j.kind,
            });
        }
        let mut fingers = Vec::new();
        for (i, name) in joint_names.iter().enumerate() {
            let ty = &urdf.joints[robot_joint_index(&urdf, name)].joint_type;
            if chain.joints.iter().any(|j| &j.name == name) {
                continue;
            }
            if let (urdf_rs::JointType::Prismatic, Some(h)) = (ty, handles.joints[i].joint) {
                fingers.push(ArmJoint {
                    handle: h,
                    kind: JointKind::Prismatic,
                });
            }
        }

        let stiffness = config.motor_stiffness as f32;
        let damping = config
            .motor_damping
            .unwrap_or(2.0 * config.motor_stiffness.sqrt()) as f32;

        // Rapier's default multibody joint damping (0.1 per angular dof) is off: the motors
        // carry all the damping.
        if let Some(first) = joints.first() {
            if let Some((mb, _)) = world.multibody_joints.get_mut(first.handle) {
                mb.damping_mut().fill(0.0);
            }
        }

        let mut sim = Self {
            world,
            config,
            joints,
            fingers,
            links,
            arm_colliders,
            objects: Vec::new(),
            object_colliders: Vec::new(),
            table_collider: ColliderHandle::invalid(),
            contacts: ContactReport::default(),
            stiffness,
            damping,
            limits: Vec::new(),
            limit_margin: (LIMIT_WATCH_SPEED_PER_S * config.dt_s()) as f32,
            command: Vec::new(),
            command_velocity: Vec::new(),
            substep_target: Vec::new(),
        };
        sim.collect_limits();
        let arm_groups = InteractionGroups::new(
            ARM_GROUP,
            Group::ALL.difference(ARM_GROUP),
            InteractionTestMode::And,
        );
        for &c in &sim.arm_colliders {
            if let Some(collider) = sim.world.colliders.get_mut(c) {
                collider.set_collision_groups(arm_groups);
            }
        }

        // The table.
        let t = &scene.table;
        let table_body = sim
            .world
            .insert_body(RigidBodyBuilder::fixed().translation(Vec3::new(
                t.top_centre_m.x as f32,
                t.top_centre_m.y as f32,
                (t.top_centre_m.z - t.size_m[2] / 2.0) as f32,
            )));
        sim.table_collider = sim.world.insert_collider(
            ColliderBuilder::cuboid(
                (t.size_m[0] / 2.0) as f32,
                (t.size_m[1] / 2.0) as f32,
                (t.size_m[2] / 2.0) as f32,
            )
            .friction(config.friction as f32),
            Some(table_body),
        );

        // The objects, resting on it.
        for (i, o) in scene.objects.iter().enumerate() {
            let body = sim
                .world
                .insert_body(RigidBodyBuilder::dynamic().pose(pose_to_glam(&o.pose)));
            let builder = match o.shape {
                // Rapier's cylinders stand along y; ours along z.
                Shape::Cylinder { radius_m, height_m } => {
                    ColliderBuilder::cylinder((height_m / 2.0) as f32, radius_m as f32)
                        .rotation(Vec3::new(std::f32::consts::FRAC_PI_2, 0.0, 0.0))
                }
                Shape::Sphere { radius_m } => ColliderBuilder::ball(radius_m as f32),
                Shape::Box { size_m } => ColliderBuilder::cuboid(
                    (size_m[0] / 2.0) as f32,
                    (size_m[1] / 2.0) as f32,
                    (size_m[2] / 2.0) as f32,
                ),
            };
            let collider = sim.world.insert_collider(
                builder
                    .mass(o.mass_kg as f32)
                    .friction(config.friction as f32),
                Some(body),
            );
            sim.objects.push(ObjectBody {
                body,
                start: o.pose.translation,
            });
            sim.object_colliders.push((collider, i));
        }

        sim.set_joint_positions(&scene.arm.home_q)?;
        let open = vec![config.jaw_opening_m; sim.fingers.len()];
        sim.set_finger_targets(&open);
        Ok(sim)
    }

    /// The settings.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Teleports the arm to joint positions `q` at rest, motors aimed there (and the fingers to
    /// their open preshape).
    pub fn set_joint_positions(&mut self, q: &[f64]) -> Result<(), SimError> {
        if q.len() != self.joints.len() {
            return Err(SimError::JointCount {
                expected: self.joints.len(),
                got: q.len(),
            });
        }
        let Some(first) = self.joints.first().copied() else {
            return Ok(());
        };
        let open = self.config.jaw_opening_m;
        let set = &mut self.world.multibody_joints;
        // Displacement of each dof from where it is to where it should be.
        let mut updates = Vec::new();
        let targets = self
            .joints
            .iter()
            .zip(q.iter().copied())
            .chain(self.fingers.iter().map(|f| (f, open)));
        for (j, target) in targets {
            if let Some(link) = set.get(j.handle).and_then(|(mb, id)| mb.link(id)) {
                let current = link.joint.coords()[axis_of(j.kind) as usize];
                updates.push((link.assembly_id(), target as f32 - current));
            }
        }
        if let Some((mb, _)) = set.get_mut(first.handle) {
            let mut disp = vec![0.0f32; mb.ndofs()];
            for (i, d) in updates {
                if let Some(slot) = disp.get_mut(i) {
                    *slot = d;
                }
            }
            mb.apply_displacements(&disp);
            mb.generalized_velocity_mut().fill(0.0);
            mb.forward_kinematics(&self.world.bodies, true);
            mb.update_rigid_bodies(&mut self.world.bodies, false);
        }
        let zero = vec![0.0; q.len()];
        self.set_joint_targets(q, &zero)?;
        self.command.clear();
        self.command.extend_from_slice(q);
        let open = vec![open; self.fingers.len()];
        self.set_finger_targets(&open);
        Ok(())
    }

    /// Advances the arm from the last joint command (the home pose, or what
    /// [`SimWorld::set_joint_positions`] or the last call set) to `q_target` over one control
    /// interval of `interval_s`: the motors follow the command interpolated linearly over the
    /// interval's physics steps, with its rate as feed-forward velocity. Contacts are read at
    /// the interval's last step and returned.
    pub fn advance(
        &mut self,
        q_target: &[f64],
        interval_s: f64,
    ) -> Result<&ContactReport, SimError> {
        if q_target.len() != self.joints.len() {
            return Err(SimError::JointCount {
                expected: self.joints.len(),
                got: q_target.len(),
            });
        }
        let substeps = ((interval_s * self.config.physics_rate_hz).round() as usize).max(1);
        let mut qd = std::mem::take(&mut self.command_velocity);
        let mut step_target = std::mem::take(&mut self.substep_target);
        qd.clear();
        qd.extend(
            q_target
                .iter()
                .zip(&self.command)
                .map(|(t, c)| (t - c) / interval_s),
        );
        step_target.resize(q_target.len(), 0.0);
        for s in 1..=substeps {
            let f = s as f64 / substeps as f64;
            for ((st, t), c) in step_target.iter_mut().zip(q_target).zip(&self.command) {
                *st = c + (t - c) * f;
            }
            // The lengths were checked above: this cannot fail.
            self.set_joint_targets(&step_target, &qd)?;
            if s < substeps {
                self.step_without_contacts();
            } else {
                self.step();
            }
        }
        self.command_velocity = qd;
        self.substep_target = step_target;
        self.command.clear();
        self.command.extend_from_slice(q_target);
        Ok(&self.contacts)
    }

    /// Aims the arm's joint motors at positions `q` (rad) with feed-forward velocities `qdot`
    /// (rad/s), for the next steps.
    pub fn set_joint_targets(&mut self, q: &[f64], qdot: &[f64]) -> Result<(), SimError> {
        if q.len() != self.joints.len() || qdot.len() != self.joints.len() {
            return Err(SimError::JointCount {
                expected: self.joints.len(),
                got: q.len().min(qdot.len()),
            });
        }
        for (j, (qi, vi)) in self.joints.iter().zip(q.iter().zip(qdot)) {
            if let Some((mb, link_id)) = self.world.multibody_joints.get_mut(j.handle) {
                if let Some(link) = mb.link_mut(link_id) {
                    let axis = axis_of(j.kind);
                    link.joint
                        .data
                        .set_motor_model(axis, MotorModel::AccelerationBased);
                    link.joint.data.set_motor(
                        axis,
                        *qi as f32,
                        *vi as f32,
                        self.stiffness,
                        self.damping,
                    );
                }
            }
        }
        Ok(())
    }

    /// Aims the finger motors at openings (m from the centre line).
    pub fn set_finger_targets(&mut self, opening_m: &[f64]) {
        for (f, o) in self.fingers.iter().zip(opening_m) {
            if let Some((mb, link_id)) = self.world.multibody_joints.get_mut(f.handle) {
                if let Some(link) = mb.link_mut(link_id) {
                    link.joint
                        .data
                        .set_motor_model(JointAxis::LinX, MotorModel::AccelerationBased);
                    link.joint.data.set_motor(
                        JointAxis::LinX,
                        *o as f32,
                        0.0,
                        self.stiffness,
                        self.damping,
                    );
                }
            }
        }
    }

    /// One physics step; the contacts it found are in [`SimWorld::contacts`].
    pub fn step(&mut self) {
        self.watch_limits();
        self.world.step();
        self.update_contacts();
    }

    /// One physics step without reading its contacts ([`SimWorld::contacts`] keeps the last
    /// read ones): for the steps of a control interval before its last.
    pub fn step_without_contacts(&mut self) {
        self.watch_limits();
        self.world.step();
    }

    /// Takes every limited joint's limits into [`WatchedLimit`]s, all off.
    fn collect_limits(&mut self) {
        let joints = self.joints.iter().chain(&self.fingers);
        for j in joints {
            let axis = axis_of(j.kind);
            let Some((mb, id)) = self.world.multibody_joints.get_mut(j.handle) else {
                continue;
            };
            let Some(link) = mb.link_mut(id) else {
                continue;
            };
            let data = &mut link.joint.data;
            if let Some(l) = data.limits(axis) {
                let limits = [l.min, l.max];
                data.limit_axes.remove(axis.into());
                self.limits.push(WatchedLimit {
                    handle: j.handle,
                    axis,
                    limits,
                    on: false,
                });
            }
        }
    }

    /// Hands each joint limit to the solver for the next step if the joint could come near it
    /// in that step, and takes it away otherwise.
    fn watch_limits(&mut self) {
        let margin = self.limit_margin;
        let dt = self.config.dt_s() as f32;
        for w in &mut self.limits {
            let Some((mb, id)) = self.world.multibody_joints.get_mut(w.handle) else {
                continue;
            };
            let Some(link) = mb.link(id) else {
                continue;
            };
            let i = w.axis as usize;
            let q = link.joint.coords()[i];
            let v = mb.joint_velocity(link).get(0).copied().unwrap_or(0.0);
            let motor = &link.joint.data.motors[i];
            let inside = |x: f32| x > w.limits[0] + margin && x < w.limits[1] - margin;
            let slow = (v.abs() + motor.target_vel.abs()) * dt < margin;
            let near = !(inside(q) && inside(motor.target_pos) && slow);
            if near == w.on {
                continue;
            }
            let Some(link) = mb.link_mut(id) else {
                continue;
            };
            w.on = near;
            if near {
                link.joint.data.set_limits(w.axis, w.limits);
            } else {
                link.joint.data.limit_axes.remove(w.axis.into());
            }
        }
    }

    fn update_contacts(&mut self) {
        let mut report = ContactReport::default();
        for pair in self.world.narrow_phase.contact_pairs() {
            // Rapier keeps speculative contact points a little apart (within its prediction
            // distance, which grows with speed); only points within TOUCH_DISTANCE_M count.
            let touching = pair.has_any_active_contact()
                && pair
                    .manifolds()
                    .iter()
                    .any(|m| m.points.iter().any(|p| p.dist <= TOUCH_DISTANCE_M));
            if !touching {
                continue;
            }
            let (a, b) = (pair.collider1, pair.collider2);
            let arm_a = self.arm_colliders.contains(&a);
            let arm_b = self.arm_colliders.contains(&b);
            if arm_a == arm_b {
                continue;
            }
            let other = if arm_a { b } else { a };
            if other == self.table_collider {
                report.arm_table = true;
            } else if let Some(&(_, i)) = self.object_colliders.iter().find(|(c, _)| *c == other) {
                report.arm_object = true;
                if !report.objects_touched.contains(&i) {
                    report.objects_touched.push(i);
                }
            }
        }
        report.objects_touched.sort_unstable();
        self.contacts = report;
    }

    /// The contacts of the last step.
    pub fn contacts(&self) -> &ContactReport {
        &self.contacts
    }

    /// The arm's measured joint positions (rad or m), in chain order.
    pub fn joint_positions(&self) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| {
                self.world
                    .multibody_joints
                    .get(j.handle)
                    .and_then(|(mb, id)| mb.link(id))
                    .map_or(f64::NAN, |link| {
                        link.joint.coords()[axis_of(j.kind) as usize] as f64
                    })
            })
            .collect()
    }

    /// The arm's measured joint velocities, in chain order.
    pub fn joint_velocities(&self) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| {
                self.world
                    .multibody_joints
                    .get(j.handle)
                    .and_then(|(mb, id)| mb.link(id).map(|l| mb.joint_velocity(l)))
                    .and_then(|v| v.get(0).copied())
                    .map_or(f64::NAN, |v| v as f64)
            })
            .collect()
    }

    /// The world pose of every loaded link, by URDF link name.
    pub fn link_poses(&self) -> Vec<(String, Pose)> {
        self.links
            .iter()
            .filter_map(|(n, h)| {
                self.world
                    .bodies
                    .get(*h)
                    .map(|b| (n.clone(), pose_from_glam(b.position())))
            })
            .collect()
    }

    /// Each object's world pose.
    pub fn object_poses(&self) -> Vec<Pose> {
        self.objects
            .iter()
            .map(|o| {
                self.world
                    .bodies
                    .get(o.body)
                    .map_or(Pose::identity(), |b| pose_from_glam(b.position()))
            })
            .collect()
    }

    /// How far each object has moved from where it started, m.
    pub fn object_displacements_m(&self) -> Vec<f64> {
        self.object_poses()
            .iter()
            .zip(&self.objects)
            .map(|(p, o)| (p.translation - o.start).norm())
            .collect()
    }

    /// Kinetic energy of the arm's links and the objects, J.
    pub fn kinetic_energy_j(&self) -> f64 {
        self.world
            .bodies
            .iter()
            .filter(|(_, b)| b.is_dynamic())
            .map(|(_, b)| {
                let m = b.mass() as f64;
                let v = vec_from_glam(b.linvel());
                let w = vec_from_glam(b.angvel());
                0.5 * m * v.norm_squared() + 0.5 * (w.norm_squared() * principal_inertia_mean(b))
            })
            .sum()
    }

    /// Whether the arm (links and gripper) at its current pose intersects the table or an
    /// object, by exact shape queries; returns what it touches.
    pub fn arm_intersections(&self) -> ContactReport {
        let mut report = ContactReport::default();
        let colliders = &self.world.colliders;
        let bodies = &self.world.bodies;
        let world_pose = |h: ColliderHandle| -> Option<(rapier3d::math::Pose, &dyn rapier3d::parry::shape::Shape)> {
            let c = colliders.get(h)?;
            let parent = c.parent().and_then(|p| bodies.get(p))?;
            let local = c.position_wrt_parent().copied().unwrap_or(rapier3d::math::Pose::IDENTITY);
            Some((*parent.position() * local, c.shape()))
        };
        let table = world_pose(self.table_collider);
        for &arm in &self.arm_colliders {
            let Some((pa, sa)) = world_pose(arm) else {
                continue;
            };
            if let Some((pt, st)) = table {
                if rapier3d::parry::query::intersection_test(&pa, sa, &pt, st)
                    .is_ok_and(|r| r.intersecting)
                {
                    report.arm_table = true;
                }
            }
            for &(oc, i) in &self.object_colliders {
                let Some((po, so)) = world_pose(oc) else {
                    continue;
                };
                if rapier3d::parry::query::intersection_test(&pa, sa, &po, so)
                    .is_ok_and(|r| r.intersecting)
                {
                    report.arm_object = true;
                    if !report.objects_touched.contains(&i) {
                        report.objects_touched.push(i);
                    }
                }
            }
        }
        report.objects_touched.sort_unstable();
        report
    }
}

fn principal_inertia_mean(b: &RigidBody) -> f64 {
    let i = b.mass_properties().local_mprops.principal_inertia();
    ((i.x + i.y + i.z) / 3.0) as f64
}

/// The jaws hold their preshape opening: every movable joint off the arm's chain (the fingers)
/// becomes rigid at `opening`, and its link's shapes and mass join the parent link, so the
/// multibody has only the arm's links and degrees of freedom.
fn hold_fingers_open(urdf: &mut urdf_rs::Robot, chain: &Chain, opening: f64) {
    let mut merged = Vec::new();
    for j in &urdf.joints {
        let on_chain = chain.joints.iter().any(|c| c.name == j.name);
        if on_chain || !matches!(j.joint_type, urdf_rs::JointType::Prismatic) {
            continue;
        }
        let axis = Vector3::from(*j.axis.xyz);
        let Some(axis) = axis.try_normalize(1e-12) else {
            continue;
        };
        let origin = Pose::from_xyz_rpy(*j.origin.xyz, *j.origin.rpy)
            .compose(&Pose::from_translation(axis * opening));
        merged.push((
            j.name.clone(),
            j.parent.link.clone(),
            j.child.link.clone(),
            origin,
        ));
    }
    for (joint, parent, child, origin) in merged {
        let Some(ci) = urdf.links.iter().position(|l| l.name == child) else {
            continue;
        };
        // Only a leaf can be folded into its parent.
        if urdf.joints.iter().any(|j| j.parent.link == child) {
            continue;
        }
        let child_link = urdf.links.remove(ci);
        let Some(p) = urdf.links.iter_mut().find(|l| l.name == parent) else {
            continue;
        };
        for mut c in child_link.collision {
            let pose = origin.compose(&Pose::from_xyz_rpy(*c.origin.xyz, *c.origin.rpy));
            let (roll, pitch, yaw) = pose.rotation.euler_angles();
            c.origin.xyz = urdf_rs::Vec3(pose.translation.into());
            c.origin.rpy = urdf_rs::Vec3([roll, pitch, yaw]);
            p.collision.push(c);
        }
        // The finger's mass joins the parent at the parent's centre of mass (fingers are a few
        // per cent of the last link; their inertia about it is neglected).
        p.inertial.mass.value += child_link.inertial.mass.value;
        urdf.joints.retain(|j| j.name != joint);
    }
}

fn robot_joint_index(urdf: &urdf_rs::Robot, name: &str) -> usize {
    urdf.joints.iter().position(|j| j.name == name).unwrap_or(0)
}
