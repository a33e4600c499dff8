//! `shear run`: lab tests (direct shear) from a scene, with a built-in quick default.
//!
//! Stages: prepare the specimen (or load one with `--specimen`), consolidate under the servo
//! at σn, shear the lower half at constant velocity to the scene's displacement. Outputs in
//! `--out`: `curve.csv`, `curve.svg`, `summary.json`, `specimen.json` and
//! `states/<label>/` at 0, 3, 5, 10 % shear strain and at the end.
//!
//! Fouled specimens (`[fouling]`, `--fouling coal|clay|reduced-friction --vci PERCENT`): the
//! fines are placed in the voids of the prepared (or loaded) specimen, then the test
//! consolidates (the fines settle under the servo) and shears; with reduced friction the
//! ballast friction is lowered instead. A `[geogrid]` is laid at the shear plane before the
//! ballast is placed; its strain is written with every state and at the end.

mod fouling;
mod geogrid;
mod outputs;
mod plot;
mod rate_check;

use std::path::{Path, PathBuf};
use std::time::Instant;

use ballast_boundary::{DampingFrame, MovingHalf};
use ballast_core::curve::write_curve_csv;
use ballast_core::units::parse_pressure_pa;
use ballast_core::CurvePoint;
use ballast_labtests::scene::FinesMaterialSection;
use ballast_labtests::{
    prepare, DirectShearSaved, DirectShearScene, DirectShearTest, SceneFines, Shape, Specimen,
};
use clap::Args;
use serde::{Deserialize, Serialize};

use crate::checkpoint::Checkpoint;
use crate::outputs::Recording;
use crate::progress::{Progress, StopFlag};
use outputs::{peak, write_state, write_summary, Recorders, Summary, STATE_STRAINS};

/// The built-in quick scene (a half-size box, same physics as `direct_shear_fresh.toml`).
const QUICK_SCENE: &str = include_str!("../../../fixtures/scenes/direct_shear_quick.toml");

