//! Exact integer linear algebra for normalized structure matrices, and the exact feasibility
//! test for any number of joints (no table, no tolerance).
//!
//! Everything here works on small integer matrices with fraction-free Gaussian elimination
//! (Bareiss), in `i128` with overflow checks: every intermediate value of Bareiss' algorithm
//! is a minor of the input, bounded by Hadamard's `k^{k/2}` for ±1/0 entries, so overflow only
//! happens far beyond any practical size (n > 30) and is then reported as an error.
//!
//! # The general exact test
//! By Farkas' lemma for cones, `A` (m×n) is feasible (Ludvig Def. 1, eqs 16-17) iff no `c ≠ 0`
//! has `Ac ≥ 0`: the cone `{Aᵀf : f ≥ 0}` is all of ℝⁿ iff its dual cone `{c : Ac ≥ 0}` is `{0}`.
//! [`exact_certificate`] searches such a `c` among finitely many candidates:
//! - rank `A` < n (Lemma 1 fails): a basis of the row space taken from the rows, completed with
//!   unit vectors to n−1 independent vectors, has an integer normal `c` (the vector of signed
//!   maximal minors) with `Ac = 0`;
//! - rank `A` = n: the cone `{c : Ac ≥ 0}` is pointed (its lineality space is ker A = {0}), so if
//!   it is not `{0}` it has an extreme ray, and an extreme ray is where n−1 linearly independent
//!   rows are active, i.e. `±` the normal of n−1 independent rows. Trying the normal of every
//!   (n−1)-subset of rows with both signs is therefore complete.

use crate::error::{Result, TendonError};
use crate::matrix::NormalizedMatrix;

/// Largest number of (n−1)-subsets of rows that [`exact_certificate`] is willing to try.
pub const MAX_SUBSETS: u128 = 20_000_000;

fn overflow() -> TendonError {
    TendonError::TooLarge("integer overflow in exact elimination (matrix too large)".into())
}

/// Fraction-free elimination (Bareiss) of the row-major `rows`×`cols` matrix `a` in place.
/// Returns the rank and the sign-corrected determinant of the leading square block when the
/// matrix is square (0 when singular).
fn bareiss(a: &mut [i128], rows: usize, cols: usize) -> Result<(usize, i128)> {
    let mut rank = 0;
    let mut prev: i128 = 1;
    let mut sign: i128 = 1;
    for col in 0..cols {
        if rank == rows {
            break;
        }
        let Some(p) = (rank..rows).find(|&r| a[r * cols + col] != 0) else {
            continue;
        };
        if p != rank {
            for c in 0..cols {
                a.swap(p * cols + c, rank * cols + c);
            }
            sign = -sign;
        }
        let pivot = a[rank * cols + col];
        for r in rank + 1..rows {
            let factor = a[r * cols + col];
            for c in col + 1..cols {
                let x = pivot
                    .checked_mul(a[r * cols + c])
                    .and_then(|x| x.checked_sub(factor.checked_mul(a[rank * cols + c])?))
                    .ok_or_else(overflow)?;
                a[r * cols + c] = x / prev;
            }
            a[r * cols + col] = 0;
        }
        prev = pivot;
        rank += 1;
    }
    let det = if rows == cols && rank == rows {
        sign * a[rows * cols - 1]
    } else {
        0
    };
    Ok((rank, det))
}

/// Exact rank of an integer matrix given by its rows (all of length `cols`).
pub fn rank<R: AsRef<[i8]>>(rows: &[R], cols: usize) -> Result<usize> {
    let mut a: Vec<i128> = rows
        .iter()
        .flat_map(|r| r.as_ref().iter().map(|&x| i128::from(x)))
        .collect();
    bareiss(&mut a, rows.len(), cols).map(|(r, _)| r)
}

