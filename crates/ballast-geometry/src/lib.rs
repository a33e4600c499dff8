//! # ballast-geometry
//!
//! From a particle surface (a laser scan or a generated rock) to a clump template.
//!
//! - [`load_mesh`]: read PLY / STL / OBJ ([`read`]), scale to metres, [`check`] it (closed,
//!   oriented — reversed winding repaired or refused —, no degenerate faces, no NaN).
//! - [`mesh_mass`]: exact volume, centroid, inertia; [`principal_axes`].
//! - [`shape_descriptors`]: L ≥ I ≥ S, elongation, flatness, sphericity, convexity.
//! - [`fill_spheres`]: voxel fill ([`voxel`]), surface distance ([`distance`]), greedy spheres.
//! - [`build_template`] / [`template_from_file`]: a [`ballast_core::ClumpTemplate`] with
//!   fidelity, source and shape.
//! - [`angular_rock`] / [`rock_series`]: seeded angular rock polyhedra; [`write_ply`].
//! - [`template_svg`]: three orthographic views; [`load_library`] / [`library_table`].

pub mod check;
pub mod clump;
pub mod distance;
pub mod fill;
pub mod generate;
pub mod library;
pub mod mass;
pub mod mesh;
pub mod picture;
pub mod read;
pub mod shape;
pub mod voxel;
pub mod write;

pub use check::{check_mesh, MeshReport, Orientation};
pub use clump::{build_template, template_from_file, BuiltTemplate, FromMeshOptions, FRAME};
pub use fill::{fill_spheres, Fill, FillOptions, PlacedSphere};
pub use generate::{angular_rock, rock_series, RockRanges, RockSpec};
pub use library::{library_table, load_library};
pub use mass::{mesh_mass, principal_axes, surface_area_m2, MeshMass, PrincipalAxes};
pub use mesh::{Mesh, RawMesh, Units};
pub use picture::{template_svg, write_template_svg};
pub use read::{load_mesh, parse_mesh, read_raw_mesh, MeshFormat};
pub use shape::{convex_hull, principal_dimensions_m, shape_descriptors};
pub use write::write_ply;