/// Arguments of `shear run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Lab-test scene (TOML); omitted: the built-in quick direct shear test.
    pub scene: Option<std::path::PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "runs/direct_shear_quick")]
    pub out: std::path::PathBuf,
    /// Normal stress, e.g. 51kPa (overrides test.normal_stress_pa).
    #[arg(long)]
    pub normal_stress: Option<String>,
    /// Shear velocity of the lower half, m/s (overrides test.shear_velocity_m_s).
    #[arg(long)]
    pub shear_velocity: Option<f64>,
    /// PFC local damping α of the test (consolidation and shearing), 0 ≤ α < 1 (overrides
    /// test.local_damping; the specimen's preparation keeps its own).
    #[arg(long, allow_hyphen_values = true)]
    pub local_damping: Option<f64>,
    /// PFC local damping α while shearing only (the consolidation keeps --local-damping or
    /// test.local_damping; overrides test.shear_local_damping).
    #[arg(long, allow_hyphen_values = true)]
    pub shear_local_damping: Option<f64>,
    /// Critical damping ratio ζ of the dashpots between particles, 0 ≤ ζ < 1 (overrides
    /// ballast.damping_ratio; wall contacts keep walls.damping_ratio). Frame invariant, unlike
    /// local damping: with --local-damping 0 the only damping besides friction.
    #[arg(long, allow_hyphen_values = true)]
    pub damping_ratio: Option<f64>,
    /// Most steps of the consolidation (overrides test.consolidation_max_steps; it ends
    /// earlier once the specimen is at rest).
    #[arg(long)]
    pub consolidation_max_steps: Option<u64>,
    /// Plate speed below which the consolidation is at rest, m/s (overrides
    /// test.consolidation_rest_speed_m_s; default 1 % of the shear velocity).
    #[arg(long, allow_hyphen_values = true)]
    pub consolidation_rest_speed: Option<f64>,
    /// Which half moves while shearing: `lower` (the laboratory test) or `upper` (the upper
    /// half and plate at −v: the same test in the lower half's frame; overrides
    /// test.moving_half).
    #[arg(long, value_parser = ["lower", "upper"])]
    pub moving_half: Option<String>,
    /// What local damping damps against while shearing: `world` (PFC3D) or `box-halves`
    /// (each particle's velocity relative to the half of the box holding it; overrides
    /// test.local_damping_frame).
    #[arg(long, value_parser = ["world", "box-halves"])]
    pub local_damping_frame: Option<String>,
    /// Shear displacement over which the moving half accelerates from rest to the shear
    /// velocity, m (overrides test.shear_start_m; default 0, full speed from the first step).
    #[arg(long, allow_hyphen_values = true)]
    pub shear_start: Option<f64>,
    /// Smaller specimen with the same physics and gradation: half-size box, half the shear.
    #[arg(long)]
    pub quick: bool,
    /// Shear a prepared specimen (a `specimen.json` of an earlier run) instead of preparing one.
    #[arg(long)]
    pub specimen: Option<PathBuf>,
    /// Use equal-volume spheres instead of clumps.
    #[arg(long)]
    pub spheres: bool,
    /// Seed of the specimen's random draws (sizes, templates, orientations, placement;
    /// overrides specimen.seed): another seed, another specimen of the same gradation.
    #[arg(long, conflicts_with = "specimen")]
    pub seed: Option<u64>,
    /// Also run at half the shear rate on the same specimen and report the peak difference.
    #[arg(long)]
    pub rate_check: bool,
    /// With --rate-check: shear this many realizations of the consolidated specimen at both
    /// rates (each further one held 500 steps longer under σn) and compare the mean peaks.
    #[arg(long, default_value_t = 1)]
    pub realizations: u64,
    /// Fouling: `coal` or `clay` fines in the voids, or `reduced-friction` (ballast friction
    /// lowered by VCI); overrides the scene's [fouling].
    #[arg(long)]
    pub fouling: Option<String>,
    /// Void Contaminant Index of the fouling, % (overrides fouling.vci_percent).
    #[arg(long)]
    pub vci: Option<f64>,
    /// With fines: test steps per step of the fines (0: the largest their critical step
    /// allows; 1: every step, as the ballast; overrides fouling.step_ratio).
    #[arg(long)]
    pub fines_step_ratio: Option<u32>,
    /// With coal or clay fines: their rolling friction μ_r (PFC3D's rolling-resistance
    /// linear law; 0 by default, as in the seeds; overrides fouling.<preset>.rolling_friction).
    #[arg(long, allow_hyphen_values = true)]
    pub fines_rolling_friction: Option<f64>,
    /// With coal or clay fines: their friction coefficient μ (against each other and, as
    /// min(μ_fines, μ_ballast), against the rock; overrides fouling.<preset>.friction).
    #[arg(long, allow_hyphen_values = true)]
    pub fines_friction: Option<f64>,
    /// With coal or clay fines: their normal and shear stiffness kn = ks, N/m (the pair with
    /// the rock in series; overrides fouling.<preset>.kn_n_m and ks_n_m).
    #[arg(long, allow_hyphen_values = true)]
    pub fines_stiffness: Option<f64>,
    /// With coal or clay fines: their work of adhesion w, J/m² (the `adhesive` law, DMT pull
    /// 2π·w·R̄ on every contact of a fine; 0 turns it off; overrides
    /// fouling.<preset>.adhesion_j_m2).
    #[arg(long, allow_hyphen_values = true)]
    pub fines_adhesion: Option<f64>,
    /// With fines: also lower the ballast friction by VCI (seed 001's proposed method, the
    /// fines coating the rock; overrides fouling.coating).
    #[arg(long)]
    pub coating: bool,
    /// Run a geogrid scene without its grid (the unreinforced reference of the same scene);
    /// with `--specimen` of a reinforced run, the same ballast with its grid taken out.
    #[arg(long)]
    pub no_geogrid: bool,
    #[command(flatten)]
    pub recording: Recording,
}

/// The `[fouling.<preset>]` table a fines option `flag` overrides; an error naming the flag
/// when the scene has no coal or clay fines.
fn fines_section<'a>(
    scene: &'a mut DirectShearScene,
    flag: &str,
) -> Result<&'a mut FinesMaterialSection, String> {
    scene
        .fouling
        .as_mut()
        .filter(|f| f.model == "fines")
        .and_then(|f| f.overrides_mut())
        .ok_or_else(|| format!("{flag} needs coal or clay fines (--fouling coal|clay --vci V)"))
}

