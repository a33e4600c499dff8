//! Shared set-up for the kernel's closed-form tests.
#![allow(dead_code)]

use std::sync::Arc;

use ballast_contact::WallGeometry;
use ballast_core::{ClumpTemplate, Material, Rng, Vec3};
use ballast_solver::timestep::TimeStep;
use ballast_solver::{BodyDef, WallDef, World, WorldBuilder};

pub fn material(name: &str, kn: f64, ks: f64, mu: f64, zeta: f64) -> Material {
    Material {
        name: name.into(),
        density_kg_m3: 2500.0,
        kn_n_m: kn,
        ks_n_m: ks,
        friction: mu,
        damping_ratio: zeta,
        rolling_friction: 0.0,
        adhesion_j_m2: 0.0,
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

/// A sphere of radius `r_m` (material 0, `ball`) resting at its static overlap on a plane
/// through the origin inclined at θ about y (material 1, `floor`), under gravity 9.81 m/s²,
/// with time step `dt`.
pub fn sphere_on_slope(
    theta: f64,
    r_m: f64,
    ball: Material,
    floor: Material,
    dt: f64,
) -> WorldBuilder {
    let g = 9.81;
    let k = ball.kn_n_m * floor.kn_n_m / (ball.kn_n_m + floor.kn_n_m);
    let m = sphere_mass(r_m, ball.density_kg_m3);
    let (n, _) = slope(theta);
    let delta = m * g * theta.cos() / k;
    let mut b = builder(vec![ball, floor], dt);
    b.gravity_m_s2 = Vec3::new(0.0, 0.0, -g);
    b.bodies.push(BodyDef::sphere(r_m, 0, n * (r_m - delta)));
    b.walls.push(plane(Vec3::zeros(), n, 1));
    b
}

/// A plane inclined at θ about y: its unit normal and the unit vector down the slope.
pub fn slope(theta: f64) -> (Vec3, Vec3) {
    let n = Vec3::new(theta.sin(), 0.0, theta.cos());
    let down = Vec3::new(theta.cos(), 0.0, -theta.sin());
    (n, down)
}

/// `n[0] × n[1] × n[2]` spheres (radius 4–5.5 mm, material 0) on a 12 mm lattice above a
/// floor, in a square box of plane walls (material 1), under gravity; random horizontal
/// velocities up to 0.1 m/s and, when `spin_rad_s` > 0, random spins up to it.
pub fn sphere_drop(
    materials: Vec<Material>,
    step: TimeStep,
    n: [usize; 3],
    spin_rad_s: f64,
) -> WorldBuilder {
    let mut rng = Rng::new(11);
    let mut b = builder(materials, 1.0);
    b.time_step = step;
    b.gravity_m_s2 = Vec3::new(0.0, 0.0, -9.81);
    let l = 0.012 * n[0] as f64;
    for i in 0..n[0] {
        for j in 0..n[1] {
            for k in 0..n[2] {
                let x = Vec3::new(
                    0.012 * (i as f64 + 0.5) - l / 2.0,
                    0.012 * (j as f64 + 0.5) - l / 2.0,
                    0.01 + 0.012 * k as f64,
                );
                let mut d = sphere_at(
                    rng.range(0.004, 0.0055),
                    0,
                    x,
                    Vec3::new(rng.range(-0.1, 0.1), rng.range(-0.1, 0.1), 0.0),
                );
                if spin_rad_s > 0.0 {
                    d.angular_velocity_rad_s = Vec3::new(
                        rng.range(-spin_rad_s, spin_rad_s),
                        rng.range(-spin_rad_s, spin_rad_s),
                        rng.range(-spin_rad_s, spin_rad_s),
                    );
                }
                b.bodies.push(d);
            }
        }
    }
    b.walls.push(plane(Vec3::zeros(), Vec3::z(), 1));
    for (p, n) in [
        (Vec3::new(-l / 2.0, 0.0, 0.0), Vec3::x()),
        (Vec3::new(l / 2.0, 0.0, 0.0), -Vec3::x()),
        (Vec3::new(0.0, -l / 2.0, 0.0), Vec3::y()),
        (Vec3::new(0.0, l / 2.0, 0.0), -Vec3::y()),
    ] {
        b.walls.push(plane(p, n, 1));
    }
    b
}

/// Linear momentum, angular momentum about the origin (Σ m·x × v + R·I·Rᵀ·ω) and Σ|m·v|, the
/// scale a round-off test compares with.
pub fn momenta(w: &World) -> (Vec3, Vec3, f64) {
    let b = &w.bodies;
    let (mut p, mut l, mut scale) = (Vec3::zeros(), Vec3::zeros(), 0.0);
    for k in 0..b.len() {
        let mv = b.vel[k] * b.mass[k];
        p += mv;
        scale += mv.norm();
        let q = b.q_wp[k];
        let spin = q.transform_vector(
            &q.inverse_transform_vector(&b.omega[k])
                .component_mul(&b.inertia[k]),
        );
        l += b.pos[k].cross(&mv) + spin;
    }
    (p, l, scale)
}

/// Step until the first contact opens again; how long it lasted, s (start and end each
/// resolved to one step).
pub fn contact_duration_s(world: &mut World, max_steps: usize) -> f64 {
    let (mut start, mut end) = (None, None);
    for _ in 0..max_steps {
        world.step().unwrap();
        let touching = !world.snapshot_contacts().is_empty();
        if touching && start.is_none() {
            start = Some(world.time_s);
        }
        if !touching && start.is_some() {
            end = Some(world.time_s);
            break;
        }
    }
    end.expect("the contact did not end") - start.expect("no contact")
}
