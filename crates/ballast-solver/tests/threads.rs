//! Results do not depend on the thread count, nor on the run: a scene large enough that every
//! parallel loop splits (more than 16,384 spheres, above the largest `with_min_len`), with
//! clumps, fixed and moving walls, gravity, friction, contact dashpots and local damping, run
//! in 1- and 2-thread pools and twice in the same pool, must give the same bits.

use std::sync::Arc;

use ballast_contact::WallGeometry;
use ballast_core::{ClumpTemplate, Material, Quat, Rng, TemplateSphere, Vec3};
use ballast_solver::timestep::TimeStep;
use ballast_solver::{BodyDef, WallDef, World, WorldBuilder};
use nalgebra::Quaternion;

const STEPS: usize = 300;

fn template() -> Arc<ClumpTemplate> {
    // Reaches about 5 mm from its centre, like the single spheres.
    let spheres = [
        [-2.5e-3, 0.0, 0.0],
        [0.0, 0.8e-3, 0.0],
        [2.5e-3, 0.0, 0.5e-3],
    ]
    .map(|c| TemplateSphere {
        center_m: c,
        radius_m: 2.5e-3,
    })
    .to_vec();
    Arc::new(
        ClumpTemplate {
            name: "tri".into(),
            spheres,
            ..ClumpTemplate::from_spheres("", &[])
        }
        .with_union_mass_properties(64),
    )
}

/// About 16,400 single spheres and 300 clumps of 3 on a jittered lattice with spacing a little
/// below the mean diameter (so contacts start at once), random velocities, in a box of planes
/// with a rectangular lid moving down.
fn scene() -> WorldBuilder {
    let mut rng = Rng::new(7);
    let mut b = WorldBuilder::default();
    let rock = b.material(Material {
        name: "rock".into(),
        density_kg_m3: 2650.0,
        kn_n_m: 2e6,
        ks_n_m: 1e6,
        friction: 0.5,
        damping_ratio: 0.2,
        rolling_friction: 0.0,
        adhesion_j_m2: 0.0,
    });
    let steel = b.material(Material {
        name: "steel".into(),
        density_kg_m3: 7800.0,
        kn_n_m: 4e6,
        ks_n_m: 2e6,
        friction: 0.3,
        damping_ratio: 0.0,
        rolling_friction: 0.0,
        adhesion_j_m2: 0.0,
    });
    let t = template();
    let pitch = 9.5e-3;
    let (nx, ny, nz) = (26usize, 26usize, 25usize);
    for iz in 0..nz {
        for iy in 0..ny {
            for ix in 0..nx {
                let c = Vec3::new(
                    (ix as f64 + 0.5) * pitch,
                    (iy as f64 + 0.5) * pitch,
                    (iz as f64 + 0.5) * pitch,
                ) + Vec3::new(
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                ) * 2e-4;
                let v = Vec3::new(rng.normal(), rng.normal(), rng.normal()) * 0.05;
                let k = (iz * ny + iy) * nx + ix;
                let mut def = if k % 56 == 0 {
                    let q = rng.unit_quaternion();
                    let q = Quat::new_normalize(Quaternion::new(q[0], q[1], q[2], q[3]));
                    BodyDef::clump(t.clone(), rock, c, q)
                } else {
                    BodyDef::sphere(rng.range(4.4e-3, 5.0e-3), rock, c)
                };
                def.velocity_m_s = v;
                def.angular_velocity_rad_s = Vec3::new(rng.normal(), rng.normal(), 0.0);
                b.bodies.push(def);
            }
        }
    }
    let (lx, ly, lz) = (nx as f64 * pitch, ny as f64 * pitch, nz as f64 * pitch);
    let plane = |p: Vec3, n: Vec3| WallDef {
        geometry: WallGeometry::Plane {
            point: p,
            normal: n,
        },
        material: steel,
        velocity_m_s: Vec3::zeros(),
    };
    b.walls = vec![
        plane(Vec3::zeros(), Vec3::z()),
        plane(Vec3::zeros(), Vec3::x()),
        plane(Vec3::new(lx, 0.0, 0.0), -Vec3::x()),
        plane(Vec3::zeros(), Vec3::y()),
        plane(Vec3::new(0.0, ly, 0.0), -Vec3::y()),
        WallDef {
            geometry: WallGeometry::Rectangle {
                center: Vec3::new(0.5 * lx, 0.5 * ly, lz),
                normal: -Vec3::z(),
                u: Vec3::x(),
                half_extents: [0.5 * lx, 0.5 * ly],
                one_sided: false,
            },
            material: steel,
            velocity_m_s: Vec3::new(0.0, 0.0, -0.5),
        },
    ];
    b.gravity_m_s2 = Vec3::new(0.0, 0.0, -9.81);
    b.local_damping = 0.3;
    b.time_step = TimeStep::SafetyFactor(0.2);
    b.max_overlap_fraction = 0.9;
    b
}