/// The scene with the command-line overrides.
fn load_scene(args: &RunArgs) -> Result<DirectShearScene, String> {
    let mut scene = match &args.scene {
        Some(p) => DirectShearScene::from_file(p)?,
        None => {
            let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes");
            DirectShearScene::parse(QUICK_SCENE, base)
                .map_err(|e| format!("built-in quick scene: {e}"))?
        }
    };
    if args.quick && args.scene.is_some() {
        let b = &mut scene.shear_box;
        b.length_m *= 0.5;
        b.width_m *= 0.5;
        b.height_m *= 0.5;
        // The gradation is kept, as in the built-in quick scene: an eighth of the particles.
        scene.test.shear_displacement_m *= 0.5;
        scene.test.output_every_m *= 0.5;
    }
    if let Some(s) = &args.normal_stress {
        scene.test.normal_stress_pa =
            parse_pressure_pa(s).map_err(|e| format!("--normal-stress: {e}"))?;
    }
    if let Some(v) = args.shear_velocity {
        scene.test.shear_velocity_m_s = v;
    }
    if let Some(a) = args.local_damping {
        scene.test.local_damping = a;
    }
    if let Some(a) = args.shear_local_damping {
        scene.test.shear_local_damping = Some(a);
    }
    if let Some(z) = args.damping_ratio {
        scene.ballast.damping_ratio = z;
    }
    if let Some(n) = args.consolidation_max_steps {
        scene.test.consolidation_max_steps = Some(n);
    }
    if let Some(v) = args.consolidation_rest_speed {
        scene.test.consolidation_rest_speed_m_s = Some(v);
    }
    if let Some(d) = args.shear_start {
        scene.test.shear_start_m = d;
    }
    if let Some(h) = &args.moving_half {
        scene.test.moving_half = match h.as_str() {
            "upper" => MovingHalf::Upper,
            _ => MovingHalf::Lower,
        };
    }
    if let Some(f) = &args.local_damping_frame {
        scene.test.local_damping_frame = match f.as_str() {
            "box-halves" => DampingFrame::BoxHalves,
            _ => DampingFrame::World,
        };
    }
    if args.spheres {
        scene.specimen.shape = Shape::Spheres;
    }
    if let Some(seed) = args.seed {
        scene.specimen.seed = seed;
    }
    fouling::apply_overrides(&mut scene, args.fouling.as_deref(), args.vci, args.coating)?;
    if let Some(r) = args.fines_step_ratio {
        match scene.fouling.as_mut() {
            Some(f) if f.model == "fines" => f.step_ratio = r,
            _ => return Err("--fines-step-ratio needs fines (--fouling coal|clay --vci V)".into()),
        }
    }
    if let Some(mu) = args.fines_friction {
        fines_section(&mut scene, "--fines-friction")?.friction = Some(mu);
    }
    if let Some(k) = args.fines_stiffness {
        let fines = fines_section(&mut scene, "--fines-stiffness")?;
        fines.kn_n_m = Some(k);
        fines.ks_n_m = Some(k);
    }
    if let Some(mu_r) = args.fines_rolling_friction {
        fines_section(&mut scene, "--fines-rolling-friction")?.rolling_friction = Some(mu_r);
    }
    if let Some(w) = args.fines_adhesion {
        fines_section(&mut scene, "--fines-adhesion")?.adhesion_j_m2 = Some(w);
    }
    if args.no_geogrid {
        match scene.geogrid.as_mut().filter(|g| g.enabled) {
            Some(g) => g.enabled = false,
            // With --specimen the grid to take out may be the specimen's.
            None if args.specimen.is_none() => {
                return Err(
                    "--no-geogrid: the scene has no [geogrid] (or geogrid.enabled = false), so \
                     there is no grid to take out"
                        .into(),
                )
            }
            None => {}
        }
    }
    scene.validate()?;
    Ok(scene)
}

