//! Equilibration of a matrix by positive row and column scaling, `Â = D_r A D_c`: the
//! geometric-mean scaling that makes the logarithms of the nonzero entries of every row and every
//! column of `Â` average to zero.
//!
//! The exponents (base 2) solve the least-squares problem
//!
//! ```text
//! min  Σ_{a_ij ≠ 0} (log₂|a_ij| + ρ_i + γ_j)²,    D_r = diag(2^ρ), D_c = diag(2^γ),
//! ```
//!
//! whose minimizers differ only by a shift of ρ against γ on each connected block of the
//! sparsity pattern, which leaves `Â` unchanged. Hence `Â` is a function of the scaling class of
//! `A`: `A` and `P A Q` with any positive diagonal `P`, `Q` have the same `Â` up to round-off,
//! which is what makes the feasibility verdicts scale-free. A matrix whose nonzero entries have
//! magnitude 1 is left as it is (ρ = γ = 0 exactly).
//!
//! The normal equations are solved by eliminating ρ (one row at a time) and factoring the
//! cols × cols Schur complement; one column per connected block is pinned to γ = 0.

use nalgebra::{Cholesky, DMatrix, DVector};

/// Row and column factors of an equilibration: `Â[i][j] = rows[i] · A[i][j] · cols[j]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibration {
    /// Row factors `D_r` (positive, one per row).
    pub rows: Vec<f64>,
    /// Column factors `D_c` (positive, one per column).
    pub cols: Vec<f64>,
}

impl Equilibration {
    /// True when every factor is exactly 1.
    pub fn is_identity(&self) -> bool {
        self.rows.iter().chain(&self.cols).all(|&d| d == 1.0)
    }

    /// `Â = D_r A D_c`.
    pub fn apply(&self, a: &DMatrix<f64>) -> DMatrix<f64> {
        // log₂ of each factor once (the same values an entry-by-entry log₂ gives)
        let rows: Vec<f64> = self.rows.iter().map(|d| d.log2()).collect();
        let cols: Vec<f64> = self.cols.iter().map(|d| d.log2()).collect();
        DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| {
            scaled(a[(i, j)], rows[i], cols[j])
        })
    }
}

/// `d_r · a · d_c` from `log₂ d_r` and `log₂ d_c`, computed without an intermediate overflow or
/// underflow when the factors are far apart (the product of all three is of order 1 for an
/// equilibrated entry).
fn scaled(a: f64, log_r: f64, log_c: f64) -> f64 {
    if a == 0.0 {
        0.0
    } else {
        a * (log_r + log_c).exp2()
    }
}

/// The geometric-mean equilibration of `a` (see the module docs). Zero rows and columns get
/// factor 1.
pub fn equilibrate(a: &DMatrix<f64>) -> Equilibration {
    let (m, n) = a.shape();
    let log = |i: usize, j: usize| {
        let v = a[(i, j)];
        (v != 0.0).then(|| v.abs().log2())
    };
    // Row sums: count and Σ log₂|a| of the nonzero entries.
    let mut row_count = vec![0usize; m];
    let mut row_sum = vec![0.0; m];
    let mut col_count = vec![0usize; n];
    let mut col_sum = vec![0.0; n];
    for i in 0..m {
        for j in 0..n {
            if let Some(l) = log(i, j) {
                row_count[i] += 1;
                row_sum[i] += l;
                col_count[j] += 1;
                col_sum[j] += l;
            }
        }
    }
    // Normal equations: row i: c_i ρ_i + Σ_{j ∈ i} γ_j = −rs_i; column j: Σ_{i ∋ j} ρ_i +
    // c_j γ_j = −cs_j. Eliminate ρ_i = (−rs_i − Σ_{j ∈ i} γ_j)/c_i:
    // S γ = r with S_jk = c_j δ_jk − Σ_{i ∋ j,k} 1/c_i and r_j = −cs_j + Σ_{i ∋ j} rs_i / c_i.
    let mut s = DMatrix::<f64>::zeros(n, n);
    let mut r = DVector::<f64>::zeros(n);
    for j in 0..n {
        s[(j, j)] = col_count[j] as f64;
        r[j] = -col_sum[j];
    }
    let mut support = Vec::with_capacity(n);
    for i in 0..m {
        if row_count[i] == 0 {
            continue;
        }
        support.clear();
        support.extend((0..n).filter(|&j| a[(i, j)] != 0.0));
        let w = 1.0 / row_count[i] as f64;
        for &j in &support {
            r[j] += row_sum[i] * w;
            for &k in &support {
                s[(j, k)] -= w;
            }
        }
    }
    // Pin the first column of every connected block (columns linked by a shared row), and
    // every empty column, to γ = 0.
    let mut block = UnionFind::new(n);
    for i in 0..m {
        let mut first = None;
        for j in (0..n).filter(|&j| a[(i, j)] != 0.0) {
            match first {
                None => first = Some(j),
                Some(f) => block.union(f, j),
            }
        }
    }
    for j in 0..n {
        if block.find(j) == j {
            s[(j, j)] += 1.0;
        }
    }
    let gamma = match Cholesky::new(s) {
        Some(ch) => ch.solve(&r),
        // The pinned Schur complement is positive definite in exact arithmetic; should round-off
        // defeat the factorization, the matrix is left unscaled.
        None => DVector::zeros(n),
    };
    let rho: Vec<f64> = (0..m)
        .map(|i| {
            if row_count[i] == 0 {
                return 0.0;
            }
            let sum: f64 = (0..n).filter(|&j| a[(i, j)] != 0.0).map(|j| gamma[j]).sum();
            (-row_sum[i] - sum) / row_count[i] as f64
        })
        .collect();
    Equilibration {
        rows: rho.iter().map(|&x| x.exp2()).collect(),
        cols: gamma.iter().map(|&x| x.exp2()).collect(),
    }
}

