//! The wrench map Ḡ = [G T] (16) stored column by column as body blocks, and the symmetric
//! matrices built from it — Ḡ K̄ Ḡᵀ of the K̄-weighted right inverse (21) and the matrix
//! M + h D + h² K of the linearly implicit dynamics step — assembled in the envelope of the
//! hand's bodies and factored by the envelope (profile) Cholesky of
//! [`tendon_core::linalg::envelope`].
//!
//! Every column of Ḡ touches at most [`MAX_BLOCKS`] bodies (a connection two, a tendon the
//! phalanges it crosses), so Ḡ K̄ Ḡᵀ couples body a and body b only when some column touches
//! both. With the bodies numbered finger by finger and the object last, row i of such a matrix
//! is zero left of `first[i]`, the first row of the lowest-numbered body coupled to body(i), and
//! the Cholesky factor L keeps that envelope (no fill outside it): each finger is a dense
//! 18 × 18 block and only the six object rows reach across the fingers. On the default hand this
//! is about 1/6 of the dense factorization's work. The factorization runs by 6 × 6 body blocks.

use nalgebra::{DMatrix, Matrix3, Vector3};
use std::ops::{Deref, DerefMut};
use tendon_core::lanes;
use tendon_core::linalg::envelope;
use tendon_core::linalg::kernels::{Fused, MulAdd, Plain, simd_available, with_simd};

/// Most bodies one column of Ḡ touches.
pub const MAX_BLOCKS: usize = 4;

/// One column of Ḡ: the unit wrench (force, moment about the barycentre, {P}) on each body it
/// touches.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Column {
    /// Number of bodies touched.
    pub len: usize,
    /// The bodies touched.
    pub body: [usize; MAX_BLOCKS],
    /// The 6-vector of each body touched.
    pub wrench: [[f64; 6]; MAX_BLOCKS],
}

impl Column {
    /// Adds the wrench (`f`, `m`) on body `b` (merged with an existing block of `b`).
    ///
    /// # Panics
    /// When a column would touch more than [`MAX_BLOCKS`] bodies (a hand-model invariant:
    /// [`super::hand::Hand::build`] routes every tendon over at most three phalanges).
    pub fn add(&mut self, b: usize, f: &Vector3<f64>, m: &Vector3<f64>) {
        let slot = match self.body[..self.len].iter().position(|&x| x == b) {
            Some(s) => s,
            None => {
                assert!(
                    self.len < MAX_BLOCKS,
                    "a column of Ḡ touches too many bodies"
                );
                self.body[self.len] = b;
                self.wrench[self.len] = [0.0; 6];
                self.len += 1;
                self.len - 1
            }
        };
        let w = &mut self.wrench[slot];
        for a in 0..3 {
            w[a] += f[a];
            w[3 + a] += m[a];
        }
    }

    /// gᵀ x for a vector `x` of 6 entries per body.
    #[inline]
    pub fn dot(&self, x: &[f64]) -> f64 {
        let mut s = 0.0;
        for (b, w) in self.body[..self.len].iter().zip(&self.wrench) {
            let xb = &x[6 * b..6 * b + 6];
            s += w.iter().zip(xb).map(|(p, q)| p * q).sum::<f64>();
        }
        s
    }

    /// y += a g.
    #[inline]
    pub fn axpy(&self, a: f64, y: &mut [f64]) {
        for (b, w) in self.body[..self.len].iter().zip(&self.wrench) {
            for (yi, wi) in y[6 * b..6 * b + 6].iter_mut().zip(w) {
                *yi += a * wi;
            }
        }
    }
}

/// Ḡ (6n × (s + r)) by columns.
#[derive(Debug, Clone, PartialEq)]
pub struct SparseGbar {
    /// Rows 6n.
    pub rows: usize,
    /// The s + r columns.
    pub cols: Vec<Column>,
}

impl SparseGbar {
    /// An all-zero Ḡ of `bodies` bodies and `cols` columns.
    pub fn new(bodies: usize, cols: usize) -> Self {
        SparseGbar {
            rows: 6 * bodies,
            cols: vec![Column::default(); cols],
        }
    }

    /// Clears every column.
    pub fn clear(&mut self) {
        for c in &mut self.cols {
            c.len = 0;
        }
    }

