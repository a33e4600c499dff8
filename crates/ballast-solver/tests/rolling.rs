//! The rolling-resistance law (`rrlinear`) in the whole step: closed forms on an incline,
//! the energy it dissipates, momentum in a colliding cloud, and the critical step.
//!
//! A sphere rolling without slip on a plane inclined at θ, resisted by the limit moment
//! μ_r·r·F_n (R̄ = r against a wall, F_n = m·g·cosθ):
//! m·a = m·g·sinθ − F_f and I·α = F_f·r − μ_r·r·m·g·cosθ with a = α·r, I = (2/5)·m·r², so
//! a = (5/7)·g·(sinθ − μ_r·cosθ). It dissipates μ_r·m·g·cosθ per metre rolled, and stays at
//! rest when tanθ < μ_r.

mod common;
use common::*;

use ballast_contact::Law;
use ballast_core::{Rng, Vec3};
use ballast_solver::timestep::TimeStep;
use ballast_solver::{BodyDef, World};

const G: f64 = 9.81;
const R: f64 = 0.01;

/// A sphere of rolling friction `mu_r` at rest on the incline, optionally with the law of
/// the pair named.
fn incline(theta: f64, mu_r: f64, zeta: f64, law: Option<Law>) -> World {
    let mut ball = material("ball", 1e6, 1e6, 0.5, zeta);
    ball.rolling_friction = mu_r;
    let floor = material("floor", 1e7, 1e7, 0.5, zeta);
    let mut b = sphere_on_slope(theta, R, ball, floor, 2e-5);
    if let Some(l) = law {
        b.laws.push(((0, 1), l));
    }
    b.build().unwrap()
}

/// The incline after 0.2 s, and the distance rolled down the slope.
fn roll(theta: f64, mu_r: f64, zeta: f64, law: Option<Law>) -> (World, f64) {
    let mut w = incline(theta, mu_r, zeta, law);
    let x0 = w.bodies.pos[0];
    while w.time_s < 0.2 {
        w.step().unwrap();
    }
    let s = (w.bodies.pos[0] - x0).dot(&slope(theta).1);
    (w, s)
}

#[test]
fn a_resisted_sphere_rolls_at_five_sevenths_of_g_sin_less_mu_r_cos() {
    let (theta, mu_r) = (20f64.to_radians(), 0.1);
    let (w, s) = roll(theta, mu_r, 0.3, None);
    let a = 2.0 * s / (w.time_s * w.time_s);
    let expected = 5.0 / 7.0 * G * (theta.sin() - mu_r * theta.cos());
    assert!(
        (a / expected - 1.0).abs() < 5e-3,
        "a = {a}, expected {expected}"
    );
    // still rolling, not sliding: ω·R = v
    let (n, down) = slope(theta);
    let roll = w.bodies.omega[0].dot(&n.cross(&down)) * R / w.bodies.vel[0].dot(&down);
    assert!((roll - 1.0).abs() < 5e-3, "ωR/v = {roll}");
}

#[test]
fn the_pair_law_named_in_the_scene_wins_over_the_material() {
    // rolling friction on the material, but the scene asks for the plain linear law
    let theta = 20f64.to_radians();
    let (w, s) = roll(theta, 0.1, 0.3, Some(Law::Linear));
    let a = 2.0 * s / (w.time_s * w.time_s);
    let expected = 5.0 / 7.0 * G * theta.sin();
    assert!(
        (a / expected - 1.0).abs() < 5e-3,
        "a = {a}, expected {expected}"
    );
}

#[test]
fn rolling_dissipates_mu_r_m_g_cos_per_metre_and_the_ledger_closes() {
    // no dashpots: all that is lost is the rolling resistance (no slip at μ = 0.5)
    let (theta, mu_r) = (25f64.to_radians(), 0.15);
    let m = sphere_mass(R, 2500.0);
    let e0 = incline(theta, mu_r, 0.0, None).energy();
    let (w, s) = roll(theta, mu_r, 0.0, None);
    let e = w.energy();
    let released = e0.gravity_j - e.gravity_j;
    let expected = mu_r * m * G * theta.cos() * s;
    assert!(
        (e.friction_dissipated_j / expected - 1.0).abs() < 0.01,
        "rolling dissipated {} J, expected {expected} J",
        e.friction_dissipated_j
    );
    assert!(
        e.friction_dissipated_j > 0.3 * released,
        "the resistance must matter here"
    );
    let residual = (e.balance_j() - e0.balance_j()) / released;
    assert!(residual.abs() < 0.005, "ledger residual {residual}");
}

#[test]
fn a_sphere_stays_put_when_tan_theta_is_below_mu_r() {
    let theta = 10f64.to_radians(); // tan 10° = 0.176 < 0.25
    let (w, s) = roll(theta, 0.25, 0.3, None);
    // the rolling spring's elastic turn only: μ_r·F_n/(k_s·r) ≈ 3e-6 rad, s ≈ 3e-8 m
    assert!(s.abs() < 1e-6, "rolled {s} m");
    assert!(w.bodies.vel[0].norm() < 1e-4, "v = {}", w.bodies.vel[0]);
}

