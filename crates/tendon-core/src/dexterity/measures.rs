//! Local unilateral dexterity measures of Kurtz & Hayward (1995), section 3-4.
//!
//! `J` is the m×n Jacobian mapping joint (or body) velocities to tendon velocities; for a tendon
//! structure `J = A` (rows = tendons). Wrenches map as `w = Jᵀ f` (eq 1) with `f ≥ 0`.
//!
//! * m = n+1: the unit null vector `ĥ` of `Jᵀ` with positive sum (eq 12), `UD₁` (eq 26),
//!   `UF₁` (eq 28), the force-mapping radius `r_u(J, ŵ)` (eq 33) and its bounds (34)-(35).
//! * m > n+1 (generalization, documented here): the null space of `Jᵀ` has dimension m−n and
//!   the bound (22) holds for any unit `ĥ ≥ 0` in it, with `h_min = min ĥᵢ`. We take the `ĥ` that
//!   makes the bound tightest, i.e. maximizes `h_min` over unit null vectors. Writing `u = ĥ/h_min`
//!   this is `u = argmin ‖u‖ s.t. Jᵀu = 0, u ≥ 1` (a QP, as CASPR does), `ĥ = u/‖u‖`. The scale
//!   `√(n+2)` of (26)/(28) is the reciprocal of the best `h_min/√(h_min²+1)`, reached at
//!   `ĥ = 1/√m`; for general m it becomes `√(m+1)`, so that `0 ≤ UD₁ ≤ 1` still holds and the
//!   measures coincide with the paper's for m = n+1. If no positive null vector exists the
//!   structure is unilaterally singular: `UD₁ = UF₁ = 0` and `ĥ` is the eq-12 projection of `1`.

use crate::conic::{ConicProblem, ConicStatus};
use crate::error::{Result, TendonError};
use crate::linalg::rank_of_singular_values;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// The local unilateral measures of one Jacobian.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Dexterity {
    /// Local unilateral dexterity `UD₁` (eq 26), in [0, 1].
    pub ud1: f64,
    /// Unilateral maximum force amplification `UF₁` (eq 28), in the units of J.
    pub uf1: f64,
    /// Unit null vector `ĥ` of `Jᵀ` with positive sum (eq 12; QP generalization for m > n+1).
    pub h: Vec<f64>,
    /// `h_min = min ĥᵢ` (negative when no positive bias exists).
    pub h_min: f64,
    /// Singular values of J, descending.
    pub singular_values: Vec<f64>,
    /// Condition number `k(J) = σ₁/σₙ` (eq 6); infinite when J is rank deficient.
    pub condition: f64,
}

/// Checks shape (m > n ≥ 1) and finiteness of a Jacobian.
pub(crate) fn check_jacobian(j: &DMatrix<f64>) -> Result<()> {
    let (m, n) = j.shape();
    if n == 0 || m == 0 {
        return Err(TendonError::InvalidArgument(
            "the Jacobian (structure matrix) is empty".into(),
        ));
    }
    if m <= n {
        return Err(TendonError::InvalidArgument(format!(
            "unilateral dexterity needs more tendons than joints: m = {m}, n = {n}"
        )));
    }
    for r in 0..m {
        for c in 0..n {
            let v = j[(r, c)];
            if !v.is_finite() {
                return Err(TendonError::NonFinite {
                    source_name: "<jacobian>".into(),
                    row: r + 1,
                    col: c + 1,
                    value: format!("{v}"),
                });
            }
        }
    }
    Ok(())
}

