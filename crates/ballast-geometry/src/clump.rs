//! From a checked mesh to a [`ClumpTemplate`] with its fidelity, source and shape.
//!
//! The template frame is the mesh frame translated so the mesh centroid is at the origin; the
//! mass properties written are the mesh's (the clump stands for the rock, not for its
//! overlapping spheres).

use std::path::Path;

use ballast_core::template::{union_mass_properties, Fidelity, TemplateSource};
use ballast_core::{ClumpTemplate, DataError, Mat3, TemplateSphere};

use crate::check::{MeshReport, Orientation};
use crate::fill::{fill_spheres, Fill, FillOptions};
use crate::mass::{mesh_mass, principal_axes, MeshMass};
use crate::mesh::{Mesh, Units};
use crate::read::load_mesh;
use crate::shape::shape_descriptors;

/// The sentence written into every template's `frame`.
pub const FRAME: &str =
    "mesh frame translated so that the mesh centroid is at the origin (axes unchanged, SI units)";

/// Grid columns per side for the union's mass properties (error O(h²) ≈ 1e-4).
const UNION_GRID: usize = 200;

/// A template and what it was made from.
#[derive(Debug, Clone)]
pub struct BuiltTemplate {
    /// The template.
    pub template: ClumpTemplate,
    /// The fill (mesh frame).
    pub fill: Fill,
    /// Mesh mass properties (mesh frame).
    pub mass: MeshMass,
    /// The mesh, mesh frame.
    pub mesh: Mesh,
}

/// Largest relative difference of the sorted principal moments of `approx` against `exact`.
pub fn principal_moment_error(exact: &Mat3, approx: &Mat3) -> f64 {
    let e = principal_axes(exact).moments_m5;
    let a = principal_axes(approx).moments_m5;
    (0..3)
        .map(|k| ((a[k] - e[k]) / e[k]).abs())
        .fold(0.0, f64::max)
}

/// Fill `mesh` and describe it as a template called `name`.
pub fn build_template(
    mesh: &Mesh,
    name: &str,
    source_file: &str,
    units: Units,
    opts: &FillOptions,
) -> Result<BuiltTemplate, DataError> {
    let mass = mesh_mass(mesh);
    let shape = shape_descriptors(mesh)?;
    let fill = fill_spheres(mesh, opts)?;
    let c = mass.centroid_m;
    let spheres: Vec<TemplateSphere> = fill
        .spheres
        .iter()
        .map(|s| TemplateSphere {
            center_m: (s.center_m - c).into(),
            radius_m: s.radius_m,
        })
        .collect();
    let union = union_mass_properties(&spheres, UNION_GRID);
    let i = mass.inertia_per_density_m5;
    let template = ClumpTemplate {
        name: name.to_string(),
        spheres,
        volume_m3: Some(mass.volume_m3),
        centroid_m: Some([0.0; 3]),
        inertia_per_density_m5: Some(
            [0, 1, 2].map(|r| [0, 1, 2].map(|k| 0.5 * (i[(r, k)] + i[(k, r)]))),
        ),
        frame: Some(FRAME.to_string()),
        fidelity: Some(Fidelity {
            volume_coverage: fill.coverage(),
            max_protrusion_m: fill.max_protrusion_m(),
            inertia_error: principal_moment_error(&i, &union.inertia_per_density_m5),
        }),
        source: Some(TemplateSource {
            file: source_file.to_string(),
            units: units.name().to_string(),
            voxel_size_m: opts.voxel_size_m,
        }),
        shape: Some(shape),
    };
    template
        .validate()
        .map_err(|e| DataError::new(format!("built template is invalid: {}", e.message)))?;
    Ok(BuiltTemplate {
        template,
        fill,
        mass,
        mesh: mesh.clone(),
    })
}

/// What to ask of [`template_from_file`].
#[derive(Debug, Clone, PartialEq)]
pub struct FromMeshOptions {
    /// Units of the file.
    pub units: Units,
    /// Sphere count cap.
    pub spheres: usize,
    /// Optional coverage target (stops earlier when reached).
    pub coverage: Option<f64>,
    /// Voxel edge, m; `None`: the longest dimension over 64.
    pub voxel_size_m: Option<f64>,
    /// Protrusion allowance, voxels (0–1).
    pub protrusion_voxels: f64,
    /// Repair or refuse inconsistent winding.
    pub orientation: Orientation,
}

/// Load, check and fill a mesh file; the template is named after the file stem.
pub fn template_from_file(
    path: &Path,
    opts: &FromMeshOptions,
) -> Result<(BuiltTemplate, MeshReport), DataError> {
    let (mesh, report) = load_mesh(path, opts.units, opts.orientation)?;
    let long = crate::shape::principal_dimensions_m(&mesh)[0];
    let mut fill = FillOptions::for_size(long, opts.spheres);
    fill.target_coverage = opts.coverage;
    fill.protrusion_voxels = opts.protrusion_voxels;
    if let Some(h) = opts.voxel_size_m {
        fill.voxel_size_m = h;
    }
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("clump")
        .to_string();
    let file = path
        .file_name()
        .and_then(|s| s.to_str())
        .unwrap_or("")
        .to_string();
    let built =
        build_template(&mesh, &name, &file, opts.units, &fill).map_err(|e| e.with_file(path))?;
    Ok((built, report))
}
