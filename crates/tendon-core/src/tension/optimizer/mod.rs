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
//!
//! The pieces: [`settings`] (the iteration's settings), [`solution`] (the result, with status and
//! violations taken on the exact constraints of Tables I/II), `start` (cold and warm starting
//! points), `newton` (the damped Newton iteration and its line search) and `dense` (the small
//! dense kernels it runs on).

mod dense;
mod newton;
pub mod settings;
pub mod solution;
mod start;

pub use settings::{Settings, WarmStartMode};
pub use solution::{Status, TensionSolution, Violation};

use super::barrier::Barrier;
use super::constraints::{Contact, Tendon};
use super::layout::{ConstraintRef, ProblemLayout};
use crate::error::{Result, TendonError};
use crate::linalg::kernels::simd_available;
use crate::model::ForceDistribution;
use nalgebra::{DMatrix, DMatrixView};
use start::central_target;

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
                refinements: 0,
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
        self.solution.refinements = 0;
        if self.solution.status == Status::Infeasible && self.settings.refinements > 0 {
            self.refine();
        }
        self.has_previous = true;
    }

    /// The refinement rounds of [`Settings::refinements`]: κ and ε divided by 4 per round,
    /// Newton's method restarted from the point reached, until no exact constraint is violated.
    /// The cost is then reported with the layout's κ and ε again. No heap allocation.
    fn refine(&mut self) {
        let (barrier, eps) = (self.barrier, self.eps);
        let (mut iterations, mut hessians) = (self.solution.iterations, self.solution.hessians);
        let mut kappa = self.layout.kappa;
        for round in 1..=self.settings.refinements {
            kappa *= 0.25;
            self.barrier = Barrier::new(kappa);
            self.eps = self.settings.smoothing * kappa;
            self.run_newton(false);
            iterations += self.solution.iterations;
            hessians += self.solution.hessians;
            self.solution.refinements = round;
            if self.solution.status != Status::Infeasible {
                break;
            }
        }
        (self.barrier, self.eps) = (barrier, eps);
        // The factor in `chol` belongs to the last round's barrier: not a model for a warm start.
        self.factor_valid = false;
        self.solution.cost = self.assemble(false);
        self.solution.iterations = iterations;
        self.solution.hessians = hessians;
    }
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

#[cfg(test)]
mod tests;
