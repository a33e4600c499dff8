//! Specimen preparation by radius expansion in the box at the target porosity (the PFC
//! procedure), so that the specimen is a packing in static equilibrium before it is sheared.
//!
//! 1. Equal-volume sphere diameters are drawn from the sieve curve until their volume is
//!    (1 − n)·L·B·H ([`crate::Gradation::sample_diameters_m`]): with the plate at H the
//!    porosity is the target n by construction (templates' true volumes).
//! 2. Each becomes a clump of a random template at a random orientation, scaled to the
//!    sphere's volume (or stays a sphere with `shape = "spheres"`). All particles are shrunk by
//!    one factor f so that their bounding spheres fill a quarter of the box, and placed at
//!    random without overlap (random sequential addition, largest first).
//! 3. The particles grow to full size in 25 stages of 20 small increments (a stage grown at
//!    once throws particles apart) with the plate fixed at H, under gravity, with
//!    friction `packing_friction` and local damping 0.7, then cycle until the packing is in
//!    equilibrium (PFC's mean unbalanced-force ratio below 1 %, every particle slower than
//!    1 cm/s).
//! 4. With `precompaction_stress_pa` > 0 the plate is then servo-controlled at that stress
//!    until equilibrium again (stress within 2 %, plate at rest, ratio below 1 %).
//!
//! With a `[geogrid]` the grid goes in first, as in the laboratory where it is laid between
//! the halves: its spheres are in the world, flat and held still, before the ballast is
//! placed; the random placement keeps the shrunk particles out of the slab the grid occupies
//! (z0 ± r_junction), and the particles then grow and compact around and onto it. While the
//! specimen is formed the grid meets the ballast with the ballast's stiffness (its own contacts
//! are 80 times softer, and growing particles would squeeze through them); the test releases
//! it with its own material, bonds and clamps. The grid's positions are saved with the
//! specimen.
//!
//! The specimen is saved with its plate height and the porosity it has then; the direct shear
//! test consolidates it under σn before shearing and reports the porosity at that point.

use ballast_boundary::{PlateContacts, ServoPlate, ShearBoxWalls};
use ballast_core::{ClumpTemplate, Rng, Vec3};
use ballast_solver::timestep::TimeStep;
use ballast_solver::World;

use crate::geogrid::Geogrid;

use crate::scaling::{bounding_radius_m, equal_volume_scale};
use crate::scene::{DirectShearScene, Shape};
use crate::specimen::{specimen_from_world, BoxWorld, Specimen, SpecimenParticle};
use crate::Gradation;

/// Read the `*.json` templates of a directory, sorted by file name.
pub fn load_templates(dir: &std::path::Path) -> Result<Vec<ClumpTemplate>, String> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: cannot read template directory: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(format!("{}: no *.json clump templates", dir.display()));
    }
    files
        .iter()
        .map(|f| ClumpTemplate::from_json_file(f).map_err(|e| e.to_string()))
        .collect()
}

/// What preparation reports.
#[derive(Debug, Clone)]
pub struct Preparation {
    /// The specimen.
    pub specimen: Specimen,
    /// Steps taken.
    pub steps: u64,
    /// Set when the target porosity was not reached (the densest packing reached is kept).
    pub warning: Option<String>,
    /// Speed of the fastest particle at the end of any growth stage, m/s: how gently the
    /// particles grew (fast ones are kicked apart, and through a fixed geogrid).
    pub growth_max_speed_m_s: f64,
}

/// Growth of the particles' spheres: full radii and offsets, and the common start scale.
struct Growth {
    radius: Vec<f64>,
    offset: Vec<Vec3>,
    start: f64,
}

impl Growth {
    /// Scale the first `radius.len()` spheres (the ballast's; a geogrid after them keeps its
    /// size).
    fn apply(&self, world: &mut World, t: f64) {
        let g = self.start + (1.0 - self.start) * t;
        for (r, r0) in world.spheres.radius.iter_mut().zip(&self.radius) {
            *r = r0 * g;
        }
        for (o, o0) in world.spheres.offset.iter_mut().zip(&self.offset) {
            *o = o0 * g;
        }
        world.invalidate_contact_lists();
    }
}

