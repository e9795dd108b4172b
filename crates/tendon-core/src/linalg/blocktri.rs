//! Cholesky factorization and solves of a symmetric positive definite block-tridiagonal
//! matrix of K diagonal blocks, each of at most B rows, in plain fixed-size arrays (every loop
//! has a compile-time trip count). A block of fewer rows is padded to B: its padded rows and
//! columns are ignored (treated as zero with a unit diagonal, which decouples them), so blocks
//! of different sizes share one type. The reference (33) factors A Aᵀ of every finger with it:
//! the rows of a connection meet only those of its neighbours, blocks 4, 5, 5, 3.

// The kernels index several blocks by the same counters, whose bounds are all constants.
#![allow(clippy::needless_range_loop)]

/// A symmetric block-tridiagonal matrix S (diagonal blocks D_j, sub-diagonal blocks
/// E_j = S_(j, j−1)); [`BlockTridiagonal::factor`] overwrites it with its Cholesky factor L
/// (S = L Lᵀ, L block lower bidiagonal).
#[derive(Debug, Clone)]
pub struct BlockTridiagonal<const K: usize, const B: usize> {
    /// Rows in use of every block (≤ B); the rest are padding.
    pub size: [usize; K],
    /// The diagonal blocks D_j (lower triangle read, row-major); after factoring, the diagonal
    /// blocks of L.
    pub diag: [[[f64; B]; B]; K],
    /// The sub-diagonal blocks E_j = S_(j, j−1) (`sub[0]` is not read); after factoring, those
    /// of L.
    pub sub: [[[f64; B]; B]; K],
}

impl<const K: usize, const B: usize> Default for BlockTridiagonal<K, B> {
    /// The zero matrix of full blocks.
    fn default() -> Self {
        BlockTridiagonal {
            size: [B; K],
            diag: [[[0.0; B]; B]; K],
            sub: [[[0.0; B]; B]; K],
        }
    }
}

/// Dense Cholesky of one block in place (lower, row-major); the pivots of its first `n` rows
/// update `range`. `None` when a squared pivot is not positive.
#[inline(always)]
fn cholesky<const B: usize>(d: &mut [[f64; B]; B], n: usize, range: &mut (f64, f64)) -> Option<()> {
    for r in 0..B {
        for c in 0..r {
            let mut s = d[r][c];
            for k in 0..c {
                s -= d[r][k] * d[c][k];
            }
            d[r][c] = s / d[c][c];
        }
        let mut s = d[r][r];
        for k in 0..r {
            s -= d[r][k] * d[r][k];
        }
        if s.is_nan() || s <= 0.0 {
            return None;
        }
        d[r][r] = s.sqrt();
        if r < n {
            *range = (range.0.min(d[r][r]), range.1.max(d[r][r]));
        }
    }
    Some(())
}

impl<const K: usize, const B: usize> BlockTridiagonal<K, B> {
    /// Factors S = L Lᵀ in place, block by block: L_j L_jᵀ = D_j − F_j F_jᵀ with
    /// F_j = E_j L_(j−1)⁻ᵀ. Returns the smallest and the largest pivot of L (its diagonal
    /// entries, over the rows in use), or `None` when a squared pivot is not positive (S is not
    /// positive definite, or not finite); L is then left incomplete.
    #[inline(always)]
    pub fn factor(&mut self) -> Option<(f64, f64)> {
        let mut range = (f64::INFINITY, 0.0_f64);
        for j in 0..K {
            let n = self.size[j];
            debug_assert!(n <= B, "block {j} has {n} > {B} rows");
            // Padding: zero rows and columns with a unit diagonal.
            for r in n..B {
                self.diag[j][r] = [0.0; B];
                self.diag[j][r][r] = 1.0;
                self.sub[j][r] = [0.0; B];
                if j + 1 < K {
                    for row in &mut self.sub[j + 1] {
                        row[r] = 0.0;
                    }
                }
            }
            if j > 0 {
                let l = &self.diag[j - 1];
                let f = &mut self.sub[j];
                // Row r of F_j solves L_(j−1) x = (row r of E_j)ᵀ (the padded rows stay zero).
                for fr in f.iter_mut().take(n) {
                    for c in 0..B {
                        let mut s = fr[c];
                        for k in 0..c {
                            s -= fr[k] * l[c][k];
                        }
                        fr[c] = s / l[c][c];
                    }
                }
                let d = &mut self.diag[j];
                for r in 0..n {
                    for c in 0..=r {
                        let mut s = d[r][c];
                        for k in 0..B {
                            s -= f[r][k] * f[c][k];
                        }
                        d[r][c] = s;
                    }
                }
            }
            cholesky(&mut self.diag[j], n, &mut range)?;
        }
        Some(range)
    }

