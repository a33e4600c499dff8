//! The direct shear box: two halves of rectangle walls and a top plate.
//!
//! Walls (x = shear direction, z = up, box x ∈ [0, L], y ∈ [0, B], z ∈ [0, H]):
//! - lower half (moves with the shear velocity): floor, the two end walls x = 0 and x = L and
//!   the two side walls y = 0 and y = B, all up to the shear plane z = H/2, and a horizontal
//!   flange in the shear plane behind the x = 0 end (x < 0) so that no particle of the upper
//!   half falls out through the gap that opens there;
//! - upper half (fixed): the end and side walls from z = H/2 up to H + headroom, and a flange in
//!   the shear plane beyond the x = L end (x > L) that keeps the lower half's particles in;
//! - the top plate (normal −z), moved by the servo.
//!
//! In the laboratory the lower half moves ([`MovingHalf::Lower`]). With
//! [`MovingHalf::Upper`] the lower half stays and the upper half and the plate move the other
//! way: the same test seen from the lower half. Contact mechanics cannot tell the two apart;
//! PFC's local damping, which acts on each body's velocity in the world frame, can, so
//! comparing them measures what the damping adds (docs/direct-shear.md). The shear
//! displacement is always that of the lower half relative to the upper.
//!
//! The side walls reach `max_shear_m` + a margin beyond both ends so they cover the moving half.

use ballast_contact::WallGeometry;
use ballast_core::Vec3;
use ballast_solver::{WallDef, World};

/// Which half of the box moves while shearing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MovingHalf {
    /// The lower half moves at +v, the upper half is fixed (the laboratory test).
    #[default]
    Lower,
    /// The upper half and the top plate move at −v, the lower half is fixed.
    Upper,
}

impl MovingHalf {
    /// Velocities (lower half, upper half and plate) along x for relative shear velocity `v`.
    pub fn velocities_m_s(self, v_m_s: f64) -> (f64, f64) {
        match self {
            MovingHalf::Lower => (v_m_s, 0.0),
            MovingHalf::Upper => (0.0, -v_m_s),
        }
    }

    /// `lower` or `upper`, as in the scene.
    pub fn name(self) -> &'static str {
        match self {
            MovingHalf::Lower => "lower",
            MovingHalf::Upper => "upper",
        }
    }
}

/// Geometry of the two-half box.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShearBox {
    /// Length L along the shear direction, m.
    pub length_m: f64,
    /// Width B, m.
    pub width_m: f64,
    /// Height H of the two halves together, m (the shear plane is at H/2).
    pub height_m: f64,
    /// Largest shear displacement the walls must cover, m.
    pub max_shear_m: f64,
    /// Height of the upper walls above H, m (room for a loose specimen and dilation).
    pub headroom_m: f64,
}

/// Indices of the box's walls in the world.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShearBoxWalls {
    /// Floor, end x = 0, end x = L, side y = 0, side y = B, flange; all move together.
    pub lower: [usize; 6],
    /// End x = 0, end x = L, side y = 0, side y = B, flange; fixed.
    pub upper: [usize; 5],
    /// Top plate.
    pub plate: usize,
}

/// Forces measured on the box at one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BoxForces {
    /// F_S: horizontal (x) force of the bodies on the upper box walls and the plate, N
    /// (seed 001, Eq. 2).
    pub shear_force_n: f64,
    /// N: vertical force of the bodies on the plate (the servo load), N.
    pub plate_load_n: f64,
    /// Shear displacement δ of the lower half, m.
    pub shear_displacement_m: f64,
    /// Height of the top plate, m.
    pub plate_z_m: f64,
}

fn rect(center: Vec3, normal: Vec3, u: Vec3, hu: f64, hv: f64, material: usize) -> WallDef {
    WallDef {
        geometry: WallGeometry::Rectangle {
            center,
            normal,
            u,
            half_extents: [hu, hv],
            // the faces of a steel box: nothing passes through them
            one_sided: true,
        },
        material,
        velocity_m_s: Vec3::zeros(),
    }
}

