//! The singular value decomposition of a dense tall matrix by the one-sided Jacobi method
//! (Hestenes 1958; Demmel & Veselić 1992): plane rotations of pairs of columns until every pair
//! is orthogonal to working precision, then σ_i = ‖column i‖ and u_i = column i / σ_i (A V =
//! U Σ). It has high relative accuracy: on structure matrices whose rows and columns span
//! decades, nalgebra's bidiagonal SVD was seen off by 1e-9 (tall) to 5e-3 (square, wide)
//! relative in the small σ that an exact rational computation and LAPACK agree on; Jacobi's
//! values match them to an ulp or two. [`singular_values_jacobi`] needs neither U nor V (the
//! workspace batch's σ_min), [`thin_svd_jacobi`] gives U's first n columns as well (the
//! dexterity measures); both rotate the same way, so their σ agree bit for bit.

use nalgebra::DMatrix;

/// Sweeps before giving up (convergence is quadratic; a handful suffice).
const MAX_SWEEPS: usize = 60;

/// The columns of A (m × n, m ≥ n, row-major `data`) rotated until pairwise orthogonal
/// (column-major, n columns of m), or `None` if the sweeps do not converge.
fn rotated_columns(data: &[f64], m: usize, n: usize) -> Option<Vec<f64>> {
    let mut w = vec![0.0; m * n];
    for r in 0..m {
        for c in 0..n {
            w[c * m + r] = data[r * n + c];
        }
    }
    sweeps(&mut w, m, n).then_some(w)
}

/// Jacobi sweeps over the n columns of `w` (column-major, m rows) until no pair needs a rotation
/// (`true`), or [`MAX_SWEEPS`] or a degenerate rotation (`false`). One copy for every column
/// length (benches/README.md, "Choices these benches settled").
fn sweeps(w: &mut [f64], m: usize, n: usize) -> bool {
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..n {
            for q in p + 1..n {
                let (left, right) = w.split_at_mut(q * m);
                let (a, b) = (&mut left[p * m..p * m + m], &mut right[..m]);
                // ‖a_p‖², ‖a_q‖² and a_p·a_q in one pass over the two columns
                let (mut alpha, mut beta, mut gamma) = (0.0f64, 0.0f64, 0.0f64);
                for (x, y) in a.iter().zip(b.iter()) {
                    alpha += x * x;
                    beta += y * y;
                    gamma += x * y;
                }
                if gamma == 0.0 || gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt() {
                    continue;
                }
                // The rotation that zeroes the off-diagonal of the 2 × 2 Gram matrix
                // [[α, γ], [γ, β]] (Rutishauser's formulas, the smaller angle).
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                if t == 0.0 || !t.is_finite() {
                    return false;
                }
                rotated = true;
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for (x, y) in a.iter_mut().zip(b.iter_mut()) {
                    let (u, v) = (*x, *y);
                    *x = c * u - s * v;
                    *y = s * u + c * v;
                }
            }
        }
        if !rotated {
            return true;
        }
    }
    false
}

/// The order of the columns by decreasing norm (`norms[order[0]]` the largest; ties keep the
/// column order).
fn descending(norms: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..norms.len()).collect();
    order.sort_by(|&a, &b| norms[b].total_cmp(&norms[a]));
    order
}

fn norms(w: &[f64], m: usize, n: usize) -> Vec<f64> {
    (0..n)
        .map(|c| {
            w[c * m..(c + 1) * m]
                .iter()
                .map(|x| x * x)
                .sum::<f64>()
                .sqrt()
        })
        .collect()
}

