//! The scene as a tick leaves it, made once after the physics step and borrowed by every
//! stage that reads it: the objects' world poses, the targets where their objects now stand
//! (arm base frame) and what the operator sees of the objects. A knocked object is seen the
//! same by all of them.

use crate::kinematics::{orientation_error_rad, position_error_m, Pose};
use crate::operator::Surroundings;
use crate::scene::{Scene, Target};

/// The scene after a tick's physics step.
#[derive(Debug, Clone)]
pub struct SceneState {
    objects_world: Vec<Pose>,
    original: Vec<Target>,
    moving: MovingTargets,
    surroundings: Surroundings,
}

impl SceneState {
    /// `scene` as it starts, with its targets `targets` (in order), the person reaching for a
    /// grasp of `target_object`.
    pub fn new(scene: &Scene, targets: &[Target], target_object: Option<usize>) -> Self {
        Self {
            objects_world: scene.objects.iter().map(|o| o.pose).collect(),
            original: targets.to_vec(),
            moving: MovingTargets::new(scene, targets),
            surroundings: Surroundings::of_scene(scene, target_object),
        }
    }

    /// The scene with the objects at `objects_world` (world frame, scene order): the physics
    /// step's result.
    pub fn update(&mut self, objects_world: Vec<Pose>) {
        self.objects_world = objects_world;
        self.moving.update(&self.objects_world, &self.original);
        self.surroundings.update(&self.objects_world);
    }

    /// The object the person now reaches for (a change of mind changes it).
    pub fn set_target_object(&mut self, object: Option<usize>) {
        self.surroundings.target_object = object;
    }

    /// Every object's pose, world frame, in the scene's order.
    pub fn objects_world(&self) -> &[Pose] {
        &self.objects_world
    }

    /// The targets where their objects now stand, arm base frame, in order.
    pub fn targets(&self) -> &[Target] {
        self.moving.targets()
    }

    /// The targets as the scene placed them.
    pub fn original_targets(&self) -> &[Target] {
        &self.original
    }

    /// What the operator sees of the objects.
    pub fn surroundings(&self) -> &Surroundings {
        &self.surroundings
    }
}

/// An object counts as moved once it is this far from where it started, m, ...
const OBJECT_MOVED_M: f64 = 1e-4;
/// ... or turned this far, rad; its grasps then follow it.
const OBJECT_TURNED_RAD: f64 = 1e-3;

/// The scene's targets where their objects now stand: a knocked object takes its grasps with it,
/// so the goal, the operator, the features and the metrics follow the object. An object that has not moved
/// (within [`OBJECT_MOVED_M`] and [`OBJECT_TURNED_RAD`]) keeps its targets' poses exactly.
#[derive(Debug, Clone)]
pub struct MovingTargets {
    targets: Vec<Target>,
    starts_world: Vec<Pose>,
    mount: Pose,
}

impl MovingTargets {
    /// The targets of `scene` (`targets`, in order) where the scene places them.
    pub fn new(scene: &Scene, targets: &[Target]) -> Self {
        Self {
            targets: targets.to_vec(),
            starts_world: scene.objects.iter().map(|o| o.pose).collect(),
            mount: scene.arm.mount,
        }
    }

    /// Moves the targets of every object that moved: `now_world` are the objects' poses in the
    /// world frame; `original` the targets as the scene placed them.
    pub fn update(&mut self, now_world: &[Pose], original: &[Target]) {
        for (object, (start, now)) in self.starts_world.iter().zip(now_world).enumerate() {
            if position_error_m(start, now) <= OBJECT_MOVED_M
                && orientation_error_rad(start, now) <= OBJECT_TURNED_RAD
            {
                continue;
            }
            // The object's motion, expressed in the arm's base frame.
            let motion = self
                .mount
                .inverse()
                .compose(&now.compose(&start.inverse()))
                .compose(&self.mount);
            for (t, o) in self.targets.iter_mut().zip(original) {
                if t.object == object {
                    t.pose_arm = motion.compose(&o.pose_arm);
                }
            }
        }
    }

    /// The targets where their objects now stand, in order.
    pub fn targets(&self) -> &[Target] {
        &self.targets
    }
}
