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
        let (m, n) = a.shape();
        let data: Vec<f64> = a.transpose().as_slice().to_vec();
        DMatrix::from_row_slice(m, n, &self.apply_row_major(&data, m, n))
    }

    /// `Â = D_r A D_c` of the row-major m × n entries `data` (row-major). When every entry and
    /// factor lies within 2^±300, `d_r · a · d_c` as products (no intermediate can leave the
    /// normal range); otherwise `a · 2^(log₂ d_r + log₂ d_c)`, which cannot overflow or
    /// underflow on the way when the factors are far apart (the product of all three is of
    /// order 1 for an equilibrated entry).
    pub fn apply_row_major(&self, data: &[f64], m: usize, n: usize) -> Vec<f64> {
        debug_assert_eq!(data.len(), m * n);
        let safe = |x: f64| x == 0.0 || (SAFE_LOW..=SAFE_HIGH).contains(&x.abs());
        let mut out = Vec::with_capacity(m * n);
        if data
            .iter()
            .chain(&self.rows)
            .chain(&self.cols)
            .all(|&x| safe(x))
        {
            for (row, &dr) in data.chunks_exact(n).zip(&self.rows) {
                for (&x, &dc) in row.iter().zip(&self.cols) {
                    out.push(x * dr * dc);
                }
            }
            return out;
        }
        // log₂ of each factor once
        let cols: Vec<f64> = self.cols.iter().map(|d| d.log2()).collect();
        for (row, &dr) in data.chunks_exact(n).zip(&self.rows) {
            let lr = dr.log2();
            for (&x, &lc) in row.iter().zip(&cols) {
                out.push(if x == 0.0 { 0.0 } else { x * (lr + lc).exp2() });
            }
        }
        out
    }
}

/// 2^−300 and 2^300: products of three numbers within them stay normal.
const SAFE_LOW: f64 = 4.909093465297727e-91;
const SAFE_HIGH: f64 = 2.037035976334486e90;

/// The geometric-mean equilibration of `a` (see the module docs). Zero rows and columns get
/// factor 1.
pub fn equilibrate(a: &DMatrix<f64>) -> Equilibration {
    let (m, n) = a.shape();
    let data: Vec<f64> = a.transpose().as_slice().to_vec();
    equilibrate_row_major(&data, m, n)
}

/// [`equilibrate`] of the row-major m × n entries `data`. A matrix without zero entries (one
/// block) has the solution in closed form, `γ_j = (cs₀ − cs_j)/m` (`cs_j` = Σ_i log₂|a_ij|,
/// γ₀ = 0 pinned) and ρ as below; others go through the normal equations.
pub fn equilibrate_row_major(data: &[f64], m: usize, n: usize) -> Equilibration {
    debug_assert_eq!(data.len(), m * n);
    if m > 0 && n > 0 && data.iter().all(|&x| x != 0.0) {
        // rows, cols: Σ log₂|a| of each row and column, then the exponents, then the factors
        let mut rows = vec![0.0; m];
        let mut cols = vec![0.0; n];
        for (row, rs) in data.chunks_exact(n).zip(&mut rows) {
            for (x, cs) in row.iter().zip(&mut cols) {
                let l = x.abs().log2();
                *rs += l;
                *cs += l;
            }
        }
        let first = cols[0];
        for g in &mut cols {
            *g = (first - *g) / m as f64;
        }
        let sum: f64 = cols.iter().sum();
        for r in &mut rows {
            *r = (-*r - sum) / n as f64;
        }
        for x in rows.iter_mut().chain(&mut cols) {
            *x = x.exp2();
        }
        return Equilibration { rows, cols };
    }
    let nonzero = |i: usize, j: usize| data[i * n + j] != 0.0;
    // Row sums: count and Σ log₂|a| of the nonzero entries.
    let mut row_count = vec![0usize; m];
    let mut row_sum = vec![0.0; m];
    let mut col_count = vec![0usize; n];
    let mut col_sum = vec![0.0; n];
    for i in 0..m {
        for j in 0..n {
            let v = data[i * n + j];
            if v != 0.0 {
                let l = v.abs().log2();
                row_count[i] += 1;
                row_sum[i] += l;
                col_count[j] += 1;
                col_sum[j] += l;
            }
        }
    }
    let gamma = normal_equations(data, m, n, &row_count, &row_sum, &col_count, &col_sum);
    let rho: Vec<f64> = (0..m)
        .map(|i| {
            if row_count[i] == 0 {
                return 0.0;
            }
            let sum: f64 = (0..n).filter(|&j| nonzero(i, j)).map(|j| gamma[j]).sum();
            (-row_sum[i] - sum) / row_count[i] as f64
        })
        .collect();
    Equilibration {
        rows: rho.iter().map(|&x| x.exp2()).collect(),
        cols: gamma.iter().map(|&x| x.exp2()).collect(),
    }
}

