//! A small builder over clarabel for the linear, quadratic and second-order-cone programs used
//! across the crate (feasibility LPs, tension distribution, geometry min-max, SOCP cross-checks).
//!
//! Clarabel solves `min ½xᵀPx + qᵀx  s.t.  Ax + s = b, s ∈ K`. Rows are collected per cone kind
//! (equalities, then `≤` inequalities, then second-order blocks) and assembled once in [`ConicProblem::solve`].

use crate::error::{Result, TendonError};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// Outcome of a solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConicStatus {
    /// Optimal (or almost optimal to clarabel's reduced tolerances).
    Optimal,
    /// The constraints have no common point.
    Infeasible,
    /// The objective is unbounded below.
    Unbounded,
}

/// A solution: status, primal `x`, objective value.
#[derive(Debug, Clone)]
pub struct ConicSolution {
    /// Status.
    pub status: ConicStatus,
    /// Primal point (meaningful when optimal).
    pub x: Vec<f64>,
    /// Objective value `½xᵀPx + qᵀx` (meaningful when optimal).
    pub objective: f64,
}

/// Builder of a conic program over `n` variables.
#[derive(Debug, Clone)]
pub struct ConicProblem {
    n: usize,
    q: Vec<f64>,
    /// Upper-triangular entries (row, col, value) of P.
    p: Vec<(usize, usize, f64)>,
    eq: Vec<(Vec<f64>, f64)>,
    le: Vec<(Vec<f64>, f64)>,
    /// Each block: rows (a_k, b_k) with s_k = b_k − a_k·x; (s_0, s_1..) in the second-order cone.
    soc: Vec<Vec<(Vec<f64>, f64)>>,
}

impl ConicProblem {
    /// A program over `n` variables with zero objective and no constraints.
    pub fn new(n: usize) -> Self {
        ConicProblem {
            n,
            q: vec![0.0; n],
            p: Vec::new(),
            eq: Vec::new(),
            le: Vec::new(),
            soc: Vec::new(),
        }
    }

    /// Number of variables.
    pub fn num_vars(&self) -> usize {
        self.n
    }

    /// Sets the linear objective `q`.
    pub fn minimize(&mut self, q: &[f64]) -> &mut Self {
        assert_eq!(q.len(), self.n, "objective length");
        self.q.copy_from_slice(q);
        self
    }

    /// Adds `value` to `P[i][j]` (and its symmetric entry) of the quadratic term ½xᵀPx.
    pub fn add_quadratic(&mut self, i: usize, j: usize, value: f64) -> &mut Self {
        let (r, c) = if i <= j { (i, j) } else { (j, i) };
        self.p.push((r, c, value));
        self
    }

    /// Adds `a·x = b`.
    pub fn eq(&mut self, a: &[f64], b: f64) -> &mut Self {
        assert_eq!(a.len(), self.n, "constraint length");
        self.eq.push((a.to_vec(), b));
        self
    }

    /// Adds `a·x ≤ b`.
    pub fn le(&mut self, a: &[f64], b: f64) -> &mut Self {
        assert_eq!(a.len(), self.n, "constraint length");
        self.le.push((a.to_vec(), b));
        self
    }

    /// Adds `a·x ≥ b`.
    pub fn ge(&mut self, a: &[f64], b: f64) -> &mut Self {
        let neg: Vec<f64> = a.iter().map(|v| -v).collect();
        self.le(&neg, -b)
    }

    /// Adds `lo ≤ x_i ≤ hi` (either bound may be infinite).
    pub fn bound(&mut self, i: usize, lo: f64, hi: f64) -> &mut Self {
        let mut e = vec![0.0; self.n];
        e[i] = 1.0;
        if lo.is_finite() {
            self.ge(&e, lo);
        }
        if hi.is_finite() {
            self.le(&e, hi);
        }
        self
    }

    /// Adds the second-order cone `‖(b_k − a_k·x)_{k≥1}‖ ≤ b_0 − a_0·x` over the given rows.
    pub fn soc(&mut self, rows: Vec<(Vec<f64>, f64)>) -> &mut Self {
        assert!(rows.len() >= 2, "second-order cone needs at least 2 rows");
        self.soc.push(rows);
        self
    }

