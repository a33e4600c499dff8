//! Specimen preparation: sizes from the gradation, dense random placement of equal-volume
//! spheres, clumps grown in place to their full size at random orientation, settling under
//! gravity, then compaction by the top plate down to the target porosity.
//!
//! 1. Equal-volume sphere diameters are drawn from the sieve curve until their volume is
//!    (1 − n)·L·B·H ([`crate::Gradation::sample_diameters_m`]).
//! 2. Each sphere is placed by "rain": of a few random (x, y) the lowest resting height on the
//!    floor or on spheres already placed is taken, so no two overlap.
//! 3. Each sphere becomes a clump of a random template at a random orientation, scaled to the
//!    sphere's volume (true template volume). It starts shrunk to fit inside the sphere and is
//!    grown to full size in steps while the packing relaxes (radius expansion).
//! 4. Gravity and local damping cycle it to equilibrium; friction while packing is
//!    `packing_friction`. The top plate then comes down under the servo at the pre-compaction
//!    stress and stops once the porosity reaches the target. If the packing comes to rest
//!    looser than the target, the densest packing reached is kept with a warning naming
//!    `specimen.porosity` (scene validation already refuses porosities outside 0.30–0.60).

use ballast_boundary::{ServoPlate, ShearBoxWalls};
use ballast_core::{ClumpTemplate, Rng, Vec3};
use ballast_solver::World;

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

/// Place spheres of radii `radii` (largest first) in [0, L] × [0, B] on the floor z = 0 by rain.
pub fn rain_placement(radii: &[f64], length_m: f64, width_m: f64, rng: &mut Rng) -> Vec<Vec3> {
    let mut placed: Vec<(Vec3, f64)> = Vec::with_capacity(radii.len());
    let cell = 2.0 * radii.iter().copied().fold(0.0, f64::max);
    for &r in radii {
        let mut best = Vec3::new(0.0, 0.0, f64::INFINITY);
        for _ in 0..12 {
            let x = rng.range(r, (length_m - r).max(r + 1e-9));
            let y = rng.range(r, (width_m - r).max(r + 1e-9));
            let mut z = r;
            for &(p, rp) in &placed {
                let (dx, dy) = (x - p.x, y - p.y);
                let reach = r + rp;
                if dx.abs() > cell || dy.abs() > cell {
                    continue;
                }
                let h2 = reach * reach - dx * dx - dy * dy;
                if h2 > 0.0 {
                    z = z.max(p.z + h2.sqrt());
                }
            }
            if z < best.z {
                best = Vec3::new(x, y, z);
            }
        }
        placed.push((best, r));
    }
    placed.into_iter().map(|(p, _)| p).collect()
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
}

/// Growth of clump spheres: full radii and offsets, and each body's start scale.
struct Growth {
    radius: Vec<f64>,
    offset: Vec<Vec3>,
    start: Vec<f64>,
}

