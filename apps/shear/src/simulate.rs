//! `shear simulate SCENE.toml --out DIR` and `shear resume CKPT --out DIR`: run a generic
//! scene and write its trace, wall forces and energy ledger; optionally an MCAP recording,
//! ParaView files and restartable checkpoints.

use std::path::{Path, PathBuf};

use ballast_core::units::Num;
use ballast_io::{Frame, McapRecorder, VtkWriter};
use ballast_solver::scene::Scene;
use ballast_solver::{World, WorldState};
use clap::Args;
use serde::{Deserialize, Serialize};

use crate::outputs::{frame_of, CsvFile, Recording};
use crate::progress::{Progress, StopFlag};

/// Options shared by `simulate` and `resume`.
#[derive(Debug, Args, Clone, Default)]
pub struct OutputOptions {
    /// Output directory (created).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub recording: Recording,
}

/// Arguments of `shear simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    #[command(flatten)]
    pub output: OutputOptions,
}

/// What a `simulate` checkpoint holds: the world and where the run is going.
#[derive(Debug, Serialize, Deserialize)]
pub struct SimulateCheckpoint {
    steps_total: u64,
    output_every: u64,
    world: WorldState,
}

const TRACE_HEADER: &str =
    "step,time_s,body,x_m,y_m,z_m,qw,qx,qy,qz,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s";
const WALLS_HEADER: &str = "step,time_s,wall,fx_n,fy_n,fz_n";
const ENERGY_HEADER: &str = "step,time_s,kinetic_j,rotational_j,strain_j,gravity_j,damping_dissipated_j,friction_dissipated_j,boundary_work_j";

/// The output files of a simulation.
struct SimulationOutputs {
    trace: CsvFile,
    walls: CsvFile,
    energy: CsvFile,
    record: Option<McapRecorder>,
    vtk: Option<VtkWriter>,
    frame: Frame,
}

impl SimulationOutputs {
    /// Create the files; when `resume_after` is given, keep the rows of existing files up to
    /// that step and continue them.
    fn open(opt: &OutputOptions, resume_after: Option<u64>) -> Result<Self, String> {
        let dir = &opt.out;
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let open = |name: &str, header: &str| match resume_after {
            Some(step) => CsvFile::continue_after(&dir.join(name), header, step),
            None => CsvFile::create(&dir.join(name), header),
        };
        let record = match &opt.recording.record {
            Some(p) => Some(McapRecorder::create(p).map_err(|e| e.to_string())?),
            None => None,
        };
        let vtk = match &opt.recording.vtk {
            Some(p) => Some(VtkWriter::new(p).map_err(|e| e.to_string())?),
            None => None,
        };
        Ok(Self {
            trace: open("trace.csv", TRACE_HEADER)?,
            walls: open("walls.csv", WALLS_HEADER)?,
            energy: open("energy.csv", ENERGY_HEADER)?,
            record,
            vtk,
            frame: Frame::default(),
        })
    }

