//! Fabric and contact-force tensors and their principal values.

use ballast_core::{ContactRecord, Mat3, Vec3};
use serde::{Deserialize, Serialize};

/// Satake fabric tensor φ_ij = (1/Nc) Σ n_i n_j over the given contacts (zero when none).
pub fn fabric_tensor<'a>(contacts: impl IntoIterator<Item = &'a ContactRecord>) -> Mat3 {
    let mut sum = Mat3::zeros();
    let mut n = 0usize;
    for c in contacts {
        sum += c.normal * c.normal.transpose();
        n += 1;
    }
    if n == 0 {
        sum
    } else {
        sum / n as f64
    }
}

/// Contact force tensor f_ij = (1/(Nc·Ft)) Σ f_i f_j, with Ft = Σ|f| the sum of the contact
/// force magnitudes (seed 004, Eq. 7). Unit: N. Zero when there is no force.
pub fn force_tensor<'a>(contacts: impl IntoIterator<Item = &'a ContactRecord>) -> Mat3 {
    let mut sum = Mat3::zeros();
    let mut total_n = 0.0;
    let mut n = 0usize;
    for c in contacts {
        let f = c.force_n();
        sum += f * f.transpose();
        total_n += f.norm();
        n += 1;
    }
    if n == 0 || total_n <= 0.0 {
        Mat3::zeros()
    } else {
        sum / (n as f64 * total_n)
    }
}

/// Principal values (descending) and directions of a symmetric tensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Principal {
    /// v1 ≥ v2 ≥ v3.
    pub values: [f64; 3],
    /// Unit direction of each value.
    pub directions: [Vec3; 3],
}

impl Principal {
    /// Principal values and directions of the symmetric part of `t`.
    pub fn of(t: &Mat3) -> Self {
        let sym = (t + t.transpose()) * 0.5;
        let eig = sym.symmetric_eigen();
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        Self {
            values: order.map(|k| eig.eigenvalues[k]),
            directions: order.map(|k| eig.eigenvectors.column(k).into_owned()),
        }
    }
    /// β1 = v1 − v3 (seed 004, Eq. 8, for the force tensor).
    pub fn deviator(&self) -> f64 {
        self.values[0] - self.values[2]
    }
    /// Angle of the major direction from +x towards +z in the x–z plane, degrees in [0, 180)
    /// (θ_f of seed 004 for the force tensor).
    pub fn major_orientation_deg(&self) -> f64 {
        let d = self.directions[0];
        fold_deg(d.z.atan2(d.x).to_degrees())
    }
}

/// Fold an axial angle in degrees to [0, 180).
pub fn fold_deg(a: f64) -> f64 {
    let r = a.rem_euclid(180.0);
    if r >= 180.0 {
        0.0
    } else {
        r
    }
}
