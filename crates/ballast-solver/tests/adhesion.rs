//! The adhesive law in motion, against closed forms: a sphere hanging under a ceiling by its
//! DMT pull 2π·w·r, an undamped adhesive impact (its duration and restitution), and the energy
//! ledger of an adhesive packing.

mod common;
use common::*;

use std::f64::consts::PI;

use ballast_contact::Law;
use ballast_core::{Material, Vec3};
use ballast_solver::{BodyDef, World};

const R: f64 = 0.005;
const KN: f64 = 1e5;
const G: f64 = 9.81;

fn sticky(w: f64, mu: f64, zeta: f64) -> Material {
    let mut m = material("clay", KN, KN, mu, zeta);
    m.adhesion_j_m2 = w;
    m
}

/// A sphere just touching a ceiling (plane z = 0, bodies below) under gravity, the ceiling
/// adhesive with work of adhesion `w`, local damping 0.7.
fn hanging(w: f64) -> World {
    let mut b = builder(
        vec![material("ball", KN, KN, 0.5, 0.0), sticky(w, 0.5, 0.0)],
        2e-5,
    );
    b.gravity_m_s2 = Vec3::new(0.0, 0.0, -G);
    b.local_damping = 0.7;
    b.bodies
        .push(BodyDef::sphere(R, 0, Vec3::new(0.0, 0.0, -R + 1e-8)));
    b.walls.push(plane(Vec3::zeros(), -Vec3::z(), 1));
    b.build().unwrap()
}
#[test]
fn a_sphere_hangs_under_a_ceiling_when_its_pull_off_force_exceeds_its_weight() {
    let weight = sphere_mass(R, 2500.0) * G;
    let k = KN / 2.0; // sphere and ceiling in series
                      // F_a = 2π·w·r: twice the weight holds it at δ = (F_a − m·g)/k; half the weight drops it.
    let w_hold = 2.0 * weight / (2.0 * PI * R);
    let mut held = hanging(w_hold);
    assert_eq!(held.pair_law(0, 1), Law::Adhesive);
    for _ in 0..20_000 {
        held.step().unwrap();
    }
    let delta = held.bodies.pos[0].z + R;
    let expected = (2.0 * weight - weight) / k;
    // local damping has taken out the ringing (20 000 steps, about 300 periods); what is
    // left is round-off on a 2.6e-7 m overlap
    assert!(
        (delta - expected).abs() < 1e-6 * expected,
        "δ = {delta:e}, expected {expected:e}"
    );
    let on_wall = held.snapshot_walls()[0].force_n;
    // the sphere pulls the ceiling down by its weight
    assert!((on_wall.z + weight).abs() < 1e-6 * weight, "{on_wall:?}");

    let mut dropped = hanging(0.5 * weight / (2.0 * PI * R));
    for _ in 0..2_000 {
        dropped.step().unwrap();
    }
    // 0.04 s of fall once detached (local damping slows a free fall by α, so only the sign
    // and the distance are asserted: it left the ceiling)
    assert!(dropped.snapshot_contacts().is_empty());
    assert!(
        dropped.bodies.pos[0].z < -R - 1e-4,
        "{}",
        dropped.bodies.pos[0].z
    );
}

/// Two equal adhesive spheres approaching head-on at `v` each, undamped and frictionless.
fn head_on(w: f64, v: f64) -> World {
    let mut b = builder(vec![sticky(w, 0.0, 0.0)], 1.0);
    let m = sphere_mass(R, 2500.0);
    let period = 2.0 * PI * (0.5 * m / (0.5 * KN)).sqrt();
    b.time_step = ballast_solver::timestep::TimeStep::Fixed(period / 4000.0);
    b.bodies.push(sphere_at(
        R,
        0,
        Vec3::new(-R - 1e-6, 0.0, 0.0),
        Vec3::x() * v,
    ));
    b.bodies.push(sphere_at(
        R,
        0,
        Vec3::new(R + 1e-6, 0.0, 0.0),
        -Vec3::x() * v,
    ));
    b.build().unwrap()
}

