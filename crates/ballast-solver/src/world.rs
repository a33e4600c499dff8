//! The world: bodies, spheres, walls and contacts, and the time step that advances them.

use ballast_contact::broad_phase::BroadPhase;
use ballast_contact::{Law, PairParameters};
use ballast_core::{Material, Vec3};

use crate::bodies::push_body;
use crate::bonds::BondSet;
use crate::contacts::{ContactSet, TOUCHING};
use crate::timestep::{critical_time_step, resolve, TimeStep};
use crate::{Bodies, BodyDef, EnergyLedger, SolverError, Spheres, Wall, WallDef};

/// Collects the set-up of a world, then checks it all at once in [`WorldBuilder::build`].
#[derive(Debug, Clone)]
pub struct WorldBuilder {
    /// Materials, referred to by index.
    pub materials: Vec<Material>,
    /// Bodies in order (spheres first, then clumps, by convention of the scene files).
    pub bodies: Vec<BodyDef>,
    /// Walls in order.
    pub walls: Vec<WallDef>,
    /// m/s².
    pub gravity_m_s2: Vec3,
    /// PFC local damping coefficient α (0.7 is PFC's default for quasi-static work).
    pub local_damping: f64,
    /// Time step request.
    pub time_step: TimeStep,
    /// Verlet skin as a fraction of the smallest sphere radius.
    pub skin_fraction: f64,
    /// Law per material pair (default: linear for all).
    pub laws: Vec<((usize, usize), Law)>,
    /// Damping ratio ζ per material pair, replacing the combined max(ζ1, ζ2) (PFC gives
    /// ball–facet contacts a model of their own). It may only lower ζ, so the critical time
    /// step, estimated from the combined ζ, stays safe.
    pub pair_damping_ratios: Vec<((usize, usize), f64)>,
    /// Optional domain box: a body leaving it stops the run.
    pub domain_m: Option<(Vec3, Vec3)>,
    /// Largest overlap allowed, as a fraction of the smaller radius, before the run stops.
    pub max_overlap_fraction: f64,
    /// Integrate the orientation of single-sphere bodies (see [`World::sphere_orientation`]).
    pub sphere_orientation: bool,
}

impl Default for WorldBuilder {
    fn default() -> Self {
        Self {
            materials: Vec::new(),
            bodies: Vec::new(),
            walls: Vec::new(),
            gravity_m_s2: Vec3::zeros(),
            local_damping: 0.0,
            time_step: TimeStep::SafetyFactor(0.2),
            skin_fraction: 0.5,
            laws: Vec::new(),
            pair_damping_ratios: Vec::new(),
            domain_m: None,
            max_overlap_fraction: 0.5,
            sphere_orientation: true,
        }
    }
}

impl WorldBuilder {
    /// Add a material; returns its index.
    pub fn material(&mut self, m: Material) -> usize {
        self.materials.push(m);
        self.materials.len() - 1
    }

