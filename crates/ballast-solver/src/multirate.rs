//! Multi-rate stepping: light, soft bodies (fines in the voids of ballast) advanced once every
//! `ratio` steps with the step `ratio`·Δt, the rest every step.
//!
//! The time step of a world is set by its stiffest, lightest contacts (ballast on ballast),
//! but coal fines on anything have a critical step ten times longer (kn = 1.27e4 N/m against
//! 0.52e8 N/m). In a fouled specimen the fines are most of the spheres and contacts, so most
//! of the work of each step resolves motion far finer than it needs. This is the impulse
//! form of r-RESPA (Tuckerman, Berne & Martyna, J. Chem. Phys. 97, 1990, 1992), with the
//! contacts split by the bodies they touch:
//!
//! - a contact between two fast bodies is evaluated every step;
//! - a contact with a slow body (a *slow contact*) is evaluated on the outer steps only
//!   (every `ratio`-th step, the first step after [`World::set_multirate`] included), with
//!   the shear increment of the whole outer step (relative velocity × `ratio`·Δt). Its force
//!   then acts unchanged on the fast body for the `ratio` steps until the next evaluation,
//!   and on the slow body as one kick of `ratio`·Δt, so momentum is exchanged exactly;
//! - slow bodies are advanced on the outer steps only, by one leapfrog step of `ratio`·Δt.
//!
//! Slow bodies must be the last bodies (their spheres the last spheres) and carry no bond
//! (bonds, evaluated every step, may join fast bodies: a geogrid among fines). The step
//! `ratio`·Δt must stay below the slow bodies' own critical step
//! (their mass on the stiffest pair they can meet, [`crate::timestep`]); it is checked when
//! set and at every step. With `ratio` = 1 nothing changes: [`World::set_multirate`] then
//! clears the split, and results are bit-identical to a world that never had one.
//!
//! What it does not keep exactly: a fast body meets a slow contact's force as a step function
//! of time, so the work of that force is booked with the fast body's motion while the strain
//! energy changes at the outer steps; over a quasi-static test the two agree (see
//! docs/physics.md, *Multi-rate stepping*). Slip energy is booked once per evaluation.

use serde::{Deserialize, Serialize};

use crate::timestep::{contact_critical_time_step, largest_pair_stiffness, ContactStiffnessBound};
use crate::{SolverError, World};

/// The split of a multi-rate world.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MultiRate {
    /// Bodies `first_slow_body..` are slow.
    pub first_slow_body: u32,
    /// Their spheres: `first_slow_sphere..`.
    pub first_slow_sphere: u32,
    /// Steps per outer step (≥ 2).
    pub ratio: u32,
    /// The step at which the split was set: outer steps are `origin + n·ratio`.
    pub origin: u64,
    /// Critical step of the slow bodies, s.
    pub slow_critical_dt_s: f64,
}

impl MultiRate {
    /// Whether step number `step` (counted before it is taken) is an outer step.
    #[inline]
    pub(crate) fn is_outer(&self, step: u64) -> bool {
        (step - self.origin).is_multiple_of(self.ratio as u64)
    }

    /// Step of the slow bodies, s.
    #[inline]
    pub fn slow_dt_s(&self, dt_s: f64) -> f64 {
        dt_s * self.ratio as f64
    }
}