/// Run `shear run`.
pub fn run(args: RunArgs) -> Result<(), String> {
    let started = Instant::now();
    if args.realizations == 0 {
        return Err("--realizations must be at least 1".into());
    }
    if args.realizations > 1 && !args.rate_check {
        return Err(format!(
            "--realizations {}: realizations are for the rate check; add --rate-check",
            args.realizations
        ));
    }
    let scene = load_scene(&args)?;
    let out = &args.out;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let stop = StopFlag::install();
    let specimen = match &args.specimen {
        Some(p) => Specimen::load(p)?,
        None => {
            let bar = Progress::new(1000, "preparing");
            let mut last_stage = String::new();
            let mut cb = |stage: &str, f: f64| {
                if stage != last_stage {
                    eprintln!("{stage} ({:.1} s)", started.elapsed().as_secs_f64());
                    last_stage = stage.to_string();
                }
                bar.message(format!("{stage} {f:.3}"));
                bar.set((f.clamp(0.0, 1.0) * 1000.0) as u64);
                !stop.requested()
            };
            let prep = prepare(&scene, &mut cb);
            bar.finish();
            let prep = prep.map_err(|e| format!("preparing the specimen: {e}"))?;
            if let Some(w) = &prep.warning {
                eprintln!("warning: {w}");
            }
            eprintln!(
                "specimen: {} particles, porosity {:.3} (target {}), {} steps (fastest particle while growing {:.1} m/s), {:.1} s",
                prep.specimen.particles.len(),
                prep.specimen.porosity,
                scene.specimen.porosity,
                prep.steps,
                prep.growth_max_speed_m_s,
                started.elapsed().as_secs_f64()
            );
            prep.specimen
        }
    };
    let mut specimen = specimen;
    if args.no_geogrid && specimen.geogrid_positions_m.take().is_some() {
        eprintln!(
            "--no-geogrid: the specimen's grid is taken out (the same ballast, unreinforced)"
        );
    }
    specimen.save(&out.join("specimen.json"))?;
    let (fines, report) = fouling::place(&scene, &specimen)?;
    let opts = args.recording.clone();
    let add = Additions {
        fines: fines.as_ref(),
        report: report.clone(),
    };
    let test = consolidated(&scene, &specimen, &add)?;
    // The rate check shears the same consolidated specimen: the two runs differ in the rate
    // alone (consolidated apart, they would also differ in how long each settled).
    let base = args.rate_check.then(|| (test.0.copy(), test.1));
    let summary = shear(&scene, &specimen, &add, test, out, &stop, started, &opts)?;
    println!(
        "peak shear stress {:.1} kPa at {:.2} % shear strain, τ/σn = {:.3}, max dilation {:.2} %, I = {:.1e}, {:.0} s",
        summary.peak_shear_stress_kpa,
        summary.shear_strain_at_peak_percent,
        summary.peak_stress_ratio,
        summary.max_dilation_percent,
        summary.inertial_number,
        summary.wall_seconds
    );
    if let (Some((base, steps)), true) = (base, summary.complete) {
        let mut slow = scene.clone();
        slow.test.shear_velocity_m_s *= 0.5;
        // Realization k of the consolidated specimen sheared under `sc` into `dir`: its peak.
        let shear_realization = |sc: &DirectShearScene, k: u64, dir: &Path| {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            let t = rate_check::realization(&base, k)?;
            let held = steps + k * rate_check::HOLD_STEPS;
            let s = shear(
                sc,
                &specimen,
                &add,
                (t, held),
                dir,
                &stop,
                Instant::now(),
                &Recording::default(),
            )?;
            if !s.complete {
                return Err("stopped before the end; what was written is kept".to_string());
            }
            Ok(s.peak_shear_stress_kpa)
        };
        let (mut pairs, mut bands) = (Vec::new(), Vec::new());
        for k in 0..args.realizations {
            let dir = match k {
                0 => out.to_path_buf(),
                k => out.join("realizations").join(k.to_string()),
            };
            let full_kpa = if k == 0 {
                summary.peak_shear_stress_kpa
            } else {
                eprintln!(
                    "realization {k}: the consolidated specimen held {} steps longer",
                    k * rate_check::HOLD_STEPS
                );
                shear_realization(&scene, k, &dir)?
            };
            eprintln!("half rate, on the same consolidated specimen:");
            let half_kpa = shear_realization(&slow, k, &dir.join("half_rate"))?;
            pairs.push(rate_check::Pair { full_kpa, half_kpa });
            bands.push(rate_check::bands(
                &dir.join("curve.csv"),
                &dir.join("half_rate").join("curve.csv"),
            )?);
        }
        rate_check::report(out, scene.test.shear_velocity_m_s, &pairs, &bands)?;
    }
    if let (Some(n), Some(v)) = (summary.fines, summary.vci_percent) {
        println!("fines:    {n} in the voids, VCI {v:.2} %");
    }
    if let Some(b) = summary.broken_bonds {
        println!(
            "geogrid:  {b} broken bonds, max strain {:.3} % ({})",
            summary.geogrid_max_strain_percent.unwrap_or(0.0),
            out.join("geogrid_strain.csv").display()
        );
    }
    println!("curve:    {}", out.join("curve.csv").display());
    println!("picture:  {}", out.join("curve.svg").display());
    println!("summary:  {}", out.join("summary.json").display());
    println!("states:   {}", out.join("states").display());
    if !summary.complete {
        return Err("stopped before the end; what was written is kept".into());
    }
    Ok(())
}