    /// Check everything and build the world.
    pub fn build(&self) -> Result<World, SolverError> {
        for m in &self.materials {
            m.validate()
                .map_err(|e| SolverError::Setup(e.to_string()))?;
        }
        if !(0.0..1.0).contains(&self.local_damping) {
            return Err(SolverError::Setup(format!(
                "local_damping must be in [0, 1) (got {})",
                self.local_damping
            )));
        }
        if self.gravity_m_s2.iter().any(|g| !g.is_finite()) {
            return Err(SolverError::Setup("gravity_m_s2 is not finite".into()));
        }
        if !(self.skin_fraction.is_finite() && self.skin_fraction >= 0.0) {
            return Err(SolverError::Setup(format!(
                "skin_fraction must be finite and >= 0 (got {})",
                self.skin_fraction
            )));
        }
        let nm = self.materials.len();
        let mut bodies = Bodies::default();
        let mut spheres = Spheres::default();
        let mut used = vec![false; nm];
        for (k, def) in self.bodies.iter().enumerate() {
            let mat = self.materials.get(def.material).ok_or_else(|| {
                SolverError::Setup(format!(
                    "body {k}: material index {} does not exist",
                    def.material
                ))
            })?;
            used[def.material] = true;
            push_body(&mut bodies, &mut spheres, def, mat.density_kg_m3, k)?;
        }
        let mut walls = Vec::with_capacity(self.walls.len());
        for (k, w) in self.walls.iter().enumerate() {
            if w.material >= nm {
                return Err(SolverError::Setup(format!(
                    "wall {k}: material index {} does not exist",
                    w.material
                )));
            }
            used[w.material] = true;
            check_wall(k, w)?;
            walls.push(Wall::new(w));
        }
        let mut pair_params = Vec::with_capacity(nm * nm);
        for a in &self.materials {
            for b in &self.materials {
                pair_params.push(PairParameters::combine(a, b));
            }
        }
        for &((a, b), zeta) in &self.pair_damping_ratios {
            if a >= nm || b >= nm {
                return Err(SolverError::Setup(format!(
                    "damping ratio for material pair ({a}, {b}): no such material"
                )));
            }
            let combined = pair_params[a * nm + b].damping_ratio;
            if !(0.0..=combined).contains(&zeta) {
                return Err(SolverError::Setup(format!(
                    "damping ratio {zeta} for material pair ({a}, {b}): must be in [0, {combined}] \
                     (the pair's combined ζ, which the critical time step allows for)"
                )));
            }
            pair_params[a * nm + b].damping_ratio = zeta;
            pair_params[b * nm + a].damping_ratio = zeta;
        }
        let mut laws: Vec<Law> = pair_params.iter().map(Law::default_for).collect();
        for &((a, b), law) in &self.laws {
            if a >= nm || b >= nm {
                return Err(SolverError::Setup(format!(
                    "law for material pair ({a}, {b}): no such material"
                )));
            }
            laws[a * nm + b] = law;
            laws[b * nm + a] = law;
        }
        let critical = critical_time_step(&bodies, &spheres, &self.materials, &used);
        let dt = resolve(self.time_step, critical)?;
        let r_min = spheres.radius.iter().copied().fold(f64::INFINITY, f64::min);
        let skin = if r_min.is_finite() {
            self.skin_fraction * r_min
        } else {
            0.0
        };
        let mut world = World {
            bodies,
            spheres,
            walls,
            materials: self.materials.clone(),
            pair_params,
            laws,
            gravity_m_s2: self.gravity_m_s2,
            local_damping: self.local_damping,
            damping_reference: None,
            dt_s: dt,
            critical_dt_s: critical,
            step: 0,
            time_s: 0.0,
            skin_m: skin,
            broad: BroadPhase::new(skin),
            contacts: ContactSet::default(),
            ledger: EnergyLedger::default(),
            domain_m: self.domain_m,
            max_overlap_fraction: self.max_overlap_fraction,
            sphere_orientation: self.sphere_orientation,
            scratch: Scratch::default(),
            bonds: BondSet::default(),
            applied_is_unbalanced: false,
            multirate: None,
            sweep: true,
        };
        world.update_sphere_positions();
        world.update_contact_lists(true);
        Ok(world)
    }
}

fn check_wall(k: usize, w: &WallDef) -> Result<(), SolverError> {
    use ballast_contact::WallGeometry;
    let bad = |m: &str| Err(SolverError::Setup(format!("wall {k}: {m}")));
    let unit = |v: Vec3| (v.norm() - 1.0).abs() < 1e-9;
    match w.geometry {
        WallGeometry::Plane { normal, .. } if !unit(normal) => bad("normal must be a unit vector"),
        WallGeometry::Rectangle {
            normal,
            u,
            half_extents,
            ..
        } => {
            if !unit(normal) || !unit(u) {
                bad("normal and u_axis must be unit vectors")
            } else if normal.dot(&u).abs() > 1e-9 {
                bad("u_axis must lie in the plane (perpendicular to normal)")
            } else if !(half_extents[0] > 0.0 && half_extents[1] > 0.0) {
                bad("half_extents_m must be > 0")
            } else {
                Ok(())
            }
        }
        _ => Ok(()),
    }
}

