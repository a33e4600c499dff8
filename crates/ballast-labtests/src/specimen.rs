//! A prepared specimen: every particle's shape, size, position and orientation, saved as JSON
//! so the same specimen can be sheared at several normal stresses.

use std::path::Path;
use std::sync::Arc;

use ballast_boundary::{ShearBox, ShearBoxWalls};
use ballast_core::{ClumpTemplate, Material, Quat, Vec3};
use ballast_solver::{timestep::TimeStep, BodyDef, World, WorldBuilder};
use nalgebra::Quaternion;
use serde::{Deserialize, Serialize};

use crate::scaling::scale_template;

/// One particle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpecimenParticle {
    /// Index into [`Specimen::templates`]; `None` for a sphere.
    pub template: Option<usize>,
    /// Length scale of the template, or the radius (m) of a sphere.
    pub scale: f64,
    /// Centre of mass, m.
    pub position_m: [f64; 3],
    /// `[w, x, y, z]`, template frame → world.
    pub orientation: [f64; 4],
}

/// A prepared specimen in the box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Specimen {
    /// Box length L, m.
    pub length_m: f64,
    /// Box width B, m.
    pub width_m: f64,
    /// Box height H, m.
    pub height_m: f64,
    /// Height of the top plate at the end of preparation, m.
    pub plate_z_m: f64,
    /// Porosity achieved, 1 − V_solid/(L·B·plate height).
    pub porosity: f64,
    /// Unscaled templates the particles refer to.
    pub templates: Vec<ClumpTemplate>,
    /// The particles.
    pub particles: Vec<SpecimenParticle>,
    /// Positions of the geogrid's spheres when the specimen was prepared around one (in the
    /// order of [`crate::geogrid::Geogrid::spheres`]), m.
    #[serde(default)]
    pub geogrid_positions_m: Option<Vec<[f64; 3]>>,
}

impl Specimen {
    /// Write as JSON.
    pub fn save(&self, path: &Path) -> Result<(), String> {
        let text = serde_json::to_string(self).map_err(|e| e.to_string())?;
        std::fs::write(path, text)
            .map_err(|e| format!("{}: cannot write specimen: {e}", path.display()))
    }

    /// Read a specimen written by [`Specimen::save`].
    pub fn load(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read specimen: {e}", path.display()))?;
        serde_json::from_str(&text)
            .map_err(|e| format!("{}: invalid specimen: {e}", path.display()))
    }

    /// Total solid volume, m³ (the templates' true volumes).
    pub fn solid_volume_m3(&self) -> f64 {
        self.particles
            .iter()
            .map(|p| match p.template {
                Some(t) => self.templates[t].mass_properties().volume_m3 * p.scale.powi(3),
                None => 4.0 / 3.0 * std::f64::consts::PI * p.scale.powi(3),
            })
            .sum()
    }

    /// Volume of the particles' sphere unions, m³ (overlaps counted once): what the DEM
    /// particles occupy, and what a porosity from pebble volumes counts. Below
    /// [`Specimen::solid_volume_m3`] by the templates' volume coverage.
    pub fn sphere_union_volume_m3(&self) -> f64 {
        let union: Vec<f64> = self
            .templates
            .iter()
            .map(|t| t.union_mass_properties(160).volume_m3)
            .collect();
        self.particles
            .iter()
            .map(|p| match p.template {
                Some(t) => union[t] * p.scale.powi(3),
                None => 4.0 / 3.0 * std::f64::consts::PI * p.scale.powi(3),
            })
            .sum()
    }

    /// Body definitions (material 0), scaled templates shared between equal sizes.
    pub fn body_defs(&self) -> Vec<BodyDef> {
        self.particles
            .iter()
            .map(|p| {
                let x = Vec3::from(p.position_m);
                let o = p.orientation;
                let q = Quat::from_quaternion(Quaternion::new(o[0], o[1], o[2], o[3]));
                match p.template {
                    Some(t) => BodyDef::clump(
                        Arc::new(scale_template(&self.templates[t], p.scale)),
                        0,
                        x,
                        q,
                    ),
                    None => BodyDef::sphere(p.scale, 0, x),
                }
            })
            .collect()
    }

