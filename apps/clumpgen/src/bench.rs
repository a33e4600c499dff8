//! `clumpgen bench`: a finely triangulated generated rock (a stand-in for a laser scan) written
//! as binary PLY, then timed from file to template.

use std::path::Path;
use std::time::Instant;

use ballast_core::{DataError, Rng};
use ballast_geometry::{
    angular_rock, template_from_file, write_ply, FromMeshOptions, Orientation, RockSpec, Units,
};

pub fn run(faces: usize, spheres: usize, dir: &Path) -> Result<(), DataError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| DataError::in_file(dir, format!("cannot create directory: {e}")))?;
    // a coarse rock whose 4^k-fold subdivision lands just above `faces`
    let mut rng = Rng::new(2024);
    let mut best = None;
    for hull_points in 12..200 {
        let spec = RockSpec {
            size_m: 0.03,
            elongation: 0.75,
            flatness: 0.7,
            hull_points,
            cuts: 4,
        };
        let mut rock = angular_rock(&spec, &mut rng)?;
        while rock.faces.len() < faces {
            rock = rock.subdivided();
        }
        let fits = rock.faces.len() <= faces * 13 / 10;
        best = Some(rock);
        if fits {
            break;
        }
    }
    let rock = best.ok_or_else(|| DataError::new("no bench rock"))?;
    let ply = dir.join("scan.ply");
    write_ply(&rock, &ply, Units::Millimetre, true)?;
    eprintln!(
        "{}: {} faces, {} vertices",
        ply.display(),
        rock.faces.len(),
        rock.vertices_m.len()
    );
    let opts = FromMeshOptions {
        units: Units::Millimetre,
        spheres,
        coverage: None,
        voxel_size_m: None,
        protrusion_voxels: 0.5,
        orientation: Orientation::Repair,
    };
    let t0 = Instant::now();
    let (built, _) = template_from_file(&ply, &opts)?;
    let out = dir.join("scan.json");
    built.template.to_json_file(&out)?;
    let secs = t0.elapsed().as_secs_f64();
    let f = built.template.fidelity.as_ref();
    println!(
        "{} faces -> {} spheres in {secs:.2} s (read, check, descriptors, voxel fill, spheres, JSON); coverage {:.1} %, inertia error {:.1} %, voxel {:.3} mm",
        rock.faces.len(),
        built.template.spheres.len(),
        100.0 * f.map_or(0.0, |f| f.volume_coverage),
        100.0 * f.map_or(0.0, |f| f.inertia_error),
        1e3 * built.fill.grid.voxel_size_m,
    );
    Ok(())
}
