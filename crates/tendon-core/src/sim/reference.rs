//! The whole-system reference θ^r(t) by the differential inverse kinematics (33),
//! θ̇^r = B(t) θ̇_o^r: with A = Gᵀ the rigid-contact constraint Jacobian (the transpose of the
//! contact part of Ḡ in the same coordinates), the rows of finger f involve only its three
//! phalanges and the object, A_f θ̇_f + A_o θ̇_o = 0 with A_f square (18 × 18: 4 + 5 + 5 + 4
//! constraints on 3 free bodies). B stacks the kinetic-energy-weighted least-norm solution
//! −M_f^(-1/2) (A_f M_f^(-1/2))⁺ A_o per finger and the identity for the object.
//!
//! Two choices make (33) solvable along the ellipse on the bundled hand:
//! - the spin of each fingerpad is left free (its row of A_f is zeroed; the torsion spring of
//!   the pad is soft). With the spin held, every upright finger blocks one object motion: its
//!   ab/adduction axis lies along the pad normal, so a sideways fingertip move would twist the
//!   pad, and a translation across the finger's plane at constant orientation is unreachable
//!   (see [`super::hand::FingerLayout`]);
//! - the self-motion: the three flexion axes and the pad's rolling axis about the finger's
//!   lateral direction are parallel (a planar four-bar), so each finger keeps one motion that
//!   moves no contact: the 17 kept rows leave the 18 finger velocities a null space. The
//!   least-norm solution Aᵀ (A Aᵀ)⁻¹ b (Cholesky of A Aᵀ) has no component along it, and a
//!   posture task ([`POSTURE_GAIN`]) steers along it towards the initial posture.
//!
//! The reference is integrated at the control rate with a closed-loop correction (−λ times the
//! constraint residual, λ = 0.2/h) that keeps it on the contact manifold, the contact
//! coordinates rolled by Montana's equations (14); θ̈^r by central differences. A finger that
//! reaches a singular posture (dependent kept rows, [`SINGULAR_RATIO`]) makes the build return
//! an error naming the finger and the time.

use super::contact;
use super::hand::ConnectionKind;
use super::rigid::{self, BodyState, rotation_vector};
use super::system::System;
use super::trajectory::Ellipse;
use crate::error::{Result, TendonError};
use nalgebra::{Isometry3, Matrix3, SMatrix, SVector, Translation3, Vector3};

/// A finger's kept constraint rows count as dependent (a singular posture) when the smallest
/// pivot of the Cholesky factor of A Aᵀ falls below this fraction of the largest (the ratio of
/// the extreme singular values of the kinetic-energy-weighted A).
pub const SINGULAR_RATIO: f64 = 1e-6;

/// Constraint rows of a finger the reference holds: 4 + 5 + 5 + 4 less the pad spin.
const KEPT: usize = 17;

/// Gain λ_n of the posture task in the self-motion of each finger (1/s).
pub const POSTURE_GAIN: f64 = 5.0;

/// Reference states (poses and twists) and accelerations at every control step.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Control period (s).
    pub dt: f64,
    /// Body states θ^r, θ̇^r at t_k = k dt.
    pub states: Vec<Vec<BodyState>>,
    /// Accelerations θ̈^r (linear, angular) at t_k.
    pub acc: Vec<Vec<[Vector3<f64>; 2]>>,
    /// Largest constraint residual met along the way (m or rad).
    pub max_residual: f64,
    /// Largest constraint residual at every step.
    pub residuals: Vec<f64>,
}

/// Residual of connection `c` along the directions the reference holds rigid: every
/// constrained direction but the spin of a fingerpad (see the module notes), which reads 0.
fn residual(kind: ConnectionKind, g: &contact::ContactGeom, out: &mut Vec<f64>) {
    out.extend([g.disp.x, g.disp.y, g.disp.z]);
    for &a in kind.moment_axes() {
        out.push(if kind == ConnectionKind::SoftFinger {
            0.0
        } else {
            g.rot[a]
        });
    }
}