#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    /// Move every body by the general `integrate::advance`, never a chunk of free spheres at
    /// once (for tests that compare the two).
    pub no_plain_chunks: bool,
    pub chunk_stats: Vec<crate::accumulate::ChunkStats>,
    /// The same for the sphere–wall pairs.
    pub wall_chunk_stats: Vec<crate::accumulate::ChunkStats>,
    /// Per-chunk sums of the body pass.
    pub body_chunks: Vec<crate::integrate::BodyChunk>,
    /// Dashpot force and torque on each body this step (only on steps with bonds, where the
    /// loads are summed before the body pass).
    pub damp: Vec<(Vec3, Vec3)>,
    /// Some contact carried a dashpot force or an extra moment this step.
    pub extras: bool,
    /// Some slow contact of a multi-rate world carried one at its last evaluation.
    pub slow_extras: bool,
    /// Touching pairs per body chunk at the last sweep (`sweep.rs`), to balance the next.
    pub sweep_touching: Vec<u32>,
    /// The blocks of the last sweep (first chunk of each, and the end).
    pub sweep_bounds: Vec<usize>,
    /// The measured speed of each block of the last sweeps, and what it gives the next.
    pub block_rates: crate::balance::BlockRates,
    /// The blocks' shares of the next sweep's work.
    pub block_weights: Vec<u64>,
    /// The blocks' modelled work and times in the last sweep.
    pub block_costs: Vec<u64>,
    pub block_seconds: Vec<f64>,
    /// The head chunks of the last sweep, with their body-pass sums.
    pub sweep_heads: Vec<(usize, crate::integrate::BodyChunk)>,
    /// Per body, the slip energy of its pairs as a sweep's pairs add them (their forces and
    /// torques go to the bodies' own arrays).
    pub sweep_slip: Vec<f64>,
    /// Per body, whether a sweep's pairs add to its sum (else it gathers: a head's).
    pub sweep_adds: Vec<bool>,
    /// The next step is one of a [`World::run_steps`] that another step follows: its sweep may
    /// leave out the result records of the pairs that only add to their bodies' sums, and
    /// writes the moved bodies' sphere centres for the step after.
    pub more_steps_follow: bool,
    /// The last pair evaluation left some result records out (`more_steps_follow`).
    pub pair_results_stale: bool,
    /// The last step's sweep wrote every sphere centre, and judged them for the neighbour
    /// list (`true`: stale): the next step starts from them (`centres.rs`).
    pub centres_written: Option<bool>,
}

/// The DEM world. Fields are public for research code that inspects state; change them only
/// between steps.
#[derive(Debug)]
pub struct World {
    /// All bodies.
    pub bodies: Bodies,
    /// All spheres.
    pub spheres: Spheres,
    /// All walls.
    pub walls: Vec<Wall>,
    /// Materials by index.
    pub materials: Vec<Material>,
    pub(crate) pair_params: Vec<PairParameters>,
    pub(crate) laws: Vec<Law>,
    /// m/s².
    pub gravity_m_s2: Vec3,
    /// PFC local damping α.
    pub local_damping: f64,
    /// What local damping measures velocities against (`None`: the world frame, as PFC).
    pub damping_reference: Option<crate::DampingReference>,
    /// Time step, s.
    pub dt_s: f64,
    /// Critical time step estimate at build, s.
    pub critical_dt_s: f64,
    /// Steps taken.
    pub step: u64,
    /// Simulated time, s.
    pub time_s: f64,
    /// Verlet skin, m.
    pub skin_m: f64,
    pub(crate) broad: BroadPhase,
    pub(crate) contacts: ContactSet,
    pub(crate) ledger: EnergyLedger,
    /// Domain box, if any.
    pub domain_m: Option<(Vec3, Vec3)>,
    /// Overlap limit as a fraction of the smaller radius.
    pub max_overlap_fraction: f64,
    /// Turn each single-sphere body's orientation by its spin every step (on by default).
    /// Off, as in PFC3D's default (orientation tracking off) and LIGGGHTS' `nve/sphere`, a
    /// sphere keeps the quaternion it has: its spin is integrated and acts on its contacts as
    /// before, only the turn of its (invisible) orientation is skipped. Nothing else depends on
    /// it, so positions, velocities and spins are the same to the bit either way. Clumps
    /// always turn.
    pub sphere_orientation: bool,
    /// Sweep the pairs and the bodies together, a chunk of bodies at a time, where the world
    /// allows it (no bonds, one rate, the linear law without dashpots): on by default. The
    /// results are the same to the bit either way; off, the step makes the pair loop and
    /// the body pass one after the other (for comparisons of speed).
    pub sweep: bool,
    pub(crate) scratch: Scratch,
    pub(crate) bonds: BondSet,
    /// The last step had no local damping, so it did not store `bodies.applied_*`: the applied
    /// load is `bodies.force`/`torque`.
    pub(crate) applied_is_unbalanced: bool,
    /// Multi-rate stepping ([`crate::multirate`]), if set.
    pub(crate) multirate: Option<crate::MultiRate>,
}

