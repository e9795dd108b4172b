//! [`TensionOptimizer`]: the weighted-barrier minimization (30)-(32) over the free parameters y of
//! f̄ = f̄_p + E y (24), (35), built once for a [`ProblemLayout`] and then solved repeatedly without
//! heap allocation (real-time use at the control rate of section V).
//!
//! The minimizer is a damped Newton method: the step of (32) with ζ chosen by Armijo
//! backtracking, a Cholesky factorization of the analytic Hessian (with a small Levenberg
//! shift when it is singular, e.g. for columns of E that move only unconstrained components),
//! and the Newton decrement as stopping test.
//!
//! A cold solve starts from a phase-1 point rather than y = 0: the weighted least-squares fit
//! of f̄_p + E y to a central point of every constraint's range (one e × e factorization, about
//! the price of one Newton step). From y = 0 the iteration first spends many steps in the steep
//! quadratic exterior branch of (28); from the central fit it needs about a third of the steps on
//! hand-sized instances (bench `tension`).

use super::barrier::Barrier;
use super::constraints::{Contact, MAX_LOCAL, Tendon};
use super::layout::{ConstraintKind, ConstraintRef, ProblemLayout};
use crate::error::{Result, TendonError};
use crate::kernels::{Fused, MulAdd, Plain, axpy, dot, simd_available, with_simd};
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
///
/// The one shape of a tension solution: the CLI's JSON (`tendon optimize --json`), the problem
/// report ([`super::problem::ProblemReport`] flattens it) and the Python dicts are this type
/// serialized, with f̄ under the key `solution`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TensionSolution {
    /// Status.
    pub status: Status,
    /// Newton steps taken.
    pub iterations: usize,
    /// Hessian evaluations and factorizations of the Newton iteration (≤ iterations + 1; a warm
    /// start may reuse the previous solve's factor and evaluate none). The one factorization of
    /// the cold start's least-squares fit is not counted.
    pub hessians: usize,
    /// Cost V(y) of (30) at the returned y.
    pub cost: f64,
    /// Largest constraint value σ/ν: negative when every constraint holds.
    pub max_sigma: f64,
    /// The free parameters y (length e).
    pub y: Vec<f64>,
    /// f̄ = f̄_p + E y = [f; t] (35), length s + r (forces N, moments N·m, tensions N); the key
    /// `solution` in JSON.
    #[serde(rename = "solution")]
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
///
/// In a control loop, call [`TensionOptimizer::solve`] (or [`TensionOptimizer::solve_wrench`])
/// with `warm_start = true`; when E is recomputed by an SVD (as [`crate::model::Model::analyze`]
/// does), its columns may flip or rotate between steps, so choose
/// [`WarmStartMode::Forces`], which restarts from the previous forces rather than the previous y.
/// A small [`Settings::max_iterations`] bounds the time per step; the status then says whether the
/// cap was hit.
///
/// ```
/// use nalgebra::DMatrix;
/// use tendon_core::tension::{ContactSpec, ProblemLayout, Settings, Status, TendonSpec, TensionOptimizer};
///
/// // f̄ = [f_z, t]: a normal force balanced by a tendon, f_z = 1 + y, t = 2 + y.
/// let contact = ContactSpec { index: vec![0], mu: 0.0, f_min: 0.5, f_max: Some(5.0), torsion: None, weights: None };
/// let tendon = TendonSpec { index: 1, t_min: 0.1, t_max: Some(10.0), weights: None };
/// let layout = ProblemLayout::new(2, 1, 0.05, vec![contact], vec![tendon]);
/// let mut opt = TensionOptimizer::new(&layout, Settings::default())?;
/// let basis = DMatrix::from_row_slice(2, 1, &[1.0, 1.0]);
/// let sol = opt.solve(&[1.0, 2.0], basis.as_view(), false)?;
/// assert_eq!(sol.status, Status::Converged);
/// assert!(sol.max_sigma < 0.0 && sol.fbar[0] > 0.5 && sol.fbar[0] < 5.0);
/// // Next control step: a slightly different particular solution, warm-started: a few cheap
/// // steps with the previous solve's Hessian factor, no new Hessian.
/// let sol = opt.solve(&[1.01, 2.0], basis.as_view(), true)?;
/// assert!(sol.iterations <= 4 && sol.hessians == 0);
/// # Ok::<(), tendon_core::TendonError>(())
/// ```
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
    /// ∇_f̄ V at the last point evaluated by `phi` (zero on unconstrained rows).
    gfull: Vec<f64>,
    /// (t, φ(t)) of the last `phi` evaluation.
    phi_at: Option<(f64, f64)>,
    /// The rank-one terms of the Hessian, H = Σ_r E[term_rows[r], :]ᵀ terms[r] (row r of
    /// `terms` at `terms[r*e..(r+1)*e]`): one per constrained component of f̄.
    terms: Vec<f64>,
    term_rows: Vec<usize>,
    /// Target f̄ of the cold start (a central point of every constraint's range, zero on
    /// unconstrained rows) and its least-squares weights (zero on unconstrained rows).
    center: Vec<f64>,
    center_w: Vec<f64>,
    has_previous: bool,
    /// The next warm start uses the y given by [`TensionOptimizer::set_warm_start`] as is.
    given_y: bool,
    /// `chol` holds the factor of a Hessian of the last solve.
    factor_valid: bool,
    /// AVX2 + FMA kernels for the Hessian assembly.
    simd: bool,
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
        let (center, center_w) = central_target(layout);
        let max_terms = n.max(
            layout.contacts.iter().map(|c| c.index.len()).sum::<usize>() + layout.tendons.len(),
        );
        Ok(TensionOptimizer {
            center,
            center_w,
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
            gfull: vec![0.0; n],
            phi_at: None,
            terms: vec![0.0; max_terms * e],
            term_rows: vec![0; max_terms],
            has_previous: false,
            given_y: false,
            factor_valid: false,
            simd: simd_available(),
            solution: TensionSolution {
                status: Status::IterationCap,
                iterations: 0,
                hessians: 0,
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
        self.factor_valid = false;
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
    /// iteration starts from the previous solution (see [`WarmStartMode`]); otherwise from the
    /// weighted least-squares fit of f̄_p + E y to a central point of the constraints (a phase-1
    /// point computed from this call's data only; see [`TensionOptimizer`]).
    /// Performs no heap allocation (except to build an error on bad input).
    pub fn solve(
        &mut self,
        particular: &[f64],
        basis: DMatrixView<'_, f64>,
        warm_start: bool,
    ) -> Result<&TensionSolution> {
        let (n, e) = (self.layout.dim, self.layout.free);
        check_len("rows of the basis E", n, basis.nrows())?;
        check_len("columns of the basis E", e, basis.ncols())?;
        let finite = self.load_basis(basis);
        self.solve_loaded(particular, finite, warm_start)
    }

    /// [`TensionOptimizer::solve`] with E given row by row: `basis_rows[i * e + j]` is entry
    /// (i, j) of E ((s + r) × e). The optimizer keeps E in this order, so the basis is copied
    /// as one block (a controller that builds E row by row saves the transposition).
    /// Performs no heap allocation (except to build an error on bad input).
    pub fn solve_rows(
        &mut self,
        particular: &[f64],
        basis_rows: &[f64],
        warm_start: bool,
    ) -> Result<&TensionSolution> {
        let (n, e) = (self.layout.dim, self.layout.free);
        check_len(
            "entries of the basis E (rows × columns)",
            n * e,
            basis_rows.len(),
        )?;
        self.et.as_mut_slice().copy_from_slice(basis_rows);
        self.solve_in_place(particular, warm_start)
    }

    /// The optimizer's own buffer for E row by row (entry (i, j) at `i * e + j`, (s + r) × e):
    /// a controller that builds E row by row writes it here and calls
    /// [`TensionOptimizer::solve_in_place`], saving the copy of [`TensionOptimizer::solve_rows`].
    pub fn basis_rows_mut(&mut self) -> &mut [f64] {
        self.et.as_mut_slice()
    }

    /// [`TensionOptimizer::solve_rows`] with E already written to
    /// [`TensionOptimizer::basis_rows_mut`]. Performs no heap allocation (except to build an
    /// error on bad input).
    pub fn solve_in_place(
        &mut self,
        particular: &[f64],
        warm_start: bool,
    ) -> Result<&TensionSolution> {
        let finite = all_finite(self.et.as_slice());
        self.solve_loaded(particular, finite, warm_start)
    }

    /// The solve once E is in `et` (`finite`: whether all its entries are).
    fn solve_loaded(
        &mut self,
        particular: &[f64],
        finite: bool,
        warm_start: bool,
    ) -> Result<&TensionSolution> {
        check_len("particular solution f̄_p", self.layout.dim, particular.len())?;
        if let Some(i) = particular.iter().position(|v| !v.is_finite()) {
            return Err(TendonError::InvalidArgument(format!(
                "particular solution entry {i} is not finite ({})",
                particular[i]
            )));
        }
        if !finite {
            return Err(TendonError::InvalidArgument(
                "the basis E has a non-finite entry".into(),
            ));
        }
        self.particular.copy_from_slice(particular);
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
        self.load_basis(distribution.basis.as_view());
        self.run(warm_start);
        Ok(&self.solution)
    }

    /// Copies E into `et` (Eᵀ) and tells whether every entry is finite: one pass over columns
    /// (nalgebra's strided element iterator and `tr_copy_from` cost several cycles per entry,
    /// a fifth of a warm solve).
    fn load_basis(&mut self, basis: DMatrixView<'_, f64>) -> bool {
        let (n, e) = (self.layout.dim, self.layout.free);
        let et = self.et.as_mut_slice();
        let mut finite = true;
        for j in 0..e {
            let col = basis.column(j);
            for i in 0..n {
                let v = col[i];
                finite &= v.is_finite();
                et[i * e + j] = v;
            }
        }
        finite
    }

    fn run(&mut self, warm_start: bool) {
        let warm = warm_start && self.has_previous;
        if !warm {
            self.cold_start();
        } else if self.settings.warm_start_mode == WarmStartMode::Forces && !self.given_y {
            self.project_previous_forces();
        }
        // The previous solve's Hessian factor is a good first model when only f̄_p (and E,
        // continuously) changed: reuse it for a warm start by parameters.
        let reuse = warm && self.factor_valid;
        self.given_y = false;
        self.run_newton(reuse);
        self.has_previous = true;
    }

    /// The cold-start y: the weighted least-squares fit of f̄_p + E y to a central point of every
    /// constraint's range, y = (EᵀWE)⁻¹ EᵀW (c − f̄_p) (uses the Hessian buffers as scratch).
    fn cold_start(&mut self) {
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
        self.factor();
        self.back_solve();
        for a in 0..e {
            self.solution.y[a] = self.step[a];
        }
        // The factor now holds EᵀE, not a Hessian.
        self.factor_valid = false;
    }

    fn run_newton(&mut self, reuse: bool) {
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
    fn refresh(&mut self) -> (f64, f64) {
        let cost = self.assemble(true);
        self.factor();
        self.back_solve();
        (cost, -dot::<Plain>(&self.grad, &self.step))
    }

    /// grad = Eᵀ gfull.
    fn gradient_from_full(&mut self) {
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
    fn small(&self, decrement: f64, cost: f64) -> bool {
        0.5 * decrement <= self.settings.tolerance * cost.max(1e-300)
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

    /// φ(t), φ'(t), φ''(t) with φ(t) = V(f̄ + t·dir); writes the point to `trial`, ∇_f̄ V there
    /// to `gfull` and (t, φ(t)) to `phi_at`.
    fn phi(&mut self, t: f64) -> (f64, f64, f64) {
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
    /// `solution.fbar`.
    fn assemble(&mut self, hessian: bool) -> f64 {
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
    fn factor(&mut self) {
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
    fn back_solve(&mut self) {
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
fn central_target(layout: &ProblemLayout) -> (Vec<f64>, Vec<f64>) {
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

/// Whether every entry is finite. Not `Iterator::all` (it stops early, so it does not
/// vectorize; it cost a third of a warm solve on E).
fn all_finite(v: &[f64]) -> bool {
    v.iter().fold(true, |a, x| a & x.is_finite())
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

/// Cholesky factor L of `a + shift·I`, reading the lower triangle of the column-major `a`
/// (`a[j*n + i]` = A[i][j], i ≥ j) and writing L row-major (`l[i*n + k]` = L[i][k], k ≤ i) so
/// that every inner product runs over contiguous memory. Column by column (Cholesky–Crout):
/// the entries below a diagonal are independent of each other, so their inner products overlap
/// in the pipeline instead of forming one chain as a row-by-row order would. False when the
/// matrix is not numerically positive definite.
#[inline(always)]
fn cholesky_lower<M: MulAdd>(a: &[f64], l: &mut [f64], n: usize, shift: f64) -> bool {
    for j in 0..n {
        let rj = &l[j * n..j * n + j];
        let s = a[j * n + j] - dot::<M>(rj, rj) + shift;
        if !(s > 0.0 && s.is_finite()) {
            return false;
        }
        let d = s.sqrt();
        l[j * n + j] = d;
        for i in j + 1..n {
            let (top, bottom) = l.split_at_mut(i * n);
            let s = a[j * n + i] - dot::<M>(&bottom[..j], &top[j * n..j * n + j]);
            bottom[j] = s / d;
        }
    }
    true
}

/// Solves L Lᵀ x = b in place (`x` holds b on entry): L z = b forward, Lᵀ x = z backward; L
/// row-major as written by [`cholesky_lower`], `l[i*n + k]` = L[i][k].
#[inline(always)]
fn cholesky_solve<M: MulAdd>(l: &[f64], n: usize, x: &mut [f64]) {
    for i in 0..n {
        let s = x[i] - dot::<M>(&l[i * n..i * n + i], &x[..i]);
        x[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let xi = x[i] / l[i * n + i];
        x[i] = xi;
        for (z, lik) in x[..i].iter_mut().zip(&l[i * n..i * n + i]) {
            *z = M::mul_add(-lik, xi, *z);
        }
    }
}

/// `H = Σ_r E[rows[r], :]ᵀ terms[r]` (row r of `terms` at `terms[r*e..(r+1)*e]`), written to
/// the lower triangle of the column-major `h` (`h[j*e + i]` = H[i][j], i ≥ j; a few entries
/// just above the diagonal are written too, the rest of the upper triangle is left as is). A
/// small product Aᵀ B: each tile of up to 16 entries of a column of H is accumulated in
/// registers over all terms and stored once. With `simd` (AVX2 and FMA detected at
/// construction) the same code is compiled for those instructions.
fn gram_lower(h: &mut [f64], e: usize, et: &[f64], rows: &[usize], terms: &[f64], simd: bool) {
    if simd {
        with_simd(
            #[inline(always)]
            || gram_lower_impl::<Fused>(h, e, et, rows, terms),
        );
    } else {
        gram_lower_impl::<Plain>(h, e, et, rows, terms);
    }
}

/// `out = base + E v` (or `E v` without `base`), E given as `et` = Eᵀ (row i of E at
/// `et[i*e..(i+1)*e]`); the `simd` path as in [`gram_lower`].
fn mul_e(et: &[f64], e: usize, v: &[f64], base: Option<&[f64]>, out: &mut [f64], simd: bool) {
    /// Four rows at a time: per chunk of four columns, one register of partial sums per row
    /// (the loop over the rows of a single dot product vectorizes poorly).
    #[inline(always)]
    fn kernel<M: MulAdd>(et: &[f64], e: usize, v: &[f64], base: Option<&[f64]>, out: &mut [f64]) {
        let n = out.len();
        let whole = e & !3;
        let mut i = 0;
        while i + 4 <= n {
            let rows: [&[f64]; 4] = std::array::from_fn(|r| &et[(i + r) * e..(i + r + 1) * e]);
            let mut acc = [[0.0; 4]; 4];
            for c in (0..whole).step_by(4) {
                let vc: &[f64; 4] = v[c..c + 4].try_into().unwrap();
                for (a, row) in acc.iter_mut().zip(&rows) {
                    let x: &[f64; 4] = row[c..c + 4].try_into().unwrap();
                    for k in 0..4 {
                        a[k] = M::mul_add(x[k], vc[k], a[k]);
                    }
                }
            }
            for (r, (a, row)) in acc.iter().zip(&rows).enumerate() {
                let mut x = (a[0] + a[1]) + (a[2] + a[3]);
                for c in whole..e {
                    x = M::mul_add(row[c], v[c], x);
                }
                out[i + r] = base.map_or(x, |b| b[i + r] + x);
            }
            i += 4;
        }
        for (r, o) in out.iter_mut().enumerate().skip(i) {
            let x = dot::<M>(&et[r * e..(r + 1) * e], v);
            *o = base.map_or(x, |b| b[r] + x);
        }
    }
    if simd {
        with_simd(
            #[inline(always)]
            || kernel::<Fused>(et, e, v, base, out),
        );
    } else {
        kernel::<Plain>(et, e, v, base, out);
    }
}

/// `out = Eᵀ g` (rows with g_i = 0 skipped), E given as `et` as in [`mul_e`].
fn mul_et(et: &[f64], e: usize, g: &[f64], out: &mut [f64], simd: bool) {
    #[inline(always)]
    fn kernel<M: MulAdd>(et: &[f64], e: usize, g: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for (i, &gi) in g.iter().enumerate() {
            if gi != 0.0 {
                axpy::<M>(gi, &et[i * e..(i + 1) * e], out);
            }
        }
    }
    if simd {
        with_simd(
            #[inline(always)]
            || kernel::<Fused>(et, e, g, out),
        );
    } else {
        kernel::<Plain>(et, e, g, out);
    }
}

/// Rows per register tile of [`gram_lower`].
const TILE: usize = 16;

#[inline(always)]
fn gram_lower_impl<M: MulAdd>(h: &mut [f64], e: usize, et: &[f64], rows: &[usize], terms: &[f64]) {
    for j in 0..e {
        // From the row j rounded down to a multiple of four: whole vectors from an aligned
        // start (the Cholesky reads only i ≥ j).
        let mut c0 = j & !3;
        while c0 < e {
            let len = (e - c0).min(TILE);
            match len {
                16 => gram_tile::<16, M>(h, e, et, rows, terms, j, c0),
                12 => gram_tile::<12, M>(h, e, et, rows, terms, j, c0),
                8 => gram_tile::<8, M>(h, e, et, rows, terms, j, c0),
                4 => gram_tile::<4, M>(h, e, et, rows, terms, j, c0),
                _ => {
                    for i in c0..e {
                        let mut acc = 0.0;
                        for (r, &row) in rows.iter().enumerate() {
                            acc = M::mul_add(et[row * e + i], terms[r * e + j], acc);
                        }
                        h[j * e + i] = acc;
                    }
                }
            }
            c0 += len;
        }
    }
}

/// Entries c0..c0+L of column j of H (see [`gram_lower`]).
#[inline(always)]
fn gram_tile<const L: usize, M: MulAdd>(
    h: &mut [f64],
    e: usize,
    et: &[f64],
    rows: &[usize],
    terms: &[f64],
    j: usize,
    c0: usize,
) {
    let mut acc = [0.0; L];
    for (r, &row) in rows.iter().enumerate() {
        let b = terms[r * e + j];
        let a: &[f64; L] = et[row * e + c0..row * e + c0 + L].try_into().unwrap();
        for k in 0..L {
            acc[k] = M::mul_add(a[k], b, acc[k]);
        }
    }
    h[j * e + c0..j * e + c0 + L].copy_from_slice(&acc);
}

#[cfg(test)]
#[path = "optimizer_tests.rs"]
mod tests;
