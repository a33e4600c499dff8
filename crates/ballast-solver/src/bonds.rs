//! Parallel bonds between sphere pairs (geogrids, breakable particles): the law is
//! [`ballast_contact::bond`] (seed 003 Eq. 1–9); this file owns the bonds of a world.
//!
//! Every step, after the contact forces are summed per body and before integration, each bond
//! is updated from the motion of its two spheres at the bond centre (the middle of the gap, or
//! of the overlap, along the line of centres) and its force and moment are added to the two
//! bodies **in bond order**, sequentially. The per-bond update runs in parallel but writes only
//! its own slot, so results are bit-identical for any thread count. The ordinary contact law
//! acts as well whenever the two spheres overlap.

use ballast_contact::bond::{BondKinematics, BondLoad, BondParameters, BondState, ParallelBond};
use ballast_core::Vec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::timestep::contact_critical_time_step;
use crate::{SolverError, World};

/// Bonds per parallel work item.
const BOND_CHUNK: usize = 1024;

/// One parallel bond between two spheres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bond {
    /// First sphere (`i`; the normal points from it).
    pub sphere_i: u32,
    /// Second sphere (`j`; forces are reported on it).
    pub sphere_j: u32,
    /// Constants and cross-section.
    pub law: ParallelBond,
    /// Centre distance when the bond was made, m.
    pub initial_length_m: f64,
    /// What it carries.
    pub state: BondState,
}

/// All bonds of a world, their states and the broken-bond count (saved in checkpoints).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct BondSet {
    bonds: Vec<Bond>,
    broken: u64,
    /// This step's loads, one slot per bond, with the energy the bond held before this
    /// update (not saved: recomputed every step).
    #[serde(skip)]
    loads: Vec<(BondLoad, Vec3, f64)>,
}

/// A bond as plain data, for output (e.g. the strain field of a geogrid).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BondRecord {
    /// Index of the bond.
    pub id: usize,
    /// Sphere `i`.
    pub sphere_i: usize,
    /// Sphere `j`.
    pub sphere_j: usize,
    /// Body of sphere `i`.
    pub body_i: usize,
    /// Body of sphere `j`.
    pub body_j: usize,
    /// Bond centre, m.
    pub centre_m: Vec3,
    /// Unit normal from `i` to `j`.
    pub normal: Vec3,
    /// Centre distance at the last force evaluation (the positions the state belongs to), m.
    pub length_m: f64,
    /// Centre distance when bonded, m.
    pub initial_length_m: f64,
    /// (length − initial length)/initial length.
    pub axial_strain: f64,
    /// F̄n, N (positive in compression).
    pub normal_force_n: f64,
    /// F̄s on `j`, N.
    pub shear_force_n: Vec3,
    /// M̄n on `j`, N·m.
    pub twisting_moment_n_m: Vec3,
    /// M̄s on `j`, N·m.
    pub bending_moment_n_m: Vec3,
    /// σ̄max, Pa (tension positive).
    pub max_normal_stress_pa: f64,
    /// τ̄max, Pa.
    pub max_shear_stress_pa: f64,
    /// Broken.
    pub broken: bool,
}

impl BondSet {
    /// Number of bonds (intact and broken).
    pub fn len(&self) -> usize {
        self.bonds.len()
    }
    /// No bonds.
    pub fn is_empty(&self) -> bool {
        self.bonds.is_empty()
    }
    /// The bonds in order.
    pub fn bonds(&self) -> &[Bond] {
        &self.bonds
    }
    /// Bonds broken so far.
    pub fn broken(&self) -> u64 {
        self.broken
    }
}

/// Unit normal from `a` to `b`, their distance and the bond centre (middle of the gap).
fn geometry(a: Vec3, ra: f64, b: Vec3, rb: f64) -> (Vec3, f64, Vec3) {
    let d = b - a;
    let dist = d.norm();
    let n = if dist > 0.0 { d / dist } else { Vec3::z() };
    let centre = a + n * (ra + 0.5 * (dist - ra - rb));
    (n, dist, centre)
}

