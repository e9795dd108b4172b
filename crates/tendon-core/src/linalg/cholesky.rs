//! Dense Cholesky factorization L Lᵀ of a small symmetric positive definite matrix and the
//! solve with its factor, generic over the multiply-add of the path they are compiled for
//! ([`super::kernels::MulAdd`]; call them inside [`super::kernels::with_simd`] with
//! [`super::kernels::Fused`]). The tension optimizer's Newton step (32) runs on them.

use super::kernels::{MulAdd, dot};

/// Cholesky factor L of `a + shift·I`, reading the lower triangle of the column-major `a`
/// (`a[j*n + i]` = `A[i][j]`, i ≥ j) and writing L row-major (`l[i*n + k]` = `L[i][k]`, k ≤ i) so
/// that every inner product runs over contiguous memory. Column by column (Cholesky–Crout):
/// the entries below a diagonal are independent of each other, so their inner products overlap
/// in the pipeline instead of forming one chain as a row-by-row order would. False when the
/// matrix is not numerically positive definite.
#[inline(always)]
pub fn cholesky_lower<M: MulAdd>(a: &[f64], l: &mut [f64], n: usize, shift: f64) -> bool {
    for j in 0..n {
        let rj = &l[j * n..j * n + j];
        let s = a[j * n + j] - dot::<M>(rj, rj) + shift;
        if !(s > 0.0 && s.is_finite()) {
            return false;
        }
        let d = s.sqrt();
        l[j * n + j] = d;
        for i in j + 1..n {
            let (top, bottom) = l.split_at_mut(i * n);
            let s = a[j * n + i] - dot::<M>(&bottom[..j], &top[j * n..j * n + j]);
            bottom[j] = s / d;
        }
    }
    true
}

/// Solves L Lᵀ x = b in place (`x` holds b on entry): L z = b forward, Lᵀ x = z backward; L
/// row-major as written by [`cholesky_lower`], `l[i*n + k]` = `L[i][k]`.
#[inline(always)]
pub fn cholesky_solve<M: MulAdd>(l: &[f64], n: usize, x: &mut [f64]) {
    for i in 0..n {
        let s = x[i] - dot::<M>(&l[i * n..i * n + i], &x[..i]);
        x[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let xi = x[i] / l[i * n + i];
        x[i] = xi;
        for (z, lik) in x[..i].iter_mut().zip(&l[i * n..i * n + i]) {
            *z = M::mul_add(-lik, xi, *z);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::kernels::Plain;
    use nalgebra::{DMatrix, DVector};

    /// Against nalgebra's Cholesky on a random SPD matrix, with and without the shift, and
    /// refusing an indefinite one.
    #[test]
    fn factor_and_solve_match_nalgebra() {
        let n = 7;
        let b = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4);
        let a = &b * b.transpose() + DMatrix::identity(n, n) * 0.1;
        let col_major: Vec<f64> = a.iter().copied().collect();
        for shift in [0.0, 0.5] {
            let mut l = vec![0.0; n * n];
            assert!(cholesky_lower::<Plain>(&col_major, &mut l, n, shift));
            let shifted = &a + DMatrix::identity(n, n) * shift;
            let reference = shifted.clone().cholesky().unwrap().l();
            for i in 0..n {
                for k in 0..=i {
                    assert!(
                        (l[i * n + k] - reference[(i, k)]).abs() < 1e-12,
                        "L[{i}][{k}]"
                    );
                }
            }
            let rhs = DVector::from_fn(n, |i, _| i as f64 - 2.0);
            let mut x: Vec<f64> = rhs.iter().copied().collect();
            cholesky_solve::<Plain>(&l, n, &mut x);
            let r = &shifted * DVector::from_vec(x) - &rhs;
            assert!(r.norm() < 1e-10, "residual {}", r.norm());
        }
        let mut l = vec![0.0; n * n];
        assert!(!cholesky_lower::<Plain>(&col_major, &mut l, n, -10.0));
    }
}