/// Where the shear stage is: everything besides the test itself that a restart needs.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ShearProgress {
    curve: Vec<CurvePoint>,
    acc: (f64, f64, usize),
    next_row: f64,
    next_state: usize,
    k: u64,
    steps: u64,
    total: u64,
    inertial: f64,
    wall_seconds_before: f64,
    fouling: Option<fouling::FoulingReport>,
    geogrid_max_strain_percent: Option<f64>,
    consolidation_creep_m_s: f64,
}

/// Fines placed for the run (shared by the rate check) and what the summary says of them.
struct Additions<'a> {
    fines: Option<&'a SceneFines>,
    report: Option<fouling::FoulingReport>,
}

/// A checkpoint of `shear run`: scene, specimen, test and progress.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunCheckpoint {
    scene: DirectShearScene,
    specimen: Specimen,
    test: DirectShearSaved,
    progress: ShearProgress,
}

/// Build the test of `specimen` under `scene` and consolidate it (the fines settle first).
/// Returns the test, ready to shear, and the steps taken.
fn consolidated(
    scene: &DirectShearScene,
    specimen: &Specimen,
    add: &Additions,
) -> Result<(DirectShearTest, u64), String> {
    let mut test = DirectShearTest::with_fines(scene, specimen, add.fines)?;
    eprintln!(
        "{} bodies ({} spheres), {} bonds: Δt = {:.3e} s ({} of the critical {:.3e} s)",
        test.world.bodies.len(),
        test.world.spheres.len(),
        test.world.bond_set().len(),
        test.world.dt_s,
        scene.test.safety_factor,
        test.world.critical_dt_s
    );
    let stage = std::time::Instant::now();
    let settled = {
        let bar = Progress::new(1, "settling fines");
        let r = test.settle_fines_with_progress(0.4, &mut |n, total| {
            bar.set_length(total);
            bar.set(n);
        });
        bar.finish();
        r?
    };
    if let Some(s) = settled {
        let scaled = if s.mass_scale > 1.0 {
            format!(" (fines {:.1} times heavier while settling)", s.mass_scale)
        } else {
            String::new()
        };
        let (touching, _) = test.fines_state().unwrap_or((0.0, 0.0));
        let how = if s.at_cap {
            format!("not yet at rest after {} steps", s.steps)
        } else {
            format!("settled in {} steps", s.steps)
        };
        let cap = if s.at_cap { " (the 0.4 s cap)" } else { "" };
        eprintln!(
            "fines {how} of {:.2e} s with the ballast held{cap}{scaled}: mean speed {:.1e} m/s, \
             unbalanced force {:.1} % of their weight, {:.0} % touching something, {:.0} % below the shear plane, {:.0} s",
            s.step_s,
            s.mean_speed_m_s,
            100.0 * s.unbalanced_weight_fraction,
            100.0 * touching,
            100.0 * test.fines_below_shear_plane().unwrap_or(0.0),
            stage.elapsed().as_secs_f64()
        );
    }
    let stage = std::time::Instant::now();
    let consolidation_max = scene.test.consolidation_cap(test.world.dt_s);
    let steps = {
        let bar = Progress::new(1, "consolidating");
        let r = test.consolidate_with_progress(consolidation_max, &mut |n, total| {
            bar.set_length(total);
            bar.set(n);
        });
        bar.finish();
        r?
    };
    let creep = test.consolidation_creep_m_s;
    eprintln!(
        "consolidated under {:.1} kPa in {steps} steps: porosity {:.3}, unbalanced force ratio {:.1e}, plate creep {creep:.1e} m/s, {:.0} s",
        scene.test.normal_stress_pa * 1e-3,
        test.porosity(),
        test.world.unbalanced_force_ratio(),
        stage.elapsed().as_secs_f64()
    );
    if creep.abs() > 0.01 * test.shear_velocity_m_s {
        eprintln!(
            "warning: the specimen still {} under σn at {:.1e} m/s, {:.1} % of the shear velocity: it keeps doing so while it is sheared, and a slower test gives it more time to (a loose specimen creeps; see docs/direct-shear.md, rate check)",
            if creep > 0.0 { "compacts" } else { "swells" },
            creep.abs(),
            100.0 * creep.abs() / test.shear_velocity_m_s
        );
    }
    if test.fines.is_some() {
        let r = test.fines_step_ratio();
        eprintln!(
            "fines on their own step: {:.2e} s, once every {r} test steps ([fouling] step_ratio; 1: every step)",
            test.world.dt_s * r as f64
        );
    }
    if let Some((touching, speed)) = test.fines_state() {
        eprintln!(
            "fines at the start of shearing: {:.0} % touching a particle, a wall or a fine, mean speed {:.1e} m/s, {:.0} % below the shear plane",
            100.0 * touching,
            speed,
            100.0 * test.fines_below_shear_plane().unwrap_or(0.0)
        );
    }
    Ok((test, steps))
}

