//! Conservation in closed systems and the energy ledger.

mod common;
use common::*;

use ballast_core::{Quat, Rng, Vec3};
use ballast_solver::timestep::TimeStep;
use ballast_solver::{BodyDef, World, WorldBuilder};

/// A cloud of spheres and clumps converging on the origin, no walls, no gravity.
pub fn cloud(n: usize, seed: u64, zeta: f64) -> WorldBuilder {
    let mut rng = Rng::new(seed);
    let mut b = builder(vec![material("rock", 1e6, 1e6, 0.5, zeta)], 1e-5);
    let tpl = template(
        "pair",
        &[([-0.004, 0.0, 0.0], 0.005), ([0.004, 0.0, 0.001], 0.004)],
    );
    let side = (n as f64).cbrt().ceil() as usize;
    let mut k = 0;
    'outer: for i in 0..side {
        for j in 0..side {
            for l in 0..side {
                if k == n {
                    break 'outer;
                }
                let x = Vec3::new(i as f64, j as f64, l as f64) * 0.0205
                    - Vec3::repeat(side as f64 * 0.01);
                let v = -x * 20.0
                    + Vec3::new(
                        rng.range(-0.3, 0.3),
                        rng.range(-0.3, 0.3),
                        rng.range(-0.3, 0.3),
                    );
                let mut d = if k % 3 == 0 {
                    let q = rng.unit_quaternion();
                    let q =
                        Quat::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
                    BodyDef::clump(tpl.clone(), 0, x, q)
                } else {
                    BodyDef::sphere(rng.range(0.005, 0.009), 0, x)
                };
                d.velocity_m_s = v;
                d.angular_velocity_rad_s =
                    Vec3::new(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0), 0.0);
                b.bodies.push(d);
                k += 1;
            }
        }
    }
    b
}

/// `steps` steps of a cloud, which must collide on the way.
fn collide(w: &mut World, steps: usize) {
    let mut contacts_seen = 0;
    for _ in 0..steps {
        w.step().unwrap();
        contacts_seen += w.snapshot_contacts().len();
    }
    assert!(
        contacts_seen > 1000,
        "the cloud must actually collide ({contacts_seen})"
    );
}

#[test]
fn cloud_conserves_linear_and_angular_momentum() {
    let mut w = cloud(60, 3, 0.2).build().unwrap();
    let (p0, l0, scale) = momenta(&w);
    collide(&mut w, 3000);
    let (p, l, _) = momenta(&w);
    // equal and opposite forces at a common point: exact up to round-off
    assert!((p - p0).norm() < 1e-12 * scale, "Δp = {}", (p - p0).norm());
    let lscale = l0.norm().max(scale * 0.05);
    assert!(
        (l - l0).norm() < 1e-9 * lscale,
        "ΔL = {} of {lscale}",
        (l - l0).norm()
    );
}

/// Spheres dropped into a box with friction and dashpots.
/// Without sphere orientation tracking the motion is the same to the bit; only the single
/// spheres' quaternions stand still (clumps still turn). With it, spinning spheres turn.
#[test]
fn sphere_orientation_off_leaves_the_motion_and_the_clumps_alone() {
    let run = |track: bool| {
        let mut b = cloud(60, 5, 0.2);
        b.sphere_orientation = track;
        b.local_damping = 0.3;
        let mut w = b.build().unwrap();
        let q0 = w.bodies.q_wp.clone();
        collide(&mut w, 2000);
        (w, q0)
    };
    let ((on, q0), (off, _)) = (run(true), run(false));
    let b = (&on.bodies, &off.bodies);
    assert_eq!(b.0.pos, b.1.pos, "positions");
    assert_eq!(b.0.vel, b.1.vel, "velocities");
    assert_eq!(b.0.omega, b.1.omega, "spins");
    let mut turned = 0;
    for (k, (((&sphere, q_on), q_off), q_start)) in
        b.0.isotropic
            .iter()
            .zip(&b.0.q_wp)
            .zip(&b.1.q_wp)
            .zip(&q0)
            .enumerate()
    {
        if sphere {
            assert_eq!(q_off, q_start, "sphere {k} turned without tracking");
            turned += usize::from(q_on.angle_to(q_start) > 1e-3);
        } else {
            assert_eq!(q_on, q_off, "clump {k} turned differently");
            assert!(q_on.angle_to(q_start) > 1e-3, "clump {k} did not turn");
        }
    }
    // Every sphere starts spinning at up to 20 rad/s: over 0.02 s most turn by radians.
    let spheres = b.0.isotropic.iter().filter(|&&i| i).count();
    assert!(
        turned * 10 > spheres * 9,
        "{turned} of {spheres} spheres turned"
    );
}

fn box_drop_dt(local_damping: f64, wall_friction: f64, mu: f64, zeta: f64, dt: f64) -> World {
    box_drop_sized(
        local_damping,
        wall_friction,
        mu,
        zeta,
        TimeStep::Fixed(dt),
        [5, 5, 8],
    )
}

