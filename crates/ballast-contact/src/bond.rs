//! The parallel bond of PFC (Potyondy & Cundall 2004; the form used for geogrids by
//! Indraratna, Ngo et al., seed 003 Eq. 1–9): a disk of cement between two spheres that carries
//! a force and a moment, in parallel with the ordinary contact.
//!
//! Geometry (seed 003 Eq. 7, with I and J in their usual meaning): bond radius
//! R̄ = λ·min(r_i, r_j) with λ the radius multiplier, area A = πR̄², polar moment J = ½πR̄⁴,
//! moment of inertia I = ¼πR̄⁴.
//!
//! Increments over one step, from the relative motion of `j` with respect to `i` at the bond
//! centre (n from `i` to `j`, Δu = v·Δt, Δθ = (ω_j − ω_i)·Δt, seed 003 Eq. 3–6):
//!
//! - normal: ΔF̄n = k̄n·A·Δδ with Δδ = −Δu·n the approach, so **F̄n > 0 is compression**
//!   and F̄n < 0 tension;
//! - shear: ΔF̄s = −k̄s·A·Δus (Δus the tangential part of Δu);
//! - twist: ΔM̄n = −k̄s·J·Δθn (Δθn the part of Δθ along n);
//! - bending: ΔM̄s = −k̄n·I·Δθs (Δθs the part of Δθ in the bond plane).
//!
//! Before the increments, the stored shear force and moments turn with the bond: by the
//! smallest rotation that takes the previous normal to the current one, then about the current
//! normal by the mean spin ½(ω_i + ω_j)·n·Δt (as PFC3D does).
//!
//! The force on `j` is F̄n·n + F̄s and the moment on `j` is M̄n + M̄s; those on `i` are their
//! opposites (the solver adds the moment of the force about each body's centre).
//!
//! Strength (seed 003 Eq. 8–9, **tension positive**): σ̄max = −F̄n/A + |M̄s|·R̄/I and
//! τ̄max = |F̄s|/A + |M̄n|·R̄/J. The bond breaks when σ̄max ≥ σ̄c or τ̄max ≥ τ̄c and carries
//! nothing afterwards.

use ballast_core::Vec3;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Constants of one parallel bond (PFC names in brackets).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondParameters {
    /// λ: bond radius over the smaller sphere radius (`pb_rmul`; 0.5 for the geogrid of
    /// seed 003 Table 1).
    pub radius_multiplier: f64,
    /// k̄n: normal stiffness per area, Pa/m (`pb_kn`; 4.52e9 in seed 003 Table 1).
    pub normal_stiffness_pa_m: f64,
    /// k̄s: shear stiffness per area, Pa/m (`pb_ks`).
    pub shear_stiffness_pa_m: f64,
    /// σ̄c: tensile strength, Pa (`pb_ten`); `f64::INFINITY` for an unbreakable bond.
    pub normal_strength_pa: f64,
    /// τ̄c: shear strength, Pa (`pb_coh`); `f64::INFINITY` for an unbreakable bond.
    pub shear_strength_pa: f64,
}

impl BondParameters {
    /// Check that every constant is physical; the error names the field.
    pub fn validate(&self) -> Result<(), String> {
        let positive_finite = [
            ("radius_multiplier", self.radius_multiplier),
            ("normal_stiffness_pa_m", self.normal_stiffness_pa_m),
        ];
        for (name, v) in positive_finite {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("bond {name} must be a finite number > 0 (got {v})"));
            }
        }
        let s = self.shear_stiffness_pa_m;
        if !(s.is_finite() && s >= 0.0) {
            return Err(format!(
                "bond shear_stiffness_pa_m must be a finite number ≥ 0 (got {s})"
            ));
        }
        for (name, v) in [
            ("normal_strength_pa", self.normal_strength_pa),
            ("shear_strength_pa", self.shear_strength_pa),
        ] {
            if v.is_nan() || v <= 0.0 {
                return Err(format!(
                    "bond {name} must be > 0 (infinite for unbreakable; got {v})"
                ));
            }
        }
        Ok(())
    }
}