/// All local measures of `j` (m×n, m > n): `UD₁`, `UF₁`, `ĥ`, singular values, condition.
pub fn dexterity(j: &DMatrix<f64>) -> Result<Dexterity> {
    check_jacobian(j)?;
    let (m, n) = j.shape();
    // One-sided Jacobi (accurate in the small σ to an ulp or two where nalgebra's bidiagonal
    // SVD was seen off by 1e-9 relative on badly scaled matrices); nalgebra's should the
    // sweeps not converge.
    let (sv, u) = match crate::linalg::thin_svd_jacobi(j) {
        Some(svd) => svd,
        None => {
            let svd = j.clone().svd(true, false);
            let u = svd.u.expect("U was requested");
            (svd.singular_values.iter().copied().collect(), u)
        }
    };
    let s1 = sv[0];
    let sn = sv[n - 1];
    // Rank by the one rule of `crate::linalg::rank`.
    let rank = rank_of_singular_values(m, n, &sv);
    let full_rank = rank == n;
    let projected = null_projection(&u, rank, m);
    let h = if m == n + 1 || !full_rank {
        projected
    } else {
        best_bias(j)?.unwrap_or(projected)
    };
    let h_min = h.iter().copied().fold(f64::INFINITY, f64::min);
    let condition = if full_rank { s1 / sn } else { f64::INFINITY };
    let (ud1, uf1) = if full_rank && h_min >= 0.0 {
        let g = ((m + 1) as f64).sqrt() * h_min / (h_min * h_min + 1.0).sqrt();
        (g / condition, g * sn)
    } else {
        (0.0, 0.0)
    };
    Ok(Dexterity {
        ud1,
        uf1,
        h,
        h_min,
        singular_values: sv,
        condition,
    })
}

/// Local unilateral dexterity `UD₁` (eq 26) of a Jacobian or structure matrix (m > n).
pub fn ud1(j: &DMatrix<f64>) -> Result<f64> {
    Ok(dexterity(j)?.ud1)
}

/// Unilateral maximum force amplification `UF₁` (eq 28) of a Jacobian or structure matrix.
pub fn uf1(j: &DMatrix<f64>) -> Result<f64> {
    Ok(dexterity(j)?.uf1)
}

/// The unit bias vector `ĥ` (eq 12 for m = n+1; the QP generalization for m > n+1).
pub fn h_hat(j: &DMatrix<f64>) -> Result<Vec<f64>> {
    Ok(dexterity(j)?.h)
}

/// Eq 12: `ĥ = (1 − J(JᵀJ)⁻¹Jᵀ) z / ‖…‖` with `J(JᵀJ)⁻¹Jᵀ = U_r U_rᵀ` (range projector from the
/// SVD, robust when J is rank deficient). `z = 1` unless its projection vanishes; then the unit
/// vector with the largest projection. The sign makes the sum positive.
fn null_projection(u: &DMatrix<f64>, rank: usize, m: usize) -> Vec<f64> {
    let project = |z: &DVector<f64>| -> DVector<f64> {
        let ur = u.columns(0, rank);
        z - ur * (ur.transpose() * z)
    };
    let mut p = project(&DVector::from_element(m, 1.0));
    if p.norm() < 1e-9 * (m as f64).sqrt() {
        p = (0..m)
            .map(|k| project(&DVector::from_fn(m, |i, _| if i == k { 1.0 } else { 0.0 })))
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .expect("m ≥ 1");
    }
    let norm = p.norm();
    let sign = if p.sum() < 0.0 { -1.0 } else { 1.0 };
    p.iter().map(|v| sign * v / norm).collect()
}

/// The generalization for m > n+1: `u = argmin ‖u‖ s.t. Jᵀu = 0, u ≥ 1`, returned normalized;
/// `None` when no positive null vector exists. Solved with each equation divided by its largest
/// coefficient (the same feasible set; columns of J that span decades left clarabel at its
/// iteration limit) and, should clarabel fail on that form, as given.
fn best_bias(j: &DMatrix<f64>) -> Result<Option<Vec<f64>>> {
    best_bias_in(j, true).or_else(|scaled| best_bias_in(j, false).map_err(|_| scaled))
}