/// Place spheres of radii `radii` (in the given order; largest first packs best) at random
/// without overlap in [0, L] × [0, B] × [0, H] (random sequential addition on a cell grid).
/// Fails when a sphere finds no room in `attempts` tries.
pub fn random_placement(
    radii: &[f64],
    size_m: [f64; 3],
    attempts: usize,
    rng: &mut Rng,
) -> Result<Vec<Vec3>, String> {
    random_placement_avoiding(radii, size_m, None, attempts, rng)
}

/// As [`random_placement`], keeping every sphere out of the slab `avoid_z_m = (z_lo, z_hi)`
/// (room left for a geogrid).
pub fn random_placement_avoiding(
    radii: &[f64],
    size_m: [f64; 3],
    avoid_z_m: Option<(f64, f64)>,
    attempts: usize,
    rng: &mut Rng,
) -> Result<Vec<Vec3>, String> {
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    let cell = 2.0 * r_max;
    let dims = size_m.map(|s| ((s / cell).ceil() as usize).max(1));
    let mut grid: Vec<Vec<u32>> = vec![Vec::new(); dims[0] * dims[1] * dims[2]];
    let cell_of = |p: Vec3| {
        let c = |v: f64, d: usize| ((v / cell) as isize).clamp(0, d as isize - 1) as usize;
        [c(p.x, dims[0]), c(p.y, dims[1]), c(p.z, dims[2])]
    };
    let mut placed: Vec<Vec3> = Vec::with_capacity(radii.len());
    for (k, &r) in radii.iter().enumerate() {
        let mut found = None;
        for _ in 0..attempts {
            let p = Vec3::new(
                rng.range(r, (size_m[0] - r).max(r + 1e-12)),
                rng.range(r, (size_m[1] - r).max(r + 1e-12)),
                rng.range(r, (size_m[2] - r).max(r + 1e-12)),
            );
            if let Some((lo, hi)) = avoid_z_m {
                if p.z + r > lo && p.z - r < hi {
                    continue;
                }
            }
            let c = cell_of(p);
            let mut free = true;
            'cells: for i in c[0].saturating_sub(1)..(c[0] + 2).min(dims[0]) {
                for j in c[1].saturating_sub(1)..(c[1] + 2).min(dims[1]) {
                    for l in c[2].saturating_sub(1)..(c[2] + 2).min(dims[2]) {
                        for &o in &grid[(i * dims[1] + j) * dims[2] + l] {
                            let o = o as usize;
                            if (placed[o] - p).norm() < r + radii[o] {
                                free = false;
                                break 'cells;
                            }
                        }
                    }
                }
            }
            if free {
                found = Some(p);
                break;
            }
        }
        let p = found.ok_or_else(|| {
            format!(
                "no room for particle {k} of {} (radius {r:.4} m) after {attempts} random tries",
                radii.len()
            )
        })?;
        let c = cell_of(p);
        grid[(c[0] * dims[1] + c[1]) * dims[2] + c[2]].push(k as u32);
        placed.push(p);
    }
    Ok(placed)
}

/// Fraction of the box the shrunk bounding spheres fill at placement.
const PLACEMENT_FILL: f64 = 0.25;

/// Radius increments per growth stage (each followed by 400 / GROWTH_INCREMENTS steps).
const GROWTH_INCREMENTS: u64 = 20;

