//! Normal and oblique impacts against their closed forms.
//!
//! A linear spring contact between masses with reduced mass m* lasts π·√(m*/k) and, undamped,
//! gives restitution 1; with a dashpot of critical ratio ζ the restitution is
//! exp(−πζ/√(1−ζ²)). Tolerances: contact start and end are resolved to one step each, so the
//! duration is known to ±2Δt; with Δt = T/2000 that is 1e-3 relative. Leapfrog's frequency
//! error is O((ωΔt)²) ≈ 2.5e-6, negligible.

mod common;
use common::*;

use ballast_core::Vec3;
use ballast_solver::World;

const R: f64 = 0.01;
const KN: f64 = 1e6;

struct Impact {
    duration_s: f64,
    v_before: Vec3,
    v_after: Vec3,
    w_after: Vec3,
}

/// Run until the contact opens again; record duration and the velocities of body 0 (and the
/// relative velocity for two bodies).
fn run(world: &mut World, relative: bool) -> Impact {
    let rel = |w: &World| {
        if relative {
            w.bodies.vel[1] - w.bodies.vel[0]
        } else {
            w.bodies.vel[0]
        }
    };
    let v_before = rel(world);
    let duration_s = contact_duration_s(world, 200_000);
    Impact {
        duration_s,
        v_before,
        v_after: rel(world),
        w_after: world.bodies.omega[0],
    }
}

fn two_spheres(zeta: f64) -> (World, f64) {
    let mat = material("glass", KN, KN, 0.5, zeta);
    let m = sphere_mass(R, 2500.0);
    let k = KN / 2.0; // series
    let m_star = m / 2.0;
    let t = std::f64::consts::PI * (m_star / k).sqrt();
    let mut b = builder(vec![mat], t / 2000.0);
    b.bodies.push(sphere_at(
        R,
        0,
        Vec3::new(-R - 1e-5, 0.0, 0.0),
        Vec3::new(0.1, 0.0, 0.0),
    ));
    b.bodies.push(sphere_at(
        R,
        0,
        Vec3::new(R + 1e-5, 0.0, 0.0),
        Vec3::new(-0.1, 0.0, 0.0),
    ));
    (b.build().unwrap(), t)
}

#[test]
fn two_sphere_undamped_duration_and_restitution() {
    let (mut w, t) = two_spheres(0.0);
    let dt = w.dt_s;
    let imp = run(&mut w, true);
    assert!(
        (imp.duration_s - t).abs() <= 2.0 * dt,
        "duration {} vs {}",
        imp.duration_s,
        t
    );
    let e = -imp.v_after.x / imp.v_before.x;
    // energy error of a step-resolved contact is O(Δt/T) = 5e-4
    assert!((e - 1.0).abs() < 1e-3, "e = {e}");
}

#[test]
fn two_sphere_damped_restitution() {
    for zeta in [0.1, 0.3, 0.6] {
        let (mut w, t) = two_spheres(zeta);
        let dt = w.dt_s;
        let imp = run(&mut w, true);
        let e = -imp.v_after.x / imp.v_before.x;
        let expected = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        assert!(
            (e - expected).abs() < 2e-3,
            "ζ = {zeta}: e = {e}, expected {expected}"
        );
        // damped duration π/ω_d with ω_d = ω·√(1−ζ²)
        let td = t / (1.0 - zeta * zeta).sqrt();
        assert!(
            (imp.duration_s - td).abs() <= 3.0 * dt,
            "ζ = {zeta}: duration {} vs {td}",
            imp.duration_s
        );
    }
}

fn sphere_on_wall(zeta: f64, mu: f64, v: Vec3) -> (World, f64) {
    let ball = material("glass", KN, KN, mu, zeta);
    let wall = material("steel", 4.0 * KN, 4.0 * KN, mu, zeta);
    let k = KN * 4.0 * KN / (5.0 * KN);
    let m = sphere_mass(R, 2500.0);
    let t = std::f64::consts::PI * (m / k).sqrt();
    let mut b = builder(vec![ball, wall], t / 2000.0);
    b.bodies
        .push(sphere_at(R, 0, Vec3::new(0.0, 0.0, R + 1e-5), v));
    b.walls.push(plane(Vec3::zeros(), Vec3::z(), 1));
    (b.build().unwrap(), t)
}

