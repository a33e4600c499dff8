//! Contact forces for every candidate pair, then their sums per body and per wall.
//!
//! Each pair writes only its own slot; each body then sums its incidences in list order. No
//! atomics and no order that depends on the thread count, so the bits never change with it.

use ballast_contact::narrow::sphere_sphere;
use ballast_contact::{ContactForce, ContactHistory, ContactKinematics, Overlap};
use ballast_core::Vec3;
use rayon::prelude::*;

use crate::contacts::{PairOut, SIDE_J};
use crate::integrate::ordered_sum;
use crate::{SolverError, World};

impl PairOut {
    /// The result of a contact that touches this step.
    #[inline]
    fn touching(f: &ContactForce, ov: &Overlap) -> Self {
        PairOut {
            force: f.force_on_j_n,
            point: ov.point_m,
            moment: f.moment_on_j_n_m,
            damp_force: f.damping_force_on_j_n,
            friction: f.friction_dissipated_j,
            normal_force: f.normal_force_n,
            depth: ov.depth_m,
            active: true,
        }
    }
}

/// Pairs per parallel work item; fixed, so chunk sums do not depend on the thread count.
pub(crate) const CHUNK: usize = 1024;

/// Per-chunk results of the pair loop.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ChunkStats {
    worst_fraction: f64,
    worst_pair: u32,
}

impl World {
    pub(crate) fn compute_contact_forces(&mut self) -> Result<(), SolverError> {
        let nm = self.materials.len();
        let dt = self.dt_s;
        let (b, s) = (&self.bodies, &self.spheres);
        let (params, laws) = (&self.pair_params, &self.laws);
        let c = &mut self.contacts;
        c.ensure_live();

        // Sphere–sphere pairs.
        let n_chunks = c.pairs.len().div_ceil(CHUNK);
        let stats = &mut self.scratch.chunk_stats;
        stats.clear();
        stats.resize(n_chunks, ChunkStats::default());
        let pairs = &c.pairs;
        c.out
            .par_chunks_mut(CHUNK)
            .zip(c.hist.par_chunks_mut(CHUNK))
            .zip(c.live.par_chunks_mut(CHUNK))
            .zip(stats.par_iter_mut())
            .enumerate()
            .for_each(|(chunk, (((out, hist), live), st))| {
                let base = chunk * CHUNK;
                for k in 0..out.len() {
                    let (i, j) = pairs[base + k];
                    let (i, j) = (i as usize, j as usize);
                    let (ri, rj) = (s.radius[i], s.radius[j]);
                    let Some(ov) =
                        sphere_sphere(Vec3::from(s.pos[i]), ri, Vec3::from(s.pos[j]), rj)
                    else {
                        // Not touching: the slot must read as default; it already does
                        // unless it was live.
                        if live[k] {
                            out[k] = PairOut::default();
                            hist[k] = ContactHistory::default();
                            live[k] = false;
                        }
                        continue;
                    };
                    live[k] = true;
                    let (bi, bj) = (s.body[i] as usize, s.body[j] as usize);
                    let vi = b.vel[bi] + b.omega[bi].cross(&(ov.point_m - b.pos[bi]));
                    let vj = b.vel[bj] + b.omega[bj].cross(&(ov.point_m - b.pos[bj]));
                    let (mi, mj) = (b.mass[bi], b.mass[bj]);
                    let kin = ContactKinematics {
                        normal: ov.normal,
                        depth_m: ov.depth_m,
                        relative_velocity_m_s: vj - vi,
                        relative_angular_velocity_rad_s: b.omega[bj] - b.omega[bi],
                        effective_mass_kg: mi * mj / (mi + mj),
                        dt_s: dt,
                    };
                    let idx = s.material[i] as usize * nm + s.material[j] as usize;
                    let f = laws[idx].force(&params[idx], &kin, &mut hist[k]);
                    let frac = ov.depth_m / ri.min(rj);
                    if frac > st.worst_fraction {
                        st.worst_fraction = frac;
                        st.worst_pair = (base + k) as u32;
                    }
                    out[k] = PairOut::touching(&f, &ov);
                }
            });
        let mut worst = (0.0, 0u32, false);
        for st in stats.iter() {
            if st.worst_fraction > worst.0 {
                worst = (st.worst_fraction, st.worst_pair, false);
            }
        }

        // Sphere–wall pairs (few: sequential keeps it simple and ordered).
        let walls = &self.walls;
        for (k, &(si, w)) in c.wall_pairs.iter().enumerate() {
            let (si, w) = (si as usize, w as usize);
            let wall = &walls[w];
            let r = s.radius[si];
            let Some(ov) = wall.geometry.overlap(Vec3::from(s.pos[si]), r) else {
                c.wall_out[k] = PairOut::default();
                c.wall_hist[k] = ContactHistory::default();
                continue;
            };
            let bi = s.body[si] as usize;
            let vi = b.vel[bi] + b.omega[bi].cross(&(ov.point_m - b.pos[bi]));
            let kin = ContactKinematics {
                normal: ov.normal,
                depth_m: ov.depth_m,
                relative_velocity_m_s: wall.velocity_m_s - vi,
                relative_angular_velocity_rad_s: -b.omega[bi],
                effective_mass_kg: b.mass[bi],
                dt_s: dt,
            };
            let idx = s.material[si] as usize * nm + wall.material as usize;
            let f = laws[idx].force(&params[idx], &kin, &mut c.wall_hist[k]);
            if ov.depth_m / r > worst.0 {
                worst = (ov.depth_m / r, k as u32, true);
            }
            c.wall_out[k] = PairOut::touching(&f, &ov);
        }

        if worst.0 > self.max_overlap_fraction {
            let message = if worst.2 {
                let (si, w) = c.wall_pairs[worst.1 as usize];
                format!(
                    "sphere {si} of body {} overlaps wall {w} by {:.1} % of its radius (limit {:.0} %): \
                     time step too large, stiffness too low or a wall moving too fast",
                    s.body[si as usize],
                    100.0 * worst.0,
                    100.0 * self.max_overlap_fraction
                )
            } else {
                let (i, j) = c.pairs[worst.1 as usize];
                format!(
                    "spheres {i} (body {}) and {j} (body {}) overlap by {:.1} % of the smaller radius \
                     (limit {:.0} %): time step too large or stiffness too low",
                    s.body[i as usize],
                    s.body[j as usize],
                    100.0 * worst.0,
                    100.0 * self.max_overlap_fraction
                )
            };
            return Err(SolverError::Unstable {
                step: self.step,
                time_s: self.time_s,
                message,
            });
        }
        Ok(())
    }

