//! # ballast-core
//!
//! The data model every other ballast crate speaks; it holds no physics.
//!
//! - [`units`]: SI everywhere inside; parsing of user quantities such as `51kPa`.
//! - [`material`]: [`Material`], the per-material constants of the contact laws.
//! - [`template`]: [`ClumpTemplate`], the JSON clump template shared by `clumpgen` and the kernel,
//!   with the mass properties of the union of its spheres.
//! - [`snapshot`]: [`BodyRecord`], [`ContactRecord`], [`SphereRecord`], [`WallRecord`] and the
//!   `bodies.csv` / `contacts.csv` readers and writers. Analysis is fed by these, never by the solver.
//! - [`curve`]: [`CurvePoint`], one row of a direct-shear `curve.csv`.
//! - [`rng`]: a small seeded, serialisable random-number generator (same seed, same bits).
//!
//! Frame convention of the lab tests: x = shear direction, z = up. Quaternions are `[w, x, y, z]`
//! and map a body's template frame to the world.

pub mod curve;
pub mod error;
pub mod material;
pub mod rng;
pub mod snapshot;
pub mod template;
pub mod units;

pub use curve::CurvePoint;
pub use error::DataError;
pub use material::Material;
pub use rng::Rng;
pub use snapshot::{
    BodyKind, BodyRecord, ContactRecord, GridSegmentRecord, SphereRecord, WallRecord, WallShape,
};
pub use template::{ClumpTemplate, MassProperties, TemplateSphere};

/// 3-vector of `f64` (metres, newtons, … as the name of the field says).
pub type Vec3 = nalgebra::Vector3<f64>;
/// 3×3 matrix of `f64`.
pub type Mat3 = nalgebra::Matrix3<f64>;
/// Unit quaternion (orientation).
pub type Quat = nalgebra::UnitQuaternion<f64>;
