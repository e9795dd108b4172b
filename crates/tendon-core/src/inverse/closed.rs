//! Closed forms of the inverse torque task (Ludvig 6, Examples 4-5).
//!
//! Both give the *componentwise least* tendon forces `f ≥ f_min` with `Aᵀf = τ`: every other
//! admissible `f` is larger in every entry, so the same `f` minimizes the sum (42), the maximum
//! (43) and, for `f_min ≥ 0`, the 2-norm.

use crate::error::{Result, TendonError};
use crate::matrix::StructureMatrix;
use nalgebra::DMatrix;

/// Symmetrical tendon pairs (Example 4, eqs 47-50): the rows of `A` come in n pairs `(r, −r)`
/// whose representatives form an invertible n×n matrix `R` (structure (47) is one case).
#[derive(Debug, Clone)]
pub struct SymmetricPairs {
    /// `(positive row, negative row)` of each pair, 0-based.
    pairs: Vec<(usize, usize)>,
    /// `R⁻ᵀ` (n×n): the pair differences `d = R⁻ᵀ τ` (the particular part of (48)).
    r_inv_t: DMatrix<f64>,
    m: usize,
}

impl SymmetricPairs {
    /// Detects the pairing; `None` when `A` is not made of n invertible symmetrical pairs.
    pub fn detect(a: &StructureMatrix) -> Option<Self> {
        let (m, n) = (a.m(), a.n());
        if m != 2 * n {
            return None;
        }
        let mut used = vec![false; m];
        let mut pairs = Vec::with_capacity(n);
        for j in 0..m {
            if used[j] {
                continue;
            }
            let partner =
                (j + 1..m).find(|&k| !used[k] && (0..n).all(|i| a.get(k, i) == -a.get(j, i)))?;
            used[j] = true;
            used[partner] = true;
            pairs.push((j, partner));
        }
        let r = DMatrix::from_fn(n, n, |p, i| a.get(pairs[p].0, i));
        let r_inv_t = r.try_inverse()?.transpose();
        Some(SymmetricPairs { pairs, r_inv_t, m })
    }

    /// Least forces (eqs 48-50, with a lower bound): pair k carries the difference
    /// `d_k = (R⁻ᵀτ)_k` and the internal force `κ_k = max(0, −d_k)` (eqs 49-50).
    pub fn solve(&self, tau: &[f64], f_min: f64) -> Vec<f64> {
        let d = &self.r_inv_t * nalgebra::DVector::from_column_slice(tau);
        let mut f = vec![f_min; self.m];
        for (k, &(pos, neg)) in self.pairs.iter().enumerate() {
            let kappa = (-d[k]).max(0.0);
            f[pos] += d[k] + kappa;
            f[neg] += kappa;
        }
        f
    }
}

/// The pseudo-torque factorization of an n×(n+1) structure (Example 5, eqs 52-58):
/// `B = [A c]` with `c = 1` is regular (eq 55 argument), `f = B_sub⁻ᵀ τ + τ_p b` (eq 57).
#[derive(Debug, Clone)]
pub struct PseudoTorque {
    /// `B_sub⁻ᵀ` (m×n, row-major): the first n columns of `B⁻ᵀ`.
    pub particular: Vec<f64>,
    /// `b`: the last column of `B⁻ᵀ`, a null vector of `Aᵀ` with `cᵀb = 1`.
    pub bias: Vec<f64>,
    /// Tendons m = n+1.
    pub m: usize,
    /// Joints n.
    pub n: usize,
}

impl PseudoTorque {
    /// Factorizes `B = [A 1]`. Errors when A is not n×(n+1), B is singular, or the bias `b`
    /// has an entry ≤ 0 (then no tension distribution exists for some τ: A is not feasible).
    pub fn new(a: &StructureMatrix) -> Result<Self> {
        let (m, n) = (a.m(), a.n());
        if m != n + 1 {
            return Err(TendonError::InvalidArgument(format!(
                "the pseudo-torque closed form needs n+1 tendons for n joints, got m = {m}, n = {n}"
            )));
        }
        let b = DMatrix::from_fn(m, m, |j, i| if i < n { a.get(j, i) } else { 1.0 });
        let b_inv_t = b
            .try_inverse()
            .ok_or_else(|| {
                TendonError::Infeasible(format!(
                    "rank of the structure matrix is below n = {n} (B = [A 1] is singular, eq 56)"
                ))
            })?
            .transpose();
        let bias: Vec<f64> = (0..m).map(|j| b_inv_t[(j, n)]).collect();
        if let Some(j) = (0..m).find(|&j| bias[j] <= 1e-12) {
            return Err(TendonError::Infeasible(format!(
                "tendon {} has bias {:.3e} ≤ 0 in the null space of Aᵀ: the structure cannot tension all tendons (Lemma 2)",
                j + 1,
                bias[j]
            )));
        }
        let particular = (0..m)
            .flat_map(|j| (0..n).map(move |i| (j, i)))
            .map(|(j, i)| b_inv_t[(j, i)])
            .collect();
        Ok(PseudoTorque {
            particular,
            bias,
            m,
            n,
        })
    }

    /// Least forces `f ≥ f_min` into `out` (eqs 57-58 with a lower bound); returns the
    /// pseudo torque `τ_p`. No allocation. `tau.len() == n`, `out.len() == m` (checked by callers).
    pub fn solve_into(&self, tau: &[f64], f_min: f64, out: &mut [f64]) -> f64 {
        let mut tau_p = f64::NEG_INFINITY;
        for (j, o) in out.iter_mut().enumerate().take(self.m) {
            let row = &self.particular[j * self.n..(j + 1) * self.n];
            let p: f64 = row.iter().zip(tau).map(|(a, t)| a * t).sum();
            *o = p;
            tau_p = tau_p.max((f_min - p) / self.bias[j]);
        }
        for (o, b) in out.iter_mut().zip(&self.bias) {
            *o += tau_p * b;
        }
        tau_p
    }
}