/// Prepare the specimen of `scene`. `progress(stage, fraction)` is called now and then and
/// stops the preparation when it returns false.
pub fn prepare(
    scene: &DirectShearScene,
    progress: &mut dyn FnMut(&str, f64) -> bool,
) -> Result<Preparation, String> {
    let sp = &scene.specimen;
    let bx = scene.shear_box();
    let grad = Gradation::from_csv_file(&scene.gradation_path())
        .map_err(|e| e.to_string())?
        .scaled(sp.size_scale);
    let templates = match sp.shape {
        Shape::Clumps => load_templates(&scene.templates_dir())?,
        Shape::Spheres => Vec::new(),
    };
    let mut rng = Rng::new(sp.seed);
    let box_volume = bx.length_m * bx.width_m * bx.height_m;
    let solid = (1.0 - sp.porosity) * box_volume;
    let diameters = grad.sample_diameters_m(solid, &mut rng);
    let mut particles = Vec::with_capacity(diameters.len());
    let mut bounding = Vec::with_capacity(diameters.len());
    for d in &diameters {
        let r = 0.5 * d;
        let vol = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        match sp.shape {
            Shape::Clumps => {
                let t = rng.below(templates.len());
                let s = equal_volume_scale(&templates[t], vol);
                bounding.push(s * bounding_radius_m(&templates[t]));
                particles.push(SpecimenParticle {
                    template: Some(t),
                    scale: s,
                    position_m: [0.0; 3],
                    orientation: rng.unit_quaternion(),
                });
            }
            Shape::Spheres => {
                bounding.push(r);
                particles.push(SpecimenParticle {
                    template: None,
                    scale: r,
                    position_m: [0.0; 3],
                    orientation: [1.0, 0.0, 0.0, 0.0],
                });
            }
        }
    }
    // Largest first: random sequential addition then finds room for all.
    let mut order: Vec<usize> = (0..particles.len()).collect();
    order.sort_by(|&a, &b| bounding[b].total_cmp(&bounding[a]));
    let particles: Vec<SpecimenParticle> = order.iter().map(|&k| particles[k].clone()).collect();
    let bounding: Vec<f64> = order.iter().map(|&k| bounding[k]).collect();
    let bounding_fill: f64 = bounding
        .iter()
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
        .sum::<f64>()
        / box_volume;
    let shrink = (PLACEMENT_FILL / bounding_fill).cbrt().min(1.0);
    let shrunk: Vec<f64> = bounding.iter().map(|r| r * shrink).collect();
    let grid = match scene.geogrid_spec()? {
        Some(spec) => Some(Geogrid::generate(&spec).map_err(|e| e.to_string())?),
        None => None,
    };
    let avoid = grid.as_ref().map(|g| {
        (
            g.spec.z_m - g.spec.junction_radius_m,
            g.spec.z_m + g.spec.junction_radius_m,
        )
    });
    let centres = random_placement_avoiding(
        &shrunk,
        [bx.length_m, bx.width_m, bx.height_m],
        avoid,
        20_000,
        &mut rng,
    )
    .map_err(|e| format!("specimen: {e}"))?;
    let mut specimen = Specimen {
        length_m: bx.length_m,
        width_m: bx.width_m,
        height_m: bx.height_m,
        plate_z_m: bx.height_m,
        porosity: sp.porosity,
        templates,
        particles,
        geogrid_positions_m: None,
    };
    for (p, c) in specimen.particles.iter_mut().zip(&centres) {
        p.position_m = (*c).into();
    }
    let mut packing = scene.ballast_material();
    packing.friction = sp.packing_friction;
    // While the specimen is formed the grid lies flat and still (all its spheres fixed, as a
    // grid laid on the lower layer and held by the clamps) and meets the ballast with the
    // ballast's stiffness, so that the growing particles cannot squeeze through its soft
    // contacts; the test releases it with its own material and bonds.
    let grid_material = match scene.geogrid() {
        Some(g) => {
            let mut m = g.material()?.material;
            let b = scene.ballast_material();
            m.kn_n_m = m.kn_n_m.max(b.kn_n_m);
            m.ks_n_m = m.ks_n_m.max(b.ks_n_m);
            Some(m)
        }
        None => None,
    };
    let bw = BoxWorld {
        ballast: packing,
        walls: scene.wall_material(),
        shear_box: bx,
        local_damping: 0.7,
        safety_factor: scene.test.safety_factor,
        extra_materials: grid_material.into_iter().collect(),
    };
    let mut defs = specimen.body_defs();
    let n_ballast = defs.len();
    if let Some(g) = &grid {
        defs.extend(g.body_defs(2).into_iter().map(|mut d| {
            d.fixed = true;
            d
        }));
    }
    let (mut world, idx) = bw.build(defs, bx.height_m)?;
    let n_ballast_spheres = match n_ballast {
        0 => 0,
        n => {
            let (first, count) = world.bodies.spheres[n - 1];
            (first + count) as usize
        }
    };
    if grid.is_some() {
        // Fixed bodies are not integrated: the step is that of the ballast.
        world.critical_dt_s = world.critical_time_step_of(0);
        world
            .set_time_step(TimeStep::SafetyFactor(scene.test.safety_factor))
            .map_err(|e| format!("geogrid: {e}"))?;
    }
    progress(
        &format!(
            "{} particles, {} spheres, dt {:.2e} s",
            specimen.particles.len(),
            world.spheres.len(),
            world.dt_s
        ),
        0.0,
    );
    let growth = Growth {
        radius: world.spheres.radius[..n_ballast_spheres].to_vec(),
        offset: world.spheres.offset[..n_ballast_spheres].to_vec(),
        start: shrink,
    };
    let dt = world.dt_s;
    // Each stage grows radii by ~2 %; a stage lasts a few times the time a pressure wave needs
    // to cross the box, so the packing relaxes between stages. Within a stage the radii grow
    // in GROWTH_INCREMENTS small steps: grown at once, a stage overlaps neighbours by a
    // fraction of a millimetre and kicks them apart at 12–21 m/s (37–113 m/s with seed 003's
    // stiffer ballast, through a fixed geogrid's 2 mm rib spheres); in increments the
    // particles move at about the growth speed of the largest surfaces, ~2 m/s, until the
    // last stages jam in the closed box.
    let stages = 25u64;
    let stage_steps = 400u64;
    let mut growth_max_speed_m_s: f64 = 0.0;
    for k in 1..=stages {
        for j in 1..=GROWTH_INCREMENTS {
            let t = ((k - 1) as f64 + j as f64 / GROWTH_INCREMENTS as f64) / stages as f64;
            growth.apply(&mut world, t);
            for _ in 0..stage_steps / GROWTH_INCREMENTS {
                world
                    .step()
                    .map_err(|e| format!("preparation (growth): {e}"))?;
            }
        }
        growth_max_speed_m_s = growth_max_speed_m_s.max(max_speed(&world));
        if !progress("growing particles", k as f64 / stages as f64) {
            return Err("stopped".into());
        }
    }
    let mut warning = None;
    if sp.precompaction_stress_pa == 0.0 {
        let relax_max = ((0.05 / dt) as u64).min(50_000);
        if !relax(&mut world, relax_max, 0.01, &mut |f| {
            progress("settling", f)
        })? {
            warning = Some(format!(
                "the packing was not in equilibrium after {relax_max} steps of settling (unbalanced force ratio {:.3}); a specimen.precompaction_stress_pa > 0 compacts it faster",
                world.unbalanced_force_ratio()
            ));
        }
    }
    if sp.precompaction_stress_pa > 0.0 {
        let servo = ServoPlate {
            target_stress_pa: sp.precompaction_stress_pa,
            alpha: scene.test.servo_alpha,
            // Preparation need not be slow: it ends only once the packing is at rest.
            max_speed_m_s: 1.0,
            contact_stiffness_n_m: pair_kn(&world),
            integral_fraction: 0.0,
            integral_m_s: 0.0,
        };
        let area = bx.length_m * bx.width_m;
        // The grown packing is loose and most particles touch nothing: it collapses under the
        // plate, and faster under lighter local damping.
        let damping = world.local_damping;
        world.local_damping = 0.3;
        let compact_max = sp.precompaction_cap(dt);
        let mut contacts = PlateContacts::default();
        let mut at_rest = false;
        for steps in 0..compact_max {
            if steps.is_multiple_of(50) {
                contacts = plate_contacts(&world, &idx);
            }
            let sigma = world.walls[idx.plate].force_n.z / area;
            let v = servo.velocity_m_s(sigma, area, contacts, dt);
            idx.set_plate_velocity(&mut world, v);
            world
                .step()
                .map_err(|e| format!("preparation (pre-compaction): {e}"))?;
            if steps.is_multiple_of(500) {
                let calm = (sigma - servo.target_stress_pa).abs() < 0.02 * servo.target_stress_pa
                    && v.abs() < 1e-3
                    && world.unbalanced_force_ratio() < 0.01;
                if calm {
                    at_rest = true;
                    break;
                }
                if !progress("pre-compacting", steps as f64 / compact_max as f64) {
                    return Err("stopped".into());
                }
            }
        }
        // Read before the plate is stopped: how far from rest the packing still is.
        let plate_speed = world.walls[idx.plate].velocity_m_s.z.abs();
        idx.set_plate_velocity(&mut world, 0.0);
        world.local_damping = damping;
        if !at_rest {
            warning = Some(format!(
                "pre-compaction at specimen.precompaction_stress_pa = {} did not come to rest in {compact_max} steps (specimen.precompaction_max_steps; plate still moving at {plate_speed:.2e} m/s, fastest particle {:.2e} m/s, unbalanced force ratio {:.1e})",
                sp.precompaction_stress_pa,
                max_speed(&world),
                world.unbalanced_force_ratio()
            ));
        }
    }
    let plate = idx.plate_z_m(&world);
    specimen = specimen_from_world(&world, &specimen, plate);
    if let Some(g) = &grid {
        specimen.geogrid_positions_m = Some(g.positions_in_world(&world, n_ballast));
    }
    if (specimen.porosity - sp.porosity).abs() > 0.01 {
        let first = warning.take().map(|w| w + "; ").unwrap_or_default();
        warning = Some(first + &format!(
            "specimen.porosity {} is not a packing in equilibrium with these particles: the grown specimen reached porosity {:.3} (specimen.packing_friction {} and specimen.precompaction_stress_pa {} set how dense it gets)",
            sp.porosity, specimen.porosity, sp.packing_friction, sp.precompaction_stress_pa
        ));
    }
    Ok(Preparation {
        specimen,
        steps: world.step,
        warning,
        growth_max_speed_m_s,
    })
}

