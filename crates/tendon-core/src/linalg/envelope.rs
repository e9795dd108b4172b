//! A symmetric positive definite matrix with a fixed envelope (profile), factored in place as
//! L Lᵀ by 6 × 6 blocks, and its solves for one or many right-hand sides.
//!
//! Row i of the matrix is zero left of `first[i]`; `first` is constant over each block of
//! [`BLOCK`] rows and a multiple of [`BLOCK`] (the blocks are the six coordinates of a rigid
//! body in `tendon-sim`, whose Ḡ K̄ Ḡᵀ of (21) and dynamics matrix M + h D + h² K are assembled
//! into it). The Cholesky factor keeps that envelope (no fill outside it), so a matrix with
//! dense diagonal blocks coupled only through a few rows costs a fraction of the dense
//! factorization. Every kernel has the AVX2/FMA path of [`super::kernels::with_simd`] and the
//! plain one.

use super::kernels::{Fused, MulAdd, Plain, dot, simd_available, with_simd};
use crate::lanes;

/// Rows per block of the envelope (the coordinates of one rigid body).
pub const BLOCK: usize = 6;

/// A symmetric positive definite matrix with a fixed envelope, factored in place as L Lᵀ.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    n: usize,
    first: Vec<usize>,
    /// nb × nb, row-major: whether block (I, J), J ≤ I, of the factor L can be nonzero (the
    /// matrix's block pattern and its fill).
    pattern: Vec<bool>,
    /// For every block column K, the block rows I > K of the pattern, in descending order
    /// (`below[below_start[K]..below_start[K + 1]]`): the rows the backward substitution of
    /// [`Envelope::solve_many`] gathers from.
    below: Vec<usize>,
    /// Where each block column's run of `below` starts (nb + 1 offsets).
    below_start: Vec<usize>,
    /// Row-major lower triangle (entries left of `first[i]` unused).
    a: Vec<f64>,
    /// Whether the AVX2/FMA kernels run ([`simd_available`]).
    simd: bool,
}

impl Envelope {
    /// The zero matrix whose row i starts at column `first[i]` (its dimension is
    /// `first.len()`), every block inside the envelope possibly nonzero.
    ///
    /// # Panics
    /// When the dimension is not a multiple of [`BLOCK`] or `first` is not a multiple of
    /// [`BLOCK`], constant over each block and at most the block's first row (an invariant of
    /// the caller's sparsity pattern).
    pub fn new(first: Vec<usize>) -> Self {
        let n = first.len();
        assert!(
            n.is_multiple_of(BLOCK),
            "envelope dimension {n} is not whole blocks"
        );
        for (i, &f) in first.iter().enumerate() {
            let start = BLOCK * (i / BLOCK);
            assert!(
                f.is_multiple_of(BLOCK) && f <= start && f == first[start],
                "envelope row {i} starts at {f}"
            );
        }
        let nb = n / BLOCK;
        let pattern = (0..nb * nb)
            .map(|ij| {
                let (i, j) = (ij / nb, ij % nb);
                j <= i && BLOCK * j >= first[BLOCK * i]
            })
            .collect();
        Self::with_pattern(n, first, pattern)
    }

    /// The zero matrix of `blocks` × `blocks` blocks whose lower block (I, J), J ≤ I, is
    /// nonzero where `nonzero(I, J)` says so (the diagonal always): its envelope, and the
    /// blocks inside it that stay zero in the factor too (no block K < J couples I and J), which
    /// the factorization skips. Skipping them changes no result: they are
    /// exact zeros. (The substitutions run over the whole envelope rows: skipping the zero
    /// blocks there saved less than the bookkeeping cost.)
    pub fn with_blocks(blocks: usize, nonzero: impl Fn(usize, usize) -> bool) -> Self {
        let nb = blocks;
        // Symbolic factorization by blocks: L_IJ ≠ 0 when A_IJ ≠ 0 or some K < J has
        // L_IK ≠ 0 and L_JK ≠ 0.
        let mut pattern = vec![false; nb * nb];
        for i in 0..nb {
            for j in 0..=i {
                pattern[i * nb + j] = i == j
                    || nonzero(i, j)
                    || (0..j).any(|k| pattern[i * nb + k] && pattern[j * nb + k]);
            }
        }
        let first = (0..BLOCK * nb)
            .map(|r| {
                let i = r / BLOCK;
                BLOCK * (0..=i).find(|&j| pattern[i * nb + j]).unwrap_or(i)
            })
            .collect();
        Self::with_pattern(BLOCK * nb, first, pattern)
    }