    /// Entry (row, col).
    pub fn get(&self, row: usize, col: usize) -> f64 {
        let c = &self.cols[col];
        c.body[..c.len]
            .iter()
            .position(|&b| b == row / 6)
            .map_or(0.0, |s| c.wrench[s][row % 6])
    }

    /// For every column a in order, calls `f(a, gₐᵀ X)` with X of `nrhs` columns stored row by
    /// row (`x[i * nrhs + r]`); `buf` holds the `nrhs` products when `nrhs` is not one of the
    /// lane counts the `lanes!` macro unrolls.
    pub fn tmul_many(
        &self,
        x: &[f64],
        nrhs: usize,
        buf: &mut [f64],
        mut f: impl FnMut(usize, &[f64]),
    ) {
        /// All columns with N lanes at once, the products in registers.
        #[inline(always)]
        fn whole<M: MulAdd, const N: usize>(
            cols: &[Column],
            x: &[f64],
            f: &mut impl FnMut(usize, &[f64]),
        ) {
            for (a, g) in cols.iter().enumerate() {
                let mut out = [0.0; N];
                column_lanes::<M, N>(g, x, N, 0, &mut out);
                f(a, &out);
            }
        }
        /// Any lane count, one lane at a time into `buf`.
        #[inline(always)]
        fn each<M: MulAdd>(
            cols: &[Column],
            x: &[f64],
            nrhs: usize,
            buf: &mut [f64],
            f: &mut impl FnMut(usize, &[f64]),
        ) {
            for (a, g) in cols.iter().enumerate() {
                for c in 0..nrhs {
                    column_lanes::<M, 1>(g, x, nrhs, c, &mut buf[c..c + 1]);
                }
                f(a, &buf[..nrhs]);
            }
        }
        /// The lane dispatch.
        #[inline(always)]
        fn run<M: MulAdd>(
            cols: &[Column],
            x: &[f64],
            nrhs: usize,
            buf: &mut [f64],
            f: &mut impl FnMut(usize, &[f64]),
        ) {
            lanes!(
                nrhs,
                |N| whole::<M, N>(cols, x, f),
                each::<M>(cols, x, nrhs, buf, f)
            )
        }
        if simd_available() {
            with_simd(
                #[inline(always)]
                || run::<Fused>(&self.cols, x, nrhs, buf, &mut f),
            );
        } else {
            run::<Plain>(&self.cols, x, nrhs, buf, &mut f);
        }
    }

    /// The dense matrix (tests and diagnostics).
    pub fn to_dense(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.rows, self.cols.len(), |i, j| self.get(i, j))
    }
}

/// Ḡ K̄ Ḡᵀ (and M + h D + h² K) in the envelope of the hand's bodies: the generic envelope
/// Cholesky of [`tendon_core::linalg::envelope`] (reached through `Deref`: `factor`, `solve`,
/// `solve_many`, `get`) with the assembly from body-block columns of Ḡ.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope(envelope::Envelope);

impl Deref for Envelope {
    type Target = envelope::Envelope;
    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

impl DerefMut for Envelope {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut self.0
    }
}

