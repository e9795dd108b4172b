//! The constraint functions (25)-(26) of one contact or tendon, with their gradients and
//! Hessians with respect to the local components of f̄ (for the Newton step of (32)), and
//! [`table_one`]: the workspace's one evaluation of Table I, which the simulation reports too.
//!
//! The norms ‖f‖ and |m| are smoothed to `√(‖·‖² + ε²)`, which is C^∞, never smaller than the
//! norm (so a smoothed constraint that holds implies the exact one) and larger by at most ε.

use super::layout::{ConstraintKind, ContactSpec, TendonSpec, Weights};

/// Largest number of local components of a contact (`[ix, iy, iz, im]`).
pub const MAX_LOCAL: usize = 4;

/// A contact ready for evaluation: rows of f̄, coefficients of Table I and weights.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Contact {
    /// Rows of f̄: forces first (1 or 3, normal last), then the torsional moment if any.
    pub rows: [usize; MAX_LOCAL],
    /// Number of force components (1 or 3).
    pub nf: usize,
    /// Number of local components (nf or nf + 1).
    pub nc: usize,
    /// α of the friction cone, (1 + μ²)^(-1/2).
    pub alpha: f64,
    /// β of the friction cone (torsion coefficient).
    pub beta: f64,
    pub f_min: f64,
    /// `f64::INFINITY` when unbounded (constraint absent).
    pub f_max: f64,
    /// Weights (max force, min normal, cone).
    pub w: [f64; 3],
}

/// The values of Table I (25) of one contact, exact (no smoothing of the norms): σ ≤ 0 where
/// the constraint holds, in newtons.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableOne {
    /// σ₁ = ‖f‖ − f̂ᵐᵃˣ (k = 1); `None` when the contact has no force bound.
    pub max_force: Option<f64>,
    /// σ₂ = −f_z + f̂ᵐⁱⁿ (k = 2).
    pub min_normal: f64,
    /// σ₃ = α‖f‖ + β|m| − f_z (k = 3, α = (1 + μ²)^(-1/2)); `None` for a frictionless contact.
    pub friction_cone: Option<f64>,
}

/// Table I (25) of the contact `spec` at the force vector `fbar` (f̄ = [f; t], indexed by
/// `spec.index`): the same constraint functions the optimizer's barrier (28) is built on,
/// evaluated without smoothing.
pub fn table_one(spec: &ContactSpec, fbar: &[f64]) -> TableOne {
    let contact = Contact::new(spec, &Weights::default());
    let mut out = [(ConstraintKind::MinNormal, f64::NAN); 3];
    let k = contact.sigmas(&contact.local(fbar), 0.0, &mut out);
    let mut table = TableOne {
        max_force: None,
        min_normal: f64::NAN,
        friction_cone: None,
    };
    for &(kind, sigma) in &out[..k] {
        match kind {
            ConstraintKind::MaxForce => table.max_force = Some(sigma),
            ConstraintKind::FrictionCone => table.friction_cone = Some(sigma),
            _ => table.min_normal = sigma,
        }
    }
    table
}

/// A tendon ready for evaluation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tendon {
    pub row: usize,
    pub t_min: f64,
    /// `f64::INFINITY` when unbounded (constraint absent).
    pub t_max: f64,
    /// Weights (max, min).
    pub w: [f64; 2],
}

impl Contact {
    pub fn new(spec: &ContactSpec, weights: &Weights) -> Self {
        let mut rows = [0; MAX_LOCAL];
        rows[..spec.index.len()].copy_from_slice(&spec.index);
        let nf = if spec.index.len() == 1 { 1 } else { 3 };
        let mu = spec.mu;
        let w =
            spec.weights
                .unwrap_or([weights.max_force, weights.min_normal, weights.friction_cone]);
        Contact {
            rows,
            nf,
            nc: spec.index.len(),
            alpha: if nf == 3 {
                1.0 / (1.0 + mu * mu).sqrt()
            } else {
                1.0
            },
            beta: if spec.index.len() == 4 {
                spec.torsion.unwrap_or(1.0 / mu)
            } else {
                0.0
            },
            f_min: spec.f_min,
            f_max: spec.f_max.unwrap_or(f64::INFINITY),
            w,
        }
    }

