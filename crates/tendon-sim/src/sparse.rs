//! The wrench map Ḡ = [G T] (16) stored column by column as body blocks, and the symmetric
//! matrices built from it — Ḡ K̄ Ḡᵀ of the K̄-weighted right inverse (21) and the matrix
//! M + h D + h² K of the linearly implicit dynamics step — factored by an envelope (profile)
//! Cholesky.
//!
//! Every column of Ḡ touches at most [`MAX_BLOCKS`] bodies (a connection two, a tendon the
//! phalanges it crosses), so Ḡ K̄ Ḡᵀ couples body a and body b only when some column touches
//! both. With the bodies numbered finger by finger and the object last, row i of such a matrix
//! is zero left of `first[i]`, the first row of the lowest-numbered body coupled to body(i), and
//! the Cholesky factor L keeps that envelope (no fill outside it): each finger is a dense
//! 18 × 18 block and only the six object rows reach across the fingers. On the default hand this
//! is about 1/6 of the dense factorization's work. The factorization runs by 6 × 6 body blocks.

use nalgebra::{DMatrix, Matrix3, Vector3};
use tendon_core::kernels::{Fused, MulAdd, Plain, dot, simd_available, with_simd};

/// Evaluates `$whole` with the lane count `$nrhs` as the constant `N` when it is a multiple
/// of four up to 32 (the right-hand sides of a row then fit in registers), `$each` otherwise.
/// Used inside `#[inline(always)]` functions run by [`with_simd`] (a closure with more in it
/// than one call is not always inlined into the AVX2/FMA function).
macro_rules! lanes {
    ($nrhs:expr, |$n:ident| $whole:expr, $each:expr) => {
        lanes!(@arms $nrhs, $n, $whole, $each; 4 8 12 16 20 24 28 32)
    };
    (@arms $nrhs:expr, $n:ident, $whole:expr, $each:expr; $($k:literal)*) => {
        match $nrhs {
            $($k => {
                const $n: usize = $k;
                $whole
            })*
            _ => $each,
        }
    };
}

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
    pub fn dot(&self, x: &[f64]) -> f64 {
        let mut s = 0.0;
        for (b, w) in self.body[..self.len].iter().zip(&self.wrench) {
            let xb = &x[6 * b..6 * b + 6];
            s += w.iter().zip(xb).map(|(p, q)| p * q).sum::<f64>();
        }
        s
    }

    /// y += a g.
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
    /// lane counts of [`lanes!`].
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

/// A symmetric positive definite matrix with a fixed envelope, factored in place as L Lᵀ.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    n: usize,
    first: Vec<usize>,
    /// Row-major lower triangle (entries left of `first[i]` unused).
    a: Vec<f64>,
    /// Whether the AVX2/FMA kernels run ([`tendon_core::kernels::simd_available`]).
    simd: bool,
}

impl Envelope {
    /// The envelope of the matrices Σ k g gᵀ over columns touching the body sets `columns`
    /// (`bodies` bodies, 6 rows each).
    pub fn for_columns<'a>(bodies: usize, columns: impl IntoIterator<Item = &'a [usize]>) -> Self {
        let mut low: Vec<usize> = (0..bodies).collect();
        for set in columns {
            if let Some(&m) = set.iter().min() {
                for &b in set {
                    low[b] = low[b].min(m);
                }
            }
        }
        let n = 6 * bodies;
        Envelope {
            n,
            first: (0..n).map(|i| 6 * low[i / 6]).collect(),
            a: vec![0.0; n * n],
            simd: simd_available(),
        }
    }

    /// Dimension.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Zeroes the matrix (every row through the end of its diagonal block, which
    /// [`Envelope::add_outers`] fills whole).
    pub fn clear(&mut self) {
        for i in 0..self.n {
            let end = 6 * (i / 6) + 6;
            self.a[i * self.n + self.first[i]..i * self.n + end].fill(0.0);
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
        let (n, a) = (self.n, self.a.as_mut_slice());
        if self.simd {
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
        for r in 0..3 {
            let i = 6 * b + r;
            self.a[i * self.n + i] += m;
            for c in 0..=r {
                let (ii, jj) = (6 * b + 3 + r, 6 * b + 3 + c);
                self.a[ii * self.n + jj] += j[(r, c)];
            }
        }
    }

    /// Entry (i, j) of the lower triangle as assembled (before [`Envelope::factor`]).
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
        let (n, first, a) = (self.n, &self.first, &mut self.a);
        if self.simd {
            with_simd(
                #[inline(always)]
                || factor_envelope::<Fused>(n, first, a),
            )
        } else {
            factor_envelope::<Plain>(n, first, a)
        }
    }

    /// Solves A X = B in place for `nrhs` right-hand sides stored row by row (`x[i * nrhs + r]`
    /// is row i of column r), after [`Envelope::factor`]; the inner loops run over the
    /// right-hand sides.
    pub fn solve_many(&self, x: &mut [f64], nrhs: usize) {
        let (n, first, a) = (self.n, self.first.as_slice(), self.a.as_slice());
        if self.simd {
            with_simd(
                #[inline(always)]
                || solve_lanes::<Fused>(n, first, a, x, nrhs),
            );
        } else {
            solve_lanes::<Plain>(n, first, a, x, nrhs);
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
            let mut block = [[0.0; 6]; 6];
            for (g, &k) in run.iter().zip(weights) {
                if k == 0.0 {
                    continue;
                }
                let (wp, wq) = (&g.wrench[p], &g.wrench[q]);
                for (br, &x) in block.iter_mut().zip(wp) {
                    let kx = k * x;
                    for (e, &y) in br.iter_mut().zip(wq) {
                        *e = M::mul_add(kx, y, *e);
                    }
                }
            }
            for (r, br) in block.iter().enumerate() {
                let row = &mut a[(6 * bp + r) * n + 6 * bq..][..6];
                for (e, &y) in row.iter_mut().zip(br) {
                    *e += y;
                }
            }
        }
    }
}