/// [`best_bias`] with the equations scaled to a largest coefficient of 1 (`scale`) or as given.
fn best_bias_in(j: &DMatrix<f64>, scale: bool) -> Result<Option<Vec<f64>>> {
    let (m, n) = j.shape();
    let mut qp = ConicProblem::new(m);
    for k in 0..m {
        qp.add_quadratic(k, k, 1.0).bound(k, 1.0, f64::INFINITY);
    }
    for c in 0..n {
        let top = if scale { j.column(c).amax() } else { 1.0 };
        if top == 0.0 {
            continue;
        }
        let col: Vec<f64> = j.column(c).iter().map(|x| x / top).collect();
        qp.eq(&col, 0.0);
    }
    let sol = qp.solve()?;
    if sol.status != ConicStatus::Optimal {
        return Ok(None);
    }
    let norm = sol.x.iter().map(|v| v * v).sum::<f64>().sqrt();
    Ok(Some(sol.x.iter().map(|v| v / norm).collect()))
}

/// Force-mapping radius `r_u(J, ŵ)` (eq 33): the largest wrench magnitude in the unit direction
/// `ŵ` produced by tendon forces of unit norm with the minimal bias `λ_m` (eqs 17, 29-32).
/// Zero when the structure is unilaterally singular (no positive `ĥ`) or J is rank deficient.
pub fn force_radius(j: &DMatrix<f64>, w_hat: &[f64]) -> Result<f64> {
    let d = dexterity(j)?;
    let pinv = RadiusMap::new(j, &d)?;
    Ok(pinv.radius(w_hat))
}

/// `r_u` evaluated for many directions with one factorization.
struct RadiusMap {
    /// `J(JᵀJ)⁻¹` (m×n): `f_e = J(JᵀJ)⁻¹ w` (eq 29).
    jpinv_t: DMatrix<f64>,
    /// `(JᵀJ)⁻¹` (n×n).
    gram_inv: DMatrix<f64>,
    h: Vec<f64>,
    singular: bool,
}

impl RadiusMap {
    fn new(j: &DMatrix<f64>, d: &Dexterity) -> Result<Self> {
        let n = j.ncols();
        let singular = d.ud1 <= 0.0;
        let gram = j.transpose() * j;
        let gram_inv = if singular {
            DMatrix::zeros(n, n)
        } else {
            gram.try_inverse().ok_or_else(|| {
                TendonError::Solver("JᵀJ is not invertible although σₙ > 0".into())
            })?
        };
        Ok(RadiusMap {
            jpinv_t: j * &gram_inv,
            gram_inv,
            h: d.h.clone(),
            singular,
        })
    }

    fn radius(&self, w_hat: &[f64]) -> f64 {
        if self.singular {
            return 0.0;
        }
        let n = self.gram_inv.nrows();
        let norm = w_hat.iter().map(|v| v * v).sum::<f64>().sqrt();
        let w = DVector::from_iterator(n, w_hat.iter().map(|v| v / norm));
        let fe = &self.jpinv_t * &w;
        let lambda = fe
            .iter()
            .zip(&self.h)
            .map(|(f, h)| -f / h)
            .fold(f64::NEG_INFINITY, f64::max);
        let quad = w.dot(&(&self.gram_inv * &w));
        1.0 / (quad + lambda * lambda).sqrt()
    }
}

/// Extremes of `r_u` over directions and the bounds (34)-(35) they must respect.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RadiusRange {
    /// Smallest `r_u` over the sampled directions (≥ the true minimum).
    pub r_min: f64,
    /// Largest `r_u` over the sampled directions (≤ the true maximum).
    pub r_max: f64,
    /// Upper bound `σ₁` of (34).
    pub upper_bound: f64,
    /// Lower bound `σₙ h_min / √(h_min²+1)` of (34).
    pub lower_bound: f64,
    /// `UD₁/√(n+2)`, the lower bound of `r_min/r_max` in (35).
    pub ratio_bound: f64,
    /// Directions sampled.
    pub directions: usize,
}

impl RadiusRange {
    /// True when (34) `σ₁ ≥ r_max ≥ r_min ≥ σₙh_min/√(h_min²+1)` and (35) hold within `tol`.
    pub fn satisfies_bounds(&self, tol: f64) -> bool {
        self.upper_bound + tol >= self.r_max
            && self.r_max + tol >= self.r_min
            && self.r_min + tol >= self.lower_bound
            && self.r_min / self.r_max + tol >= self.ratio_bound
    }
}