/// Cycle until the packing is in equilibrium: PFC's mean unbalanced-force ratio below
/// `ratio` and every particle slower than 1 cm/s (checked every 500 steps, at most
/// `max_steps`). Returns whether it got there.
fn relax(
    world: &mut World,
    max_steps: u64,
    ratio: f64,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<bool, String> {
    let mut n = 0;
    while n < max_steps {
        for _ in 0..500 {
            world
                .step()
                .map_err(|e| format!("preparation (relaxation): {e}"))?;
        }
        n += 500;
        if world.unbalanced_force_ratio() < ratio && max_speed(world) < 0.01 {
            return Ok(true);
        }
        if !progress(n as f64 / max_steps as f64) {
            return Err("stopped".into());
        }
    }
    Ok(false)
}

/// Highest point of any particle (centre + bounding radius of its spheres), m.
pub fn surface_z(world: &World) -> f64 {
    let s = &world.spheres;
    (0..s.len())
        .map(|k| s.pos[k][2] + s.radius[k])
        .fold(0.0, f64::max)
}

fn max_speed(world: &World) -> f64 {
    world
        .bodies
        .vel
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max)
}

/// Normal stiffness of one plate–particle contact (the pair constant), N/m.
pub fn pair_kn(world: &World) -> f64 {
    world.pair_parameters(0, 1).kn_n_m
}

/// Contacts on the plate for the servo's gain bound G = α·A/(k_n·N_c·Δt + C): each counted by
/// its normal stiffness as a share of the ballast's, [`pair_kn`], and rounded up, so that
/// k_n·N_c is the stiffness on the plate (PFC's Σk_n), and C the sum of their dashpots. Soft
/// fines touching the plate (adhesive clay sticks to it) then lower the gain by their
/// stiffness, not by their number.
pub fn plate_contacts(world: &World, idx: &ShearBoxWalls) -> PlateContacts {
    PlateContacts {
        count: world
            .wall_contacts_by_stiffness(idx.plate, pair_kn(world))
            .ceil() as usize,
        dashpot_n_s_m: world.wall_dashpot_n_s_m(idx.plate),
    }
}
