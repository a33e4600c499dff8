//! Newton's third law and frame invariance of the contact forces for any pair of clumps in any
//! orientation under the linear, rrlinear and adhesive laws (proptest), and the time-step checks.

mod common;
use common::*;

use std::sync::Arc;

use ballast_core::{ClumpTemplate, Quat, Vec3};
use ballast_solver::timestep::TimeStep;
use ballast_solver::{BodyDef, SolverError, World};
use nalgebra::Quaternion;
use proptest::prelude::*;

fn quat(q: [f64; 4]) -> Quat {
    Quat::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
}

fn world_spheres(t: &ClumpTemplate, x: Vec3, q: Quat) -> Vec<(Vec3, f64)> {
    let c = Vec3::from(t.mass_properties().centroid_m);
    t.spheres
        .iter()
        .map(|s| (x + q * (Vec3::from(s.center_m) - c), s.radius_m))
        .collect()
}

/// Distance along `u` that gives a largest sphere overlap of `depth`.
fn place(a: &[(Vec3, f64)], b0: &[(Vec3, f64)], u: Vec3, depth: f64) -> f64 {
    let max_overlap = |d: f64| {
        a.iter()
            .flat_map(|&(ca, ra)| {
                b0.iter()
                    .map(move |&(cb, rb)| ra + rb - (cb + u * d - ca).norm())
            })
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let (mut lo, mut hi) = (0.0, 0.2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if max_overlap(mid) > depth {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

#[derive(Debug)]
struct Pair {
    ta: Arc<ClumpTemplate>,
    tb: Arc<ClumpTemplate>,
    qa: Quat,
    qb: Quat,
    xb: Vec3,
    v: [Vec3; 4],
    /// Work of adhesion, J/m² (0: the linear law; > 0: the adhesive law).
    adhesion: f64,
    /// Rolling friction μ_r (> 0: rolling resistance too).
    rolling: f64,
}

fn build(p: &Pair, rot: Quat, shift: Vec3) -> World {
    let mut rock = material("rock", 1e6, 5e5, 0.4, 0.1);
    rock.adhesion_j_m2 = p.adhesion;
    rock.rolling_friction = p.rolling;
    let mut b = builder(vec![rock], 2e-6);
    let mut add = |t: &Arc<ClumpTemplate>, x: Vec3, q: Quat, v: Vec3, w: Vec3| {
        let mut d = BodyDef::clump(t.clone(), 0, rot * x + shift, rot * q);
        d.velocity_m_s = rot * v;
        d.angular_velocity_rad_s = rot * w;
        b.bodies.push(d);
    };
    add(&p.ta, Vec3::zeros(), p.qa, p.v[0], p.v[1]);
    add(&p.tb, p.xb, p.qb, p.v[2], p.v[3]);
    b.build().unwrap()
}

/// Step three times; return positions before the last step and the forces/torques of it.
fn forces(w: &mut World) -> ([Vec3; 2], [Vec3; 2], [Vec3; 2]) {
    w.step().unwrap();
    w.step().unwrap();
    let x = [w.bodies.pos[0], w.bodies.pos[1]];
    w.step().unwrap();
    (
        x,
        [w.bodies.force[0], w.bodies.force[1]],
        [w.bodies.torque[0], w.bodies.torque[1]],
    )
}

fn arb_template() -> impl Strategy<Value = Arc<ClumpTemplate>> {
    prop::collection::vec(
        (
            (-6e-3..6e-3f64, -6e-3..6e-3f64, -6e-3..6e-3f64),
            3e-3..6e-3f64,
        ),
        1..5,
    )
    .prop_map(|s| {
        template(
            "t",
            &s.into_iter()
                .map(|((x, y, z), r)| ([x, y, z], r))
                .collect::<Vec<_>>(),
        )
    })
}

fn arb_unit_quat() -> impl Strategy<Value = Quat> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("non-zero", |(a, b, c, d)| {
            a * a + b * b + c * c + d * d > 1e-3
        })
        .prop_map(|(a, b, c, d)| quat([a, b, c, d]))
}

fn arb_vec(s: f64) -> impl Strategy<Value = Vec3> {
    (-s..s, -s..s, -s..s).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn arb_pair() -> impl Strategy<Value = Pair> {
    (
        arb_template(),
        arb_template(),
        arb_unit_quat(),
        arb_unit_quat(),
        arb_vec(1.0).prop_filter("direction", |u| u.norm() > 0.1),
        1e-5..1e-4f64,
        (arb_vec(0.05), arb_vec(5.0), arb_vec(0.05), arb_vec(5.0)),
        (
            prop_oneof![Just(0.0), 0.0..50.0f64],
            prop_oneof![Just(0.0), 0.0..0.5f64],
        ),
    )
        .prop_map(
            |(ta, tb, qa, qb, u, depth, (va, wa, vb, wb), (adhesion, rolling))| {
                let u = u.normalize();
                let a = world_spheres(&ta, Vec3::zeros(), qa);
                let b0 = world_spheres(&tb, Vec3::zeros(), qb);
                let d = place(&a, &b0, u, depth);
                Pair {
                    ta,
                    tb,
                    qa,
                    qb,
                    xb: u * d,
                    v: [va, wa, vb, wb],
                    adhesion,
                    rolling,
                }
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn newtons_third_law_for_any_pair(p in arb_pair()) {
        let mut w = build(&p, Quat::identity(), Vec3::zeros());
        let (x, f, t) = forces(&mut w);
        let scale = f[0].norm().max(f[1].norm());
        prop_assume!(scale > 0.0);
        prop_assert!((f[0] + f[1]).norm() <= 1e-12 * scale, "ΣF = {:?}", f[0] + f[1]);
        // total moment about the origin vanishes: torques about each centre plus x × F
        let m = x[0].cross(&f[0]) + t[0] + x[1].cross(&f[1]) + t[1];
        prop_assert!(m.norm() <= 1e-12 * scale * 0.05, "ΣM = {:?}", m);
    }

    #[test]
    fn contact_forces_are_frame_invariant(p in arb_pair(), rot in arb_unit_quat(), shift in arb_vec(10.0)) {
        let mut a = build(&p, Quat::identity(), Vec3::zeros());
        let mut b = build(&p, rot, shift);
        let (_, fa, ta) = forces(&mut a);
        let (_, fb, tb) = forces(&mut b);
        let scale = fa[0].norm().max(1e-30);
        for k in 0..2 {
            // rounding of positions near |shift| = 10 m limits agreement to ~1e-15·10/δ
            prop_assert!((fb[k] - rot * fa[k]).norm() <= 1e-6 * scale, "F {k}: {:?} vs {:?}", fb[k], rot * fa[k]);
            prop_assert!((tb[k] - rot * ta[k]).norm() <= 1e-6 * scale * 0.02, "T {k}");
        }
    }
}

#[test]
fn time_step_above_critical_is_refused_with_both_numbers() {
    let mut b = builder(vec![material("glass", 1e6, 1e6, 0.5, 0.0)], 1.0);
    b.bodies.push(BodyDef::sphere(0.01, 0, Vec3::zeros()));
    b.bodies
        .push(BodyDef::sphere(0.002, 0, Vec3::new(0.1, 0.0, 0.0)));
    let m = sphere_mass(0.002, 2500.0);
    let k = 0.5e6; // glass–glass in series
    let guaranteed = 0.2 * 2.0 * (m / k).sqrt();
    b.time_step = TimeStep::Fixed(guaranteed);
    let w = b.build().expect("one fifth of 2√(m/k) is always accepted");
    let critical = w.critical_dt_s;
    b.time_step = TimeStep::Fixed(critical * 1.01);
    match b.build() {
        Err(e @ SolverError::TimeStepTooLarge { .. }) => {
            let text = e.to_string();
            assert!(
                text.contains(&format!("{:e}", critical * 1.01))
                    && text.contains(&format!("{critical:e}")),
                "{text}"
            );
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    b.time_step = TimeStep::SafetyFactor(0.25);
    assert!((b.build().unwrap().dt_s / (0.25 * critical) - 1.0).abs() < 1e-12);
}

#[test]
fn a_run_that_goes_unstable_stops_and_says_where() {
    // Soft contact, fast approach: the overlap passes half a radius and the run stops.
    let mut b = builder(vec![material("soft", 10.0, 10.0, 0.5, 0.0)], 1e-4);
    b.bodies.push(sphere_at(
        0.01,
        0,
        Vec3::new(-0.0101, 0.0, 0.0),
        Vec3::new(5.0, 0.0, 0.0),
    ));
    b.bodies.push(sphere_at(
        0.01,
        0,
        Vec3::new(0.0101, 0.0, 0.0),
        Vec3::new(-5.0, 0.0, 0.0),
    ));
    let mut w = b.build().unwrap();
    let err = (0..1000).find_map(|_| w.step().err()).expect("must stop");
    let text = err.to_string();
    assert!(
        text.contains("spheres 0 (body 0) and 1 (body 1)") && text.contains("overlap"),
        "{text}"
    );
    // a body leaving the domain is named too
    let mut b = builder(vec![material("glass", 1e6, 1e6, 0.5, 0.0)], 1e-5);
    b.domain_m = Some((Vec3::repeat(-1.0), Vec3::repeat(1.0)));
    b.bodies.push(sphere_at(
        0.01,
        0,
        Vec3::new(0.99, 0.0, 0.0),
        Vec3::new(10.0, 0.0, 0.0),
    ));
    let mut w = b.build().unwrap();
    let err = (0..10_000).find_map(|_| w.step().err()).expect("must stop");
    assert!(err.to_string().contains("body 0 left the domain"), "{err}");
}

/// A body whose state turns non-finite stops the step that moves it, and the message names
/// the first such body in body order, whatever chunk of the body pass it is in (each chunk
/// looks for it only when the sum of its states is not finite), and is not a fixed body's.
#[test]
fn a_body_that_turns_non_finite_is_named() {
    let world = || {
        let mut b = builder(vec![material("glass", 1e6, 1e6, 0.5, 0.0)], 1e-6);
        for k in 0..900 {
            let c = Vec3::new((k % 30) as f64, (k / 30) as f64, 0.0) * 0.05;
            b.bodies.push(sphere_at(0.01, 0, c, Vec3::zeros()));
        }
        b.gravity_m_s2 = Vec3::zeros();
        let mut w = b.build().unwrap();
        w.step().unwrap();
        w
    };
    for (bad, value) in [
        (vec![437], f64::NAN),
        (vec![612, 23], f64::INFINITY),
        (vec![899], -f64::INFINITY),
    ] {
        let mut w = world();
        for &k in &bad {
            w.bodies.vel[k].y = value;
        }
        let text = w
            .step()
            .expect_err("a non-finite body stops the step")
            .to_string();
        let first = bad.iter().min().unwrap();
        assert!(
            text.contains(&format!("body {first} has a non-finite")),
            "{bad:?}: {text}"
        );
    }
    // A spin alone turns the body's state non-finite too.
    let mut w = world();
    w.bodies.omega[300].z = f64::NAN;
    let text = w.step().expect_err("a NaN spin stops the step").to_string();
    assert!(text.contains("body 300"), "{text}");
}
