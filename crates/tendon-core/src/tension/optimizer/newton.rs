//! The damped Newton iteration of (32): the step with ζ from a safeguarded line search, the cost,
//! gradient and Hessian assembly of (30), and the Cholesky factor with a Levenberg shift.

use super::TensionOptimizer;
use super::dense::{gram_lower, mul_e, mul_et};
use crate::linalg::cholesky::{cholesky_lower, cholesky_solve};
use crate::linalg::kernels::{Fused, Plain, axpy, dot, with_simd, with_simd_when};
use crate::tension::constraints::MAX_LOCAL;

impl TensionOptimizer {
    pub(super) fn run_newton(&mut self, reuse: bool) {
        let e = self.layout.free;
        {
            let y = &self.solution.y;
            mul_e(
                self.et.as_slice(),
                e,
                y,
                Some(&self.particular),
                &mut self.solution.fbar,
                self.simd,
            );
        }
        let mut converged = false;
        let mut iterations = 0;
        if e == 0 {
            let cost = self.assemble(false);
            self.finish(cost, 0, true);
            return;
        }
        // Newton steps with a Hessian factor that is refreshed only when the previous one stops
        // paying: after a damped step, or when the decrement did not shrink tenfold.
        self.solution.hessians = 0;
        let mut fresh = !reuse;
        let mut cost = self.assemble(fresh);
        if fresh {
            self.factor();
        }
        self.back_solve();
        let mut decrement = -dot::<Plain>(&self.grad, &self.step);
        loop {
            if decrement.is_finite() && self.small(decrement, cost) {
                converged = true;
                break;
            }
            if iterations >= self.settings.max_iterations {
                break;
            }
            mul_e(
                self.et.as_slice(),
                e,
                &self.step,
                None,
                &mut self.dir,
                self.simd,
            );
            // The damping ζ of (32): t minimizes φ(t) = V(y + tΔy) along the Newton direction.
            let step = if decrement.is_finite() && decrement > 0.0 {
                self.line_search(cost, decrement)
            } else {
                None
            };
            let Some(t) = step else {
                if fresh {
                    // No decrease representable in floating point: y is a minimizer to precision.
                    converged = true;
                    break;
                }
                (cost, decrement) = self.refresh();
                fresh = true;
                continue;
            };
            for a in 0..e {
                self.solution.y[a] += t * self.step[a];
            }
            self.solution.fbar.copy_from_slice(&self.trial);
            iterations += 1;
            // The decrement at the new point with the current factor (gradient only, from the
            // line search's last evaluation when it was at the accepted step).
            cost = match self.phi_at {
                Some((tp, v)) if tp == t => {
                    self.gradient_from_full();
                    v
                }
                _ => self.assemble(false),
            };
            self.back_solve();
            let estimate = -dot::<Plain>(&self.grad, &self.step);
            if estimate.is_finite()
                && (self.small(estimate, cost) || (t == 1.0 && estimate <= 0.1 * decrement))
            {
                decrement = estimate;
                fresh = false;
                continue;
            }
            (cost, decrement) = self.refresh();
            fresh = true;
        }
        self.finish(cost, iterations, converged);
    }

    /// A fresh Newton step at the current point: cost, gradient, Hessian, factor, Δy; returns
    /// (cost, decrement λ²).
    pub(super) fn refresh(&mut self) -> (f64, f64) {
        let cost = self.assemble(true);
        self.factor();
        self.back_solve();
        (cost, -dot::<Plain>(&self.grad, &self.step))
    }

    /// grad = Eᵀ gfull.
    pub(super) fn gradient_from_full(&mut self) {
        let e = self.layout.free;
        mul_et(
            self.et.as_slice(),
            e,
            &self.gfull,
            &mut self.grad,
            self.simd,
        );
    }

    /// The stopping test λ²/2 ≤ tolerance · V.
    pub(super) fn small(&self, decrement: f64, cost: f64) -> bool {
        0.5 * decrement <= self.settings.tolerance * cost.max(1e-300)
    }