    /// Solves S X = Y in place for R right-hand sides (`x[j][r][c]`: row r of block j,
    /// right-hand side c) after a successful [`BlockTridiagonal::factor`]: L Z = Y forward,
    /// then Lᵀ X = Z backward. The padded rows come back zero.
    #[inline(always)]
    pub fn solve<const R: usize>(&self, x: &mut [[[f64; R]; B]; K]) {
        for j in 0..K {
            for xr in &mut x[j][self.size[j]..] {
                *xr = [0.0; R];
            }
            let l = &self.diag[j];
            for r in 0..B {
                let mut v = x[j][r];
                if j > 0 {
                    let f = &self.sub[j];
                    for k in 0..B {
                        for c in 0..R {
                            v[c] -= f[r][k] * x[j - 1][k][c];
                        }
                    }
                }
                for k in 0..r {
                    for c in 0..R {
                        v[c] -= l[r][k] * x[j][k][c];
                    }
                }
                for c in 0..R {
                    x[j][r][c] = v[c] / l[r][r];
                }
            }
        }
        for j in (0..K).rev() {
            let l = &self.diag[j];
            for r in (0..B).rev() {
                let mut v = x[j][r];
                if j + 1 < K {
                    let f = &self.sub[j + 1];
                    for k in 0..B {
                        for c in 0..R {
                            v[c] -= f[k][r] * x[j + 1][k][c];
                        }
                    }
                }
                for k in r + 1..B {
                    for c in 0..R {
                        v[c] -= l[k][r] * x[j][k][c];
                    }
                }
                for c in 0..R {
                    x[j][r][c] = v[c] / l[r][r];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};
    use proptest::prelude::*;

    /// The blocks of A Aᵀ of a finger in the reference (33).
    const SIZES: [usize; 4] = [4, 5, 5, 3];
    const N: usize = 17;

    /// First row of every block in the compact (unpadded) numbering.
    fn starts() -> [usize; 4] {
        let mut s = [0; 4];
        for j in 1..4 {
            s[j] = s[j - 1] + SIZES[j - 1];
        }
        s
    }

    /// A random SPD block-tridiagonal matrix S = A Aᵀ + δ I, A block bidiagonal (block row j
    /// on the 6-column groups j − 1 and j, as a finger's connections on its phalanges).
    fn random_spd(entries: &[f64], delta: f64) -> DMatrix<f64> {
        let mut a = DMatrix::<f64>::zeros(N, 18);
        let mut it = entries.iter().cycle();
        for (j, (&start, &size)) in starts().iter().zip(&SIZES).enumerate() {
            for r in start..start + size {
                for c in 6 * j.saturating_sub(1)..(6 * j + 6).min(18) {
                    a[(r, c)] = *it.next().unwrap();
                }
            }
        }
        &a * a.transpose() + DMatrix::<f64>::identity(N, N) * delta
    }

    /// S in blocks; every entry the factorization must ignore is NaN.
    fn blocks_of(s: &DMatrix<f64>) -> BlockTridiagonal<4, 5> {
        let mut m = BlockTridiagonal::<4, 5> {
            size: SIZES,
            diag: [[[f64::NAN; 5]; 5]; 4],
            sub: [[[f64::NAN; 5]; 5]; 4],
        };
        let st = starts();
        for j in 0..4 {
            for r in 0..SIZES[j] {
                for c in 0..=r {
                    m.diag[j][r][c] = s[(st[j] + r, st[j] + c)];
                }
                if j > 0 {
                    for c in 0..SIZES[j - 1] {
                        m.sub[j][r][c] = s[(st[j] + r, st[j - 1] + c)];
                    }
                }
            }
        }
        m
    }

    proptest! {
        #[test]
        fn matches_the_dense_cholesky_and_solve(
            entries in prop::collection::vec(-1.0..1.0f64, 162),
            delta in 1e-3..1.0f64,
            rhs in prop::collection::vec(-10.0..10.0f64, 2 * N),
        ) {
            let s = random_spd(&entries, delta);
            let mut m = blocks_of(&s);
            let chol = s.clone().cholesky().unwrap();
            let l = chol.l();
            let d = l.diagonal();
            let tol = 1e-10 * d.max();
            let (min, max) = m.factor().unwrap();
            prop_assert!((min - d.min()).abs() <= tol && (max - d.max()).abs() <= tol);
            let st = starts();
            for j in 0..4 {
                for r in 0..SIZES[j] {
                    for c in 0..=r {
                        let v = m.diag[j][r][c] - l[(st[j] + r, st[j] + c)];
                        prop_assert!(v.abs() <= tol, "L_{j}{j}({r}, {c})");
                    }
                    for c in 0..if j > 0 { SIZES[j - 1] } else { 0 } {
                        let v = m.sub[j][r][c] - l[(st[j] + r, st[j - 1] + c)];
                        prop_assert!(v.abs() <= tol, "L_{j}{}({r}, {c})", j - 1);
                    }
                }
            }
            let mut x = [[[f64::NAN; 2]; 5]; 4];
            for j in 0..4 {
                for r in 0..SIZES[j] {
                    x[j][r] = [rhs[st[j] + r], rhs[N + st[j] + r]];
                }
            }
            m.solve(&mut x);
            for c in 0..2 {
                let want = chol.solve(&DVector::from_column_slice(&rhs[c * N..(c + 1) * N]));
                let tol = 1e-8 * want.amax().max(1.0);
                for j in 0..4 {
                    for r in 0..5 {
                        let v = if r < SIZES[j] { x[j][r][c] - want[st[j] + r] } else { x[j][r][c] };
                        prop_assert!(v.abs() <= tol, "x{c} block {j} row {r}");
                    }
                }
            }
        }
    }

    #[test]
    fn rejects_matrices_that_are_not_positive_definite() {
        let mut s = random_spd(&[0.3, -0.7, 0.1, 0.9, -0.2], 0.5);
        assert!(blocks_of(&s).factor().is_some());
        s[(10, 10)] = -1.0;
        assert!(blocks_of(&s).factor().is_none());
        s[(10, 10)] = f64::NAN;
        assert!(blocks_of(&s).factor().is_none());
    }
}
