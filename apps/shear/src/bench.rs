//! `shear bench`: kernel speed on standard beds.
//!
//! Two beds, both in a box of plane walls (bottom and four sides, open top), linear law with
//! pair kn = pair ks = 1e7 N/m (each body 2e7 N/m, combined in series), μ = 0.5, no dashpots,
//! density 2650 kg/m³, time step 0.2 × the critical estimate:
//!
//! - `spheres`: N polydisperse spheres, radii uniform in 1.5–20 mm;
//! - `clumps`: M clumps of 10 spheres (radii 5–10 mm) from 8 random templates.
//!
//! The initial packing is built by deposition without rolling (spheres sorted by radius, largest
//! at the bottom, swept over the box in rows; clumps at jittered lattice points with random
//! orientations): each body is lowered until it touches the bed, so the packing starts dense and
//! in contact. It is then settled with local damping 0.7 under a boosted gravity
//! (`--settle-gravity`, so the contact network loads within a few thousand steps), then under normal
//! gravity. The settled state (positions, orientations, velocities) is cached in
//! `<cache-dir>/bench-bed-<kind>-<n>-s<seed>-<settle steps>.bin`, so later runs start at once.
//!
//! Each measurement rebuilds the world from the settled state, runs a few warm-up steps, then
//! times `--steps` steps inside a rayon pool of the given size; thread counts are measured in
//! the same run (alternating over `--rounds`), and the final states are compared bit for bit.

use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use ballast_contact::WallGeometry;
use ballast_core::{ClumpTemplate, Material, Quat, Rng, TemplateSphere, Vec3};
use ballast_solver::timestep::TimeStep;
use ballast_solver::{BodyDef, WallDef, World, WorldBuilder};
use clap::Args;
use nalgebra::Quaternion;

/// Arguments of `shear bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Spheres in the sphere bed (0 skips it).
    #[arg(long, default_value_t = 100_000)]
    pub spheres: usize,
    /// Clumps of 10 spheres in the clump bed (0 skips it).
    #[arg(long, default_value_t = 10_000)]
    pub clumps: usize,
    /// Timed steps per measurement.
    #[arg(long, default_value_t = 200)]
    pub steps: u64,
    /// Thread counts, measured in this order in each round.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub threads: Vec<usize>,
    /// Rounds over the thread counts (the best time of each count is reported).
    #[arg(long, default_value_t = 2)]
    pub rounds: usize,
    /// Settling steps under the boosted gravity (then half as many ramping down to normal gravity).
    #[arg(long, default_value_t = 4000)]
    pub settle_steps: u64,
    /// Gravity while settling, m/s² (boosted so the contact network loads in a few thousand steps).
    #[arg(long, default_value_t = 1000.0)]
    pub settle_gravity: f64,
    /// Local damping α during the timed steps (settling always uses 0.7).
    #[arg(long, default_value_t = 0.7)]
    pub local_damping: f64,
    /// Seed of the radii, templates and packing.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Where the settled beds are cached.
    #[arg(long, default_value = "target")]
    pub cache_dir: PathBuf,
    /// Settle again even when a cached bed exists.
    #[arg(long)]
    pub no_cache: bool,
    /// Integrate the orientations of the spheres of the sphere bed in the timed steps (`false`:
    /// as LIGGGHTS' `nve/sphere` and PFC3D's default, which do not; the motion is the same).
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set)]
    pub sphere_orientation: bool,
    /// Sweep the pairs and the bodies together where the bed allows it (`false`: the pair loop,
    /// then the body pass; the same bits, for comparisons of speed).
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set)]
    pub sweep: bool,
    /// Verlet skin of the timed steps as a fraction of the smallest sphere radius (settling
    /// always uses 0.5).
    #[arg(long, default_value_t = 0.5)]
    pub skin_fraction: f64,
    /// Measure the machine's memory stream and dependent arithmetic with each thread count
    /// before and after the beds (`probe.rs`), so a figure says in which state the machine was.
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set)]
    pub probe: bool,
    /// Also write the settled sphere bed as a LAMMPS/LIGGGHTS data file (atom_style granular).
    #[arg(long)]
    pub write_lammps: Option<PathBuf>,
}

const DENSITY: f64 = 2650.0;
/// Per-body stiffness: two bodies in series give the pair 1e7 N/m.
const BODY_K: f64 = 2e7;
const FRICTION: f64 = 0.5;
const GRAVITY: f64 = 9.81;

