//! # ballast-boundary
//!
//! Walls with prescribed motion, servo control and wall stress measurement for the lab tests.
//!
//! - [`ShearBox`]: the two-half direct shear box made of rectangle walls (lower half moving at
//!   a constant velocity, upper half fixed, a top plate), with the wall indices it owns and the
//!   forces it measures ([`ShearBox::measure`] → [`BoxForces`]).
//! - [`ServoPlate`]: a PFC-style servo that sets the top plate's velocity from the stress
//!   error, with the gain bounded from the plate's contact stiffness and dashpots
//!   ([`servo_gain_bound`], [`PlateContacts`]).
//! - [`DampingFrame`]: local damping in the world frame (PFC3D) or relative to the half of
//!   the box that carries each particle.
//! - [`shear_start_velocity_m_s`]: the moving half's velocity while it accelerates from rest
//!   over a start displacement (a smooth start of shearing).
//! - [`stress`]: the contact-area correction and the shear-plane stresses of
//!   Indraratna et al. (seed 001, Eq. 2–6).
//!
//! Frame: x = shear direction, z = up; the box spans x ∈ [0, L], y ∈ [0, B], z ∈ [0, H] at
//! the start; the shear plane is z = H/2.

mod damping_frame;
mod servo;
mod shear_box;
mod shear_start;
pub mod stress;

pub use damping_frame::DampingFrame;
pub use servo::{servo_gain_bound, PlateContacts, ServoPlate};
pub use shear_box::{BoxForces, MovingHalf, ShearBox, ShearBoxWalls};
pub use shear_start::shear_start_velocity_m_s;
