//! Narrow phase: exact overlap of spheres with spheres and walls.

use ballast_core::Vec3;
use serde::{Deserialize, Serialize};

/// An overlap: `depth_m > 0` means the two surfaces interpenetrate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overlap {
    /// Interpenetration depth δ, m.
    pub depth_m: f64,
    /// Unit normal from the first object to the second.
    pub normal: Vec3,
    /// Contact point (middle of the overlap along the normal), m.
    pub point_m: Vec3,
}

/// Sphere–sphere overlap, `None` when the surfaces are apart. The contact point is
/// `x1 + (r1 − δ/2)·n` (PFC3D convention).
#[inline]
pub fn sphere_sphere(x1: Vec3, r1: f64, x2: Vec3, r2: f64) -> Option<Overlap> {
    let d = x2 - x1;
    let dist2 = d.norm_squared();
    let rsum = r1 + r2;
    if dist2 >= rsum * rsum {
        return None;
    }
    let dist = dist2.sqrt();
    // Coincident centres have no defined normal; +z keeps the pair separable.
    let normal = if dist > 0.0 { d / dist } else { Vec3::z() };
    let depth = rsum - dist;
    Some(Overlap {
        depth_m: depth,
        normal,
        point_m: x1 + normal * (r1 - 0.5 * depth),
    })
}

/// [`sphere_sphere`] for two pairs known to overlap, lane by lane the same operations (so
/// the same bits): overlap depths, unit normals and contact points.
#[inline(always)]
pub fn sphere_sphere_x2(
    x1: crate::lanes::V2,
    r1: crate::lanes::F2,
    x2: crate::lanes::V2,
    r2: crate::lanes::F2,
) -> (crate::lanes::F2, crate::lanes::V2, crate::lanes::V2) {
    use crate::lanes::{F2, V2};
    let d = x2 - x1;
    let rsum = r1 + r2;
    let dist = d.norm_squared().sqrt();
    let normal = V2::select(
        dist.gt(F2::splat(0.0)),
        d.unscale(dist),
        V2::splat(Vec3::z()),
    );
    let depth = rsum - dist;
    let point = x1 + normal.scale(r1 - F2::splat(0.5) * depth);
    (depth, normal, point)
}

/// Wall geometry in the world.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum WallGeometry {
    /// Infinite plane through `point` with unit `normal` pointing to the bodies' side.
    Plane {
        /// A point of the plane, m.
        point: Vec3,
        /// Unit normal toward the bodies.
        normal: Vec3,
    },
    /// Finite rectangle: centre, unit normal, unit in-plane axis `u`, half extents along `u`
    /// and `normal × u`. Two-sided (a thin plate) unless `one_sided`.
    Rectangle {
        /// Centre, m.
        center: Vec3,
        /// Unit normal toward the bodies.
        normal: Vec3,
        /// Unit in-plane axis.
        u: Vec3,
        /// Half extents along `u` and `normal × u`, m.
        half_extents: [f64; 2],
        /// The face of a solid behind it (a box wall): a sphere pressed until its centre is
        /// behind the face, within the extents, is still pushed back to the front, with
        /// depth r − s (s < 0 its centre's height above the face), instead of out through the
        /// back as from a thin plate. Soft fines under ballast are pressed that far.
        #[serde(default)]
        one_sided: bool,
    },
}

impl WallGeometry {
    /// Move the wall by `d`.
    pub fn translate(&mut self, d: Vec3) {
        match self {
            WallGeometry::Plane { point, .. } => *point += d,
            WallGeometry::Rectangle { center, .. } => *center += d,
        }
    }

    /// Reference point (plane point or rectangle centre).
    pub fn point(&self) -> Vec3 {
        match self {
            WallGeometry::Plane { point, .. } => *point,
            WallGeometry::Rectangle { center, .. } => *center,
        }
    }

    /// Unit normal toward the bodies.
    pub fn normal(&self) -> Vec3 {
        match self {
            WallGeometry::Plane { normal, .. } | WallGeometry::Rectangle { normal, .. } => *normal,
        }
    }

    /// Distance from the sphere surface to the wall (negative = overlap), for candidate lists.
    #[inline]
    pub fn gap(&self, x: Vec3, r: f64) -> f64 {
        match *self {
            WallGeometry::Plane { point, normal } => (x - point).dot(&normal) - r,
            WallGeometry::Rectangle { .. } => (x - self.closest_point(x)).norm() - r,
        }
    }

    fn closest_point(&self, x: Vec3) -> Vec3 {
        match *self {
            WallGeometry::Plane { point, normal } => x - normal * (x - point).dot(&normal),
            WallGeometry::Rectangle {
                center,
                normal,
                u,
                half_extents,
                ..
            } => {
                let v = normal.cross(&u);
                let d = x - center;
                let s = d.dot(&u).clamp(-half_extents[0], half_extents[0]);
                let t = d.dot(&v).clamp(-half_extents[1], half_extents[1]);
                center + u * s + v * t
            }
        }
    }

