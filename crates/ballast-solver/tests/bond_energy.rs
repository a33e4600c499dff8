//! Parallel bonds in the energy ledger and in the critical time step.

mod common;

use ballast_contact::bond::BondParameters;
use ballast_core::Vec3;
use ballast_solver::timestep::TimeStep;
use ballast_solver::{BodyDef, SolverError, World};
use common::{builder, material, sphere_mass};
use std::f64::consts::PI;

const R: f64 = 2e-3; // m
const GAP: f64 = 0.2e-3; // m: the spheres never touch, only the bond acts
const RHO: f64 = 972.0; // kg/m³ (geogrid, seed 003 Table 1)

fn params(kn: f64, ks: f64) -> BondParameters {
    BondParameters {
        radius_multiplier: 0.5,
        normal_stiffness_pa_m: kn,
        shear_stiffness_pa_m: ks,
        normal_strength_pa: f64::INFINITY,
        shear_strength_pa: f64::INFINITY,
    }
}

/// Two free spheres along x, j moving at `v_j`, i at −`v_j`; contact stiffness `k_contact`.
fn free_pair(k_contact: f64, dt: TimeStep, v_j: Vec3) -> World {
    let mut b = builder(vec![material("grid", k_contact, k_contact, 0.47, 0.0)], 1.0);
    b.time_step = dt;
    b.materials[0].density_kg_m3 = RHO;
    let mut i = BodyDef::sphere(R, 0, Vec3::zeros());
    i.velocity_m_s = -v_j;
    let mut j = BodyDef::sphere(R, 0, Vec3::new(2.0 * R + GAP, 0.0, 0.0));
    j.velocity_m_s = v_j;
    b.bodies = vec![i, j];
    b.build().unwrap()
}

/// k̄n·A of a bond between two R spheres (R̄ = 0.5·R), N/m.
fn axial_stiffness(kn: f64) -> f64 {
    kn * PI * (0.5 * R).powi(2)
}

#[test]
fn undamped_bonded_pair_keeps_its_energy() {
    let (kn, ks) = (4.52e9, 2.0e9); // seed 003 Table 1 k̄n; k̄s different so a mix-up shows
                                    // Relative motion with the reduced mass m/2 on k̄n·A: ω = √(2k̄nA/m).
    let m = sphere_mass(R, RHO);
    let omega = (2.0 * axial_stiffness(kn) / m).sqrt();
    let dt = 0.01 * 2.0 / omega; // ωΔt = 0.02
                                 // Mostly axial, with a transverse part and a spin so that shear and bending also store
                                 // energy.
    let mut w = free_pair(5.91e6, TimeStep::Fixed(dt), Vec3::new(0.01, 0.003, 0.0));
    w.bodies.omega[1] = Vec3::new(0.0, 0.0, 2.0);
    w.bond(0, 1, params(kn, ks)).unwrap();
    let e0 = w.energy().balance_j();
    let steps = (10.0 * 2.0 * PI / omega / dt) as usize; // ten axial periods
    let (mut worst, mut max_bond) = (0.0f64, 0.0f64);
    for _ in 0..steps {
        w.step().unwrap();
        let e = w.energy();
        worst = worst.max((e.balance_j() - e0).abs());
        max_bond = max_bond.max(e.bond_strain_j);
    }
    // The bond really stores and gives back energy: at the turning points most of the
    // kinetic energy of the axial motion is in it.
    let axial_ke = 0.5 * 2.0 * m * 0.01f64.powi(2);
    assert!(
        max_bond > 0.5 * axial_ke,
        "bond held at most {max_bond} J of {axial_ke} J"
    );
    // Central differences keep E' = ½mv² + ½kx²(1 − (ωΔt)²/4) exactly on a linear spring, so
    // the ledger's ½mv² + ½kx² swings by (ωΔt)²/4 = 1e-4 of the energy; the turning of the
    // shear force with the bond adds terms of order (rotation per step)², far smaller.
    // Bound: twice the swing.
    let tol = 2.0 * (omega * dt).powi(2) / 4.0 * e0;
    assert!(
        worst <= tol,
        "ledger drifts by {worst} J of {e0} J (bound {tol} J)"
    );
}

