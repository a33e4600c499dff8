//! Solver-independent records of the current state (see `ballast_core::snapshot`).

use ballast_contact::WallGeometry;
use ballast_core::{BodyRecord, ContactRecord, SphereRecord, Vec3, WallRecord, WallShape};

use crate::World;

impl World {
    /// One record per body, in body order.
    pub fn snapshot_bodies(&self) -> Vec<BodyRecord> {
        let b = &self.bodies;
        (0..b.len())
            .map(|k| {
                let q = b.orientation(k);
                BodyRecord {
                    id: k,
                    kind: b.kind[k],
                    material: self.materials[b.material[k] as usize].name.clone(),
                    position_m: b.pos[k],
                    orientation: [q.w, q.i, q.j, q.k],
                    velocity_m_s: b.vel[k],
                    angular_velocity_rad_s: b.omega[k],
                    volume_m3: b.volume[k],
                }
            })
            .collect()
    }

    /// Contacts that carried force at the last step, body–body first, then body–wall.
    /// Indices are body indices; the normal points from `i` to `j` (or to the wall).
    pub fn snapshot_contacts(&self) -> Vec<ContactRecord> {
        let (c, s) = (&self.contacts, &self.spheres);
        let mut out = Vec::new();
        for (k, (o, x)) in c.out.iter().zip(&c.extra).enumerate() {
            let flags = c.flags[k];
            if flags & crate::contacts::TOUCHING == 0 {
                continue;
            }
            let o = &crate::contacts::PairOut::of_sphere_pair(o, x, flags);
            let (i, j) = c.pairs[k];
            let d = Vec3::from(s.pos[j as usize]) - Vec3::from(s.pos[i as usize]);
            let n = if d.norm() > 0.0 {
                d.normalize()
            } else {
                Vec3::z()
            };
            out.push(record(
                s.body[i as usize] as usize,
                Some(s.body[j as usize] as usize),
                None,
                n,
                o,
            ));
        }
        for (k, o) in c.wall_out.iter().enumerate() {
            if !o.active {
                continue;
            }
            let (si, w) = c.wall_pairs[k];
            let n = (o.point - Vec3::from(s.pos[si as usize])).normalize();
            out.push(record(
                s.body[si as usize] as usize,
                None,
                Some(w as usize),
                n,
                o,
            ));
        }
        out
    }

    /// Every sphere in the world with its velocity.
    pub fn snapshot_spheres(&self) -> Vec<SphereRecord> {
        let (b, s) = (&self.bodies, &self.spheres);
        (0..s.len())
            .map(|k| {
                let body = s.body[k] as usize;
                let arm = b.q_wp[body] * s.offset[k];
                SphereRecord {
                    body,
                    material: s.material[k] as usize,
                    center_m: b.pos[body] + arm,
                    radius_m: s.radius[k],
                    velocity_m_s: b.vel[body] + b.omega[body].cross(&arm),
                }
            })
            .collect()
    }

    /// Every wall with the force of the bodies on it.
    pub fn snapshot_walls(&self) -> Vec<WallRecord> {
        self.walls
            .iter()
            .enumerate()
            .map(|(k, w)| {
                let shape = match w.geometry {
                    WallGeometry::Plane { .. } => WallShape::Plane,
                    WallGeometry::Rectangle {
                        u, half_extents, ..
                    } => WallShape::Rectangle {
                        u_axis: u,
                        half_extents_m: half_extents,
                    },
                };
                WallRecord {
                    index: k,
                    shape,
                    point_m: w.geometry.point(),
                    normal: w.geometry.normal(),
                    force_n: w.force_n,
                }
            })
            .collect()
    }
}

fn record(
    i: usize,
    j: Option<usize>,
    wall: Option<usize>,
    n: Vec3,
    o: &crate::contacts::PairOut,
) -> ContactRecord {
    let fn_n = o.force.dot(&n);
    ContactRecord {
        i,
        j,
        wall,
        point_m: o.point,
        normal: n,
        normal_force_n: fn_n,
        tangential_force_n: o.force - n * fn_n,
    }
}
