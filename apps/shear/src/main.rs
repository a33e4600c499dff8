//! `shear`: run lab tests, simulate scenes, analyse states, benchmark the kernel.

use clap::{Parser, Subcommand};

mod analyze;
mod progress;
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
    /// Run a generic scene (spheres, clumps, walls) and write trace, wall forces and energy.
    Simulate(simulate::SimulateArgs),
    /// Micromechanics and curve analysis of saved states and runs.
    Analyze(analyze::AnalyzeArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(a) => simulate::run(a),
        Command::Analyze(a) => analyze::run(a),
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
