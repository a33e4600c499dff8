//! Multi-rate stepping: soft, light spheres (fines) advanced every `ratio` steps among fast,
//! stiff ones. Closed form where there is one (a two-sphere impact), exact conservation of
//! momentum at the outer steps, static equilibrium through slow contacts, and the same
//! guarantees as a plain world: ratio 1 changes nothing, restarts and thread counts do not
//! change bits.

mod common;

use ballast_core::{Material, Rng, Vec3};
use ballast_solver::timestep::TimeStep;
use ballast_solver::{World, WorldBuilder};
use common::{plane, sphere_at, sphere_mass};

const ROCK_R: f64 = 5e-3;
const FINE_R: f64 = 1.5e-3;

fn materials(fine_zeta: f64, fine_friction: f64) -> Vec<Material> {
    vec![
        Material {
            name: "rock".into(),
            density_kg_m3: 2500.0,
            kn_n_m: 1e6,
            ks_n_m: 1e6,
            friction: 0.5,
            damping_ratio: 0.0,
            rolling_friction: 0.0,
            adhesion_j_m2: 0.0,
        },
        // About as soft against the rock as coal fines against ballast (1e4 times softer).
        Material {
            name: "fine".into(),
            density_kg_m3: 1300.0,
            kn_n_m: 100.0,
            ks_n_m: 100.0,
            friction: fine_friction,
            damping_ratio: fine_zeta,
            rolling_friction: 0.0,
            adhesion_j_m2: 0.0,
        },
    ]
}

/// Rocks first, then fines, placed at random without overlap in a cube of side `side_m`,
/// random velocities (no walls, no gravity), dense enough that both kinds collide many times.
fn cloud(rocks: usize, fines: usize, side_m: f64, seed: u64) -> WorldBuilder {
    let mut rng = Rng::new(seed);
    let mut b = WorldBuilder {
        materials: materials(0.2, 0.3),
        time_step: TimeStep::SafetyFactor(0.2),
        max_overlap_fraction: 0.9,
        ..WorldBuilder::default()
    };
    let mut placed: Vec<(Vec3, f64)> = Vec::new();
    let mut place = |r: f64, m: usize, speed: f64, b: &mut WorldBuilder| loop {
        let x = Vec3::new(
            rng.range(r, side_m - r),
            rng.range(r, side_m - r),
            rng.range(r, side_m - r),
        );
        if placed.iter().all(|(y, ry)| (x - y).norm() > r + ry) {
            placed.push((x, r));
            let v = Vec3::new(rng.normal(), rng.normal(), rng.normal()) * speed;
            b.bodies.push(sphere_at(r, m, x, v));
            break;
        }
    };
    for _ in 0..rocks {
        place(ROCK_R, 0, 0.05, &mut b);
    }
    for _ in 0..fines {
        place(FINE_R, 1, 0.1, &mut b);
    }
    b
}

fn momentum(w: &World) -> (Vec3, f64) {
    let b = &w.bodies;
    let mut p = Vec3::zeros();
    let mut scale = 0.0;
    for k in 0..b.len() {
        p += b.vel[k] * b.mass[k];
        scale += b.vel[k].norm() * b.mass[k];
    }
    (p, scale)
}

/// The momentum of `w` is `p0`, to the round-off of a few thousand force sums: 1e-12 of the
/// momentum in play (`scale`).
fn assert_momentum_kept(w: &World, p0: Vec3, scale: f64) {
    let (p, _) = momentum(w);
    assert!(
        (p - p0).norm() <= 1e-12 * scale,
        "step {}: ΔP = {:e}, scale {scale:e}",
        w.step,
        (p - p0).norm()
    );
}

