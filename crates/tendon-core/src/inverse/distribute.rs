//! The inverse torque task (Ludvig eq 15): tendon forces `f` with `Aᵀf = τ`,
//! `f_min ≤ f (≤ f_max)`, minimizing the sum (eq 42, LP), the maximum (eq 43, LP) or the
//! 2-norm (QP). Closed forms (eqs 47-50, 52-58) are used where they apply; every solve goes
//! through [`ConicProblem`] otherwise.

use super::closed::{PseudoTorque, SymmetricPairs};
use crate::conic::{ConicProblem, ConicStatus};
use crate::error::{Result, TendonError};
use crate::matrix::StructureMatrix;
use serde::Serialize;

/// Optimality criterion of the inverse torque task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    /// Min-sum, an energy criterion (eq 42).
    Sum,
    /// Min-max, a motor-mass criterion (eq 43).
    Max,
    /// Minimum Euclidean norm (QP).
    Norm,
}

impl Criterion {
    /// Parses `sum`, `max` or `norm`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "sum" => Ok(Criterion::Sum),
            "max" => Ok(Criterion::Max),
            "norm" => Ok(Criterion::Norm),
            other => Err(TendonError::InvalidArgument(format!(
                "unknown criterion '{other}' (expected sum, max or norm)"
            ))),
        }
    }

    /// The criterion's value at `f`: sum, maximum or 2-norm.
    pub fn value(self, f: &[f64]) -> f64 {
        match self {
            Criterion::Sum => f.iter().sum(),
            Criterion::Max => f.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            Criterion::Norm => f.iter().map(|v| v * v).sum::<f64>().sqrt(),
        }
    }
}

/// How the distribution was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Symmetrical tendon pairs, eqs 47-50.
    SymmetricPairs,
    /// Pseudo torque of an n×(n+1) structure, eqs 52-58.
    PseudoTorque,
    /// Linear program (clarabel).
    Lp,
    /// Quadratic program (clarabel).
    Qp,
}

impl Method {
    /// The snake_case name used in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Method::SymmetricPairs => "symmetric_pairs",
            Method::PseudoTorque => "pseudo_torque",
            Method::Lp => "lp",
            Method::Qp => "qp",
        }
    }
}

/// Options of [`distribute`]: criterion and force bounds (N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// What to minimize.
    pub criterion: Criterion,
    /// Lower bound on every tendon force (pretension), N.
    pub f_min: f64,
    /// Optional upper bound on every tendon force, N.
    pub f_max: Option<f64>,
    /// Skip the closed forms and always solve the LP/QP (for cross-checks).
    pub solver_only: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            criterion: Criterion::Sum,
            f_min: 0.0,
            f_max: None,
            solver_only: false,
        }
    }
}

/// A tension distribution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Distribution {
    /// Tendon forces f (N), one per row of A.
    pub forces: Vec<f64>,
    /// The criterion minimized.
    pub criterion: Criterion,
    /// The criterion's value at `forces` (sum, max or 2-norm).
    pub objective: f64,
    /// How it was computed.
    pub method: Method,
}

/// Solves the inverse torque task for `tau` (N·m, one per joint).
///
/// Closed forms are used when they are exact: n×(n+1) structures (pseudo torque, eqs 52-58)
/// and symmetrical pairs (eqs 47-50) give the componentwise least forces, optimal for every
/// criterion (for the norm only when `f_min ≥ 0`). An impossible request is
/// [`TendonError::Infeasible`] naming the joint or the bound that cannot be met.
pub fn distribute(a: &StructureMatrix, tau: &[f64], opts: &Options) -> Result<Distribution> {
    check_request(a, tau, opts)?;
    let closed_ok = !opts.solver_only && (opts.criterion != Criterion::Norm || opts.f_min >= 0.0);
    if let Some((forces, method)) = closed_ok.then(|| closed_form(a, tau, opts.f_min)).flatten() {
        if let Some(f_max) = opts.f_max {
            check_upper(&forces, f_max)?;
        }
        return Ok(Distribution {
            objective: opts.criterion.value(&forces),
            forces,
            criterion: opts.criterion,
            method,
        });
    }
    solve_program(a, tau, opts)
}

fn check_request(a: &StructureMatrix, tau: &[f64], opts: &Options) -> Result<()> {
    if tau.len() != a.n() {
        return Err(TendonError::Dimension {
            what: "torque vector (one entry per joint)".into(),
            expected: a.n(),
            found: tau.len(),
        });
    }
    if let Some(i) = tau.iter().position(|t| !t.is_finite()) {
        return Err(TendonError::InvalidArgument(format!(
            "torque of joint {} is {} (not finite)",
            i + 1,
            tau[i]
        )));
    }
    if !opts.f_min.is_finite() {
        return Err(TendonError::InvalidArgument(format!(
            "f_min = {} is not finite",
            opts.f_min
        )));
    }
    if let Some(f_max) = opts.f_max
        && (f_max.is_nan() || f_max < opts.f_min)
    {
        return Err(TendonError::Infeasible(format!(
            "f_max = {f_max} is below f_min = {}",
            opts.f_min
        )));
    }
    Ok(())
}