impl Envelope {
    /// The envelope of the matrices Σ k g gᵀ over columns touching the body sets `columns`
    /// (`bodies` bodies, 6 rows each): block (I, J) is nonzero where some column touches both
    /// bodies (and the diagonal); the blocks inside the envelope that stay zero in the factor
    /// (a finger's first phalanges in the object's rows) are skipped.
    pub fn for_columns<'a>(bodies: usize, columns: impl IntoIterator<Item = &'a [usize]>) -> Self {
        let mut touch = vec![false; bodies * bodies];
        for set in columns {
            for &b in set {
                for &c in set {
                    touch[b * bodies + c] = true;
                }
            }
        }
        Envelope(envelope::Envelope::with_blocks(bodies, |i, j| {
            touch[i * bodies + j]
        }))
    }

    /// Zeroes the matrix (every row through the end of its diagonal block, which
    /// [`Envelope::add_outers`] fills whole).
    pub fn clear(&mut self) {
        let n = self.0.dim();
        for i in 0..n {
            let (start, end) = (self.0.first()[i], 6 * (i / 6) + 6);
            self.0.storage_mut()[i * n + start..i * n + end].fill(0.0);
        }
    }

    /// Adds k g gᵀ for every column g of `cols` with its weight k of `weights` (zero weights
    /// skipped). Consecutive columns touching the same bodies (the components of one
    /// connection) are summed block by block in registers before one pass over the matrix.
    /// Plain loops, no iterator adapters: their closures would be compiled outside the AVX2/FMA
    /// function of [`with_simd`].
    pub fn add_outers(&mut self, cols: &[Column], weights: &[f64]) {
        /// The runs of columns with one body set.
        #[inline(always)]
        fn all<M: MulAdd>(n: usize, a: &mut [f64], cols: &[Column], weights: &[f64]) {
            let len = cols.len().min(weights.len());
            let mut start = 0;
            while start < len {
                let g0 = &cols[start];
                let mut end = start + 1;
                while end < len && same_bodies(&cols[end], g0) {
                    end += 1;
                }
                add_outer_run::<M>(n, a, &cols[start..end], &weights[start..end]);
                start = end;
            }
        }
        let (n, simd) = (self.0.dim(), self.0.simd());
        let a = self.0.storage_mut();
        if simd {
            with_simd(
                #[inline(always)]
                || all::<Fused>(n, a, cols, weights),
            );
        } else {
            all::<Plain>(n, a, cols, weights);
        }
    }

    /// Adds the mass block blkdiag(m I, J) of body `b`.
    pub fn add_mass(&mut self, b: usize, m: f64, j: &Matrix3<f64>) {
        let n = self.0.dim();
        let a = self.0.storage_mut();
        for r in 0..3 {
            let i = 6 * b + r;
            a[i * n + i] += m;
            for c in 0..=r {
                let (ii, jj) = (6 * b + 3 + r, 6 * b + 3 + c);
                a[ii * n + jj] += j[(r, c)];
            }
        }
    }
}

/// Whether two columns touch the same bodies in the same order (element by element: a slice
/// comparison is a call to `memcmp`).
#[inline(always)]
fn same_bodies(a: &Column, b: &Column) -> bool {
    a.len == b.len && (0..a.len).all(|i| a.body[i] == b.body[i])
}

/// Adds Σ k g gᵀ over a run of columns touching the same bodies in the same order to the
/// blocks on and below the block diagonal of the row-major n × n matrix `a`: each block is
/// summed over the run in registers, then added whole (six-wide rows keep the inner loops at a
/// fixed length; what a diagonal block gets above its diagonal is never read).
#[inline(always)]
fn add_outer_run<M: MulAdd>(n: usize, a: &mut [f64], run: &[Column], weights: &[f64]) {
    let g0 = &run[0];
    for p in 0..g0.len {
        let bp = g0.body[p];
        for q in 0..g0.len {
            let bq = g0.body[q];
            if bq > bp {
                continue;
            }
            // In a diagonal block rows 0-3 stop at column 3 (their entries above the diagonal
            // are never read): one vector each.
            let diag = bq == bp;
            let mut block = [[0.0; 6]; 6];
            for (g, &k) in run.iter().zip(weights) {
                if k == 0.0 {
                    continue;
                }
                let (wp, wq) = (&g.wrench[p], &g.wrench[q]);
                for (r, (br, &x)) in block.iter_mut().zip(wp).enumerate() {
                    let kx = k * x;
                    let width = if diag && r < 4 { 4 } else { 6 };
                    for (e, &y) in br[..width].iter_mut().zip(&wq[..width]) {
                        *e = M::mul_add(kx, y, *e);
                    }
                }
            }
            let rows = envelope::block_rows_mut(a, n, bp, bq);
            for (r, br) in block.iter().enumerate() {
                let row = &mut rows[r * n..][..6];
                for (e, &y) in row.iter_mut().zip(br) {
                    *e += y;
                }
            }
        }
    }
}

