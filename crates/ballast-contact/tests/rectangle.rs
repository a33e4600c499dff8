//! A finite rectangular wall against a brute-force distance: the overlap exists exactly when
//! the sphere's centre is nearer than its radius to some point of the plate, and then its depth
//! and normal are those of the nearest point.

use ballast_contact::WallGeometry;
use ballast_core::Vec3;
use nalgebra::{Rotation3, Unit};
use proptest::prelude::*;

/// Nearest point of the plate by sampling its surface on a fine grid, then refining around the
/// best sample: independent of `closest_point`'s clamped projection.
fn nearest_by_search(c: Vec3, n: Vec3, u: Vec3, h: [f64; 2], x: Vec3) -> f64 {
    let v = n.cross(&u);
    let dist = |s: f64, t: f64| (c + u * s + v * t - x).norm();
    let (mut best, mut bs, mut bt) = (f64::INFINITY, 0.0, 0.0);
    let m = 40;
    for i in 0..=m {
        for j in 0..=m {
            let s = -h[0] + 2.0 * h[0] * i as f64 / m as f64;
            let t = -h[1] + 2.0 * h[1] * j as f64 / m as f64;
            let d = dist(s, t);
            if d < best {
                (best, bs, bt) = (d, s, t);
            }
        }
    }
    // Coordinate descent with shrinking steps (the distance is convex in (s, t)).
    let mut step = [2.0 * h[0] / m as f64, 2.0 * h[1] / m as f64];
    for _ in 0..200 {
        for (ds, dt) in [
            (step[0], 0.0),
            (-step[0], 0.0),
            (0.0, step[1]),
            (0.0, -step[1]),
        ] {
            let (s, t) = ((bs + ds).clamp(-h[0], h[0]), (bt + dt).clamp(-h[1], h[1]));
            let d = dist(s, t);
            if d < best {
                (best, bs, bt) = (d, s, t);
            }
        }
        step = [0.7 * step[0], 0.7 * step[1]];
    }
    best
}

/// A plate's frame turned by `angle` about `axis`: the rotation, centre, normal and in-plane
/// axis (`None` for an axis too short to turn about).
fn turned_frame(axis: (f64, f64, f64), angle: f64) -> Option<(Rotation3<f64>, Vec3, Vec3, Vec3)> {
    let a = Vec3::new(axis.0, axis.1, axis.2);
    if a.norm() <= 1e-3 {
        return None;
    }
    let rot = Rotation3::from_axis_angle(&Unit::new_normalize(a), angle);
    Some((
        rot,
        Vec3::new(0.1, -0.2, 0.3),
        rot * Vec3::z(),
        rot * Vec3::x(),
    ))
}

proptest! {
    #[test]
    fn rectangle_overlap_matches_the_nearest_point(
        axis in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
        angle in -3.1f64..3.1,
        hx in 0.01f64..0.2,
        hy in 0.01f64..0.2,
        x in (-0.3f64..0.3, -0.3f64..0.3, -0.05f64..0.05),
        r in 0.002f64..0.05,
    ) {
        let Some((rot, c, n, u)) = turned_frame(axis, angle) else { return Ok(()); };
        let wall = WallGeometry::Rectangle { center: c, normal: n, u, half_extents: [hx, hy], one_sided: false };
        let xw = c + rot * Vec3::new(x.0, x.1, x.2);
        let d = nearest_by_search(c, n, u, [hx, hy], xw);
        // 1e-9 m: the search's own resolution after 200 refinements.
        let tol = 1e-9;
        match wall.overlap(xw, r) {
            Some(ov) => {
                prop_assert!(d < r + tol, "overlap reported at distance {d} > r {r}");
                prop_assert!((ov.depth_m - (r - d)).abs() < tol, "depth {} vs {}", ov.depth_m, r - d);
                prop_assert!((ov.normal.norm() - 1.0).abs() < 1e-12);
            }
            None => prop_assert!(d > r - tol, "no overlap at distance {d} < r {r}"),
        }
    }
}

proptest! {
    /// A one-sided face: a sphere whose centre is in front is met as by the two-sided plate;
    /// one whose centre is behind the face by less than r, within the extents, is pushed back
    /// to the front (normal −n from the sphere) with depth r − s, s its signed height.
    #[test]
    fn a_one_sided_face_pushes_a_sphere_behind_it_back_out(
        axis in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
        angle in -3.1f64..3.1,
        h in (0.01f64..0.2, 0.01f64..0.2),
        x in (-0.3f64..0.3, -0.3f64..0.3, -0.05f64..0.05),
        r in 0.002f64..0.05,
    ) {
        let Some((rot, c, n, u)) = turned_frame(axis, angle) else { return Ok(()); };
        let plate = WallGeometry::Rectangle { center: c, normal: n, u, half_extents: [h.0, h.1], one_sided: false };
        let face = WallGeometry::Rectangle { center: c, normal: n, u, half_extents: [h.0, h.1], one_sided: true };
        let xw = c + rot * Vec3::new(x.0, x.1, x.2);
        let within = x.0.abs() <= h.0 && x.1.abs() <= h.1;
        if x.2 < 0.0 && x.2 > -r && within {
            let ov = face.overlap(xw, r).expect("a sphere pressed past the face touches it");
            prop_assert!((ov.depth_m - (r - x.2)).abs() < 1e-12);
            prop_assert!((ov.normal + n).norm() < 1e-12);
            // the force on the sphere (−F_n·normal on the wall's side) points out in front
            prop_assert!(ov.depth_m > r);
        } else {
            prop_assert_eq!(face.overlap(xw, r), plate.overlap(xw, r));
        }
    }
}
