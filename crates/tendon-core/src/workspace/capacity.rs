//! The linear programs of a pose: which joint directions tendon forces `f ≥ 0` can drive
//! (Algorithm 2, eqs 24-25), and with force bounds `f_min ≤ f ≤ f_max` the torque capacity of each
//! joint direction and the reachability of required torques (the wrench-feasible set of a pose:
//! `τ = Aᵀf` over the box of forces). Solved by the dense simplex ([`crate::lp::DenseLp`]);
//! the `*_clarabel` functions solve the same programs with clarabel ([`crate::conic`]), the
//! reference of the tests and of `benches/workspace.rs`.
//!
//! Capacity of joint j in direction s = ±1: `max t  s.t.  Aᵀf = s·t·e_j,  f_min ≤ f ≤ f_max,
//! t ≥ 0` (every other joint torque zero); 0 when no such `t ≥ 0` exists, `+∞` when unbounded
//! (an infinite `f_max`). The programs are scaled before the solve (forces by the largest
//! finite bound, each joint's equation by its largest coefficient), and the results mapped back.

use super::batch::ForceBounds;
use crate::conic::{ConicProblem, ConicStatus};
use crate::error::Result;
use crate::lp::{DenseLp, LpStatus, Sense};
use crate::matrix::StructureMatrix;

/// The joint directions `(joint, sign)` that no `f ≥ 0` drives: `Aᵀf = ±e_i` infeasible
/// (Algorithm 2). `a` should be equilibrated (the verdict's `Â`; scale does not change the
/// answer, the conditioning of the LPs it does). In closed form for m = n + 1 of rank n
/// ([`blocked_closed_form`]), else 2n LPs by the dense simplex.
pub fn blocked_directions(a: &StructureMatrix) -> Result<Vec<(usize, i8)>> {
    blocked_directions_except(a, None)
}

/// [`blocked_directions`], not solving the LPs of the directions `driven` marks as driven
/// (per joint `[+, −]`, e.g. from capacities clearly above 0 with `f_min = 0`, whose forces,
/// scaled down, drive them).
pub fn blocked_directions_except(
    a: &StructureMatrix,
    driven: Option<&[[bool; 2]]>,
) -> Result<Vec<(usize, i8)>> {
    if let Some(out) = blocked_closed_form(a) {
        return Ok(out);
    }
    let (m, n) = (a.m(), a.n());
    // the joint equations' rows (columns of A), once for the 2n programs
    let rows: Vec<Vec<f64>> = (0..n)
        .map(|k| (0..m).map(|j| a.get(j, k)).collect())
        .collect();
    let mut out = Vec::new();
    for i in 0..n {
        for sign in [1i8, -1] {
            if driven.is_some_and(|d| d[i][usize::from(sign < 0)]) {
                continue;
            }
            let mut lp = DenseLp::new(m);
            for (k, row) in rows.iter().enumerate() {
                let rhs = if k == i { f64::from(sign) } else { 0.0 };
                lp.row(row, Sense::Eq, rhs);
            }
            if lp.solve()?.status == LpStatus::Infeasible {
                out.push((i, sign));
            }
        }
    }
    Ok(out)
}

/// [`blocked_directions`] of an (n + 1) × n matrix of rank n without an LP: the solutions of
/// `Aᵀf = s·e_i` are the line `f = s·f⁰ + λh`, h the cofactor null vector of Aᵀ
/// ([`crate::linalg::cofactor_null_vector`], scaled to `‖h‖∞ = 1`) and f⁰ the solution with
/// `f⁰_k = 0` at the largest `|h_k|` (A without row k is invertible). The direction is driven
/// iff some λ makes every `s·f⁰_j + λh_j ≥ 0`: an interval of λ. Entries `|h_j| ≤`
/// [`crate::feasibility::lp::MARGIN_TOL`] count as zero, as the verdict's margin does. `None`
/// for other shapes or when the cofactors vanish.
pub fn blocked_closed_form(a: &StructureMatrix) -> Option<Vec<(usize, i8)>> {
    let (m, n) = (a.m(), a.n());
    if m != n + 1 {
        return None;
    }
    let h = crate::linalg::cofactor_null_vector_flat(a.as_slice(), n)?;
    blocked_of_cofactors(a, &h)
}

