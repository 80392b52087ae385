//! Objects' footprints on the table (they rest on it, so a horizontal overlap is a collision).

use nalgebra::{Rotation2, Vector2};

/// A shape's outline seen from above.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Footprint {
    /// A disc (cylinder, sphere).
    Disc {
        /// Centre, m.
        centre: Vector2<f64>,
        /// Radius, m.
        radius: f64,
    },
    /// A rectangle turned by `yaw` (box).
    Rect {
        /// Centre, m.
        centre: Vector2<f64>,
        /// Half sizes along its own axes, m.
        half: Vector2<f64>,
        /// Turn about the vertical, rad.
        yaw: f64,
    },
}

impl Footprint {
    fn corners(&self) -> Vec<Vector2<f64>> {
        match *self {
            Footprint::Disc { .. } => Vec::new(),
            Footprint::Rect { centre, half, yaw } => {
                let r = Rotation2::new(yaw);
                [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
                    .iter()
                    .map(|(sx, sy)| centre + r * Vector2::new(sx * half.x, sy * half.y))
                    .collect()
            }
        }
    }

    /// Whether the footprint lies inside the axis-aligned rectangle `[lo, hi]`.
    pub fn inside(&self, lo: Vector2<f64>, hi: Vector2<f64>) -> bool {
        match *self {
            Footprint::Disc { centre, radius } => {
                centre.x - radius >= lo.x
                    && centre.x + radius <= hi.x
                    && centre.y - radius >= lo.y
                    && centre.y + radius <= hi.y
            }
            Footprint::Rect { .. } => self
                .corners()
                .iter()
                .all(|c| c.x >= lo.x && c.x <= hi.x && c.y >= lo.y && c.y <= hi.y),
        }
    }

    /// Whether two footprints overlap (touching counts).
    pub fn overlaps(&self, other: &Footprint) -> bool {
        match (*self, *other) {
            (
                Footprint::Disc {
                    centre: a,
                    radius: ra,
                },
                Footprint::Disc {
                    centre: b,
                    radius: rb,
                },
            ) => (a - b).norm() <= ra + rb,
            (Footprint::Disc { centre, radius }, rect @ Footprint::Rect { .. })
            | (rect @ Footprint::Rect { .. }, Footprint::Disc { centre, radius }) => {
                rect.distance_to_point(&centre) <= radius
            }
            (a @ Footprint::Rect { .. }, b @ Footprint::Rect { .. }) => rects_overlap(&a, &b),
        }
    }

    fn distance_to_point(&self, p: &Vector2<f64>) -> f64 {
        match *self {
            Footprint::Disc { centre, radius } => ((p - centre).norm() - radius).max(0.0),
            Footprint::Rect { centre, half, yaw } => {
                let local = Rotation2::new(-yaw) * (p - centre);
                let d = Vector2::new(
                    (local.x.abs() - half.x).max(0.0),
                    (local.y.abs() - half.y).max(0.0),
                );
                d.norm()
            }
        }
    }
}

/// Separating-axis test of two rectangles.
fn rects_overlap(a: &Footprint, b: &Footprint) -> bool {
    let (ca, cb) = (a.corners(), b.corners());
    let axes = |f: &Footprint| match *f {
        Footprint::Rect { yaw, .. } => {
            let r = Rotation2::new(yaw);
            vec![r * Vector2::x(), r * Vector2::y()]
        }
        Footprint::Disc { .. } => Vec::new(),
    };
    for axis in axes(a).into_iter().chain(axes(b)) {
        let project = |cs: &[Vector2<f64>]| {
            cs.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
                    let d = c.dot(&axis);
                    (lo.min(d), hi.max(d))
                })
        };
        let (a_lo, a_hi) = project(&ca);
        let (b_lo, b_hi) = project(&cb);
        if a_hi < b_lo || b_hi < a_lo {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn discs_and_rects() {
        let d = |x: f64, y: f64, r: f64| Footprint::Disc {
            centre: Vector2::new(x, y),
            radius: r,
        };
        let r = |x: f64, y: f64, hx: f64, hy: f64, yaw: f64| Footprint::Rect {
            centre: Vector2::new(x, y),
            half: Vector2::new(hx, hy),
            yaw,
        };
        assert!(d(0.0, 0.0, 1.0).overlaps(&d(1.9, 0.0, 1.0)));
        assert!(!d(0.0, 0.0, 1.0).overlaps(&d(2.1, 0.0, 1.0)));
        assert!(r(0.0, 0.0, 1.0, 1.0, 0.0).overlaps(&d(1.5, 0.0, 0.6)));
        assert!(!r(0.0, 0.0, 1.0, 1.0, 0.0).overlaps(&d(1.5, 1.5, 0.6)));
        // Turned 45 degrees, the corner reaches sqrt(2).
        assert!(r(0.0, 0.0, 1.0, 1.0, std::f64::consts::FRAC_PI_4)
            .overlaps(&r(2.3, 0.0, 1.0, 1.0, 0.0)));
        assert!(!r(0.0, 0.0, 1.0, 1.0, 0.0).overlaps(&r(2.3, 0.0, 1.0, 1.0, 0.0)));
        let (lo, hi) = (Vector2::new(-2.0, -2.0), Vector2::new(2.0, 2.0));
        assert!(r(0.0, 0.0, 1.0, 1.0, 0.3).inside(lo, hi));
        assert!(!r(1.5, 0.0, 1.0, 1.0, 0.0).inside(lo, hi));
        assert!(!d(1.5, 0.0, 0.6).inside(lo, hi));
    }
}