/// The singular values of the row-major `rows` × `cols` matrix `data`, decreasing
/// (`min(rows, cols)` of them; a wide matrix is taken as its transpose), or `None` for an empty
/// or mis-sized `data` or sweeps that do not converge.
pub fn singular_values_jacobi(data: &[f64], rows: usize, cols: usize) -> Option<Vec<f64>> {
    if data.len() != rows * cols || rows == 0 || cols == 0 {
        return None;
    }
    let (m, n, tall);
    let transposed: Vec<f64>;
    if rows >= cols {
        (m, n, tall) = (rows, cols, data);
    } else {
        transposed = (0..cols)
            .flat_map(|c| (0..rows).map(move |r| data[r * cols + c]))
            .collect();
        (m, n, tall) = (cols, rows, &transposed[..]);
    }
    let w = rotated_columns(tall, m, n)?;
    let s = norms(&w, m, n);
    Some(descending(&s).into_iter().map(|k| s[k]).collect())
}

/// The smallest singular value σ_n of the row-major tall `rows` × `cols` matrix `data` (rows ≥
/// cols ≥ 1): the last of [`singular_values_jacobi`], bit for bit, without sorting the others.
/// `None` for other shapes or sweeps that do not converge.
pub fn smallest_singular_value_jacobi(data: &[f64], rows: usize, cols: usize) -> Option<f64> {
    if data.len() != rows * cols || cols == 0 || rows < cols {
        return None;
    }
    let w = rotated_columns(data, rows, cols)?;
    norms(&w, rows, cols).into_iter().min_by(f64::total_cmp)
}