    fn with_pattern(n: usize, first: Vec<usize>, pattern: Vec<bool>) -> Self {
        let nb = n / BLOCK;
        let (mut below, mut below_start) = (Vec::new(), vec![0]);
        for k in 0..nb {
            below.extend((k + 1..nb).rev().filter(|&i| pattern[i * nb + k]));
            below_start.push(below.len());
        }
        Envelope {
            n,
            first,
            pattern,
            below,
            below_start,
            a: vec![0.0; n * n],
            simd: simd_available(),
        }
    }

    /// Dimension.
    #[inline]
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The first column of every row's envelope.
    #[inline]
    pub fn first(&self) -> &[usize] {
        &self.first
    }

    /// The row-major n × n storage, to assemble the lower triangle (row i from `first[i]`
    /// through its diagonal; entries outside are never read).
    #[inline]
    pub fn storage_mut(&mut self) -> &mut [f64] {
        &mut self.a
    }

    /// Whether the AVX2/FMA kernels run.
    #[inline]
    pub fn simd(&self) -> bool {
        self.simd
    }

    /// Turns the AVX2/FMA kernels off (`false`) or back on where the CPU has them (`true`):
    /// the plain path, for comparisons.
    pub fn set_simd(&mut self, on: bool) {
        self.simd = on && simd_available();
    }

    /// Entry (i, j) of the lower triangle (of the matrix as assembled, or of L after
    /// [`Envelope::factor`]).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if j > i { (j, i) } else { (i, j) };
        if j < self.first[i] {
            0.0
        } else {
            self.a[i * self.n + j]
        }
    }

    /// Factors in place; `false` when the matrix is not positive definite.
    pub fn factor(&mut self) -> bool {
        let (n, pattern, a) = (self.n, self.pattern.as_slice(), &mut self.a);
        if self.simd {
            with_simd(
                #[inline(always)]
                || factor_envelope::<Fused>(n, pattern, a),
            )
        } else {
            factor_envelope::<Plain>(n, pattern, a)
        }
    }

    /// Solves A X = B in place for `nrhs` right-hand sides stored row by row (`x[i * nrhs + r]`
    /// is row i of column r), after [`Envelope::factor`]; the inner loops run over the
    /// right-hand sides.
    pub fn solve_many(&self, x: &mut [f64], nrhs: usize) {
        if self.simd {
            with_simd(
                #[inline(always)]
                || solve_lanes::<Fused>(self, x, nrhs),
            );
        } else {
            solve_lanes::<Plain>(self, x, nrhs);
        }
    }

    /// Solves A x = b in place (after [`Envelope::factor`]).
    pub fn solve(&self, x: &mut [f64]) {
        let (n, first, a) = (self.n, self.first.as_slice(), self.a.as_slice());
        if self.simd {
            with_simd(
                #[inline(always)]
                || solve_one::<Fused>(n, first, a, x),
            );
        } else {
            solve_one::<Plain>(n, first, a, x);
        }
    }
}

/// A 6 × 6 block (one body's coordinates against another's), row-major.
type Block = [[f64; 6]; 6];

/// The storage of the row-major n × n matrix `a` from block (`bi`, `bj`)'s first entry through
/// its last (row r of the block at `r * n`): one bounds check for the six rows.
#[inline(always)]
fn block_rows(a: &[f64], n: usize, bi: usize, bj: usize) -> &[f64] {
    &a[BLOCK * bi * n + BLOCK * bj..][..(BLOCK - 1) * n + BLOCK]
}

/// The storage of the row-major n × n matrix `a` from block (`bi`, `bj`)'s first entry through
/// its last, mutable (to write or add to the block): row r of the block at `r * n`.
#[inline(always)]
pub fn block_rows_mut(a: &mut [f64], n: usize, bi: usize, bj: usize) -> &mut [f64] {
    &mut a[BLOCK * bi * n + BLOCK * bj..][..(BLOCK - 1) * n + BLOCK]
}

