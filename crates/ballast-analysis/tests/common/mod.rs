//! Builders shared by the tests: bodies, contacts and contact sets sampled from the
//! Rothenburg–Bathurst distribution.
#![allow(dead_code)]

use ballast_analysis::polar::xz_tangent;
use ballast_core::{BodyKind, BodyRecord, ContactRecord, Rng, Vec3};

pub fn body(id: usize, kind: BodyKind, p: [f64; 3]) -> BodyRecord {
    BodyRecord {
        id,
        kind,
        material: "ballast".into(),
        position_m: Vec3::new(p[0], p[1], p[2]),
        volume_m3: 1e-4,
        ..Default::default()
    }
}

pub fn contact(i: usize, j: usize, normal: Vec3, fn_n: f64) -> ContactRecord {
    ContactRecord {
        i,
        j: Some(j),
        wall: None,
        point_m: Vec3::zeros(),
        normal: normal.normalize(),
        normal_force_n: fn_n,
        tangential_force_n: Vec3::zeros(),
    }
}

pub fn wall_contact(i: usize, wall: usize) -> ContactRecord {
    ContactRecord {
        i,
        j: None,
        wall: Some(wall),
        point_m: Vec3::zeros(),
        normal: -Vec3::z(),
        normal_force_n: 1.0,
        tangential_force_n: Vec3::zeros(),
    }
}

/// Parameters of a sampled contact set.
#[derive(Debug, Clone, Copy)]
pub struct Distribution {
    pub a: f64,
    pub theta_r: f64,
    pub f0: f64,
    pub a_n: f64,
    pub theta_n: f64,
    pub a_t: f64,
    pub theta_t: f64,
    /// Standard deviation of the force noise, relative to f0.
    pub noise: f64,
}

/// θ in [0, π) from E(θ) ∝ 1 + a cos 2(θ − θr), by rejection.
pub fn sample_theta(rng: &mut Rng, a: f64, theta_r: f64) -> f64 {
    loop {
        let t = rng.range(0.0, std::f64::consts::PI);
        if rng.uniform() * (1.0 + a) <= 1.0 + a * (2.0 * (t - theta_r)).cos() {
            return t;
        }
    }
}

/// `n` contacts whose x–z orientation follows E(θ), whose normal force has directional mean
/// f0[1 + a_n cos 2(θ − θn)] and shear force −f0 a_t sin 2(θ − θt), with noise; normals get a
/// random y component and a random sign (which body is i).
pub fn sample_contacts(rng: &mut Rng, d: &Distribution, n: usize) -> Vec<ContactRecord> {
    (0..n)
        .map(|k| {
            let t = sample_theta(rng, d.a, d.theta_r);
            let y = rng.range(-0.6, 0.6);
            let rho = (1.0 - y * y).sqrt();
            let fn_n = d.f0 * (1.0 + d.a_n * (2.0 * (t - d.theta_n)).cos())
                + d.noise * d.f0 * rng.normal();
            let shear =
                -d.f0 * d.a_t * (2.0 * (t - d.theta_t)).sin() + d.noise * d.f0 * rng.normal();
            let mut normal = Vec3::new(rho * t.cos(), y, rho * t.sin());
            let mut ft = xz_tangent(t) * shear + Vec3::new(0.0, d.noise * d.f0 * rng.normal(), 0.0);
            ft -= normal * ft.dot(&normal);
            if rng.uniform() < 0.5 {
                // the same contact seen from the other body
                normal = -normal;
                ft = -ft;
            }
            ContactRecord {
                i: 2 * k,
                j: Some(2 * k + 1),
                wall: None,
                point_m: Vec3::zeros(),
                normal,
                normal_force_n: fn_n,
                tangential_force_n: ft,
            }
        })
        .collect()
}

/// Difference of two axial angles (period π), radians in [0, π/2].
pub fn axial_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::PI);
    d.min(std::f64::consts::PI - d)
}
