//! The settings of the Newton iteration of [`super::TensionOptimizer`].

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
    /// Smoothing of the norms ‖f‖ and |m| of Table I (25) in the cost that the Newton steps
    /// minimize, relative to κ: they become √(‖f‖² + ε²) and √(m² + ε²) with ε = smoothing·κ
    /// (N, or N·m for |m|); default 0.1 (ε = 5 mN for κ = 0.05 N). A smoothed constraint
    /// exceeds the exact one by at most ε, the friction cone by α·ε + β·ε (β the torsion
    /// coefficient, m⁻¹), so the barrier keeps that much more distance from the cone's edge; a
    /// kink left sharp (ε → 0) at f = 0 or m = 0 slows Newton's method badly. The smoothing only
    /// steers the steps: the status, `max_sigma`, `sigma` and `violations` of the solution are
    /// taken on the exact constraints.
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