/// Copies block (`bi`, `bj`) of the row-major n × n matrix `a` into `m`.
#[inline(always)]
fn load(a: &[f64], n: usize, bi: usize, bj: usize, m: &mut Block) {
    let rows = block_rows(a, n, bi, bj);
    for (r, row) in m.iter_mut().enumerate() {
        let src = &rows[r * n..][..6];
        for (d, v) in row.iter_mut().zip(src) {
            *d = *v;
        }
    }
}

/// Copies the transpose of block (`bi`, `bj`) of `a` into `m` (`m[c][r]` = entry (r, c)).
#[inline(always)]
fn load_transposed(a: &[f64], n: usize, bi: usize, bj: usize, m: &mut Block) {
    let rows = block_rows(a, n, bi, bj);
    for r in 0..6 {
        let src = &rows[r * n..][..6];
        for (c, v) in src.iter().enumerate() {
            m[c][r] = *v;
        }
    }
}

/// Writes the transpose of `m` as the off-diagonal block (`bi`, `bj`) of `a`.
#[inline(always)]
fn store_transposed(a: &mut [f64], n: usize, bi: usize, bj: usize, m: &Block) {
    let rows = block_rows_mut(a, n, bi, bj);
    for r in 0..6 {
        let dst = &mut rows[r * n..][..6];
        for (c, d) in dst.iter_mut().enumerate() {
            *d = m[c][r];
        }
    }
}

/// Writes the lower triangle of `m` as the diagonal block (`j`, `j`) of `a`.
#[inline(always)]
fn store_lower(a: &mut [f64], n: usize, j: usize, m: &Block) {
    let rows = block_rows_mut(a, n, j, j);
    for (r, row) in m.iter().enumerate() {
        let dst = &mut rows[r * n..][..r + 1];
        for (d, v) in dst.iter_mut().zip(row) {
            *d = *v;
        }
    }
}

/// t −= X Yᵀ for the blocks X = (`bi`, `bk`) and Y = (`bj`, `bk`) of `a`: Yᵀ by rows, then
/// rank-one updates t −= X[:, k] Yᵀ[k, :], each row of t a register pair over the six k.
#[inline(always)]
fn sub_mul_t<M: MulAdd>(t: &mut Block, a: &[f64], n: usize, (bi, bj, bk): (usize, usize, usize)) {
    let (xs, ys) = (block_rows(a, n, bi, bk), block_rows(a, n, bj, bk));
    let mut yt = [[0.0; 6]; 6];
    for c in 0..6 {
        let y = &ys[c * n..][..6];
        for k in 0..6 {
            yt[k][c] = y[k];
        }
    }
    for (r, tr) in t.iter_mut().enumerate() {
        let x = &xs[r * n..][..6];
        let mut acc = *tr;
        for k in 0..6 {
            for c in 0..6 {
                acc[c] = M::mul_add(-x[k], yt[k][c], acc[c]);
            }
        }
        *tr = acc;
    }
}

