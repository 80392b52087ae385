//! Objects' outlines seen along an axis: the convex hull of a shape projected onto a plane.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::Shape;

/// The 2-D outline of an object seen along the missing axis of `(a, b)`: the convex hull of
/// its points projected onto axes `a` and `b`.
pub(crate) fn silhouette(
    shape: &Shape,
    position: [f64; 3],
    quaternion_xyzw: [f64; 4],
    (a, b): (usize, usize),
) -> Vec<(f64, f64)> {
    let [qx, qy, qz, qw] = quaternion_xyzw;
    let q = UnitQuaternion::from_quaternion(Quaternion::new(qw, qx, qy, qz));
    let p = Vector3::from(position);
    let mut pts: Vec<Vector3<f64>> = Vec::new();
    let ring = |r: f64, z: f64, out: &mut Vec<Vector3<f64>>| {
        for k in 0..48 {
            let phi = k as f64 / 48.0 * std::f64::consts::TAU;
            out.push(Vector3::new(r * phi.cos(), r * phi.sin(), z));
        }
    };
    match *shape {
        Shape::Cylinder { radius_m, height_m } => {
            ring(radius_m, -height_m / 2.0, &mut pts);
            ring(radius_m, height_m / 2.0, &mut pts);
        }
        Shape::Sphere { radius_m } => {
            // A sphere's outline is a circle whatever its orientation.
            let mut out = Vec::new();
            for k in 0..64 {
                let phi = k as f64 / 64.0 * std::f64::consts::TAU;
                out.push((
                    position[a] + radius_m * phi.cos(),
                    position[b] + radius_m * phi.sin(),
                ));
            }
            return out;
        }
        Shape::Box { size_m } => {
            for i in 0..8 {
                let s = |bit: usize, k: usize| {
                    if i & bit == 0 {
                        -size_m[k] / 2.0
                    } else {
                        size_m[k] / 2.0
                    }
                };
                pts.push(Vector3::new(s(1, 0), s(2, 1), s(4, 2)));
            }
        }
    }
    let projected: Vec<(f64, f64)> = pts
        .iter()
        .map(|v| {
            let w = p + q * v;
            (w[a], w[b])
        })
        .collect();
    convex_hull(projected)
}

/// The convex hull of `pts` in counter-clockwise order (Andrew's monotone chain).
pub(crate) fn convex_hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.retain(|p| p.0.is_finite() && p.1.is_finite());
    pts.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * pts.len());
    for &p in &pts {
        while hull.len() >= 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    let lower = hull.len() + 1;
    for &p in pts.iter().rev().skip(1) {
        while hull.len() >= lower && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    // The chain ends where it began.
    hull.pop();
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rotated_box_seen_from_above_is_its_rotated_rectangle() {
        // A 0.2 x 0.1 box turned 90 degrees about z: 0.1 wide in x, 0.2 in y.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let outline = silhouette(
            &Shape::Box {
                size_m: [0.2, 0.1, 0.05],
            },
            [1.0, 2.0, 0.0],
            [0.0, 0.0, h, h],
            (0, 1),
        );
        assert_eq!(outline.len(), 4);
        let xs: Vec<f64> = outline.iter().map(|p| p.0).collect();
        let ys: Vec<f64> = outline.iter().map(|p| p.1).collect();
        let span = |v: &[f64]| {
            v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                - v.iter().cloned().fold(f64::INFINITY, f64::min)
        };
        assert!((span(&xs) - 0.1).abs() < 1e-12);
        assert!((span(&ys) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn an_upright_cylinder_from_the_side_is_a_rectangle() {
        let outline = silhouette(
            &Shape::Cylinder {
                radius_m: 0.03,
                height_m: 0.1,
            },
            [0.0, 0.0, 0.5],
            [0.0, 0.0, 0.0, 1.0],
            (0, 2),
        );
        assert_eq!(outline.len(), 4, "{outline:?}");
        let zs: Vec<f64> = outline.iter().map(|p| p.1).collect();
        assert!(zs
            .iter()
            .all(|z| (z - 0.45).abs() < 1e-12 || (z - 0.55).abs() < 1e-12));
    }
}