/// Spheres per parallel work item of the centre update.
const SPHERE_CHUNK: usize = 2048;

impl World {
    /// Advance one step. On error the state is left as it was at the failing step.
    pub fn step(&mut self) -> Result<(), SolverError> {
        if self.dt_s > self.critical_dt_s {
            // Bonds made after the build can lower the critical step below the one chosen.
            return Err(SolverError::TimeStepTooLarge {
                requested_s: self.dt_s,
                critical_s: self.critical_dt_s,
            });
        }
        let outer = match self.multirate {
            Some(mr) => {
                if mr.slow_dt_s(self.dt_s) > mr.slow_critical_dt_s {
                    return Err(SolverError::TimeStepTooLarge {
                        requested_s: mr.slow_dt_s(self.dt_s),
                        critical_s: mr.slow_critical_dt_s,
                    });
                }
                mr.is_outer(self.step)
            }
            None => true,
        };
        // Between outer steps the slow bodies do not move: their sphere centres stand.
        let moving = match self.multirate {
            Some(mr) if !outer => mr.first_slow_sphere as usize,
            _ => self.spheres.len(),
        };
        // In a plain step every centre is rewritten, and judged for the neighbour list as it is
        // written (between outer steps of a split world the broad phase judges them itself).
        let judged = moving == self.spheres.len();
        let stale = match self.scratch.centres_written.take() {
            Some(stale) if judged => stale,
            _ => self.update_sphere_positions_of(moving, judged),
        };
        self.update_contact_lists_judged(false, judged.then_some(stale));
        if self.sweep && self.can_sweep() {
            self.sweep_step()?;
            self.move_walls();
            self.step += 1;
            self.time_s += self.dt_s;
            return Ok(());
        }
        self.scratch.pair_results_stale = false;
        self.compute_contact_forces(outer)?;
        self.sum_wall_forces();
        if self.bonds.is_empty() {
            self.accumulate_and_integrate(outer)?;
        } else {
            // Bonds add to the summed loads before any body moves.
            self.accumulate_forces(outer);
            self.apply_bond_forces();
            self.integrate(outer)?;
        }
        if outer && self.multirate.is_some() {
            self.contacts.slip_booked();
        }
        self.move_walls();
        self.step += 1;
        self.time_s += self.dt_s;
        Ok(())
    }

    /// Pair constants of materials `a` and `b`.
    pub fn pair_parameters(&self, a: usize, b: usize) -> PairParameters {
        self.pair_params[a * self.materials.len() + b]
    }

    /// The contact law of materials `a` and `b`.
    pub fn pair_law(&self, a: usize, b: usize) -> Law {
        self.laws[a * self.materials.len() + b]
    }

    /// Change the time step (e.g. after density scaling); checked against the critical step.
    pub fn set_time_step(&mut self, request: TimeStep) -> Result<(), SolverError> {
        self.dt_s = resolve(request, self.critical_dt_s)?;
        Ok(())
    }