impl World {
    /// Bond sphere `sphere_i` to sphere `sphere_j` (different bodies) with a parallel bond;
    /// returns the bond's index. The normal points from `sphere_i` to `sphere_j`. The bond's
    /// stiffness lowers the world's critical time step (see [`crate::timestep`]); a step above
    /// the new critical step is refused at the next [`World::step`].
    pub fn bond(
        &mut self,
        sphere_i: usize,
        sphere_j: usize,
        parameters: BondParameters,
    ) -> Result<usize, SolverError> {
        parameters.validate().map_err(SolverError::Setup)?;
        self.update_sphere_positions();
        self.push_bond(sphere_i, sphere_j, parameters)?;
        self.lower_critical_time_step_for_bonds();
        Ok(self.bonds.bonds.len() - 1)
    }

    /// Bond each pair `(sphere_i, sphere_j)` of `pairs`, in order (as [`World::bond`], with
    /// one update of the critical step at the end); returns the index of the first new bond.
    /// On an error no bond of `pairs` is kept.
    pub fn bond_pairs(
        &mut self,
        pairs: &[(usize, usize)],
        parameters: BondParameters,
    ) -> Result<usize, SolverError> {
        parameters.validate().map_err(SolverError::Setup)?;
        self.update_sphere_positions();
        let first = self.bonds.bonds.len();
        for &(i, j) in pairs {
            if let Err(e) = self.push_bond(i, j, parameters) {
                self.bonds.bonds.truncate(first);
                return Err(e);
            }
        }
        self.lower_critical_time_step_for_bonds();
        Ok(first)
    }

    /// The first of `spheres` that is on a body from `first_slow_body` on: a bond's stiffness
    /// acts every step, so a bond may join fast bodies of a multi-rate world only.
    pub(crate) fn sphere_on_slow_body(
        &self,
        spheres: [usize; 2],
        first_slow_body: usize,
    ) -> Option<usize> {
        spheres
            .into_iter()
            .find(|&k| self.spheres.body[k] as usize >= first_slow_body)
    }

    /// Add one bond (sphere positions up to date, parameters checked).
    fn push_bond(
        &mut self,
        sphere_i: usize,
        sphere_j: usize,
        parameters: BondParameters,
    ) -> Result<(), SolverError> {
        let s = &self.spheres;
        let n = s.len();
        for (name, k) in [("sphere_i", sphere_i), ("sphere_j", sphere_j)] {
            if k >= n {
                return Err(SolverError::Setup(format!(
                    "bond: {name} = {k} does not exist ({n} spheres)"
                )));
            }
        }
        if let Some(mr) = self.multirate {
            let first_slow = mr.first_slow_body as usize;
            if let Some(k) = self.sphere_on_slow_body([sphere_i, sphere_j], first_slow) {
                return Err(SolverError::Setup(format!(
                    "bond: sphere {k} is on a slow body of multi-rate stepping (bodies \
                     {first_slow}..): bonds may join fast bodies only (clear the split with \
                     set_multirate(_, 1) first)"
                )));
            }
        }
        if s.body[sphere_i] == s.body[sphere_j] {
            return Err(SolverError::Setup(format!(
                "bond: sphere_i = {sphere_i} and sphere_j = {sphere_j} belong to the same body {}",
                s.body[sphere_i]
            )));
        }
        let (a, b) = (Vec3::from(s.pos[sphere_i]), Vec3::from(s.pos[sphere_j]));
        let (_, dist, _) = geometry(a, s.radius[sphere_i], b, s.radius[sphere_j]);
        if dist <= 0.0 {
            return Err(SolverError::Setup(format!(
                "bond: sphere_i = {sphere_i} and sphere_j = {sphere_j} have the same centre"
            )));
        }
        self.bonds.bonds.push(Bond {
            sphere_i: sphere_i as u32,
            sphere_j: sphere_j as u32,
            law: ParallelBond::new(parameters, s.radius[sphere_i], s.radius[sphere_j]),
            initial_length_m: dist,
            state: BondState::default(),
        });
        Ok(())
    }

