//! # ballast-solver
//!
//! The DEM kernel. A [`World`] owns every body, sphere, wall and contact, addressed by index;
//! [`World::step`] advances it by one explicit central-difference (leapfrog) step, and
//! [`World::run_steps`] by many, with the same bits, keeping the contact records of the last.
//!
//! - [`WorldBuilder`]: materials, bodies ([`BodyDef`]: spheres or clumps from a
//!   [`ballast_core::ClumpTemplate`]), walls ([`WallDef`]), gravity, damping, time step.
//! - [`timestep`]: the critical time step estimate and the check of a requested step.
//! - [`World::snapshot_bodies`], [`World::snapshot_contacts`], [`World::snapshot_spheres`],
//!   [`World::snapshot_walls`]: solver-independent records for analysis and output.
//! - [`EnergyLedger`]: kinetic, rotational, strain, gravity, dissipated and boundary work.
//! - [`scene`]: the generic TOML scene of `shear simulate`.
//! - [`World::save_state`] / [`World::from_state`]: a [`WorldState`] for bit-identical restarts.
//! - [`World::set_multirate`]: light, soft bodies (fines) advanced every few steps
//!   ([`multirate`]).
//!
//! Physics: translation by Newton's law with gravity; rotation of clumps by Euler's equations in
//! the principal frame, integrated by the symplectic splitting of Dullweber, Leimkuhler &
//! McLachlan (1997), which keeps the angular momentum of a free body exactly; PFC3D local
//! damping, in the world frame or against a [`DampingReference`] (the motion of two layers a
//! boundary carries); contact laws from `ballast-contact`.
//!
//! Determinism: every parallel loop writes to its own slot and every sum runs in a fixed order
//! over fixed-size chunks, so results are bit-identical for any thread count and run to run.
//! The two-lane pair loop of the linear law without dashpots (`pair_lanes.rs`, SSE2 or AVX)
//! gives the bits of the scalar one, and the sweep of such worlds (`sweep.rs`: the pairs and
//! the bodies a chunk at a time, [`World::sweep`]) the bits of the pair loop and then the body
//! pass.
//!
//! Bounds: the pair loop and the per-body sums read the sphere, body and pair-result arrays
//! without a check per read; the indices they use are checked once (the pair list against the
//! sphere count when adopted, array lengths each step, body indices per touching pair), so
//! state broken by hand between steps stops the step with a panic.

mod accumulate;
mod balance;
mod batch;
mod bodies;
mod bonds;
mod centres;
mod checkpoint;
mod contacts;
mod damping_reference;
mod energy;
mod error;
mod integrate;
pub mod multirate;
mod pair_lanes;
mod plain_lanes;
mod scatter;
pub mod scene;
mod snapshot;
mod sweep;
#[cfg(test)]
mod test_scenes;
pub mod timestep;
mod walls;
mod world;

pub use bodies::{Bodies, BodyDef, BodyShape, Spheres};
pub use bonds::{Bond, BondRecord, BondSet};
pub use checkpoint::WorldState;
pub use damping_reference::DampingReference;
pub use energy::EnergyLedger;
pub use error::SolverError;
pub use multirate::MultiRate;
pub use walls::{Wall, WallDef};
pub use world::{World, WorldBuilder};
