//! The geogrid's outputs: strain of every rib segment in the shear direction
//! (`geogrid_strain.csv`), its picture (`geogrid_strain.svg`/`.png`) and the broken bonds.

use std::path::Path;

use ballast_analysis::plots::{save, text_available, GeogridStrainFigure};
use ballast_labtests::geogrid::Geogrid;
use ballast_labtests::{DirectShearScene, DirectShearTest};

/// The scene's geogrid as generated (the rest state the strain is measured from).
pub fn rest_grid(scene: &DirectShearScene) -> Result<Option<Geogrid>, String> {
    match scene.geogrid_spec()? {
        Some(spec) => Ok(Some(Geogrid::generate(&spec).map_err(|e| e.to_string())?)),
        None => Ok(None),
    }
}

/// Write `dir/geogrid_strain.{csv,svg,png}` for the grid now; returns the largest strain in
/// the shear direction on an x-rib, %.
pub fn write_strain(dir: &Path, grid: &Geogrid, test: &DirectShearTest) -> Result<f64, String> {
    let Some(g) = &test.geogrid else {
        return Err("geogrid: the test has no grid".into());
    };
    let strain = grid
        .strain(&g.positions_m(&test.world))
        .map_err(|e| e.to_string())?;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    strain
        .write_csv(&dir.join("geogrid_strain.csv"))
        .map_err(|e| e.to_string())?;
    let fig = GeogridStrainFigure {
        segments: &strain.segments,
    };
    if let Err(e) = save(&fig, &dir.join("geogrid_strain"), text_available()) {
        eprintln!("warning: geogrid picture not written: {e}");
    }
    Ok(strain.max_strain_percent)
}
