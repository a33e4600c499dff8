//! The parallel bond against closed form (seed 003 Eq. 1–9): a bonded pair in tension, shear,
//! bending and twisting; breaking at the strength; a rib's axial stiffness; thread-count
//! determinism and restarts; frame invariance of the law.
//!
//! Sign conventions: n from sphere i to sphere j; forces and moments reported on j; F̄n > 0 in
//! compression; σ̄max tension positive.

mod common;

use ballast_contact::bond::{BondKinematics, BondParameters, BondState, ParallelBond};
use ballast_core::{Quat, Vec3};
use ballast_solver::{BodyDef, World};
use common::{builder, material};
use proptest::prelude::*;
use std::f64::consts::PI;

const R: f64 = 2e-3; // sphere radius, m (geogrid rib spheres, seed 003)
const GAP: f64 = 0.2e-3; // surface gap, m: the spheres never touch, so only the bond acts
const DT: f64 = 1e-7; // s
const KN: f64 = 4.52e9; // k̄n, Pa/m (seed 003 Table 1)
const KS: f64 = 2.0e9; // k̄s, Pa/m (different from k̄n so a mix-up shows)

fn params() -> BondParameters {
    BondParameters {
        radius_multiplier: 0.5,
        normal_stiffness_pa_m: KN,
        shear_stiffness_pa_m: KS,
        normal_strength_pa: f64::INFINITY,
        shear_strength_pa: f64::INFINITY,
    }
}

/// Bond radius and section of two R spheres: R̄ = 0.5·R.
fn section() -> (f64, f64, f64, f64) {
    let rb = 0.5 * R;
    (
        rb,
        PI * rb * rb,
        0.5 * PI * rb.powi(4),
        0.25 * PI * rb.powi(4),
    )
}

/// Two fixed spheres along z, bonded; `v_j`, `w_j`: prescribed motion of j.
fn pair(p: BondParameters, v_j: Vec3, w_j: Vec3) -> World {
    let mut b = builder(vec![material("grid", 5.91e6, 5.91e6, 0.47, 0.0)], DT);
    b.materials[0].density_kg_m3 = 972.0;
    let mut i = BodyDef::sphere(R, 0, Vec3::zeros());
    i.fixed = true;
    let mut j = BodyDef::sphere(R, 0, Vec3::new(0.0, 0.0, 2.0 * R + GAP));
    j.fixed = true;
    j.velocity_m_s = v_j;
    j.angular_velocity_rad_s = w_j;
    b.bodies = vec![i, j];
    let mut w = b.build().unwrap();
    assert_eq!(w.bond(0, 1, p).unwrap(), 0);
    w
}

fn run(w: &mut World, steps: usize) {
    for _ in 0..steps {
        w.step().unwrap();
    }
}

/// |a − b| ≤ tol·|b|.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs()
}

const STEPS: usize = 100;
/// A new bond takes its first update to learn its normal (the motion of that step happened
/// before it existed), so `STEPS` steps make `STEPS − 1` increments.
const INCREMENTS: f64 = (STEPS - 1) as f64;

#[test]
fn tension_force_is_kn_a_du() {
    let v = 1e-3;
    let mut w = pair(params(), Vec3::z() * v, Vec3::zeros());
    run(&mut w, STEPS);
    let (_, a, _, _) = section();
    let rec = w.snapshot_bonds()[0];
    let du = rec.length_m - rec.initial_length_m;
    // Closed form ΔF̄n = k̄n·A·Δu summed over the steps (tension negative). Tolerance: the sum
    // of 99 equal increments is exact to ~100 ulp (1e-14); the measured stretch is a
    // difference of two lengths ~4e-3 m for Δu = 1e-8 m, so its rounding is ~1e-10 relative.
    assert!(close(
        rec.normal_force_n,
        -KN * a * v * DT * INCREMENTS,
        1e-12
    ));
    assert!(close(rec.normal_force_n, -KN * a * du, 1e-8));
    let f = w.bodies.force[1];
    assert!(close(f.z, rec.normal_force_n, 1e-15) && f.x == 0.0 && f.y == 0.0);
    assert_eq!(w.bodies.force[0], -f, "action and reaction");
    assert!(rec.shear_force_n.norm() == 0.0 && rec.bending_moment_n_m.norm() == 0.0);
    // σ̄max = −F̄n/A (tension positive) = k̄n·Δu.
    assert!(close(
        rec.max_normal_stress_pa,
        KN * v * DT * INCREMENTS,
        1e-12
    ));
}

