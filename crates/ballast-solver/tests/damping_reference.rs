//! Local damping against a moving reference ([`DampingReference`]): closed form for a body
//! in each layer, and Galilean invariance once the reference moves with the frame.

mod common;
use common::*;

use ballast_core::{Rng, Vec3};
use ballast_solver::{DampingReference, World};

const G: f64 = 9.81;

/// Two spheres falling freely under gravity with α = 0.4, one above a plane z = 0.5 whose
/// layer falls at 10 m/s, one below it in a layer at rest. Relative to its layer the upper
/// sphere rises (v − (−10) > 0), so the damping adds α·m·g to its weight: it falls at
/// (1 + α)·g. The lower one falls at (1 − α)·g, as in the world frame, after a first step
/// that starts from v = 0 (sign 0, no damping). Exact up to the round-off of n additions.
#[test]
fn each_body_is_damped_against_the_layer_that_holds_it() {
    let alpha = 0.4;
    let dt = 1e-4;
    let mut b = builder(vec![material("rock", 1e6, 1e6, 0.5, 0.0)], dt);
    b.gravity_m_s2 = Vec3::new(0.0, 0.0, -G);
    b.local_damping = alpha;
    b.bodies
        .push(sphere_at(0.01, 0, Vec3::new(0.0, 0.0, 1.0), Vec3::zeros()));
    b.bodies
        .push(sphere_at(0.01, 0, Vec3::new(1.0, 0.0, 0.0), Vec3::zeros()));
    let mut w = b.build().unwrap();
    w.damping_reference = Some(DampingReference {
        plane_z_m: 0.5,
        below_m_s: Vec3::zeros(),
        above_m_s: Vec3::new(0.0, 0.0, -10.0),
    });
    let n = 400;
    for _ in 0..n {
        w.step().unwrap();
    }
    let upper = -(1.0 + alpha) * G * dt * n as f64;
    let lower = -G * dt - (1.0 - alpha) * G * dt * (n - 1) as f64;
    let v = &w.bodies.vel;
    assert!((v[0].z - upper).abs() < 1e-12, "{} against {upper}", v[0].z);
    assert!((v[1].z - lower).abs() < 1e-12, "{} against {lower}", v[1].z);
    // Both stayed in their layers: the upper sphere fell 0.079 m of its 0.5.
    assert!(w.bodies.pos[0].z > 0.5);
}

/// Twelve frictionless spheres colliding, α = 0.5. Frictionless: with friction the spins
/// start from exactly zero, the torques of the two frames differ by round-off (c − x of
/// shifted positions), and sign(ω) of a round-off spin decides whether α·|T| is taken off:
/// a jump of PFC's damping itself that no reference can remove.
fn colliding(boost: Vec3) -> World {
    let mut rng = Rng::new(11);
    let mut b = builder(vec![material("rock", 1e6, 1e6, 0.0, 0.0)], 2e-5);
    b.local_damping = 0.5;
    for i in 0..12 {
        let x = Vec3::new(
            (i % 3) as f64 * 0.021,
            ((i / 3) % 2) as f64 * 0.021,
            (i / 6) as f64 * 0.021,
        );
        let v = -(x - Vec3::new(0.021, 0.0105, 0.0105)) * 10.0
            + Vec3::new(
                rng.range(-0.2, 0.2),
                rng.range(-0.2, 0.2),
                rng.range(-0.2, 0.2),
            )
            + boost;
        b.bodies.push(sphere_at(0.01, 0, x, v));
    }
    b.build().unwrap()
}

/// Seen from a frame moving at −u, every velocity gains u. World-frame local damping then
/// damps other velocities and changes the motion; damped against a reference that moves at
/// u as well, the motion is the same relative to the frame, to round-off. The tolerance: a
/// position of order 0.05 m shifted by u·t of order 4e-3 m rounds at 1e-17 m per step, and a
/// thousand steps of contacts amplify that to about 1e-13 m (measured), far below 1e-9 m;
/// world-frame damping moves the spheres by about 5e-3 m.
#[test]
fn damping_against_a_reference_that_moves_with_the_frame_is_galilean_invariant() {
    let u = Vec3::new(0.3, -0.2, 0.1);
    let steps = 1000;
    let run = |boost: Vec3, reference: Option<Vec3>| {
        let mut w = colliding(boost);
        w.damping_reference = reference.map(|r| DampingReference {
            plane_z_m: 0.0105,
            below_m_s: r,
            above_m_s: r,
        });
        let mut touched = 0;
        for _ in 0..steps {
            w.step().unwrap();
            touched += w.snapshot_contacts().len();
        }
        assert!(touched > 200, "the spheres must collide ({touched})");
        let t = w.time_s;
        let x: Vec<Vec3> = w.bodies.pos.iter().map(|x| x - boost * t).collect();
        let v: Vec<Vec3> = w.bodies.vel.iter().map(|v| v - boost).collect();
        (x, v, w.bodies.omega.clone())
    };
    let rest = run(Vec3::zeros(), None);
    // A reference at rest is the world frame, to the bit.
    assert_eq!(run(Vec3::zeros(), Some(Vec3::zeros())), rest);
    let carried = run(u, Some(u));
    let world_frame = run(u, None);
    let gap = |a: &(Vec<Vec3>, Vec<Vec3>, Vec<Vec3>)| {
        a.0.iter()
            .zip(&rest.0)
            .map(|(p, q)| (p - q).norm())
            .fold(0.0, f64::max)
    };
    assert!(
        gap(&carried) < 1e-9,
        "carried reference: {:.3e} m",
        gap(&carried)
    );
    assert!(
        gap(&world_frame) > 1e-3,
        "world-frame damping must see the boost: {:.3e} m",
        gap(&world_frame)
    );
}
