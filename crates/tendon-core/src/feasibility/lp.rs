//! LP paths of feasibility for general (real) structure matrices, via clarabel
//! ([`ConicProblem`]). Interior-point solutions sit about 1e-8 inside their bounds, so every
//! verdict compares with a tolerance ([`MARGIN_TOL`], [`crate::linalg::rank_tolerance`]).
//!
//! - Algorithm 2 (Lemma 4, eqs 24-25): `A` is feasible iff each of the 2n LPs `Aᵀf = ±e_i`,
//!   `f ≥ 0` has a solution ([`is_feasible_algorithm2`]).
//! - Lemma 3 (Lemmas 1-2, eqs 18, 20): feasible iff rank `A` = n and some `h > 0` (strictly) has
//!   `Aᵀh = 0`; one LP decides the second part, the **margin** ([`margin`]):
//!   `t* = max t  s.t.  Aᵀh = 0,  h_j ≥ t,  −1 ≤ h_j ≤ 1`.
//!   `t* ∈ [0, 1]` (h = 0, t = 0 is admissible); `t* > 0` iff a strictly positive null vector
//!   exists, and then `h/t*` balances every tendon at unit pretension or more with the largest
//!   internal force normalized to 1. It does not change when a joint column is rescaled, but it
//!   does when single tendons are.
//!
//! Scale-free verdicts: [`is_feasible_algorithm2`], [`is_feasible_lemma3`] and
//! [`numerical_rank`] decide on the equilibrated matrix `Â = D_r A D_c` ([`super::scaled`]), so
//! that rescaling joints or tendons by any positive factors changes nothing. The building
//! blocks ([`margin`], [`independent_joints`], [`reachable`], [`unreachable_unit_torque`],
//! [`lp_certificate`]) take the matrix as given; [`super::check`] hands them `Â`.

use super::scaled::{Scaled, unit_inf};
use crate::conic::{ConicProblem, ConicStatus};
use crate::error::{Result, TendonError};
use crate::linalg::{pseudo_inverse, rank_of_singular_values, rank_tolerance};
use crate::matrix::StructureMatrix;
use nalgebra::{DMatrix, DVector, Dyn, SVD};

/// A margin at or below this is treated as 0 (interior-point accuracy is about 1e-8; the margin
/// of a feasible normalized matrix with n ≤ 6 is at least 1/32, that of eq (34) with n = 6).
pub const MARGIN_TOL: f64 = 1e-6;

/// The optimum of the margin LP: `t*` and an optimal `h` (`‖h‖∞ ≤ 1`).
#[derive(Debug, Clone, PartialEq)]
pub struct Margin {
    /// `t* = max min_j h_j` over null vectors `Aᵀh = 0` with `‖h‖∞ ≤ 1`.
    pub margin: f64,
    /// An optimal `h` (one entry per tendon).
    pub null_vector: Vec<f64>,
}

/// Numerical rank of `A` (SVD of the equilibrated `Â`, the rule of [`mod@crate::linalg::rank`]).
pub fn numerical_rank(a: &StructureMatrix) -> usize {
    rank_as_given(&Scaled::new(a).hat)
}

/// Numerical rank of `A` itself (SVD, [`crate::linalg::rank_tolerance`]).
pub(crate) fn rank_as_given(a: &StructureMatrix) -> usize {
    let s = a.to_dmatrix().singular_values();
    rank_of_singular_values(a.m(), a.n(), s.as_slice())
}

/// The joints whose columns of `A` are linearly independent of the earlier kept ones (a
/// column-pivoted elimination of Aᵀx = τ): the equations `Aᵀx = τ` of the other joints are combinations of theirs.
pub fn independent_joints(a: &StructureMatrix) -> Vec<usize> {
    JointEquations::new(a).joints
}

/// The equations `Aᵀf = τ` of Algorithm 2, prepared once for many τ. An inconsistent system
/// (τ outside the range of Aᵀ, possible only when rank A < n) is decided by least squares:
/// handed to clarabel with dependent equality rows, such an LP can end at the iteration cap
/// instead of "infeasible". Consistent, the equations of the independent joints imply the
/// others, and only those go to the LP.
struct JointEquations {
    /// Aᵀ (n × m).
    at: DMatrix<f64>,
    /// Its SVD, for the least-squares range test.
    svd: SVD<f64, Dyn, Dyn>,
    /// [`crate::linalg::rank_tolerance`].
    tol: f64,
    /// Joints with independent columns of A (pivot-free Gram-Schmidt in joint order, twice
    /// orthogonalized, norms against `tol`).
    joints: Vec<usize>,
}