/// Lanes [c, c + W) of gᵀ X (rows of X of `stride` lanes) into `out`, the sums in registers
/// (two sets, even and odd coordinates, so that consecutive fused multiply-adds do not wait
/// for each other).
#[inline(always)]
fn column_lanes<M: MulAdd, const W: usize>(
    g: &Column,
    x: &[f64],
    stride: usize,
    c: usize,
    out: &mut [f64],
) {
    assert!(c + W <= stride);
    let (mut s0, mut s1) = ([0.0; W], [0.0; W]);
    for (b, w) in g.body[..g.len].iter().zip(&g.wrench) {
        // The body's six rows, one bounds check for all of them.
        let rows = &x[6 * b * stride..][..6 * stride];
        for e in 0..3 {
            let x0 = &rows[2 * e * stride + c..][..W];
            let x1 = &rows[(2 * e + 1) * stride + c..][..W];
            for r in 0..W {
                s0[r] = M::mul_add(w[2 * e], x0[r], s0[r]);
                s1[r] = M::mul_add(w[2 * e + 1], x1[r], s1[r]);
            }
        }
    }
    for (r, o) in out[..W].iter_mut().enumerate() {
        *o = s0[r] + s1[r];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Random columns over 4 bodies with the pattern of a two-body chain and a lone body.
    fn columns(seed: &[f64]) -> Vec<Column> {
        let sets: [&[usize]; 6] = [&[0], &[0, 1], &[1, 2], &[0, 1, 2], &[2, 3], &[3]];
        let mut it = seed.iter().cycle();
        let mut cols = Vec::new();
        for rep in 0..4 {
            for set in sets {
                let mut c = Column::default();
                for &b in set {
                    let f = Vector3::new(*it.next().unwrap(), *it.next().unwrap(), rep as f64);
                    let m = Vector3::new(*it.next().unwrap(), 1.0, *it.next().unwrap());
                    c.add(b, &f, &m);
                }
                cols.push(c);
            }
        }
        cols
    }

    proptest! {
        #[test]
        fn envelope_cholesky_matches_the_dense_solve(
            seed in proptest::collection::vec(-1.0f64..1.0, 40),
            k in proptest::collection::vec(0.1f64..10.0, 24),
            b in proptest::collection::vec(-1.0f64..1.0, 24),
        ) {
            let cols = columns(&seed);
            let sets: Vec<Vec<usize>> = cols.iter().map(|c| c.body[..c.len].to_vec()).collect();
            let mut env = Envelope::for_columns(4, sets.iter().map(|s| s.as_slice()));
            let mut g = SparseGbar::new(4, cols.len());
            g.cols.clone_from(&cols);
            let gd = g.to_dense();
            let mut dense = DMatrix::zeros(24, 24);
            for (j, c) in cols.iter().enumerate() {
                env.add_outers(std::slice::from_ref(c), &[k[j % k.len()]]);
                dense += k[j % k.len()] * gd.column(j) * gd.column(j).transpose();
            }
            // All columns at once, ordered so that columns with one body set form runs (summed
            // in registers), some weights zero: the same matrix.
            let mut order: Vec<usize> = (0..cols.len()).collect();
            order.sort_by_key(|&j| sets[j].clone());
            let run_cols: Vec<Column> = order.iter().map(|&j| cols[j]).collect();
            let mut run_w: Vec<f64> = order.iter().map(|&j| k[j % k.len()]).collect();
            let mut runs = Envelope::for_columns(4, sets.iter().map(|s| s.as_slice()));
            runs.add_outers(&run_cols, &run_w);
            run_w.iter_mut().step_by(3).for_each(|w| *w = 0.0);
            let mut skipped = runs.clone();
            skipped.clear();
            skipped.add_outers(&run_cols, &run_w);
            for i in 0..24 {
                for j in 0..=i {
                    prop_assert!((runs.get(i, j) - dense[(i, j)]).abs() < 1e-12);
                    let mut d = dense[(i, j)];
                    for (&col, w) in order.iter().zip(&run_w) {
                        if *w == 0.0 {
                            d -= k[col % k.len()] * gd[(i, col)] * gd[(j, col)];
                        }
                    }
                    prop_assert!((skipped.get(i, j) - d).abs() < 1e-11);
                }
            }
            let jm = Matrix3::new(2.0, 0.1, 0.0, 0.1, 1.5, 0.2, 0.0, 0.2, 1.0);
            for body in 0..4 {
                env.add_mass(body, 1.0, &jm);
                let mut blk = DMatrix::zeros(6, 6);
                blk.view_mut((0, 0), (3, 3)).fill_with_identity();
                blk.view_mut((3, 3), (3, 3)).copy_from(&jm);
                let mut v = dense.view_mut((6 * body, 6 * body), (6, 6));
                v += blk;
            }
            for i in 0..24 {
                for j in 0..=i {
                    prop_assert!((env.get(i, j) - dense[(i, j)]).abs() < 1e-12);
                }
            }
            // The path without fused multiply-adds, for comparison below.
            let mut plain = env.clone();
            plain.set_simd(false);
            prop_assert!(env.factor());
            prop_assert!(plain.factor());
            let mut x = b.clone();
            env.solve(&mut x);
            let mut xp = b.clone();
            plain.solve(&mut xp);
            let mut manyp: Vec<f64> = (0..24).flat_map(|i| [b[i], 1.0, -b[i], 2.0]).collect();
            plain.solve_many(&mut manyp, 4);
            for i in 0..24 {
                prop_assert!((xp[i] - x[i]).abs() <= 1e-9 * (1.0 + x[i].abs()));
                prop_assert!((manyp[4 * i] - x[i]).abs() <= 1e-9 * (1.0 + x[i].abs()));
            }
            let r = &dense * DMatrix::from_column_slice(24, 1, &x)
                - DMatrix::from_column_slice(24, 1, &b);
            prop_assert!(r.amax() < 1e-9, "{}", r.amax());
            // Three right-hand sides at once give the single solves.
            let mut many: Vec<f64> = (0..24).flat_map(|i| [b[i], 1.0, -b[i]]).collect();
            env.solve_many(&mut many, 3);
            let mut ones = vec![1.0; 24];
            env.solve(&mut ones);
            for i in 0..24 {
                prop_assert!((many[3 * i] - x[i]).abs() < 1e-12);
                prop_assert!((many[3 * i + 1] - ones[i]).abs() < 1e-12);
                prop_assert!((many[3 * i + 2] + x[i]).abs() < 1e-12);
            }
            // Four right-hand sides (the fixed-lane kernels) give the single solves too.
            let mut four: Vec<f64> = (0..24).flat_map(|i| [b[i], 1.0, -b[i], 2.0]).collect();
            env.solve_many(&mut four, 4);
            for i in 0..24 {
                prop_assert!((four[4 * i] - x[i]).abs() < 1e-12);
                prop_assert!((four[4 * i + 1] - ones[i]).abs() < 1e-12);
                prop_assert!((four[4 * i + 2] + x[i]).abs() < 1e-12);
                prop_assert!((four[4 * i + 3] - 2.0 * ones[i]).abs() < 1e-12);
            }
            // Column products, one, two and four right-hand sides.
            let y: Vec<f64> = (0..24).map(|i| i as f64).collect();
            let two: Vec<f64> = y.iter().flat_map(|v| [*v, -2.0 * v]).collect();
            let mut buf = [0.0; 2];
            g.tmul_many(&two, 2, &mut buf, |a, p| {
                let d = cols[a].dot(&y);
                assert!((p[0] - d).abs() < 1e-9 && (p[1] + 2.0 * d).abs() < 1e-9);
            });
            let quad: Vec<f64> = y.iter().flat_map(|v| [*v, -2.0 * v, 0.0, 1.0]).collect();
            let mut buf4 = [0.0; 4];
            let unit: Vec<f64> = vec![1.0; 24];
            g.tmul_many(&quad, 4, &mut buf4, |a, p| {
                let (d, o) = (cols[a].dot(&y), cols[a].dot(&unit));
                assert!((p[0] - d).abs() < 1e-9 && (p[1] + 2.0 * d).abs() < 1e-9);
                assert!(p[2] == 0.0 && (p[3] - o).abs() < 1e-9);
            });
            for (j, c) in cols.iter().enumerate() {
                let d: f64 = (0..24).map(|i| gd[(i, j)] * y[i]).sum();
                prop_assert!((c.dot(&y) - d).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn singular_matrices_are_refused() {
        let mut c = Column::default();
        c.add(0, &Vector3::x(), &Vector3::zeros());
        let mut env = Envelope::for_columns(1, [&[0usize][..]]);
        env.add_outers(std::slice::from_ref(&c), &[1.0]);
        assert!(!env.factor());
    }
}