/// Cross-section of the bond disk (seed 003 Eq. 7).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BondSection {
    /// R̄ = λ·min(r_i, r_j), m.
    pub radius_m: f64,
    /// A = πR̄², m².
    pub area_m2: f64,
    /// J = ½πR̄⁴ (polar), m⁴.
    pub polar_moment_m4: f64,
    /// I = ¼πR̄⁴ (about a diameter), m⁴.
    pub moment_of_inertia_m4: f64,
}

impl BondSection {
    /// The section of a bond with multiplier `radius_multiplier` between spheres of radii
    /// `r_i_m` and `r_j_m`.
    pub fn new(radius_multiplier: f64, r_i_m: f64, r_j_m: f64) -> Self {
        let r = radius_multiplier * r_i_m.min(r_j_m);
        let r4 = r * r * r * r;
        Self {
            radius_m: r,
            area_m2: PI * r * r,
            polar_moment_m4: 0.5 * PI * r4,
            moment_of_inertia_m4: 0.25 * PI * r4,
        }
    }
}

/// What a bond carries, on `j` (serialisable, so checkpoints keep it).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BondState {
    /// F̄n, N: **positive in compression**, negative in tension.
    pub normal_force_n: f64,
    /// F̄s on `j`, N (in the bond plane).
    pub shear_force_n: Vec3,
    /// M̄n on `j`, N·m (along the normal).
    pub twisting_moment_n_m: Vec3,
    /// M̄s on `j`, N·m (in the bond plane).
    pub bending_moment_n_m: Vec3,
    /// Bond normal at the last update. Zero marks a new bond: its first update only takes the
    /// current normal (the relative motion of that step happened before the bond existed).
    pub normal: Vec3,
    /// Broken bonds carry nothing.
    pub broken: bool,
}

/// The motion of a bond this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BondKinematics {
    /// Unit normal from `i`'s centre to `j`'s.
    pub normal: Vec3,
    /// Velocity of `j`'s material point at the bond centre minus `i`'s, m/s.
    pub relative_velocity_m_s: Vec3,
    /// ω_j − ω_i, rad/s.
    pub relative_angular_velocity_rad_s: Vec3,
    /// ½(ω_i + ω_j), rad/s: its part along n turns the stored shear force and moments.
    pub mean_angular_velocity_rad_s: Vec3,
    /// Time step, s.
    pub dt_s: f64,
}

/// The result of one bond update.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BondLoad {
    /// Force on `j`, N (on `i`: its opposite).
    pub force_on_j_n: Vec3,
    /// Moment on `j` beyond that of the force, N·m (on `i`: its opposite).
    pub moment_on_j_n_m: Vec3,
    /// σ̄max, Pa (tension positive), before any break this step.
    pub max_normal_stress_pa: f64,
    /// τ̄max, Pa, before any break this step.
    pub max_shear_stress_pa: f64,
    /// The bond broke at this update.
    pub broke: bool,
}

/// One parallel bond: its constants and cross-section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ParallelBond {
    /// Constants.
    pub parameters: BondParameters,
    /// Cross-section.
    pub section: BondSection,
}

/// Turn `v` by the smallest rotation taking unit `from` to unit `to` (Rodrigues' formula with
/// the unnormalised axis u = from × to: v' = c·v + u×v + u·(u·v)/(1 + c), c = from·to).
#[inline]
fn turn_between(v: Vec3, from: Vec3, to: Vec3) -> Vec3 {
    let c = from.dot(&to);
    if c <= -1.0 + 1e-12 {
        // A reversed normal has no unique turn; leave the vector to the projection.
        return v;
    }
    let u = from.cross(&to);
    v * c + u.cross(&v) + u * (u.dot(&v) / (1.0 + c))
}