/// A bed: bodies, box size and the settled state.
struct Bed {
    kind: &'static str,
    materials: Vec<Material>,
    bodies: Vec<BodyDef>,
    box_m: [f64; 3],
}

fn material() -> Material {
    Material {
        name: "rock".into(),
        density_kg_m3: DENSITY,
        kn_n_m: BODY_K,
        ks_n_m: BODY_K,
        friction: FRICTION,
        damping_ratio: 0.0,
        rolling_friction: 0.0,
        adhesion_j_m2: 0.0,
    }
}

/// Deposition without rolling: each body is lowered along z at its (x, y) until one of its
/// spheres touches an already placed sphere or the floor. Columns of a 2-D grid hold the placed
/// spheres.
struct Deposit {
    cell: f64,
    n: usize,
    columns: Vec<Vec<[f64; 4]>>,
}

impl Deposit {
    fn new(side: f64, max_r: f64) -> Self {
        let cell = 2.0 * max_r;
        let n = (side / cell).ceil().max(1.0) as usize + 1;
        Self {
            cell,
            n,
            columns: vec![Vec::new(); n * n],
        }
    }
    fn col(&self, x: f64) -> usize {
        ((x / self.cell).floor().max(0.0) as usize).min(self.n - 1)
    }
    /// Lowest centre height for a body with sphere `parts` (offset, radius) at (x, y).
    fn height(&self, parts: &[(Vec3, f64)], x: f64, y: f64) -> f64 {
        let mut z = f64::NEG_INFINITY;
        for &(o, r) in parts {
            let (px, py) = (x + o.x, y + o.y);
            z = z.max(r - o.z);
            let (cx, cy) = (self.col(px), self.col(py));
            for gx in cx.saturating_sub(1)..=(cx + 1).min(self.n - 1) {
                for gy in cy.saturating_sub(1)..=(cy + 1).min(self.n - 1) {
                    for q in &self.columns[gx * self.n + gy] {
                        let (dx, dy, rs) = (q[0] - px, q[1] - py, q[3] + r);
                        let h2 = rs * rs - dx * dx - dy * dy;
                        if h2 > 0.0 {
                            z = z.max(q[2] + h2.sqrt() - o.z);
                        }
                    }
                }
            }
        }
        // A hair of gap so no pair starts overlapping by round-off.
        z + 1e-8
    }
    fn place(&mut self, parts: &[(Vec3, f64)], c: Vec3) {
        for &(o, r) in parts {
            let p = c + o;
            let k = self.col(p.x) * self.n + self.col(p.y);
            self.columns[k].push([p.x, p.y, p.z, r]);
        }
    }
}

/// Spheres sorted by radius (largest at the bottom), swept over the box in rows touching along
/// x (every other sweep shifted by half a sphere), each lowered onto the bed below.
fn sphere_bed(n: usize, seed: u64) -> Bed {
    let mut rng = Rng::new(seed);
    let mut radii: Vec<f64> = (0..n).map(|_| rng.range(1.5e-3, 20e-3)).collect();
    radii.sort_by(|a, b| b.total_cmp(a));
    let solid: f64 = radii
        .iter()
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r * r * r)
        .sum();
    // Side so that the bed is about as high as it is wide.
    let side = (solid / 0.55).cbrt();
    let max_r = radii.first().copied().unwrap_or(1.0);
    let mut dep = Deposit::new(side, max_r);
    let mut bodies = Vec::with_capacity(n);
    let (mut x, mut y0, mut row_r, mut prev_r, mut sweep) = (0.0, 0.0, max_r, 0.0, 0usize);
    let mut top = 0.0f64;
    for &r in &radii {
        let shift = if sweep % 2 == 1 { row_r } else { 0.0 };
        if x + prev_r + 2.0 * r > side && x > 0.0 {
            y0 += 2.0 * row_r;
            x = 0.0;
            prev_r = 0.0;
            row_r = r;
            if y0 + 2.0 * r > side - shift {
                y0 = 0.0;
                sweep += 1;
            }
        }
        let shift = if sweep % 2 == 1 { row_r } else { 0.0 };
        x += if prev_r == 0.0 { r + shift } else { prev_r + r };
        let y = (y0 + row_r + shift).min(side - r);
        let parts = [(Vec3::zeros(), r)];
        let z = dep.height(&parts, x, y);
        let c = Vec3::new(x, y, z);
        dep.place(&parts, c);
        top = top.max(z + r);
        bodies.push(BodyDef::sphere(r, 0, c));
        prev_r = r;
    }
    Bed {
        kind: "spheres",
        materials: vec![material()],
        bodies,
        box_m: [side, side, top],
    }
}

