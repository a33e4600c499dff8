//! Everything the source papers report about one saved state, gathered for
//! `micromechanics.json`.

use ballast_core::{BodyKind, Mat3};
use serde::{Deserialize, Serialize};

use crate::depth::{depth_profile, DepthBin};
use crate::network::{contact_counts, coordination_number, mechanical_network, ContactCounts};
use crate::polar::{planar_contact, polar_histogram, PlanarContact, PolarHistogram};
use crate::rothenburg_bathurst::{
    fit_forces, fit_orientation, predicted_stress_ratio, ForceFit, OrientationFit,
};
use crate::state::State;
use crate::stress::{stress_moment_n_m, stress_ratios};
use crate::tensors::{fabric_tensor, force_tensor, Principal};

/// Bin sizes of a state's analysis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MicromechanicsOptions {
    /// Width of the polar histogram bins, degrees (10° in the papers).
    pub polar_bin_deg: f64,
    /// Depth bins of the force profile, m (10 mm).
    pub depth_bin_m: f64,
}

impl Default for MicromechanicsOptions {
    fn default() -> Self {
        Self {
            polar_bin_deg: 10.0,
            depth_bin_m: 0.01,
        }
    }
}

/// The three anisotropy coefficients of the stress–force–fabric relation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Anisotropy {
    /// Contact orientation anisotropy.
    pub a: f64,
    /// Normal force anisotropy.
    pub a_n: f64,
    /// Shear force anisotropy.
    pub a_t: f64,
}

/// Stress–force–fabric check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StressForceFabric {
    /// (a + a_n + a_t)/2.
    pub predicted_stress_ratio: f64,
    /// τ/σn = |σ_xz|/σ_zz of the state's contact stress (Love–Weber).
    pub state_stress_ratio: Option<f64>,
    /// (σ1 − σ3)/(σ1 + σ3) of the state's in-plane contact stress.
    pub state_deviator_ratio: Option<f64>,
    /// τ/σn of the run's curve where the state was saved (needs `state.json`).
    pub curve_stress_ratio: Option<f64>,
}

/// Micromechanics of one state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Micromechanics {
    /// State label.
    pub label: String,
    /// All bodies.
    pub bodies: usize,
    /// Ballast bodies (spheres and clumps).
    pub ballast_bodies: usize,
    /// Fines.
    pub fine_bodies: usize,
    /// Body–body contacts Nc (wall contacts are in `contact_counts.walls`).
    pub contacts: usize,
    /// Contacts by kind.
    pub contact_counts: ContactCounts,
    /// CN = 2Nc/Np over all bodies (seed 004, Eq. 6).
    pub coordination_number: Option<f64>,
    /// CN of the ballast skeleton alone: ballast–ballast contacts over ballast bodies.
    pub ballast_coordination_number: Option<f64>,
    /// CN once rattlers (< 2 contacts) are removed, repeatedly.
    pub mechanical_coordination_number: Option<f64>,
    /// Bodies removed as rattlers.
    pub rattlers: usize,
    /// Mean |fn·n + ft| over body–body contacts, N.
    pub mean_contact_force_n: f64,
    /// Largest |fn·n + ft|, N.
    pub max_contact_force_n: f64,
    /// Satake fabric tensor (1/Nc) Σ n⊗n, rows.
    pub fabric_tensor: [[f64; 3]; 3],
    /// Its principal values, descending.
    pub fabric_principal_values: [f64; 3],
    /// Contact force tensor (1/(Nc·Ft)) Σ f⊗f (seed 004, Eq. 7), N, rows.
    pub force_tensor: [[f64; 3]; 3],
    /// f1 ≥ f2 ≥ f3, N.
    pub force_principal_values: [f64; 3],
    /// β1 = f1 − f3 (seed 004, Eq. 8), N.
    pub beta1: f64,
    /// Angle of the major principal force direction from +x in the x–z plane, degrees.
    pub major_force_orientation_deg: f64,
    /// Fit of E(θ) (seed 003, Eq. 13).
    pub rothenburg_bathurst: Option<OrientationFit>,
    /// Fits of the directional mean forces.
    pub force_anisotropy: Option<ForceFit>,
    /// a, a_n, a_t.
    pub anisotropy: Option<Anisotropy>,
    /// τ/σ ≈ (a + a_n + a_t)/2 against the measured ratio.
    pub stress_force_fabric: Option<StressForceFabric>,
    /// Polar histogram of contact orientations.
    pub polar_histogram: PolarHistogram,
    /// Mean contact force against depth.
    pub depth_profile: Vec<DepthBin>,
}

fn rows(m: &Mat3) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)]))
}

/// The x–z projections of the body–body contacts of `state`.
pub fn planar_contacts(state: &State) -> Vec<PlanarContact> {
    state.body_contacts().filter_map(planar_contact).collect()
}

/// Analyse one state. `curve_stress_ratio` is τ/σn of the run's curve at this state, when known.
pub fn micromechanics(
    state: &State,
    options: &MicromechanicsOptions,
    curve_stress_ratio: Option<f64>,
) -> Micromechanics {
    let counts = contact_counts(state);
    let forces: Vec<f64> = state.body_contacts().map(|c| c.force_n().norm()).collect();
    let nc = forces.len();
    let fabric = fabric_tensor(state.body_contacts());
    let force = force_tensor(state.body_contacts());
    let fp = Principal::of(&force);
    let planar = planar_contacts(state);
    let hist = polar_histogram(&planar, options.polar_bin_deg);
    let rb = fit_orientation(&hist);
    let ff = fit_forces(&planar);
    let anisotropy = rb.zip(ff).map(|(o, f)| Anisotropy {
        a: o.a,
        a_n: f.a_n,
        a_t: f.a_t,
    });
    let ratios = stress_ratios(&stress_moment_n_m(state));
    let mech = mechanical_network(state);
    Micromechanics {
        label: state.label.clone(),
        bodies: state.bodies.len(),
        ballast_bodies: state.bodies.iter().filter(|b| b.kind.is_ballast()).count(),
        fine_bodies: state
            .bodies
            .iter()
            .filter(|b| b.kind == BodyKind::Fine)
            .count(),
        contacts: nc,
        contact_counts: counts,
        coordination_number: coordination_number(state, |_| true),
        ballast_coordination_number: coordination_number(state, BodyKind::is_ballast),
        mechanical_coordination_number: mech.coordination_number,
        rattlers: mech.rattlers,
        mean_contact_force_n: if nc > 0 {
            forces.iter().sum::<f64>() / nc as f64
        } else {
            0.0
        },
        max_contact_force_n: forces.iter().copied().fold(0.0, f64::max),
        fabric_tensor: rows(&fabric),
        fabric_principal_values: Principal::of(&fabric).values,
        force_tensor: rows(&force),
        force_principal_values: fp.values,
        beta1: fp.deviator(),
        major_force_orientation_deg: fp.major_orientation_deg(),
        rothenburg_bathurst: rb,
        force_anisotropy: ff,
        anisotropy,
        stress_force_fabric: anisotropy.map(|an| StressForceFabric {
            predicted_stress_ratio: predicted_stress_ratio(an.a, an.a_n, an.a_t),
            state_stress_ratio: ratios.map(|r| r.shear_over_normal),
            state_deviator_ratio: ratios.map(|r| r.deviator_ratio),
            curve_stress_ratio,
        }),
        polar_histogram: hist,
        depth_profile: depth_profile(state, options.depth_bin_m),
    }
}
