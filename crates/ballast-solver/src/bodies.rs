//! Bodies (rigid: single spheres or clumps) and their spheres, as structures of arrays.

use std::sync::Arc;

use ballast_core::{BodyKind, ClumpTemplate, Mat3, Quat, Vec3};
use nalgebra::{Rotation3, SymmetricEigen};
use serde::{Deserialize, Serialize};

use crate::SolverError;

/// Shape of a body.
#[derive(Debug, Clone)]
pub enum BodyShape {
    /// A single sphere.
    Sphere {
        /// m.
        radius_m: f64,
    },
    /// A rigid clump of overlapping spheres; internal contacts are ignored.
    Clump(Arc<ClumpTemplate>),
}

/// Everything needed to add one body.
#[derive(Debug, Clone)]
pub struct BodyDef {
    /// Shape.
    pub shape: BodyShape,
    /// What the body stands for (for outputs and analysis).
    pub kind: BodyKind,
    /// Index into the builder's materials.
    pub material: usize,
    /// Centre of mass, m.
    pub position_m: Vec3,
    /// Orientation: template frame → world.
    pub orientation: Quat,
    /// m/s.
    pub velocity_m_s: Vec3,
    /// rad/s, world frame.
    pub angular_velocity_rad_s: Vec3,
    /// A fixed body keeps its velocity whatever the forces (clamps, prescribed motion).
    pub fixed: bool,
}

impl BodyDef {
    /// A sphere at rest.
    pub fn sphere(radius_m: f64, material: usize, position_m: Vec3) -> Self {
        Self {
            shape: BodyShape::Sphere { radius_m },
            kind: BodyKind::Sphere,
            material,
            position_m,
            orientation: Quat::identity(),
            velocity_m_s: Vec3::zeros(),
            angular_velocity_rad_s: Vec3::zeros(),
            fixed: false,
        }
    }
    /// A clump at rest.
    pub fn clump(
        template: Arc<ClumpTemplate>,
        material: usize,
        position_m: Vec3,
        orientation: Quat,
    ) -> Self {
        Self {
            shape: BodyShape::Clump(template),
            kind: BodyKind::Clump,
            material,
            position_m,
            orientation,
            velocity_m_s: Vec3::zeros(),
            angular_velocity_rad_s: Vec3::zeros(),
            fixed: false,
        }
    }
}

/// Bodies, structure of arrays. Orientation is kept for the principal frame (`q_wp`); the
/// template-frame orientation reported to users is `q_wp · q_pt`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Bodies {
    /// What each body is.
    pub kind: Vec<BodyKind>,
    /// Material index.
    pub material: Vec<u32>,
    /// kg.
    pub mass: Vec<f64>,
    /// Principal moments of inertia, kg·m².
    pub inertia: Vec<Vec3>,
    /// Solid volume, m³.
    pub volume: Vec<f64>,
    /// Centre of mass, m.
    pub pos: Vec<Vec3>,
    /// m/s (at the half step, leapfrog).
    pub vel: Vec<Vec3>,
    /// rad/s, world frame (at the half step).
    pub omega: Vec<Vec3>,
    /// Principal frame → world.
    pub q_wp: Vec<Quat>,
    /// Template frame → principal frame.
    pub q_pt: Vec<Quat>,
    /// Isotropic inertia (single spheres): rotation needs no Euler equations.
    pub isotropic: Vec<bool>,
    /// Prescribed velocity.
    pub fixed: Vec<bool>,
    /// First sphere and count.
    pub spheres: Vec<(u32, u32)>,
    /// Unbalanced force of the last step (contacts and gravity), N.
    pub force: Vec<Vec3>,
    /// Unbalanced torque of the last step about the centre of mass, N·m.
    pub torque: Vec<Vec3>,
    /// Force actually applied at the last step (after local damping), N. Written only on
    /// steps with local damping: without it the applied force is `force`, and
    /// [`World::applied_force`](crate::World::applied_force) answers for either case.
    pub applied_force: Vec<Vec3>,
    /// Torque actually applied at the last step (after local damping), N·m; written as
    /// `applied_force` is ([`World::applied_torque`](crate::World::applied_torque)).
    pub applied_torque: Vec<Vec3>,
}

impl Bodies {
    /// Number of bodies.
    pub fn len(&self) -> usize {
        self.mass.len()
    }
    /// No bodies.
    pub fn is_empty(&self) -> bool {
        self.mass.is_empty()
    }
    /// Orientation template frame → world of body `b`.
    pub fn orientation(&self, b: usize) -> Quat {
        self.q_wp[b] * self.q_pt[b]
    }
}