/// A clump of `count` spheres in an ellipsoid of semi-axes 18 × 12 × 9 mm, with the mass
/// properties of the union filled in (computed once per template).
fn template(rng: &mut Rng, k: usize, count: usize) -> ClumpTemplate {
    let semi = [18e-3, 12e-3, 9e-3];
    let mut spheres = Vec::with_capacity(count);
    while spheres.len() < count {
        let p = [0, 1, 2].map(|a| rng.range(-1.0, 1.0) * semi[a]);
        if (0..3).map(|a| (p[a] / semi[a]).powi(2)).sum::<f64>() > 1.0 {
            continue;
        }
        spheres.push(TemplateSphere {
            center_m: p,
            radius_m: rng.range(5e-3, 10e-3),
        });
    }
    ClumpTemplate {
        name: format!("bench-{k}"),
        spheres,
        ..ClumpTemplate::from_spheres("", &[])
    }
    .with_union_mass_properties(96)
}

/// Clumps of random orientation at jittered lattice points, swept over the box and each
/// lowered onto the bed below.
fn clump_bed(n: usize, seed: u64) -> Bed {
    let mut rng = Rng::new(seed ^ 0xC1);
    let templates: Vec<Arc<ClumpTemplate>> = (0..8)
        .map(|k| Arc::new(template(&mut rng, k, 10)))
        .collect();
    let (mut bound, mut max_r, mut volume) = (0.0f64, 0.0f64, 0.0);
    for t in &templates {
        let c = Vec3::from(t.centroid_m.unwrap_or_default());
        for s in &t.spheres {
            bound = bound.max((Vec3::from(s.center_m) - c).norm() + s.radius_m);
            max_r = max_r.max(s.radius_m);
        }
        volume += t.volume_m3.unwrap_or(0.0) / templates.len() as f64;
    }
    let side = (n as f64 * volume / 0.45).cbrt();
    let pitch = 1.2 * bound;
    let per_row = ((side - 2.0 * bound) / pitch).floor().max(1.0) as usize + 1;
    let mut dep = Deposit::new(side, max_r);
    let mut bodies = Vec::with_capacity(n);
    let mut top = 0.0f64;
    for k in 0..n {
        let cell = k % (per_row * per_row);
        let sweep = k / (per_row * per_row);
        let shift = if sweep % 2 == 1 { 0.5 * pitch } else { 0.0 };
        let jitter = |rng: &mut Rng| rng.range(-0.15, 0.15) * pitch;
        let x = (bound + (cell % per_row) as f64 * pitch + shift + jitter(&mut rng))
            .clamp(bound, side - bound);
        let y = (bound + (cell / per_row) as f64 * pitch + shift + jitter(&mut rng))
            .clamp(bound, side - bound);
        let t = templates[rng.below(templates.len())].clone();
        let q = rng.unit_quaternion();
        let q = Quat::new_normalize(Quaternion::new(q[0], q[1], q[2], q[3]));
        let c = Vec3::from(t.centroid_m.unwrap_or_default());
        let parts: Vec<(Vec3, f64)> = t
            .spheres
            .iter()
            .map(|s| (q * (Vec3::from(s.center_m) - c), s.radius_m))
            .collect();
        let z = dep.height(&parts, x, y);
        let pos = Vec3::new(x, y, z);
        dep.place(&parts, pos);
        for (o, r) in &parts {
            top = top.max(pos.z + o.z + r);
        }
        bodies.push(BodyDef::clump(t, 0, pos, q));
    }
    Bed {
        kind: "clumps",
        materials: vec![material()],
        bodies,
        box_m: [side, side, top],
    }
}

