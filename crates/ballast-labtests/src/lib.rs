//! # ballast-labtests
//!
//! Specimen preparation and the direct shear test of railway ballast.
//!
//! - [`Gradation`]: sieve curves (`sieve_mm,percent_passing`) and sizes drawn from them.
//! - [`scaling`]: a clump template scaled to an equal-volume sphere (lengths s, volume s³,
//!   inertia s⁵).
//! - [`DirectShearScene`]: the TOML scene (`deny_unknown_fields`, errors name the field).
//! - [`prepare`]: radius expansion of randomly placed particles in the box at the target porosity, cycled to equilibrium →
//!   a [`Specimen`] that can be saved and sheared again ([`Specimen::save`], [`Specimen::load`]).
//! - [`DirectShearTest`]: consolidation and shearing with the servo plate; σn and τ on the
//!   contact area (seed 001, Eq. 2–6); [`inertial_number`].
//! - [`vci`]: the Void Contaminant Index both ways (seed 001 Eq. 1, seed 002 Eq. 2), fines
//!   volume and count for a target VCI, coal and clay presets.
//! - [`fines`]: fines placed in the voids of a specimen up to a target VCI by random
//!   sequential addition on cell grids ([`place_fines`]); VCI, count and overlaps reported.
//! - [`fouling`]: the two fouling models, fines in the voids or ballast friction reduced by
//!   VCI (seed 001 Table 2: 0.72 / 0.65 / 0.58 at 20 / 40 / 70 %), selectable.
//! - [`geogrid`]: a biaxial geogrid of parallel-bonded spheres (seed 003), its clamps, and
//!   the strain of its ribs in the shear direction (CSV, maximum).
//! - [`additions`]: fines and a geogrid as bodies of the direct shear test's world (from the
//!   scene's optional `[fouling]` and `[geogrid]` sections).

pub mod additions;
mod direct_shear;
pub mod fines;
pub mod fouling;
pub mod geogrid;
mod gradation;
pub mod prepare;
pub mod scaling;
pub mod scene;
mod specimen;
pub mod vci;

pub use additions::{FinesInWorld, FinesSettling, GridInWorld, SceneFines, SceneGrid};
pub use direct_shear::{d50_m, inertial_number, DirectShearSaved, DirectShearTest, ShearState};
pub use fines::{place_fines, FinesError, FinesOptions, FinesPlacement};
pub use fouling::{ballast_friction_for_vci, FoulingModel};
pub use gradation::Gradation;
pub use prepare::{prepare, Preparation};
pub use scene::{DirectShearScene, Shape};
pub use specimen::{specimen_from_world, BoxWorld, Specimen, SpecimenParticle};