/// Turn `v` by `angle` about unit `axis`.
#[inline]
fn turn_about(v: Vec3, axis: Vec3, angle: f64) -> Vec3 {
    if angle == 0.0 {
        return v;
    }
    let (s, c) = angle.sin_cos();
    v * c + axis.cross(&v) * s + axis * (axis.dot(&v) * (1.0 - c))
}

impl ParallelBond {
    /// A bond between spheres of radii `r_i_m` and `r_j_m`.
    pub fn new(parameters: BondParameters, r_i_m: f64, r_j_m: f64) -> Self {
        Self {
            parameters,
            section: BondSection::new(parameters.radius_multiplier, r_i_m, r_j_m),
        }
    }

    /// σ̄max and τ̄max of a state, Pa (seed 003 Eq. 8–9; σ̄ tension positive).
    pub fn max_stresses_pa(&self, s: &BondState) -> (f64, f64) {
        let g = &self.section;
        let sigma = -s.normal_force_n / g.area_m2
            + s.bending_moment_n_m.norm() * g.radius_m / g.moment_of_inertia_m4;
        let tau = s.shear_force_n.norm() / g.area_m2
            + s.twisting_moment_n_m.norm() * g.radius_m / g.polar_moment_m4;
        (sigma, tau)
    }

    /// Elastic energy stored in the bond, J: F̄n²/(2k̄nA) + |F̄s|²/(2k̄sA) + |M̄n|²/(2k̄sJ)
    /// + |M̄s|²/(2k̄nI).
    pub fn strain_energy_j(&self, s: &BondState) -> f64 {
        if s.broken {
            return 0.0;
        }
        let (p, g) = (&self.parameters, &self.section);
        let spring = |f2: f64, k: f64| if k > 0.0 { 0.5 * f2 / k } else { 0.0 };
        spring(
            s.normal_force_n * s.normal_force_n,
            p.normal_stiffness_pa_m * g.area_m2,
        ) + spring(
            s.shear_force_n.norm_squared(),
            p.shear_stiffness_pa_m * g.area_m2,
        ) + spring(
            s.twisting_moment_n_m.norm_squared(),
            p.shear_stiffness_pa_m * g.polar_moment_m4,
        ) + spring(
            s.bending_moment_n_m.norm_squared(),
            p.normal_stiffness_pa_m * g.moment_of_inertia_m4,
        )
    }