impl World {
    /// Critical time step of the free bodies among `first_body..` on the stiffest pair each
    /// can meet, s (fixed bodies are not integrated, so they do not count).
    pub fn critical_time_step_of(&self, first_body: usize) -> f64 {
        let kmax = self.largest_pair_stiffnesses();
        (first_body..self.bodies.len())
            .filter(|&b| !self.bodies.fixed[b])
            .map(|b| {
                let bound = &kmax[self.bodies.material[b] as usize];
                contact_critical_time_step(&self.bodies, &self.spheres, b, bound, 0.0, 0.0)
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Per material: the stiffest contact it can meet among the materials of the bodies and
    /// walls in the world.
    pub fn largest_pair_stiffnesses(&self) -> Vec<ContactStiffnessBound> {
        let mut used = vec![false; self.materials.len()];
        for &m in self
            .bodies
            .material
            .iter()
            .chain(self.walls.iter().map(|w| &w.material))
        {
            used[m as usize] = true;
        }
        (0..self.materials.len())
            .map(|m| largest_pair_stiffness(&self.materials, &used, m))
            .collect()
    }

    /// The largest ratio whose slow step stays within `safety_factor` of the slow bodies'
    /// critical step (1 when none is larger, or there are no slow bodies).
    pub fn largest_multirate_ratio(&self, first_slow_body: usize, safety_factor: f64) -> u32 {
        let crit = self.critical_time_step_of(first_slow_body);
        if !crit.is_finite() || self.dt_s.is_nan() || self.dt_s <= 0.0 {
            return 1;
        }
        ((safety_factor * crit / self.dt_s).floor() as u32).max(1)
    }

    /// Advance bodies `first_slow_body..` once every `ratio` steps (see the module text);
    /// `ratio` = 1 clears the split. Refused, with the reason, when the slow bodies are not
    /// the last ones, a bond joins one of them, or `ratio`·Δt is above their critical step.
    pub fn set_multirate(&mut self, first_slow_body: usize, ratio: u32) -> Result<(), SolverError> {
        let setup = |m: String| Err(SolverError::Setup(m));
        if ratio == 0 {
            return setup("multi-rate ratio must be ≥ 1 (got 0)".into());
        }
        if first_slow_body > self.bodies.len() {
            return setup(format!(
                "multi-rate: first slow body {first_slow_body} is past the last body ({})",
                self.bodies.len()
            ));
        }
        if ratio == 1 || first_slow_body == self.bodies.len() {
            self.multirate = None;
            self.contacts.set_slow_sphere(u32::MAX);
            self.contacts
                .rebuild_incidence(&self.spheres.body, self.bodies.len());
            return Ok(());
        }
        if let Some(b) = self.bonds.bonds().iter().find(|b| {
            let ends = [b.sphere_i as usize, b.sphere_j as usize];
            self.sphere_on_slow_body(ends, first_slow_body).is_some()
        }) {
            return setup(format!(
                "multi-rate: bond {}–{} joins a slow body (bodies {first_slow_body}..): bonds may \
                 join fast bodies only",
                b.sphere_i, b.sphere_j
            ));
        }
        let first_slow_sphere = self.bodies.spheres[first_slow_body].0;
        let tail_only = self.spheres.body[first_slow_sphere as usize..]
            .iter()
            .all(|&b| b as usize >= first_slow_body)
            && self.spheres.body[..first_slow_sphere as usize]
                .iter()
                .all(|&b| (b as usize) < first_slow_body);
        if !tail_only {
            return setup(format!(
                "multi-rate: the spheres of bodies {first_slow_body}.. are not the last spheres"
            ));
        }
        let crit = self.critical_time_step_of(first_slow_body);
        let slow_dt = self.dt_s * ratio as f64;
        if slow_dt > crit {
            return setup(format!(
                "multi-rate ratio {ratio}: the slow step {slow_dt:e} s (ratio × time step {:e} s) \
                 is above the slow bodies' critical time step {crit:e} s (largest ratio {})",
                self.dt_s,
                ((crit / self.dt_s).floor() as u32).max(1)
            ));
        }
        self.multirate = Some(MultiRate {
            first_slow_body: first_slow_body as u32,
            first_slow_sphere,
            ratio,
            origin: self.step,
            slow_critical_dt_s: crit,
        });
        self.contacts.set_slow_sphere(first_slow_sphere);
        self.contacts
            .rebuild_incidence(&self.spheres.body, self.bodies.len());
        Ok(())
    }

    /// The split of multi-rate stepping, if any.
    pub fn multirate(&self) -> Option<MultiRate> {
        self.multirate
    }
}