    /// Step length along `dir` (= EΔy): a safeguarded 1-D Newton iteration on the convex
    /// φ(t) = V(f̄ + t·dir) over [0, max_step], stopped when |φ'(t)| ≤ ¼|φ'(0)| and φ(t) meets the
    /// Armijo condition; falls back to halving. The 1/(2σ²) branch makes the plain Newton step
    /// short when a constraint is far from its opposite ones (a lone constraint moves a third of
    /// its distance), which this search lengthens. Leaves f̄ + t·dir in `trial`; `None` when no
    /// decrease is found.
    pub(super) fn line_search(&mut self, cost: f64, decrement: f64) -> Option<f64> {
        let slope0 = -decrement;
        let armijo = self.settings.armijo;
        let (mut lo, mut hi) = (0.0, self.settings.max_step);
        let mut t = 1.0;
        let mut best: Option<(f64, f64)> = None;
        for _ in 0..12 {
            let (c, d1, d2) = self.phi(t);
            if c.is_finite() && c <= cost + armijo * t * slope0 && best.is_none_or(|b| c < b.1) {
                best = Some((t, c));
            }
            if d1.abs() <= 0.25 * decrement && best.is_some_and(|b| b.0 == t) {
                break;
            }
            if d1 > 0.0 {
                hi = t;
            } else {
                lo = t;
            }
            let newton = if d2 > 0.0 { t - d1 / d2 } else { f64::NAN };
            t = if newton.is_finite() && newton > lo && newton < hi {
                newton
            } else if hi >= self.settings.max_step && d1 < 0.0 {
                (2.0 * t).min(hi)
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo <= 1e-12 * hi {
                break;
            }
        }
        let t = match best {
            Some((t, _)) => t,
            None => {
                let mut t = 1.0;
                loop {
                    t *= 0.5;
                    if t < 1e-14 {
                        return None;
                    }
                    if self.phi(t).0 <= cost + armijo * t * slope0 {
                        break t;
                    }
                }
            }
        };
        let n = self.layout.dim;
        for i in 0..n {
            self.trial[i] = self.solution.fbar[i] + t * self.dir[i];
        }
        Some(t)
    }

    /// φ(t), φ'(t), φ''(t) with φ(t) = V(f̄ + t·dir); writes the point to `trial`, ∇_f̄ V there
    /// to `gfull` and (t, φ(t)) to `phi_at`. Compiled for AVX2 with `simd`, as
    /// [`TensionOptimizer::assemble`].
    pub(super) fn phi(&mut self, t: f64) -> (f64, f64, f64) {
        with_simd_when(
            self.simd,
            #[inline(always)]
            || self.phi_impl(t),
        )
    }

    /// The body of [`TensionOptimizer::phi`].
    #[inline(always)]
    fn phi_impl(&mut self, t: f64) -> (f64, f64, f64) {
        let n = self.layout.dim;
        self.phi_at = None;
        for i in 0..n {
            self.trial[i] = self.solution.fbar[i] + t * self.dir[i];
        }
        let eps = self.eps;
        let (mut v, mut d1, mut d2) = (0.0, 0.0, 0.0);
        let mut g = [0.0; MAX_LOCAL];
        let mut h = [[0.0; MAX_LOCAL]; MAX_LOCAL];
        for c in &self.contacts {
            let u = c.local(&self.trial);
            let du = c.local(&self.dir);
            v += c.cost(&u, eps, &self.barrier, Some((&mut g, &mut h)));
            for a in 0..c.nc {
                self.gfull[c.rows[a]] = g[a];
                d1 += g[a] * du[a];
                for b in 0..c.nc {
                    d2 += du[a] * h[a][b] * du[b];
                }
            }
        }
        for tn in &self.tendons {
            let (a, b, c) = tn.cost(self.trial[tn.row], &self.barrier);
            let dt = self.dir[tn.row];
            self.gfull[tn.row] = b;
            v += a;
            d1 += b * dt;
            d2 += c * dt * dt;
        }
        self.phi_at = Some((t, v));
        (v, d1, d2)
    }

    /// Cost (30), gradient Eᵀ∇V and, with `hessian`, the Hessian Eᵀ∇²V E (lower triangle) at
    /// `solution.fbar`. With `simd` the body is compiled for AVX2 (its sums stay separate
    /// products and additions: the same results as the plain build, in wider registers).
    pub(super) fn assemble(&mut self, hessian: bool) -> f64 {
        with_simd_when(
            self.simd,
            #[inline(always)]
            || self.assemble_impl(hessian),
        )
    }

    /// The body of [`TensionOptimizer::assemble`].
    #[inline(always)]
    fn assemble_impl(&mut self, hessian: bool) -> f64 {
        let e = self.layout.free;
        let eps = self.eps;
        let et = self.et.as_slice();
        let fbar = &self.solution.fbar;
        self.grad.fill(0.0);
        let terms = &mut self.terms;
        let term_rows = &mut self.term_rows;
        let mut r = 0;
        let mut total = 0.0;
        let mut g = [0.0; MAX_LOCAL];
        let mut hl = [[0.0; MAX_LOCAL]; MAX_LOCAL];
        for c in &self.contacts {
            let u = c.local(fbar);
            total += c.cost(&u, eps, &self.barrier, Some((&mut g, &mut hl)));
            let nc = c.nc;
            let rows: [&[f64]; MAX_LOCAL] =
                std::array::from_fn(|a| &et[c.rows[a] * e..(c.rows[a] + 1) * e]);
            for a in 0..nc {
                axpy::<Plain>(g[a], rows[a], &mut self.grad);
            }
            if !hessian {
                continue;
            }
            // Eᵀ H_loc E = Σ_b E[row_b, :]ᵀ (Σ_a H_loc[b][a] E[row_a, :]) (H_loc symmetric).
            for (hb, &row_b) in hl.iter().zip(&c.rows).take(nc) {
                let out = &mut terms[r * e..(r + 1) * e];
                out.fill(0.0);
                for (&s, row_a) in hb.iter().zip(&rows).take(nc) {
                    if s != 0.0 {
                        axpy::<Plain>(s, row_a, out);
                    }
                }
                term_rows[r] = row_b;
                r += 1;
            }
        }
        // Tendons: Σ_h E[row_h, :]ᵀ (ν''_h E[row_h, :]).
        for t in &self.tendons {
            let (v, d1, d2) = t.cost(fbar[t.row], &self.barrier);
            total += v;
            let row = &et[t.row * e..(t.row + 1) * e];
            axpy::<Plain>(d1, row, &mut self.grad);
            if hessian {
                for (c, x) in terms[r * e..(r + 1) * e].iter_mut().zip(row) {
                    *c = d2 * x;
                }
                term_rows[r] = t.row;
                r += 1;
            }
        }
        if hessian {
            let h = self.hess.as_mut_slice();
            gram_lower(h, e, et, &term_rows[..r], &terms[..r * e], self.simd);
        }
        total
    }

    /// Cholesky factor of H + λI into `chol` (lower triangle of `hess`), raising the Levenberg
    /// shift λ until the factorization succeeds.
    pub(super) fn factor(&mut self) {
        let e = self.layout.free;
        let h = self.hess.as_slice();
        let mut maxdiag: f64 = 0.0;
        for i in 0..e {
            maxdiag = maxdiag.max(h[i * e + i].abs());
        }
        let base = if maxdiag > 0.0 { maxdiag } else { 1.0 };
        let mut shift = self.settings.regularization * base;
        loop {
            let l = self.chol.as_mut_slice();
            let ok = if self.simd {
                with_simd(
                    #[inline(always)]
                    || cholesky_lower::<Fused>(h, l, e, shift),
                )
            } else {
                cholesky_lower::<Plain>(h, l, e, shift)
            };
            if ok {
                break;
            }
            shift = if shift == 0.0 {
                1e-14 * base
            } else {
                shift * 100.0
            };
        }
        self.factor_valid = true;
        self.solution.hessians += 1;
    }

    /// Δy = −(L Lᵀ)⁻¹ g with the factor in `chol`, into `step`.
    pub(super) fn back_solve(&mut self) {
        let e = self.layout.free;
        let l = self.chol.as_slice();
        for i in 0..e {
            self.step[i] = -self.grad[i];
        }
        let x = &mut self.step;
        if self.simd {
            with_simd(
                #[inline(always)]
                || cholesky_solve::<Fused>(l, e, x),
            );
        } else {
            cholesky_solve::<Plain>(l, e, x);
        }
    }
}
