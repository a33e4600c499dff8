//! Pieces of the unit tests' scenes.

use std::sync::Arc;

use ballast_core::{ClumpTemplate, Material};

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