fn box_drop_sized(
    alpha: f64,
    wall_friction: f64,
    mu: f64,
    zeta: f64,
    step: TimeStep,
    n: [usize; 3],
) -> World {
    let rock = material("rock", 1e6, 1e6, mu, zeta);
    let wall = material("wall", 1e7, 1e7, wall_friction, zeta);
    let mut b = sphere_drop(vec![rock, wall], step, n, 0.0);
    b.local_damping = alpha;
    b.build().unwrap()
}

/// |balance(t) − balance(0)| relative to the energy released (fall height and launch).
fn ledger_residual(mut w: World) -> (f64, ballast_solver::EnergyLedger, f64) {
    let e0 = w.energy();
    while w.time_s < 0.4 {
        w.step().unwrap();
    }
    let e = w.energy();
    let released = e0.gravity_j - e.gravity_j + e0.kinetic_j;
    ((e.balance_j() - e0.balance_j()) / released, e, released)
}

#[test]
fn energy_ledger_closes() {
    // Δt = 2.5e-6 s resolves a contact in ~40 steps (critical estimate 6.5e-5 s). Slip
    // booking converges at first order in Δt (1.5 %, 0.78 %, 0.41 % at 5, 2.5, 1.25 µs),
    // dashpot booking at second order.
    for alpha in [0.0, 0.3] {
        let (residual, e, released) = ledger_residual(box_drop_dt(alpha, 0.5, 0.5, 0.2, 2.5e-6));
        assert!(
            e.friction_dissipated_j > 0.01 * released,
            "friction must work here"
        );
        assert!(
            e.damping_dissipated_j > 0.01 * released,
            "damping must work here"
        );
        assert!(
            residual.abs() < 0.01,
            "α = {alpha}: residual {:.3} %",
            100.0 * residual
        );
    }
}

#[test]
fn ledger_residual_converges_with_time_step() {
    // Undamped frictional packing: the booking error of slip in ringing contacts is a
    // discretisation error and must shrink at least linearly with Δt.
    let r: Vec<f64> = [1e-5, 5e-6, 2.5e-6]
        .iter()
        .map(|&dt| ledger_residual(box_drop_dt(0.0, 0.5, 0.5, 0.0, dt)).0.abs())
        .collect();
    assert!(r[1] < 0.6 * r[0] && r[2] < 0.6 * r[1], "residuals {r:?}");
    assert!(r[2] < 0.015, "residuals {r:?}");
}

#[test]
fn settled_bed_floor_carries_the_weight() {
    // Frictionless side walls: only the floor can carry weight once the bed is in
    // equilibrium, i.e. PFC's mean unbalanced-force ratio is below 1e-4 (local damping then
    // holds up at most that fraction). Dashpots (ζ = 0.3) stop the force-free sliding and
    // rolling that local damping cannot see. Stiff contacts still ring, so the floor force
    // is averaged over 0.05 s.
    let mut w = box_drop_sized(0.7, 0.0, 0.5, 0.3, TimeStep::SafetyFactor(0.2), [4, 4, 5]);
    while w.time_s < 0.5 || w.unbalanced_force_ratio() > 1e-4 {
        w.step().unwrap();
        assert!(
            w.time_s < 6.0,
            "bed did not settle: ratio {}",
            w.unbalanced_force_ratio()
        );
    }
    let (mut impulse, t0) = (0.0, w.time_s);
    while w.time_s < t0 + 0.05 {
        w.step().unwrap();
        impulse += -w.walls[0].force_n.z * w.dt_s;
    }
    let weight: f64 = w.bodies.mass.iter().sum::<f64>() * 9.81;
    let floor = impulse / (w.time_s - t0);
    assert!(
        (floor / weight - 1.0).abs() < 5e-3,
        "floor {floor} N vs weight {weight} N"
    );
}

#[test]
fn sliding_to_rolling_dissipates_two_sevenths() {
    // A ball launched without spin slides until ωR = v, then rolls: it keeps 5/7 of its
    // kinetic energy and friction dissipates exactly 2/7.
    let r = 0.01;
    let mut b = builder(
        vec![
            material("ball", 1e6, 1e6, 0.3, 0.0),
            material("floor", 1e7, 1e7, 0.3, 0.0),
        ],
        1e-5,
    );
    b.gravity_m_s2 = Vec3::new(0.0, 0.0, -9.81);
    let m = sphere_mass(r, 2500.0);
    let k = 1e6 * 1e7 / 1.1e7;
    b.bodies.push(sphere_at(
        r,
        0,
        Vec3::new(0.0, 0.0, r - m * 9.81 / k),
        Vec3::new(1.0, 0.0, 0.0),
    ));
    b.walls.push(plane(Vec3::zeros(), Vec3::z(), 1));
    let mut w = b.build().unwrap();
    let e0 = w.energy();
    // slip ends at t = 2v0/(7μg) = 0.097 s
    while w.time_s < 0.3 {
        w.step().unwrap();
    }
    let e = w.energy();
    let ke0 = 0.5 * m;
    // the slip length is resolved to one step in ~1e4: 5e-3 is loose on purpose
    assert!((e.friction_dissipated_j / (2.0 / 7.0 * ke0) - 1.0).abs() < 5e-3);
    assert!(((e.balance_j() - e0.balance_j()) / ke0).abs() < 5e-3);
}
