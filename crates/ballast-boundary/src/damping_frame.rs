//! Which motion PFC local damping damps in a shear box.
//!
//! In the world frame (PFC3D, [`DampingFrame::World`]) every particle the moving half carries
//! keeps the sign of its velocity along the shear direction, so the damping takes α·|Fx| off
//! it at every step: a drag on that half, which depends on the frame (which half moves) and on
//! the shear rate (docs/direct-shear.md). [`DampingFrame::BoxHalves`] damps each particle's
//! velocity relative to the half of the box that holds its centre of mass: the mean motion the
//! boundaries impose, as YADE damps the fluctuation about the imposed velocity field of a
//! periodic cell. The two frames of one test then give the same damping.

use ballast_core::Vec3;
use ballast_solver::DampingReference;

use crate::ShearBox;

/// The velocity local damping measures a particle's against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DampingFrame {
    /// The world (laboratory) frame, as PFC3D.
    #[default]
    World,
    /// The half of the box holding the particle's centre of mass: below the shear plane the
    /// lower half's velocity, above it the upper half's.
    BoxHalves,
}

impl DampingFrame {
    /// `world` or `box-halves`, as in the scene.
    pub fn name(self) -> &'static str {
        match self {
            DampingFrame::World => "world",
            DampingFrame::BoxHalves => "box-halves",
        }
    }

    /// The solver's reference for halves moving along x at `lower_m_s` and `upper_m_s`
    /// (`None`: the world frame).
    pub fn reference(
        self,
        shear_box: &ShearBox,
        lower_m_s: f64,
        upper_m_s: f64,
    ) -> Option<DampingReference> {
        match self {
            DampingFrame::World => None,
            DampingFrame::BoxHalves => Some(DampingReference {
                plane_z_m: 0.5 * shear_box.height_m,
                below_m_s: Vec3::new(lower_m_s, 0.0, 0.0),
                above_m_s: Vec3::new(upper_m_s, 0.0, 0.0),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_halves_split_at_the_shear_plane() {
        let bx = crate::shear_box::seed_001_box();
        assert_eq!(DampingFrame::World.reference(&bx, 0.2, 0.0), None);
        let r = DampingFrame::BoxHalves.reference(&bx, 0.2, 0.0).unwrap();
        assert_eq!(r.velocity_at(&Vec3::new(0.1, 0.1, 0.099)).x, 0.2);
        assert_eq!(r.velocity_at(&Vec3::new(0.1, 0.1, 0.101)).x, 0.0);
        let names: Vec<DampingFrame> = ["world", "box-halves"]
            .iter()
            .map(|n| serde_json::from_str(&format!("\"{n}\"")).unwrap())
            .collect();
        assert_eq!(names, [DampingFrame::World, DampingFrame::BoxHalves]);
        assert_eq!(DampingFrame::BoxHalves.name(), "box-halves");
    }
}
