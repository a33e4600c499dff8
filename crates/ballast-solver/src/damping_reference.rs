//! The motion that local damping damps against.
//!
//! PFC3D's local damping reduces each force component by α·|F|·sign(v) with v the body's
//! velocity in the world frame. Where a boundary carries a whole region of the specimen (the
//! moving half of a shear box), the sign of v there never turns, and the damping becomes a
//! drag on everything that region carries instead of a damping of its oscillations. YADE's
//! `NewtonIntegrator` damps the fluctuation of the velocity about the imposed mean motion
//! (`Cell::bodyFluctuationVel` in a deforming periodic cell); a [`DampingReference`] is that
//! mean motion for a specimen carried by two rigid layers: a body is damped on its velocity
//! relative to the layer that holds its centre of mass. Spins are damped as they are (the
//! layers translate).

use ballast_core::Vec3;
use serde::{Deserialize, Serialize};

/// Two layers split by the horizontal plane z = `plane_z_m`, each translating at its own
/// velocity: the velocity local damping measures a body's against.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DampingReference {
    /// Height of the plane between the layers, m.
    pub plane_z_m: f64,
    /// Velocity of the layer below the plane, m/s.
    pub below_m_s: Vec3,
    /// Velocity of the layer above (a centre on the plane counts as above), m/s.
    pub above_m_s: Vec3,
}

impl DampingReference {
    /// The reference velocity at position `x`.
    #[inline(always)]
    pub fn velocity_at(&self, x: &Vec3) -> Vec3 {
        if x.z < self.plane_z_m {
            self.below_m_s
        } else {
            self.above_m_s
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_centre_takes_the_velocity_of_its_layer() {
        let r = DampingReference {
            plane_z_m: 0.1,
            below_m_s: Vec3::new(0.2, 0.0, 0.0),
            above_m_s: Vec3::zeros(),
        };
        assert_eq!(r.velocity_at(&Vec3::new(5.0, -3.0, 0.0999)), r.below_m_s);
        assert_eq!(r.velocity_at(&Vec3::new(0.0, 0.0, 0.1)), r.above_m_s);
    }
}
