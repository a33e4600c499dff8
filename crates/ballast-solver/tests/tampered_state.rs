//! The pair loop and the per-body sums read the sphere, body and contact arrays without a
//! bounds check per read, after checking once that the indices they hold fit. The state is
//! public, so research code can break those invariants between steps: the step must then stop
//! with a panic (from those checks, or from a checked read that sees the fault first), never
//! read out of bounds.

mod common;

use ballast_core::Vec3;
use common::*;

/// Two touching spheres on a floor: every array the pair loop reads is in use.
fn touching_pair() -> ballast_solver::World {
    let mut b = builder(vec![material("glass", 1e5, 1e5, 0.5, 0.0)], 1e-6);
    b.bodies = vec![
        sphere_at(0.01, 0, Vec3::new(0.0, 0.0, 0.0099), Vec3::zeros()),
        sphere_at(0.01, 0, Vec3::new(0.0199, 0.0, 0.0099), Vec3::zeros()),
    ];
    b.walls = vec![plane(Vec3::zeros(), Vec3::z(), 0)];
    b.gravity_m_s2 = Vec3::new(0.0, 0.0, -9.81);
    let mut w = b.build().unwrap();
    w.step().unwrap();
    assert_eq!(w.candidate_pairs(), 1);
    w
}

#[test]
fn an_untouched_world_steps() {
    let mut w = touching_pair();
    for _ in 0..10 {
        w.step().unwrap();
    }
}

#[test]
#[should_panic]
fn a_sphere_pointing_past_the_bodies_stops_the_step() {
    let mut w = touching_pair();
    w.spheres.body[1] = 7;
    let _ = w.step();
}

#[test]
#[should_panic]
fn sphere_arrays_of_different_lengths_stop_the_step() {
    let mut w = touching_pair();
    w.spheres.pos.pop();
    let _ = w.step();
}

#[test]
#[should_panic(expected = "body arrays of different lengths")]
fn body_arrays_of_different_lengths_stop_the_step() {
    let mut w = touching_pair();
    w.bodies.omega.pop();
    let _ = w.step();
}

#[test]
fn spheres_added_between_steps_get_new_neighbour_lists() {
    let mut w = touching_pair();
    let rebuilds = w.rebuilds();
    let s = &mut w.spheres;
    s.body.push(0);
    s.radius.push(0.01);
    s.offset.push(Vec3::zeros());
    s.pos.push([0.0, 0.0, 0.05]);
    s.material.push(0);
    w.step().unwrap();
    assert!(w.rebuilds() > rebuilds);
}
