//! A sphere and a flat clump on an inclined plane under gravity.
//!
//! Sphere: rolls without slip at (5/7)·g·sinθ when μ ≥ (2/7)·tanθ, else slides at
//! g(sinθ − μcosθ). Flat clump: static when tanθ < μ, else slides at g(sinθ − μcosθ).
//! The acceleration is read from the distance travelled from rest, a = 2s/t²; the shear
//! spring's stretch (~1e-8 m) and the damped start-up oscillation are far below the 0.5 %
//! tolerance on s ≈ 5 cm.

mod common;
use common::*;

use ballast_core::{Quat, Vec3};
use ballast_solver::BodyDef;
use nalgebra::Unit;

const G: f64 = 9.81;

fn run_sphere(theta: f64, mu: f64) -> (f64, f64) {
    let r = 0.01;
    let mat = material("ball", 1e6, 1e6, mu, 0.3);
    let floor = material("floor", 1e7, 1e7, mu, 0.3);
    let (n, down) = slope(theta);
    let b = sphere_on_slope(theta, r, mat, floor, 2e-5);
    let mut w = b.build().unwrap();
    let x0 = w.bodies.pos[0];
    let t_end = 0.2;
    while w.time_s < t_end {
        w.step().unwrap();
    }
    let s = (w.bodies.pos[0] - x0).dot(&down);
    let a = 2.0 * s / (w.time_s * w.time_s);
    // spin about the axis n × down (rolling: ω·R = v)
    let axis = n.cross(&down);
    let v = w.bodies.vel[0].dot(&down);
    (a, w.bodies.omega[0].dot(&axis) * r / v)
}

#[test]
fn sphere_rolls_without_slip_when_friction_suffices() {
    let theta = 20f64.to_radians();
    let mu = 0.5; // ≥ (2/7)·tan 20° = 0.104
    let (a, roll) = run_sphere(theta, mu);
    let expected = 5.0 / 7.0 * G * theta.sin();
    assert!(
        (a / expected - 1.0).abs() < 5e-3,
        "a = {a}, expected {expected}"
    );
    assert!((roll - 1.0).abs() < 5e-3, "ωR/v = {roll}");
}

#[test]
fn sphere_slides_when_friction_is_short() {
    let theta = 30f64.to_radians();
    let mu = 0.1; // < (2/7)·tan 30° = 0.165
    let (a, roll) = run_sphere(theta, mu);
    let expected = G * (theta.sin() - mu * theta.cos());
    assert!(
        (a / expected - 1.0).abs() < 5e-3,
        "a = {a}, expected {expected}"
    );
    assert!(
        roll < 0.9,
        "a sliding sphere spins slower than rolling: ωR/v = {roll}"
    );
}

fn run_tile(theta: f64, mu: f64) -> f64 {
    let r = 0.005;
    let mut spheres = Vec::new();
    for i in -1..=1 {
        for j in -1..=1 {
            spheres.push(([i as f64 * 0.008, j as f64 * 0.008, 0.0], r));
        }
    }
    let tile = template("tile", &spheres);
    let mat = material("rock", 1e6, 1e6, mu, 0.3);
    let floor = material("floor", 1e7, 1e7, mu, 0.3);
    let k = 1e6 * 1e7 / 1.1e7;
    let (n, down) = slope(theta);
    let mp = tile.mass_properties();
    let m = 2500.0 * mp.volume_m3;
    let delta = m * G * theta.cos() / (9.0 * k);
    let q = Quat::from_axis_angle(&Unit::new_normalize(Vec3::y()), theta);
    let mut b = builder(vec![mat, floor], 1e-5);
    b.gravity_m_s2 = Vec3::new(0.0, 0.0, -G);
    b.bodies.push(BodyDef::clump(tile, 0, n * (r - delta), q));
    b.walls.push(plane(Vec3::zeros(), n, 1));
    let mut w = b.build().unwrap();
    let x0 = w.bodies.pos[0];
    while w.time_s < 0.2 {
        w.step().unwrap();
    }
    let s = (w.bodies.pos[0] - x0).dot(&down);
    2.0 * s / (w.time_s * w.time_s)
}

#[test]
fn flat_clump_stays_when_tan_theta_below_mu() {
    let theta = 20f64.to_radians();
    let a = run_tile(theta, 0.5);
    // elastic creep of the shear springs only: |s| < 1e-6 m ⇒ |a| < 5e-5 m/s²
    assert!(a.abs() < 5e-5, "a = {a}");
}

#[test]
fn flat_clump_slides_when_tan_theta_above_mu() {
    let theta = 20f64.to_radians();
    let mu = 0.2;
    let a = run_tile(theta, mu);
    let expected = G * (theta.sin() - mu * theta.cos());
    assert!(
        (a / expected - 1.0).abs() < 5e-3,
        "a = {a}, expected {expected}"
    );
}