/// Integrates (33) for `steps` control periods of length `dt` along the trajectory.
pub fn build(sys: &System, traj: &Ellipse, steps: usize, dt: f64) -> Result<Reference> {
    let hand = &sys.hand;
    let nf = hand.spec.finger.count;
    let obj = hand.object;
    let mut st = sys.initial_state();
    let q0 = st.bodies[obj].pose.rotation;
    let mut g = sys.empty_gbar();
    let mut geoms = Vec::new();
    let mut res = Vec::new();
    let lambda = 0.2 / dt;
    let mut states = Vec::with_capacity(steps + 1);
    let mut max_residual: f64 = 0.0;
    let mut residuals = Vec::with_capacity(steps + 1);
    for k in 0..=steps {
        let mut step_residual: f64 = 0.0;
        let s = traj.sample(k as f64 * dt);
        st.bodies[obj] = BodyState {
            pose: Isometry3::from_parts(Translation3::from(s.p), q0),
            v: s.v,
            w: Vector3::zeros(),
        };
        sys.geometries(&st, &mut geoms);
        sys.gbar_connections(&st, &geoms, &mut g);
        for f in 0..nf {
            let conns = 4 * f..4 * f + 4;
            let (c0, c1) = (
                sys.offsets[4 * f],
                sys.offsets[4 * f + 3] + hand.connections[4 * f + 3].kind.components(),
            );
            let m = c1 - c0;
            res.clear();
            for c in conns {
                residual(hand.connections[c].kind, &geoms[c], &mut res);
            }
            max_residual = res.iter().fold(max_residual, |a, r| a.max(r.abs()));
            step_residual = res.iter().fold(step_residual, |a, r| a.max(r.abs()));
            debug_assert_eq!(
                m,
                KEPT + 1,
                "a finger has 4 + 5 + 5 + 4 constrained directions"
            );
            // The pad is the finger's last connection and its spin its last component: leaving
            // that row out lets the pad twist, so A_f keeps KEPT rows.
            let mut a = SMatrix::<f64, KEPT, 18>::zeros();
            let mut rhs = SVector::<f64, KEPT>::zeros();
            // Columns [lo, hi) of row i: the phalanges its connection touches (a joint two
            // neighbours, the saddle and the pad one).
            let (mut lo, mut hi) = ([18usize; KEPT], [0usize; KEPT]);
            for row in 0..KEPT {
                let col = &g.cols[c0 + row];
                let mut ao = 0.0;
                for (&b, w) in col.body[..col.len].iter().zip(&col.wrench) {
                    if b == obj {
                        ao = w[0] * s.v.x + w[1] * s.v.y + w[2] * s.v.z;
                    } else {
                        let l = 6 * (b - 3 * f);
                        (lo[row], hi[row]) = (lo[row].min(l), hi[row].max(l + 6));
                        for (e, v) in w.iter().enumerate() {
                            a[(row, l + e)] = *v;
                        }
                    }
                }
                rhs[row] = -ao - lambda * res[row];
            }
            // Kinetic-energy weighting: A M^(-1/2), the columns of each phalanx scaled by
            // m^(-1/2) (linear) and I_w^(-1/2) (angular, world inertia).
            let mut scales = [(0.0, Matrix3::zeros()); 3];
            for (b, scale) in scales.iter_mut().enumerate() {
                let body = &hand.bodies[3 * f + b];
                let rot = st.bodies[3 * f + b].rotation();
                let s_lin = 1.0 / body.mass.sqrt();
                let mut lin = a.fixed_view_mut::<KEPT, 3>(0, 6 * b);
                lin *= s_lin;
                let inv_sqrt = rot
                    * Matrix3::from_diagonal(&body.inertia.map(|v| 1.0 / v.sqrt()))
                    * rot.transpose();
                let block = a.fixed_view::<KEPT, 3>(0, 6 * b + 3) * inv_sqrt;
                a.fixed_view_mut::<KEPT, 3>(0, 6 * b + 3).copy_from(&block);
                *scale = (s_lin, inv_sqrt);
            }
            // The kept rows are independent away from singular postures, so the least-norm
            // solution is z = Aᵀ (A Aᵀ)⁻¹ b.
            let singular = || {
                TendonError::Infeasible(format!(
                    "finger {}: the differential inverse kinematics (33) is singular at t = {:.3} s (the finger reached a singular posture)",
                    f + 1,
                    k as f64 * dt
                ))
            };
            // A Aᵀ over the overlapping supports only (block tridiagonal).
            let mut aat = SMatrix::<f64, KEPT, KEPT>::zeros();
            for i in 0..KEPT {
                for j in 0..=i {
                    let v: f64 = (lo[i].max(lo[j])..hi[i].min(hi[j]))
                        .map(|c| a[(i, c)] * a[(j, c)])
                        .sum();
                    aat[(i, j)] = v;
                    aat[(j, i)] = v;
                }
            }
            let chol = aat.cholesky().ok_or_else(singular)?;
            let diag = chol.l_dirty().diagonal();
            if diag.min().is_nan() || diag.min() <= SINGULAR_RATIO * diag.max() {
                return Err(singular());
            }

            // Posture task in the null space (the self-motion): z −= λ_n (I − A⁺A) w with
            // w = M^(1/2) e, e the pose error from t = 0 — a gradient step towards the initial
            // posture that moves no contact.
            let mut w = SVector::<f64, 18>::zeros();
            for b in 0..3 {
                let j = 3 * f + b;
                let (body, s0) = (&hand.bodies[j], &hand.initial[j]);
                let rot = st.bodies[j].rotation();
                let ep = (st.bodies[j].position() - s0.translation.vector) * body.mass.sqrt();
                let er =
                    rotation_vector(&(rot * s0.rotation.to_rotation_matrix().matrix().transpose()));
                let sq =
                    rot * Matrix3::from_diagonal(&body.inertia.map(f64::sqrt)) * rot.transpose();
                w.fixed_rows_mut::<3>(6 * b).copy_from(&ep);
                w.fixed_rows_mut::<3>(6 * b + 3).copy_from(&(sq * er));
            }
            // Both solves at once: (A Aᵀ)⁻¹ [b, A w].
            let mut both = SMatrix::<f64, KEPT, 2>::from_columns(&[rhs, a * w]);
            chol.solve_mut(&mut both);
            let sol = a.transpose() * both;
            let z = sol.column(0) - POSTURE_GAIN * (w - sol.column(1));
            let mut x = SVector::<f64, 18>::zeros();
            for b in 0..3 {
                let (sl, ref ia) = scales[b];
                for a in 0..3 {
                    x[6 * b + a] = sl * z[6 * b + a];
                }
                let w = ia * Vector3::new(z[6 * b + 3], z[6 * b + 4], z[6 * b + 5]);
                x.fixed_rows_mut::<3>(6 * b + 3).copy_from(&w);
            }
            for b in 0..3 {
                let body = &mut st.bodies[3 * f + b];
                body.v = Vector3::new(x[6 * b], x[6 * b + 1], x[6 * b + 2]);
                body.w = Vector3::new(x[6 * b + 3], x[6 * b + 4], x[6 * b + 5]);
            }
        }
        states.push(st.bodies.clone());
        residuals.push(step_residual);
        // Roll the contacts (the geometry is that of this step, with the relative angular
        // velocity of the new twists) and move the phalanges over one period.
        for ((c, gm), co) in hand
            .connections
            .iter()
            .zip(geoms.iter_mut())
            .zip(st.coords.iter_mut())
        {
            let wi = c.body_i.map_or(Vector3::zeros(), |i| st.bodies[i].w);
            gm.omega = gm.frame.transpose() * (st.bodies[c.body_k].w - wi);
            contact::advance(c.kind, gm, co, dt);
        }
        for b in st.bodies.iter_mut().take(3 * nf) {
            rigid::advance_pose(b, dt);
        }
    }
    let acc = (0..=steps)
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(steps));
            let span = (b - a) as f64 * dt;
            (0..sys.bodies())
                .map(|j| {
                    if j == obj {
                        [traj.sample(k as f64 * dt).a, Vector3::zeros()]
                    } else {
                        [
                            (states[b][j].v - states[a][j].v) / span,
                            (states[b][j].w - states[a][j].w) / span,
                        ]
                    }
                })
                .collect()
        })
        .collect();
    Ok(Reference {
        dt,
        states,
        acc,
        max_residual,
        residuals,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::hand::Hand;

    #[test]
    fn reference_stays_on_the_contact_manifold() {
        let hand = Hand::default_hand();
        let sys = System::new(hand.clone());
        let st = sys.initial_state();
        let traj = Ellipse {
            spec: hand.spec.trajectory.clone(),
            start: st.bodies[hand.object].position(),
        };
        let r = build(&sys, &traj, 300, 1e-3).unwrap();
        assert!(
            r.states
                .iter()
                .flatten()
                .all(|b| b.v.iter().chain(b.w.iter()).all(|x| x.is_finite()))
        );
        assert!(r.max_residual < 1e-5, "{}", r.max_residual);
    }
}
