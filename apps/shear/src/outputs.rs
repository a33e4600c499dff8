//! Output helpers shared by the commands: flushed CSV files and frames for recordings.

use std::io::Write;
use std::path::{Path, PathBuf};

use ballast_io::Frame;
use ballast_solver::World;
use clap::Args;

/// Recording and checkpoint options shared by `simulate`, `run` and `resume`.
#[derive(Debug, Args, Clone, Default)]
pub struct Recording {
    /// Record an MCAP file for Foxglove: spheres, force chains, walls and the curve or
    /// energy channels.
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Write ParaView files (.vtp per output and .pvd series) to this directory.
    #[arg(long)]
    pub vtk: Option<PathBuf>,
    /// Write a restartable checkpoint every this many steps (DIR/checkpoints/step_N.ckpt;
    /// for `run`, steps of the shear stage); `shear resume` continues it bit-identically.
    #[arg(long)]
    pub checkpoint_every: Option<u64>,
}

/// A CSV file flushed after each batch: a killed run leaves complete rows.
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

    /// Continue a file whose rows start with a step number: keep the header and the rows up
    /// to `step`, drop the rest (written after a checkpoint by a run that then died). A missing
    /// file is created.
    pub fn continue_after(path: &Path, header: &str, step: u64) -> Result<Self, String> {
        let Ok(text) = std::fs::read_to_string(path) else {
            return Self::create(path, header);
        };
        let mut lines = text.lines();
        if lines.next() != Some(header) {
            return Err(format!(
                "{}: not a file of this kind (header differs); use another --out",
                path.display()
            ));
        }
        let mut s = Self::create(path, header)?;
        for l in lines {
            match l.split(',').next().and_then(|v| v.parse::<u64>().ok()) {
                Some(k) if k <= step && l.split(',').count() == header.split(',').count() => {
                    s.line(l)?
                }
                _ => break,
            }
        }
        s.flush()?;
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

/// Fill `frame` with the world's spheres, contacts and walls.
pub fn frame_of(world: &World, frame: &mut Frame) {
    frame.clear(world.step, world.time_s);
    frame.spheres = world.snapshot_spheres();
    frame.contacts = world.snapshot_contacts();
    frame.walls = world.snapshot_walls();
    frame.body_centers_m = world.bodies.pos.clone();
}
