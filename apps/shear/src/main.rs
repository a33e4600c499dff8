//! `shear`: run lab tests, simulate scenes, analyse states, benchmark the kernel.

use clap::{Parser, Subcommand};

mod analyze;
mod bench;
mod checkpoint;
mod outputs;
mod progress;
mod run;
mod simulate;

#[derive(Debug, Parser)]
#[command(
    name = "shear",
    version,
    about = "ballast: DEM of railway ballast in laboratory tests"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a lab test (direct shear); with no scene, the built-in quick test (about 2 minutes on 2 cores).
    Run(run::RunArgs),
    /// Run a generic scene (spheres, clumps, walls) and write trace, wall forces and energy.
    Simulate(simulate::SimulateArgs),
    /// Continue a `simulate` or `run` from a checkpoint, bit-identical to the uninterrupted run.
    Resume(checkpoint::ResumeArgs),
    /// Micromechanics and curve analysis of saved states and runs.
    Analyze(analyze::AnalyzeArgs),
    /// Kernel speed on standard beds (sphere-steps per second).
    Bench(bench::BenchArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(a) => run::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Resume(a) => checkpoint::resume(a),
        Command::Bench(a) => bench::run(a),
        Command::Analyze(a) => analyze::run(a),
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