/// Disjoint sets of `0..n` (path halving, no ranks: n is small).
struct UnionFind(Vec<usize>);

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind((0..n).collect())
    }

    fn find(&mut self, mut x: usize) -> usize {
        while self.0[x] != x {
            self.0[x] = self.0[self.0[x]];
            x = self.0[x];
        }
        x
    }

    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            // The smaller index stays the root, so the pinned column is each block's first.
            let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
            self.0[hi] = lo;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_matrices_are_left_alone() {
        let a = DMatrix::from_row_slice(3, 2, &[1.0, 1.0, -1.0, 1.0, 0.0, -1.0]);
        let eq = equilibrate(&a);
        assert!(eq.is_identity(), "{eq:?}");
        assert_eq!(eq.apply(&a), a);
    }

    /// Scaled rows and columns of a sign matrix come back to it; the factors undo the scales.
    #[test]
    fn scaled_matrices_come_back() {
        let base = DMatrix::from_row_slice(
            4,
            3,
            &[
                1.0, 0.0, -1.0, -1.0, 1.0, 0.0, 0.0, -1.0, 1.0, 1.0, 1.0, 1.0,
            ],
        );
        let p = [1e9, 3e-7, 2.5, 1e-9];
        let q = [1e12, 7e-3, 4e8];
        let a = DMatrix::from_fn(4, 3, |i, j| p[i] * base[(i, j)] * q[j]);
        let hat = equilibrate(&a).apply(&a);
        for (x, y) in hat.iter().zip(base.iter()) {
            assert!((x - y).abs() <= 1e-12, "{hat} vs {base}");
        }
    }

    /// Two blocks that share no row or column: each is balanced on its own; zero rows and
    /// columns keep factor 1.
    #[test]
    fn blocks_and_empty_lines() {
        let a = DMatrix::from_row_slice(3, 3, &[4.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e-6, 0.0]);
        let eq = equilibrate(&a);
        let hat = eq.apply(&a);
        assert!((hat[(0, 0)] - 1.0).abs() < 1e-12 && (hat[(2, 1)] - 1.0).abs() < 1e-12);
        assert_eq!((eq.rows[1], eq.cols[2]), (1.0, 1.0));
    }

    /// The example of issue 14: a joint with radii 1e12 times the other's.
    #[test]
    fn the_issue_example() {
        let a = DMatrix::from_row_slice(3, 2, &[1e12, 1.0, -1e12, 1.0, 0.0, -1.0]);
        let hat = equilibrate(&a).apply(&a);
        let eq7 = DMatrix::from_row_slice(3, 2, &[1.0, 1.0, -1.0, 1.0, 0.0, -1.0]);
        assert!((hat - eq7).abs().max() < 1e-12);
    }
}