    /// Reads the local components from f̄.
    #[inline]
    pub fn local(&self, fbar: &[f64]) -> [f64; MAX_LOCAL] {
        let mut u = [0.0; MAX_LOCAL];
        for a in 0..self.nc {
            u[a] = fbar[self.rows[a]];
        }
        u
    }

    /// The constraint values present for this contact, in layout order, with their kinds;
    /// `eps` is the smoothing of the norms. Returns the count written into `out`.
    #[inline]
    pub fn sigmas(
        &self,
        u: &[f64; MAX_LOCAL],
        eps: f64,
        out: &mut [(ConstraintKind, f64); 3],
    ) -> usize {
        let nz = self.nf - 1;
        let fz = u[nz];
        let fnorm = smoothed_norm(&u[..self.nf], eps);
        let mut k = 0;
        if self.f_max.is_finite() {
            out[k] = (ConstraintKind::MaxForce, fnorm - self.f_max);
            k += 1;
        }
        out[k] = (ConstraintKind::MinNormal, -fz + self.f_min);
        k += 1;
        if self.nf == 3 {
            let m = if self.nc == 4 {
                self.beta * smoothed_norm(&u[3..4], eps)
            } else {
                0.0
            };
            out[k] = (ConstraintKind::FrictionCone, self.alpha * fnorm + m - fz);
            k += 1;
        }
        k
    }

    /// Weighted barrier cost of this contact, and when `grad`/`hess` are given, its gradient and
    /// Hessian with respect to the local components (eqs (28), (30)).
    #[inline]
    pub fn cost(
        &self,
        u: &[f64; MAX_LOCAL],
        eps: f64,
        barrier: &super::barrier::Barrier,
        deriv: Option<(&mut [f64; MAX_LOCAL], &mut [[f64; MAX_LOCAL]; MAX_LOCAL])>,
    ) -> f64 {
        let nf = self.nf;
        let nz = nf - 1;
        let fz = u[nz];
        let mut sq = eps * eps;
        for &v in &u[..nf] {
            sq += v * v;
        }
        let fnorm = sq.sqrt();
        let mut total = 0.0;
        let Some((g, h)) = deriv else {
            if self.f_max.is_finite() {
                total += self.w[0] * barrier.value(fnorm - self.f_max);
            }
            total += self.w[1] * barrier.value(-fz + self.f_min);
            if nf == 3 {
                let m = if self.nc == 4 {
                    self.beta * (u[3] * u[3] + eps * eps).sqrt()
                } else {
                    0.0
                };
                total += self.w[2] * barrier.value(self.alpha * fnorm + m - fz);
            }
            return total;
        };
        *g = [0.0; MAX_LOCAL];
        *h = [[0.0; MAX_LOCAL]; MAX_LOCAL];
        // ∇‖f‖ = f/‖f‖, ∇²‖f‖ = (I − f fᵀ/‖f‖²)/‖f‖ (smoothed).
        let mut n = [0.0; MAX_LOCAL];
        for a in 0..nf {
            n[a] = u[a] / fnorm;
        }
        let inv = 1.0 / fnorm;
        let add_norm_hess = |h: &mut [[f64; MAX_LOCAL]; MAX_LOCAL], s: f64| {
            for a in 0..nf {
                for b in 0..nf {
                    let id = if a == b { 1.0 } else { 0.0 };
                    h[a][b] += s * (id - n[a] * n[b]) * inv;
                }
            }
        };
        let add_outer = |h: &mut [[f64; MAX_LOCAL]; MAX_LOCAL], v: &[f64; MAX_LOCAL], s: f64| {
            for a in 0..MAX_LOCAL {
                for b in 0..MAX_LOCAL {
                    h[a][b] += s * v[a] * v[b];
                }
            }
        };
        if self.f_max.is_finite() {
            let (v, d1, d2) = barrier.derivatives(fnorm - self.f_max);
            let w = self.w[0];
            total += w * v;
            for a in 0..nf {
                g[a] += w * d1 * n[a];
            }
            add_outer(h, &n, w * d2);
            add_norm_hess(h, w * d1);
        }
        {
            let (v, d1, d2) = barrier.derivatives(-fz + self.f_min);
            let w = self.w[1];
            total += w * v;
            g[nz] -= w * d1;
            h[nz][nz] += w * d2;
        }
        if nf == 3 {
            let mut grad = [0.0; MAX_LOCAL];
            for a in 0..3 {
                grad[a] = self.alpha * n[a];
            }
            grad[2] -= 1.0;
            let mut m = 0.0;
            let mut m_curv = 0.0;
            if self.nc == 4 {
                let ma = (u[3] * u[3] + eps * eps).sqrt();
                m = self.beta * ma;
                grad[3] = self.beta * u[3] / ma;
                m_curv = self.beta * eps * eps / (ma * ma * ma);
            }
            let (v, d1, d2) = barrier.derivatives(self.alpha * fnorm + m - fz);
            let w = self.w[2];
            total += w * v;
            for a in 0..MAX_LOCAL {
                g[a] += w * d1 * grad[a];
            }
            add_outer(h, &grad, w * d2);
            add_norm_hess(h, w * d1 * self.alpha);
            h[3][3] += w * d1 * m_curv;
        }
        total
    }
}

