//! Inverse position and velocity task of rigid tendons (Ludvig 4, eqs 13-14, 59).
//!
//! `q = A⁺ φ` (eq 13; for n×(n+1) structures this is `B_sub⁻¹ φ`, eq 59, when φ is consistent).
//! φ is consistent when it satisfies the m−n constraints (14) `Nᵀφ = 0`, N a basis of the null
//! space of `Aᵀ`. For an inconsistent φ the residual `e = φ − A q` (least squares) says how
//! each tendon disagrees with the joint motion: φ is the length a motor has pulled in, so
//! `e_j > 0` means tendon j would have to stretch (tear) by `e_j` and `e_j < 0` that it goes
//! slack by `−e_j`. The same map applies to velocities (`q̇ = A⁺ φ̇`).

use crate::error::{Result, TendonError};
use crate::linalg::rank_of_singular_values;
use crate::matrix::StructureMatrix;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// What a tendon does under an inconsistent motor command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TendonState {
    /// Pulled in more than the joints allow: would tear (stretch).
    Tear,
    /// Pulled in less than the joints need: slack.
    Slack,
}

/// One tendon that violates the consistency conditions (14).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TendonDefect {
    /// Tendon, 1-based.
    pub tendon: usize,
    /// Tear or slack.
    pub state: TendonState,
    /// By how much (units of φ: m, or rad of a unit motor pulley).
    pub amount: f64,
}

/// Solution of the inverse position task.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PositionSolution {
    /// Joint positions q (eq 13), rad.
    pub q: Vec<f64>,
    /// `e = φ − A q` per tendon.
    pub residual: Vec<f64>,
    /// Values of the constraints (14), `Nᵀφ` for an orthonormal null basis N of `Aᵀ`.
    pub constraints: Vec<f64>,
    /// True when every |e_j| ≤ tolerance.
    pub consistent: bool,
    /// Tendons that would tear or slacken (empty when consistent).
    pub defects: Vec<TendonDefect>,
}

/// The pseudo-inverse `A⁺` (n×m) of a rank-n structure matrix (eq 13).
pub fn pseudo_inverse(a: &StructureMatrix) -> Result<DMatrix<f64>> {
    let am = a.to_dmatrix();
    let svd = am.svd(true, true);
    // Rank by the one rule of `crate::linalg::rank`.
    if rank_of_singular_values(a.m(), a.n(), svd.singular_values.as_slice()) < a.n() {
        return Err(TendonError::Infeasible(format!(
            "rank of the structure matrix is below n = {} (Lemma 1): joint positions are not determined",
            a.n()
        )));
    }
    svd.pseudo_inverse(0.0)
        .map_err(|e| TendonError::Solver(e.to_string()))
}

/// Joint positions (or velocities) from motor positions `phi` (eq 13) with the consistency
/// check (14) at absolute tolerance `tol`.
pub fn inverse_position(a: &StructureMatrix, phi: &[f64], tol: f64) -> Result<PositionSolution> {
    if phi.len() != a.m() {
        return Err(TendonError::Dimension {
            what: "motor positions (one per tendon)".into(),
            expected: a.m(),
            found: phi.len(),
        });
    }
    if let Some(j) = phi.iter().position(|p| !p.is_finite()) {
        return Err(TendonError::InvalidArgument(format!(
            "motor position of tendon {} is not finite",
            j + 1
        )));
    }
    let pinv = pseudo_inverse(a)?;
    let phi_v = DVector::from_column_slice(phi);
    let q = &pinv * &phi_v;
    let am = a.to_dmatrix();
    let residual = &phi_v - &am * &q;
    // Orthonormal null basis of Aᵀ: the left singular vectors beyond rank n of the full SVD,
    // obtained as the eigenvectors of I − A A⁺ with eigenvalue 1.
    let proj = DMatrix::identity(a.m(), a.m()) - &am * &pinv;
    let eig = proj.symmetric_eigen();
    let constraints: Vec<f64> = (0..a.m())
        .filter(|&k| eig.eigenvalues[k] > 0.5)
        .map(|k| eig.eigenvectors.column(k).dot(&phi_v))
        .collect();
    let defects: Vec<TendonDefect> = residual
        .iter()
        .enumerate()
        .filter(|(_, e)| e.abs() > tol)
        .map(|(j, &e)| TendonDefect {
            tendon: j + 1,
            state: if e > 0.0 {
                TendonState::Tear
            } else {
                TendonState::Slack
            },
            amount: e.abs(),
        })
        .collect();
    Ok(PositionSolution {
        q: q.iter().copied().collect(),
        residual: residual.iter().copied().collect(),
        constraints,
        consistent: defects.is_empty(),
        defects,
    })
}

/// Eq 59 for an n×(n+1) structure: `q = B_sub⁻¹ φ`, `B = [A 1]`, the last row of `B⁻¹` removed.
pub fn inverse_position_pseudo(a: &StructureMatrix, phi: &[f64]) -> Result<Vec<f64>> {
    let (m, n) = (a.m(), a.n());
    if m != n + 1 || phi.len() != m {
        return Err(TendonError::Dimension {
            what: "n×(n+1) structure and one motor position per tendon".into(),
            expected: n + 1,
            found: phi.len(),
        });
    }
    let b = DMatrix::from_fn(m, m, |j, i| if i < n { a.get(j, i) } else { 1.0 });
    let b_inv = b.try_inverse().ok_or_else(|| {
        TendonError::Infeasible("B = [A 1] is singular: rank of A is below n".into())
    })?;
    let qs = b_inv * DVector::from_column_slice(phi);
    Ok(qs.iter().take(n).copied().collect())
}