/// A 6 × 6 block (one body's coordinates against another's), row-major.
type Block = [[f64; 6]; 6];

/// Copies block (`bi`, `bj`) of the row-major n × n matrix `a` into `m`.
#[inline(always)]
fn load(a: &[f64], n: usize, bi: usize, bj: usize, m: &mut Block) {
    for (r, row) in m.iter_mut().enumerate() {
        let src = &a[(6 * bi + r) * n + 6 * bj..][..6];
        for (d, v) in row.iter_mut().zip(src) {
            *d = *v;
        }
    }
}

/// Writes block (`bi`, `bj`); of a diagonal block only the lower triangle.
#[inline(always)]
fn store(a: &mut [f64], n: usize, bi: usize, bj: usize, m: &Block) {
    for (r, row) in m.iter().enumerate() {
        let width = if bi == bj { r + 1 } else { 6 };
        let dst = &mut a[(6 * bi + r) * n + 6 * bj..][..width];
        for (d, v) in dst.iter_mut().zip(row) {
            *d = *v;
        }
    }
}

/// t −= X Yᵀ for the blocks X = (`bi`, `bk`) and Y = (`bj`, `bk`) of `a`: Yᵀ by rows, then
/// rank-one updates t −= X[:, k] Yᵀ[k, :], each row of t a register pair over the six k.
#[inline(always)]
fn sub_mul_t<M: MulAdd>(t: &mut Block, a: &[f64], n: usize, (bi, bj, bk): (usize, usize, usize)) {
    let mut yt = [[0.0; 6]; 6];
    for c in 0..6 {
        let y = &a[(6 * bj + c) * n + 6 * bk..][..6];
        for k in 0..6 {
            yt[k][c] = y[k];
        }
    }
    for (r, tr) in t.iter_mut().enumerate() {
        let x = &a[(6 * bi + r) * n + 6 * bk..][..6];
        let mut acc = *tr;
        for k in 0..6 {
            for c in 0..6 {
                acc[c] = M::mul_add(-x[k], yt[k][c], acc[c]);
            }
        }
        *tr = acc;
    }
}

