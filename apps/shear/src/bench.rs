//! `shear bench`: kernel speed on standard beds.

use clap::Args;

/// Arguments of `shear bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {}

/// Run `shear bench`.
pub fn run(_args: BenchArgs) -> Result<(), String> {
    Err("shear bench is not built yet".into())
}
