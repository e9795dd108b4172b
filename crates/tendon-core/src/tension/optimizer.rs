//! [`TensionOptimizer`]: the weighted-barrier minimization (30)-(32) over the free parameters y of
//! f̄ = f̄_p + E y (24), (35), built once for a [`ProblemLayout`] and then solved repeatedly without
//! heap allocation (real-time use at the control rate of section V).
//!
//! The minimizer is a damped Newton method: the step of (32) with ζ chosen by Armijo
//! backtracking, a Cholesky factorization of the analytic Hessian (with a small Levenberg
//! shift when it is singular, e.g. for columns of E that move only unconstrained components),
//! and the Newton decrement as stopping test.

use super::barrier::Barrier;
use super::constraints::{Contact, MAX_LOCAL, Tendon};
use super::layout::{ConstraintKind, ConstraintRef, ProblemLayout};
use crate::error::{Result, TendonError};
use crate::model::ForceDistribution;
use nalgebra::{DMatrix, DMatrixView};
use serde::{Deserialize, Serialize};

/// How a warm start picks the first y.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WarmStartMode {
    /// Reuse the previous y as is (exact when E is the same or varies continuously).
    Parameters,
    /// Project the previous f̄ onto the new affine set: y = argmin ‖f̄_p + E y − f̄_prev‖. Use this
    /// when E is recomputed in a way that may rotate or flip its columns (e.g. by an SVD).
    Forces,
}

/// Settings of the Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    /// Iteration cap (Newton steps per solve); real-time callers use a small one.
    pub max_iterations: usize,
    /// Stop when half the squared Newton decrement, λ²/2 = −gᵀΔy/2, is at most
    /// `tolerance · max(V, 1e-300)` (relative to the cost).
    pub tolerance: f64,
    /// Smoothing of the norms ‖f‖, |m| in (25), relative to κ: ε = smoothing·κ (N, or N·m for
    /// |m|). Conservative: a smoothed constraint exceeds the exact one by at most ε (β·ε for the
    /// torsion term). A kink left sharp (ε → 0) at m = 0 slows Newton's method badly.
    pub smoothing: f64,
    /// Armijo constant of the backtracking line search.
    pub armijo: f64,
    /// Relative Levenberg shift added to the Hessian diagonal (times its largest diagonal entry).
    pub regularization: f64,
    /// What a warm start reuses.
    pub warm_start_mode: WarmStartMode,
    /// Longest step (multiple of the Newton step) the line search extrapolates to.
    pub max_step: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_iterations: 100,
            tolerance: 1e-12,
            smoothing: 0.1,
            armijo: 1e-4,
            regularization: 1e-13,
            warm_start_mode: WarmStartMode::Parameters,
            max_step: 16.0,
        }
    }
}

/// Outcome of a solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The minimizer y* of (31) was found and satisfies every constraint (25)-(26).
    Converged,
    /// The iteration cap was reached first; `violations` lists the constraints violated at the
    /// returned y (possibly none).
    IterationCap,
    /// The minimizer was found but violates constraints (listed in `violations`): no y satisfies
    /// them all, or only with a margin too thin for the barrier to reach.
    Infeasible,
}

impl Status {
    /// The snake_case name used in JSON output.
    pub fn name(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::IterationCap => "iteration_cap",
            Status::Infeasible => "infeasible",
        }
    }
}

/// A violated constraint: which one (index into [`TensionOptimizer::constraints`]), its kind and
/// contact/tendon, and its value σ > 0 (newtons).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Violation {
    /// Position in the constraint list.
    pub constraint: usize,
    /// Kind and 0-based contact or tendon.
    #[serde(flatten)]
    pub which: ConstraintRef,
    /// Value of σ or ν (positive).
    pub sigma: f64,
}

/// The result of a solve; every vector is preallocated by [`TensionOptimizer::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct TensionSolution {
    /// Status.
    pub status: Status,
    /// Newton steps taken.
    pub iterations: usize,
    /// Cost V(y) of (30) at the returned y.
    pub cost: f64,
    /// Largest constraint value σ/ν: negative when every constraint holds.
    pub max_sigma: f64,
    /// The free parameters y (length e).
    pub y: Vec<f64>,
    /// f̄ = f̄_p + E y = [f; t] (35), length s + r (forces N, moments N·m, tensions N).
    pub fbar: Vec<f64>,
    /// Tendon tensions t, in the layout's tendon order (N).
    pub tensions: Vec<f64>,
    /// Actuator forces τ = Γ t (36), (5) (N).
    pub tau: Vec<f64>,
    /// Every constraint value, in the order of [`TensionOptimizer::constraints`] (N).
    pub sigma: Vec<f64>,
    /// The violated constraints (σ > 0).
    pub violations: Vec<Violation>,
}