impl JointEquations {
    fn new(a: &StructureMatrix) -> Self {
        let at = a.to_dmatrix().transpose();
        let svd = at.clone().svd(true, true);
        let tol = rank_tolerance(a.m(), a.n(), svd.singular_values.max());
        let mut basis: Vec<DVector<f64>> = Vec::new();
        let mut joints = Vec::new();
        for (i, row) in at.row_iter().enumerate() {
            let mut v = row.transpose();
            for _ in 0..2 {
                for b in &basis {
                    v -= b * b.dot(&v);
                }
            }
            let norm = v.norm();
            if norm > tol {
                basis.push(v / norm);
                joints.push(i);
            }
        }
        JointEquations {
            at,
            svd,
            tol,
            joints,
        }
    }

    /// Whether `τ` lies in the range of Aᵀ (always when rank A = n; otherwise least squares,
    /// residual at most 1e-9 · max(1, ‖τ‖)).
    fn consistent(&self, tau: &[f64]) -> bool {
        if self.joints.len() == self.at.nrows() {
            return true;
        }
        let t = DVector::from_column_slice(tau);
        match self.svd.solve(&t, self.tol) {
            Ok(f) => (&self.at * f - &t).norm() <= 1e-9 * t.norm().max(1.0),
            Err(_) => false,
        }
    }

    /// Whether some `f ≥ 0` has `Aᵀf = τ` (one LP of Algorithm 2).
    fn reachable(&self, tau: &[f64]) -> Result<bool> {
        if !self.consistent(tau) {
            return Ok(false);
        }
        let m = self.at.ncols();
        let mut lp = ConicProblem::new(m);
        lp.minimize(&vec![1.0; m]);
        for &i in &self.joints {
            let row: Vec<f64> = self.at.row(i).iter().copied().collect();
            lp.eq(&row, tau[i]);
        }
        for j in 0..m {
            lp.bound(j, 0.0, f64::INFINITY);
        }
        Ok(lp.solve()?.status == ConicStatus::Optimal)
    }
}

/// Whether `Aᵀf = τ` has a solution `f ≥ 0` (one LP of Algorithm 2, eqs 24-25 with τ = ±e_i).
pub fn reachable(a: &StructureMatrix, tau: &[f64]) -> Result<bool> {
    if tau.len() != a.n() {
        return Err(TendonError::Dimension {
            what: "torque".into(),
            expected: a.n(),
            found: tau.len(),
        });
    }
    JointEquations::new(a).reachable(tau)
}

/// The first unit torque `±e_i` (as `(joint, sign)`) that no `f ≥ 0` produces, or `None` when
/// all 2n are reachable (Algorithm 2: then `A` is feasible by Lemma 4).
pub fn unreachable_unit_torque(a: &StructureMatrix) -> Result<Option<(usize, f64)>> {
    let equations = JointEquations::new(a);
    for i in 0..a.n() {
        for sign in [1.0, -1.0] {
            let mut tau = vec![0.0; a.n()];
            tau[i] = sign;
            if !equations.reachable(&tau)? {
                return Ok(Some((i, sign)));
            }
        }
    }
    Ok(None)
}

/// Feasibility by Algorithm 2 (Lemma 4): 2n LPs on the equilibrated `Â`.
pub fn is_feasible_algorithm2(a: &StructureMatrix) -> Result<bool> {
    unreachable_unit_torque(&Scaled::new(a).hat).map(|u| u.is_none())
}

/// The margin LP of Lemma 3 (see the module docs), solved exactly at a vertex: for m = n + 1
/// in closed form ([`margin_closed_form`]), otherwise by the dense simplex
/// ([`crate::lp::DenseLp`]); should the simplex fail numerically, by clarabel
/// ([`margin_clarabel`]), against which both are cross-checked in the tests.
pub fn margin(a: &StructureMatrix) -> Result<Margin> {
    if let Some(mg) = margin_closed_form(a) {
        return Ok(mg);
    }
    match margin_simplex(a) {
        Ok(Some(mg)) => Ok(mg),
        _ => margin_clarabel(a),
    }
}

/// The margin of an (n + 1) × n matrix of rank n in closed form: the null space of Aᵀ is the
/// line of the cofactor vector `h_k = (−1)^k det A₋ₖ` (A without row k; `Aᵀh = 0` by the
/// expansion of the determinant of `[A | a_i]`), so the LP's optimum is `h/‖h‖∞` with
/// `t* = min h / max h` when h has one strict sign (signed so), else `t* = 0` at `h = 0`.
/// `None` for other shapes or when the cofactors vanish (rank < n up to round-off).
pub fn margin_closed_form(a: &StructureMatrix) -> Option<Margin> {
    let (m, n) = (a.m(), a.n());
    if m != n + 1 {
        return None;
    }
    let h = crate::linalg::cofactor_null_vector_flat(a.as_slice(), n)?;
    margin_of_cofactors(&h)
}