    /// Lower `critical_dt_s` by the stiffness of the intact bonds on each body
    /// ([`crate::timestep::contact_critical_time_step`]): the body's largest contact pair
    /// stiffness plus Σ max(k̄n, k̄s)·A, and Σ max(k̄n·I, k̄s·J) in rotation.
    fn lower_critical_time_step_for_bonds(&mut self) {
        let nb = self.bodies.len();
        let mut k_t = vec![0.0; nb];
        let mut k_r = vec![0.0; nb];
        for bond in self.bonds.bonds.iter().filter(|b| !b.state.broken) {
            let (p, g) = (&bond.law.parameters, &bond.law.section);
            let kt = p.normal_stiffness_pa_m.max(p.shear_stiffness_pa_m) * g.area_m2;
            let kr = (p.normal_stiffness_pa_m * g.moment_of_inertia_m4)
                .max(p.shear_stiffness_pa_m * g.polar_moment_m4);
            for s in [bond.sphere_i, bond.sphere_j] {
                let b = self.spheres.body[s as usize] as usize;
                k_t[b] += kt;
                k_r[b] += kr;
            }
        }
        let kmax = self.largest_pair_stiffnesses();
        for b in 0..nb {
            if k_t[b] > 0.0 {
                let bound = &kmax[self.bodies.material[b] as usize];
                let dt = contact_critical_time_step(
                    &self.bodies,
                    &self.spheres,
                    b,
                    bound,
                    k_t[b],
                    k_r[b],
                );
                self.critical_dt_s = self.critical_dt_s.min(dt);
            }
        }
    }

    /// Bond every pair of the listed spheres (on different bodies) whose surfaces are at most
    /// `gap_m` apart (overlapping pairs included), in increasing (i, j) order; returns the
    /// number of bonds made.
    pub fn bond_within_gap(
        &mut self,
        spheres: &[usize],
        gap_m: f64,
        parameters: BondParameters,
    ) -> Result<usize, SolverError> {
        if !(gap_m.is_finite() && gap_m >= 0.0) {
            return Err(SolverError::Setup(format!(
                "bond_within_gap: gap_m must be a finite number ≥ 0 (got {gap_m})"
            )));
        }
        parameters.validate().map_err(SolverError::Setup)?;
        self.update_sphere_positions();
        let s = &self.spheres;
        if let Some(&k) = spheres.iter().find(|&&k| k >= s.len()) {
            return Err(SolverError::Setup(format!(
                "bond_within_gap: sphere {k} does not exist ({} spheres)",
                s.len()
            )));
        }
        // Sweep along x: sort by the left end of each sphere's reach.
        let mut order: Vec<usize> = spheres.to_vec();
        order.sort_unstable();
        order.dedup();
        let x = |k: usize| s.pos[k][0];
        order.sort_by(|&a, &b| {
            (x(a) - s.radius[a])
                .total_cmp(&(x(b) - s.radius[b]))
                .then(a.cmp(&b))
        });
        let mut pairs = Vec::new();
        for (p, &a) in order.iter().enumerate() {
            let reach = x(a) + s.radius[a] + gap_m;
            for &b in &order[p + 1..] {
                if x(b) - s.radius[b] > reach {
                    break;
                }
                if s.body[a] == s.body[b] {
                    continue;
                }
                let d = (Vec3::from(s.pos[b]) - Vec3::from(s.pos[a])).norm();
                if d > 0.0 && d - s.radius[a] - s.radius[b] <= gap_m {
                    pairs.push((a.min(b), a.max(b)));
                }
            }
        }
        pairs.sort_unstable();
        self.bond_pairs(&pairs, parameters)?;
        Ok(pairs.len())
    }

    /// The bonds of the world.
    pub fn bond_set(&self) -> &BondSet {
        &self.bonds
    }

    /// Bonds broken so far (each counted once, when it breaks).
    pub fn broken_bonds(&self) -> u64 {
        self.bonds.broken
    }

    /// Elastic energy stored in the intact bonds, J.
    pub fn bond_strain_energy_j(&self) -> f64 {
        self.bonds
            .bonds
            .iter()
            .map(|b| b.law.strain_energy_j(&b.state))
            .sum()
    }

