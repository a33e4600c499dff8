//! # ballast-contact
//!
//! Finding contacts and the forces they carry. Knows geometry and contact mechanics, not bodies
//! or time integration.
//!
//! - [`broad_phase`]: candidate sphere pairs for strongly polydisperse packings (multilevel grid
//!   with Verlet lists and a skin).
//! - narrow phase and contact laws follow in their own modules.

pub mod broad_phase;