#[test]
fn shear_force_is_ks_a_du() {
    let v = 1e-3;
    let mut w = pair(params(), Vec3::x() * v, Vec3::zeros());
    run(&mut w, STEPS);
    let (_, a, _, _) = section();
    let rec = w.snapshot_bonds()[0];
    let expected = KS * a * v * DT * INCREMENTS;
    // j moves 1e-8 m sideways at 4.2e-3 m: the bond turns by θ ≈ 2.4e-6 rad. The tangential
    // part of v is v·cos θ and the stored force turns with the bond, so |F̄s| matches to
    // ~θ² = 6e-12; the normal force is of order k̄n·A·Δu²/L (the stretch is second order).
    assert!(close(rec.shear_force_n.norm(), expected, 1e-10));
    assert!(
        close(-rec.shear_force_n.x, expected, 1e-10),
        "opposes j's motion"
    );
    // Second order: at increment k = 1…K the bond has turned by θ_k = k·v·Δt/L, so j
    // separates at v·θ_k and F̄n = −k̄n·A·(vΔt)²·Σk/L = −k̄n·A·(vΔt)²·K(K+1)/(2L); the
    // neglected terms are O(θ²) relative.
    let l = rec.initial_length_m;
    let kk = INCREMENTS;
    let second_order = -KN * a * (v * DT).powi(2) * kk * (kk + 1.0) / (2.0 * l);
    assert!(close(rec.normal_force_n, second_order, 1e-4));
    // Moment on j of the shear force about j's centre, plus no bond moment.
    let t = w.bodies.torque[1];
    let c = rec.centre_m - w.bodies.pos[1];
    assert!((t - c.cross(&w.bodies.force[1])).norm() <= 1e-12 * t.norm().max(1e-30));
}

#[test]
fn bending_moment_is_kn_i_dtheta() {
    let om = 0.1; // rad/s about x, perpendicular to the bond
    let mut w = pair(params(), Vec3::zeros(), Vec3::x() * om);
    run(&mut w, STEPS);
    let (_, a, _, i) = section();
    let rec = w.snapshot_bonds()[0];
    let dtheta = om * DT * INCREMENTS;
    // Closed form M̄s = −k̄n·I·Δθ; the bond does not turn (centres fixed) and the mean spin
    // about n is zero, so only the rounding of 99 equal increments remains (1e-12).
    assert!(close(-rec.bending_moment_n_m.x, KN * i * dtheta, 1e-12));
    assert!(rec.bending_moment_n_m.y == 0.0 && rec.twisting_moment_n_m.norm() == 0.0);
    // j's surface point at the bond centre moves by ω × (c − x_j) = ω·(R + gap/2)·ŷ: the
    // bond also shears, F̄s = −k̄s·A·ω·(R + gap/2)·Δt per step.
    let arm = R + 0.5 * GAP;
    assert!(close(-rec.shear_force_n.y, KS * a * arm * dtheta, 1e-12));
    // σ̄max = |M̄s|·R̄/I.
    assert!(close(
        rec.max_normal_stress_pa,
        KN * dtheta * 0.5 * R,
        1e-12
    ));
}

#[test]
fn twisting_moment_is_ks_j_dtheta() {
    let om = 0.1; // rad/s about the bond axis z
    let mut w = pair(params(), Vec3::zeros(), Vec3::z() * om);
    run(&mut w, STEPS);
    let (rb, _, j, _) = section();
    let rec = w.snapshot_bonds()[0];
    let dtheta = om * DT * INCREMENTS;
    // Closed form M̄n = −k̄s·J·Δθ (the spin about n turns a vector along n into itself).
    assert!(close(-rec.twisting_moment_n_m.z, KS * j * dtheta, 1e-12));
    assert!(rec.shear_force_n.norm() == 0.0 && rec.bending_moment_n_m.norm() == 0.0);
    assert!(close(
        rec.max_shear_stress_pa,
        KS * j * dtheta * rb / j,
        1e-12
    ));
    assert!(close(
        w.bodies.torque[1].z,
        rec.twisting_moment_n_m.z,
        1e-15
    ));
    assert_eq!(w.bodies.torque[0], -w.bodies.torque[1]);
}

