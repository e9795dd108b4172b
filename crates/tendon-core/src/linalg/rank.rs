//! Rank decisions by SVD with the workspace's one documented tolerance rule, used by every rank
//! decision: the model's (21)-(23) ([`crate::model`]), the feasibility LP paths (rank and the
//! null vector of a wide matrix), the dexterity measures (full rank of J, eq 6), the
//! pseudo-inverse of the position task (eq 13) and the rank e of the simulation's
//! internal-force basis (23) (`tendon-sim`):
//!
//! a singular value σ counts as zero when `σ ≤ max(rows, cols) · 1e-10 · σ_max`.
//!
//! This is numpy's `matrix_rank` rule `max(rows, cols) · ε · σ_max` with the machine epsilon ε
//! widened to [`RELATIVE`] = 1e-10, so that round-off in products such as M B of (23), and the
//! about 1e-8-relative inaccuracy of interior-point solutions, is not mistaken for a direction.
//! The rule is relative only (no absolute floor): multiplying a matrix by any positive factor
//! leaves its rank unchanged, and the zero matrix has rank 0. Rank decisions that must not
//! depend on the scale of single rows or columns either (feasibility, Ludvig Lemma 1) are taken
//! on the equilibrated matrix ([`super::scaling`]).

use nalgebra::DMatrix;

/// The relative factor of the rank tolerance (see the module docs).
pub const RELATIVE: f64 = 1e-10;

/// The rank tolerance `max(rows, cols) · RELATIVE · sigma_max` for a matrix with these
/// dimensions and largest singular value (or the scale below which a matrix counts as zero, see
/// [`column_basis`]).
pub fn rank_tolerance(rows: usize, cols: usize, sigma_max: f64) -> f64 {
    rows.max(cols) as f64 * RELATIVE * sigma_max
}

/// The number of singular values `s` above [`rank_tolerance`] of a `rows`×`cols` matrix.
pub fn rank_of_singular_values(rows: usize, cols: usize, s: &[f64]) -> usize {
    let tol = rank_tolerance(rows, cols, s.iter().copied().fold(0.0, f64::max));
    s.iter().filter(|&&v| v > tol).count()
}

/// An orthonormal basis (columns) of the null space N(A).
pub fn null_space(a: &DMatrix<f64>) -> DMatrix<f64> {
    let (m, n) = a.shape();
    if n == 0 {
        return DMatrix::zeros(0, 0);
    }
    // Pad to at least n rows so that the thin SVD returns all n right singular vectors.
    let mut padded = DMatrix::zeros(m.max(n), n);
    padded.view_mut((0, 0), (m, n)).copy_from(a);
    let svd = padded.svd(false, true);
    let vt = svd.v_t.expect("v_t requested");
    let smax = svd.singular_values.max();
    let tol = rank_tolerance(m, n, smax);
    let cols: Vec<_> = (0..n)
        .filter(|&k| svd.singular_values[k] <= tol)
        .map(|k| vt.row(k).transpose())
        .collect();
    if cols.is_empty() {
        DMatrix::zeros(n, 0)
    } else {
        DMatrix::from_columns(&cols)
    }
}

/// An orthonormal basis (columns) of the range R(A): `colbasis` of (23). Singular values are
/// compared with [`rank_tolerance`] of σ_max(A), so the rank does not depend on how A is
/// scaled. With `zero_scale` (e.g. ‖M‖ for A = M B with orthonormal B), A first counts as zero
/// (rank 0) when σ_max(A) is at or below [`rank_tolerance`] of `zero_scale`: a product that
/// is zero up to round-off has no range.
pub fn column_basis(a: &DMatrix<f64>, zero_scale: Option<f64>) -> DMatrix<f64> {
    let (m, n) = a.shape();
    if m == 0 || n == 0 {
        return DMatrix::zeros(m, 0);
    }
    let svd = a.clone().svd(true, false);
    let u = svd.u.expect("u requested");
    let smax = svd.singular_values.max();
    if zero_scale.is_some_and(|z| smax <= rank_tolerance(m, n, z)) {
        return DMatrix::zeros(m, 0);
    }
    let tol = rank_tolerance(m, n, smax);
    let cols: Vec<_> = (0..svd.singular_values.len())
        .filter(|&k| svd.singular_values[k] > tol)
        .map(|k| u.column(k).into_owned())
        .collect();
    if cols.is_empty() {
        DMatrix::zeros(m, 0)
    } else {
        DMatrix::from_columns(&cols)
    }
}

/// Numerical rank with [`rank_tolerance`].
pub fn rank(a: &DMatrix<f64>) -> usize {
    let (m, n) = a.shape();
    if m == 0 || n == 0 {
        return 0;
    }
    let sv = a.clone().svd(false, false).singular_values;
    rank_of_singular_values(m, n, sv.as_slice())
}

/// The Moore-Penrose pseudo-inverse A⁺ by SVD: singular values at or below [`rank_tolerance`]
/// are dropped (A⁺ of the zero matrix is zero).
pub fn pseudo_inverse(a: &DMatrix<f64>) -> DMatrix<f64> {
    let (m, n) = a.shape();
    if m == 0 || n == 0 {
        return DMatrix::zeros(n, m);
    }
    let svd = a.clone().svd(true, true);
    let tol = rank_tolerance(m, n, svd.singular_values.max());
    svd.pseudo_inverse(tol).expect("u and v_t requested")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rule is relative: scaling a matrix by any positive factor keeps its rank, and a
    /// direction 1e-12 relative to the largest is zero while one of 1e-8 is not.
    #[test]
    fn rank_is_scale_free_and_relative() {
        for scale in [1e-12, 1.0, 1e12] {
            let a = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1e-12, 0.0, 0.0]) * scale;
            assert_eq!(rank(&a), 1, "scale {scale}");
            let b = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1e-8, 0.0, 0.0]) * scale;
            assert_eq!(rank(&b), 2, "scale {scale}");
            let p = pseudo_inverse(&a);
            assert!((p[(0, 0)] * scale - 1.0).abs() < 1e-12 && p[(1, 1)] == 0.0);
        }
        assert_eq!(rank(&DMatrix::zeros(2, 2)), 0);
        assert_eq!(pseudo_inverse(&DMatrix::zeros(2, 3)), DMatrix::zeros(3, 2));
    }

    /// `column_basis` ranks relative to the matrix itself, so scaling one block of columns
    /// (a stiffness in other units) keeps its dimension; `zero_scale` only decides whether the
    /// matrix is zero as a whole.
    #[test]
    fn column_basis_is_scale_free_and_zero_only_against_its_scale() {
        let a = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1e-6, 0.0, 0.0]);
        for zero_scale in [None, Some(1.0), Some(1e6), Some(1e9)] {
            for s in [1e-9, 1.0, 1e9] {
                let basis = column_basis(&(&a * s), zero_scale.map(|z| z * s));
                assert_eq!(basis.ncols(), 2, "scale {s}, zero scale {zero_scale:?}");
            }
        }
        // Zero up to round-off against its scale: no range; the same matrix on its own: full.
        let tiny = &a * 1e-12;
        assert_eq!(column_basis(&tiny, Some(1.0)).ncols(), 0);
        assert_eq!(column_basis(&tiny, None).ncols(), 2);
    }
}
