//! `shear analyze`: micromechanics of saved states (owned by the analysis work).

use clap::Args;

/// Arguments of `shear analyze`.
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// A state directory (bodies.csv + contacts.csv) or a run directory (states/<label>/ + curve.csv).
    pub input: std::path::PathBuf,
    /// Output directory.
    #[arg(long)]
    pub out: std::path::PathBuf,
}

/// Run `shear analyze`.
pub fn run(_args: AnalyzeArgs) -> Result<(), String> {
    Err("shear analyze is not built yet".into())
}
