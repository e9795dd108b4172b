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

    /// `Â = D_r A D_c` of the row-major m × n entries `data` (row-major). When every entry and
    /// factor lies within 2^±300, `d_r · a · d_c` as products (no intermediate can leave the
    /// normal range); otherwise `a · 2^(log₂ d_r + log₂ d_c)`, which cannot overflow or
    /// underflow on the way when the factors are far apart (the product of all three is of
    /// order 1 for an equilibrated entry).
    pub fn apply(&self, data: &[f64], m: usize, n: usize) -> Vec<f64> {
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

/// Per row and per column of a matrix: the count of nonzero entries and the sum of their
/// log₂|a|.
struct LogSums {
    row_count: Vec<usize>,
    row_sum: Vec<f64>,
    col_count: Vec<usize>,
    col_sum: Vec<f64>,
}

impl LogSums {
    fn new(data: &[f64], m: usize, n: usize) -> LogSums {
        let mut s = LogSums {
            row_count: vec![0; m],
            row_sum: vec![0.0; m],
            col_count: vec![0; n],
            col_sum: vec![0.0; n],
        };
        if n == 0 {
            return s;
        }
        let rows = data
            .chunks_exact(n)
            .zip(&mut s.row_count)
            .zip(&mut s.row_sum);
        for ((row, rc), rs) in rows {
            for ((&v, cc), cs) in row.iter().zip(&mut s.col_count).zip(&mut s.col_sum) {
                if v != 0.0 {
                    let l = v.abs().log2();
                    *rc += 1;
                    *rs += l;
                    *cc += 1;
                    *cs += l;
                }
            }
        }
        s
    }
}

/// The geometric-mean equilibration (see the module docs) of the row-major m × n entries
/// `data`. Zero rows and columns get factor 1. A matrix without zero entries (one block) has γ
/// in closed form, `γ_j = (cs₀ − cs_j)/m` (`cs_j` = Σ_i log₂|a_ij|, γ₀ = 0 pinned); others go
/// through the normal equations. Then `ρ_i = (−rs_i − Σ_{j ∈ i} γ_j)/c_i`.
pub fn equilibrate(data: &[f64], m: usize, n: usize) -> Equilibration {
    debug_assert_eq!(data.len(), m * n);
    let nonzero = |i: usize, j: usize| data[i * n + j] != 0.0;
    let sums = LogSums::new(data, m, n);
    let gamma: Vec<f64> = if m > 0 && sums.row_count.iter().all(|&c| c == n) {
        let first = sums.col_sum.first().copied().unwrap_or(0.0);
        sums.col_sum
            .iter()
            .map(|cs| (first - cs) / m as f64)
            .collect()
    } else {
        normal_equations(data, m, n, &sums)
    };
    // a full row's Σ γ_j is the same for every such row
    let full: f64 = gamma.iter().sum();
    let mut rows: Vec<f64> = (0..m)
        .map(|i| match sums.row_count[i] {
            0 => 0.0,
            c => {
                let sum = if c == n {
                    full
                } else {
                    (0..n).filter(|&j| nonzero(i, j)).map(|j| gamma[j]).sum()
                };
                (-sums.row_sum[i] - sum) / c as f64
            }
        })
        .collect();
    let mut cols = gamma;
    for x in rows.iter_mut().chain(&mut cols) {
        *x = x.exp2();
    }
    Equilibration { rows, cols }
}

/// γ of [`equilibrate`] from the normal equations.
fn normal_equations(data: &[f64], m: usize, n: usize, sums: &LogSums) -> Vec<f64> {
    let LogSums {
        row_count,
        row_sum,
        col_count,
        col_sum,
    } = sums;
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
        let a = [1.0, 1.0, -1.0, 1.0, 0.0, -1.0];
        let eq = equilibrate(&a, 3, 2);
        assert!(eq.is_identity(), "{eq:?}");
        assert_eq!(eq.apply(&a, 3, 2), a);
    }

    /// Scaled rows and columns of a sign matrix come back to it; the factors undo the scales.
    #[test]
    fn scaled_matrices_come_back() {
        let base = [
            1.0, 0.0, -1.0, -1.0, 1.0, 0.0, 0.0, -1.0, 1.0, 1.0, 1.0, 1.0,
        ];
        let p = [1e9, 3e-7, 2.5, 1e-9];
        let q = [1e12, 7e-3, 4e8];
        let a: Vec<f64> = (0..12).map(|k| p[k / 3] * base[k] * q[k % 3]).collect();
        let hat = equilibrate(&a, 4, 3).apply(&a, 4, 3);
        for (x, y) in hat.iter().zip(base.iter()) {
            assert!((x - y).abs() <= 1e-12, "{hat:?} vs {base:?}");
        }
    }

    /// Two blocks that share no row or column: each is balanced on its own; zero rows and
    /// columns keep factor 1.
    #[test]
    fn blocks_and_empty_lines() {
        let a = [4.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e-6, 0.0];
        let eq = equilibrate(&a, 3, 3);
        let hat = eq.apply(&a, 3, 3);
        assert!((hat[0] - 1.0).abs() < 1e-12 && (hat[7] - 1.0).abs() < 1e-12);
        assert_eq!((eq.rows[1], eq.cols[2]), (1.0, 1.0));
    }

    /// The example of issue 14: a joint with radii 1e12 times the other's.
    #[test]
    fn the_issue_example() {
        let a = [1e12, 1.0, -1e12, 1.0, 0.0, -1.0];
        let hat = equilibrate(&a, 3, 2).apply(&a, 3, 2);
        let eq7 = [1.0, 1.0, -1.0, 1.0, 0.0, -1.0];
        for (x, y) in hat.iter().zip(&eq7) {
            assert!((x - y).abs() < 1e-12, "{hat:?}");
        }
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
            let eq = equilibrate(&data, m, n);
            let gamma = normal_equations(&data, m, n, &LogSums::new(&data, m, n));
            for (g, d) in gamma.iter().zip(&eq.cols) {
                proptest::prop_assert!((g - d.log2()).abs() <= 1e-9 * (1.0 + g.abs()), "{gamma:?} vs {:?}", eq.cols);
            }
            // Â's rows and columns have log-means 0
            let hat = eq.apply(&data, m, n);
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
        let a = [1e300, 1e-300, 1e-300, 1.0];
        let hat = equilibrate(&a, 2, 2).apply(&a, 2, 2);
        assert!(hat.iter().all(|x| x.is_finite() && *x != 0.0), "{hat:?}");
        let prod: f64 = hat.iter().map(|x| x.abs().log2()).sum();
        assert!(prod.abs() < 1e-6, "{hat:?}");
    }
}
