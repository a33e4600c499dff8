//! Pieces of the unit tests' scenes.

use std::sync::Arc;

use ballast_contact::WallGeometry;
use ballast_core::{ClumpTemplate, Material, Quat, Rng, Vec3};

use crate::{BodyDef, WallDef, WorldBuilder};

/// A material of density 2650 kg/m³ without dashpot, rolling friction or adhesion (the
/// linear law's pairs go in lanes and sweep).
pub(crate) fn undamped(name: &str, kn_n_m: f64, ks_n_m: f64, friction: f64) -> Material {
    Material {
        name: name.into(),
        density_kg_m3: 2650.0,
        kn_n_m,
        ks_n_m,
        friction,
        damping_ratio: 0.0,
        rolling_friction: 0.0,
        adhesion_j_m2: 0.0,
    }
}

/// A clump of two spheres of radius `radius_m`, centres `±offset_m` on the x axis.
pub(crate) fn sphere_pair(offset_m: f64, radius_m: f64) -> Arc<ClumpTemplate> {
    Arc::new(
        ClumpTemplate::from_spheres(
            "pair",
            &[
                ([-offset_m, 0.0, 0.0], radius_m),
                ([offset_m, 0.0, 0.0], radius_m),
            ],
        )
        .with_union_mass_properties(32),
    )
}

/// A random offset of up to `amplitude_m` along each axis.
pub(crate) fn jitter(rng: &mut ballast_core::Rng, amplitude_m: f64) -> ballast_core::Vec3 {
    let mut c = || rng.range(-amplitude_m, amplitude_m);
    ballast_core::Vec3::new(c(), c(), c())
}

/// About 4 000 spheres of radii 1.5–6 mm (and a clump in every 25 bodies of the lower half,
/// so that chunks of free spheres alone and chunks with clumps both occur) on a jittered
/// lattice closer than their diameters, moving at random, under gravity in a box of planes
/// with a lid moving down; every pair of the linear law without dashpots.
pub(crate) fn swept_box(local_damping: f64) -> WorldBuilder {
    let mut rng = Rng::new(5);
    let mut b = WorldBuilder::default();
    let rock = b.material(undamped("rock", 2e6, 1e6, 0.5));
    let steel = b.material(undamped("steel", 4e6, 2e6, 0.3));
    let template = sphere_pair(2e-3, 3e-3);
    let (nx, ny, nz) = (16, 16, 16);
    let pitch = 9e-3;
    for k in 0..nx * ny * nz {
        let c = Vec3::new(
            (k % nx) as f64 + 0.5,
            ((k / nx) % ny) as f64 + 0.5,
            (k / (nx * ny)) as f64 + 0.5,
        ) * pitch
            + jitter(&mut rng, 5e-4);
        let mut def = if k % 25 == 7 && k < nx * ny * nz / 2 {
            let q = Quat::from_euler_angles(rng.range(0.0, 3.0), rng.range(0.0, 3.0), 0.0);
            BodyDef::clump(template.clone(), rock, c, q)
        } else {
            // A few big ones among many small: pairs reach far in the body order.
            let r = if k % 9 == 0 {
                6e-3
            } else {
                rng.range(1.5e-3, 4.8e-3)
            };
            BodyDef::sphere(r, rock, c)
        };
        def.velocity_m_s = Vec3::new(rng.normal(), rng.normal(), rng.normal()) * 0.3;
        def.angular_velocity_rad_s = Vec3::new(rng.normal(), rng.normal(), rng.normal()) * 20.0;
        b.bodies.push(def);
    }
    // The floor, the four sides, and a lid coming down.
    let l = 16.0 * pitch;
    let faces = [
        (Vec3::zeros(), Vec3::z(), 0.0),
        (Vec3::zeros(), Vec3::x(), 0.0),
        (Vec3::zeros(), Vec3::y(), 0.0),
        (Vec3::repeat(l), -Vec3::x(), 0.0),
        (Vec3::repeat(l), -Vec3::y(), 0.0),
        (Vec3::repeat(l), -Vec3::z(), -0.3),
    ];
    b.walls = faces
        .into_iter()
        .map(|(point, normal, speed)| WallDef {
            geometry: WallGeometry::Plane { point, normal },
            material: steel,
            velocity_m_s: Vec3::new(0.0, 0.0, speed),
        })
        .collect();
    b.gravity_m_s2 = Vec3::new(0.0, 0.0, -9.81);
    b.local_damping = local_damping;
    b.max_overlap_fraction = 1.0;
    b
}
