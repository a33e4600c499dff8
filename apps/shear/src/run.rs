//! `shear run`: lab tests (direct shear) from a scene, with a built-in quick default.

use clap::Args;

/// Arguments of `shear run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Lab-test scene (TOML); omitted: the built-in quick direct shear test.
    pub scene: Option<std::path::PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "runs/direct_shear_quick")]
    pub out: std::path::PathBuf,
}

/// Run `shear run`.
pub fn run(_args: RunArgs) -> Result<(), String> {
    Err("shear run is not built yet".into())
}