/// σ̄ after k steps of tension at v: k̄n·v·Δt·k (the tension test above).
#[test]
fn pair_breaks_when_the_normal_stress_reaches_the_strength() {
    let v = 1e-3;
    let k = 50;
    let sigma_k = KN * v * DT * (k - 1) as f64;
    let mut p = params();
    // Just above the stress after k steps (the computed one is within 1e-14 of σ_k) and well
    // below the stress after k + 1 steps (2 % higher).
    p.normal_strength_pa = sigma_k * (1.0 + 1e-9);
    let mut w = pair(p, Vec3::z() * v, Vec3::zeros());
    run(&mut w, k);
    assert_eq!(w.broken_bonds(), 0, "just below the strength: intact");
    assert!(!w.snapshot_bonds()[0].broken);
    w.step().unwrap();
    assert_eq!(w.broken_bonds(), 1, "just above: broken");
    let rec = w.snapshot_bonds()[0];
    assert!(rec.broken && rec.normal_force_n == 0.0);
    assert_eq!(
        w.bodies.force[1],
        Vec3::zeros(),
        "a broken bond carries nothing"
    );
    run(&mut w, 10);
    assert_eq!(w.broken_bonds(), 1, "counted once");
}

#[test]
fn pair_breaks_when_the_shear_stress_reaches_the_strength() {
    let om = 0.1;
    let k = 50;
    // τ̄ = |M̄n|·R̄/J = k̄s·R̄·Δθ for pure twist.
    let tau_k = KS * 0.5 * R * om * DT * (k - 1) as f64;
    let mut p = params();
    p.shear_strength_pa = tau_k * (1.0 + 1e-9);
    let mut w = pair(p, Vec3::zeros(), Vec3::z() * om);
    run(&mut w, k);
    assert_eq!(w.broken_bonds(), 0);
    w.step().unwrap();
    assert_eq!(w.broken_bonds(), 1);
    assert_eq!(w.bodies.torque[1], Vec3::zeros());
    run(&mut w, 10);
    assert_eq!(w.broken_bonds(), 1);
}

/// The strength test on the law itself, at the exact stress: tension plus bending.
#[test]
fn law_breaks_exactly_at_the_combined_normal_stress() {
    let (rb, a, _, i) = section();
    let strength = 2.0e7;
    let mut p = params();
    p.normal_strength_pa = strength;
    let law = ParallelBond::new(p, R, R);
    let still = BondKinematics {
        normal: Vec3::z(),
        relative_velocity_m_s: Vec3::zeros(),
        relative_angular_velocity_rad_s: Vec3::zeros(),
        mean_angular_velocity_rad_s: Vec3::zeros(),
        dt_s: DT,
    };
    // Half the stress from tension, half from bending: σ̄ = −F̄n/A + |M̄s|·R̄/I.
    let state = |factor: f64| BondState {
        normal_force_n: -0.5 * strength * a * factor,
        bending_moment_n_m: Vec3::x() * (0.5 * strength * i / rb * factor),
        normal: Vec3::z(),
        ..BondState::default()
    };
    // 1e-12 is a thousand times the rounding of the two-term stress.
    let mut below = state(1.0 - 1e-12);
    let out = law.update(&mut below, &still);
    assert!(!out.broke && !below.broken);
    assert!(close(out.max_normal_stress_pa, strength, 1e-11));
    let mut above = state(1.0 + 1e-12);
    assert!(law.update(&mut above, &still).broke && above.broken);
}

