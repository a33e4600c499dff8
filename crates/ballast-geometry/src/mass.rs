//! Exact mass properties of a closed polyhedron by signed tetrahedra (divergence theorem).
//!
//! Each face (a, b, c) and a reference point o span a tetrahedron of signed volume
//! det[a−o, b−o, c−o]/6; its second moment is V/20·(Σ vᵢvᵢᵀ + s sᵀ) over its four corners
//! (relative to o), s = Σ vᵢ (Tonon 2004, J. Math. Stat. 1(1); Eberly, "Polyhedral Mass
//! Properties"). Summing over faces gives the solid's exact moments.

use ballast_core::{Mat3, Vec3};

use crate::mesh::Mesh;

/// Volume, centroid and inertia per unit density of a solid mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshMass {
    /// m³.
    pub volume_m3: f64,
    /// m, mesh frame.
    pub centroid_m: Vec3,
    /// Inertia tensor per unit density about the centroid, mesh axes, m⁵.
    pub inertia_per_density_m5: Mat3,
}

/// Principal moments (ascending) and the principal axes (columns, right-handed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrincipalAxes {
    /// m⁵, ascending.
    pub moments_m5: Vec3,
    /// Column k is the axis of `moments_m5[k]`.
    pub axes: Mat3,
}

/// Mass properties of the closed, outward-oriented `mesh`.
pub fn mesh_mass(mesh: &Mesh) -> MeshMass {
    // a vertex as reference point keeps the sums well conditioned far from the origin
    let o = mesh.vertices_m[0];
    let mut vol6 = 0.0;
    let mut first = Vec3::zeros();
    let mut second = Mat3::zeros();
    for f in 0..mesh.faces.len() {
        let [a, b, c] = mesh.triangle(f).map(|p| p - o);
        let d = a.dot(&b.cross(&c));
        vol6 += d;
        let s = a + b + c;
        first += d * s; // 6V·4·centroid = d·s
        second +=
            d * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    }
    let volume = vol6 / 6.0;
    let centroid_rel = first / (4.0 * vol6);
    let cov_o = second / 120.0; // ∫ x xᵀ dV about o
    let cov_c = cov_o - volume * centroid_rel * centroid_rel.transpose();
    MeshMass {
        volume_m3: volume,
        centroid_m: o + centroid_rel,
        inertia_per_density_m5: inertia_from_covariance(&cov_c),
    }
}

/// I = tr(C)·1 − C for the covariance C = ∫ x xᵀ dV.
pub fn inertia_from_covariance(c: &Mat3) -> Mat3 {
    Mat3::identity() * c.trace() - c
}

/// Surface area, m².
pub fn surface_area_m2(mesh: &Mesh) -> f64 {
    (0..mesh.faces.len())
        .map(|f| {
            let [a, b, c] = mesh.triangle(f);
            0.5 * (b - a).cross(&(c - a)).norm()
        })
        .sum()
}

/// Principal moments and axes of a symmetric inertia tensor.
pub fn principal_axes(inertia: &Mat3) -> PrincipalAxes {
    let eig = inertia.symmetric_eigen();
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let mut axes = Mat3::from_columns(&order.map(|k| eig.eigenvectors.column(k).into_owned()));
    if axes.determinant() < 0.0 {
        axes.set_column(2, &(-axes.column(2)));
    }
    PrincipalAxes {
        moments_m5: Vec3::from_fn(|k, _| eig.eigenvalues[order[k]]),
        axes,
    }
}