    /// Solves with clarabel (quiet). Numerical failure is an error; infeasibility is a status.
    pub fn solve(&self) -> Result<ConicSolution> {
        let mut rows: Vec<&(Vec<f64>, f64)> = Vec::new();
        let mut cones = Vec::new();
        if !self.eq.is_empty() {
            rows.extend(self.eq.iter());
            cones.push(SupportedConeT::ZeroConeT(self.eq.len()));
        }
        if !self.le.is_empty() {
            rows.extend(self.le.iter());
            cones.push(SupportedConeT::NonnegativeConeT(self.le.len()));
        }
        for block in &self.soc {
            rows.extend(block.iter());
            cones.push(SupportedConeT::SecondOrderConeT(block.len()));
        }
        let a = dense_rows_to_csc(&rows, self.n);
        let b: Vec<f64> = rows.iter().map(|r| r.1).collect();
        let p = triplets_to_csc(&self.p, self.n);
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .build()
            .map_err(|e| TendonError::Solver(format!("clarabel settings: {e:?}")))?;
        let mut solver = DefaultSolver::new(&p, &self.q, &a, &b, &cones, settings)
            .map_err(|e| TendonError::Solver(format!("clarabel setup: {e:?}")))?;
        solver.solve();
        let sol = &solver.solution;
        let status = match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => ConicStatus::Optimal,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                ConicStatus::Infeasible
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                ConicStatus::Unbounded
            }
            other => return Err(TendonError::Solver(format!("clarabel status {other:?}"))),
        };
        Ok(ConicSolution {
            status,
            x: sol.x.clone(),
            objective: sol.obj_val,
        })
    }
}

fn dense_rows_to_csc(rows: &[&(Vec<f64>, f64)], n: usize) -> CscMatrix<f64> {
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    for col in 0..n {
        for (r, row) in rows.iter().enumerate() {
            let v = row.0[col];
            if v != 0.0 {
                rowval.push(r);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows.len(), n, colptr, rowval, nzval)
}

fn triplets_to_csc(triplets: &[(usize, usize, f64)], n: usize) -> CscMatrix<f64> {
    let mut dense = vec![0.0; n * n];
    for &(r, c, v) in triplets {
        dense[c * n + r] += v;
    }
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for c in 0..n {
        for r in 0..=c {
            let v = dense[c * n + r];
            if v != 0.0 {
                rowval.push(r);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(n, n, colptr, rowval, nzval)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_lp_and_qp() {
        // min x + y  s.t. x + 2y = 2, x, y ≥ 0  → (0, 1), objective 1.
        let mut lp = ConicProblem::new(2);
        lp.minimize(&[1.0, 1.0])
            .eq(&[1.0, 2.0], 2.0)
            .bound(0, 0.0, f64::INFINITY)
            .bound(1, 0.0, f64::INFINITY);
        let s = lp.solve().unwrap();
        assert_eq!(s.status, ConicStatus::Optimal);
        assert!((s.objective - 1.0).abs() < 1e-7);
        // min ½(x² + y²) s.t. x + y = 2 → (1, 1).
        let mut qp = ConicProblem::new(2);
        qp.add_quadratic(0, 0, 1.0)
            .add_quadratic(1, 1, 1.0)
            .eq(&[1.0, 1.0], 2.0);
        let s = qp.solve().unwrap();
        assert!((s.x[0] - 1.0).abs() < 1e-7 && (s.x[1] - 1.0).abs() < 1e-7);
        // x ≥ 1 and x ≤ 0 is infeasible.
        let mut bad = ConicProblem::new(1);
        bad.ge(&[1.0], 1.0).le(&[1.0], 0.0);
        assert_eq!(bad.solve().unwrap().status, ConicStatus::Infeasible);
        // max t s.t. ‖(x, y)‖ ≤ 1, t ≤ x + y → √2.
        let mut socp = ConicProblem::new(3);
        socp.minimize(&[0.0, 0.0, -1.0])
            .le(&[-1.0, -1.0, 1.0], 0.0)
            .soc(vec![
                (vec![0.0; 3], 1.0),
                (vec![-1.0, 0.0, 0.0], 0.0),
                (vec![0.0, -1.0, 0.0], 0.0),
            ]);
        let s = socp.solve().unwrap();
        assert!((s.objective + 2f64.sqrt()).abs() < 1e-6);
    }
}
