//! Starting points of the Newton iteration: the cold start's weighted least-squares fit to a
//! central point of every constraint's range, and the warm start by forces.

use super::TensionOptimizer;
use super::dense::gram_lower;
use crate::linalg::kernels::{Plain, axpy};
use crate::tension::layout::ProblemLayout;

impl TensionOptimizer {
    /// The cold-start y: the weighted least-squares fit of f̄_p + E y to a central point of every
    /// constraint's range, y = (EᵀWE)⁻¹ EᵀW (c − f̄_p) (uses the Hessian buffers as scratch).
    pub(super) fn cold_start(&mut self) {
        let (n, e) = (self.layout.dim, self.layout.free);
        self.solution.y.fill(0.0);
        if e == 0 {
            return;
        }
        let et = self.et.as_slice();
        self.grad.fill(0.0);
        let mut r = 0;
        for i in 0..n {
            let w = self.center_w[i];
            if w == 0.0 {
                continue;
            }
            let row = &et[i * e..(i + 1) * e];
            // grad = −EᵀW(c − f̄_p), so that the back solve gives y.
            axpy::<Plain>(
                -w * (self.center[i] - self.particular[i]),
                row,
                &mut self.grad,
            );
            for (c, x) in self.terms[r * e..(r + 1) * e].iter_mut().zip(row) {
                *c = w * x;
            }
            self.term_rows[r] = i;
            r += 1;
        }
        let (rows, terms) = (&self.term_rows[..r], &self.terms[..r * e]);
        gram_lower(self.hess.as_mut_slice(), e, et, rows, terms, self.simd);
        self.factor();
        self.back_solve();
        self.solution.y.copy_from_slice(&self.step);
        self.factor_valid = false;
    }

    /// y = (EᵀE)⁻¹ Eᵀ (f̄_prev − f̄_p): the parameters of the point of the new affine set nearest to
    /// the previous forces (uses the Hessian buffers as scratch).
    pub(super) fn project_previous_forces(&mut self) {
        let (n, e) = (self.layout.dim, self.layout.free);
        let et = self.et.as_slice();
        for i in 0..n {
            self.dir[i] = self.solution.fbar[i] - self.particular[i];
        }
        self.grad.fill(0.0);
        self.hess.fill(0.0);
        let h = self.hess.as_mut_slice();
        for i in 0..n {
            let row = &et[i * e..(i + 1) * e];
            let d = self.dir[i];
            for a in 0..e {
                self.grad[a] += row[a] * d;
                let ra = row[a];
                for b in 0..=a {
                    h[b * e + a] += ra * row[b];
                }
            }
        }
        for v in &mut self.grad {
            *v = -*v;
        }
        self.factor();
        self.back_solve();
        for a in 0..e {
            self.solution.y[a] = self.step[a];
        }
        // The factor now holds EᵀE, not a Hessian.
        self.factor_valid = false;
    }
}

/// Half-width of the cold-start target's tangential force, as a fraction of the cone's reach μ f_z.
const TANGENTIAL_REACH: f64 = 0.3;
/// Half-width of the cold-start target's torsional moment, as a fraction of the cone's reach
/// (1 − α) f_z / β at zero tangential force.
const TORSION_REACH: f64 = 0.1;

/// The target point and weights of the cold start (a phase-1 point for the Newton iteration):
/// for each contact the normal force f_z halfway between f_min and f_max and zero tangential
/// force and moment; for each tendon the middle of [t_min, t_max]. The weights are the inverse
/// squared half-widths of the admissible ranges, so that tight ranges count most: f_max − f_min
/// and t_max − t_min halved (an unbounded side gets 20κ beyond the bound), and for the friction
/// cone fractions ([`TANGENTIAL_REACH`], [`TORSION_REACH`]) of how far the tangential force and
/// the moment can go at f_z, so that the fit stays well inside the cone. Unconstrained rows get
/// weight zero. On the hand-sized synthetic family this start takes about a third of the Newton
/// steps that y = 0 does.
pub(super) fn central_target(layout: &ProblemLayout) -> (Vec<f64>, Vec<f64>) {
    let n = layout.dim;
    let kappa = layout.kappa;
    let (mut c, mut w) = (vec![0.0; n], vec![0.0; n]);
    let mid = |lo: f64, hi: Option<f64>| match hi {
        Some(hi) if hi > lo => (0.5 * (lo + hi), 0.5 * (hi - lo)),
        _ => (lo + 20.0 * kappa, 20.0 * kappa),
    };
    for spec in &layout.contacts {
        let (z, hz) = mid(spec.f_min, spec.f_max);
        let iz = if spec.index.len() == 1 { 0 } else { 2 };
        c[spec.index[iz]] = z;
        w[spec.index[iz]] = 1.0 / (hz * hz);
        if spec.index.len() >= 3 {
            let ht = (TANGENTIAL_REACH * spec.mu * z.abs()).max(kappa);
            for &i in &spec.index[..2] {
                w[i] = 1.0 / (ht * ht);
            }
        }
        if spec.index.len() == 4 {
            let alpha = 1.0 / (1.0 + spec.mu * spec.mu).sqrt();
            let beta = spec.torsion.unwrap_or(1.0 / spec.mu);
            let hm = (TORSION_REACH * (1.0 - alpha) * z.abs() / beta).max(kappa);
            w[spec.index[3]] = 1.0 / (hm * hm);
        }
    }
    for spec in &layout.tendons {
        let (t, ht) = mid(spec.t_min, spec.t_max);
        c[spec.index] = t;
        w[spec.index] = 1.0 / (ht * ht);
    }
    (c, w)
}
