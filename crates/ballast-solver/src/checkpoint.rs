//! The whole state of a world as plain data, for bit-identical restarts.
//!
//! Saved: bodies (with the last applied forces, which the energy ledger reads), spheres,
//! walls, materials and laws, time, the contact history of every candidate pair and the
//! ledger. Not saved: the neighbour lists, which are rebuilt on restore. That cannot change a
//! result: every touching pair is in any valid list, and per-body sums run over touching pairs
//! in sorted pair order, whatever else the list holds.

use ballast_contact::broad_phase::BroadPhase;
use ballast_contact::{Law, PairParameters};
use ballast_core::{Material, Vec3};
use serde::{Deserialize, Serialize};

use crate::bonds::BondSet;
use crate::contacts::{ContactSet, PairOut};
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
    dt_s: f64,
    critical_dt_s: f64,
    step: u64,
    time_s: f64,
    skin_m: f64,
    contacts: ContactSet,
    ledger: EnergyLedger,
    domain_m: Option<(Vec3, Vec3)>,
    max_overlap_fraction: f64,
    bonds: BondSet,
}

impl World {
    /// A copy of the whole state.
    pub fn save_state(&self) -> WorldState {
        WorldState {
            bodies: self.bodies.clone(),
            spheres: self.spheres.clone(),
            walls: self.walls.clone(),
            materials: self.materials.clone(),
            pair_params: self.pair_params.clone(),
            laws: self.laws.clone(),
            gravity_m_s2: self.gravity_m_s2,
            local_damping: self.local_damping,
            dt_s: self.dt_s,
            critical_dt_s: self.critical_dt_s,
            step: self.step,
            time_s: self.time_s,
            skin_m: self.skin_m,
            contacts: self.contacts.clone(),
            ledger: self.ledger,
            domain_m: self.domain_m,
            max_overlap_fraction: self.max_overlap_fraction,
            bonds: self.bonds.clone(),
        }
    }

    /// Continue from a saved state.
    pub fn from_state(s: WorldState) -> Self {
        let mut w = World {
            bodies: s.bodies,
            spheres: s.spheres,
            walls: s.walls,
            materials: s.materials,
            pair_params: s.pair_params,
            laws: s.laws,
            gravity_m_s2: s.gravity_m_s2,
            local_damping: s.local_damping,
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
            scratch: Scratch::default(),
            bonds: s.bonds,
        };
        w.contacts.restore_outputs();
        w.update_sphere_positions();
        w.update_contact_lists(true);
        w
    }
}

impl ContactSet {
    /// After deserialising: this step's outputs are not saved, so size them to the lists.
    fn restore_outputs(&mut self) {
        self.out.clear();
        self.out.resize(self.pairs.len(), PairOut::default());
        self.wall_out.clear();
        self.wall_out
            .resize(self.wall_pairs.len(), PairOut::default());
    }
}
