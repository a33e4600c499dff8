//! Checkpoints of `shear simulate` and `shear run`, and `shear resume`, which continues either
//! bit-identically.

use std::path::{Path, PathBuf};

use ballast_io::{read_checkpoint, write_checkpoint};
use clap::Args;
use serde::{Deserialize, Serialize};

use crate::run::RunCheckpoint;
use crate::simulate::{OutputOptions, SimulateCheckpoint};

/// What a checkpoint file holds.
#[derive(Debug, Serialize, Deserialize)]
pub enum Checkpoint {
    /// A generic scene of `shear simulate`.
    Simulate(Box<SimulateCheckpoint>),
    /// The shear stage of `shear run`.
    DirectShear(Box<RunCheckpoint>),
}

/// Arguments of `shear resume`.
#[derive(Debug, Args)]
pub struct ResumeArgs {
    /// A checkpoint written by `--checkpoint-every`.
    pub checkpoint: PathBuf,
    #[command(flatten)]
    pub output: OutputOptions,
}

/// Write `dir/checkpoints/step_<step>.ckpt`.
pub fn save(dir: &Path, step: u64, ckpt: Checkpoint) -> Result<(), String> {
    let d = dir.join("checkpoints");
    std::fs::create_dir_all(&d).map_err(|e| format!("{}: {e}", d.display()))?;
    write_checkpoint(d.join(format!("step_{step}.ckpt")), &ckpt).map_err(|e| e.to_string())
}

/// Run `shear resume`.
pub fn resume(args: ResumeArgs) -> Result<(), String> {
    let ckpt: Checkpoint = read_checkpoint(&args.checkpoint).map_err(|e| e.to_string())?;
    match ckpt {
        Checkpoint::Simulate(c) => crate::simulate::resume_from(*c, &args.output),
        Checkpoint::DirectShear(c) => {
            crate::run::resume_from(*c, &args.output.out, &args.output.recording)
        }
    }
}