    /// One record per bond, in bond order.
    pub fn snapshot_bonds(&self) -> Vec<BondRecord> {
        let s = &self.spheres;
        self.bonds
            .bonds
            .iter()
            .enumerate()
            .map(|(id, b)| {
                let (i, j) = (b.sphere_i as usize, b.sphere_j as usize);
                let (normal, length, centre) = geometry(
                    Vec3::from(s.pos[i]),
                    s.radius[i],
                    Vec3::from(s.pos[j]),
                    s.radius[j],
                );
                let (sigma, tau) = if b.state.broken {
                    (0.0, 0.0)
                } else {
                    b.law.max_stresses_pa(&b.state)
                };
                BondRecord {
                    id,
                    sphere_i: i,
                    sphere_j: j,
                    body_i: s.body[i] as usize,
                    body_j: s.body[j] as usize,
                    centre_m: centre,
                    normal,
                    length_m: length,
                    initial_length_m: b.initial_length_m,
                    axial_strain: (length - b.initial_length_m) / b.initial_length_m,
                    normal_force_n: b.state.normal_force_n,
                    shear_force_n: b.state.shear_force_n,
                    twisting_moment_n_m: b.state.twisting_moment_n_m,
                    bending_moment_n_m: b.state.bending_moment_n_m,
                    max_normal_stress_pa: sigma,
                    max_shear_stress_pa: tau,
                    broken: b.state.broken,
                }
            })
            .collect()
    }

    /// Update every bond and add its force and moment to the two bodies' unbalanced force and
    /// torque (called between `accumulate_forces` and `integrate`).
    pub(crate) fn apply_bond_forces(&mut self) {
        if self.bonds.bonds.is_empty() {
            return;
        }
        let dt = self.dt_s;
        let (b, s) = (&mut self.bodies, &self.spheres);
        let set = &mut self.bonds;
        set.loads.clear();
        set.loads
            .resize(set.bonds.len(), (BondLoad::default(), Vec3::zeros(), 0.0));
        {
            let (vel, omega, pos) = (&b.vel, &b.omega, &b.pos);
            set.bonds
                .par_chunks_mut(BOND_CHUNK)
                .zip(set.loads.par_chunks_mut(BOND_CHUNK))
                .for_each(|(bonds, loads)| {
                    for (bond, slot) in bonds.iter_mut().zip(loads.iter_mut()) {
                        if bond.state.broken {
                            continue;
                        }
                        let (i, j) = (bond.sphere_i as usize, bond.sphere_j as usize);
                        let (bi, bj) = (s.body[i] as usize, s.body[j] as usize);
                        let (n, _, c) = geometry(
                            Vec3::from(s.pos[i]),
                            s.radius[i],
                            Vec3::from(s.pos[j]),
                            s.radius[j],
                        );
                        let vi = vel[bi] + omega[bi].cross(&(c - pos[bi]));
                        let vj = vel[bj] + omega[bj].cross(&(c - pos[bj]));
                        let kin = BondKinematics {
                            normal: n,
                            relative_velocity_m_s: vj - vi,
                            relative_angular_velocity_rad_s: omega[bj] - omega[bi],
                            mean_angular_velocity_rad_s: (omega[bi] + omega[bj]) * 0.5,
                            dt_s: dt,
                        };
                        let held = bond.law.strain_energy_j(&bond.state);
                        *slot = (bond.law.update(&mut bond.state, &kin), c, held);
                    }
                });
        }
        for (bond, (load, c, held)) in set.bonds.iter().zip(set.loads.iter()) {
            if load.broke {
                set.broken += 1;
                self.ledger.bond_break_dissipated_j += held;
            }
            if bond.state.broken {
                continue;
            }
            let (bi, bj) = (
                s.body[bond.sphere_i as usize] as usize,
                s.body[bond.sphere_j as usize] as usize,
            );
            let (f, m) = (load.force_on_j_n, load.moment_on_j_n_m);
            b.force[bj] += f;
            b.torque[bj] += (*c - b.pos[bj]).cross(&f) + m;
            b.force[bi] -= f;
            b.torque[bi] -= (*c - b.pos[bi]).cross(&f) + m;
        }
    }
}