/// The envelope Cholesky of [`Envelope::factor`] (`a` row-major n × n, `pattern` the blocks of
/// L that can be nonzero) by 6 × 6 blocks, one per pair of bodies (block Cholesky–Crout):
/// for block column J, L_JJ = chol(A_JJ − Σ_K L_JK L_JKᵀ) and, for every block row I below
/// with L_IJ in the pattern, L_IJ = (A_IJ − Σ_K L_IK L_JKᵀ) L_JJ⁻ᵀ by substitution, K running
/// over the blocks in the pattern of both rows (the others are exact zeros). The element operations are those of the scalar
/// column-by-column Cholesky in another order; whole blocks keep the inner loops at fixed
/// length six (unrolled, in registers) instead of the many short inner products of the scalar
/// form, whose loop overhead dominated.
#[inline(always)]
fn factor_envelope<M: MulAdd>(n: usize, pattern: &[bool], a: &mut [f64]) -> bool {
    let nb = n / 6;
    let nonzero = |i: usize, j: usize| pattern[i * nb + j];
    for j in 0..nb {
        let mut s = [[0.0; 6]; 6];
        load(a, n, j, j, &mut s);
        for k in 0..j {
            if nonzero(j, k) {
                sub_mul_t::<M>(&mut s, a, n, (j, j, k));
            }
        }
        // The diagonal block in row form: the entries of a column below its pivot are
        // independent sums. (Held transposed and run over six lanes like the off-diagonal
        // blocks, it executes fewer instructions but waits longer: benches/README.md.)
        let mut inv = [0.0; 6];
        for c in 0..6 {
            let mut d = s[c][c];
            for v in &s[c][..c] {
                d = M::mul_add(-v, *v, d);
            }
            if !(d > 0.0 && d <= f64::MAX) {
                return false;
            }
            s[c][c] = d.sqrt();
            inv[c] = 1.0 / s[c][c];
            let sc = s[c];
            for sr in s.iter_mut().skip(c + 1) {
                let mut v = sr[c];
                for (x, y) in sr[..c].iter().zip(&sc[..c]) {
                    v = M::mul_add(-x, *y, v);
                }
                sr[c] = v * inv[c];
            }
        }
        store_lower(a, n, j, &s);
        for i in j + 1..nb {
            if !nonzero(i, j) {
                continue;
            }
            // Tᵀ (column c of T in row c), so that the substitution runs over the six rows
            // of T at once: (T − Σ_K L_IK L_JKᵀ)ᵀ = A_IJᵀ − Σ_K L_JK L_IKᵀ.
            let mut t = [[0.0; 6]; 6];
            load_transposed(a, n, i, j, &mut t);
            for k in 0..j {
                if nonzero(i, k) && nonzero(j, k) {
                    sub_mul_t::<M>(&mut t, a, n, (j, i, k));
                }
            }
            // T L_JJ⁻ᵀ column by column, all rows at once: x_c = (t_c − Σ_{c'<c} L_cc' x_c') /
            // L_cc (each element's operations in the order of the row-by-row form).
            for c in 0..6 {
                let mut v = t[c];
                for cp in 0..c {
                    let l = -s[c][cp];
                    for (vr, x) in v.iter_mut().zip(&t[cp]) {
                        *vr = M::mul_add(l, *x, *vr);
                    }
                }
                for (d, vr) in t[c].iter_mut().zip(&v) {
                    *d = vr * inv[c];
                }
            }
            store_transposed(a, n, i, j, &t);
        }
    }
    true
}

/// Both substitutions of [`Envelope::solve`], for one right-hand side: the forward one in
/// gather form with [`dot`]'s four partial sums, the backward one in scatter form along the
/// contiguous rows (both cheaper than the one-lane [`forward`]/[`backward`] of
/// [`Envelope::solve_many`]; instruction counts in `benches/README.md`).
#[inline(always)]
fn solve_one<M: MulAdd>(n: usize, first: &[usize], a: &[f64], x: &mut [f64]) {
    for i in 0..n {
        let fi = first[i];
        let s = dot::<M>(&a[i * n + fi..i * n + i], &x[fi..i]);
        x[i] = (x[i] - s) / a[i * n + i];
    }
    for i in (0..n).rev() {
        x[i] /= a[i * n + i];
        let xi = x[i];
        let fi = first[i];
        for (xk, l) in x[fi..i].iter_mut().zip(&a[i * n + fi..i * n + i]) {
            *xk = M::mul_add(-l, xi, *xk);
        }
    }
}

/// Both substitutions of [`Envelope::solve_many`], dispatched on the lane count.
#[inline(always)]
fn solve_lanes<M: MulAdd>(env: &Envelope, x: &mut [f64], nrhs: usize) {
    let (n, first, a) = (env.n, env.first.as_slice(), env.a.as_slice());
    lanes!(
        nrhs,
        |N| forward::<M, N>(n, first, a, x, N, 0),
        (0..nrhs).for_each(|c| forward::<M, 1>(n, first, a, x, nrhs, c))
    );
    lanes!(
        nrhs,
        |N| backward::<M, N>(env, x, N, 0),
        (0..nrhs).for_each(|c| backward::<M, 1>(env, x, nrhs, c))
    );
}