    /// The spheres touching wall `wall` at the last step, each with the pair constants of its
    /// material and the wall's.
    fn wall_touching(&self, wall: usize) -> impl Iterator<Item = (usize, PairParameters)> + '_ {
        let c = &self.contacts;
        let wall_material = self.walls[wall].material as usize;
        c.wall_pairs
            .iter()
            .zip(&c.wall_out)
            .filter(move |(&(_, w), o)| o.active && w as usize == wall)
            .map(move |(&(sphere, _), _)| {
                let sphere = sphere as usize;
                let m = self.spheres.material[sphere] as usize;
                (sphere, self.pair_parameters(m, wall_material))
            })
    }

    /// Number of spheres touching wall `wall` at the last step (what the servo's gain bound
    /// needs; cheaper than a contact snapshot).
    pub fn wall_contact_count(&self, wall: usize) -> usize {
        self.wall_touching(wall).count()
    }

    /// Spheres touching wall `wall` at the last step, each counted by its pair's normal
    /// stiffness as a share of `reference_kn_n_m`: a contact of that stiffness counts 1 (exactly,
    /// so a world of one stiffness gets [`Self::wall_contact_count`]), a softer one less. The
    /// plate servo's gain bound needs the stiffness on the plate, Σk_n, not the count: soft
    /// fines on a plate would otherwise slow it as much as ballast does.
    pub fn wall_contacts_by_stiffness(&self, wall: usize, reference_kn_n_m: f64) -> f64 {
        // k/k is exactly 1 in floating point, and sums of ones are exact: one stiffness, the count
        self.wall_touching(wall)
            .map(|(_, p)| p.kn_n_m / reference_kn_n_m)
            .sum()
    }

    /// Sum of the normal dashpot coefficients 2ζ·√(m·k_n) of the spheres touching wall `wall`
    /// at the last step, N·s/m (m the body's mass: a wall's is infinite). A dashpot answers a
    /// wall's speed at once, so a servo's gain bound must count it beside the stiffness.
    pub fn wall_dashpot_n_s_m(&self, wall: usize) -> f64 {
        self.wall_touching(wall)
            .map(|(sphere, p)| {
                let m = self.bodies.mass[self.spheres.body[sphere] as usize];
                2.0 * p.damping_ratio * (m * p.kn_n_m).sqrt()
            })
            .sum()
    }

    /// Number of candidate sphere pairs in the neighbour list.
    pub fn candidate_pairs(&self) -> usize {
        self.contacts.pairs.len()
    }

    /// Number of neighbour-list rebuilds so far.
    pub fn rebuilds(&self) -> u64 {
        self.broad.rebuilds()
    }

    /// Force a neighbour-list rebuild at the next step (after moving bodies by hand).
    pub fn invalidate_contact_lists(&mut self) {
        self.update_sphere_positions();
        self.update_contact_lists(true);
    }

    /// World centres of the spheres from the bodies' state.
    pub(crate) fn update_sphere_positions(&mut self) {
        self.update_sphere_positions_of(self.spheres.len(), false);
    }

    /// World centres of spheres `..n` from the bodies' state. With `judge` (and `n` all the
    /// spheres), also whether one of them moved, grew or changed body too far for the
    /// neighbour list (`sphere_moved_too_far`), tested chunk by chunk right after the
    /// chunk's centres are written: the broad phase then need not read every centre again
    /// (6 % of a step's L2 read misses on the loaded bench bed).
    fn update_sphere_positions_of(&mut self, n: usize, judge: bool) -> bool {
        use rayon::prelude::*;
        let b = &self.bodies;
        let s = &mut self.spheres;
        let reference = self
            .broad
            .reference()
            .filter(|r| judge && n == s.pos.len() && r.centers.len() == n);
        let (body, offset, radius) = (&s.body, &s.offset, &s.radius);
        s.pos[..n]
            .par_chunks_mut(SPHERE_CHUNK)
            .enumerate()
            .map(|(chunk, pos)| {
                let range = chunk * SPHERE_CHUNK..chunk * SPHERE_CHUNK + pos.len();
                let body = &body[range.clone()];
                let offset = &offset[range.clone()];
                // Fixed chunks with a plain loop (an element-wise parallel iterator called a
                // closure per sphere). A clump's spheres are consecutive: its rotation matrix
                // is made once for all of them (nine products per sphere, not a quaternion
                // rotation each).
                let mut last = u32::MAX;
                let mut rot = nalgebra::Matrix3::identity();
                for ((p, &body), off) in pos.iter_mut().zip(body).zip(offset) {
                    let k = body as usize;
                    let x = if b.isotropic[k] {
                        b.pos[k]
                    } else {
                        if body != last {
                            rot = *b.q_wp[k].to_rotation_matrix().matrix();
                            last = body;
                        }
                        b.pos[k] + rot * off
                    };
                    *p = x.into();
                }
                // The chunk's centres are still in cache: judge them now rather than in a
                // second sweep over all of them.
                let Some(reference) = &reference else {
                    return false;
                };
                reference
                    .part(range.clone())
                    .moved_too_far(pos, &radius[range], body)
            })
            // every chunk runs (its centres must be written): no short-circuit
            .reduce(|| false, |a, b| a | b)
            || (judge && reference.is_none())
    }

    pub(crate) fn update_contact_lists(&mut self, force: bool) {
        self.update_contact_lists_judged(force, None);
    }

    /// [`Self::update_contact_lists`], with the spheres' drift already judged (`Some(stale)`)
    /// by [`Self::update_sphere_positions_of`].
    fn update_contact_lists_judged(&mut self, force: bool, judged: Option<bool>) {
        let half_skin = 0.5 * self.skin_m;
        let walls_moved = self
            .walls
            .iter()
            .any(|w| w.moved_since_build_m.norm() > half_skin);
        let (pos, radius, body) = (&self.spheres.pos, &self.spheres.radius, &self.spheres.body);
        let rebuilt = match judged {
            Some(stale) => {
                self.broad
                    .update_judged(pos, radius, body, force || walls_moved || stale)
            }
            None => self.broad.update(pos, radius, body, force || walls_moved),
        };
        if rebuilt {
            self.contacts
                .adopt_pairs(self.broad.pairs(), self.spheres.len());
            self.contacts.rebuild_wall_pairs(
                &self.spheres.pos,
                &self.spheres.radius,
                &self.walls,
                self.skin_m,
            );
            self.contacts
                .rebuild_incidence(&self.spheres.body, self.bodies.len());
            for w in &mut self.walls {
                w.moved_since_build_m = Vec3::zeros();
            }
        }
    }

    fn move_walls(&mut self) {
        let dt = self.dt_s;
        for w in &mut self.walls {
            let d = w.velocity_m_s * dt;
            // Work done on the bodies: their force on the wall is force_n, the wall's on them −force_n.
            self.ledger.boundary_work_j += -w.force_n.dot(&d);
            w.geometry.translate(d);
            w.moved_since_build_m += d;
        }
    }

    /// Force actually applied to body `k` at the last step (after local damping), N.
    pub fn applied_force(&self, k: usize) -> Vec3 {
        if self.applied_is_unbalanced {
            self.bodies.force[k]
        } else {
            self.bodies.applied_force[k]
        }
    }

    /// Torque actually applied to body `k` at the last step (after local damping), N·m.
    pub fn applied_torque(&self, k: usize) -> Vec3 {
        if self.applied_is_unbalanced {
            self.bodies.torque[k]
        } else {
            self.bodies.applied_torque[k]
        }
    }

    /// The bodies with `applied_force`/`applied_torque` filled in (for saving the state).
    pub(crate) fn bodies_with_applied_loads(&self) -> Bodies {
        let mut b = self.bodies.clone();
        if self.applied_is_unbalanced {
            b.applied_force.clone_from(&b.force);
            b.applied_torque.clone_from(&b.torque);
        }
        b
    }

    /// The energy ledger now (strain energy from the last force evaluation).
    pub fn energy(&self) -> EnergyLedger {
        let mut e = self.ledger;
        let b = &self.bodies;
        let (mut kin, mut rot, mut grav) = (0.0, 0.0, 0.0);
        // Everything at the time of the last force evaluation, t_n: positions x_n = x_{n+1} − v Δt,
        // velocities v_n = v_{n+1/2} − F_n Δt/(2m), so strain, gravity and motion agree in time.
        let dt_fast = if self.step > 0 { self.dt_s } else { 0.0 };
        // Slow bodies of a multi-rate world: at the time of their last evaluation.
        let (first_slow, dt_slow) = match self.multirate {
            Some(mr) => (mr.first_slow_body as usize, mr.slow_dt_s(dt_fast)),
            None => (b.len(), dt_fast),
        };
        for k in 0..b.len() {
            let dt = if k < first_slow { dt_fast } else { dt_slow };
            let m = b.mass[k];
            let (v, x) = (b.vel[k], b.pos[k] - b.vel[k] * dt);
            let v = if b.fixed[k] {
                v
            } else {
                v - self.applied_force(k) * (0.5 * dt / m)
            };
            kin += 0.5 * m * v.norm_squared();
            let tb = b.q_wp[k]
                .inverse_transform_vector(&self.applied_torque(k))
                .component_div(&b.inertia[k]);
            let wb = b.q_wp[k].inverse_transform_vector(&b.omega[k])
                - if b.fixed[k] {
                    Vec3::zeros()
                } else {
                    tb * (0.5 * dt)
                };
            rot += 0.5 * wb.component_mul(&b.inertia[k]).dot(&wb);
            grav -= m * self.gravity_m_s2.dot(&x);
        }
        let mut strain = 0.0;
        let nm = self.materials.len();
        for (k, (out, flags)) in self
            .contacts
            .out
            .iter()
            .zip(&self.contacts.flags)
            .enumerate()
        {
            if flags & TOUCHING != 0 {
                let (a, c) = self.contacts.pairs[k];
                let idx = self.spheres.material[a as usize] as usize * nm
                    + self.spheres.material[c as usize] as usize;
                let (ra, rc) = (
                    self.spheres.radius[a as usize],
                    self.spheres.radius[c as usize],
                );
                strain += self.laws[idx].strain_energy_j(
                    &self.pair_params[idx],
                    out.depth,
                    ra * rc / (ra + rc),
                    &self.contacts.history(k),
                );
            }
        }
        for (k, out) in self.contacts.wall_out.iter().enumerate() {
            if out.active {
                let (s, w) = self.contacts.wall_pairs[k];
                let idx = self.spheres.material[s as usize] as usize * nm
                    + self.walls[w as usize].material as usize;
                strain += self.laws[idx].strain_energy_j(
                    &self.pair_params[idx],
                    out.depth,
                    self.spheres.radius[s as usize],
                    &self.contacts.wall_hist[k],
                );
            }
        }
        e.kinetic_j = kin;
        e.rotational_j = rot;
        e.gravity_j = grav;
        e.strain_j = strain;
        e.bond_strain_j = self.bond_strain_energy_j();
        e
    }
}

impl World {
    /// PFC's equilibrium measure: mean unbalanced force on the free bodies over the mean
    /// contact force magnitude (body–body and body–wall) at the last step. A packing is
    /// usually called settled below 1e-3…1e-5.
    pub fn unbalanced_force_ratio(&self) -> f64 {
        let b = &self.bodies;
        let (mut unbalanced, mut free) = (0.0, 0usize);
        for k in 0..b.len() {
            if !b.fixed[k] {
                unbalanced += b.force[k].norm();
                free += 1;
            }
        }
        let c = &self.contacts;
        let (mut total, mut n) = (0.0, 0usize);
        let touching = c
            .out
            .iter()
            .zip(&c.flags)
            .filter(|(_, &f)| f & TOUCHING != 0);
        for o in touching
            .map(|(o, _)| o.force)
            .chain(c.wall_out.iter().filter(|o| o.active).map(|o| o.force))
        {
            total += o.norm();
            n += 1;
        }
        if n == 0 || free == 0 {
            return f64::INFINITY;
        }
        (unbalanced / free as f64) / (total / n as f64)
    }
}