/// [`margin_closed_form`] from the cofactor vector `h` of the matrix.
fn margin_of_cofactors(h: &[f64]) -> Option<Margin> {
    let (lead, low) = lead_and_low(h)?;
    Some(if low > 0.0 {
        Margin {
            margin: low,
            null_vector: h.iter().map(|x| x / lead).collect(),
        }
    } else {
        Margin {
            margin: 0.0,
            null_vector: vec![0.0; h.len()],
        }
    })
}

/// The entry of `h` of largest magnitude (the first such) and `min_j h_j / lead`; `None` when
/// `h` is empty or zero.
fn lead_and_low(h: &[f64]) -> Option<(f64, f64)> {
    let top = h.iter().fold(0.0f64, |t, x| t.max(x.abs()));
    let lead = h.iter().copied().find(|x| x.abs() == top)?;
    let low = h.iter().map(|x| x / lead).fold(f64::INFINITY, f64::min);
    Some((lead, low))
}

/// Rank and margin of `a` (the equilibrated `Â` of a verdict), with the cofactor vector when
/// it decided them: at m = n + 1 the cofactors give the margin ([`margin_closed_form`]) and,
/// when [`crate::linalg::cofactors_prove_full_rank`], rank n without the SVD (the rule's
/// answer, proven); otherwise rank by SVD ([`numerical_rank`]'s rule) and [`margin`] at full
/// rank (0 below it).
pub(crate) fn rank_and_margin(a: &StructureMatrix) -> Result<(usize, f64, Option<Vec<f64>>)> {
    let (m, n) = (a.m(), a.n());
    if m == n + 1
        && let Some(h) = crate::linalg::cofactor_null_vector_flat(a.as_slice(), n)
        && crate::linalg::cofactors_prove_full_rank(a.as_slice(), n, &h)
        && let Some((_, low)) = lead_and_low(&h)
    {
        // margin_of_cofactors' margin, without its null vector
        return Ok((n, if low > 0.0 { low } else { 0.0 }, Some(h)));
    }
    let rank = rank_as_given(a);
    let margin = if rank == n { margin(a)?.margin } else { 0.0 };
    Ok((rank, margin, None))
}

/// The margin LP by the dense simplex; `None` when it ends other than optimal (impossible in
/// exact arithmetic: h = 0, t = 0 is admissible and t ≤ 1).
fn margin_simplex(a: &StructureMatrix) -> Result<Option<Margin>> {
    use crate::lp::{DenseLp, LpStatus, Sense};
    let m = a.m();
    let mut lp = DenseLp::new(m + 1);
    let mut c = vec![0.0; m + 1];
    c[m] = 1.0;
    lp.maximize(&c);
    for i in independent_joints(a) {
        let mut row: Vec<f64> = (0..m).map(|j| a.get(j, i)).collect();
        row.push(0.0);
        lp.row(&row, Sense::Eq, 0.0);
    }
    for j in 0..m {
        let mut row = vec![0.0; m + 1];
        row[m] = 1.0;
        row[j] = -1.0;
        lp.row(&row, Sense::Le, 0.0);
        lp.bounds(j, -1.0, 1.0);
    }
    lp.bounds(m, 0.0, 1.0);
    let sol = lp.solve()?;
    if sol.status != LpStatus::Optimal {
        return Ok(None);
    }
    Ok(Some(Margin {
        margin: sol.x[m].max(0.0),
        null_vector: sol.x[..m].to_vec(),
    }))
}

/// The margin LP by clarabel's interior point (the reference of [`margin`]'s exact paths).
pub fn margin_clarabel(a: &StructureMatrix) -> Result<Margin> {
    let m = a.m();
    let mut lp = ConicProblem::new(m + 1);
    let mut q = vec![0.0; m + 1];
    q[m] = -1.0;
    lp.minimize(&q);
    for i in independent_joints(a) {
        let mut row: Vec<f64> = (0..m).map(|j| a.get(j, i)).collect();
        row.push(0.0);
        lp.eq(&row, 0.0);
    }
    for j in 0..m {
        let mut row = vec![0.0; m + 1];
        row[m] = 1.0;
        row[j] = -1.0;
        lp.le(&row, 0.0);
        lp.bound(j, -1.0, 1.0);
    }
    let sol = lp.solve()?;
    if sol.status != ConicStatus::Optimal {
        return Err(TendonError::Solver(format!(
            "margin LP ended {:?} although h = 0, t = 0 is admissible",
            sol.status
        )));
    }
    Ok(Margin {
        margin: sol.x[m].max(0.0),
        null_vector: sol.x[..m].to_vec(),
    })
}

/// Feasibility by the one-LP form of Lemma 3 on the equilibrated `Â`: rank `Â` = n and the
/// margin of `Â` > [`MARGIN_TOL`].
pub fn is_feasible_lemma3(a: &StructureMatrix) -> Result<bool> {
    lemma3_as_given(&Scaled::new(a).hat)
}