/// Exact determinant of the k×k integer matrix `a` (row-major).
pub fn determinant(a: &[i128], k: usize) -> Result<i128> {
    if k == 0 {
        return Ok(1);
    }
    let mut work = a.to_vec();
    bareiss(&mut work, k, k).map(|(_, d)| d)
}

/// The integer normal of n−1 vectors in ℤⁿ (the generalized cross product): entry i is
/// `(−1)^i` times the minor with column i deleted, divided by the gcd of the entries. It is
/// orthogonal to every given vector, and zero iff they are linearly dependent.
pub fn normal<R: AsRef<[i8]>>(vectors: &[R], n: usize) -> Result<Vec<i64>> {
    let k = vectors.len();
    if k + 1 != n {
        return Err(TendonError::Dimension {
            what: "vectors for a normal".into(),
            expected: n.saturating_sub(1),
            found: k,
        });
    }
    let mut minor = vec![0i128; k * k];
    let mut d = vec![0i128; n];
    for (skip, di) in d.iter_mut().enumerate() {
        for (r, v) in vectors.iter().enumerate() {
            let v = v.as_ref();
            let mut c = 0;
            for (col, &x) in v.iter().enumerate() {
                if col != skip {
                    minor[r * k + c] = i128::from(x);
                    c += 1;
                }
            }
        }
        let det = determinant(&minor, k)?;
        *di = if skip % 2 == 0 { det } else { -det };
    }
    let g = d.iter().fold(0i128, |g, &x| gcd(g, x.abs()));
    d.iter()
        .map(|&x| {
            let x = if g > 1 { x / g } else { x };
            i64::try_from(x).map_err(|_| overflow())
        })
        .collect()
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// `A c` for a normalized matrix and an integer vector.
pub fn mul(a: &NormalizedMatrix, c: &[i64]) -> Vec<i64> {
    (0..a.m())
        .map(|j| {
            a.row(j)
                .iter()
                .zip(c)
                .map(|(&x, &y)| i64::from(x) * y)
                .sum()
        })
        .collect()
}

/// Rows of `a` forming a basis of its row space (greedy from the first row), 0-based indices.
pub fn independent_rows(a: &NormalizedMatrix) -> Result<Vec<usize>> {
    let mut basis: Vec<&[i8]> = Vec::new();
    let mut chosen = Vec::new();
    for j in 0..a.m() {
        basis.push(a.row(j));
        if rank(&basis, a.n())? == basis.len() {
            chosen.push(j);
        } else {
            basis.pop();
        }
        if basis.len() == a.n() {
            break;
        }
    }
    Ok(chosen)
}

/// A nonzero integer vector `c` with `A c = 0` when rank `A` < n (the dependency among the
/// joint columns, eq 26), else `None`: the normal of a row basis completed by unit vectors.
pub fn null_vector(a: &NormalizedMatrix) -> Result<Option<Vec<i64>>> {
    let n = a.n();
    let basis = independent_rows(a)?;
    if basis.len() == n {
        return Ok(None);
    }
    let mut vectors: Vec<Vec<i8>> = basis.iter().map(|&j| a.row(j).to_vec()).collect();
    for i in 0..n {
        if vectors.len() + 1 == n {
            break;
        }
        let mut e = vec![0i8; n];
        e[i] = 1;
        vectors.push(e);
        if rank(&vectors, n)? < vectors.len() {
            vectors.pop();
        }
    }
    Ok(Some(normal(&vectors, n)?))
}

/// A certificate of infeasibility: a nonzero integer `c` with `A c ≥ 0` (every torque τ with
/// `c·τ < 0` is unreachable, eqs 27-28), or `None` when `A` is feasible. Exact for any n; see
/// the module docs for the proof. Errors with [`TendonError::TooLarge`] when more than
/// [`MAX_SUBSETS`] row subsets would have to be tried.
pub fn exact_certificate(a: &NormalizedMatrix) -> Result<Option<Vec<i64>>> {
    if let Some(c) = null_vector(a)? {
        return Ok(Some(c));
    }
    let (m, n) = (a.m(), a.n());
    let k = n - 1;
    let subsets = binomial(m as u128, k as u128);
    if subsets > MAX_SUBSETS {
        return Err(TendonError::TooLarge(format!(
            "exact feasibility of a {m}x{n} matrix would try {subsets} row subsets (limit {MAX_SUBSETS}); use the LP path"
        )));
    }
    let mut subset: Vec<usize> = (0..k).collect();
    loop {
        let rows: Vec<&[i8]> = subset.iter().map(|&j| a.row(j)).collect();
        let d = normal(&rows, n)?;
        if d.iter().any(|&x| x != 0) {
            let ad = mul(a, &d);
            if ad.iter().all(|&x| x >= 0) {
                return Ok(Some(d));
            }
            if ad.iter().all(|&x| x <= 0) {
                return Ok(Some(d.iter().map(|x| -x).collect()));
            }
        }
        if !next_subset(&mut subset, m) {
            return Ok(None);
        }
    }
}

/// Exact feasibility for any n (the general path, no table): `true` iff no certificate exists.
pub fn is_feasible_general(a: &NormalizedMatrix) -> Result<bool> {
    exact_certificate(a).map(|c| c.is_none())
}

/// Advances a sorted k-subset of 0..m to the next one in lexicographic order.
fn next_subset(s: &mut [usize], m: usize) -> bool {
    let k = s.len();
    for i in (0..k).rev() {
        if s[i] < m - k + i {
            s[i] += 1;
            for j in i + 1..k {
                s[j] = s[j - 1] + 1;
            }
            return true;
        }
    }
    false
}

fn binomial(n: u128, k: u128) -> u128 {
    if k > n {
        return 0;
    }
    (0..k).fold(1u128, |acc, i| acc.saturating_mul(n - i) / (i + 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nm(rows: &[&[i8]]) -> NormalizedMatrix {
        NormalizedMatrix::from_rows(&rows.iter().map(|r| r.to_vec()).collect::<Vec<_>>()).unwrap()
    }

    #[test]
    fn determinants_and_ranks() {
        assert_eq!(determinant(&[1, 1, -1, 1], 2).unwrap(), 2);
        assert_eq!(determinant(&[0, 1, 1, 0], 2).unwrap(), -1);
        // The 4x4 Hadamard matrix has determinant 16 (the Hadamard bound).
        let h = [1, 1, 1, 1, 1, -1, 1, -1, 1, 1, -1, -1, 1, -1, -1, 1];
        assert_eq!(determinant(&h, 4).unwrap().abs(), 16);
        assert_eq!(rank(&[[1i8, 1, 0], [-1, -1, 0], [0, 0, 1]], 3).unwrap(), 2);
    }

    #[test]
    fn normal_is_orthogonal_and_reduced() {
        let d = normal(&[[1i8, 1, 0], [0, 1, 1]], 3).unwrap();
        assert_eq!(d, vec![1, -1, 1]);
        let d = normal(&[[1i8, 1, 0], [2, 2, 0]], 3).unwrap();
        assert_eq!(d, vec![0, 0, 0]);
    }

    #[test]
    fn certificates_of_small_cases() {
        // Fig. 1: a single tendon with negative torque; c = −1 gives A c = 1 ≥ 0.
        let c = exact_certificate(&nm(&[&[-1]])).unwrap().unwrap();
        assert_eq!(c, vec![-1]);
        // Eq (1): 1×2 antagonistic pair is feasible.
        assert!(is_feasible_general(&nm(&[&[1], &[-1]])).unwrap());
        // Synergetic joints: both tendons move the joints together.
        let a = nm(&[&[1, 1], &[-1, -1], &[1, 1]]);
        let c = exact_certificate(&a).unwrap().unwrap();
        assert!(mul(&a, &c).iter().all(|&x| x == 0));
        assert!(c.iter().any(|&x| x != 0));
    }
}