fn builder(bed: &Bed, local_damping: f64, skin_fraction: f64) -> WorldBuilder {
    let [lx, ly, _] = bed.box_m;
    let plane = |p: Vec3, n: Vec3| WallDef {
        geometry: WallGeometry::Plane {
            point: p,
            normal: n,
        },
        material: 0,
        velocity_m_s: Vec3::zeros(),
    };
    WorldBuilder {
        materials: bed.materials.clone(),
        bodies: bed.bodies.clone(),
        walls: vec![
            plane(Vec3::zeros(), Vec3::z()),
            plane(Vec3::zeros(), Vec3::x()),
            plane(Vec3::new(lx, 0.0, 0.0), -Vec3::x()),
            plane(Vec3::zeros(), Vec3::y()),
            plane(Vec3::new(0.0, ly, 0.0), -Vec3::y()),
        ],
        gravity_m_s2: Vec3::new(0.0, 0.0, -GRAVITY),
        local_damping,
        time_step: TimeStep::SafetyFactor(0.2),
        skin_fraction,
        ..WorldBuilder::default()
    }
}

/// Copy the world's body state back into the bed's definitions.
fn adopt_state(bed: &mut Bed, w: &World) {
    let b = &w.bodies;
    for (k, def) in bed.bodies.iter_mut().enumerate() {
        def.position_m = b.pos[k];
        def.orientation = b.orientation(k);
        def.velocity_m_s = b.vel[k];
        def.angular_velocity_rad_s = b.omega[k];
    }
}

const STATE_F64: usize = 13;

fn save_state(bed: &Bed, path: &Path) -> std::io::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let mut f = BufWriter::new(std::fs::File::create(path)?);
    f.write_all(&(bed.bodies.len() as u64).to_le_bytes())?;
    for d in &bed.bodies {
        let q = d.orientation.quaternion();
        let vals: [f64; STATE_F64] = [
            d.position_m.x,
            d.position_m.y,
            d.position_m.z,
            q.w,
            q.i,
            q.j,
            q.k,
            d.velocity_m_s.x,
            d.velocity_m_s.y,
            d.velocity_m_s.z,
            d.angular_velocity_rad_s.x,
            d.angular_velocity_rad_s.y,
            d.angular_velocity_rad_s.z,
        ];
        for v in vals {
            f.write_all(&v.to_le_bytes())?;
        }
    }
    f.flush()
}

fn load_state(bed: &mut Bed, path: &Path) -> Option<()> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .ok()?
        .read_to_end(&mut bytes)
        .ok()?;
    let n = u64::from_le_bytes(bytes.get(..8)?.try_into().ok()?) as usize;
    if n != bed.bodies.len() || bytes.len() != 8 + n * STATE_F64 * 8 {
        return None;
    }
    let vals: Vec<f64> = bytes[8..]
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect();
    for (d, v) in bed.bodies.iter_mut().zip(vals.chunks_exact(STATE_F64)) {
        d.position_m = Vec3::new(v[0], v[1], v[2]);
        d.orientation = Quat::new_normalize(Quaternion::new(v[3], v[4], v[5], v[6]));
        d.velocity_m_s = Vec3::new(v[7], v[8], v[9]);
        d.angular_velocity_rad_s = Vec3::new(v[10], v[11], v[12]);
    }
    Some(())
}

/// Settle the bed (or load it from the cache).
fn settle(bed: &mut Bed, args: &BenchArgs) -> Result<(), String> {
    let path = args.cache_dir.join(format!(
        "bench-bed-{}-{}-s{}-{}.bin",
        bed.kind,
        bed.bodies.len(),
        args.seed,
        args.settle_steps
    ));
    if !args.no_cache && load_state(bed, &path).is_some() {
        println!("  settled bed read from {}", path.display());
        return Ok(());
    }
    let t0 = Instant::now();
    let mut w = builder(bed, 0.7, 0.5).build().map_err(|e| e.to_string())?;
    w.gravity_m_s2 = Vec3::new(0.0, 0.0, -args.settle_gravity);
    let relax = args.settle_steps / 2;
    for k in 0..args.settle_steps + relax {
        if k >= args.settle_steps {
            // Ramp down to normal gravity, so the bed does not spring back.
            let f = (k - args.settle_steps + 1) as f64 / relax as f64;
            let g = args.settle_gravity + (GRAVITY - args.settle_gravity) * f;
            w.gravity_m_s2 = Vec3::new(0.0, 0.0, -g);
        }
        w.step()
            .map_err(|e| format!("settling {}: {e}", bed.kind))?;
    }
    println!(
        "  settled {} steps ({} at {} m/s², {} at {GRAVITY} m/s²) in {:.1} s; unbalanced force ratio {:.2e}",
        args.settle_steps + relax,
        args.settle_steps,
        args.settle_gravity,
        relax,
        t0.elapsed().as_secs_f64(),
        w.unbalanced_force_ratio()
    );
    adopt_state(bed, &w);
    match save_state(bed, &path) {
        Ok(()) => println!("  settled bed cached in {}", path.display()),
        Err(e) => println!("  (could not cache the bed in {}: {e})", path.display()),
    }
    Ok(())
}

