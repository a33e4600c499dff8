//! Stress carried by the contact network (Love–Weber), up to the volume: σ_ij·V = Σ f_i l_j
//! over body–body contacts, with f the force on j and l the branch vector from the centre of i
//! to the centre of j. Ratios of its components do not need the volume.

use ballast_core::Mat3;

use crate::state::State;

/// Σ f ⊗ l over body–body contacts (symmetrised), N·m; compression positive.
pub fn stress_moment_n_m(state: &State) -> Mat3 {
    let mut m = Mat3::zeros();
    for c in state.body_contacts() {
        let (Some(bi), Some(bj)) = (state.body(c.i), c.j.and_then(|j| state.body(j))) else {
            continue;
        };
        let l = bj.position_m - bi.position_m;
        m += c.force_n() * l.transpose();
    }
    (m + m.transpose()) * 0.5
}

/// Stress ratios of a contact stress tensor (any scale).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StressRatios {
    /// |σ_xz| / σ_zz: shear over normal stress on the horizontal plane.
    pub shear_over_normal: f64,
    /// (σ1 − σ3)/(σ1 + σ3) of the x–z plane tensor: what the stress–force–fabric relation predicts.
    pub deviator_ratio: f64,
}

/// Ratios of `m`; `None` when σ_zz ≤ 0 or the in-plane mean stress is not positive.
pub fn stress_ratios(m: &Mat3) -> Option<StressRatios> {
    let (sxx, szz, sxz) = (m[(0, 0)], m[(2, 2)], m[(0, 2)]);
    let mean = 0.5 * (sxx + szz);
    let radius = (0.25 * (sxx - szz).powi(2) + sxz * sxz).sqrt();
    (szz > 0.0 && mean > 0.0).then(|| StressRatios {
        shear_over_normal: sxz.abs() / szz,
        deviator_ratio: radius / mean,
    })
}
