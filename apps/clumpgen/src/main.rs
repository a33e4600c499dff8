//! `clumpgen`: clump templates from particle meshes (scans or generated rocks), with a fidelity
//! report, a picture, and a table of a template library.

mod bench;
mod range;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use ballast_core::DataError;
use ballast_geometry::{
    build_template, library_table, load_library, principal_dimensions_m, rock_series,
    template_from_file, write_ply, write_template_svg, BuiltTemplate, FillOptions, FromMeshOptions,
    Orientation, RockRanges, Units,
};
use clap::{Parser, Subcommand};

use range::Range;

#[derive(Parser)]
#[command(
    name = "clumpgen",
    version,
    about = "Clump templates from particle meshes"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build a template from a PLY, STL or OBJ mesh.
    FromMesh {
        /// The mesh file.
        mesh: PathBuf,
        /// Units of the mesh coordinates: mm or m.
        #[arg(long, default_value = "mm")]
        units: Units,
        /// Most spheres to place.
        #[arg(long, default_value_t = 15)]
        spheres: usize,
        /// Stop earlier once this volume coverage (0–1) is reached.
        #[arg(long)]
        coverage: Option<f64>,
        /// Voxel edge in mm (default: longest dimension / 64).
        #[arg(long)]
        voxel_mm: Option<f64>,
        /// How far a sphere may reach beyond the surface, in voxels (0–1).
        #[arg(long, default_value_t = 0.5)]
        protrusion_voxels: f64,
        /// Refuse meshes with reversed faces instead of repairing them.
        #[arg(long)]
        refuse_reversed: bool,
        /// Template JSON to write.
        #[arg(long)]
        out: PathBuf,
        /// SVG picture to write.
        #[arg(long)]
        picture: Option<PathBuf>,
    },
    /// Generate angular rocks (PLY, mm) with their templates and pictures.
    Generate {
        /// Number of rocks.
        #[arg(long, default_value_t = 9)]
        count: usize,
        /// Seed (same seed, same rocks).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Intermediate dimension (≈ sieve size) range in mm, log-spaced, e.g. 9.5..40.
        #[arg(long, default_value = "9.5..40")]
        size_mm: Range,
        /// Elongation I/L range.
        #[arg(long, default_value = "0.6..0.9")]
        elongation: Range,
        /// Flatness S/I range.
        #[arg(long, default_value = "0.5..0.85")]
        flatness: Range,
        /// Spheres per template.
        #[arg(long, default_value_t = 15)]
        spheres: usize,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
    },
    /// Print a table of every template in a directory.
    Library {
        /// Directory of template JSON files.
        dir: PathBuf,
    },
    /// Time one finely triangulated rock (~100k faces) to a 20-sphere template.
    Bench {
        /// Faces of the test mesh (at least).
        #[arg(long, default_value_t = 100_000)]
        faces: usize,
        /// Spheres.
        #[arg(long, default_value_t = 20)]
        spheres: usize,
        /// Where to write the test mesh and template.
        #[arg(long, default_value = "target/clumpgen-bench")]
        dir: PathBuf,
    },
}

fn main() -> ExitCode {
    match run(Cli::parse().command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("clumpgen: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(cmd: Command) -> Result<(), DataError> {
    match cmd {
        Command::FromMesh {
            mesh,
            units,
            spheres,
            coverage,
            voxel_mm,
            protrusion_voxels,
            refuse_reversed,
            out,
            picture,
        } => {
            let opts = FromMeshOptions {
                units,
                spheres,
                coverage,
                voxel_size_m: voxel_mm.map(|v| v * 1e-3),
                protrusion_voxels,
                orientation: if refuse_reversed {
                    Orientation::Refuse
                } else {
                    Orientation::Repair
                },
            };
            let (built, report) = template_from_file(&mesh, &opts)?;
            if report.flipped_faces > 0 {
                eprintln!(
                    "{}: repaired {} reversed faces",
                    mesh.display(),
                    report.flipped_faces
                );
            }
            if report.components > 1 {
                eprintln!(
                    "{}: warning: {} separate pieces",
                    mesh.display(),
                    report.components
                );
            }
            save(&built, &out, picture.as_deref())?;
            print_summary(&built, &out);
            Ok(())
        }
        Command::Generate {
            count,
            seed,
            size_mm,
            elongation,
            flatness,
            spheres,
            out,
        } => {
            std::fs::create_dir_all(&out)
                .map_err(|e| DataError::in_file(&out, format!("cannot create directory: {e}")))?;
            let ranges = RockRanges {
                elongation: elongation.pair(),
                flatness: flatness.pair(),
            };
            let (lo, hi) = size_mm.pair();
            let rocks = rock_series(count, seed, (1e-3 * lo, 1e-3 * hi), &ranges)?;
            for (k, (_, rock)) in rocks.iter().enumerate() {
                let name = format!("rock{:02}", k + 1);
                let ply = out.join(format!("{name}.ply"));
                write_ply(rock, &ply, Units::Millimetre, false)?;
                let long = principal_dimensions_m(rock)[0];
                let built = build_template(
                    rock,
                    &name,
                    &format!("{name}.ply"),
                    Units::Millimetre,
                    &FillOptions::for_size(long, spheres),
                )?;
                let json = out.join(format!("{name}.json"));
                save(&built, &json, Some(&out.join(format!("{name}.svg"))))?;
                eprintln!("[{}/{count}] {}", k + 1, json.display());
            }
            let lib = load_library(&out)?;
            print!("{}", library_table(&lib));
            Ok(())
        }
        Command::Library { dir } => {
            let lib = load_library(&dir)?;
            print!("{}", library_table(&lib));
            Ok(())
        }
        Command::Bench {
            faces,
            spheres,
            dir,
        } => bench::run(faces, spheres, &dir),
    }
}

/// Write the template and, if asked, its picture (mesh moved into the template frame).
fn save(built: &BuiltTemplate, out: &Path, picture: Option<&Path>) -> Result<(), DataError> {
    built.template.to_json_file(out)?;
    if let Some(svg) = picture {
        let c = built.mass.centroid_m;
        write_template_svg(&built.mesh.map_vertices(|v| v - c), &built.template, svg)?;
    }
    Ok(())
}

fn print_summary(built: &BuiltTemplate, out: &Path) {
    let t = &built.template;
    if let (Some(f), Some(s)) = (&t.fidelity, &t.shape) {
        println!(
            "{}: {} spheres; L×I×S = {:.1}×{:.1}×{:.1} mm; coverage {:.1} %, max protrusion {:.3} mm, inertia error {:.1} %",
            out.display(),
            t.spheres.len(),
            1e3 * s.long_m,
            1e3 * s.intermediate_m,
            1e3 * s.short_m,
            100.0 * f.volume_coverage,
            1e3 * f.max_protrusion_m,
            100.0 * f.inertia_error
        );
    }
}