/// Shear a consolidated `test` (its consolidation took `steps`) at `scene`'s shear velocity,
/// writing the outputs in `out`.
#[allow(clippy::too_many_arguments)]
fn shear(
    scene: &DirectShearScene,
    specimen: &Specimen,
    add: &Additions,
    (mut test, steps): (DirectShearTest, u64),
    out: &Path,
    stop: &StopFlag,
    started: Instant,
    opts: &Recording,
) -> Result<Summary, String> {
    test.shear_velocity_m_s = scene.test.shear_velocity_m_s;
    if let Some(a) = scene.test.shear_local_damping {
        test.world.local_damping = a;
    }
    let creep = test.consolidation_creep_m_s;
    let total = test.steps_for(scene.test.shear_displacement_m);
    let inertial = test.inertial_number();
    eprintln!(
        "shearing at {} m/s: Δt = {:.2e} s, {} steps, I = {:.1e}",
        test.shear_velocity_m_s, test.world.dt_s, total, inertial
    );
    let progress = ShearProgress {
        curve: Vec::new(),
        acc: (0.0, 0.0, 0),
        next_row: 0.0,
        next_state: 0,
        k: 0,
        steps,
        total,
        inertial,
        wall_seconds_before: 0.0,
        fouling: add.report.clone(),
        geogrid_max_strain_percent: None,
        consolidation_creep_m_s: creep,
    };
    shear_loop(scene, specimen, out, stop, started, opts, test, progress)
}