/// The envelope Cholesky of [`Envelope::factor`] (`a` row-major n × n, row i from `first[i]`,
/// which is a multiple of six) by 6 × 6 blocks, one per pair of bodies (block Cholesky–Crout):
/// for block column J, L_JJ = chol(A_JJ − Σ_K L_JK L_JKᵀ) and, for every block row I below
/// whose envelope reaches J, L_IJ = (A_IJ − Σ_K L_IK L_JKᵀ) L_JJ⁻ᵀ by substitution, K running
/// over the blocks inside both envelopes. The element operations are those of the scalar
/// column-by-column Cholesky in another order; whole blocks keep the inner loops at fixed
/// length six (unrolled, in registers) instead of the many short inner products of the scalar
/// form, whose loop overhead dominated.
#[inline(always)]
fn factor_envelope<M: MulAdd>(n: usize, first: &[usize], a: &mut [f64]) -> bool {
    let nb = n / 6;
    let low = |b: usize| first[6 * b] / 6;
    for j in 0..nb {
        let lj = low(j);
        let mut s = [[0.0; 6]; 6];
        load(a, n, j, j, &mut s);
        for k in lj..j {
            sub_mul_t::<M>(&mut s, a, n, (j, j, k));
        }
        let mut inv = [0.0; 6];
        for c in 0..6 {
            let mut d = s[c][c];
            for v in &s[c][..c] {
                d = M::mul_add(-v, *v, d);
            }
            if !(d > 0.0 && d.is_finite()) {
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
        store(a, n, j, j, &s);
        for i in j + 1..nb {
            let li = low(i);
            if li > j {
                continue;
            }
            let mut t = [[0.0; 6]; 6];
            load(a, n, i, j, &mut t);
            for k in li.max(lj)..j {
                sub_mul_t::<M>(&mut t, a, n, (i, j, k));
            }
            // T L_JJ⁻ᵀ column by column on the columns of T (rows of its transpose):
            // col_c = (col_c − Σ_{c'<c} L_cc' col_c') / L_cc.
            let mut tt = [[0.0; 6]; 6];
            for (r, tr) in t.iter().enumerate() {
                for (c, v) in tr.iter().enumerate() {
                    tt[c][r] = *v;
                }
            }
            for c in 0..6 {
                for cp in 0..c {
                    let (l, prev) = (s[c][cp], tt[cp]);
                    for (e, p) in tt[c].iter_mut().zip(&prev) {
                        *e = M::mul_add(-l, *p, *e);
                    }
                }
                for e in tt[c].iter_mut() {
                    *e *= inv[c];
                }
            }
            for (r, tr) in t.iter_mut().enumerate() {
                for (c, v) in tr.iter_mut().enumerate() {
                    *v = tt[c][r];
                }
            }
            store(a, n, i, j, &t);
        }
    }
    true
}

/// Both substitutions of [`Envelope::solve`], for one right-hand side: the gather form with
/// [`tendon_core::kernels::dot`]'s four partial sums (cheaper than the one-lane
/// [`forward`]/[`backward`] of [`Envelope::solve_many`]; instruction counts in
/// `benches/README.md`).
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
fn solve_lanes<M: MulAdd>(n: usize, first: &[usize], a: &[f64], x: &mut [f64], nrhs: usize) {
    lanes!(
        nrhs,
        |N| forward::<M, N>(n, first, a, x, N, 0),
        (0..nrhs).for_each(|c| forward::<M, 1>(n, first, a, x, nrhs, c))
    );
    lanes!(
        nrhs,
        |N| backward::<M, N>(n, first, a, x, N, 0),
        (0..nrhs).for_each(|c| backward::<M, 1>(n, first, a, x, nrhs, c))
    );
}

/// Lanes [c, c + W) of the forward substitution L Y = B of [`Envelope::solve_many`] (rows
/// of `stride` lanes), in gather form: y_i = (b_i − Σ_{k<i} L_ik y_k) / L_ii with the sums in
/// registers, two sets (alternate k) so that consecutive fused multiply-adds do not wait for
/// each other.
#[inline(always)]
fn forward<M: MulAdd, const W: usize>(
    n: usize,
    first: &[usize],
    a: &[f64],
    x: &mut [f64],
    stride: usize,
    c: usize,
) {
    for i in 0..n {
        let fi = first[i];
        let row = &a[i * n + fi..i * n + i];
        let (mut s0, mut s1) = ([0.0; W], [0.0; W]);
        let pairs = row.chunks_exact(2);
        if let [l] = pairs.remainder() {
            let xk = &x[(i - 1) * stride + c..][..W];
            for r in 0..W {
                s0[r] = M::mul_add(*l, xk[r], s0[r]);
            }
        }
        for (p, l) in pairs.enumerate() {
            let k = fi + 2 * p;
            let x0 = &x[k * stride + c..][..W];
            let x1 = &x[(k + 1) * stride + c..][..W];
            for r in 0..W {
                s0[r] = M::mul_add(l[0], x0[r], s0[r]);
                s1[r] = M::mul_add(l[1], x1[r], s1[r]);
            }
        }
        let d = 1.0 / a[i * n + i];
        for (r, t) in x[i * stride + c..][..W].iter_mut().enumerate() {
            *t = (*t - (s0[r] + s1[r])) * d;
        }
    }
}

/// Lanes [c, c + W) of the backward substitution Lᵀ X = Y of [`Envelope::solve_many`]: x_i
/// is final once the rows below have been subtracted; it is then scattered into the rows
/// above (held in registers meanwhile).
#[inline(always)]
fn backward<M: MulAdd, const W: usize>(
    n: usize,
    first: &[usize],
    a: &[f64],
    x: &mut [f64],
    stride: usize,
    c: usize,
) {
    for i in (0..n).rev() {
        let fi = first[i];
        let d = 1.0 / a[i * n + i];
        let mut xi = [0.0; W];
        for (v, t) in xi.iter_mut().zip(&mut x[i * stride + c..][..W]) {
            *t *= d;
            *v = *t;
        }
        for (k, &l) in (fi..i).zip(&a[i * n + fi..i * n + i]) {
            for (t, v) in x[k * stride + c..][..W].iter_mut().zip(&xi) {
                *t = M::mul_add(-l, *v, *t);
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
    let (mut s0, mut s1) = ([0.0; W], [0.0; W]);
    for (b, w) in g.body[..g.len].iter().zip(&g.wrench) {
        for e in 0..3 {
            let x0 = &x[(6 * b + 2 * e) * stride + c..][..W];
            let x1 = &x[(6 * b + 2 * e + 1) * stride + c..][..W];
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
            plain.simd = false;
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