fn bits(w: &World) -> Vec<u64> {
    let b = &w.bodies;
    (0..b.len())
        .flat_map(|k| {
            b.pos[k]
                .iter()
                .chain(b.vel[k].iter())
                .chain(b.omega[k].iter())
                .map(|x| x.to_bits())
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn the_ratio_follows_the_slow_bodies_critical_step() {
    let w = cloud(20, 200, 0.04, 1).build().unwrap();
    // Fine on rock: k = 1e6·100/(1e6 + 100); the rotational branch of a sphere rules,
    // 2·sqrt(m/(3.5k)).
    let m = sphere_mass(FINE_R, 1300.0);
    let k = 1e6 * 100.0 / (1e6 + 100.0);
    let zeta: f64 = 0.2;
    let crit = 2.0 * (m / (3.5 * k)).sqrt() * ((1.0 + zeta * zeta).sqrt() - zeta);
    assert!((w.critical_time_step_of(20) / crit - 1.0).abs() < 1e-12);
    let ratio = w.largest_multirate_ratio(20, 0.2);
    assert_eq!(ratio, ((0.2 * crit / w.dt_s).floor()) as u32);
    assert!(ratio >= 5, "the test needs a real split: ratio {ratio}");
}

#[test]
fn ratio_one_is_the_plain_world() {
    let mut plain = cloud(30, 300, 0.044, 2).build().unwrap();
    let mut one = cloud(30, 300, 0.044, 2).build().unwrap();
    one.set_multirate(30, 1).unwrap();
    assert!(one.multirate().is_none());
    for _ in 0..400 {
        plain.step().unwrap();
        one.step().unwrap();
    }
    assert_eq!(bits(&plain), bits(&one));
}

#[test]
fn momentum_is_exchanged_exactly_at_every_outer_step() {
    let mut w = cloud(40, 600, 0.049, 3).build().unwrap();
    let ratio = w.largest_multirate_ratio(40, 0.2);
    w.set_multirate(40, ratio).unwrap();
    let (p0, scale) = momentum(&w);
    let rebuilds = w.rebuilds();
    let mut checked = 0;
    for n in 0..4000 {
        w.step().unwrap();
        // Rebuild the lists between outer steps too (every 13 steps, so at every phase).
        if n % 13 == 0 {
            w.invalidate_contact_lists();
        }
        if w.step.is_multiple_of(ratio as u64) {
            assert_momentum_kept(&w, p0, scale);
            checked += 1;
        }
    }
    assert!(checked >= 4000 / ratio, "{checked} outer steps checked");
    // The standing slow forces survive a rebuild between outer steps.
    assert!(
        w.rebuilds() > rebuilds + 300,
        "{} rebuilds",
        w.rebuilds() - rebuilds
    );
}

/// A fine hits a resting rock head-on: undamped, the contact lasts π·sqrt(m*/k) and the
/// relative normal velocity is reversed (restitution 1), with the fine on its own step.
#[test]
fn a_fine_bounces_off_a_rock_as_in_closed_form() {
    let v0 = 0.1;
    let mut b = WorldBuilder {
        materials: materials(0.0, 0.3),
        time_step: TimeStep::SafetyFactor(0.2),
        ..WorldBuilder::default()
    };
    b.bodies
        .push(sphere_at(ROCK_R, 0, Vec3::zeros(), Vec3::zeros()));
    let gap = 1e-5;
    b.bodies.push(sphere_at(
        FINE_R,
        1,
        Vec3::new(ROCK_R + FINE_R + gap, 0.0, 0.0),
        Vec3::new(-v0, 0.0, 0.0),
    ));
    let mut w = b.build().unwrap();
    let ratio = w.largest_multirate_ratio(1, 0.2);
    w.set_multirate(1, ratio).unwrap();
    let (mr, mf) = (sphere_mass(ROCK_R, 2500.0), sphere_mass(FINE_R, 1300.0));
    let m_eff = mr * mf / (mr + mf);
    let k = 1e6 * 100.0 / (1e6 + 100.0);
    let duration = std::f64::consts::PI * (m_eff / k).sqrt();
    let (mut start, mut end) = (None, None);
    while end.is_none() && w.time_s < 10.0 * duration {
        w.step().unwrap();
        let d = (w.bodies.pos[1] - w.bodies.pos[0]).norm();
        let touching = d < ROCK_R + FINE_R;
        if touching && start.is_none() {
            start = Some(w.time_s);
        }
        if !touching && start.is_some() && end.is_none() {
            end = Some(w.time_s);
        }
    }
    // The rock takes the last evaluated force until the next outer step.
    while !w.step.is_multiple_of(ratio as u64) {
        w.step().unwrap();
    }
    let slow_dt = w.dt_s * ratio as f64;
    let measured = end.unwrap() - start.unwrap();
    // Start and end are seen at outer steps only: one slow step each.
    assert!(
        (measured - duration).abs() <= 2.0 * slow_dt,
        "contact {measured:e} s, closed form {duration:e} s, slow step {slow_dt:e} s"
    );
    let rel = (w.bodies.vel[1] - w.bodies.vel[0]).x;
    // Leapfrog on a linear spring returns the energy to O((ω·Δt)²) of the onset: 2 %.
    assert!((rel / v0 - 1.0).abs() < 0.02, "restitution {}", rel / v0);
    // Momentum: the rock took exactly what the fine gave.
    let p = w.bodies.vel[0] * mr + w.bodies.vel[1] * mf;
    assert!((p - Vec3::new(-v0 * mf, 0.0, 0.0)).norm() < 1e-12 * v0 * mf);
}

/// A rock resting on a layer of fines resting on the floor: through forces that stand between
/// outer steps, the floor carries the whole weight.
#[test]
fn a_rock_on_fines_loads_the_floor_with_the_whole_weight() {
    // Fines rough enough (μ 0.9) that the rock's wedge cannot push them apart.
    let mut b = WorldBuilder {
        materials: materials(0.0, 0.9),
        time_step: TimeStep::SafetyFactor(0.2),
        gravity_m_s2: Vec3::new(0.0, 0.0, -9.81),
        local_damping: 0.7,
        ..WorldBuilder::default()
    };
    // Over the middle square of a 4 × 4 layer: it touches four fines at
    // z = r + sqrt((R + r)² − (pitch/√2)²).
    let pitch = 2.2 * FINE_R;
    let h = pitch / std::f64::consts::SQRT_2;
    let z = FINE_R + ((ROCK_R + FINE_R).powi(2) - h * h).sqrt() + 1e-5;
    b.bodies
        .push(sphere_at(ROCK_R, 0, Vec3::new(0.0, 0.0, z), Vec3::zeros()));
    for i in 0..4 {
        for j in 0..4 {
            b.bodies.push(sphere_at(
                FINE_R,
                1,
                Vec3::new((i as f64 - 1.5) * pitch, (j as f64 - 1.5) * pitch, FINE_R),
                Vec3::zeros(),
            ));
        }
    }
    b.walls.push(plane(Vec3::zeros(), Vec3::z(), 0));
    let mut w = b.build().unwrap();
    let ratio = w.largest_multirate_ratio(1, 0.2);
    w.set_multirate(1, ratio).unwrap();
    let weight: f64 = w.bodies.mass.iter().sum::<f64>() * 9.81;
    for _ in 0..40_000 {
        w.step().unwrap();
    }
    // The bodies push the floor down.
    let floor = -w.walls[0].force_n.z;
    // Settled under local damping 0.7: the residual motion is far below 0.5 % of the load.
    assert!(
        (floor / weight - 1.0).abs() < 5e-3,
        "floor {floor:e} N, weight {weight:e} N"
    );
    assert!(w.bodies.vel.iter().all(|v| v.norm() < 1e-4));
    // The fines on the floor, counted without a snapshot.
    let on_floor = w
        .snapshot_contacts()
        .iter()
        .filter(|c| c.wall == Some(0))
        .count();
    assert_eq!(w.wall_contact_count(0), on_floor);
    assert!(on_floor >= 16, "{on_floor}");
}

#[test]
fn a_restart_between_outer_steps_is_bit_identical() {
    let build = || {
        let mut w = cloud(30, 400, 0.044, 4).build().unwrap();
        let ratio = w.largest_multirate_ratio(30, 0.2);
        w.set_multirate(30, ratio).unwrap();
        w
    };
    restart_keeps_the_bits(&build, 1500);
}

/// Two copies of `build()` run 737 steps (not a multiple of the ratio); one is saved and
/// restored; both run `then` more steps and must agree to the bit, the slip ledger too.
fn restart_keeps_the_bits(build: &dyn Fn() -> World, then: usize) {
    let (mut whole, mut first) = (build(), build());
    for _ in 0..737 {
        whole.step().unwrap();
        first.step().unwrap();
    }
    assert_ne!(first.step % first.multirate().unwrap().ratio as u64, 0);
    let mut resumed = World::from_state(first.save_state());
    for _ in 0..then {
        whole.step().unwrap();
        resumed.step().unwrap();
    }
    assert_eq!(bits(&whole), bits(&resumed));
    assert_eq!(
        whole.energy().friction_dissipated_j.to_bits(),
        resumed.energy().friction_dissipated_j.to_bits()
    );
}

#[test]
fn thread_count_does_not_change_bits() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut w = cloud(200, 3000, 0.075, 5).build().unwrap();
            let ratio = w.largest_multirate_ratio(200, 0.2);
            w.set_multirate(200, ratio).unwrap();
            // Several chunks of pairs (1024 each) and of bodies, so both threads work.
            assert!(w.candidate_pairs() > 3072, "{} pairs", w.candidate_pairs());
            for _ in 0..600 {
                w.step().unwrap();
            }
            bits(&w)
        })
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn bad_splits_are_refused_with_the_reason() {
    let mut w = cloud(10, 100, 0.04, 6).build().unwrap();
    let largest = w.largest_multirate_ratio(10, 1.0);
    let e = w.set_multirate(10, largest + 1).unwrap_err().to_string();
    assert!(e.contains("critical time step"), "{e}");
    let e = w.set_multirate(10, 0).unwrap_err().to_string();
    assert!(e.contains("≥ 1"), "{e}");
    let e = w.set_multirate(500, 2).unwrap_err().to_string();
    assert!(e.contains("past the last body"), "{e}");
    w.set_multirate(10, 2).unwrap();
    let p = weak_bond();
    let e = w.bond(10, 11, p).unwrap_err().to_string();
    assert!(e.contains("multi-rate"), "{e}");
}

/// Without dashpots or local damping, what the cloud loses to friction is booked once per
/// evaluation: the ledger (kinetic + rotational + strain + dissipated) stays at its start.
#[test]
fn the_energy_ledger_closes_with_friction_booked_once() {
    // Relative drift of the ledger over 6000 steps, and the friction's share, at `ratio`
    // (0: the largest allowed).
    let drift_at = |ratio: u32| {
        let mut b = cloud(40, 600, 0.049, 8);
        b.materials = materials(0.0, 0.3);
        let mut w = b.build().unwrap();
        let r = if ratio == 0 {
            w.largest_multirate_ratio(40, 0.2)
        } else {
            ratio
        };
        w.set_multirate(40, r).unwrap();
        let e0 = w.energy().balance_j();
        for _ in 0..6000 {
            w.step().unwrap();
        }
        let e = w.energy();
        ((e.balance_j() - e0) / e0, e.friction_dissipated_j / e0)
    };
    let (split, friction) = drift_at(0);
    let (plain, _) = drift_at(1);
    eprintln!("ledger drift: {split:.2e} split, {plain:.2e} on one step; friction {friction:.2}");
    assert!(
        friction > 0.05,
        "friction must matter: {friction} of the energy"
    );
    // A fast body meets a slow contact's force as a step in time, so the work booked with its
    // motion and the strain energy differ by a little more than on one step; booking the slip
    // at every step instead of once per evaluation would add the fast bodies' share of the
    // friction again for every step between evaluations, far above 2 %.
    assert!(split.abs() < 0.02, "ledger drift {split:e}");
    assert!(
        plain.abs() < split.abs().max(0.01),
        "one step drifts {plain:e}"
    );
}

/// A parallel bond of 1e9 Pa/m, strong to 1 MPa.
fn weak_bond() -> ballast_contact::bond::BondParameters {
    ballast_contact::bond::BondParameters {
        radius_multiplier: 1.0,
        normal_stiffness_pa_m: 1e9,
        shear_stiffness_pa_m: 1e9,
        normal_strength_pa: 1e6,
        shear_strength_pa: 1e6,
    }
}

/// Bonds that never break, between rocks `2k` and `2k + 1` (fast bodies), wherever they are:
/// each starts unstressed at its present length.
fn bond_rock_pairs(w: &mut World, rocks: usize) {
    let p = ballast_contact::bond::BondParameters {
        normal_strength_pa: 1e15,
        shear_strength_pa: 1e15,
        ..weak_bond()
    };
    let pairs: Vec<(usize, usize)> = (0..rocks / 2).map(|k| (2 * k, 2 * k + 1)).collect();
    w.bond_pairs(&pairs, p).unwrap();
    w.set_time_step(TimeStep::SafetyFactor(0.2)).unwrap();
}

/// A geogrid among fines: bonds between fast bodies keep the split. Momentum is exchanged
/// exactly at the outer steps with the bonds' forces in the sums, ratio 1 is still the plain
/// bonded world, a restart between outer steps keeps the bits, and a bond to a slow body is
/// refused either way round.
#[test]
fn bonds_between_fast_bodies_keep_the_split() {
    let build = |ratio: Option<u32>| {
        let mut w = cloud(30, 400, 0.044, 9).build().unwrap();
        bond_rock_pairs(&mut w, 30);
        if let Some(r) = ratio {
            let r = if r == 0 {
                w.largest_multirate_ratio(30, 0.2)
            } else {
                r
            };
            w.set_multirate(30, r).unwrap();
        }
        w
    };
    // Ratio 1 with bonds: the plain bonded world, to the bit.
    let (mut plain, mut one) = (build(None), build(Some(1)));
    for _ in 0..400 {
        plain.step().unwrap();
        one.step().unwrap();
    }
    assert_eq!(bits(&plain), bits(&one));

    let mut w = build(Some(0));
    let ratio = w.multirate().unwrap().ratio;
    assert!(ratio >= 5, "the test needs a real split: ratio {ratio}");
    let (p0, scale) = momentum(&w);
    for _ in 0..3000 {
        w.step().unwrap();
        if w.step.is_multiple_of(ratio as u64) {
            assert_momentum_kept(&w, p0, scale);
        }
    }
    // The bonds carried load: without them the rocks would not stay this close.
    let stretched = w
        .snapshot_bonds()
        .iter()
        .filter(|b| b.normal_force_n != 0.0)
        .count();
    assert!(stretched >= 10, "{stretched} of 15 bonds loaded");

    // A restart between outer steps keeps the bits, the slip booked once.
    restart_keeps_the_bits(&|| build(Some(0)), 1200);

    // A bond to a fine: refused in the split world, and a split under such a bond too.
    let p = weak_bond();
    let e = w.bond(0, 30, p).unwrap_err().to_string();
    assert!(e.contains("sphere 30 is on a slow body"), "{e}");
    let mut plain = build(None);
    plain.bond(1, 31, p).unwrap();
    let e = plain.set_multirate(30, 2).unwrap_err().to_string();
    assert!(e.contains("bond 1–31 joins a slow body"), "{e}");
}

/// The ledger closes in a split world with bonds, the slip booked once per evaluation (the
/// bonded path sums the loads apart from the body pass).
#[test]
fn the_energy_ledger_closes_with_bonds_in_a_split_world() {
    let mut b = cloud(40, 600, 0.049, 8);
    b.materials = materials(0.0, 0.3);
    let mut w = b.build().unwrap();
    bond_rock_pairs(&mut w, 40);
    let r = w.largest_multirate_ratio(40, 0.2);
    w.set_multirate(40, r).unwrap();
    let e0 = w.energy().balance_j();
    for _ in 0..6000 {
        w.step().unwrap();
    }
    let e = w.energy();
    let (drift, friction) = ((e.balance_j() - e0) / e0, e.friction_dissipated_j / e0);
    eprintln!("ledger drift with bonds: {drift:.2e}; friction {friction:.2}");
    assert!(friction > 0.05, "friction must matter: {friction}");
    // As for the unbonded split world (see the test above): booking the slip at every step
    // would add far more than 2 %.
    assert!(drift.abs() < 0.02, "ledger drift {drift:e}");
}

/// Fines that resist rolling (`rrlinear`, their moments held between outer steps like their
/// forces): the ledger closes as on one step, and the split spins them no faster.
#[test]
fn rolling_fines_keep_the_ledger_in_a_split_world() {
    let run = |split: bool| {
        let mut b = cloud(40, 600, 0.049, 8);
        b.materials = materials(0.0, 0.3);
        b.materials[1].rolling_friction = 0.3;
        let mut w = b.build().unwrap();
        let r = if split {
            w.largest_multirate_ratio(40, 0.2)
        } else {
            1
        };
        w.set_multirate(40, r).unwrap();
        let e0 = w.energy().balance_j();
        let mut spin: f64 = 0.0;
        for _ in 0..20000 {
            w.step().unwrap();
            spin = w.bodies.omega.iter().map(|o| o.norm()).fold(spin, f64::max);
        }
        ((w.energy().balance_j() - e0) / e0, spin, r)
    };
    let (drift, spin, ratio) = run(true);
    let (plain_drift, plain_spin, _) = run(false);
    eprintln!("ratio {ratio}: drift {drift:.2e} (one step {plain_drift:.2e}), largest spin {spin:.0} rad/s ({plain_spin:.0})");
    assert!(ratio > 1, "the fines must be split off");
    assert!(drift.abs() < 0.02, "ledger drift {drift:e}");
    assert!(
        spin < 1.5 * plain_spin,
        "split spins {spin} against {plain_spin} rad/s"
    );
}
