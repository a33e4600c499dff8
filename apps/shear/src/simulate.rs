//! `shear simulate SCENE.toml --out DIR`: run a generic scene and write its trace, wall forces
//! and energy ledger.

use std::io::Write;
use std::path::{Path, PathBuf};

use ballast_core::units::Num;
use ballast_solver::scene::Scene;
use ballast_solver::World;
use clap::Args;

use crate::progress::{Progress, StopFlag};

/// Arguments of `shear simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Output directory (created).
    #[arg(long)]
    pub out: PathBuf,
}

/// Flushed CSV file: a killed run leaves complete rows.
pub struct CsvFile {
    path: PathBuf,
    w: std::io::BufWriter<std::fs::File>,
}

impl CsvFile {
    /// Create with a header line.
    pub fn create(path: &Path, header: &str) -> Result<Self, String> {
        let f = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut s = Self {
            path: path.to_path_buf(),
            w: std::io::BufWriter::new(f),
        };
        s.line(header)?;
        Ok(s)
    }
    /// Append one line.
    pub fn line(&mut self, text: &str) -> Result<(), String> {
        writeln!(self.w, "{text}").map_err(|e| format!("{}: {e}", self.path.display()))
    }
    /// Flush to disk.
    pub fn flush(&mut self) -> Result<(), String> {
        self.w
            .flush()
            .map_err(|e| format!("{}: {e}", self.path.display()))
    }
}

/// The three output files of a simulation.
pub struct SimulationOutputs {
    trace: CsvFile,
    walls: CsvFile,
    energy: CsvFile,
}

impl SimulationOutputs {
    /// Create the files in `dir`.
    pub fn create(dir: &Path) -> Result<Self, String> {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        Ok(Self {
            trace: CsvFile::create(
                &dir.join("trace.csv"),
                "step,time_s,body,x_m,y_m,z_m,qw,qx,qy,qz,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s",
            )?,
            walls: CsvFile::create(&dir.join("walls.csv"), "step,time_s,wall,fx_n,fy_n,fz_n")?,
            energy: CsvFile::create(
                &dir.join("energy.csv"),
                "step,time_s,kinetic_j,rotational_j,strain_j,gravity_j,damping_dissipated_j,friction_dissipated_j,boundary_work_j",
            )?,
        })
    }

    /// Write one output step of `world` (numbers in shortest round-trip form: bit-exact).
    pub fn write(&mut self, world: &World) -> Result<(), String> {
        let (step, t) = (world.step, world.time_s);
        let b = &world.bodies;
        for k in 0..b.len() {
            let (x, v, w, q) = (b.pos[k], b.vel[k], b.omega[k], b.orientation(k));
            let mut row = format!("{step},{},{k}", Num(t));
            for c in [
                x.x, x.y, x.z, q.w, q.i, q.j, q.k, v.x, v.y, v.z, w.x, w.y, w.z,
            ] {
                row.push_str(&format!(",{}", Num(c)));
            }
            self.trace.line(&row)?;
        }
        for (k, wall) in world.walls.iter().enumerate() {
            let f = wall.force_n;
            self.walls.line(&format!(
                "{step},{},{k},{},{},{}",
                Num(t),
                Num(f.x),
                Num(f.y),
                Num(f.z)
            ))?;
        }
        let e = world.energy();
        let mut row = format!("{step},{}", Num(t));
        for c in [
            e.kinetic_j,
            e.rotational_j,
            e.strain_j,
            e.gravity_j,
            e.damping_dissipated_j,
            e.friction_dissipated_j,
            e.boundary_work_j,
        ] {
            row.push_str(&format!(",{}", Num(c)));
        }
        self.energy.line(&row)?;
        self.trace.flush()?;
        self.walls.flush()?;
        self.energy.flush()
    }
}

/// Run `shear simulate`.
pub fn run(args: SimulateArgs) -> Result<(), String> {
    let scene = Scene::from_file(&args.scene).map_err(|e| e.to_string())?;
    let builder = scene
        .to_builder()
        .map_err(|e| format!("{}: {e}", args.scene.display()))?;
    let mut world = builder
        .build()
        .map_err(|e| format!("{}: {e}", args.scene.display()))?;
    let steps = (scene.simulation.duration_s / world.dt_s).ceil() as u64;
    let every = scene.simulation.output_every_steps;
    eprintln!(
        "{} bodies, {} spheres, {} walls; time step {:e} s (critical estimate {:e} s); {steps} steps",
        world.bodies.len(),
        world.spheres.len(),
        world.walls.len(),
        world.dt_s,
        world.critical_dt_s
    );
    let mut out = SimulationOutputs::create(&args.out)?;
    out.write(&world)?;
    let stop = StopFlag::install();
    let progress = Progress::new(steps, "simulate");
    let started = std::time::Instant::now();
    while world.step < steps {
        if stop.requested() {
            progress.finish();
            eprintln!(
                "stopped by Ctrl-C at step {}; outputs in {} are complete up to there",
                world.step,
                args.out.display()
            );
            return Ok(());
        }
        if let Err(e) = world.step() {
            progress.finish();
            out.write(&world)?;
            return Err(format!(
                "{e}\noutputs up to the failure are in {}",
                args.out.display()
            ));
        }
        if world.step % every == 0 || world.step == steps {
            out.write(&world)?;
            progress.set(world.step);
        }
    }
    progress.finish();
    let secs = started.elapsed().as_secs_f64();
    eprintln!(
        "done: {steps} steps in {secs:.2} s ({:.3e} sphere-steps/s); outputs in {}",
        steps as f64 * world.spheres.len() as f64 / secs.max(1e-9),
        args.out.display()
    );
    Ok(())
}