/// Spheres, structure of arrays.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Spheres {
    /// Owning body.
    pub body: Vec<u32>,
    /// m.
    pub radius: Vec<f64>,
    /// Offset from the body's centre of mass in its principal frame, m.
    pub offset: Vec<Vec3>,
    /// World centre, m (updated at the start of each step).
    pub pos: Vec<[f64; 3]>,
    /// Material index (the body's).
    pub material: Vec<u32>,
}

impl Spheres {
    /// Number of spheres.
    pub fn len(&self) -> usize {
        self.radius.len()
    }
    /// No spheres.
    pub fn is_empty(&self) -> bool {
        self.radius.is_empty()
    }
}

/// Add one body and its spheres.
pub(crate) fn push_body(
    bodies: &mut Bodies,
    spheres: &mut Spheres,
    def: &BodyDef,
    density_kg_m3: f64,
    index: usize,
) -> Result<(), SolverError> {
    let bad = |m: String| SolverError::Setup(format!("body {index}: {m}"));
    for (name, v) in [
        ("position_m", def.position_m),
        ("velocity_m_s", def.velocity_m_s),
        ("angular_velocity_rad_s", def.angular_velocity_rad_s),
    ] {
        if v.iter().any(|x| !x.is_finite()) {
            return Err(bad(format!("{name} is not finite")));
        }
    }
    let first = spheres.len() as u32;
    let b = bodies.len() as u32;
    let (mass, inertia, volume, q_pt, isotropic, count) = match &def.shape {
        BodyShape::Sphere { radius_m } => {
            let r = *radius_m;
            if !(r.is_finite() && r > 0.0) {
                return Err(bad(format!("radius_m must be > 0 (got {r})")));
            }
            let volume = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
            let m = density_kg_m3 * volume;
            spheres.body.push(b);
            spheres.radius.push(r);
            spheres.offset.push(Vec3::zeros());
            spheres.pos.push(def.position_m.into());
            spheres.material.push(def.material as u32);
            (
                m,
                Vec3::repeat(0.4 * m * r * r),
                volume,
                Quat::identity(),
                true,
                1,
            )
        }
        BodyShape::Clump(t) => {
            t.validate().map_err(|e| bad(e.to_string()))?;
            let mp = t.mass_properties();
            let (rot_tp, principal) = principal_frame(&mp.inertia_per_density_m5);
            let q_pt = Quat::from_rotation_matrix(&rot_tp);
            for s in &t.spheres {
                let off_t = Vec3::from(s.center_m) - mp.centroid_m;
                spheres.body.push(b);
                spheres.radius.push(s.radius_m);
                spheres.offset.push(q_pt * off_t);
                spheres.pos.push([0.0; 3]);
                spheres.material.push(def.material as u32);
            }
            let m = density_kg_m3 * mp.volume_m3;
            (
                m,
                principal * density_kg_m3,
                mp.volume_m3,
                q_pt,
                false,
                t.spheres.len() as u32,
            )
        }
    };
    bodies.kind.push(def.kind);
    bodies.material.push(def.material as u32);
    bodies.mass.push(mass);
    bodies.inertia.push(inertia);
    bodies.volume.push(volume);
    bodies.pos.push(def.position_m);
    bodies.vel.push(def.velocity_m_s);
    bodies.omega.push(def.angular_velocity_rad_s);
    // q_wt = q_wp · q_pt  ⇒  q_wp = q_wt · q_pt⁻¹
    bodies.q_wp.push(def.orientation * q_pt.inverse());
    bodies.q_pt.push(q_pt);
    bodies.isotropic.push(isotropic);
    bodies.fixed.push(def.fixed);
    bodies.spheres.push((first, count));
    bodies.force.push(Vec3::zeros());
    bodies.torque.push(Vec3::zeros());
    bodies.applied_force.push(Vec3::zeros());
    bodies.applied_torque.push(Vec3::zeros());
    Ok(())
}

/// Principal axes of a symmetric inertia tensor: the rotation template → principal frame
/// (a proper rotation) and the principal moments.
pub(crate) fn principal_frame(inertia: &Mat3) -> (Rotation3<f64>, Vec3) {
    let eig = SymmetricEigen::new(*inertia);
    let mut v = eig.eigenvectors; // columns: principal axes in the template frame
    if v.determinant() < 0.0 {
        v.set_column(2, &(-v.column(2)));
    }
    // v maps principal → template, so its transpose maps template → principal.
    let rot = Rotation3::from_matrix_unchecked(v.transpose());
    (rot, eig.eigenvalues)
}