/// Bits of the whole body state and energy ledger, to compare runs.
fn fingerprint(w: &World) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |x: f64| {
        h ^= x.to_bits();
        h = h.wrapping_mul(0x0100_0000_01b3);
    };
    let b = &w.bodies;
    for k in 0..b.len() {
        b.pos[k].iter().for_each(|&x| eat(x));
        b.vel[k].iter().for_each(|&x| eat(x));
        b.omega[k].iter().for_each(|&x| eat(x));
        b.q_wp[k].coords.iter().for_each(|&x| eat(x));
    }
    for wall in &w.walls {
        wall.force_n.iter().for_each(|&x| eat(x));
    }
    let e = w.energy();
    for x in [
        e.kinetic_j,
        e.rotational_j,
        e.strain_j,
        e.gravity_j,
        e.friction_dissipated_j,
        e.damping_dissipated_j,
        e.boundary_work_j,
    ] {
        eat(x);
    }
    h
}

struct Measure {
    threads: usize,
    seconds: f64,
    fingerprint: u64,
    rebuilds: u64,
    /// The timed steps swept the pairs and bodies together (`World::sweeps`).
    swept: bool,
}

fn measure(bed: &Bed, args: &BenchArgs, threads: usize) -> Result<Measure, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| e.to_string())?;
    pool.install(|| {
        let mut w = builder(bed, args.local_damping, args.skin_fraction)
            .build()
            .map_err(|e| e.to_string())?;
        w.sphere_orientation = args.sphere_orientation;
        w.sweep = args.sweep;
        for _ in 0..5 {
            w.step().map_err(|e| e.to_string())?;
        }
        let swept = w.sweeps();
        let r0 = w.rebuilds();
        let t0 = Instant::now();
        w.run_steps(args.steps).map_err(|e| e.to_string())?;
        let seconds = t0.elapsed().as_secs_f64();
        Ok(Measure {
            threads,
            seconds,
            fingerprint: fingerprint(&w),
            rebuilds: w.rebuilds() - r0,
            swept,
        })
    })
}

fn bench_bed(mut bed: Bed, args: &BenchArgs) -> Result<(), String> {
    let n_bodies = bed.bodies.len();
    println!("bed: {} ({} bodies)", bed.kind, n_bodies);
    settle(&mut bed, args)?;
    let w = builder(&bed, args.local_damping, args.skin_fraction)
        .build()
        .map_err(|e| e.to_string())?;
    let n_spheres = w.spheres.len();
    let mut w = w;
    w.step().map_err(|e| e.to_string())?;
    let snapshot = w.snapshot_contacts();
    let active = snapshot.len();
    println!(
        "  {} spheres, box {:.3} × {:.3} × {:.3} m, dt = {:.4e} s (0.2 × critical), skin {:.2e} m",
        n_spheres, bed.box_m[0], bed.box_m[1], bed.box_m[2], w.dt_s, w.skin_m
    );
    let with_walls = snapshot.iter().filter(|c| c.wall.is_some()).count();
    println!(
        "  candidate pairs per sphere {:.2}, contacts per sphere {:.2} (incl. walls): {} sphere pairs, {} wall contacts",
        w.candidate_pairs() as f64 / n_spheres as f64,
        active as f64 / n_spheres as f64,
        active - with_walls,
        with_walls
    );
    if bed.kind == "spheres" {
        if let Some(path) = &args.write_lammps {
            write_lammps(&bed, path).map_err(|e| format!("{}: {e}", path.display()))?;
            println!("  LIGGGHTS data file written to {}", path.display());
            println!("  LIGGGHTS_DT={:.10e}", w.dt_s);
        }
    }
    drop(w);
    if args.steps == 0 {
        return Ok(());
    }
    let mut best: Vec<Option<Measure>> = args.threads.iter().map(|_| None).collect();
    for round in 0..args.rounds.max(1) {
        for (slot, &t) in args.threads.iter().enumerate() {
            let m = measure(&bed, args, t)?;
            let rate = (n_spheres as f64 * args.steps as f64) / m.seconds;
            println!(
                "  round {round}: {t} thread(s): {} steps in {:.3} s = {:.3e} sphere-steps/s ({:.1} ns per sphere-step), {} rebuilds{}",
                args.steps,
                m.seconds,
                rate,
                1e9 / rate,
                m.rebuilds,
                if m.swept { ", swept" } else { "" }
            );
            if best[slot].as_ref().is_none_or(|b| m.seconds < b.seconds) {
                best[slot] = Some(m);
            }
        }
    }
    let best: Vec<Measure> = best.into_iter().flatten().collect();
    let rate = |m: &Measure| (n_spheres as f64 * args.steps as f64) / m.seconds;
    println!("  best of {} round(s):", args.rounds.max(1));
    for m in &best {
        println!(
            "    {} thread(s): {:.3e} sphere-steps/s ({:.1} ns per sphere-step, {:.3e} body-steps/s)",
            m.threads,
            rate(m),
            1e9 / rate(m),
            n_bodies as f64 * args.steps as f64 / m.seconds
        );
    }
    if let (Some(a), Some(b)) = (best.first(), best.last()) {
        if best.len() > 1 {
            println!(
                "    speed-up {} → {} threads: {:.2}×",
                a.threads,
                b.threads,
                a.seconds / b.seconds
            );
        }
    }
    let same = best
        .windows(2)
        .all(|p| p[0].fingerprint == p[1].fingerprint);
    println!(
        "    final state bit-identical across thread counts: {} (fingerprint {:016x})",
        if same { "yes" } else { "NO" },
        best.first().map_or(0, |m| m.fingerprint)
    );
    if !same {
        return Err("results differ between thread counts".into());
    }
    Ok(())
}

