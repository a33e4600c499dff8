//! What the pictures draw, shared by the MCAP and VTK writers: the segment of a contact, the
//! rectangle of a wall, material colours.

use ballast_core::{ContactRecord, Vec3, WallRecord, WallShape};

use crate::Frame;

/// Mean sphere radius of the frame (1 cm when it has no spheres): the length scale of the
/// pictures.
pub(crate) fn length_scale(frame: &Frame) -> f64 {
    let n = frame.spheres.len();
    let r = frame.spheres.iter().map(|s| s.radius_m).sum::<f64>() / n.max(1) as f64;
    if n > 0 && r.is_finite() && r > 0.0 {
        r
    } else {
        0.01
    }
}

/// Centre and half diagonal of the spheres' bounding box (origin and 1 m without spheres).
pub(crate) fn bounds(frame: &Frame) -> (Vec3, f64) {
    let mut lo = Vec3::repeat(f64::INFINITY);
    let mut hi = Vec3::repeat(f64::NEG_INFINITY);
    for s in &frame.spheres {
        let r = Vec3::repeat(s.radius_m);
        lo = lo.inf(&(s.center_m - r));
        hi = hi.sup(&(s.center_m + r));
    }
    if frame.spheres.is_empty() || !(hi - lo).norm().is_finite() {
        return (Vec3::zeros(), 1.0);
    }
    ((lo + hi) * 0.5, ((hi - lo) * 0.5).norm().max(1e-6))
}

/// The two ends of the line drawn for a contact: body centre to body centre (or body centre to
/// the wall contact point) when the frame has body centres, else a segment of length
/// `2 * scale` through the contact point along the normal.
pub(crate) fn contact_segment(frame: &Frame, c: &ContactRecord, scale: f64) -> (Vec3, Vec3) {
    let centre = |b: usize| frame.body_centers_m.get(b).copied();
    match (centre(c.i), c.j.map(centre)) {
        (Some(a), Some(Some(b))) => (a, b),
        (Some(a), None) => (a, c.point_m),
        _ => (c.point_m - c.normal * scale, c.point_m + c.normal * scale),
    }
}

/// A wall as a rectangle: centre, in-plane unit axes `u`, `v = n × u`, unit normal `n` and
/// half extents. An infinite plane is drawn as a square of half size `plane_half_m` centred
/// at the projection of `near` onto the plane.
pub(crate) struct WallRect {
    pub center: Vec3,
    pub u: Vec3,
    pub v: Vec3,
    pub n: Vec3,
    pub half: [f64; 2],
}

fn unit_or(v: Vec3, fallback: Vec3) -> Vec3 {
    let l = v.norm();
    if l.is_finite() && l > 1e-12 {
        v / l
    } else {
        fallback
    }
}

pub(crate) fn wall_rect(w: &WallRecord, near: Vec3, plane_half_m: f64) -> WallRect {
    let n = unit_or(w.normal, Vec3::z());
    let pick = |u: Vec3| unit_or(u - n * n.dot(&u), Vec3::zeros());
    let any_u = || {
        let a = if n.x.abs() < 0.9 {
            Vec3::x()
        } else {
            Vec3::y()
        };
        pick(a)
    };
    match w.shape {
        WallShape::Rectangle {
            u_axis,
            half_extents_m,
        } => {
            let u = pick(u_axis);
            let u = if u == Vec3::zeros() { any_u() } else { u };
            WallRect {
                center: w.point_m,
                u,
                v: n.cross(&u),
                n,
                half: half_extents_m,
            }
        }
        WallShape::Plane => {
            let u = any_u();
            let center = near - n * n.dot(&(near - w.point_m));
            WallRect {
                center,
                u,
                v: n.cross(&u),
                n,
                half: [plane_half_m, plane_half_m],
            }
        }
    }
}

impl WallRect {
    /// Corners in order (counter-clockwise seen from the bodies' side).
    pub fn corners(&self) -> [Vec3; 4] {
        let (a, b) = (self.u * self.half[0], self.v * self.half[1]);
        let c = self.center;
        [c - a - b, c + a - b, c + a + b, c - a + b]
    }
    /// Orientation `[w, x, y, z]` of the frame whose x, y, z axes are `u`, `v`, `n`.
    pub fn orientation(&self) -> [f64; 4] {
        let m = nalgebra::Matrix3::from_columns(&[self.u, self.v, self.n]);
        let r = nalgebra::Rotation3::from_matrix_unchecked(m);
        let q = nalgebra::UnitQuaternion::from_rotation_matrix(&r);
        [q.w, q.i, q.j, q.k]
    }
}

/// Colour `[r, g, b]` (0–1) of material `k`: a fixed palette, repeated.
pub(crate) fn material_color(k: usize) -> [f64; 3] {
    const PALETTE: [[f64; 3]; 8] = [
        [0.62, 0.60, 0.56], // ballast grey
        [0.20, 0.20, 0.22], // coal
        [0.72, 0.52, 0.32], // clay
        [0.15, 0.55, 0.30], // geogrid green
        [0.25, 0.45, 0.80],
        [0.85, 0.65, 0.13],
        [0.60, 0.30, 0.65],
        [0.85, 0.35, 0.30],
    ];
    PALETTE[k % PALETTE.len()]
}

/// Colour of force class `k` of `classes` (blue for weak, red for strong).
pub(crate) fn force_color(k: usize, classes: usize) -> [f64; 3] {
    let t = (k as f64 + 0.5) / classes.max(1) as f64;
    [t, 0.15, 1.0 - t]
}

#[cfg(test)]
mod tests {
    use super::*;
    use ballast_core::WallShape;

    fn rotate(q: [f64; 4], v: Vec3) -> Vec3 {
        let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            q[0], q[1], q[2], q[3],
        ));
        q * v
    }

    #[test]
    fn wall_frames_are_right_handed_and_oriented() {
        let w = |shape, normal| WallRecord {
            index: 0,
            shape,
            point_m: Vec3::new(1.0, 2.0, 3.0),
            normal,
            force_n: Vec3::zeros(),
        };
        let rect = WallShape::Rectangle {
            u_axis: Vec3::new(0.0, 1.0, 0.3), // not orthogonal to n: projected
            half_extents_m: [0.2, 0.1],
        };
        for (shape, n) in [
            (rect, Vec3::x()),
            (rect, -Vec3::z()),
            (WallShape::Plane, Vec3::new(1.0, 1.0, 1.0).normalize()),
            (WallShape::Plane, Vec3::x()),
        ] {
            let r = wall_rect(&w(shape, n), Vec3::new(5.0, 5.0, 5.0), 3.0);
            let q = r.orientation();
            assert!((rotate(q, Vec3::z()) - n).norm() < 1e-12, "z → n for {n:?}");
            assert!((rotate(q, Vec3::x()) - r.u).norm() < 1e-12);
            assert!(r.u.dot(&n).abs() < 1e-12 && (r.u.norm() - 1.0).abs() < 1e-12);
            // the corners lie in the wall's plane
            for c in r.corners() {
                assert!((c - w(shape, n).point_m).dot(&n).abs() < 1e-12);
            }
        }
    }
}