#[test]
fn an_undamped_adhesive_impact_lasts_its_closed_form_time_and_returns_its_speed() {
    // m*·δ'' = −(k·δ − F_a) while δ > 0: δ(t) = δ₀ + A·sin(ωt − φ) with δ₀ = F_a/k,
    // A = √(δ₀² + (v_rel/ω)²), so the contact lasts (π + 2·asin(δ₀/A))/ω, longer than the
    // π/ω of the plain spring, and the potential being zero at first touch the pair leaves
    // with its approach speed. Tolerances as in tests/impact.rs: start and end to one step
    // each (±2Δt), energy error O(Δt/T).
    let v = 0.05;
    let m_star = 0.5 * sphere_mass(R, 2500.0);
    let k = 0.5 * KN;
    let omega = (k / m_star).sqrt();
    // δ₀ = v_rel/ω: asin(1/√2) = π/4, so the contact lasts 1.5·π/ω
    let pull = k * 2.0 * v / omega;
    let w_adh = pull / (2.0 * PI * (R / 2.0));
    let mut world = head_on(w_adh, v);
    let dt = world.dt_s;
    let duration = contact_duration_s(&mut world, 100_000);
    let expected = 1.5 * PI / omega;
    assert!(
        (duration - expected).abs() <= 2.0 * dt,
        "{duration} vs {expected}"
    );
    let v_after = world.bodies.vel[1].x - world.bodies.vel[0].x;
    let e = v_after / (2.0 * v);
    assert!((e - 1.0).abs() < 1e-3, "restitution {e}");
}

#[test]
fn a_slow_damped_adhesive_pair_sticks() {
    // With a dashpot the pair loses the energy it needs to climb out of the well
    // (depth F_a²/(2k) against ½m*v²): it stays together, at δ₀ = F_a/k.
    let mut b = builder(vec![sticky(5.0, 0.5, 0.3)], 1e-5);
    b.bodies
        .push(sphere_at(R, 0, Vec3::new(-R, 0.0, 0.0), Vec3::x() * 1e-3));
    b.bodies
        .push(sphere_at(R, 0, Vec3::new(R, 0.0, 0.0), -Vec3::x() * 1e-3));
    let mut w = b.build().unwrap();
    for _ in 0..20_000 {
        w.step().unwrap();
    }
    let pull = 2.0 * PI * 5.0 * (R / 2.0);
    let delta = 2.0 * R - (w.bodies.pos[1].x - w.bodies.pos[0].x);
    let expected = pull / (0.5 * KN);
    assert!(
        (delta - expected).abs() < 1e-6 * expected,
        "δ = {delta:e}, expected {expected:e}"
    );
    let c = w.snapshot_contacts();
    assert_eq!(c.len(), 1);
}

#[test]
fn the_ledger_of_adhesive_collisions_closes() {
    // Spheres in a box without gravity, launched at up to 0.1 m/s, frictional and damped: they
    // meet, stick and form clusters. The adhesion's potential is booked with the springs
    // (½kδ² − F_a·δ), so kinetic + rotational + strain + dissipated stays the initial kinetic
    // energy (1 %, as tests/conservation.rs). With w = 60 J/m² a sphere–sphere well, F_a²/(2k) ≈ 8 µJ,
    // is twice a sphere's kinetic energy (≈ 4 µJ), so the stored energy ends negative (−3.7
    // times the initial kinetic energy): without the adhesion's potential in the ledger it would
    // be positive and the residual several hundred per cent.
    let rock = sticky(60.0, 0.5, 0.2);
    let wall = material("wall", 1e7, 1e7, 0.5, 0.2);
    let mut b = sphere_drop(
        vec![rock, wall],
        ballast_solver::timestep::TimeStep::Fixed(2.5e-6),
        [4, 4, 3],
        0.0,
    );
    b.gravity_m_s2 = Vec3::zeros();
    b.local_damping = 0.0;
    let mut w = b.build().unwrap();
    let e0 = w.energy();
    while w.time_s < 0.3 {
        w.step().unwrap();
    }
    let e = w.energy();
    let residual = (e.balance_j() - e0.balance_j()) / e0.kinetic_j;
    let pulling = w
        .snapshot_contacts()
        .iter()
        .filter(|c| c.normal_force_n < 0.0)
        .count();
    assert!(pulling > 0, "no contact in tension");
    assert!(
        e.strain_j < -0.05 * e0.kinetic_j,
        "stored {:e} J of {:e} J",
        e.strain_j,
        e0.kinetic_j
    );
    assert!(residual.abs() < 0.01, "residual {:.3} %", 100.0 * residual);
}