/// The componentwise least solution when a closed form applies.
fn closed_form(a: &StructureMatrix, tau: &[f64], f_min: f64) -> Option<(Vec<f64>, Method)> {
    if a.m() == a.n() + 1 {
        let pt = PseudoTorque::new(a).ok()?;
        let mut f = vec![0.0; a.m()];
        pt.solve_into(tau, f_min, &mut f);
        return Some((f, Method::PseudoTorque));
    }
    SymmetricPairs::detect(a).map(|s| (s.solve(tau, f_min), Method::SymmetricPairs))
}

/// The least-forces solution is componentwise minimal, so any entry above `f_max` is final.
fn check_upper(forces: &[f64], f_max: f64) -> Result<()> {
    match forces.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)) {
        Some((j, &f)) if f > f_max * (1.0 + 1e-9) + 1e-9 => Err(TendonError::Infeasible(format!(
            "f_max = {f_max} cannot be met: tendon {} needs at least {f:.6} (least forces, eq 58)",
            j + 1
        ))),
        _ => Ok(()),
    }
}

/// LP (sum, max) or QP (norm) over clarabel.
fn solve_program(a: &StructureMatrix, tau: &[f64], opts: &Options) -> Result<Distribution> {
    let sol = build_program(a, tau, opts.criterion, opts.f_min, opts.f_max).solve()?;
    match sol.status {
        ConicStatus::Optimal => {
            let forces = sol.x[..a.m()].to_vec();
            Ok(Distribution {
                objective: opts.criterion.value(&forces),
                forces,
                criterion: opts.criterion,
                method: if opts.criterion == Criterion::Norm {
                    Method::Qp
                } else {
                    Method::Lp
                },
            })
        }
        ConicStatus::Infeasible => Err(explain_infeasible(a, tau, opts)),
        ConicStatus::Unbounded => Err(TendonError::Solver(
            "the tension program is unbounded (unexpected with a lower bound)".into(),
        )),
    }
}

/// Variables: f (m), plus t for the min-max criterion.
fn build_program(
    a: &StructureMatrix,
    tau: &[f64],
    criterion: Criterion,
    f_min: f64,
    f_max: Option<f64>,
) -> ConicProblem {
    let (m, n) = (a.m(), a.n());
    let vars = if criterion == Criterion::Max {
        m + 1
    } else {
        m
    };
    let mut p = ConicProblem::new(vars);
    let mut q = vec![0.0; vars];
    match criterion {
        Criterion::Sum => q[..m].fill(1.0),
        Criterion::Max => q[m] = 1.0,
        Criterion::Norm => {
            for j in 0..m {
                p.add_quadratic(j, j, 1.0);
            }
        }
    }
    p.minimize(&q);
    for (i, &t) in tau.iter().enumerate().take(n) {
        let mut row = vec![0.0; vars];
        for (j, r) in row.iter_mut().enumerate().take(m) {
            *r = a.get(j, i);
        }
        p.eq(&row, t);
    }
    for j in 0..m {
        p.bound(j, f_min, f_max.unwrap_or(f64::INFINITY));
        if criterion == Criterion::Max {
            let mut row = vec![0.0; vars];
            row[j] = 1.0;
            row[m] = -1.0;
            p.le(&row, 0.0);
        }
    }
    p
}

/// Names what makes the request impossible: the upper bound (with the least achievable
/// maximum), or a joint that cannot be driven in the requested direction (Lemma 4).
fn explain_infeasible(a: &StructureMatrix, tau: &[f64], opts: &Options) -> TendonError {
    if let Some(f_max) = opts.f_max {
        let relaxed = build_program(a, tau, Criterion::Max, opts.f_min, None).solve();
        if let Ok(s) = relaxed
            && s.status == ConicStatus::Optimal
        {
            return TendonError::Infeasible(format!(
                "f_max = {f_max} cannot be met: the least possible maximal tension for this torque is {:.6}",
                s.objective
            ));
        }
    }
    let n = a.n();
    let mut dirs: Vec<(usize, f64)> = (0..n).flat_map(|i| [(i, 1.0), (i, -1.0)]).collect();
    // Joints whose requested torque has the failing sign first.
    dirs.sort_by_key(|&(i, s)| if tau[i] * s > 0.0 { 0 } else { 1 });
    for (i, s) in dirs {
        let mut e = vec![0.0; n];
        e[i] = s;
        let probe = build_program(a, &e, Criterion::Sum, 0.0, None).solve();
        if matches!(probe, Ok(ref p) if p.status == ConicStatus::Infeasible) {
            return TendonError::Infeasible(format!(
                "joint {} cannot be driven in the {} direction with tendon forces ≥ 0 (Lemma 4), so τ = {:?} is not reachable",
                i + 1,
                if s > 0.0 { "positive" } else { "negative" },
                tau
            ));
        }
    }
    TendonError::Infeasible(format!(
        "no tendon forces ≥ f_min = {} produce τ = {tau:?}",
        opts.f_min
    ))
}
