//! `shear`: run lab tests, simulate scenes, analyse states, benchmark the kernel.

use clap::{Parser, Subcommand};

mod analyze;
mod bench;
mod checkpoint;
mod outputs;
mod probe;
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
    /// Run a lab test (direct shear); with no scene, the built-in quick test (40–70 s on 2 cores).
    Run(Box<run::RunArgs>),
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
    // The whole command runs on a worker of one thread pool (RAYON_NUM_THREADS threads, else
    // one per core): each step opens several parallel loops, and started from outside the
    // pool every one of them would hand its work to a sleeping worker and wait for it.
    // rayon falls back to one thread per core on a value it cannot read; say so instead.
    if let Ok(v) = std::env::var("RAYON_NUM_THREADS") {
        if v.parse::<usize>().is_err() {
            eprintln!(
                "error: RAYON_NUM_THREADS must be a whole number of threads (0: one per core), got {v:?}"
            );
            std::process::exit(1);
        }
    }
    let pool = match rayon::ThreadPoolBuilder::new().build() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: cannot start the thread pool: {e}");
            std::process::exit(1);
        }
    };
    let result = pool.install(|| match cli.command {
        Command::Run(a) => run::run(*a),
        Command::Simulate(a) => simulate::run(a),
        Command::Resume(a) => checkpoint::resume(a),
        Command::Bench(a) => bench::run(a),
        Command::Analyze(a) => analyze::run(a),
    });
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
