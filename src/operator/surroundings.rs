//! What a person at the master sees of the remote workspace besides the tool and the target: the
//! table's top and the objects on it, each as the upright cylinder that bounds it, in the arm's
//! base frame. The synthetic operator keeps its tool clear of them.

use nalgebra::Vector3;

use crate::kinematics::Pose;
use crate::scene::{Scene, Shape};

/// One object as the operator sees it: the upright cylinder that bounds it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeenObject {
    /// The object's centre, arm base frame, m.
    pub centre_m: Vector3<f64>,
    /// Radius of the bounding cylinder, m.
    pub radius_m: f64,
    /// Half its height, m.
    pub half_height_m: f64,
}

/// The table's top and the objects, in the arm's base frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Surroundings {
    /// The world's up direction, arm base frame (unit).
    pub up: Vector3<f64>,
    /// Height of the table's top along `up`, measured from the base frame's origin, m.
    pub table_top_m: f64,
    /// The objects, in the scene's order.
    pub objects: Vec<SeenObject>,
    /// The object the target grasp belongs to, if any.
    pub target_object: Option<usize>,
    mount: Pose,
}

impl Surroundings {
    /// What the operator sees of `scene` at its start, reaching for a grasp of `target_object`.
    pub fn of_scene(scene: &Scene, target_object: Option<usize>) -> Self {
        let mount = scene.arm.mount;
        let up = mount.rotation.inverse() * Vector3::z();
        let top_world = scene.table.top_centre_m;
        let table_top_m = up.dot(&to_base(&mount, &top_world));
        let objects = scene
            .objects
            .iter()
            .map(|o| {
                let (radius_m, half_height_m) = match o.shape {
                    Shape::Cylinder { radius_m, height_m } => (radius_m, 0.5 * height_m),
                    Shape::Sphere { radius_m } => (radius_m, radius_m),
                    Shape::Box { size_m } => (0.5 * size_m[0].hypot(size_m[1]), 0.5 * size_m[2]),
                };
                SeenObject {
                    centre_m: to_base(&mount, &o.pose.translation),
                    radius_m,
                    half_height_m,
                }
            })
            .collect();
        Self {
            up,
            table_top_m,
            objects,
            target_object,
            mount,
        }
    }

    /// Moves the objects to where they now stand (`now_world`: their world poses, in order).
    pub fn update(&mut self, now_world: &[Pose]) {
        for (o, p) in self.objects.iter_mut().zip(now_world) {
            o.centre_m = to_base(&self.mount, &p.translation);
        }
    }

    /// Height of `p` (arm base frame) along `up`, m.
    pub fn height_m(&self, p: &Vector3<f64>) -> f64 {
        self.up.dot(p)
    }

    /// The objects other than the target's whose bounding cylinder, grown by `clearance_m`,
    /// the straight segment from `a` to `b` passes through; `spare` points (the target's
    /// approach point and the target itself) exempt any object whose grown cylinder holds them.
    pub fn blocking(
        &self,
        a: &Vector3<f64>,
        b: &Vector3<f64>,
        clearance_m: f64,
        spare: &[Vector3<f64>],
    ) -> Vec<usize> {
        let mut hit = Vec::new();
        for (i, o) in self.objects.iter().enumerate() {
            if Some(i) == self.target_object {
                continue;
            }
            if spare.iter().any(|p| self.inside(o, p, clearance_m)) {
                continue;
            }
            let steps = 24;
            if (0..=steps).any(|k| {
                let s = k as f64 / steps as f64;
                self.inside(o, &(a + (b - a) * s), clearance_m)
            }) {
                hit.push(i);
            }
        }
        hit
    }

    /// The first object other than the target's whose bounding cylinder, grown by
    /// `clearance_m`, holds `p`.
    pub fn near(&self, p: &Vector3<f64>, clearance_m: f64) -> Option<usize> {
        self.objects
            .iter()
            .enumerate()
            .filter(|(i, _)| Some(*i) != self.target_object)
            .find(|(_, o)| self.inside(o, p, clearance_m))
            .map(|(i, _)| i)
    }

    /// The height along `up` that clears every object in `objects` by `clearance_m`, m.
    pub fn clear_height_m(&self, objects: &[usize], clearance_m: f64) -> f64 {
        objects
            .iter()
            .filter_map(|&i| self.objects.get(i))
            .map(|o| self.height_m(&o.centre_m) + o.half_height_m + clearance_m)
            .fold(self.table_top_m + clearance_m, f64::max)
    }

    fn inside(&self, o: &SeenObject, p: &Vector3<f64>, clearance_m: f64) -> bool {
        let d = p - o.centre_m;
        let h = self.up.dot(&d);
        let lateral = (d - self.up * h).norm();
        lateral <= o.radius_m + clearance_m
            && h <= o.half_height_m + clearance_m
            && h >= -o.half_height_m - clearance_m
    }
}

/// A world point in the arm's base frame, whose pose in the world is `mount`.
fn to_base(mount: &Pose, p: &Vector3<f64>) -> Vector3<f64> {
    mount.rotation.inverse() * (p - mount.translation)
}