impl Tendon {
    pub fn new(spec: &TendonSpec, weights: &Weights) -> Self {
        Tendon {
            row: spec.index,
            t_min: spec.t_min,
            t_max: spec.t_max.unwrap_or(f64::INFINITY),
            w: spec
                .weights
                .unwrap_or([weights.max_tension, weights.min_tension]),
        }
    }

    /// The constraint values (26) present, in layout order. Returns the count written.
    #[inline]
    pub fn nus(&self, t: f64, out: &mut [(ConstraintKind, f64); 3]) -> usize {
        let mut k = 0;
        if self.t_max.is_finite() {
            out[k] = (ConstraintKind::MaxTension, t - self.t_max);
            k += 1;
        }
        out[k] = (ConstraintKind::MinTension, -t + self.t_min);
        k + 1
    }

    /// Weighted cost (29)-(30) of the tension `t` with its first and second derivatives.
    #[inline]
    pub fn cost(&self, t: f64, barrier: &super::barrier::Barrier) -> (f64, f64, f64) {
        let (mut v, mut d1, mut d2) = (0.0, 0.0, 0.0);
        if self.t_max.is_finite() {
            let (a, b, c) = barrier.derivatives(t - self.t_max);
            v += self.w[0] * a;
            d1 += self.w[0] * b;
            d2 += self.w[0] * c;
        }
        let (a, b, c) = barrier.derivatives(-t + self.t_min);
        v += self.w[1] * a;
        d1 -= self.w[1] * b;
        d2 += self.w[1] * c;
        (v, d1, d2)
    }
}

/// `√(Σ v² + ε²)`.
#[inline]
fn smoothed_norm(v: &[f64], eps: f64) -> f64 {
    let mut s = eps * eps;
    for x in v {
        s += x * x;
    }
    s.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table I by hand for a soft-finger contact with all three constraints, and a frictionless
    /// one without a force bound.
    #[test]
    fn table_one_by_hand() {
        let spec = ContactSpec {
            index: vec![1, 2, 3, 4],
            mu: 0.75,
            f_min: 0.5,
            f_max: Some(20.0),
            torsion: Some(40.0),
            weights: None,
        };
        let fbar = [9.0, 3.0, -4.0, 12.0, 0.01];
        let t = table_one(&spec, &fbar);
        // ‖f‖ = 13, α = 1/√(1 + 0.5625) = 0.8.
        assert_eq!(t.max_force, Some(13.0 - 20.0));
        assert_eq!(t.min_normal, -12.0 + 0.5);
        let cone = t.friction_cone.unwrap();
        assert!(
            (cone - (0.8 * 13.0 + 40.0 * 0.01 - 12.0)).abs() < 1e-12,
            "{cone}"
        );
        let point = ContactSpec {
            index: vec![0],
            mu: 0.0,
            f_min: 1.0,
            f_max: None,
            torsion: None,
            weights: None,
        };
        let t = table_one(&point, &fbar);
        assert_eq!(
            (t.max_force, t.min_normal, t.friction_cone),
            (None, -8.0, None)
        );
    }
}