/// Lanes [c, c + W) of the forward substitution L Y = B of [`Envelope::solve_many`] (rows
/// of `stride` lanes), in gather form: y_i = (b_i − Σ_{k<i} L_ik y_k) / L_ii with the sums in
/// registers, two sets (alternate k) so that consecutive fused multiply-adds do not wait for
/// each other. A block's six rows share their envelope start, so the rows of Y before the block
/// are sliced once per block; the terms of a row are those of one pass from its envelope start
/// (an odd row's last term first, then the pairs in order).
#[inline(always)]
fn forward<M: MulAdd, const W: usize>(
    n: usize,
    first: &[usize],
    a: &[f64],
    x: &mut [f64],
    stride: usize,
    c: usize,
) {
    assert!(c + W <= stride && x.len() >= n * stride && first.len() >= n && a.len() >= n * n);
    for r0 in (0..n).step_by(BLOCK) {
        let fi = first[r0];
        let (done, rest) = x.split_at_mut(r0 * stride);
        let before = &done[fi * stride..];
        let own = &mut rest[..BLOCK * stride];
        for q in 0..BLOCK {
            let i = r0 + q;
            let (off, inside) = a[i * n + fi..][..i - fi].split_at(r0 - fi);
            let (ys, yi) = own.split_at_mut(q * stride);
            let (mut s0, mut s1) = ([0.0; W], [0.0; W]);
            let pairs = inside.chunks_exact(2);
            let rows = ys.chunks_exact(2 * stride);
            if let [l] = pairs.remainder() {
                // Row i − 1, the one left over by the pairs.
                let xk = &rows.remainder()[c..c + W];
                for r in 0..W {
                    s0[r] = M::mul_add(*l, xk[r], s0[r]);
                }
            }
            for (l, xs) in off.chunks_exact(2).zip(before.chunks_exact(2 * stride)) {
                pair::<M, W>(&mut s0, &mut s1, l, xs, stride, c);
            }
            for (l, xs) in pairs.zip(rows) {
                pair::<M, W>(&mut s0, &mut s1, l, xs, stride, c);
            }
            let d = 1.0 / a[i * n + i];
            for (r, t) in yi[c..c + W].iter_mut().enumerate() {
                *t = (*t - (s0[r] + s1[r])) * d;
            }
        }
    }
}

/// Lanes [c, c + W) of the backward substitution Lᵀ X = Y of [`Envelope::solve_many`], in
/// gather form: x_k = (y_k − Σ_{i>k} L_ik x_i) / L_kk, the rows i taken in descending order
/// (those of the blocks in `below`, then the rest of k's own block) into one sum per lane.
/// The terms and their order are those of the scatter form (x_i, once final, subtracted from
/// every row above it, i descending), which loaded and stored every row above for each i; the
/// blocks outside the pattern hold exact zeros and are left out. The terms of the blocks below
/// are gathered block by block for the six rows of block K at once (each row's partial sum
/// kept in its place in X), then the rows of K's own block one after the other.
#[inline(always)]
fn backward<M: MulAdd, const W: usize>(env: &Envelope, x: &mut [f64], stride: usize, c: usize) {
    let (n, a) = (env.n, env.a.as_slice());
    assert!(c + W <= stride && x.len() >= n * stride && a.len() >= n * n);
    for kb in (0..n / BLOCK).rev() {
        let blocks = &env.below[env.below_start[kb]..env.below_start[kb + 1]];
        let (k0, end) = (BLOCK * kb, BLOCK * kb + BLOCK);
        let (upto, after) = x.split_at_mut(end * stride);
        let own = &mut upto[k0 * stride..];
        for &ib in blocks {
            let rows = &after[(BLOCK * ib - end) * stride..][..BLOCK * stride];
            let l = &a[BLOCK * ib * n + k0..][..(BLOCK - 1) * n + BLOCK];
            for q in (0..BLOCK).rev() {
                let xk = &mut own[q * stride + c..][..W];
                let mut acc = [0.0; W];
                acc.copy_from_slice(xk);
                for r in (0..BLOCK).rev() {
                    gather::<M, W>(&mut acc, l[r * n + q], &rows[r * stride + c..][..W]);
                }
                xk.copy_from_slice(&acc);
            }
        }
        let l = &a[k0 * n + k0..][..(BLOCK - 1) * n + BLOCK];
        for q in (0..BLOCK).rev() {
            let (xk, later) = own.split_at_mut((q + 1) * stride);
            let xk = &mut xk[q * stride + c..][..W];
            let mut acc = [0.0; W];
            acc.copy_from_slice(xk);
            for j in (q + 1..BLOCK).rev() {
                let xs = &later[(j - q - 1) * stride + c..][..W];
                gather::<M, W>(&mut acc, l[j * n + q], xs);
            }
            let d = 1.0 / l[q * n + q];
            for (t, v) in xk.iter_mut().zip(&acc) {
                *t = v * d;
            }
        }
    }
}