    /// Write one output step (numbers in shortest round-trip form: bit-exact).
    fn write(&mut self, world: &World) -> Result<(), String> {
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
        let values = [
            e.kinetic_j,
            e.rotational_j,
            e.strain_j,
            e.gravity_j,
            e.damping_dissipated_j,
            e.friction_dissipated_j,
            e.boundary_work_j,
        ];
        let mut row = format!("{step},{}", Num(t));
        for c in values {
            row.push_str(&format!(",{}", Num(c)));
        }
        self.energy.line(&row)?;
        self.trace.flush()?;
        self.walls.flush()?;
        self.energy.flush()?;
        if self.record.is_some() || self.vtk.is_some() {
            frame_of(world, &mut self.frame);
            for (name, v) in ENERGY_HEADER.split(',').skip(2).zip(values) {
                self.frame.set_scalar(name, v);
            }
            if let Some(r) = &mut self.record {
                r.write_frame(&self.frame).map_err(|e| e.to_string())?;
            }
            if let Some(v) = &mut self.vtk {
                v.write_frame(&self.frame).map_err(|e| e.to_string())?;
            }
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<(), String> {
        if let Some(r) = &mut self.record {
            r.finish().map_err(|e| e.to_string())?;
        }
        if let Some(v) = &mut self.vtk {
            v.finish().map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

/// Run `shear simulate`.
pub fn run(args: SimulateArgs) -> Result<(), String> {
    let scene = Scene::from_file(&args.scene).map_err(|e| e.to_string())?;
    let builder = scene
        .to_builder()
        .map_err(|e| format!("{}: {e}", args.scene.display()))?;
    let world = builder
        .build()
        .map_err(|e| format!("{}: {e}", args.scene.display()))?;
    let steps = (scene.simulation.duration_s / world.dt_s).ceil() as u64;
    eprintln!(
        "{} bodies, {} spheres, {} walls; time step {:e} s (critical estimate {:e} s); {steps} steps",
        world.bodies.len(),
        world.spheres.len(),
        world.walls.len(),
        world.dt_s,
        world.critical_dt_s
    );
    let mut out = SimulationOutputs::open(&args.output, None)?;
    out.write(&world)?;
    drive(
        world,
        steps,
        scene.simulation.output_every_steps,
        &args.output,
        out,
    )
}

/// Continue a `simulate` run from its checkpoint.
pub fn resume_from(ckpt: SimulateCheckpoint, opt: &OutputOptions) -> Result<(), String> {
    let world = World::from_state(ckpt.world);
    eprintln!(
        "resuming at step {} of {} (t = {:e} s)",
        world.step, ckpt.steps_total, world.time_s
    );
    let out = SimulationOutputs::open(opt, Some(world.step))?;
    drive(world, ckpt.steps_total, ckpt.output_every, opt, out)
}

/// The most steps run between two looks at Ctrl-C.
const MAX_RUN: u64 = 1000;

fn drive(
    mut world: World,
    steps: u64,
    every: u64,
    opt: &OutputOptions,
    mut out: SimulationOutputs,
) -> Result<(), String> {
    let stop = StopFlag::install();
    let progress = Progress::new(steps, "simulate");
    progress.set(world.step);
    let started = std::time::Instant::now();
    let first = world.step;
    let result = loop {
        if world.step >= steps {
            break Ok(());
        }
        if stop.requested() {
            eprintln!(
                "stopped by Ctrl-C at step {}; outputs are complete up to there",
                world.step
            );
            break Ok(());
        }
        // Up to the next output, checkpoint or end (and at most `MAX_RUN` steps, so that
        // Ctrl-C is heard): the steps between keep no contact records (`World::run_steps`).
        let next = |n: u64| (world.step / n + 1) * n;
        let checkpoint = opt.recording.checkpoint_every.filter(|&n| n > 0);
        let to = [
            next(every.max(1)),
            checkpoint.map_or(steps, next),
            steps,
            world.step + MAX_RUN,
        ]
        .into_iter()
        .min()
        .unwrap_or(steps);
        if let Err(e) = world.run_steps(to - world.step) {
            let _ = out.write(&world);
            break Err(format!(
                "{e}\noutputs up to the failure are in {}",
                opt.out.display()
            ));
        }
        if world.step.is_multiple_of(every) || world.step == steps {
            out.write(&world)?;
            progress.set(world.step);
        }
        if let Some(n) = opt.recording.checkpoint_every {
            if n > 0 && world.step.is_multiple_of(n) {
                save_checkpoint(&opt.out, &world, steps, every)?;
            }
        }
    };
    progress.finish();
    out.finish()?;
    write_state(&opt.out.join("states/end"), &world)?;
    result?;
    let secs = started.elapsed().as_secs_f64();
    eprintln!(
        "done: {} steps in {secs:.2} s ({:.3e} sphere-steps/s); outputs in {}",
        world.step - first,
        (world.step - first) as f64 * world.spheres.len() as f64 / secs.max(1e-9),
        opt.out.display()
    );
    Ok(())
}

/// `bodies.csv` and `contacts.csv` of the final state, for `shear analyze`.
fn write_state(dir: &Path, world: &World) -> Result<(), String> {
    use ballast_core::snapshot::{write_bodies_csv, write_contacts_csv};
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    write_bodies_csv(&dir.join("bodies.csv"), &world.snapshot_bodies())
        .map_err(|e| e.to_string())?;
    write_contacts_csv(&dir.join("contacts.csv"), &world.snapshot_contacts())
        .map_err(|e| e.to_string())
}

fn save_checkpoint(
    dir: &Path,
    world: &World,
    steps_total: u64,
    output_every: u64,
) -> Result<(), String> {
    let ckpt = SimulateCheckpoint {
        steps_total,
        output_every,
        world: world.save_state(),
    };
    crate::checkpoint::save(
        dir,
        world.step,
        crate::checkpoint::Checkpoint::Simulate(Box::new(ckpt)),
    )
}