impl Growth {
    fn apply(&self, world: &mut World, t: f64) {
        for b in 0..world.bodies.len() {
            let g = self.start[b] + (1.0 - self.start[b]) * t;
            let (first, count) = world.bodies.spheres[b];
            for s in first as usize..(first + count) as usize {
                world.spheres.radius[s] = self.radius[s] * g;
                world.spheres.offset[s] = self.offset[s] * g;
            }
        }
        world.invalidate_contact_lists();
    }
}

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
    let solid = (1.0 - sp.porosity) * bx.length_m * bx.width_m * bx.height_m;
    let diameters = grad.sample_diameters_m(solid, &mut rng);
    let radii: Vec<f64> = diameters.iter().map(|d| 0.5 * d).collect();
    let centres = rain_placement(&radii, bx.length_m, bx.width_m, &mut rng);
    let mut particles = Vec::with_capacity(radii.len());
    let mut start = Vec::with_capacity(radii.len());
    for (k, &r) in radii.iter().enumerate() {
        let vol = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let c = centres[k];
        match sp.shape {
            Shape::Clumps => {
                let t = rng.below(templates.len());
                let s = equal_volume_scale(&templates[t], vol);
                let rb = s * bounding_radius_m(&templates[t]);
                start.push((r / rb).min(1.0));
                particles.push(SpecimenParticle {
                    template: Some(t),
                    scale: s,
                    position_m: c.into(),
                    orientation: rng.unit_quaternion(),
                });
            }
            Shape::Spheres => {
                start.push(1.0);
                particles.push(SpecimenParticle {
                    template: None,
                    scale: r,
                    position_m: c.into(),
                    orientation: [1.0, 0.0, 0.0, 0.0],
                });
            }
        }
    }
    let top = centres
        .iter()
        .zip(&radii)
        .map(|(c, r)| c.z + r)
        .fold(0.0, f64::max);
    if top > bx.height_m + bx.headroom_m {
        return Err(format!(
            "specimen: the particles ({} of them) do not fit in the box: packed loosely they reach {:.3} m, the walls {:.3} m",
            radii.len(),
            top,
            bx.height_m + bx.headroom_m
        ));
    }
    let mut specimen = Specimen {
        length_m: bx.length_m,
        width_m: bx.width_m,
        height_m: bx.height_m,
        plate_z_m: top,
        porosity: 0.0,
        templates,
        particles,
    };
    let mut packing = scene.ballast_material();
    packing.friction = sp.packing_friction;
    let bw = BoxWorld {
        ballast: packing,
        walls: scene.wall_material(),
        shear_box: bx,
        local_damping: 0.3,
        safety_factor: scene.test.safety_factor,
    };
    let plate0 = (top + 0.02 * bx.height_m).min(bx.height_m + bx.headroom_m);
    let (mut world, idx) = bw.build(specimen.body_defs(), plate0)?;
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
        radius: world.spheres.radius.clone(),
        offset: world.spheres.offset.clone(),
        start,
    };
    let dt = world.dt_s;
    // Particles relax over about the time a pressure wave needs to cross the box a few times;
    // growth in 20 stages of that many steps.
    let stage_steps = 300u64;
    let stages = if sp.shape == Shape::Clumps { 15 } else { 0 };
    for k in 1..=stages {
        growth.apply(&mut world, k as f64 / stages as f64);
        for _ in 0..stage_steps {
            world
                .step()
                .map_err(|e| format!("preparation (growth): {e}"))?;
        }
        if !progress("growing clumps", k as f64 / stages as f64) {
            return Err("stopped".into());
        }
    }
    // Settle under gravity.
    let settle_max = ((0.25 / dt) as u64).min(5_000);
    let mut settled = 0u64;
    while settled < settle_max {
        for _ in 0..500 {
            world
                .step()
                .map_err(|e| format!("preparation (settling): {e}"))?;
        }
        settled += 500;
        let top = surface_z(&world);
        idx.set_plate_velocity(&mut world, 0.0);
        let plate = idx.plate_z_m(&world);
        if plate > top + 0.01 * bx.height_m {
            // Follow the surface down so compaction starts close.
            let d = plate - (top + 0.005 * bx.height_m);
            world.walls[idx.plate]
                .geometry
                .translate(Vec3::new(0.0, 0.0, -d));
            world.invalidate_contact_lists();
        }
        let ratio = world.unbalanced_force_ratio();
        if !progress("settling", settled as f64 / settle_max as f64) {
            return Err("stopped".into());
        }
        if ratio < 0.02 && max_speed(&world) < 0.01 {
            break;
        }
    }
    // Compaction by the plate.
    let area = bx.length_m * bx.width_m;
    let solid_v = specimen.solid_volume_m3();
    let porosity = |z: f64| 1.0 - solid_v / (area * z);
    let servo = ServoPlate {
        target_stress_pa: sp.precompaction_stress_pa,
        alpha: scene.test.servo_alpha,
        max_speed_m_s: 1.0,
        contact_stiffness_n_m: pair_kn(&world),
        integral_fraction: 0.0,
        integral_m_s: 0.0,
    };
    let compact_max = ((0.15 / dt) as u64).min(80_000);
    let mut steps = 0u64;
    let mut contacts = 0usize;
    let mut calm = 0u64;
    let mut warning = None;
    loop {
        if steps.is_multiple_of(50) {
            contacts = plate_contacts(&world, &idx);
        }
        let z = idx.plate_z_m(&world);
        if porosity(z) <= sp.porosity {
            break;
        }
        let sigma = world.walls[idx.plate].force_n.z / area;
        let v = servo.velocity_m_s(sigma, area, contacts, dt);
        idx.set_plate_velocity(&mut world, v);
        world
            .step()
            .map_err(|e| format!("preparation (compaction): {e}"))?;
        steps += 1;
        if (sigma - servo.target_stress_pa).abs() < 0.05 * servo.target_stress_pa && v.abs() < 1e-3
        {
            calm += 1;
        } else {
            calm = 0;
        }
        if steps.is_multiple_of(2000) && !progress("compacting", porosity(z)) {
            return Err("stopped".into());
        }
        if calm > 3000 || steps > compact_max {
            warning = Some(format!(
                "specimen.porosity {} cannot be reached: compaction at specimen.precompaction_stress_pa = {} came to rest at porosity {:.3} (raise the pre-compaction stress, lower specimen.packing_friction or raise specimen.porosity)",
                sp.porosity,
                sp.precompaction_stress_pa,
                porosity(z)
            ));
            break;
        }
    }
    idx.set_plate_velocity(&mut world, 0.0);
    for _ in 0..2000 {
        world
            .step()
            .map_err(|e| format!("preparation (rest): {e}"))?;
    }
    let plate = idx.plate_z_m(&world);
    specimen = specimen_from_world(&world, &specimen, plate);
    Ok(Preparation {
        specimen,
        steps: world.step,
        warning,
    })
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

/// Number of contacts on the plate.
pub fn plate_contacts(world: &World, idx: &ShearBoxWalls) -> usize {
    world
        .snapshot_contacts()
        .iter()
        .filter(|c| c.wall == Some(idx.plate))
        .count()
}