    /// Advance the bond by one step (seed 003 Eq. 3–9) and return the force and moment on
    /// `j`. A broken bond returns zero.
    pub fn update(&self, s: &mut BondState, k: &BondKinematics) -> BondLoad {
        if s.broken {
            return BondLoad::default();
        }
        let (p, g) = (&self.parameters, &self.section);
        let n = k.normal;
        if s.normal == Vec3::zeros() {
            // A new bond: the motion of this step happened before it existed.
            s.normal = n;
            let (sigma, tau) = self.max_stresses_pa(s);
            return BondLoad {
                force_on_j_n: n * s.normal_force_n + s.shear_force_n,
                moment_on_j_n_m: s.twisting_moment_n_m + s.bending_moment_n_m,
                max_normal_stress_pa: sigma,
                max_shear_stress_pa: tau,
                broke: false,
            };
        }

        // Turn the stored vectors with the bond, then keep each in its subspace.
        let (mut fs, mut mt, mut mb) =
            (s.shear_force_n, s.twisting_moment_n_m, s.bending_moment_n_m);
        if s.normal != n {
            fs = turn_between(fs, s.normal, n);
            mt = turn_between(mt, s.normal, n);
            mb = turn_between(mb, s.normal, n);
        }
        let spin = k.mean_angular_velocity_rad_s.dot(&n) * k.dt_s;
        fs = turn_about(fs, n, spin);
        mb = turn_about(mb, n, spin);
        fs -= n * fs.dot(&n);
        mb -= n * mb.dot(&n);
        mt = n * mt.dot(&n);

        // Increments (seed 003 Eq. 3–6).
        let du = k.relative_velocity_m_s * k.dt_s;
        let du_n = du.dot(&n);
        let du_s = du - n * du_n;
        let dth = k.relative_angular_velocity_rad_s * k.dt_s;
        let dth_n = n * dth.dot(&n);
        let dth_s = dth - dth_n;
        s.normal_force_n += p.normal_stiffness_pa_m * g.area_m2 * (-du_n);
        s.shear_force_n = fs - du_s * (p.shear_stiffness_pa_m * g.area_m2);
        s.twisting_moment_n_m = mt - dth_n * (p.shear_stiffness_pa_m * g.polar_moment_m4);
        s.bending_moment_n_m = mb - dth_s * (p.normal_stiffness_pa_m * g.moment_of_inertia_m4);
        s.normal = n;

        // Strength (seed 003 Eq. 8–9).
        let (sigma, tau) = self.max_stresses_pa(s);
        let mut out = BondLoad {
            max_normal_stress_pa: sigma,
            max_shear_stress_pa: tau,
            ..BondLoad::default()
        };
        if sigma >= p.normal_strength_pa || tau >= p.shear_strength_pa {
            *s = BondState {
                normal: n,
                broken: true,
                ..BondState::default()
            };
            out.broke = true;
            return out;
        }
        out.force_on_j_n = n * s.normal_force_n + s.shear_force_n;
        out.moment_on_j_n_m = s.twisting_moment_n_m + s.bending_moment_n_m;
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> BondParameters {
        BondParameters {
            radius_multiplier: 0.5,
            normal_stiffness_pa_m: 4.52e9,
            shear_stiffness_pa_m: 2.0e9,
            normal_strength_pa: f64::INFINITY,
            shear_strength_pa: f64::INFINITY,
        }
    }

    fn started() -> BondState {
        BondState {
            normal: Vec3::z(),
            ..BondState::default()
        }
    }

    fn kin(v: Vec3, w: Vec3) -> BondKinematics {
        BondKinematics {
            normal: Vec3::z(),
            relative_velocity_m_s: v,
            relative_angular_velocity_rad_s: w,
            mean_angular_velocity_rad_s: Vec3::zeros(),
            dt_s: 1e-6,
        }
    }

    #[test]
    fn section_of_a_unit_disk() {
        let g = BondSection::new(0.5, 2.0, 4.0);
        assert_eq!(g.radius_m, 1.0);
        assert!((g.area_m2 - PI).abs() < 1e-15);
        assert!((g.polar_moment_m4 - 2.0 * g.moment_of_inertia_m4).abs() < 1e-15);
    }

    #[test]
    fn separation_pulls_j_back_and_bending_resists_rotation() {
        let b = ParallelBond::new(params(), 2e-3, 2e-3);
        let mut s = started();
        let out = b.update(&mut s, &kin(Vec3::z() * 1e-3, Vec3::x() * 1e-2));
        assert!(s.normal_force_n < 0.0, "tension is negative");
        assert!(out.force_on_j_n.z < 0.0, "j is pulled back toward i");
        assert!(out.moment_on_j_n_m.x < 0.0, "bending opposes j's rotation");
        assert!(
            out.max_normal_stress_pa > 0.0,
            "tension gives a positive stress"
        );
    }

    #[test]
    fn a_broken_bond_carries_nothing() {
        let mut p = params();
        p.normal_strength_pa = 1.0;
        let b = ParallelBond::new(p, 2e-3, 2e-3);
        let mut s = started();
        assert!(b.update(&mut s, &kin(Vec3::z(), Vec3::zeros())).broke);
        let again = b.update(&mut s, &kin(Vec3::z(), Vec3::zeros()));
        assert!(!again.broke && again.force_on_j_n == Vec3::zeros());
    }

    #[test]
    fn bad_parameters_name_the_field() {
        let mut p = params();
        p.radius_multiplier = -1.0;
        assert!(p.validate().unwrap_err().contains("radius_multiplier"));
        let mut p = params();
        p.shear_strength_pa = 0.0;
        assert!(p.validate().unwrap_err().contains("shear_strength_pa"));
    }
}