    /// Sphere–wall overlap; the normal points from the sphere to the wall.
    #[inline]
    pub fn overlap(&self, x: Vec3, r: f64) -> Option<Overlap> {
        let (depth, normal) = match *self {
            WallGeometry::Plane { point, normal } => (r - (x - point).dot(&normal), -normal),
            WallGeometry::Rectangle {
                normal: wn,
                center,
                u,
                half_extents,
                one_sided,
            } => {
                // Farther from the plate's plane than r: apart, whatever the closest point (most
                // candidates of a box end here, without the clamped projection).
                let height = (x - center).dot(&wn);
                if height.abs() >= r {
                    return None;
                }
                if one_sided && height < 0.0 {
                    let d = x - center;
                    let within = d.dot(&u).abs() <= half_extents[0]
                        && d.dot(&wn.cross(&u)).abs() <= half_extents[1];
                    if within {
                        return Some(Overlap {
                            depth_m: r - height,
                            normal: -wn,
                            point_m: x - wn * (0.5 * (r + height)),
                        });
                    }
                }
                let q = self.closest_point(x);
                let d = q - x;
                let dist = d.norm();
                if dist >= r {
                    return None;
                }
                // Centre on the plate itself: push along the side the sphere came from.
                let n = if dist > 1e-12 * r { d / dist } else { -wn };
                (r - dist, n)
            }
        };
        if depth <= 0.0 {
            return None;
        }
        Some(Overlap {
            depth_m: depth,
            normal,
            point_m: x + normal * (r - 0.5 * depth),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    proptest::proptest! {
        /// Two overlapping pairs in lanes: the bits of `sphere_sphere` for each, coincident
        /// centres included. The centres are at most 0.0069·√3 = 0.01195 m apart, below the
        /// smallest sum of radii (0.012 m), so every pair overlaps (the range was ±0.01 per
        /// axis, which let a pair 0.0131 m apart through: the saved regression).
        #[test]
        fn two_lanes_give_the_bits_of_sphere_sphere(
            a in proptest::array::uniform3(-1.0f64..1.0),
            d in proptest::array::uniform3(-0.0069f64..0.0069),
            b in proptest::array::uniform3(-1.0f64..1.0),
            r in proptest::array::uniform4(0.006f64..0.02),
            coincident in proptest::bool::ANY,
        ) {
            use crate::lanes::{F2, V2};
            let (x1, y1) = (Vec3::from(a), Vec3::from(b));
            let x2 = x1 + Vec3::from(d);
            let y2 = if coincident { y1 } else { y1 - Vec3::from(d) };
            let (depth, normal, point) = sphere_sphere_x2(
                V2::new(x1, y1),
                F2::new(r[0], r[2]),
                V2::new(x2, y2),
                F2::new(r[1], r[3]),
            );
            let (depth, normal, point) = (depth.lanes(), normal.lanes(), point.lanes());
            for (l, (p, q, ra, rb)) in [(x1, x2, r[0], r[1]), (y1, y2, r[2], r[3])].into_iter().enumerate() {
                let o = sphere_sphere(p, ra, q, rb).expect("the pairs overlap");
                proptest::prop_assert_eq!(depth[l].to_bits(), o.depth_m.to_bits());
                for c in 0..3 {
                    proptest::prop_assert_eq!(normal[l][c].to_bits(), o.normal[c].to_bits());
                    proptest::prop_assert_eq!(point[l][c].to_bits(), o.point_m[c].to_bits());
                }
            }
        }
    }

    #[test]
    fn sphere_pair_geometry() {
        let o = sphere_sphere(Vec3::zeros(), 1.0, Vec3::new(1.5, 0.0, 0.0), 1.0).unwrap();
        assert!((o.depth_m - 0.5).abs() < 1e-15);
        assert_eq!(o.normal, Vec3::x());
        assert!((o.point_m.x - 0.75).abs() < 1e-15);
        assert!(sphere_sphere(Vec3::zeros(), 1.0, Vec3::new(2.0, 0.0, 0.0), 1.0).is_none());
    }

    #[test]
    fn rectangle_edges_and_faces() {
        let w = WallGeometry::Rectangle {
            center: Vec3::zeros(),
            normal: Vec3::z(),
            u: Vec3::x(),
            half_extents: [1.0, 0.5],
            one_sided: false,
        };
        let o = w.overlap(Vec3::new(0.2, 0.1, 0.05), 0.1).unwrap();
        assert!((o.depth_m - 0.05).abs() < 1e-12);
        assert!((o.normal + Vec3::z()).norm() < 1e-12);
        // beyond the edge along u: contact with the edge line
        let o = w.overlap(Vec3::new(1.05, 0.0, 0.0), 0.1).unwrap();
        assert!((o.normal + Vec3::x()).norm() < 1e-12 && (o.depth_m - 0.05).abs() < 1e-12);
        assert!(w.overlap(Vec3::new(1.2, 0.0, 0.0), 0.1).is_none());
        let p = WallGeometry::Plane {
            point: Vec3::zeros(),
            normal: Vec3::z(),
        };
        assert!((p.gap(Vec3::new(5.0, 3.0, 0.3), 0.1) - 0.2).abs() < 1e-12);
    }
}