/// The thin SVD of a tall `j` (m × n, m ≥ n ≥ 1): the singular values, decreasing, and U's
/// matching n columns (m × n; a column of σ = 0 is zero). `None` when m < n or the sweeps do
/// not converge. The values equal [`singular_values_jacobi`]'s bit for bit.
pub fn thin_svd_jacobi(j: &DMatrix<f64>) -> Option<(Vec<f64>, DMatrix<f64>)> {
    let (m, n) = j.shape();
    if m < n || n == 0 {
        return None;
    }
    let data: Vec<f64> = j.transpose().as_slice().to_vec();
    let w = rotated_columns(&data, m, n)?;
    let s = norms(&w, m, n);
    let order = descending(&s);
    let u = DMatrix::from_fn(m, n, |r, c| {
        let k = order[c];
        if s[k] > 0.0 { w[k * m + r] / s[k] } else { 0.0 }
    });
    Some((order.iter().map(|&k| s[k]).collect(), u))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;
    use proptest::prelude::*;
    use rand::{Rng, SeedableRng, rngs::StdRng};

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(500))]
        /// A decomposition, no reference needed: with V = AᵀUΣ⁻¹ over the σ above 1e-10 σ_max,
        /// U has orthonormal columns, V too (to eps times the condition), ‖A − UΣVᵀ‖ ≤ 1e-12
        /// σ_max (U spans A's columns) and Σσ² = ‖A‖_F². Random shapes, entries
        /// spread over four decades by row and column scaling or of one scale, some of rank <
        /// min(m, n). (nalgebra's SVD is no reference: on such matrices it was seen off by 2e-4
        /// relative in a middle σ that LAPACK and this agree on.)
        #[test]
        fn is_a_singular_value_decomposition(
            rows in 1usize..=10,
            cols in 1usize..=10,
            scaled in any::<bool>(),
            deficient in any::<bool>(),
            seed in any::<u64>(),
        ) {
            let mut rng = StdRng::seed_from_u64(seed);
            let decades = if scaled { 2.0 } else { 0.0 };
            let rs: Vec<f64> = (0..rows).map(|_| 10f64.powf(rng.random_range(-decades..=decades))).collect();
            let cs: Vec<f64> = (0..cols).map(|_| 10f64.powf(rng.random_range(-decades..=decades))).collect();
            let mut a = DMatrix::from_fn(rows, cols, |r, c| rs[r] * cs[c] * rng.random_range(-1.0..1.0));
            if deficient && cols > 1 {
                let last = a.column(0) * 0.7 + a.column(1 % cols) * -0.2;
                a.set_column(cols - 1, &last);
            }
            let data: Vec<f64> = a.transpose().as_slice().to_vec();
            let ours = singular_values_jacobi(&data, rows, cols).unwrap();
            prop_assert_eq!(ours.len(), rows.min(cols));
            prop_assert!(ours.windows(2).all(|w| w[0] >= w[1]));
            if rows >= cols {
                prop_assert_eq!(smallest_singular_value_jacobi(&data, rows, cols), ours.last().copied());
            }
            let tall = if rows >= cols { a.clone() } else { a.transpose() };
            let (t, u) = thin_svd_jacobi(&tall).unwrap();
            prop_assert_eq!(&t, &ours);
            let top = t[0];
            let frob: f64 = tall.iter().map(|x| x * x).sum();
            let sum: f64 = t.iter().map(|x| x * x).sum();
            prop_assert!((frob - sum).abs() <= 1e-13 * frob.max(f64::MIN_POSITIVE));
            let k = t.iter().filter(|&&x| x > 1e-10 * top).count();
            let uk = u.columns(0, k).into_owned();
            let sigma = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&t[..k]));
            let inv = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(k, t[..k].iter().map(|x| 1.0 / x)));
            let v = tall.transpose() * &uk * inv;
            let eye = |k| DMatrix::<f64>::identity(k, k);
            prop_assert!((uk.transpose() * &uk - eye(k)).abs().max() < 1e-12);
            // V inherits u_i's error over σ_i: orthonormal to eps times the condition
            let kappa = if k > 0 { top / t[k - 1] } else { 1.0 };
            prop_assert!((v.transpose() * &v - eye(k)).abs().max() < 1e-13 * kappa.max(10.0), "{:?}", t);
            let back = &uk * sigma * v.transpose() - &tall;
            prop_assert!(back.abs().max() <= 1e-12 * top.max(f64::MIN_POSITIVE), "{:?}", t);
        }
    }

    #[test]
    fn known_values_and_limits() {
        // diag(3, 2) padded by a zero row, and its transpose
        let a = [3.0, 0.0, 0.0, 2.0, 0.0, 0.0];
        assert_eq!(singular_values_jacobi(&a, 3, 2).unwrap(), vec![3.0, 2.0]);
        let at = [3.0, 0.0, 0.0, 0.0, 2.0, 0.0];
        assert_eq!(singular_values_jacobi(&at, 2, 3).unwrap(), vec![3.0, 2.0]);
        // [[1, 1], [0, 1]]: σ = golden ratio ± 1/2 … (√5 ± 1)/2
        let s = singular_values_jacobi(&[1.0, 1.0, 0.0, 1.0], 2, 2).unwrap();
        let phi = (5f64.sqrt() + 1.0) / 2.0;
        assert!(
            (s[0] - phi).abs() < 1e-15 && (s[1] - 1.0 / phi).abs() < 1e-15,
            "{s:?}"
        );
        assert!(singular_values_jacobi(&[0.0; 4], 2, 2).unwrap() == vec![0.0, 0.0]);
        assert!(singular_values_jacobi(&[1.0; 3], 2, 2).is_none());
        // a σ nalgebra's SVD misses by 1e-9 relative; the exact value (rational arithmetic on
        // the characteristic polynomial of AᵀA) is 0.002272661854601619
        let a = [
            1.1103251117074084,
            -1808.6577629022531,
            2868.5202255787935,
            0.6027945513359773,
            -3.494035836038581e-5,
            0.015335282903419085,
            0.3661330746913305,
            2.2451596646778772e-5,
            0.6711214293632846,
            -590.1141729171602,
            777.4598416172921,
            -0.09502194576383012,
            -0.0004617814130583673,
            -0.2589048147925191,
            -0.6949698750685264,
            0.0,
            -0.005198622160995977,
            0.0,
            3.180448446327318,
            -9.771303759694341e-5,
        ];
        let s = singular_values_jacobi(&a, 5, 4).unwrap();
        assert!((s[3] / 0.002272661854601619 - 1.0).abs() < 1e-14, "{s:?}");
        let (t, u) = thin_svd_jacobi(&DMatrix::from_row_slice(5, 4, &a)).unwrap();
        assert_eq!(s, t);
        let utu = u.transpose() * &u;
        assert!((utu - DMatrix::identity(4, 4)).abs().max() < 1e-14);
    }
}