/// 27 spinning spheres converging on the origin, no walls, no gravity.
fn spinning_cloud(mu_r: f64) -> World {
    let mut rng = Rng::new(7);
    let mut rock = material("rock", 1e6, 1e6, 0.5, 0.2);
    rock.rolling_friction = mu_r;
    let mut b = builder(vec![rock], 1e-5);
    for i in 0..3 {
        for j in 0..3 {
            for l in 0..3 {
                let x = Vec3::new(i as f64, j as f64, l as f64) * 0.0205 - Vec3::repeat(0.0205);
                let mut d = BodyDef::sphere(rng.range(0.005, 0.009), 0, x);
                d.velocity_m_s = -x * 20.0;
                d.angular_velocity_rad_s = Vec3::new(
                    rng.range(-200.0, 200.0),
                    rng.range(-200.0, 200.0),
                    rng.range(-200.0, 200.0),
                );
                b.bodies.push(d);
            }
        }
    }
    b.build().unwrap()
}

#[test]
fn rolling_moments_keep_linear_and_angular_momentum() {
    let mut w = spinning_cloud(0.3);
    let mut plain = spinning_cloud(0.0);
    let (p0, l0, scale) = momenta(&w);
    for _ in 0..3000 {
        w.step().unwrap();
        plain.step().unwrap();
    }
    let (p, l, _) = momenta(&w);
    assert!((p - p0).norm() < 1e-12 * scale, "Δp = {}", (p - p0).norm());
    assert!(
        (l - l0).norm() < 1e-9 * l0.norm(),
        "ΔL = {} of {}",
        (l - l0).norm(),
        l0.norm()
    );
    // the moments acted: the spins differ from the cloud without them
    let diff: f64 = (0..w.bodies.len())
        .map(|k| (w.bodies.omega[k] - plain.bodies.omega[k]).norm())
        .sum();
    assert!(diff > 1.0, "rolling resistance changed nothing ({diff})");
}

#[test]
fn rolling_stiffness_lowers_the_critical_step_of_a_sphere_on_a_wall() {
    let critical = |mu_r: f64| {
        let mut ball = material("ball", 1e6, 1e6, 0.5, 0.0);
        ball.rolling_friction = mu_r;
        let mut b = builder(vec![ball, material("floor", 1e6, 1e6, 0.5, 0.0)], 1e-6);
        b.time_step = TimeStep::SafetyFactor(1.0);
        b.bodies.push(BodyDef::sphere(R, 0, Vec3::new(0.0, 0.0, R)));
        b.walls.push(plane(Vec3::zeros(), Vec3::z(), 1));
        b.build().unwrap().critical_dt_s
    };
    // ω² = k·(1/m + r²/I) + k·r²/I = (3.5 + 2.5)·k/m against 3.5·k/m
    let ratio = critical(0.0) / critical(0.2);
    assert!(
        (ratio - (6.0f64 / 3.5).sqrt()).abs() < 1e-12,
        "ratio {ratio}"
    );
}

/// 200 spinning spheres of rolling friction `mu_r` dropped into a box, no dashpots, no local
/// damping.
fn rolling_box(mu_r: f64, safety: f64) -> World {
    let mut rock = material("rock", 1e6, 1e6, 0.5, 0.0);
    rock.rolling_friction = mu_r;
    let wall = material("wall", 1e7, 1e7, 0.5, 0.0);
    sphere_drop(
        vec![rock, wall],
        TimeStep::SafetyFactor(safety),
        [5, 5, 8],
        50.0,
    )
    .build()
    .unwrap()
}

#[test]
fn a_resisted_packing_settles_and_its_ledger_closes() {
    let mut w = rolling_box(0.3, 0.25);
    let e0 = w.energy();
    let mut max_spin: f64 = 0.0;
    while w.time_s < 0.4 {
        w.step().unwrap();
        if w.step.is_multiple_of(500) {
            max_spin = w
                .bodies
                .omega
                .iter()
                .map(|o| o.norm())
                .fold(max_spin, f64::max);
        }
    }
    let e = w.energy();
    let released = e0.gravity_j - e.gravity_j + e0.kinetic_j + e0.rotational_j;
    let residual = (e.balance_j() - e0.balance_j()) / released;
    println!(
        "residual {:.3} %, kinetic at the end {:.2e} of released, largest spin {max_spin:.0} rad/s",
        100.0 * residual,
        (e.kinetic_j + e.rotational_j) / released
    );
    assert!(residual.abs() < 0.02, "ledger residual {residual}");
    assert!(max_spin < 200.0, "a sphere spun up to {max_spin} rad/s");
}

#[test]
fn a_restart_keeps_the_rolling_moments_to_the_bit() {
    let bits = |w: &World| -> Vec<u64> {
        (0..w.bodies.len())
            .flat_map(|k| {
                w.bodies.pos[k]
                    .iter()
                    .chain(w.bodies.omega[k].iter())
                    .map(|x| x.to_bits())
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    // a packing falling into its box: many contacts, each with a rolling moment
    let (mut whole, mut first) = (rolling_box(0.3, 0.25), rolling_box(0.3, 0.25));
    while first.time_s < 0.3 {
        whole.step().unwrap();
        first.step().unwrap();
    }
    let touching = first.snapshot_contacts().len();
    assert!(touching > 100, "restart in mid-fall ({touching} contacts)");
    let mut resumed = World::from_state(first.save_state());
    for _ in 0..1500 {
        whole.step().unwrap();
        resumed.step().unwrap();
    }
    assert_eq!(bits(&whole), bits(&resumed));
    // and the rolling moments mattered: a restart that dropped them would differ
    let mut plain = rolling_box(0.0, 0.25);
    while plain.step < whole.step {
        plain.step().unwrap();
    }
    assert_ne!(bits(&whole), bits(&plain));
}
