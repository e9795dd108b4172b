//! Allocation-free tension distribution for structures with a one-dimensional null space
//! (n×(n+1), rank n): the pseudo-torque closed form (Ludvig eqs 52-58) factorized once.
//!
//! [`RealtimeDistributor::distribute`] is a matrix-vector product, one max over m ratios and an
//! axpy: no heap allocation, no solver, no error strings (errors are `Copy` values).

use super::closed::PseudoTorque;
use crate::error::Result;
use crate::matrix::StructureMatrix;

/// Why a real-time call did not produce forces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RealtimeError {
    /// `tau` or `out` has the wrong length.
    Dimension {
        /// Expected length.
        expected: usize,
        /// Found length.
        found: usize,
    },
    /// The least forces exceed `f_max` on this tendon (0-based) by needing `force` N.
    UpperBound {
        /// Tendon index (0-based).
        tendon: usize,
        /// Force the tendon needs at least.
        force: f64,
    },
}

/// A factorized n×(n+1) structure with fixed bounds; built once, called at control rate.
#[derive(Debug, Clone)]
pub struct RealtimeDistributor {
    pt: PseudoTorque,
    f_min: f64,
    f_max: f64,
}

impl RealtimeDistributor {
    /// Factorizes `a` (n×(n+1), with a positive null vector) with the bounds `f_min ≤ f ≤ f_max`
    /// (`f_max = None` for no upper bound).
    pub fn new(a: &StructureMatrix, f_min: f64, f_max: Option<f64>) -> Result<Self> {
        Ok(RealtimeDistributor {
            pt: PseudoTorque::new(a)?,
            f_min,
            f_max: f_max.unwrap_or(f64::INFINITY),
        })
    }

    /// Joints n.
    pub fn n(&self) -> usize {
        self.pt.n
    }

    /// Tendons m = n+1.
    pub fn m(&self) -> usize {
        self.pt.m
    }

    /// Writes the least tendon forces for `tau` into `out` (eq 57 with the minimal pseudo
    /// torque of eq 58) and returns the pseudo torque `τ_p`. These forces minimize the sum,
    /// the maximum and (for `f_min ≥ 0`) the norm at once. Performs no allocation.
    pub fn distribute(
        &mut self,
        tau: &[f64],
        out: &mut [f64],
    ) -> std::result::Result<f64, RealtimeError> {
        if tau.len() != self.pt.n {
            return Err(RealtimeError::Dimension {
                expected: self.pt.n,
                found: tau.len(),
            });
        }
        if out.len() != self.pt.m {
            return Err(RealtimeError::Dimension {
                expected: self.pt.m,
                found: out.len(),
            });
        }
        let tau_p = self.pt.solve_into(tau, self.f_min, out);
        if self.f_max.is_finite() {
            for (tendon, &force) in out.iter().enumerate() {
                if force > self.f_max {
                    return Err(RealtimeError::UpperBound { tendon, force });
                }
            }
        }
        Ok(tau_p)
    }
}