    pub(crate) fn accumulate_forces(&mut self) {
        let g = self.gravity_m_s2;
        let c = &self.contacts;
        let b = &mut self.bodies;
        let (pos, mass) = (&b.pos, &b.mass);
        let n = b.len();
        let damp = &mut self.scratch.damp;
        damp.clear();
        damp.resize(n, (Vec3::zeros(), Vec3::zeros()));
        // Slip energy is summed per body (half of each body–body contact, all of a wall
        // contact), then over bodies in fixed chunks: the total does not depend on which
        // non-touching candidates the neighbour list happens to hold (restarts stay exact).
        let friction = &mut self.scratch.friction;
        friction.clear();
        friction.resize(n, 0.0);
        b.force
            .par_iter_mut()
            .zip(b.torque.par_iter_mut())
            .zip(damp.par_iter_mut().zip(friction.par_iter_mut()))
            .enumerate()
            .with_min_len(1024)
            .for_each(|(k, ((force, torque), (damp, slip)))| {
                let x = pos[k];
                let mut f = g * mass[k];
                let mut t = Vec3::zeros();
                let (mut fd, mut td) = (Vec3::zeros(), Vec3::zeros());
                let mut fr = 0.0;
                for &e in &c.body_inc[c.body_start[k] as usize..c.body_start[k + 1] as usize] {
                    let p = (e & !SIDE_J) as usize;
                    // `live` equals `out[p].active` after the pair loop, and is dense.
                    if !c.live[p] {
                        continue;
                    }
                    let o = &c.out[p];
                    let (fk, mk, dk) = if e & SIDE_J != 0 {
                        (o.force, o.moment, o.damp_force)
                    } else {
                        (-o.force, -o.moment, -o.damp_force)
                    };
                    f += fk;
                    t += (o.point - x).cross(&fk) + mk;
                    fd += dk;
                    td += (o.point - x).cross(&dk);
                    fr += 0.5 * o.friction;
                }
                for &e in &c.body_wall_inc
                    [c.body_wall_start[k] as usize..c.body_wall_start[k + 1] as usize]
                {
                    let o = &c.wall_out[e as usize];
                    if !o.active {
                        continue;
                    }
                    let fk = -o.force;
                    f += fk;
                    t += (o.point - x).cross(&fk) - o.moment;
                    fd -= o.damp_force;
                    td -= (o.point - x).cross(&o.damp_force);
                    fr += o.friction;
                }
                *force = f;
                *torque = t;
                *damp = (fd, td);
                *slip = fr;
            });
        self.ledger.friction_dissipated_j +=
            ordered_sum(&self.scratch.friction, &mut self.scratch.partial);
        for w in &mut self.walls {
            w.force_n = Vec3::zeros();
        }
        let dt = self.dt_s;
        for (k, &(_, w)) in c.wall_pairs.iter().enumerate() {
            let o = &c.wall_out[k];
            if o.active {
                let wall = &mut self.walls[w as usize];
                wall.force_n += o.force;
                // the wall's side of the dashpot work (the bodies' side is booked in integrate)
                self.ledger.damping_dissipated_j -= o.damp_force.dot(&wall.velocity_m_s) * dt;
            }
        }
    }
}
