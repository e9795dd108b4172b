//! The weighted barrier of one constraint, eqs (28)-(29), with the interior branch corrected to
//! `1/(2σ²)` (the printed `(2σ)⁻¹` is an extraction error; see the seeds README).
//!
//! ```text
//!          ⎧ 1/(2σ²)          σ < −κ   (interior, y ∈ Ω)
//!   V(σ) = ⎨
//!          ⎩ aσ² + bσ + c     σ ≥ −κ   (margin and exterior), a = 3/(2κ⁴), b = 4/κ³, c = 3/κ²
//! ```
//!
//! At σ = −κ both branches have value 1/(2κ²), slope 1/κ³ and curvature 3/κ⁴, so V is C²,
//! convex and increasing for σ > −4κ/3; composed with the convex constraint functions (25)-(26)
//! the total cost (30) is convex in y.

/// Value, slope and curvature of the barrier for one margin `kappa > 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Barrier {
    kappa: f64,
    a: f64,
    b: f64,
    c: f64,
}

impl Barrier {
    /// The barrier with margin `kappa` (same units as σ: newtons for forces and tensions).
    pub fn new(kappa: f64) -> Self {
        let k2 = kappa * kappa;
        Barrier {
            kappa,
            a: 3.0 / (2.0 * k2 * k2),
            b: 4.0 / (k2 * kappa),
            c: 3.0 / k2,
        }
    }

    /// The margin κ.
    pub fn kappa(&self) -> f64 {
        self.kappa
    }

    /// V(σ).
    #[inline]
    pub fn value(&self, sigma: f64) -> f64 {
        if sigma < -self.kappa {
            0.5 / (sigma * sigma)
        } else {
            (self.a * sigma + self.b) * sigma + self.c
        }
    }

    /// (V(σ), V'(σ), V''(σ)).
    #[inline]
    pub fn derivatives(&self, sigma: f64) -> (f64, f64, f64) {
        if sigma < -self.kappa {
            let s2 = sigma * sigma;
            let inv2 = 1.0 / s2;
            (0.5 * inv2, -inv2 / sigma, 3.0 * inv2 * inv2)
        } else {
            (
                (self.a * sigma + self.b) * sigma + self.c,
                2.0 * self.a * sigma + self.b,
                2.0 * self.a,
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn c2_continuity_at_minus_kappa() {
        for &kappa in &[0.01, 0.5, 1.0, 3.0] {
            let v = Barrier::new(kappa);
            let s = -kappa;
            let h = kappa * 1e-7;
            let (l0, l1, l2) = v.derivatives(s - h);
            let (r0, r1, r2) = v.derivatives(s + h);
            let scale = 1.0 / (kappa * kappa);
            assert!((l0 - r0).abs() < 1e-6 * scale, "value jump at −κ");
            assert!((l1 - r1).abs() < 1e-6 * scale / kappa, "slope jump at −κ");
            assert!(
                (l2 - r2).abs() < 1e-5 * scale / (kappa * kappa),
                "curvature jump"
            );
            // Analytic values: 1/(2κ²), 1/κ³, 3/κ⁴.
            assert!((r0 - 0.5 / (kappa * kappa)).abs() < 1e-6 * scale);
            assert!((r1 - 1.0 / kappa.powi(3)).abs() < 1e-6 * scale / kappa);
            assert!((r2 - 3.0 / kappa.powi(4)).abs() < 1e-12 * scale / (kappa * kappa));
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let v = Barrier::new(0.7);
        for &s in &[-5.0, -1.3, -0.71, -0.69, -0.2, 0.0, 0.4, 2.0] {
            let h = 1e-6;
            let (_, d1, d2) = v.derivatives(s);
            let fd1 = (v.value(s + h) - v.value(s - h)) / (2.0 * h);
            let fd2 = (v.derivatives(s + h).1 - v.derivatives(s - h).1) / (2.0 * h);
            assert!((d1 - fd1).abs() < 1e-5 * (1.0 + d1.abs()), "slope at {s}");
            assert!(
                (d2 - fd2).abs() < 1e-4 * (1.0 + d2.abs()),
                "curvature at {s}"
            );
            assert!(d2 > 0.0);
        }
    }
}