/// The settled sphere bed as a LAMMPS data file (atom_style granular: id type diameter density
/// x y z), with velocities.
fn write_lammps(bed: &Bed, path: &Path) -> std::io::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let mut f = BufWriter::new(std::fs::File::create(path)?);
    let [lx, ly, lz] = bed.box_m;
    writeln!(f, "ballast bench bed: {} spheres\n", bed.bodies.len())?;
    writeln!(f, "{} atoms\n1 atom types\n", bed.bodies.len())?;
    writeln!(
        f,
        "0 {lx:.9} xlo xhi\n0 {ly:.9} ylo yhi\n0 {:.9} zlo zhi\n",
        lz * 1.5
    )?;
    writeln!(f, "Atoms\n")?;
    for (k, d) in bed.bodies.iter().enumerate() {
        let r = match d.shape {
            ballast_solver::BodyShape::Sphere { radius_m } => radius_m,
            ballast_solver::BodyShape::Clump(_) => continue,
        };
        let p = d.position_m;
        writeln!(
            f,
            "{} 1 {:.17e} {DENSITY} {:.17e} {:.17e} {:.17e}",
            k + 1,
            2.0 * r,
            p.x,
            p.y,
            p.z
        )?;
    }
    writeln!(f, "\nVelocities\n")?;
    for (k, d) in bed.bodies.iter().enumerate() {
        let (v, w) = (d.velocity_m_s, d.angular_velocity_rad_s);
        writeln!(
            f,
            "{} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e}",
            k + 1,
            v.x,
            v.y,
            v.z,
            w.x,
            w.y,
            w.z
        )?;
    }
    f.flush()
}

/// Run `shear bench`.
pub fn run(args: BenchArgs) -> Result<(), String> {
    if args.threads.contains(&0) {
        return Err("--threads: thread counts must be ≥ 1".into());
    }
    println!(
        "shear bench: {} timed steps per measurement, threads {:?}, {} round(s), local damping {}, sphere orientation {}, sweep {}",
        args.steps, args.threads, args.rounds, args.local_damping, args.sphere_orientation, args.sweep
    );
    probe_machine(&args, "before")?;
    if args.spheres > 0 {
        bench_bed(sphere_bed(args.spheres, args.seed), &args)?;
    }
    if args.clumps > 0 {
        bench_bed(clump_bed(args.clumps, args.seed), &args)?;
    }
    probe_machine(&args, "after")
}

/// Print the machine's state with each thread count of the bench (`--probe`).
fn probe_machine(args: &BenchArgs, when: &str) -> Result<(), String> {
    if !args.probe {
        return Ok(());
    }
    println!("machine {when} the beds:");
    for &t in &args.threads {
        println!("  {}", crate::probe::probe(t)?);
    }
    Ok(())
}