/// The dynamic tension optimizer of section IV: built once for a layout, solved at every
/// control step with a new particular solution f̄_p and a new basis E of equal dimensions.
#[derive(Debug, Clone)]
pub struct TensionOptimizer {
    layout: ProblemLayout,
    settings: Settings,
    barrier: Barrier,
    /// Smoothing ε of the norms (N).
    eps: f64,
    contacts: Vec<Contact>,
    tendons: Vec<Tendon>,
    constraints: Vec<ConstraintRef>,
    gamma: Option<DMatrix<f64>>,
    /// Eᵀ (e × n, column-major: column i is row i of E, contiguous).
    et: DMatrix<f64>,
    particular: Vec<f64>,
    grad: Vec<f64>,
    hess: DMatrix<f64>,
    chol: DMatrix<f64>,
    step: Vec<f64>,
    dir: Vec<f64>,
    trial: Vec<f64>,
    tmp: DMatrix<f64>,
    has_previous: bool,
    /// The next warm start uses the y given by [`TensionOptimizer::set_warm_start`] as is.
    given_y: bool,
    solution: TensionSolution,
}

impl TensionOptimizer {
    /// Validates the layout and preallocates every buffer for dimension `layout.dim` (s + r) and
    /// `layout.free` (e).
    pub fn new(layout: &ProblemLayout, settings: Settings) -> Result<Self> {
        layout.validate()?;
        if !(settings.smoothing.is_finite() && settings.smoothing > 0.0) {
            return Err(TendonError::InvalidArgument(format!(
                "smoothing must be positive, got {}",
                settings.smoothing
            )));
        }
        if !(settings.tolerance.is_finite() && settings.tolerance > 0.0) {
            return Err(TendonError::InvalidArgument(format!(
                "tolerance must be positive, got {}",
                settings.tolerance
            )));
        }
        let (n, e) = (layout.dim, layout.free);
        let gamma = layout
            .gamma
            .as_ref()
            .map(|rows| DMatrix::from_fn(rows.len(), layout.tendons.len(), |i, j| rows[i][j]));
        let constraints = layout.constraints();
        let m = constraints.len();
        Ok(TensionOptimizer {
            settings,
            barrier: Barrier::new(layout.kappa),
            eps: settings.smoothing * layout.kappa,
            contacts: layout
                .contacts
                .iter()
                .map(|c| Contact::new(c, &layout.weights))
                .collect(),
            tendons: layout
                .tendons
                .iter()
                .map(|t| Tendon::new(t, &layout.weights))
                .collect(),
            constraints,
            gamma,
            et: DMatrix::zeros(e, n),
            particular: vec![0.0; n],
            grad: vec![0.0; e],
            hess: DMatrix::zeros(e, e),
            chol: DMatrix::zeros(e, e),
            step: vec![0.0; e],
            dir: vec![0.0; n],
            trial: vec![0.0; n],
            tmp: DMatrix::zeros(e, MAX_LOCAL),
            has_previous: false,
            given_y: false,
            solution: TensionSolution {
                status: Status::IterationCap,
                iterations: 0,
                cost: f64::NAN,
                max_sigma: f64::NAN,
                y: vec![0.0; e],
                fbar: vec![0.0; n],
                tensions: vec![0.0; layout.tendons.len()],
                tau: vec![0.0; layout.motors()],
                sigma: vec![0.0; m],
                violations: Vec::with_capacity(m),
            },
            layout: layout.clone(),
        })
    }

    /// The layout.
    pub fn layout(&self) -> &ProblemLayout {
        &self.layout
    }

    /// The settings.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Every constraint, in the order of [`TensionSolution::sigma`].
    pub fn constraints(&self) -> &[ConstraintRef] {
        &self.constraints
    }

    /// The last solution.
    pub fn solution(&self) -> &TensionSolution {
        &self.solution
    }

    /// Forgets the previous solution (the next warm start is cold).
    pub fn reset(&mut self) {
        self.has_previous = false;
    }

