//! [`Frame`]: one picture of a running simulation, the solver-independent thing every writer
//! (MCAP, VTK) consumes.

use ballast_core::{ContactRecord, SphereRecord, Vec3, WallRecord};
use serde::{Deserialize, Serialize};

/// One output frame. Fill it every N steps and hand it to the writers; [`Frame::clear`] keeps
/// the allocations so a frame can be reused for the whole run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Time step number.
    pub step: u64,
    /// Simulated time, s.
    pub time_s: f64,
    /// Every sphere of every body, in world coordinates.
    pub spheres: Vec<SphereRecord>,
    /// Contacts (body–body and body–wall) with their forces.
    pub contacts: Vec<ContactRecord>,
    /// Walls with the force the bodies put on them.
    pub walls: Vec<WallRecord>,
    /// Named scalars of the curve, e.g. `("shear_stress_kpa", 42.0)`.
    pub scalars: Vec<(String, f64)>,
    /// Centre of mass of each body, indexed by body id (optional). When given, force-chain lines
    /// join the centres of the two bodies in contact (or a body centre and its wall contact
    /// point); when empty, each contact is drawn as a short segment along its normal.
    pub body_centers_m: Vec<Vec3>,
}

impl Frame {
    /// An empty frame at `step`, `time_s`.
    pub fn new(step: u64, time_s: f64) -> Self {
        Self {
            step,
            time_s,
            ..Self::default()
        }
    }

    /// Empty every list (keeping their capacity) and set the step and time.
    pub fn clear(&mut self, step: u64, time_s: f64) {
        self.step = step;
        self.time_s = time_s;
        self.spheres.clear();
        self.contacts.clear();
        self.walls.clear();
        self.scalars.clear();
        self.body_centers_m.clear();
    }

    /// Set scalar `name` (replacing an earlier value of the same name).
    pub fn set_scalar(&mut self, name: &str, value: f64) {
        match self.scalars.iter_mut().find(|(n, _)| n == name) {
            Some((_, v)) => *v = value,
            None => self.scalars.push((name.to_string(), value)),
        }
    }

    /// The value of scalar `name`.
    pub fn scalar(&self, name: &str) -> Option<f64> {
        self.scalars
            .iter()
            .find(|(n, _)| n == name)
            .map(|&(_, v)| v)
    }
}