/// N spheres in a straight rib, one end fixed, the other pulled at constant slow velocity:
/// the rib's axial stiffness is k̄n·A/(N − 1) = E·A/L with E = k̄n·L_bond, L = (N − 1)·L_bond.
#[test]
fn straight_rib_has_axial_stiffness_ea_over_l() {
    let n = 6;
    let gap = 0.4e-3;
    let spacing = 2.0 * R + gap;
    let v = 1e-3;
    let dt = 2e-7;
    let mut b = builder(vec![material("grid", 5.91e6, 5.91e6, 0.47, 0.0)], dt);
    b.materials[0].density_kg_m3 = 972.0;
    b.local_damping = 0.7;
    b.bodies = (0..n)
        .map(|k| {
            let mut d = BodyDef::sphere(R, 0, Vec3::new(k as f64 * spacing, 0.0, 0.0));
            d.fixed = k == 0 || k == n - 1;
            if k == n - 1 {
                d.velocity_m_s = Vec3::x() * v;
            }
            d
        })
        .collect();
    let mut w = b.build().unwrap();
    let all: Vec<usize> = (0..n).collect();
    assert_eq!(w.bond_within_gap(&all, 0.5e-3, params()).unwrap(), n - 1);
    // Pull at v for `pull` steps, then hold the end still and let local damping bring the
    // rib to rest (it cannot damp an oscillation riding on a steady drift: the sign of the
    // velocity never changes), twice; the stiffness is the change of force over the change of
    // end position between the two states of rest.
    let (pull, settle) = (20_000, 60_000);
    let stage = |w: &mut World| {
        w.bodies.vel[n - 1] = Vec3::x() * v;
        run(w, pull);
        w.bodies.vel[n - 1] = Vec3::zeros();
        run(w, settle);
        (w.bodies.pos[n - 1].x, w.bodies.force[0].x)
    };
    let x0 = w.bodies.pos[n - 1].x;
    let (x1, f1) = stage(&mut w);
    let (x2, f2) = stage(&mut w);
    let stiffness = (f2 - f1) / (x2 - x1);
    let (_, a, _, _) = section();
    let e = KN * spacing;
    let ea_over_l = e * a / ((n - 1) as f64 * spacing);
    assert!(close(ea_over_l, KN * a / (n - 1) as f64, 1e-12));
    // At rest every bond carries the same force; 60 000 steps are ~25 periods of the rib's
    // lowest mode, which local damping (α = 0.7) shrinks far below the 1e-6 tolerance.
    assert!(
        close(stiffness, ea_over_l, 1e-6),
        "rib stiffness {stiffness} N/m, E·A/L = {ea_over_l} N/m"
    );
    // The force is the stiffness times the whole stretch (a new bond starts unloaded). A
    // prescribed velocity is read as the velocity over the interval before each step
    // (leapfrog v(n−½)), so each change of it between steps shifts the stretch the bond sees
    // by ±v·Δt; the four changes here net −v·Δt.
    assert!(close(f2, ea_over_l * (x2 - x0 - v * dt), 1e-6));
    // Every bond carries the same tension at quasi-static equilibrium.
    let recs = w.snapshot_bonds();
    for r in &recs {
        assert!(close(r.normal_force_n, recs[0].normal_force_n, 1e-6));
    }
}

/// A small bonded lattice with gravity, contacts, spin and some breaking.
fn lattice() -> World {
    let mut b = builder(vec![material("grid", 5.91e6, 5.91e6, 0.47, 0.05)], 1e-7);
    b.materials[0].density_kg_m3 = 972.0;
    b.gravity_m_s2 = Vec3::new(0.0, 0.0, -9.81);
    b.local_damping = 0.3;
    let mut rng = ballast_core::Rng::new(7);
    let mut k = 0;
    for ix in 0..4 {
        for iy in 0..3 {
            for iz in 0..2 {
                let x = Vec3::new(ix as f64, iy as f64, iz as f64) * (2.0 * R - 1e-5);
                let mut d = BodyDef::sphere(R * (1.0 - 0.02 * (k % 3) as f64), 0, x);
                d.velocity_m_s = Vec3::new(rng.uniform() - 0.5, rng.uniform() - 0.5, 0.0) * 0.05;
                d.angular_velocity_rad_s = Vec3::new(rng.uniform(), 0.0, rng.uniform()) * 20.0;
                d.fixed = k == 0;
                b.bodies.push(d);
                k += 1;
            }
        }
    }
    let mut w = b.build().unwrap();
    let mut p = params();
    p.normal_strength_pa = 2.0e5;
    p.shear_strength_pa = 2.0e5;
    let all: Vec<usize> = (0..w.spheres.len()).collect();
    assert!(w.bond_within_gap(&all, 0.2e-3, p).unwrap() > 20);
    w
}