/// Continue a `shear run` from its checkpoint.
pub fn resume_from(ckpt: RunCheckpoint, out: &Path, opts: &Recording) -> Result<(), String> {
    let started = Instant::now();
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let test = DirectShearTest::from_state(ckpt.test);
    eprintln!(
        "resuming the shear stage at step {} of {}",
        ckpt.progress.k, ckpt.progress.total
    );
    let stop = StopFlag::install();
    let summary = shear_loop(
        &ckpt.scene,
        &ckpt.specimen,
        out,
        &stop,
        started,
        opts,
        test,
        ckpt.progress,
    )?;
    println!("curve:    {}", out.join("curve.csv").display());
    if !summary.complete {
        return Err("stopped before the end; what was written is kept".into());
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn shear_loop(
    scene: &DirectShearScene,
    specimen: &Specimen,
    out: &Path,
    stop: &StopFlag,
    started: Instant,
    opts: &Recording,
    mut test: DirectShearTest,
    mut pr: ShearProgress,
) -> Result<Summary, String> {
    let bx = test.shear_box;
    let h = test.specimen_height_m;
    let total = pr.total;
    let mut rec = Recorders::open(opts)?;
    let grid = geogrid::rest_grid(scene)?.filter(|_| test.geogrid.is_some());
    let bar = Progress::new(total, "shearing");
    let every = scene.test.output_every_m;
    let target_kpa = scene.test.normal_stress_pa * 1e-3;
    let mut complete = true;
    let mut failure = None;
    while pr.k < total {
        if stop.requested() {
            complete = false;
            break;
        }
        let k = pr.k;
        let s = match test.step(true) {
            Ok(s) => s,
            Err(e) => {
                // Keep what the run reached: curve, end state and a summary that says why.
                complete = false;
                failure = Some(e);
                break;
            }
        };
        pr.k += 1;
        pr.steps += 1;
        pr.acc.0 += s.shear_stress_pa;
        pr.acc.1 += s.normal_stress_pa;
        pr.acc.2 += 1;
        if s.shear_displacement_m >= pr.next_row || k + 1 == total {
            let mut avg = s;
            avg.shear_stress_pa = pr.acc.0 / pr.acc.2 as f64;
            avg.normal_stress_pa = pr.acc.1 / pr.acc.2 as f64;
            pr.acc = (0.0, 0.0, 0);
            let p = avg.curve_point(bx.length_m, h);
            pr.curve.push(p);
            pr.next_row += every;
            if pr.curve.len().is_multiple_of(20) {
                write_curve_csv(&out.join("curve.csv"), &pr.curve).map_err(|e| e.to_string())?;
                bar.message(format!(
                    "τ {:.1} kPa, σn {:.1} kPa",
                    p.shear_stress_kpa, p.normal_stress_kpa
                ));
            }
            rec.write(&test.world, &p, target_kpa)?;
            while pr.next_state < STATE_STRAINS.len()
                && p.shear_strain_percent >= STATE_STRAINS[pr.next_state].0
            {
                let label = STATE_STRAINS[pr.next_state].1;
                write_state(out, label, &test.world, &p)?;
                if let Some(g) = &grid {
                    geogrid::write_strain(&out.join("states").join(label), g, &test)?;
                }
                pr.next_state += 1;
            }
        }
        if let Some(n) = opts.checkpoint_every {
            if n > 0 && pr.k.is_multiple_of(n) && pr.k < total {
                let ckpt = RunCheckpoint {
                    scene: scene.clone(),
                    specimen: specimen.clone(),
                    test: test.save_state(),
                    progress: ShearProgress {
                        wall_seconds_before: pr.wall_seconds_before
                            + started.elapsed().as_secs_f64(),
                        ..pr.clone()
                    },
                };
                crate::checkpoint::save(out, pr.k, Checkpoint::DirectShear(Box::new(ckpt)))?;
            }
        }
        if k.is_multiple_of(500) {
            bar.set(k);
        }
    }
    bar.finish();
    rec.finish()?;
    let curve = &pr.curve;
    let steps = pr.steps;
    let inertial = pr.inertial;
    let last = test.state().curve_point(bx.length_m, h);
    write_state(out, "end", &test.world, &last)?;
    if let Some(g) = &grid {
        geogrid::write_strain(&out.join("states").join("end"), g, &test)?;
        pr.geogrid_max_strain_percent = Some(geogrid::write_strain(out, g, &test)?);
    }
    write_curve_csv(&out.join("curve.csv"), curve).map_err(|e| e.to_string())?;
    let label = match scene.specimen.shape {
        Shape::Clumps => "clumps",
        Shape::Spheres => "spheres",
    };
    let caption = format!(
        "σn = {:.0} kPa, {label}",
        scene.test.normal_stress_pa * 1e-3
    );
    if let Err(e) = plot::write_curve_picture(out, curve, &caption) {
        eprintln!("warning: curve picture not written: {e}");
    }
    let (tp, ep, ratio, dil) = peak(curve);
    let (clumps, spheres) = specimen.counts();
    let fines_material = test
        .fines
        .as_ref()
        .map(|f| &test.world.materials[test.world.bodies.material[f.first_body] as usize]);
    let summary = Summary {
        peak_shear_stress_kpa: tp,
        shear_strain_at_peak_percent: ep,
        max_dilation_percent: dil,
        peak_stress_ratio: ratio,
        porosity: 1.0 - specimen.solid_volume_m3() / (bx.length_m * bx.width_m * h),
        porosity_sphere_union: 1.0
            - specimen.sphere_union_volume_m3() / (bx.length_m * bx.width_m * h),
        clumps,
        spheres,
        steps,
        time_step_s: test.world.dt_s,
        wall_seconds: pr.wall_seconds_before + started.elapsed().as_secs_f64(),
        inertial_number: inertial,
        consolidation_creep_m_s: pr.consolidation_creep_m_s,
        normal_stress_kpa: scene.test.normal_stress_pa * 1e-3,
        shape: label.into(),
        shear_velocity_m_s: test.shear_velocity_m_s,
        complete,
        error: failure.clone(),
        fouling: pr.fouling.as_ref().map(|f| f.model.clone()),
        fines: pr.fouling.as_ref().and_then(|f| f.fines),
        vci_percent: pr.fouling.as_ref().map(|f| f.vci_percent),
        fines_step_ratio: test.fines.as_ref().map(|_| test.fines_step_ratio()),
        fines_adhesion_j_m2: fines_material.map(|m| m.adhesion_j_m2),
        fines_friction: fines_material.map(|m| m.friction),
        fines_kn_n_m: fines_material.map(|m| m.kn_n_m),
        fines_rolling_friction: fines_material.map(|m| m.rolling_friction),
        ballast_friction: test.world.materials[0].friction,
        local_damping: test.world.local_damping,
        damping_ratio: test.world.materials[0].damping_ratio,
        moving_half: test.moving_half.name().into(),
        local_damping_frame: test.damping_frame.name().into(),
        shear_start_m: test.shear_start_m,
        broken_bonds: test.geogrid.as_ref().map(|_| test.world.broken_bonds()),
        geogrid_max_strain_percent: pr.geogrid_max_strain_percent,
    };
    write_summary(out, &summary)?;
    if let Some(e) = failure {
        return Err(format!(
            "{e}; the curve, the end state and summary.json up to here are in {}",
            out.display()
        ));
    }
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::{load_scene, RunArgs};
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        run: RunArgs,
    }

    #[test]
    fn seed_draws_another_specimen_and_cannot_reshear_a_saved_one() {
        let parse =
            |args: &[&str]| Cli::try_parse_from(std::iter::once("run").chain(args.iter().copied()));
        let quick = load_scene(&parse(&[]).unwrap().run).unwrap();
        let other = load_scene(&parse(&["--seed", "7"]).unwrap().run).unwrap();
        assert_eq!(other.specimen.seed, 7);
        assert_ne!(
            quick.specimen.seed, 7,
            "the built-in scene's own seed must differ"
        );
        // A saved specimen was drawn already: a seed for it is refused, naming both flags.
        let err = parse(&["--seed", "7", "--specimen", "s.json"])
            .err()
            .expect("--seed with --specimen must be refused")
            .to_string();
        assert!(
            err.contains("--seed") && err.contains("--specimen"),
            "{err}"
        );
    }

    #[test]
    fn local_damping_overrides_the_test_and_is_checked() {
        let parse =
            |args: &[&str]| Cli::try_parse_from(std::iter::once("run").chain(args.iter().copied()));
        let quick = load_scene(&parse(&[]).unwrap().run).unwrap();
        assert_eq!(quick.test.local_damping, 0.7);
        let light = load_scene(&parse(&["--local-damping", "0.1"]).unwrap().run).unwrap();
        assert_eq!(light.test.local_damping, 0.1);
        assert_eq!(quick.test.shear_local_damping, None);
        let split = load_scene(&parse(&["--shear-local-damping", "0"]).unwrap().run).unwrap();
        assert_eq!(
            (split.test.local_damping, split.test.shear_local_damping),
            (0.7, Some(0.0))
        );
        assert_eq!(quick.ballast.damping_ratio, 0.0);
        let dashpots = parse(&[
            "--damping-ratio",
            "0.3",
            "--consolidation-max-steps",
            "9000",
        ]);
        let dashpots = load_scene(&dashpots.unwrap().run).unwrap();
        assert_eq!(dashpots.ballast.damping_ratio, 0.3);
        assert_eq!(dashpots.walls.damping_ratio, 0.0);
        assert_eq!(dashpots.test.consolidation_max_steps, Some(9000));
        assert_eq!(quick.test.consolidation_rest_speed(), 0.01 * 0.2);
        let rested = parse(&["--consolidation-rest-speed", "1e-6"]);
        let rested = load_scene(&rested.unwrap().run).unwrap();
        assert_eq!(rested.test.consolidation_rest_speed(), 1e-6);
        assert_eq!(quick.test.shear_start_m, 0.0);
        let eased = load_scene(&parse(&["--shear-start", "0.001"]).unwrap().run).unwrap();
        assert_eq!(eased.test.shear_start_m, 0.001);
        assert_eq!(
            quick.test.local_damping_frame,
            ballast_boundary::DampingFrame::World
        );
        let halves = parse(&["--local-damping-frame", "box-halves"]).unwrap();
        let halves = load_scene(&halves.run).unwrap();
        assert_eq!(
            halves.test.local_damping_frame,
            ballast_boundary::DampingFrame::BoxHalves
        );
        assert!(parse(&["--local-damping-frame", "halves"]).is_err());
        // Bad values reach the scene check, which names the field ("-1e-6" is a value, not a
        // flag; a start must be less than the quick test's 18.5 mm of shear).
        for (flag, bad, field) in [
            ("--local-damping", &["1", "-0.2"][..], "test.local_damping"),
            (
                "--shear-local-damping",
                &["1", "-0.2"],
                "test.shear_local_damping",
            ),
            (
                "--consolidation-rest-speed",
                &["0", "-0.001", "-1e-6"],
                "test.consolidation_rest_speed_m_s",
            ),
            ("--shear-start", &["-0.001", "0.0185"], "test.shear_start_m"),
            ("--damping-ratio", &["1", "-0.1"], "damping_ratio"),
        ] {
            for &bad in bad {
                let err = load_scene(&parse(&[flag, bad]).unwrap().run).unwrap_err();
                assert!(err.contains(field), "{flag} {bad}: {err}");
            }
        }
    }
}