/// Every bit of the state that a run reports.
#[derive(Debug, PartialEq)]
struct State {
    bits: Vec<u64>,
    rebuilds: u64,
    contacts: usize,
}

fn run(b: &WorldBuilder) -> State {
    run_with_restart(b, None)
}

/// Run STEPS steps; with `restart_at`, save the state there and continue from the copy (the
/// neighbour lists are rebuilt, so they differ from the uninterrupted run's).
fn run_with_restart(b: &WorldBuilder, restart_at: Option<usize>) -> State {
    let mut w: World = b.build().expect("scene builds");
    for k in 0..STEPS {
        if restart_at == Some(k) {
            w = World::from_state(w.save_state());
        }
        w.step().expect("step");
    }
    let mut bits = Vec::new();
    let bo = &w.bodies;
    for k in 0..bo.len() {
        let q = bo.orientation(k);
        bits.extend(
            bo.pos[k]
                .iter()
                .chain(bo.vel[k].iter())
                .chain(bo.omega[k].iter())
                .chain(q.coords.iter())
                .chain(bo.force[k].iter())
                .chain(bo.torque[k].iter())
                .map(|x| x.to_bits()),
        );
    }
    for wall in &w.walls {
        bits.extend(wall.force_n.iter().map(|x| x.to_bits()));
    }
    let e = w.energy();
    bits.extend(
        [
            e.kinetic_j,
            e.rotational_j,
            e.strain_j,
            e.gravity_j,
            e.damping_dissipated_j,
            e.friction_dissipated_j,
            e.boundary_work_j,
        ]
        .map(f64::to_bits),
    );
    State {
        bits,
        rebuilds: if restart_at.is_some() {
            0
        } else {
            w.rebuilds()
        },
        contacts: w.snapshot_contacts().len(),
    }
}

fn in_pool(threads: usize, b: &WorldBuilder) -> State {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool")
        .install(|| run(b))
}

#[test]
fn same_bits_for_one_and_two_threads_and_run_to_run() {
    let b = scene();
    let n_spheres: usize = b
        .bodies
        .iter()
        .map(|d| match &d.shape {
            ballast_solver::BodyShape::Sphere { .. } => 1,
            ballast_solver::BodyShape::Clump(t) => t.spheres.len(),
        })
        .sum();
    assert!(n_spheres > 16_384, "scene too small to split: {n_spheres}");
    let one = in_pool(1, &b);
    let two = in_pool(2, &b);
    let two_again = in_pool(2, &b);
    // The scene must really exercise contacts, walls and rebuilds.
    assert!(
        2 * one.contacts > n_spheres,
        "too few contacts: {}",
        one.contacts
    );
    assert!(one.rebuilds > 1, "no neighbour-list rebuild happened");
    assert!(one == two, "1 and 2 threads differ");
    assert!(two == two_again, "two runs in the same pool differ");
    // A restart from a saved state continues to the same bits.
    let restarted = run_with_restart(&b, Some(STEPS / 2 + 7));
    assert!(restarted.bits == one.bits, "restart changed the result");
}