/// [`blocked_closed_form`] given the cofactor vector `h` of `a`
/// ([`crate::linalg::cofactor_null_vector_flat`]), as a verdict of `a` found it.
pub fn blocked_of_cofactors(a: &StructureMatrix, h: &[f64]) -> Option<Vec<(usize, i8)>> {
    use crate::feasibility::lp::MARGIN_TOL;
    use crate::linalg::{MAX_COFACTOR_JOINTS, unit_solutions};
    let (m, n) = (a.m(), a.n());
    if m != n + 1 || h.len() != m || n > MAX_COFACTOR_JOINTS {
        return None;
    }
    let top = h.iter().fold(0.0f64, |t, x| t.max(x.abs()));
    let k = h.iter().position(|x| x.abs() == top)?;
    // h scaled to ‖h‖∞ = 1, once for the 2n directions
    let mut unit_h = [0.0f64; MAX_COFACTOR_JOINTS + 1];
    for (u, x) in unit_h.iter_mut().zip(h) {
        *u = x / top;
    }
    let h = &unit_h[..m];
    let mut unit = [0.0f64; MAX_COFACTOR_JOINTS * (MAX_COFACTOR_JOINTS + 1)];
    let unit = &mut unit[..n * m];
    if !unit_solutions(a.as_slice(), n, k, unit) {
        return None;
    }
    let mut out = Vec::new();
    for (i, f0) in unit.chunks_exact(m).enumerate() {
        let size = f0.iter().fold(0.0f64, |t, x| t.max(x.abs()));
        let tol = 1e-9 * size.max(f64::MIN_POSITIVE);
        for sign in [1i8, -1] {
            let s = f64::from(sign);
            let (mut lo, mut hi, mut driven) = (f64::NEG_INFINITY, f64::INFINITY, true);
            for (f, &hj) in f0.iter().zip(h) {
                let c = s * f;
                if hj.abs() <= MARGIN_TOL {
                    driven &= c >= -tol;
                } else if hj > 0.0 {
                    lo = lo.max(-c / hj);
                } else {
                    hi = hi.min(-c / hj);
                }
            }
            if !driven || lo > hi + tol {
                out.push((i, sign));
            }
        }
    }
    Some(out)
}

