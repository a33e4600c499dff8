//! # ballast-contact
//!
//! Finding contacts and the forces they carry. Knows geometry and contact mechanics, not bodies
//! or time integration.
//!
//! - [`broad_phase`]: candidate sphere pairs for strongly polydisperse packings (multilevel grid
//!   with Verlet lists and a skin).
//! - [`lanes`]: two contacts at once in SSE2 lanes, with the bits of one at a time.
//! - [`narrow`]: sphere–sphere, sphere–plane and sphere–rectangle overlap (two-sided plates or
//!   one-sided faces), normal and point.
//! - [`laws`]: contact laws, one file each, behind the [`laws::ContactLaw`] trait and the
//!   [`laws::Law`] registry (PFC3D `linear` and `rrlinear`, the latter with rolling
//!   resistance, and `adhesive`, rrlinear with a DMT adhesion for cohesive fines);
//!   [`laws::PairParameters`] combines two materials (stiffnesses in series, the smaller
//!   friction, the larger rolling friction and work of adhesion).
//!
//! Sign convention everywhere: the normal `n` points from body `i` to body `j` (or to the wall);
//! a law returns the force **on `j`** (the force on `i` is its opposite).

pub mod bond;
pub mod broad_phase;
pub mod lanes;
pub mod laws;
pub mod narrow;

pub use laws::{ContactForce, ContactHistory, ContactKinematics, ContactLaw, Law, PairParameters};
pub use narrow::{Overlap, WallGeometry};