    /// Counts of clumps and of their spheres (a single sphere counts as one of each).
    pub fn counts(&self) -> (usize, usize) {
        let spheres = self
            .particles
            .iter()
            .map(|p| p.template.map_or(1, |t| self.templates[t].spheres.len()))
            .sum();
        (self.particles.len(), spheres)
    }
}

/// Settings of a world in the box.
#[derive(Debug, Clone)]
pub struct BoxWorld {
    /// Particles' material (index 0).
    pub ballast: Material,
    /// Walls' material (index 1).
    pub walls: Material,
    /// Box.
    pub shear_box: ShearBox,
    /// PFC local damping.
    pub local_damping: f64,
    /// Fraction of the critical step.
    pub safety_factor: f64,
    /// Materials after the ballast and the walls (fines, geogrid), indices 2, 3, ….
    pub extra_materials: Vec<Material>,
}

impl BoxWorld {
    /// Build a world of `bodies` in the box with the plate at `plate_z_m`.
    pub fn build(
        &self,
        bodies: Vec<BodyDef>,
        plate_z_m: f64,
    ) -> Result<(World, ShearBoxWalls), String> {
        let (walls, idx) = self.shear_box.walls(1, 0, plate_z_m);
        let l = &self.shear_box;
        let m = 0.5 * l.length_m;
        let mut materials = vec![self.ballast.clone(), self.walls.clone()];
        materials.extend(self.extra_materials.iter().cloned());
        // A wall contact has the walls' dashpot, not the larger of the two (PFC: ball–facet
        // contacts have a model of their own): a dashpot on the plate answers the plate's
        // own speed and the particles' rattling at once, and σn then swings by several %.
        let pair_damping_ratios = (0..materials.len())
            .map(|k| ((k, 1), self.walls.damping_ratio))
            .collect();
        let b = WorldBuilder {
            materials,
            bodies,
            walls,
            gravity_m_s2: Vec3::new(0.0, 0.0, -9.81),
            local_damping: self.local_damping,
            time_step: TimeStep::SafetyFactor(self.safety_factor),
            pair_damping_ratios,
            domain_m: Some((
                Vec3::new(-l.max_shear_m - m, -m, -m),
                Vec3::new(
                    l.length_m + l.max_shear_m + m,
                    l.width_m + m,
                    2.0 * l.height_m + l.headroom_m + m,
                ),
            )),
            ..WorldBuilder::default()
        };
        let w = b.build().map_err(|e| e.to_string())?;
        Ok((w, idx))
    }
}

/// The specimen now in `world` (positions and orientations of its bodies).
pub fn specimen_from_world(world: &World, previous: &Specimen, plate_z_m: f64) -> Specimen {
    let mut s = previous.clone();
    for (k, p) in s.particles.iter_mut().enumerate() {
        let q = world.bodies.orientation(k);
        p.position_m = world.bodies.pos[k].into();
        p.orientation = [q.w, q.i, q.j, q.k];
    }
    s.plate_z_m = plate_z_m;
    s.porosity = 1.0 - s.solid_volume_m3() / (s.length_m * s.width_m * plate_z_m);
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two spheres of radius 1 m touching at one point: the union is their two volumes, which
    /// is what the union volume must count, whatever true volume the template gives.
    #[test]
    fn sphere_union_volume_counts_the_spheres_not_the_true_volume() {
        let mut t =
            ClumpTemplate::from_spheres("pair", &[([-1.0, 0.0, 0.0], 1.0), ([1.0, 0.0, 0.0], 1.0)]);
        t.volume_m3 = Some(10.0);
        let particle = |template, scale| SpecimenParticle {
            template,
            scale,
            position_m: [0.0; 3],
            orientation: [1.0, 0.0, 0.0, 0.0],
        };
        let s = Specimen {
            length_m: 1.0,
            width_m: 1.0,
            height_m: 1.0,
            plate_z_m: 1.0,
            porosity: 0.0,
            templates: vec![t],
            particles: vec![particle(Some(0), 0.5), particle(None, 0.25)],
            geogrid_positions_m: None,
        };
        let ball = 4.0 / 3.0 * std::f64::consts::PI;
        let union = 2.0 * ball * 0.125 + ball * 0.25f64.powi(3);
        assert!((s.sphere_union_volume_m3() - union).abs() < 1e-3 * union);
        let solid = 10.0 * 0.125 + ball * 0.25f64.powi(3);
        assert!((s.solid_volume_m3() - solid).abs() < 1e-12);
    }
}
