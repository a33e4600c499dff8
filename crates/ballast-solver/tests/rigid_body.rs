//! A torque-free asymmetric clump: world angular momentum and kinetic energy are conserved, and
//! rotation about the intermediate principal axis is unstable while the other two are stable
//! (the tennis-racket theorem).

mod common;
use common::*;

use std::sync::Arc;

use ballast_core::{ClumpTemplate, Quat, Vec3};
use ballast_solver::{BodyDef, World};

/// A template with principal moments 1 : 2 : 3 (per unit density) along the template axes.
fn racket() -> Arc<ClumpTemplate> {
    let mut t = (*template(
        "racket",
        &[([0.0, 0.0, 0.0], 0.01), ([0.012, 0.0, 0.0], 0.008)],
    ))
    .clone();
    t.volume_m3 = Some(4e-6);
    t.centroid_m = Some([0.0; 3]);
    t.inertia_per_density_m5 = Some([[1e-10, 0.0, 0.0], [0.0, 2e-10, 0.0], [0.0, 0.0, 3e-10]]);
    Arc::new(t)
}

fn free_clump(omega: Vec3, dt: f64) -> World {
    // soft material: nothing touches, and the critical step stays far above Δt
    let mut b = builder(vec![material("rock", 1e3, 1e3, 0.5, 0.0)], dt);
    let mut d = BodyDef::clump(racket(), 0, Vec3::zeros(), Quat::identity());
    d.angular_velocity_rad_s = omega;
    b.bodies.push(d);
    b.build().unwrap()
}

fn angular_momentum(w: &World) -> Vec3 {
    let (q, i) = (w.bodies.q_wp[0], w.bodies.inertia[0]);
    q.transform_vector(
        &q.inverse_transform_vector(&w.bodies.omega[0])
            .component_mul(&i),
    )
}

/// Body-frame angular velocity along the template axes.
fn body_omega(w: &World) -> Vec3 {
    w.bodies
        .orientation(0)
        .inverse_transform_vector(&w.bodies.omega[0])
}

#[test]
fn torque_free_clump_conserves_angular_momentum_and_energy() {
    let mut w = free_clump(Vec3::new(3.0, 5.0, 7.0), 1e-4);
    let l0 = angular_momentum(&w);
    let e0 = w.energy().rotational_j;
    for _ in 0..100_000 {
        w.step().unwrap();
    }
    let l = angular_momentum(&w);
    let e = w.energy().rotational_j;
    // the splitting conserves L exactly up to round-off (~1e-12 after 1e5 steps)
    assert!(
        (l - l0).norm() / l0.norm() < 1e-6,
        "ΔL/L = {}",
        (l - l0).norm() / l0.norm()
    );
    // energy error of the splitting is O((ωΔt)²) ≈ 1e-6, bounded, not drifting
    assert!(((e - e0) / e0).abs() < 1e-4, "ΔE/E = {}", (e - e0) / e0);
}

fn max_departure(axis: usize) -> (f64, f64) {
    let mut omega = Vec3::repeat(1e-3 * 10.0);
    omega[axis] = 10.0;
    let mut w = free_clump(omega, 1e-4);
    let (mut min_along, mut max_off) = (f64::INFINITY, 0.0f64);
    for _ in 0..50_000 {
        w.step().unwrap();
        let wb = body_omega(&w);
        min_along = min_along.min(wb[axis] / 10.0);
        let mut off = wb;
        off[axis] = 0.0;
        max_off = max_off.max(off.norm() / 10.0);
    }
    (min_along, max_off)
}

#[test]
fn intermediate_axis_is_unstable_the_others_stable() {
    let (along_min, off_min) = max_departure(0);
    let (along_mid, _) = max_departure(1);
    let (along_max, off_max) = max_departure(2);
    // stable axes: the perturbation (1.4e-3) stays of its own size
    assert!(
        along_min > 0.99 && off_min < 0.02,
        "minor axis: {along_min}, {off_min}"
    );
    assert!(
        along_max > 0.99 && off_max < 0.02,
        "major axis: {along_max}, {off_max}"
    );
    // intermediate axis: growth rate ω√((I3−I2)(I2−I1)/(I1 I3)) = 5.8 /s flips it within 5 s
    assert!(
        along_mid < -0.9,
        "intermediate axis never flipped: min ω2/ω0 = {along_mid}"
    );
}