#[test]
fn a_breaking_bond_books_its_energy_as_dissipated() {
    let kn = 4.52e9;
    let m = sphere_mass(R, RHO);
    let omega = (2.0 * axial_stiffness(kn) / m).sqrt();
    let dt = 0.01 * 2.0 / omega;
    let v = 0.05;
    let mut w = free_pair(5.91e6, TimeStep::Fixed(dt), Vec3::new(v, 0.0, 0.0));
    // The pair flying apart at 2v stretches the bond by up to 2v/ω; σ̄ = k̄n·Δu breaks it at a
    // third of that.
    let mut p = params(kn, kn);
    p.normal_strength_pa = kn * (2.0 * v / omega) / 3.0;
    w.bond(0, 1, p).unwrap();
    let e0 = w.energy().balance_j();
    for _ in 0..2000 {
        w.step().unwrap();
    }
    assert_eq!(w.broken_bonds(), 1);
    let e = w.energy();
    assert_eq!(e.bond_strain_j, 0.0);
    // Released: a ninth of the kinetic energy (stretch a third of the way to the turning
    // point), booked from the state of the step before the break.
    assert!(e.bond_break_dissipated_j > 0.05 * e0);
    // What is booked is the energy at the update before the break, short of the last
    // increment: one step's work F·δ with δ ≈ 2vΔt, against the stored F²/(2k̄nA) with
    // F = k̄nA·s, s = (2v/ω)/3 the stretch at the break; the ratio is 2δ/s = 6ωΔt = 12 % at
    // most (less, as the pair slows while stretching). Bound: 15 % of the released energy.
    let err = (e.balance_j() - e0).abs();
    assert!(
        err <= 0.15 * e.bond_break_dissipated_j,
        "ledger off by {err} J, released {} J",
        e.bond_break_dissipated_j
    );
}

#[test]
fn a_stiff_bond_lowers_the_critical_step_and_refuses_a_larger_one() {
    // Soft contacts (coal fines, seed 001: 1.27e4 N/m), a stiff bond (k̄n·A = 1.4e6 N/m).
    let (k_contact, kn) = (1.27e4, 4.52e11);
    let m = sphere_mass(R, RHO);
    // The contact-only estimate of the solver for a sphere: 2/√(3.5·k/m), k the pair
    // stiffness, two equal springs in series k_contact/2.
    let contact_critical = 2.0 / (3.5 * 0.5 * k_contact / m).sqrt();
    let bonded_limit = 2.0 / (2.0 * axial_stiffness(kn) / m).sqrt();
    assert!(bonded_limit < 0.2 * contact_critical);
    // A step the contacts allow but twice the stability limit of the bonded pair's axial
    // mode (central differences diverge above 2/ω).
    let dt = 2.0 * bonded_limit;
    let mut w = free_pair(k_contact, TimeStep::Fixed(dt), Vec3::new(0.01, 0.0, 0.0));
    assert!((w.critical_dt_s - contact_critical).abs() < 1e-12 * contact_critical);
    w.bond(0, 1, params(kn, kn)).unwrap();
    // The estimate never exceeds the true limit of the pair's axial mode.
    assert!(
        w.critical_dt_s <= bonded_limit,
        "{} > {bonded_limit}",
        w.critical_dt_s
    );
    match w.step() {
        Err(SolverError::TimeStepTooLarge {
            requested_s,
            critical_s,
        }) => {
            assert_eq!(requested_s, dt);
            assert_eq!(critical_s, w.critical_dt_s);
        }
        other => panic!("expected TimeStepTooLarge, got {other:?}"),
    }
    assert_eq!(w.step, 0, "the refused step left the world as it was");
    assert!(w.set_time_step(TimeStep::Fixed(dt)).is_err());
    // A step within the new estimate runs, and stays bounded over many periods.
    w.set_time_step(TimeStep::SafetyFactor(0.5)).unwrap();
    let e0 = w.energy().balance_j();
    for _ in 0..20_000 {
        w.step().unwrap();
    }
    let drift = (w.energy().balance_j() - e0).abs() / e0;
    // ωΔt ≤ 0.5·(2/ω_est)·ω ≤ 1: the energy swing (ωΔt)²/4 is at most ~25 %; an unstable
    // run would grow without bound. Bound: 30 %.
    assert!(drift < 0.3, "energy drift {drift}");
}

#[test]
fn bond_pairs_is_all_or_nothing() {
    let mut w = free_pair(5.91e6, TimeStep::SafetyFactor(0.2), Vec3::zeros());
    let bad = [(0, 1), (0, 7)];
    let e = w.bond_pairs(&bad, params(4.52e9, 2e9)).unwrap_err();
    assert!(e.to_string().contains("sphere_j = 7"), "{e}");
    assert!(w.bond_set().is_empty());
    assert_eq!(w.bond_pairs(&[(0, 1)], params(4.52e9, 2e9)).unwrap(), 0);
    assert_eq!(w.bond_set().len(), 1);
}