    /// Sets the y a warm start will begin from (e.g. restored from a log). Length e.
    pub fn set_warm_start(&mut self, y: &[f64]) -> Result<()> {
        check_len("warm-start y", self.layout.free, y.len())?;
        self.solution.y.copy_from_slice(y);
        self.has_previous = true;
        self.given_y = true;
        Ok(())
    }

    /// Minimizes V(y) of (30) for f̄ = f̄_p + E y. `particular` is f̄_p (length s + r, e.g.
    /// Ḡ_K̄^R F^B of (21)); `basis` is E ((s + r) × e, any strides). With `warm_start` the
    /// iteration starts from the previous solution (see [`WarmStartMode`]); otherwise from y = 0.
    /// Performs no heap allocation (except to build an error on bad input).
    pub fn solve(
        &mut self,
        particular: &[f64],
        basis: DMatrixView<'_, f64>,
        warm_start: bool,
    ) -> Result<&TensionSolution> {
        let (n, e) = (self.layout.dim, self.layout.free);
        check_len("particular solution f̄_p", n, particular.len())?;
        check_len("rows of the basis E", n, basis.nrows())?;
        check_len("columns of the basis E", e, basis.ncols())?;
        if let Some(i) = particular.iter().position(|v| !v.is_finite()) {
            return Err(TendonError::InvalidArgument(format!(
                "particular solution entry {i} is not finite ({})",
                particular[i]
            )));
        }
        if basis.iter().any(|v| !v.is_finite()) {
            return Err(TendonError::InvalidArgument(
                "the basis E has a non-finite entry".into(),
            ));
        }
        self.particular.copy_from_slice(particular);
        self.et.tr_copy_from(&basis);
        self.run(warm_start);
        Ok(&self.solution)
    }

    /// [`TensionOptimizer::solve`] for the wrench F^B (6n) of a model configuration:
    /// f̄_p = Ḡ_K̄^R F^B (21) and E from `distribution` (whose dimensions must match the layout).
    /// Performs no heap allocation.
    pub fn solve_wrench(
        &mut self,
        distribution: &ForceDistribution,
        wrench: &[f64],
        warm_start: bool,
    ) -> Result<&TensionSolution> {
        let (n, e) = (self.layout.dim, self.layout.free);
        check_len("rows of Ḡ_K̄^R", n, distribution.right_inverse.nrows())?;
        check_len("columns of the basis E", e, distribution.basis.ncols())?;
        check_len("rows of the basis E", n, distribution.basis.nrows())?;
        if let Some(i) = wrench.iter().position(|v| !v.is_finite()) {
            return Err(TendonError::InvalidArgument(format!(
                "wrench entry {i} is not finite ({})",
                wrench[i]
            )));
        }
        distribution.particular_into(wrench, &mut self.particular)?;
        self.et.tr_copy_from(&distribution.basis);
        self.run(warm_start);
        Ok(&self.solution)
    }

    fn run(&mut self, warm_start: bool) {
        let warm = warm_start && self.has_previous;
        if !warm {
            self.solution.y.fill(0.0);
        } else if self.settings.warm_start_mode == WarmStartMode::Forces && !self.given_y {
            self.project_previous_forces();
        }
        self.given_y = false;
        self.run_newton();
        self.has_previous = true;
    }

    /// y = (EᵀE)⁻¹ Eᵀ (f̄_prev − f̄_p): the parameters of the point of the new affine set nearest to
    /// the previous forces (uses the Hessian buffers as scratch).
    fn project_previous_forces(&mut self) {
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
        self.factor_and_step();
        for a in 0..e {
            self.solution.y[a] = self.step[a];
        }
    }

    fn run_newton(&mut self) {
        let (n, e) = (self.layout.dim, self.layout.free);
        {
            let y = &self.solution.y;
            let et = self.et.as_slice();
            for i in 0..n {
                self.solution.fbar[i] = self.particular[i] + dot(&et[i * e..(i + 1) * e], y);
            }
        }
        let mut converged = false;
        let mut iterations = 0;
        let mut cost = self.assemble();
        while iterations < self.settings.max_iterations {
            if e == 0 {
                converged = true;
                break;
            }
            self.factor_and_step();
            let decrement = -dot(&self.grad, &self.step);
            if !(decrement.is_finite())
                || 0.5 * decrement <= self.settings.tolerance * cost.max(1e-300)
            {
                converged = true;
                break;
            }
            let et = self.et.as_slice();
            for i in 0..n {
                self.dir[i] = dot(&et[i * e..(i + 1) * e], &self.step);
            }
            // The damping ζ of (32): t minimizes φ(t) = V(y + tΔy) along the Newton direction.
            let Some(t) = self.line_search(cost, decrement) else {
                // No decrease representable in floating point: y is a minimizer to precision.
                converged = true;
                break;
            };
            for a in 0..e {
                self.solution.y[a] += t * self.step[a];
            }
            self.solution.fbar.copy_from_slice(&self.trial);
            iterations += 1;
            cost = self.assemble();
        }
        self.finish(cost, iterations, converged);
    }

