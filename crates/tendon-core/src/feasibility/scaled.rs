//! The equilibrated matrix on which every feasibility verdict is decided.
//!
//! Feasibility does not depend on positive scales of joints or tendons: with positive diagonal
//! `D_r` (m×m) and `D_c` (n×n), `Â = D_r A D_c` produces `τ̂ = D_c τ` from `f̂ = D_r⁻¹ f ≥ 0`, so
//! `Â` is feasible iff `A` is; null vectors map as `h = D_r ĥ` (`Aᵀh = 0`, `h > 0` iff `ĥ > 0`)
//! and certificates as `c = D_c ĉ` (`A c ≥ 0` iff `Â ĉ ≥ 0`). Rank decisions, LPs, passive
//! tendons and diagnoses are therefore taken on the geometric-mean equilibration `Â`
//! ([`crate::linalg::scaling`]), which is the same matrix (up to round-off) for every rescaling
//! of `A`; vectors are mapped back to `A`'s units. When `Â` is a sign matrix up to round-off
//! (a rescaled normalized structure), it is snapped to it and decided by the exact paths.

use crate::linalg::{Equilibration, equilibrate};
use crate::matrix::StructureMatrix;

/// Largest distance of an equilibrated entry from ±1 for the matrix to count as a rescaled sign
/// matrix.
pub const SNAP_TOL: f64 = 1e-9;

/// `A` with its equilibration: `hat = D_r A D_c`.
#[derive(Debug, Clone)]
pub struct Scaled {
    /// `Â` (entries exactly −1, 0, 1 when it was snapped).
    pub hat: StructureMatrix,
    /// `D_r`, `D_c`.
    pub scaling: Equilibration,
}

impl Scaled {
    /// Equilibrates `a` (and snaps a rescaled sign matrix, see the module docs). Should the
    /// scaled entries not all be finite (factors beyond the floating-point range), `a` is kept
    /// unscaled.
    pub fn new(a: &StructureMatrix) -> Self {
        let (m, n) = (a.m(), a.n());
        let scaling = equilibrate(a.as_slice(), m, n);
        let unscaled = |a: &StructureMatrix| Scaled {
            hat: a.clone(),
            scaling: Equilibration {
                rows: vec![1.0; a.m()],
                cols: vec![1.0; a.n()],
            },
        };
        if scaling.is_identity() {
            return unscaled(a);
        }
        let mut hat = scaling.apply(a.as_slice(), m, n);
        let near_sign = hat
            .iter()
            .all(|&x| x == 0.0 || (x.abs() - 1.0).abs() <= SNAP_TOL);
        if near_sign {
            for x in &mut hat {
                *x = if *x == 0.0 { 0.0 } else { x.signum() };
            }
        }
        match StructureMatrix::from_row_major(m, n, hat) {
            Ok(hat) => Scaled { hat, scaling },
            Err(_) => unscaled(a),
        }
    }

    /// A null vector `ĥ` of `Âᵀ` in `A`'s units, `h = D_r ĥ`, scaled to `‖h‖∞ = 1`.
    pub fn null_vector(&self, h_hat: &[f64]) -> Vec<f64> {
        if self.scaling.is_identity() {
            return h_hat.to_vec();
        }
        unit_inf(h_hat.iter().zip(&self.scaling.rows).map(|(h, d)| h * d))
    }

    /// A certificate `ĉ` of `Â` (`Â ĉ ≥ 0`) in `A`'s units, `c = D_c ĉ`, scaled to `‖c‖∞ = 1`.
    pub fn certificate(&self, c_hat: &[f64]) -> Vec<f64> {
        if self.scaling.is_identity() {
            return c_hat.to_vec();
        }
        unit_inf(c_hat.iter().zip(&self.scaling.cols).map(|(c, d)| c * d))
    }

    /// A torque `τ` of `A` as the torque `D_c τ` of `Â`.
    pub fn torque(&self, tau: &[f64]) -> Vec<f64> {
        tau.iter()
            .zip(&self.scaling.cols)
            .map(|(t, d)| t * d)
            .collect()
    }
}

/// `v / ‖v‖∞` (unchanged when zero).
pub(crate) fn unit_inf(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let v: Vec<f64> = v.collect();
    let top = v.iter().fold(0.0f64, |t, x| t.max(x.abs()));
    if top > 0.0 {
        v.iter().map(|x| x / top).collect()
    } else {
        v
    }
}
