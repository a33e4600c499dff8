//! Shared set-up for the kernel's closed-form tests.
#![allow(dead_code)]

use std::sync::Arc;

use ballast_contact::WallGeometry;
use ballast_core::{ClumpTemplate, Material, Vec3};
use ballast_solver::timestep::TimeStep;
use ballast_solver::{BodyDef, WallDef, WorldBuilder};

pub fn material(name: &str, kn: f64, ks: f64, mu: f64, zeta: f64) -> Material {
    Material {
        name: name.into(),
        density_kg_m3: 2500.0,
        kn_n_m: kn,
        ks_n_m: ks,
        friction: mu,
        damping_ratio: zeta,
    }
}

pub fn builder(materials: Vec<Material>, dt: f64) -> WorldBuilder {
    WorldBuilder {
        materials,
        time_step: TimeStep::Fixed(dt),
        ..WorldBuilder::default()
    }
}

pub fn sphere_mass(r: f64, density: f64) -> f64 {
    density * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
}

pub fn plane(point: Vec3, normal: Vec3, material: usize) -> WallDef {
    WallDef {
        geometry: WallGeometry::Plane {
            point,
            normal: normal.normalize(),
        },
        material,
        velocity_m_s: Vec3::zeros(),
    }
}

pub fn template(name: &str, spheres: &[([f64; 3], f64)]) -> Arc<ClumpTemplate> {
    Arc::new(ClumpTemplate::from_spheres(name, spheres))
}

pub fn sphere_at(r: f64, mat: usize, x: Vec3, v: Vec3) -> BodyDef {
    let mut d = BodyDef::sphere(r, mat, x);
    d.velocity_m_s = v;
    d
}