    /// Step length along `dir` (= EΔy): a safeguarded 1-D Newton iteration on the convex
    /// φ(t) = V(f̄ + t·dir) over [0, max_step], stopped when |φ'(t)| ≤ ¼|φ'(0)| and φ(t) meets the
    /// Armijo condition; falls back to halving. The 1/(2σ²) branch makes the plain Newton step
    /// short when a constraint is far from its opposite ones (a lone constraint moves a third of
    /// its distance), which this search lengthens. Leaves f̄ + t·dir in `trial`; `None` when no
    /// decrease is found.
    fn line_search(&mut self, cost: f64, decrement: f64) -> Option<f64> {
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

    /// φ(t), φ'(t), φ''(t) with φ(t) = V(f̄ + t·dir); writes the point to `trial`.
    fn phi(&mut self, t: f64) -> (f64, f64, f64) {
        let n = self.layout.dim;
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
                d1 += g[a] * du[a];
                for b in 0..c.nc {
                    d2 += du[a] * h[a][b] * du[b];
                }
            }
        }
        for tn in &self.tendons {
            let (a, b, c) = tn.cost(self.trial[tn.row], &self.barrier);
            let dt = self.dir[tn.row];
            v += a;
            d1 += b * dt;
            d2 += c * dt * dt;
        }
        (v, d1, d2)
    }

    /// Cost (30), gradient Eᵀ∇V and Hessian Eᵀ∇²V E (lower triangle) at `solution.fbar`.
    fn assemble(&mut self) -> f64 {
        let e = self.layout.free;
        let eps = self.eps;
        let et = self.et.as_slice();
        let fbar = &self.solution.fbar;
        self.grad.fill(0.0);
        let h = self.hess.as_mut_slice();
        h.fill(0.0);
        let tmp = self.tmp.as_mut_slice();
        let mut total = 0.0;
        let mut g = [0.0; MAX_LOCAL];
        let mut hl = [[0.0; MAX_LOCAL]; MAX_LOCAL];
        for c in &self.contacts {
            let u = c.local(fbar);
            total += c.cost(&u, eps, &self.barrier, Some((&mut g, &mut hl)));
            let nc = c.nc;
            // tmp[:, b] = Σ_a H_loc[a][b] E[row_a, :]ᵀ
            for b in 0..nc {
                let col = &mut tmp[b * e..(b + 1) * e];
                col.fill(0.0);
                for a in 0..nc {
                    let s = hl[a][b];
                    if s != 0.0 {
                        axpy(s, &et[c.rows[a] * e..(c.rows[a] + 1) * e], col);
                    }
                }
            }
            for a in 0..nc {
                let row = &et[c.rows[a] * e..(c.rows[a] + 1) * e];
                axpy(g[a], row, &mut self.grad);
                let col = &tmp[a * e..(a + 1) * e];
                // H[i][j] += E[row_a, i] tmp[j, a], lower triangle j ≤ i (column-major h[j*e + i]).
                for j in 0..e {
                    let tj = col[j];
                    if tj == 0.0 {
                        continue;
                    }
                    let hcol = &mut h[j * e..(j + 1) * e];
                    for i in j..e {
                        hcol[i] += row[i] * tj;
                    }
                }
            }
        }
        for t in &self.tendons {
            let (v, d1, d2) = t.cost(fbar[t.row], &self.barrier);
            total += v;
            let row = &et[t.row * e..(t.row + 1) * e];
            axpy(d1, row, &mut self.grad);
            for j in 0..e {
                let s = d2 * row[j];
                if s == 0.0 {
                    continue;
                }
                let hcol = &mut h[j * e..(j + 1) * e];
                for i in j..e {
                    hcol[i] += row[i] * s;
                }
            }
        }
        total
    }

    /// Solves (H + λI) Δy = −g by Cholesky on the lower triangle of `hess`, raising λ until the
    /// factorization succeeds. Writes Δy to `step`.
    fn factor_and_step(&mut self) {
        let e = self.layout.free;
        let h = self.hess.as_slice();
        let mut maxdiag: f64 = 0.0;
        for i in 0..e {
            maxdiag = maxdiag.max(h[i * e + i].abs());
        }
        let base = if maxdiag > 0.0 { maxdiag } else { 1.0 };
        let mut shift = self.settings.regularization * base;
        loop {
            if cholesky_lower(h, self.chol.as_mut_slice(), e, shift) {
                break;
            }
            shift = if shift == 0.0 {
                1e-14 * base
            } else {
                shift * 100.0
            };
        }
        let l = self.chol.as_slice();
        for i in 0..e {
            self.step[i] = -self.grad[i];
        }
        // L z = −g (forward), Lᵀ Δy = z (backward); L column-major, l[j*e + i] = L[i][j].
        for i in 0..e {
            let mut s = self.step[i];
            for j in 0..i {
                s -= l[j * e + i] * self.step[j];
            }
            self.step[i] = s / l[i * e + i];
        }
        for i in (0..e).rev() {
            let mut s = self.step[i];
            for j in i + 1..e {
                s -= l[i * e + j] * self.step[j];
            }
            self.step[i] = s / l[i * e + i];
        }
    }

    fn finish(&mut self, cost: f64, iterations: usize, converged: bool) {
        let eps = self.eps;
        let sol = &mut self.solution;
        sol.violations.clear();
        let mut k = 0;
        let mut max_sigma = f64::NEG_INFINITY;
        let mut buf = [(ConstraintKind::MinNormal, 0.0); 3];
        let mut record = |sol: &mut TensionSolution,
                          cnt: usize,
                          buf: &[(ConstraintKind, f64); 3],
                          item: usize| {
            for &(kind, s) in &buf[..cnt] {
                sol.sigma[k] = s;
                max_sigma = max_sigma.max(s);
                if s > 0.0 {
                    sol.violations.push(Violation {
                        constraint: k,
                        which: ConstraintRef { kind, item },
                        sigma: s,
                    });
                }
                k += 1;
            }
        };
        for (item, c) in self.contacts.iter().enumerate() {
            let u = c.local(&sol.fbar);
            let cnt = c.sigmas(&u, eps, &mut buf);
            record(sol, cnt, &buf, item);
        }
        for (item, t) in self.tendons.iter().enumerate() {
            let x = sol.fbar[t.row];
            sol.tensions[item] = x;
            let cnt = t.nus(x, &mut buf);
            record(sol, cnt, &buf, item);
        }
        match &self.gamma {
            Some(g) => {
                for (q, out) in sol.tau.iter_mut().enumerate() {
                    *out = (0..sol.tensions.len())
                        .map(|j| g[(q, j)] * sol.tensions[j])
                        .sum();
                }
            }
            None => sol.tau.copy_from_slice(&sol.tensions),
        }
        sol.cost = cost;
        sol.iterations = iterations;
        sol.max_sigma = if k == 0 { f64::NEG_INFINITY } else { max_sigma };
        sol.status = if !converged {
            Status::IterationCap
        } else if sol.violations.is_empty() {
            Status::Converged
        } else {
            Status::Infeasible
        };
    }
}

fn check_len(what: &str, expected: usize, found: usize) -> Result<()> {
    if expected == found {
        Ok(())
    } else {
        Err(TendonError::Dimension {
            what: what.to_string(),
            expected,
            found,
        })
    }
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[inline]
fn axpy(s: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += s * xi;
    }
}

/// Cholesky factor L (lower, column-major, `l[j*n + i] = L[i][j]`) of `a + shift·I`, reading the
/// lower triangle of `a`. False when the matrix is not numerically positive definite.
fn cholesky_lower(a: &[f64], l: &mut [f64], n: usize, shift: f64) -> bool {
    for j in 0..n {
        let mut d = a[j * n + j] + shift;
        for k in 0..j {
            let v = l[k * n + j];
            d -= v * v;
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        l[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[j * n + i];
            for k in 0..j {
                s -= l[k * n + i] * l[k * n + j];
            }
            l[j * n + i] = s / d;
        }
    }
    true
}

#[cfg(test)]
#[path = "optimizer_tests.rs"]
mod tests;
