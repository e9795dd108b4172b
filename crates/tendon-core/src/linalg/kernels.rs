//! Small dense kernels shared by the real-time solvers (the tension optimizer, the dense and
//! envelope Cholesky of [`super::cholesky`] and [`super::envelope`], the products of the
//! simulation's Ḡ in `tendon-sim`): inner products with independent partial sums, the
//! multiply-add of each path, a switch that runs a closure compiled for AVX2 and FMA when the
//! CPU has them, and the lane-count dispatch [`crate::lanes!`] of kernels over several
//! right-hand sides.

/// Σ aᵢbᵢ over the shorter length, with four independent partial sums: a single running sum
/// is bound by the latency of the floating-point add (one term per four cycles or so), which made
/// the short products of the Cholesky factorization, the triangular solves and E·Δy slow.
#[inline(always)]
pub fn dot<M: MulAdd>(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .fold(0.0, |s, (x, y)| M::mul_add(*x, *y, s));
    let mut acc = [0.0; 4];
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] = M::mul_add(x[k], y[k], acc[k]);
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// The multiply-add a·b + c of a kernel, chosen by the path it is compiled for: [`Fused`] (one
/// fused multiply-add, one rounding) inside [`with_simd`], [`Plain`] (a product, then a sum)
/// elsewhere, where `f64::mul_add` would be a slow library call. Rust never contracts `a * b + c`
/// by itself, so without this the AVX2/FMA path issues two arithmetic instructions per term.
pub trait MulAdd {
    /// a·b + c.
    fn mul_add(a: f64, b: f64, c: f64) -> f64;
}

/// [`MulAdd`] by the FMA instruction (only inside [`with_simd`]).
pub struct Fused;

/// [`MulAdd`] by a product and a sum.
pub struct Plain;

impl MulAdd for Fused {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
}

impl MulAdd for Plain {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

/// y += s x.
#[inline(always)]
pub fn axpy<M: MulAdd>(s: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi = M::mul_add(s, *xi, *yi);
    }
}

/// Runs `f` compiled for AVX2 and FMA when the CPU has them ([`simd_available`]; callers check
/// it first to pick their [`MulAdd`]), else `f` itself: `f` and the `#[inline(always)]` kernels
/// it calls are inlined into a function with those target features.
#[inline(always)]
pub fn with_simd<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if !simd_available() {
            return f();
        }
        // SAFETY: the CPU reports AVX2 and FMA (checked just above).
        unsafe { avx2_fma(f) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    f()
}

/// [`with_simd`] when `on` (a caller's switch, e.g. off to compare with the plain build), else
/// `f` itself. For code whose results must not depend on the path (plain products and sums only,
/// no [`MulAdd`]): wider registers, the same bits.
#[inline(always)]
pub fn with_simd_when<R>(on: bool, f: impl FnOnce() -> R) -> R {
    if on { with_simd(f) } else { f() }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn avx2_fma<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// Whether the CPU supports AVX2 and FMA (the [`with_simd`] path).
#[inline]
pub fn simd_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Evaluates `$whole` with the lane count `$nrhs` as the constant `N` when it is a multiple
/// of four up to 32 (the right-hand sides of a row then fit in registers), `$each` otherwise.
/// Used inside `#[inline(always)]` functions run by [`linalg::kernels::with_simd`](crate::linalg::kernels::with_simd) (a closure with more in it
/// than one call is not always inlined into the AVX2/FMA function).
#[macro_export]
macro_rules! lanes {
    ($nrhs:expr, |$n:ident| $whole:expr, $each:expr) => {
        $crate::lanes!(@arms $nrhs, $n, $whole, $each; 4 8 12 16 20 24 28 32)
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
