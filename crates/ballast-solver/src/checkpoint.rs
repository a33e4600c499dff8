//! The whole state of a world as plain data, for bit-identical restarts.
//!
//! Saved: bodies (with the last applied forces, which the energy ledger reads), spheres,
//! walls, materials and laws, time, the contact history of every candidate pair and the
//! ledger, and the forces of the contacts that touched at the last step (what snapshots and
//! wall-contact counts read between steps). Not saved: the neighbour lists, which are rebuilt
//! on restore. That cannot change a result: every touching pair is in any valid list, and
//! per-body sums run over touching pairs in sorted pair order, whatever else the list holds.

use ballast_contact::broad_phase::BroadPhase;
use ballast_contact::{Law, PairParameters};
use ballast_core::{Material, Vec3};
use serde::{Deserialize, Serialize};

use crate::bonds::BondSet;
use crate::contacts::{ContactSet, PairOut, EXTRA, TOUCHING};
use crate::world::Scratch;
use crate::{Bodies, EnergyLedger, Spheres, Wall, World};

/// Everything needed to continue a run exactly.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct WorldState {
    bodies: Bodies,
    spheres: Spheres,
    walls: Vec<Wall>,
    materials: Vec<Material>,
    pair_params: Vec<PairParameters>,
    laws: Vec<Law>,
    gravity_m_s2: Vec3,
    local_damping: f64,
    damping_reference: Option<crate::DampingReference>,
    dt_s: f64,
    critical_dt_s: f64,
    step: u64,
    time_s: f64,
    skin_m: f64,
    contacts: ContactSet,
    ledger: EnergyLedger,
    domain_m: Option<(Vec3, Vec3)>,
    max_overlap_fraction: f64,
    sphere_orientation: bool,
    bonds: BondSet,
    touching: Vec<((u32, u32), PairOut)>,
    touching_walls: Vec<((u32, u32), PairOut)>,
    multirate: Option<crate::MultiRate>,
}

/// The touching sphere pairs of `c` with their whole results.
fn touching_pairs(c: &ContactSet) -> Vec<((u32, u32), PairOut)> {
    c.pairs
        .iter()
        .zip(c.out.iter().zip(&c.extra).zip(&c.flags))
        .filter(|(_, ((_, _), &flags))| flags & TOUCHING != 0)
        .map(|(k, ((o, x), &flags))| (*k, PairOut::of_sphere_pair(o, x, flags)))
        .collect()
}

fn touching(keys: &[(u32, u32)], out: &[PairOut]) -> Vec<((u32, u32), PairOut)> {
    keys.iter()
        .zip(out)
        .filter(|(_, o)| o.active)
        .map(|(k, o)| (*k, *o))
        .collect()
}

/// The slot of `key` in `keys`, both in the order of `order`.
fn slot_of<O: Ord>(
    keys: &[(u32, u32)],
    key: &(u32, u32),
    order: impl Fn(&(u32, u32)) -> O,
) -> Option<usize> {
    keys.binary_search_by_key(&order(key), &order).ok()
}

impl World {
    /// A copy of the whole state.
    pub fn save_state(&self) -> WorldState {
        WorldState {
            bodies: self.bodies_with_applied_loads(),
            spheres: self.spheres.clone(),
            walls: self.walls.clone(),
            materials: self.materials.clone(),
            pair_params: self.pair_params.clone(),
            laws: self.laws.clone(),
            gravity_m_s2: self.gravity_m_s2,
            local_damping: self.local_damping,
            damping_reference: self.damping_reference,
            dt_s: self.dt_s,
            critical_dt_s: self.critical_dt_s,
            step: self.step,
            time_s: self.time_s,
            skin_m: self.skin_m,
            contacts: self.contacts.clone(),
            ledger: self.ledger,
            domain_m: self.domain_m,
            max_overlap_fraction: self.max_overlap_fraction,
            sphere_orientation: self.sphere_orientation,
            bonds: self.bonds.clone(),
            touching: touching_pairs(&self.contacts),
            touching_walls: touching(&self.contacts.wall_pairs, &self.contacts.wall_out),
            multirate: self.multirate,
        }
    }

    /// Continue from a saved state.
    pub fn from_state(s: WorldState) -> Self {
        let (saved, saved_walls) = (s.touching, s.touching_walls);
        let mut w = World {
            bodies: s.bodies,
            spheres: s.spheres,
            walls: s.walls,
            materials: s.materials,
            pair_params: s.pair_params,
            laws: s.laws,
            gravity_m_s2: s.gravity_m_s2,
            local_damping: s.local_damping,
            damping_reference: s.damping_reference,
            dt_s: s.dt_s,
            critical_dt_s: s.critical_dt_s,
            step: s.step,
            time_s: s.time_s,
            skin_m: s.skin_m,
            broad: BroadPhase::new(s.skin_m),
            contacts: s.contacts,
            ledger: s.ledger,
            domain_m: s.domain_m,
            max_overlap_fraction: s.max_overlap_fraction,
            sphere_orientation: s.sphere_orientation,
            scratch: Scratch::default(),
            bonds: s.bonds,
            applied_is_unbalanced: false,
            multirate: s.multirate,
            sweep: true,
        };
        w.contacts.restore_outputs();
        w.update_sphere_positions();
        w.update_contact_lists(true);
        let c = &mut w.contacts;
        c.ensure_live();
        let slow = c.slow_sphere;
        let key = |p: &(u32, u32)| ContactSet::order_key(slow, p);
        for (pair, o) in &saved {
            if let Some(k) = slot_of(&c.pairs, pair, key) {
                (c.out[k], c.extra[k], c.flags[k]) = o.into_sphere_pair();
            }
        }
        for (pair, o) in &saved_walls {
            if let Some(k) = slot_of(&c.wall_pairs, pair, |p| *p) {
                c.wall_out[k] = *o;
            }
        }
        // Whether a standing slow contact carries a dashpot force or a moment (saved with
        // its result).
        let n_fast = c.n_fast.min(c.flags.len());
        w.scratch.slow_extras = c.flags[n_fast..].iter().any(|f| f & EXTRA != 0)
            || c.wall_out[c.n_fast_wall.min(c.wall_out.len())..]
                .iter()
                .any(|o| o.active && (o.damp_force != Vec3::zeros() || o.moment != Vec3::zeros()));
        w
    }
}

impl ContactSet {
    /// After deserialising: this step's outputs are not saved, so size them to the lists.
    fn restore_outputs(&mut self) {
        self.out.clear();
        self.extra.clear();
        self.flags.clear();
        self.wall_out.clear();
        self.wall_out
            .resize(self.wall_pairs.len(), PairOut::default());
    }
}