#[test]
fn sphere_wall_impact_duration_and_restitution() {
    let (mut w, t) = sphere_on_wall(0.0, 0.5, Vec3::new(0.0, 0.0, -0.2));
    let dt = w.dt_s;
    let imp = run(&mut w, false);
    assert!(
        (imp.duration_s - t).abs() <= 2.0 * dt,
        "duration {} vs {t}",
        imp.duration_s
    );
    assert!((imp.v_after.z / 0.2 - 1.0).abs() < 1e-3);
    let zeta = 0.25;
    let (mut w, _) = sphere_on_wall(zeta, 0.5, Vec3::new(0.0, 0.0, -0.2));
    let imp = run(&mut w, false);
    let expected = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
    assert!((imp.v_after.z / 0.2 - expected).abs() < 2e-3);
}

#[test]
fn oblique_impact_in_gross_sliding() {
    // vt ≫ (7/2)·μ(1+e)·vn, so the contact slides throughout.
    let (mu, vn, vt) = (0.1, 0.2, 1.0);
    let (mut w, _) = sphere_on_wall(0.0, mu, Vec3::new(vt, 0.0, -vn));
    let imp = run(&mut w, false);
    let e = imp.v_after.z / vn;
    let dvt = vt - imp.v_after.x;
    let expected_dvt = mu * (1.0 + e) * vn;
    // the impulse is μ∫Fn dt exactly when sliding; tolerance covers the O(Δt) ends
    assert!(
        (dvt / expected_dvt - 1.0).abs() < 5e-3,
        "Δvt {dvt} vs {expected_dvt}"
    );
    let expected_w = 5.0 * mu * (1.0 + e) * vn / (2.0 * R);
    // friction on the bottom pushes −x, spinning the ball about +y (topspin)
    assert!(
        (imp.w_after.y / expected_w - 1.0).abs() < 5e-3,
        "ω {} vs {expected_w}",
        imp.w_after.y
    );
    assert!(imp.w_after.x.abs() < 1e-9 && imp.w_after.z.abs() < 1e-9);
}

/// A pair's damping ratio set apart from the combined max(ζ1, ζ2): the sphere bounces off the
/// wall with the restitution of the pair's ζ, and a ζ above the combined one (which the
/// critical time step allows for) or for a material that does not exist is refused by name.
#[test]
fn pair_damping_ratio_replaces_the_combined_one() {
    let restitution = |pair: Option<f64>| {
        let ball = material("glass", KN, KN, 0.5, 0.3);
        let wall = material("steel", 4.0 * KN, 4.0 * KN, 0.5, 0.0);
        let k = KN * 4.0 * KN / (5.0 * KN);
        let t = std::f64::consts::PI * (sphere_mass(R, 2500.0) / k).sqrt();
        let mut b = builder(vec![ball, wall], t / 2000.0);
        b.bodies.push(sphere_at(
            R,
            0,
            Vec3::new(0.0, 0.0, R + 1e-5),
            Vec3::new(0.0, 0.0, -0.2),
        ));
        b.walls.push(plane(Vec3::zeros(), Vec3::z(), 1));
        b.pair_damping_ratios = pair.map(|z| ((1, 0), z)).into_iter().collect();
        let mut w = b.build().unwrap();
        assert_eq!(w.pair_parameters(0, 1), w.pair_parameters(1, 0));
        run(&mut w, false).v_after.z / 0.2
    };
    let e = |zeta: f64| (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
    assert!((restitution(None) - e(0.3)).abs() < 2e-3);
    assert!((restitution(Some(0.1)) - e(0.1)).abs() < 2e-3);
    assert!((restitution(Some(0.0)) - 1.0).abs() < 1e-3);

    let refused = |pair: ((usize, usize), f64)| {
        let mut b = builder(vec![material("glass", KN, KN, 0.5, 0.3)], 1e-6);
        b.pair_damping_ratios = vec![pair];
        b.build().unwrap_err().to_string()
    };
    let above = refused(((0, 0), 0.5));
    assert!(
        above.contains("(0, 0)") && above.contains("[0, 0.3]"),
        "{above}"
    );
    assert!(refused(((0, 0), -0.1)).contains("must be in"));
    assert!(refused(((0, 2), 0.1)).contains("no such material"));
}
