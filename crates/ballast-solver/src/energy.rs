//! The energy ledger: what the bodies hold and what left them, so that
//! kinetic + rotational + strain (contacts and parallel bonds) + gravity + dissipated
//! = initial + boundary work.

use serde::{Deserialize, Serialize};

/// Energies of the whole system, J. `gravity_j` is the potential −Σ m·g·x (zero at the origin).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct EnergyLedger {
    /// Σ ½ m v².
    pub kinetic_j: f64,
    /// Σ ½ ω·Iω.
    pub rotational_j: f64,
    /// Elastic energy stored in the contacts.
    pub strain_j: f64,
    /// Elastic energy stored in the intact parallel bonds (seed 003 Eq. 3–6 springs:
    /// F̄n²/(2k̄nA) + |F̄s|²/(2k̄sA) + |M̄n|²/(2k̄sJ) + |M̄s|²/(2k̄nI)).
    #[serde(default)]
    pub bond_strain_j: f64,
    /// Elastic energy the bonds held when they broke, since t = 0 (released, so booked as
    /// dissipated).
    #[serde(default)]
    pub bond_break_dissipated_j: f64,
    /// Gravitational potential.
    pub gravity_j: f64,
    /// Dissipated by local and viscous damping since t = 0.
    pub damping_dissipated_j: f64,
    /// Dissipated by Coulomb slip since t = 0.
    pub friction_dissipated_j: f64,
    /// Work done on the bodies by moving walls since t = 0.
    pub boundary_work_j: f64,
}

impl EnergyLedger {
    /// Everything held plus everything dissipated, minus the work put in by walls: constant in
    /// an exact integration.
    pub fn balance_j(&self) -> f64 {
        self.kinetic_j
            + self.rotational_j
            + self.strain_j
            + self.bond_strain_j
            + self.gravity_j
            + self.bond_break_dissipated_j
            + self.damping_dissipated_j
            + self.friction_dissipated_j
            - self.boundary_work_j
    }
}
