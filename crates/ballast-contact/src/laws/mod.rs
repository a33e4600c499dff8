//! Contact laws: a small trait, one file per law, one registry line each (like LAMMPS pair
//! styles). Adding a law: write `laws/<name>.rs` implementing [`ContactLaw`], add one line to
//! the `registry!` call below.

use ballast_core::{Material, Vec3};
use serde::{Deserialize, Serialize};

pub mod adhesive;
pub mod linear;
pub mod rrlinear;

/// What a law needs to know about one contact this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactKinematics {
    /// Unit normal from `i` to `j`.
    pub normal: Vec3,
    /// Overlap δ > 0, m.
    pub depth_m: f64,
    /// Velocity of `j`'s material point at the contact minus `i`'s over the last step
    /// (leapfrog half-step velocities), m/s.
    pub relative_velocity_m_s: Vec3,
    /// ω_j − ω_i, rad/s (for rolling and bond laws).
    pub relative_angular_velocity_rad_s: Vec3,
    /// m_i·m_j/(m_i + m_j); a wall has infinite mass, so this is the body's mass, kg.
    pub effective_mass_kg: f64,
    /// Effective radius R̄ = r_i·r_j/(r_i + r_j); against a wall the sphere's radius, m
    /// (the lever of rolling resistance).
    pub rolling_radius_m: f64,
    /// Time step, s.
    pub dt_s: f64,
}

/// Constants of one material pair, combined PFC3D-style.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairParameters {
    /// Pair normal stiffness k = k1·k2/(k1 + k2), N/m.
    pub kn_n_m: f64,
    /// Pair shear stiffness, N/m.
    pub ks_n_m: f64,
    /// μ = min(μ1, μ2).
    pub friction: f64,
    /// ζ = max(ζ1, ζ2): a dashpot on either side damps the contact.
    pub damping_ratio: f64,
    /// Rolling friction μ_r = max(μ_r1, μ_r2): a grain that resists rolling does so on
    /// whatever it rolls on (read by the `rrlinear` law only).
    pub rolling_friction: f64,
    /// Work of adhesion w = max(w1, w2), J/m²: the adhesive side (a clay grain) sticks to
    /// whatever it touches (read by the `adhesive` law only).
    pub adhesion_j_m2: f64,
}

impl PairParameters {
    /// Combine two materials: stiffnesses in series, the smaller friction, the larger damping
    /// ratio, rolling friction and work of adhesion.
    pub fn combine(a: &Material, b: &Material) -> Self {
        let series = |x: f64, y: f64| if x + y > 0.0 { x * y / (x + y) } else { 0.0 };
        Self {
            kn_n_m: series(a.kn_n_m, b.kn_n_m),
            ks_n_m: series(a.ks_n_m, b.ks_n_m),
            friction: a.friction.min(b.friction),
            damping_ratio: a.damping_ratio.max(b.damping_ratio),
            rolling_friction: a.rolling_friction.max(b.rolling_friction),
            adhesion_j_m2: a.adhesion_j_m2.max(b.adhesion_j_m2),
        }
    }
}

/// What a contact remembers between steps.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactHistory {
    /// Shear spring force on `j`, N (kept in the current contact plane).
    pub shear_force_n: Vec3,
    /// Rolling-resistance moment on `j`, N·m (kept in the current contact plane; zero under
    /// laws without one).
    pub rolling_moment_n_m: Vec3,
}

/// What a law returns for one contact this step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForce {
    /// Total force on `j`, N (the force on `i` is its opposite).
    pub force_on_j_n: Vec3,
    /// Normal component of that force, N (positive = compression).
    pub normal_force_n: f64,
    /// Extra moment on `j` beyond that of the force, N·m (rolling resistance, bonds).
    pub moment_on_j_n_m: Vec3,
    /// Energy dissipated by Coulomb slip this step, J.
    pub friction_dissipated_j: f64,
    /// The dashpot part of `force_on_j_n`, N: the solver books its work as dissipation with
    /// the bodies' actual motion over the step.
    pub damping_force_on_j_n: Vec3,
}

/// A contact law.
pub trait ContactLaw {
    /// Force on `j` for this step; updates the history.
    fn force(
        &self,
        pair: &PairParameters,
        kin: &ContactKinematics,
        history: &mut ContactHistory,
    ) -> ContactForce;
    /// Elastic energy stored in the contact at overlap `depth_m` and effective radius
    /// `rolling_radius_m` ([`ContactKinematics::rolling_radius_m`]), J.
    fn strain_energy_j(
        &self,
        pair: &PairParameters,
        depth_m: f64,
        rolling_radius_m: f64,
        history: &ContactHistory,
    ) -> f64;
}

macro_rules! registry {
    ($($variant:ident => $ty:path, $name:literal;)*) => {
        /// Every contact law ballast knows, selectable per material pair by name.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
        pub enum Law { $(#[doc = $name] $variant),* }

        impl Law {
            /// The law called `name` in scene files.
            pub fn from_name(name: &str) -> Option<Self> {
                match name { $($name => Some(Law::$variant),)* _ => None }
            }
            /// Names of all laws.
            pub fn names() -> &'static [&'static str] { &[$($name),*] }
            /// The law's scene-file name.
            pub fn name(&self) -> &'static str { match self { $(Law::$variant => $name),* } }
            /// Force on `j`, dispatched without virtual calls.
            #[inline]
            pub fn force(&self, pair: &PairParameters, kin: &ContactKinematics, h: &mut ContactHistory) -> ContactForce {
                match self { $(Law::$variant => <$ty>::default().force(pair, kin, h)),* }
            }
            /// Stored elastic energy, J.
            pub fn strain_energy_j(&self, pair: &PairParameters, depth_m: f64, rolling_radius_m: f64, h: &ContactHistory) -> f64 {
                match self { $(Law::$variant => <$ty>::default().strain_energy_j(pair, depth_m, rolling_radius_m, h)),* }
            }
        }
    };
}

registry! {
    Linear => linear::LinearLaw, "linear";
    RollingLinear => rrlinear::RollingLinearLaw, "rrlinear";
    Adhesive => adhesive::AdhesiveLaw, "adhesive";
}

impl Law {
    /// The law a material pair gets when the scene names none: `adhesive` where either
    /// material is adhesive (with rolling resistance where one resists rolling), else
    /// `rrlinear` where either material resists rolling, else `linear`.
    pub fn default_for(pair: &PairParameters) -> Self {
        if pair.adhesion_j_m2 > 0.0 {
            Law::Adhesive
        } else if pair.rolling_friction > 0.0 {
            Law::RollingLinear
        } else {
            Law::Linear
        }
    }
}