/// γ of [`equilibrate_row_major`] from the normal equations, given the rows' and columns'
/// nonzero counts and sums of log₂|a|.
fn normal_equations(
    data: &[f64],
    m: usize,
    n: usize,
    row_count: &[usize],
    row_sum: &[f64],
    col_count: &[usize],
    col_sum: &[f64],
) -> Vec<f64> {
    let nonzero = |i: usize, j: usize| data[i * n + j] != 0.0;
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
        support.extend((0..n).filter(|&j| nonzero(i, j)));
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
        for j in (0..n).filter(|&j| nonzero(i, j)) {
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
    match Cholesky::new(s) {
        Some(ch) => ch.solve(&r).as_slice().to_vec(),
        // The pinned Schur complement is positive definite in exact arithmetic; should round-off
        // defeat the factorization, the matrix is left unscaled.
        None => vec![0.0; n],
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

    proptest::proptest! {
        /// The closed form of a matrix without zeros equals the normal equations' solution.
        #[test]
        fn dense_closed_form_equals_the_normal_equations(
            m in 1usize..=9,
            n in 1usize..=7,
            seed in proptest::prelude::any::<u64>(),
        ) {
            use rand::{Rng, SeedableRng, rngs::StdRng};
            let mut rng = StdRng::seed_from_u64(seed);
            let data: Vec<f64> = (0..m * n)
                .map(|_| {
                    let x: f64 = rng.random_range(0.1..1.0) * 10f64.powf(rng.random_range(-6.0..6.0));
                    if rng.random_bool(0.5) { x } else { -x }
                })
                .collect();
            let eq = equilibrate_row_major(&data, m, n);
            let (mut rc, mut rs, mut cc, mut cs) = (vec![0; m], vec![0.0; m], vec![0; n], vec![0.0; n]);
            for i in 0..m {
                for j in 0..n {
                    let l = data[i * n + j].abs().log2();
                    rc[i] += 1;
                    rs[i] += l;
                    cc[j] += 1;
                    cs[j] += l;
                }
            }
            let gamma = normal_equations(&data, m, n, &rc, &rs, &cc, &cs);
            for (g, d) in gamma.iter().zip(&eq.cols) {
                proptest::prop_assert!((g - d.log2()).abs() <= 1e-9 * (1.0 + g.abs()), "{gamma:?} vs {:?}", eq.cols);
            }
            // Â's rows and columns have log-means 0
            let hat = eq.apply_row_major(&data, m, n);
            for i in 0..m {
                let mean: f64 = (0..n).map(|j| hat[i * n + j].abs().log2()).sum::<f64>() / n as f64;
                proptest::prop_assert!(mean.abs() < 1e-9, "row {i}: {mean}");
            }
            for j in 0..n {
                let mean: f64 = (0..m).map(|i| hat[i * n + j].abs().log2()).sum::<f64>() / m as f64;
                proptest::prop_assert!(mean.abs() < 1e-9, "column {j}: {mean}");
            }
        }
    }

    /// Factors beyond 2^±300 take the logarithmic path: no overflow on the way.
    #[test]
    fn extreme_factors_do_not_overflow() {
        let a = DMatrix::from_row_slice(2, 2, &[1e300, 1e-300, 1e-300, 1.0]);
        let eq = equilibrate(&a);
        let hat = eq.apply(&a);
        assert!(hat.iter().all(|x| x.is_finite() && *x != 0.0), "{hat}");
        let prod: f64 = hat.iter().map(|x| x.abs().log2()).sum();
        assert!(prod.abs() < 1e-6, "{hat}");
    }
}