/// Minimum and maximum of `r_u(J, ŵ)` over `directions` unit directions (deterministic
/// quasi-uniform set plus ± the right singular vectors), with the bounds of (34)-(35).
/// Because directions are sampled, `r_min` can only overestimate and `r_max` underestimate the
/// true extremes, so the sampled values must satisfy the same bounds.
pub fn force_radius_range(j: &DMatrix<f64>, directions: usize) -> Result<RadiusRange> {
    let d = dexterity(j)?;
    let map = RadiusMap::new(j, &d)?;
    let n = j.ncols();
    let m = j.nrows();
    let mut dirs = unit_directions(n, directions.max(1));
    let v = j.clone().svd(false, true).v_t.expect("V requested");
    for r in 0..n {
        let row: Vec<f64> = v.row(r).iter().copied().collect();
        dirs.push(row.iter().map(|x| -x).collect());
        dirs.push(row);
    }
    let (mut r_min, mut r_max) = (f64::INFINITY, 0.0f64);
    for w in &dirs {
        let r = map.radius(w);
        r_min = r_min.min(r);
        r_max = r_max.max(r);
    }
    let sn = d.singular_values[n - 1];
    let lower_bound = if d.h_min >= 0.0 {
        sn * d.h_min / (d.h_min * d.h_min + 1.0).sqrt()
    } else {
        0.0
    };
    Ok(RadiusRange {
        r_min,
        r_max,
        upper_bound: d.singular_values[0],
        lower_bound,
        ratio_bound: d.ud1 / ((m + 1) as f64).sqrt(),
        directions: dirs.len(),
    })
}

/// `count` deterministic, roughly uniform unit vectors in ℝⁿ: the two signs for n = 1, an even
/// circle for n = 2, a Fibonacci sphere for n = 3, normalized Gaussian (xorshift + Box-Muller)
/// vectors otherwise.
pub fn unit_directions(n: usize, count: usize) -> Vec<Vec<f64>> {
    match n {
        1 => vec![vec![1.0], vec![-1.0]],
        2 => (0..count)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / count as f64;
                vec![a.cos(), a.sin()]
            })
            .collect(),
        3 => {
            let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
            (0..count)
                .map(|k| {
                    let z = 1.0 - 2.0 * (k as f64 + 0.5) / count as f64;
                    let r = (1.0 - z * z).sqrt();
                    let a = golden * k as f64;
                    vec![r * a.cos(), r * a.sin(), z]
                })
                .collect()
        }
        _ => {
            let mut state = 0x9E37_79B9_7F4A_7C15u64;
            let mut uniform = move || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
            };
            (0..count)
                .map(|_| {
                    let v: Vec<f64> = (0..n)
                        .map(|_| {
                            let (a, b) = (uniform(), uniform());
                            (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
                        })
                        .collect();
                    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                    v.into_iter().map(|x| x / norm).collect()
                })
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isotropic_structure_has_unit_dexterity() {
        // Rows of a regular simplex in ℝ² scaled to an orthogonal-proportional J: columns sum to 0.
        let s = 3f64.sqrt() / 2.0;
        let j = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, -0.5, s, -0.5, -s]);
        let d = dexterity(&j).unwrap();
        assert!((d.ud1 - 1.0).abs() < 1e-12, "{d:?}");
        assert!(d.h.iter().all(|h| (h - 1.0 / 3f64.sqrt()).abs() < 1e-12));
    }

    #[test]
    fn no_positive_bias_gives_zero() {
        let j = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        let d = dexterity(&j).unwrap();
        assert!(d.h_min < 0.0);
        assert_eq!(d.ud1, 0.0);
        assert_eq!(d.uf1, 0.0);
        assert!(d.h.iter().sum::<f64>() > 0.0);
    }

    #[test]
    fn too_few_tendons_is_an_error() {
        let j = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]);
        assert!(dexterity(&j).is_err());
    }
}
