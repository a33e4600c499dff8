//! Central differences (leapfrog) for translation, and for rotation the symplectic splitting of
//! the free rigid body by Dullweber, Leimkuhler & McLachlan (J. Chem. Phys. 107, 5840, 1997):
//! the torque kicks the angular momentum, then the body turns by exact rotations about its
//! principal axes in the symmetric sequence 1(h/2) 2(h/2) 3(h) 2(h/2) 1(h/2). Each partial turn
//! keeps the world angular momentum exactly, so a torque-free clump conserves it to round-off.
//!
//! Local damping (PFC3D): each component of the force and moment is reduced by α·|F|·sign(v)
//! with v the current (half-step) velocity component.

use ballast_core::{Quat, Vec3};
use nalgebra::{Unit, Vector3};
use rayon::prelude::*;

use crate::accumulate::CHUNK;
use crate::{SolverError, World};

#[inline]
fn damp(f: Vec3, v: Vec3, alpha: f64) -> Vec3 {
    let sign = |x: f64| {
        if x > 0.0 {
            1.0
        } else if x < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    Vec3::new(
        f.x - alpha * f.x.abs() * sign(v.x),
        f.y - alpha * f.y.abs() * sign(v.y),
        f.z - alpha * f.z.abs() * sign(v.z),
    )
}

/// Turn a free body by `h` about its principal axis `axis`: orientation and body-frame angular
/// momentum change, the world angular momentum does not.
#[inline]
fn principal_turn(q: &mut Quat, lb: &mut Vec3, inertia: &Vec3, axis: usize, h: f64) {
    let theta = lb[axis] / inertia[axis] * h;
    if theta == 0.0 {
        return;
    }
    let (s, c) = theta.sin_cos();
    let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
    // Body axes turn by +θ, so components in the body frame turn by −θ.
    let (la, lb_) = (lb[a], lb[b]);
    lb[a] = c * la + s * lb_;
    lb[b] = -s * la + c * lb_;
    let mut ax = Vector3::zeros();
    ax[axis] = 1.0;
    *q *= Quat::from_axis_angle(&Unit::new_unchecked(ax), theta);
}

/// Turn `q` by the rotation vector `phi` (world frame): q ← exp(φ/2)·q, exactly. For the tiny
/// angles of a DEM step the half-angle sine and cosine come from their Taylor series, which
/// below |φ| = 1e-2 agree with the functions to machine precision (first omitted term
/// θ⁶/46080 < 2e-17) and cost a few multiplications instead of `sin_cos`.
#[inline]
pub(crate) fn turn_by(q: &mut Quat, phi: Vec3) {
    let t2 = phi.norm_squared();
    if t2 == 0.0 {
        return;
    }
    let (c, s_over_t) = if t2 < 1e-4 {
        // cos(θ/2) and sin(θ/2)/θ to θ⁴
        (
            1.0 - t2 / 8.0 + t2 * t2 / 384.0,
            0.5 - t2 / 48.0 + t2 * t2 / 3840.0,
        )
    } else {
        let t = t2.sqrt();
        let (s, c) = (0.5 * t).sin_cos();
        (c, s / t)
    };
    let (dx, dy, dz) = (phi.x * s_over_t, phi.y * s_over_t, phi.z * s_over_t);
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    // Hamilton product [c, d] ⊗ [w, v]
    let r = nalgebra::Quaternion::new(
        c * w - dx * x - dy * y - dz * z,
        c * x + dx * w + dy * z - dz * y,
        c * y - dx * z + dy * w + dz * x,
        c * z + dx * y - dy * x + dz * w,
    );
    *q = Quat::new_unchecked(r / r.norm());
}

/// One free-rotation drift of `dt` by the symmetric splitting.
#[inline]
pub(crate) fn free_rotation(q: &mut Quat, lb: &mut Vec3, inertia: &Vec3, dt: f64) {
    let h = 0.5 * dt;
    principal_turn(q, lb, inertia, 0, h);
    principal_turn(q, lb, inertia, 1, h);
    principal_turn(q, lb, inertia, 2, dt);
    principal_turn(q, lb, inertia, 1, h);
    principal_turn(q, lb, inertia, 0, h);
    q.renormalize_fast();
}

impl World {
    pub(crate) fn integrate(&mut self) -> Result<(), SolverError> {
        let dt = self.dt_s;
        let alpha = self.local_damping;
        let domain = self.domain_m;
        let n = self.bodies.len();
        let b = &mut self.bodies;
        let diss = &mut self.scratch.body_values;
        diss.clear();
        diss.resize(n, 0.0);
        let (mass, inertia, iso, fixed) = (&b.mass, &b.inertia, &b.isotropic, &b.fixed);
        let dashpot = &self.scratch.damp;
        b.pos
            .par_iter_mut()
            .zip(b.vel.par_iter_mut())
            .zip(b.omega.par_iter_mut())
            .zip(b.q_wp.par_iter_mut())
            .zip(diss.par_iter_mut())
            .zip(
                b.applied_force
                    .par_iter_mut()
                    .zip(b.applied_torque.par_iter_mut()),
            )
            .enumerate()
            .with_min_len(512)
            .for_each(|(k, (((((x, v), w), q), d), (applied_f, applied_t)))| {
                let (force, torque) = (&b.force[k], &b.torque[k]);
                if fixed[k] {
                    *x += *v * dt;
                    turn_by(q, *w * dt);
                    return;
                }
                let mut dissipated = 0.0;
                // Translation.
                let f = if alpha > 0.0 {
                    damp(*force, *v, alpha)
                } else {
                    *force
                };
                let v_old = *v;
                *v += f * (dt / mass[k]);
                if alpha > 0.0 {
                    let fd = *force - f;
                    dissipated += fd.dot(&(0.5 * (v_old + *v))) * dt;
                }
                *x += *v * dt;
                // Rotation.
                let t = if alpha > 0.0 {
                    damp(*torque, *w, alpha)
                } else {
                    *torque
                };
                let w_old = *w;
                if iso[k] {
                    *w += t * (dt / inertia[k].x);
                    turn_by(q, *w * dt);
                } else {
                    let i = inertia[k];
                    let lw = q.transform_vector(&q.inverse_transform_vector(w).component_mul(&i))
                        + t * dt;
                    let mut lb = q.inverse_transform_vector(&lw);
                    free_rotation(q, &mut lb, &i, dt);
                    *w = q.transform_vector(&lb.component_div(&i));
                }
                if alpha > 0.0 {
                    let tdamp = *torque - t;
                    dissipated += tdamp.dot(&(0.5 * (w_old + *w))) * dt;
                }
                // Dashpot work with the motion the step really made (mean of the half-step
                // velocities), so the booked dissipation equals the kinetic energy removed.
                let (fd, td) = dashpot[k];
                dissipated -= (fd.dot(&(0.5 * (v_old + *v))) + td.dot(&(0.5 * (w_old + *w)))) * dt;
                *applied_f = f;
                *applied_t = t;
                let outside = domain.is_some_and(|(lo, hi)| {
                    x.x < lo.x || x.y < lo.y || x.z < lo.z || x.x > hi.x || x.y > hi.y || x.z > hi.z
                });
                let finite = x.x.is_finite()
                    & x.y.is_finite()
                    & x.z.is_finite()
                    & v.x.is_finite()
                    & v.y.is_finite()
                    & v.z.is_finite()
                    & w.x.is_finite()
                    & w.y.is_finite()
                    & w.z.is_finite();
                // A bad body poisons its slot; the ordered sum below finds it.
                *d = if finite && !outside {
                    dissipated
                } else {
                    f64::NAN
                };
            });
        let total = ordered_sum(diss, &mut self.scratch.partial);
        if total.is_nan() {
            let k = diss.iter().position(|d| d.is_nan()).unwrap_or(0);
            let (x, v) = (self.bodies.pos[k], self.bodies.vel[k]);
            let what = if x.iter().chain(v.iter()).all(|c| c.is_finite()) {
                format!(
                    "body {k} left the domain at x = ({:.4}, {:.4}, {:.4}) m",
                    x.x, x.y, x.z
                )
            } else {
                format!("body {k} has a non-finite position or velocity (NaN/Inf)")
            };
            return Err(SolverError::Unstable {
                step: self.step,
                time_s: self.time_s,
                message: what,
            });
        }
        self.ledger.damping_dissipated_j += total;
        Ok(())
    }
}

/// Sum in fixed-size chunks, then the chunk sums in order: the same bits for any thread count.
pub(crate) fn ordered_sum(values: &[f64], partial: &mut Vec<f64>) -> f64 {
    partial.clear();
    partial.resize(values.len().div_ceil(CHUNK), 0.0);
    values
        .par_chunks(CHUNK)
        .zip(partial.par_iter_mut())
        .for_each(|(c, p)| *p = c.iter().sum());
    partial.iter().sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turn_by_matches_the_exact_rotation() {
        let q0 = Quat::from_euler_angles(0.3, -1.1, 2.0);
        for phi in [
            Vec3::new(1e-9, -2e-8, 3e-9),
            Vec3::new(3e-3, 4e-3, -5e-3),
            Vec3::new(0.2, -0.1, 0.05),
        ] {
            let mut q = q0;
            turn_by(&mut q, phi);
            let exact = Quat::from_scaled_axis(phi) * q0;
            assert!(
                q.angle_to(&exact) < 1e-15,
                "{phi:?}: {}",
                q.angle_to(&exact)
            );
        }
    }
}