/// [`is_feasible_lemma3`] on `A` as given.
pub(crate) fn lemma3_as_given(a: &StructureMatrix) -> Result<bool> {
    Ok(rank_as_given(a) == a.n() && margin(a)?.margin > MARGIN_TOL)
}

/// A certificate of infeasibility for a real matrix: `c ≠ 0` with `A c ≥ 0` (up to solver
/// accuracy), scaled to `‖c‖∞ = 1`, or `None` when `A` is feasible. Rank-deficient `A`: the
/// right singular vector of the smallest singular value (`A c ≈ 0`). Full rank: the LP
/// `A c ≥ 0, Σ_j (A c)_j = 1` (bounded because `A` has full column rank; solvable iff infeasible).
pub fn lp_certificate(a: &StructureMatrix) -> Result<Option<Vec<f64>>> {
    let (m, n) = (a.m(), a.n());
    let dm = a.to_dmatrix();
    if rank_as_given(a) < n {
        let svd = dm.clone().svd(false, true);
        let v_t = svd.v_t.expect("requested V");
        let k = (0..svd.singular_values.len())
            .min_by(|&x, &y| svd.singular_values[x].total_cmp(&svd.singular_values[y]))
            .filter(|_| m >= n);
        // With m < n the null space is not spanned by the listed singular vectors; project a
        // unit vector off the row space instead.
        let c: Vec<f64> = match k {
            Some(k) => v_t.row(k).iter().copied().collect(),
            None => null_vector_short(&dm),
        };
        return Ok(Some(unit_inf(c.into_iter())));
    }
    let mut lp = ConicProblem::new(n);
    for j in 0..m {
        lp.ge(a.row(j), 0.0);
    }
    let sum: Vec<f64> = (0..n).map(|i| (0..m).map(|j| a.get(j, i)).sum()).collect();
    lp.eq(&sum, 1.0);
    let sol = lp.solve()?;
    Ok((sol.status == ConicStatus::Optimal).then(|| unit_inf(sol.x.into_iter())))
}

/// A unit null vector of a wide (m < n) matrix: the unit vector e_i with the largest residual
/// after projection onto the row space.
fn null_vector_short(dm: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    let n = dm.ncols();
    let pinv = pseudo_inverse(dm);
    let proj = &pinv * dm;
    let (best, _) = (0..n)
        .map(|i| (i, 1.0 - proj[(i, i)]))
        .fold((0, f64::MIN), |b, x| if x.1 > b.1 { x } else { b });
    (0..n)
        .map(|k| f64::from(u8::from(k == best)) - proj[(k, best)])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rank 3 of 4 with e_0 outside the range of Aᵀ: clarabel alone stopped at its iteration
    /// cap on this LP (matrix 50868 of the 100000-matrix cross-check).
    #[test]
    fn inconsistent_unit_torques_are_unreachable() {
        let e = [
            1, 1, 0, 0, 0, 0, 0, 0, 0, -1, 0, 1, 0, 1, -1, 1, -1, 0, 0, -1, 1, 0, 1, -1,
        ];
        let rows: Vec<Vec<f64>> = e
            .chunks(4)
            .map(|c| c.iter().map(|&v| f64::from(v)).collect())
            .collect();
        let a = StructureMatrix::from_rows(&rows).unwrap();
        assert_eq!(numerical_rank(&a), 3);
        assert_eq!(rank_as_given(&a), 3);
        assert_eq!(independent_joints(&a).len(), 3);
        assert!(!JointEquations::new(&a).consistent(&[1.0, 0.0, 0.0, 0.0]));
        assert!(!reachable(&a, &[1.0, 0.0, 0.0, 0.0]).unwrap());
        assert!(!is_feasible_algorithm2(&a).unwrap());
        assert!(!is_feasible_lemma3(&a).unwrap());
    }

    #[test]
    fn antagonistic_pair_and_single_tendon() {
        let pair = StructureMatrix::from_rows(&[vec![0.02], vec![-0.01]]).unwrap();
        assert!(is_feasible_algorithm2(&pair).unwrap());
        assert!(is_feasible_lemma3(&pair).unwrap());
        // h ∝ (1, 2) (0.02·1 = 0.01·2): max min h = 0.5 with ‖h‖∞ = 1.
        assert!((margin(&pair).unwrap().margin - 0.5).abs() < 1e-6);
        let single = StructureMatrix::from_rows(&[vec![-1.0]]).unwrap();
        assert_eq!(unreachable_unit_torque(&single).unwrap(), Some((0, 1.0)));
        let c = lp_certificate(&single).unwrap().unwrap();
        assert!(c[0] < 0.0);
    }
}
