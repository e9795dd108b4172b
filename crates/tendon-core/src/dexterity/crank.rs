//! The two-tendon crank of Kurtz & Hayward Figs. 1(b)-2: n = 1, m = 2.
//!
//! The paper gives no dimensions; we take a crank of radius 1 about the origin with its pin at
//! `c(θ) = (cos θ, sin θ)` and two tendons pulled towards fixed pulleys at `(−2, 1)` and
//! `(2, 1)`. Row i of J is the moment `(c × P_i)/‖P_i − c‖` of a unit tension. UF₁ vanishes
//! where both moments have the same sign (the crank cannot be driven both ways) although the
//! singular value `‖J‖` does not.

use super::measures::dexterity;
use crate::error::Result;
use nalgebra::DMatrix;

/// Pulley positions of the two tendons.
pub const PULLEYS: [(f64, f64); 2] = [(-2.0, 1.0), (2.0, 1.0)];

/// The 2×1 Jacobian at crank angle `theta` (rad).
pub fn crank_jacobian(theta: f64) -> DMatrix<f64> {
    let (cx, cy) = (theta.cos(), theta.sin());
    DMatrix::from_iterator(
        2,
        1,
        PULLEYS.iter().map(|&(px, py)| {
            let moment = cx * py - cy * px;
            moment / ((px - cx).powi(2) + (py - cy).powi(2)).sqrt()
        }),
    )
}

/// One point of the crank's curve (Kurtz & Hayward Fig. 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrankPoint {
    /// Crank angle θ (degrees).
    pub theta_deg: f64,
    /// Unilateral force dexterity UF₁.
    pub uf1: f64,
    /// The singular value σ of the 1-joint Jacobian.
    pub sigma: f64,
}

/// The crank's UF₁ and σ at `count` angles evenly spaced over [−180°, 180°).
pub fn crank_curve(count: usize) -> Result<Vec<CrankPoint>> {
    (0..count)
        .map(|k| {
            let deg = -180.0 + 360.0 * k as f64 / count as f64;
            let d = dexterity(&crank_jacobian(deg.to_radians()))?;
            Ok(CrankPoint {
                theta_deg: deg,
                uf1: d.uf1,
                sigma: d.singular_values[0],
            })
        })
        .collect()
}