/// s₀ += l₀ x_k, s₁ += l₁ x_(k+1), lane by lane, for the rows k, k + 1 in `xs` (two terms of
/// [`forward`]).
#[inline(always)]
fn pair<M: MulAdd, const W: usize>(
    s0: &mut [f64; W],
    s1: &mut [f64; W],
    l: &[f64],
    xs: &[f64],
    stride: usize,
    c: usize,
) {
    let (x0, x1) = (&xs[c..c + W], &xs[stride + c..stride + c + W]);
    for r in 0..W {
        s0[r] = M::mul_add(l[0], x0[r], s0[r]);
        s1[r] = M::mul_add(l[1], x1[r], s1[r]);
    }
}

/// acc −= l xᵢ, lane by lane (one term of [`backward`]).
#[inline(always)]
fn gather<M: MulAdd, const W: usize>(acc: &mut [f64; W], l: f64, xi: &[f64]) {
    for r in 0..W {
        acc[r] = M::mul_add(-l, xi[r], acc[r]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// The block pattern of an arrow of 5 blocks: two chains of two blocks each and a last block
    /// coupled to the end of each chain (the hand's fingers and object).
    fn arrow(i: usize, j: usize) -> bool {
        let (i, j) = (i.max(j), i.min(j));
        i == j || (i == 1 && j == 0) || (i == 3 && j == 2) || (i == 4 && (j == 1 || j == 3))
    }

    /// Copies the envelope part of the lower triangle of `dense` into `env`.
    fn assemble(env: &mut Envelope, dense: &DMatrix<f64>) {
        let n = env.dim();
        for i in 0..n {
            for j in env.first()[i]..=i {
                env.storage_mut()[i * n + j] = dense[(i, j)];
            }
        }
    }

    /// The factor in `env` equals the dense Cholesky factor `l` entry by entry.
    fn assert_factor_is(env: &Envelope, l: &DMatrix<f64>) {
        for i in 0..env.dim() {
            for j in 0..=i {
                assert!((env.get(i, j) - l[(i, j)]).abs() < 1e-12, "L[{i}][{j}]");
            }
        }
    }

    /// Two dense 6 × 6 blocks coupled only through a third: the envelope factor and solves
    /// against nalgebra's dense Cholesky, on both paths.
    #[test]
    fn matches_the_dense_cholesky() {
        let n = 18;
        let first: Vec<usize> = (0..n)
            .map(|i| if i < 12 { 6 * (i / 6) } else { 0 })
            .collect();
        let inside = |i: usize, j: usize| i.min(j) >= first[i.max(j)];
        let b = DMatrix::from_fn(n, n, |i, j| {
            if inside(i, j) {
                ((i * 5 + j * 3) % 13) as f64 / 13.0 - 0.45
            } else {
                0.0
            }
        });
        let mut dense = DMatrix::from_fn(n, n, |i, j| {
            if inside(i, j) {
                (b[(i, j)] + b[(j, i)]) / 2.0
            } else {
                0.0
            }
        });
        dense += DMatrix::identity(n, n) * 4.0;
        let l = dense.clone().cholesky().unwrap().l();
        let rhs = DVector::from_fn(n, |i, _| i as f64 - 5.0);
        for simd in [true, false] {
            let mut env = Envelope::new(first.clone());
            env.set_simd(simd);
            assemble(&mut env, &dense);
            assert!(env.factor());
            assert_factor_is(&env, &l);
            let mut x: Vec<f64> = rhs.iter().copied().collect();
            env.solve(&mut x);
            assert!((&dense * DVector::from_column_slice(&x) - &rhs).amax() < 1e-10);
            let mut many: Vec<f64> = rhs.iter().flat_map(|v| [*v, 1.0, -v, 0.0]).collect();
            env.solve_many(&mut many, 4);
            for i in 0..n {
                assert!(
                    (many[4 * i] - x[i]).abs() < 1e-12 && (many[4 * i + 2] + x[i]).abs() < 1e-12
                );
            }
        }
        let mut bad = Envelope::new(first);
        assert!(!bad.factor(), "the zero matrix is not positive definite");
    }

    /// Three blocks all coupled (a finger of the hand): the off-diagonal block (2, 1) takes the
    /// update through block 0 before its substitution. The factor equals the dense Cholesky,
    /// on both paths.
    #[test]
    fn a_full_chain_matches_the_dense_cholesky() {
        let n = 18;
        let dense = DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                7.0
            } else {
                ((i * 3 + j * 3 + 2 * i * j) % 13) as f64 / 13.0 - 0.5
            }
        });
        let l = dense.clone().cholesky().unwrap().l();
        for simd in [true, false] {
            let mut env = Envelope::with_blocks(3, |_, _| true);
            env.set_simd(simd);
            assemble(&mut env, &dense);
            assert!(env.factor());
            assert_factor_is(&env, &l);
        }
    }

    /// An arrow of two chains of two blocks each and a last block coupled to the end of each
    /// chain (the hand's fingers and object): the blocks between are zero in the factor too.
    /// The factor that skips them equals, bit for bit, the one over the whole envelope, and
    /// both equal the dense Cholesky.
    #[test]
    fn skipped_zero_blocks_change_nothing() {
        let (nb, couples) = (5, arrow);
        let sparse = Envelope::with_blocks(nb, couples);
        let n = 6 * nb;
        assert_eq!(
            sparse.first()[24],
            6,
            "the last block's envelope starts at block 1"
        );
        assert!(
            !sparse.pattern[4 * nb + 2],
            "block (4, 2) stays zero: no fill"
        );
        let mut whole = Envelope::new(sparse.first().to_vec());
        let dense = DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                8.0
            } else if couples(i / 6, j / 6) {
                ((i * 7 + j * 7 + i * j) % 11) as f64 / 11.0 - 0.5
            } else {
                0.0
            }
        });
        let l = dense.clone().cholesky().unwrap().l();
        for simd in [true, false] {
            let mut sparse = sparse.clone();
            sparse.set_simd(simd);
            whole.set_simd(simd);
            for env in [&mut sparse, &mut whole] {
                assemble(env, &dense);
                assert!(env.factor());
            }
            for i in 0..n {
                for j in 0..=i {
                    assert_eq!(sparse.get(i, j).to_bits(), whole.get(i, j).to_bits());
                    assert!((sparse.get(i, j) - l[(i, j)]).abs() < 1e-12, "L[{i}][{j}]");
                }
            }
            assert_eq!(sparse.get(25, 13), 0.0);
        }
    }

    /// Many right-hand sides at once (the lane counts the controller and the fallback use,
    /// and a single one) on an arrow whose last block skips the blocks between: every column
    /// equals its own single solve and the dense solution, on both paths.
    #[test]
    fn many_lanes_match_the_single_and_dense_solves() {
        let (nb, couples) = (5, arrow);
        let n = 6 * nb;
        let dense = DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                9.0
            } else if couples(i / 6, j / 6) {
                ((i * 5 + j * 5 + 3 * i * j) % 13) as f64 / 13.0 - 0.5
            } else {
                0.0
            }
        });
        for simd in [true, false] {
            let mut env = Envelope::with_blocks(nb, couples);
            env.set_simd(simd);
            assemble(&mut env, &dense);
            assert!(env.factor());
            for nrhs in [1, 3, 4, 8, 20] {
                let rhs = |i: usize, c: usize| ((i * 7 + c * 11) % 17) as f64 - 8.0;
                let mut many: Vec<f64> = (0..n * nrhs).map(|k| rhs(k / nrhs, k % nrhs)).collect();
                env.solve_many(&mut many, nrhs);
                for c in 0..nrhs {
                    let b = DVector::from_fn(n, |i, _| rhs(i, c));
                    let mut one: Vec<f64> = b.iter().copied().collect();
                    env.solve(&mut one);
                    let exact = dense.clone().cholesky().unwrap().solve(&b);
                    for i in 0..n {
                        let x = many[i * nrhs + c];
                        assert!(
                            (x - one[i]).abs() <= 1e-12 * (1.0 + x.abs()),
                            "{nrhs} {c} {i}"
                        );
                        assert!(
                            (x - exact[i]).abs() <= 1e-10 * (1.0 + x.abs()),
                            "{nrhs} {c} {i}"
                        );
                    }
                }
            }
        }
    }
}