impl ShearBox {
    /// Check the geometry; the error names the field.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [
            ("length_m", self.length_m),
            ("width_m", self.width_m),
            ("height_m", self.height_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("box.{name} must be > 0 (got {v})"));
            }
        }
        if !(self.max_shear_m.is_finite()
            && self.max_shear_m >= 0.0
            && self.max_shear_m < self.length_m)
        {
            return Err(format!(
                "shear displacement must be in [0, box length) (got {} m)",
                self.max_shear_m
            ));
        }
        Ok(())
    }

    /// The walls of the box (appended after `first_index` existing walls) with the top plate
    /// at height `plate_z_m`, and their indices.
    pub fn walls(
        &self,
        material: usize,
        first_index: usize,
        plate_z_m: f64,
    ) -> (Vec<WallDef>, ShearBoxWalls) {
        let (l, b, h) = (self.length_m, self.width_m, self.height_m);
        let ext = self.max_shear_m + 0.05 * l;
        let top = h + self.headroom_m;
        let hu = 0.5 * (top - 0.5 * h); // half height of the upper walls
        let zu = 0.5 * h + hu;
        let (x, y, z) = (Vec3::x(), Vec3::y(), Vec3::z());
        let w = vec![
            // lower half
            rect(
                Vec3::new(l / 2.0, b / 2.0, 0.0),
                z,
                x,
                l / 2.0,
                b / 2.0,
                material,
            ),
            rect(
                Vec3::new(0.0, b / 2.0, h / 4.0),
                x,
                y,
                b / 2.0,
                h / 4.0,
                material,
            ),
            rect(
                Vec3::new(l, b / 2.0, h / 4.0),
                -x,
                y,
                b / 2.0,
                h / 4.0,
                material,
            ),
            rect(
                Vec3::new(l / 2.0, 0.0, h / 4.0),
                y,
                x,
                l / 2.0 + ext,
                h / 4.0,
                material,
            ),
            rect(
                Vec3::new(l / 2.0, b, h / 4.0),
                -y,
                x,
                l / 2.0 + ext,
                h / 4.0,
                material,
            ),
            rect(
                Vec3::new(-ext / 2.0, b / 2.0, h / 2.0),
                z,
                x,
                ext / 2.0,
                b / 2.0,
                material,
            ),
            // upper half
            rect(Vec3::new(0.0, b / 2.0, zu), x, y, b / 2.0, hu, material),
            rect(Vec3::new(l, b / 2.0, zu), -x, y, b / 2.0, hu, material),
            rect(
                Vec3::new(l / 2.0, 0.0, zu),
                y,
                x,
                l / 2.0 + ext,
                hu,
                material,
            ),
            rect(
                Vec3::new(l / 2.0, b, zu),
                -y,
                x,
                l / 2.0 + ext,
                hu,
                material,
            ),
            rect(
                Vec3::new(l + ext / 2.0, b / 2.0, h / 2.0),
                -z,
                x,
                ext / 2.0,
                b / 2.0,
                material,
            ),
            // top plate
            rect(
                Vec3::new(l / 2.0, b / 2.0, plate_z_m),
                -z,
                x,
                l / 2.0,
                b / 2.0,
                material,
            ),
        ];
        let f = first_index;
        let idx = ShearBoxWalls {
            lower: [f, f + 1, f + 2, f + 3, f + 4, f + 5],
            upper: [f + 6, f + 7, f + 8, f + 9, f + 10],
            plate: f + 11,
        };
        (w, idx)
    }
}

impl ShearBoxWalls {
    /// Move the lower half at `vx` m/s along x (0 stops it).
    pub fn set_lower_velocity(&self, world: &mut World, vx_m_s: f64) {
        for &k in &self.lower {
            world.walls[k].velocity_m_s = Vec3::new(vx_m_s, 0.0, 0.0);
        }
    }

