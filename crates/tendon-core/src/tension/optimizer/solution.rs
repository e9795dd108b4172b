//! The result of a solve of [`TensionOptimizer`]: status, constraint values and violations.
//!
//! Every figure of the result is taken on the exact constraints of Tables I and II at the
//! returned point: ‖f‖ and |m| as they are, without the smoothing ε = smoothing·κ that steers
//! the Newton steps ([`super::Settings::smoothing`]). The smoothed constraints exceed the exact
//! ones by at most ε (α·ε + β·ε for the friction cone of a soft finger), so a problem is not
//! reported infeasible because of the smoothing.

use super::TensionOptimizer;
use crate::tension::layout::{ConstraintKind, ConstraintRef};
use serde::{Deserialize, Serialize};

/// Outcome of a solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The minimizer y* of (31) was found and satisfies every exact constraint (25)-(26) (the
    /// minimizer for the layout's κ, or for a smaller κ of [`super::Settings::refinements`]).
    Converged,
    /// The iteration cap was reached first; `violations` lists the constraints violated at the
    /// returned y (possibly none).
    IterationCap,
    /// The minimizer was found but violates exact constraints (listed in `violations`), also after
    /// the refinement rounds: no y satisfies them all, or only with a margin too thin for the
    /// last round's barrier to reach.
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
/// contact/tendon, and its exact value σ > 0 (newtons).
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
/// report (`tension::problem::ProblemReport` flattens it) and the Python dicts are this type
/// serialized, with f̄ under the key `solution`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TensionSolution {
    /// Status.
    pub status: Status,
    /// Newton steps taken (over every refinement round).
    pub iterations: usize,
    /// Hessian evaluations and factorizations of the Newton iteration (≤ iterations + 1; a warm
    /// start may reuse the previous solve's factor and evaluate none). The one factorization of
    /// the cold start's least-squares fit is not counted.
    pub hessians: usize,
    /// Cost V(y) of (30) at the returned y (with the layout's κ and smoothing).
    pub cost: f64,
    /// Refinement rounds run ([`super::Settings::refinements`]; 0 when the first minimizer
    /// satisfied every exact constraint).
    pub refinements: usize,
    /// Largest exact constraint value σ/ν of Tables I/II at the returned point (N): negative
    /// when every constraint holds, and then minus the margin by which they all hold.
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
    /// Every exact constraint value, in the order of [`TensionOptimizer::constraints`] (N).
    pub sigma: Vec<f64>,
    /// The violated exact constraints (σ > 0).
    pub violations: Vec<Violation>,
}

impl TensionOptimizer {
    /// Fills the solution at `solution.fbar`: tensions, τ, the exact constraint values (no
    /// smoothing), violations, max σ and the status.
    pub(super) fn finish(&mut self, cost: f64, iterations: usize, converged: bool) {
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
            let cnt = c.sigmas(&u, 0.0, &mut buf);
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