fn fingerprint(w: &World) -> Vec<u64> {
    let b = &w.bodies;
    let mut out: Vec<u64> = (0..b.len())
        .flat_map(|k| {
            b.pos[k]
                .iter()
                .chain(b.vel[k].iter())
                .chain(b.omega[k].iter())
                .copied()
                .collect::<Vec<_>>()
        })
        .map(f64::to_bits)
        .collect();
    for r in w.snapshot_bonds() {
        out.push(r.normal_force_n.to_bits());
        out.extend(
            r.shear_force_n
                .iter()
                .chain(r.bending_moment_n_m.iter())
                .map(|x| x.to_bits()),
        );
    }
    out.push(w.broken_bonds());
    out
}

#[test]
fn bonded_lattice_is_bit_identical_for_1_and_2_threads_and_after_a_restart() {
    let go = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let mut w = lattice();
                run(&mut w, 1500);
                fingerprint(&w)
            })
    };
    let one = go(1);
    assert!(*one.last().unwrap() > 0, "the run breaks some bonds");
    assert_eq!(one, go(2));
    // Restart half-way from a saved state: the bond states travel with it.
    let mut w = lattice();
    run(&mut w, 700);
    let mut resumed = World::from_state(w.save_state());
    run(&mut resumed, 800);
    assert_eq!(one, fingerprint(&resumed));
}

fn unit(v: [f64; 3]) -> Vec3 {
    let v = Vec3::from(v);
    if v.norm() < 1e-3 {
        Vec3::z()
    } else {
        v.normalize()
    }
}

proptest! {
    /// Turning the whole pair (normal, velocities, spins) by a rotation Q turns the bond's
    /// force and moment by Q: the law has no preferred frame. Tolerance: each update rounds at
    /// ~1e-16 relative; ten updates with frame turns stay below 1e-12 of the load scale.
    #[test]
    fn bond_load_is_frame_invariant(
        axis in prop::array::uniform3(-1.0f64..1.0),
        angle in -PI..PI,
        n0 in prop::array::uniform3(-1.0f64..1.0),
        steps in prop::collection::vec(
            (prop::array::uniform3(-1.0f64..1.0), prop::array::uniform3(-50.0f64..50.0),
             prop::array::uniform3(-50.0f64..50.0), prop::array::uniform3(-0.05f64..0.05)),
            1..10),
    ) {
        let q = Quat::from_axis_angle(&nalgebra::Unit::new_normalize(unit(axis)), angle);
        let law = ParallelBond::new(params(), R, 0.8 * R);
        let mut n = unit(n0);
        let (mut a, mut b) = (
            BondState { normal: n, ..BondState::default() },
            BondState { normal: q * n, ..BondState::default() },
        );
        for (v, dw, wm, dn) in steps {
            n = (n + Vec3::from(dn)).normalize();
            let k = BondKinematics {
                normal: n,
                relative_velocity_m_s: Vec3::from(v),
                relative_angular_velocity_rad_s: Vec3::from(dw),
                mean_angular_velocity_rad_s: Vec3::from(wm),
                dt_s: 1e-4,
            };
            let kq = BondKinematics {
                normal: q * k.normal,
                relative_velocity_m_s: q * k.relative_velocity_m_s,
                relative_angular_velocity_rad_s: q * k.relative_angular_velocity_rad_s,
                mean_angular_velocity_rad_s: q * k.mean_angular_velocity_rad_s,
                dt_s: k.dt_s,
            };
            let (la, lb) = (law.update(&mut a, &k), law.update(&mut b, &kq));
            let fscale = la.force_on_j_n.norm().max(1e-30);
            let mscale = la.moment_on_j_n_m.norm().max(1e-30);
            prop_assert!((q * la.force_on_j_n - lb.force_on_j_n).norm() <= 1e-12 * fscale);
            prop_assert!((q * la.moment_on_j_n_m - lb.moment_on_j_n_m).norm() <= 1e-12 * mscale);
            // σ̄ is a difference of two terms: compare on the scale of their magnitudes.
            let g = law.section;
            let sscale = a.normal_force_n.abs() / g.area_m2
                + a.bending_moment_n_m.norm() * g.radius_m / g.moment_of_inertia_m4;
            prop_assert!((la.max_normal_stress_pa - lb.max_normal_stress_pa).abs()
                <= 1e-12 * sscale.max(1e-30));
            prop_assert!((la.max_shear_stress_pa - lb.max_shear_stress_pa).abs()
                <= 1e-12 * la.max_shear_stress_pa.max(1e-30));
        }
    }
}
