//! Small dense kernels of the Newton iteration on E stored row by row (`et` = Eᵀ column-major):
//! Cholesky factor and solve, the Gram product of the Hessian, E v and Eᵀ g.

use crate::linalg::kernels::{Fused, MulAdd, Plain, axpy, dot, with_simd};

/// `H = Σ_r E[rows[r], :]ᵀ terms[r]` (row r of `terms` at `terms[r*e..(r+1)*e]`), written to
/// the lower triangle of the column-major `h` (`h[j*e + i]` = H[i][j], i ≥ j; a few entries
/// just above the diagonal are written too, the rest of the upper triangle is left as is). A
/// small product Aᵀ B: each tile of up to 16 entries of a column of H is accumulated in
/// registers over all terms and stored once. With `simd` (AVX2 and FMA detected at
/// construction) the same code is compiled for those instructions.
pub(super) fn gram_lower(
    h: &mut [f64],
    e: usize,
    et: &[f64],
    rows: &[usize],
    terms: &[f64],
    simd: bool,
) {
    if simd {
        with_simd(
            #[inline(always)]
            || gram_lower_impl::<Fused>(h, e, et, rows, terms),
        );
    } else {
        gram_lower_impl::<Plain>(h, e, et, rows, terms);
    }
}

/// `out = base + E v` (or `E v` without `base`), E given as `et` = Eᵀ (row i of E at
/// `et[i*e..(i+1)*e]`); the `simd` path as in [`gram_lower`].
pub(super) fn mul_e(
    et: &[f64],
    e: usize,
    v: &[f64],
    base: Option<&[f64]>,
    out: &mut [f64],
    simd: bool,
) {
    /// Four rows at a time: per chunk of four columns, one register of partial sums per row
    /// (the loop over the rows of a single dot product vectorizes poorly).
    #[inline(always)]
    fn kernel<M: MulAdd>(et: &[f64], e: usize, v: &[f64], base: Option<&[f64]>, out: &mut [f64]) {
        let n = out.len();
        let whole = e & !3;
        let mut i = 0;
        while i + 4 <= n {
            let rows: [&[f64]; 4] = std::array::from_fn(|r| &et[(i + r) * e..(i + r + 1) * e]);
            let mut acc = [[0.0; 4]; 4];
            for c in (0..whole).step_by(4) {
                let vc: &[f64; 4] = v[c..c + 4].try_into().unwrap();
                for (a, row) in acc.iter_mut().zip(&rows) {
                    let x: &[f64; 4] = row[c..c + 4].try_into().unwrap();
                    for k in 0..4 {
                        a[k] = M::mul_add(x[k], vc[k], a[k]);
                    }
                }
            }
            for (r, (a, row)) in acc.iter().zip(&rows).enumerate() {
                let mut x = (a[0] + a[1]) + (a[2] + a[3]);
                for c in whole..e {
                    x = M::mul_add(row[c], v[c], x);
                }
                out[i + r] = base.map_or(x, |b| b[i + r] + x);
            }
            i += 4;
        }
        for (r, o) in out.iter_mut().enumerate().skip(i) {
            let x = dot::<M>(&et[r * e..(r + 1) * e], v);
            *o = base.map_or(x, |b| b[r] + x);
        }
    }
    if simd {
        with_simd(
            #[inline(always)]
            || kernel::<Fused>(et, e, v, base, out),
        );
    } else {
        kernel::<Plain>(et, e, v, base, out);
    }
}

/// `out = Eᵀ g` (rows with g_i = 0 skipped), E given as `et` as in [`mul_e`].
pub(super) fn mul_et(et: &[f64], e: usize, g: &[f64], out: &mut [f64], simd: bool) {
    #[inline(always)]
    fn kernel<M: MulAdd>(et: &[f64], e: usize, g: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for (i, &gi) in g.iter().enumerate() {
            if gi != 0.0 {
                axpy::<M>(gi, &et[i * e..(i + 1) * e], out);
            }
        }
    }
    if simd {
        with_simd(
            #[inline(always)]
            || kernel::<Fused>(et, e, g, out),
        );
    } else {
        kernel::<Plain>(et, e, g, out);
    }
}

/// Rows per register tile of [`gram_lower`].
const TILE: usize = 16;

#[inline(always)]
fn gram_lower_impl<M: MulAdd>(h: &mut [f64], e: usize, et: &[f64], rows: &[usize], terms: &[f64]) {
    for j in 0..e {
        // From the row j rounded down to a multiple of four: whole vectors from an aligned
        // start (the Cholesky reads only i ≥ j).
        let mut c0 = j & !3;
        while c0 < e {
            let len = (e - c0).min(TILE);
            match len {
                16 => gram_tile::<16, M>(h, e, et, rows, terms, j, c0),
                12 => gram_tile::<12, M>(h, e, et, rows, terms, j, c0),
                8 => gram_tile::<8, M>(h, e, et, rows, terms, j, c0),
                4 => gram_tile::<4, M>(h, e, et, rows, terms, j, c0),
                _ => {
                    for i in c0..e {
                        let mut acc = 0.0;
                        for (r, &row) in rows.iter().enumerate() {
                            acc = M::mul_add(et[row * e + i], terms[r * e + j], acc);
                        }
                        h[j * e + i] = acc;
                    }
                }
            }
            c0 += len;
        }
    }
}

/// Entries c0..c0+L of column j of H (see [`gram_lower`]).
#[inline(always)]
fn gram_tile<const L: usize, M: MulAdd>(
    h: &mut [f64],
    e: usize,
    et: &[f64],
    rows: &[usize],
    terms: &[f64],
    j: usize,
    c0: usize,
) {
    let mut acc = [0.0; L];
    for (r, &row) in rows.iter().enumerate() {
        let b = terms[r * e + j];
        let a: &[f64; L] = et[row * e + c0..row * e + c0 + L].try_into().unwrap();
        for k in 0..L {
            acc[k] = M::mul_add(a[k], b, acc[k]);
        }
    }
    h[j * e + c0..j * e + c0 + L].copy_from_slice(&acc);
}
