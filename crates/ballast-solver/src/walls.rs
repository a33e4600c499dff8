//! Walls: infinite planes or finite rectangles moving at a prescribed velocity. A wall counts as
//! a body of infinite mass with its own material stiffness.

use ballast_contact::WallGeometry;
use ballast_core::Vec3;
use serde::{Deserialize, Serialize};

/// Everything needed to add one wall.
#[derive(Debug, Clone, PartialEq)]
pub struct WallDef {
    /// Geometry at t = 0.
    pub geometry: WallGeometry,
    /// Material index.
    pub material: usize,
    /// Prescribed velocity, m/s.
    pub velocity_m_s: Vec3,
}

/// A wall in the world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// Current geometry.
    pub geometry: WallGeometry,
    /// Material index.
    pub material: u32,
    /// Prescribed velocity, m/s (a servo changes it between steps).
    pub velocity_m_s: Vec3,
    /// Force of the bodies on the wall at the last step, N.
    pub force_n: Vec3,
    /// Displacement since the last contact-list build, m.
    pub(crate) moved_since_build_m: Vec3,
}

impl Wall {
    pub(crate) fn new(def: &WallDef) -> Self {
        Self {
            geometry: def.geometry,
            material: def.material as u32,
            velocity_m_s: def.velocity_m_s,
            force_n: Vec3::zeros(),
            moved_since_build_m: Vec3::zeros(),
        }
    }
}
