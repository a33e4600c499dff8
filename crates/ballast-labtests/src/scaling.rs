//! Scaling a clump template to a given volume (sphere → equal-volume clump).
//!
//! Scaling every length by s scales sphere centres and radii by s, the volume by s³ and the
//! inertia per unit density (∫r² dV) by s⁵.

use ballast_core::{ClumpTemplate, TemplateSphere, Vec3};

/// The factor s that gives `template` the volume `volume_m3`: s = (V / V_template)^(1/3).
pub fn equal_volume_scale(template: &ClumpTemplate, volume_m3: f64) -> f64 {
    (volume_m3 / template.mass_properties().volume_m3).cbrt()
}

/// `template` with every length multiplied by `s` (mass properties scaled by s³ and s⁵).
pub fn scale_template(template: &ClumpTemplate, s: f64) -> ClumpTemplate {
    let mp = template.mass_properties();
    let i = mp.inertia_per_density_m5 * s.powi(5);
    ClumpTemplate {
        name: template.name.clone(),
        spheres: template
            .spheres
            .iter()
            .map(|t| TemplateSphere {
                center_m: [t.center_m[0] * s, t.center_m[1] * s, t.center_m[2] * s],
                radius_m: t.radius_m * s,
            })
            .collect(),
        volume_m3: Some(mp.volume_m3 * s * s * s),
        centroid_m: Some((mp.centroid_m * s).into()),
        inertia_per_density_m5: Some([
            [i[(0, 0)], i[(0, 1)], i[(0, 2)]],
            [i[(1, 0)], i[(1, 1)], i[(1, 2)]],
            [i[(2, 0)], i[(2, 1)], i[(2, 2)]],
        ]),
        frame: template.frame.clone(),
        fidelity: None,
        source: None,
        shape: None,
    }
}

/// Radius of the smallest sphere about the centroid that holds every sphere of `template`, m.
pub fn bounding_radius_m(template: &ClumpTemplate) -> f64 {
    let c = template.mass_properties().centroid_m;
    template
        .spheres
        .iter()
        .map(|s| (Vec3::from(s.center_m) - c).norm() + s.radius_m)
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;
    #[test]
    fn equal_volume_clump_scales_volume_and_inertia() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/templates/ballast9/rock05.json");
        let t = ClumpTemplate::from_json_file(&path).unwrap();
        let d: f64 = 0.02;
        let v = std::f64::consts::PI / 6.0 * d.powi(3);
        let s = equal_volume_scale(&t, v);
        let c = scale_template(&t, s);
        let (m0, m1) = (t.mass_properties(), c.mass_properties());
        assert!((m1.volume_m3 - v).abs() / v < 1e-12);
        let ratio = m1.inertia_per_density_m5[(0, 0)] / m0.inertia_per_density_m5[(0, 0)];
        assert!((ratio - s.powi(5)).abs() / ratio < 1e-12);
        assert!((bounding_radius_m(&c) - s * bounding_radius_m(&t)).abs() < 1e-12);
        assert!((c.spheres[0].radius_m - s * t.spheres[0].radius_m).abs() < 1e-15);
        c.validate().unwrap();
    }
}