/// A bounded program in scaled units: `f = force · f'` (force the largest finite bound), joint
/// equation i divided by `joint[i]`, so that its coefficients and bounds are of order 1.
struct Program {
    /// Per joint the torque unit (N·m).
    joint: Vec<f64>,
    /// Row i: joint i's equation `Σ_j a_ji f'_j · force / joint[i]` (m coefficients).
    rows: Vec<Vec<f64>>,
    /// Per tendon the bounds of `f'`.
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Program {
    fn new(a: &StructureMatrix, b: &ForceBounds) -> Program {
        let (m, n) = (a.m(), a.n());
        let force = b
            .f_max
            .iter()
            .chain(&b.f_min)
            .filter(|x| x.is_finite())
            .fold(0.0f64, |s, &x| s.max(x));
        let force = if force > 0.0 { force } else { 1.0 };
        let joint: Vec<f64> = (0..n)
            .map(|i| {
                let top = (0..m).fold(0.0f64, |s, j| s.max(a.get(j, i).abs())) * force;
                if top > 0.0 { top } else { 1.0 }
            })
            .collect();
        let rows = (0..n)
            .map(|i| (0..m).map(|j| a.get(j, i) * force / joint[i]).collect())
            .collect();
        Program {
            joint,
            rows,
            lo: b.f_min.iter().map(|x| x / force).collect(),
            hi: b.f_max.iter().map(|x| x / force).collect(),
        }
    }

    /// Row i with `extra` more coefficients: `t` at the first of them when `t` is given.
    fn row(&self, i: usize, extra: usize, t: Option<f64>) -> Vec<f64> {
        let mut row = self.rows[i].clone();
        row.resize(row.len() + extra, 0.0);
        if let Some(t) = t {
            row[self.rows[i].len()] = t;
        }
        row
    }

    /// The dense simplex over `f'` plus `extra` variables, the tendons' bounds set.
    fn simplex(&self, extra: usize) -> DenseLp {
        let m = self.lo.len();
        let mut lp = DenseLp::new(m + extra);
        for j in 0..m {
            lp.bounds(j, self.lo[j], self.hi[j]);
        }
        lp
    }

    /// The tendons' bounds on a clarabel program (after its equations, as the reference always
    /// posed them).
    fn bound_conic(&self, lp: &mut ConicProblem) {
        for j in 0..self.lo.len() {
            lp.bound(j, self.lo[j], self.hi[j]);
        }
    }
}

/// Per joint `[capacity in +, capacity in −]` (N·m, both ≥ 0; see the module docs).
pub fn capacities(a: &StructureMatrix, b: &ForceBounds) -> Result<Vec<[f64; 2]>> {
    let (m, n) = (a.m(), a.n());
    let s = Program::new(a, b);
    let mut c = vec![0.0; m + 1];
    c[m] = 1.0;
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut pair = [0.0; 2];
        for (slot, sign) in [(0usize, 1.0), (1, -1.0)] {
            let mut lp = s.simplex(1);
            for k in 0..n {
                lp.row(&s.row(k, 1, (k == i).then_some(-sign)), Sense::Eq, 0.0);
            }
            lp.maximize(&c);
            let sol = lp.solve()?;
            pair[slot] = match sol.status {
                LpStatus::Optimal => sol.x[m].max(0.0) * s.joint[i],
                LpStatus::Infeasible => 0.0,
                LpStatus::Unbounded => f64::INFINITY,
            };
        }
        out.push(pair);
    }
    Ok(out)
}

/// Whether `τ = Aᵀf` for some `f_min ≤ f ≤ f_max` (`tau`: n joint torques, N·m).
pub fn reachable_bounded(a: &StructureMatrix, b: &ForceBounds, tau: &[f64]) -> Result<bool> {
    let s = Program::new(a, b);
    let mut lp = s.simplex(0);
    for (i, row) in s.rows.iter().enumerate() {
        lp.row(row, Sense::Eq, tau[i] / s.joint[i]);
    }
    Ok(lp.solve()?.status == LpStatus::Optimal)
}

/// [`capacities`] by clarabel (the reference).
pub fn capacities_clarabel(a: &StructureMatrix, b: &ForceBounds) -> Result<Vec<[f64; 2]>> {
    let (m, n) = (a.m(), a.n());
    let s = Program::new(a, b);
    let mut q = vec![0.0; m + 1];
    q[m] = -1.0;
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut pair = [0.0; 2];
        for (slot, sign) in [(0usize, 1.0), (1, -1.0)] {
            let mut lp = ConicProblem::new(m + 1);
            lp.minimize(&q);
            for k in 0..n {
                lp.eq(&s.row(k, 1, (k == i).then_some(-sign)), 0.0);
            }
            s.bound_conic(&mut lp);
            lp.bound(m, 0.0, f64::INFINITY);
            let sol = lp.solve()?;
            pair[slot] = match sol.status {
                ConicStatus::Optimal => sol.x[m].max(0.0) * s.joint[i],
                ConicStatus::Infeasible => 0.0,
                ConicStatus::Unbounded => f64::INFINITY,
            };
        }
        out.push(pair);
    }
    Ok(out)
}

/// [`reachable_bounded`] by clarabel (the reference).
pub fn reachable_bounded_clarabel(
    a: &StructureMatrix,
    b: &ForceBounds,
    tau: &[f64],
) -> Result<bool> {
    let s = Program::new(a, b);
    let mut lp = ConicProblem::new(a.m());
    for (i, row) in s.rows.iter().enumerate() {
        lp.eq(row, tau[i] / s.joint[i]);
    }
    s.bound_conic(&mut lp);
    Ok(lp.solve()?.status == ConicStatus::Optimal)
}