    /// Move the upper half's walls and the top plate at `vx` m/s along x (0 stops them); the
    /// plate keeps its vertical (servo) velocity.
    pub fn set_upper_velocity(&self, world: &mut World, vx_m_s: f64) {
        for &k in &self.upper {
            world.walls[k].velocity_m_s = Vec3::new(vx_m_s, 0.0, 0.0);
        }
        world.walls[self.plate].velocity_m_s.x = vx_m_s;
    }

    /// Move the top plate at `vz` m/s (upward positive); its horizontal velocity is that of
    /// the upper half ([`ShearBoxWalls::set_upper_velocity`]).
    pub fn set_plate_velocity(&self, world: &mut World, vz_m_s: f64) {
        world.walls[self.plate].velocity_m_s.z = vz_m_s;
    }

    /// Height of the top plate, m.
    pub fn plate_z_m(&self, world: &World) -> f64 {
        world.walls[self.plate].geometry.point().z
    }

    /// Shear displacement of the lower half relative to the upper half, m (the floor starts
    /// at x = L/2, the upper end wall at x = 0).
    pub fn shear_displacement_m(&self, world: &World, bx: &ShearBox) -> f64 {
        world.walls[self.lower[0]].geometry.point().x
            - 0.5 * bx.length_m
            - world.walls[self.upper[0]].geometry.point().x
    }

    /// Forces on the box at the last step.
    pub fn measure(&self, world: &World, bx: &ShearBox) -> BoxForces {
        let shear: f64 = self
            .upper
            .iter()
            .chain(std::iter::once(&self.plate))
            .map(|&k| world.walls[k].force_n.x)
            .sum();
        BoxForces {
            shear_force_n: shear,
            plate_load_n: world.walls[self.plate].force_n.z,
            shear_displacement_m: self.shear_displacement_m(world, bx),
            plate_z_m: self.plate_z_m(world),
        }
    }
}

/// The full-size box of seed 001 (300 × 300 × 200 mm, sheared 37 mm), for tests.
#[cfg(test)]
pub(crate) fn seed_001_box() -> ShearBox {
    ShearBox {
        length_m: 0.3,
        width_m: 0.3,
        height_m: 0.2,
        max_shear_m: 0.037,
        headroom_m: 0.1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn walls_enclose_the_box() {
        let bx = seed_001_box();
        bx.validate().unwrap();
        let (w, idx) = bx.walls(0, 0, 0.25);
        assert_eq!(w.len(), 12);
        assert_eq!(idx.plate, 11);
        // The floor is at z = 0 facing up, the plate at 0.25 facing down.
        assert_eq!(w[0].geometry.normal(), Vec3::z());
        assert_eq!(w[11].geometry.normal(), -Vec3::z());
        assert!((w[11].geometry.point().z - 0.25).abs() < 1e-15);
        let bad = ShearBox {
            max_shear_m: 0.5,
            ..bx
        };
        assert!(bad.validate().is_err());
    }

    #[test]
    fn either_half_moves_at_the_relative_velocity() {
        // The lower half at +v, or the upper half at −v: the same relative motion.
        for half in [MovingHalf::Lower, MovingHalf::Upper] {
            let (lower, upper) = half.velocities_m_s(0.2);
            assert_eq!(lower - upper, 0.2, "{half:?}");
            assert!(lower == 0.0 || upper == 0.0);
        }
        assert_eq!(MovingHalf::default(), MovingHalf::Lower);
        #[derive(serde::Deserialize)]
        struct T {
            moving_half: MovingHalf,
        }
        let t: T = toml::from_str("moving_half = \"upper\"").unwrap();
        assert_eq!(t.moving_half, MovingHalf::Upper);
        assert_eq!(MovingHalf::Upper.name(), "upper");
        assert!(toml::from_str::<T>("moving_half = \"top\"").is_err());
    }
}
