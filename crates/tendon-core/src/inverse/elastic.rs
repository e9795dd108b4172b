//! Elastic tendons (Ludvig 8, eqs 60-61): tendon j stretches by `f_j / k_j`, seen at the motor
//! as `f_j / (k_j R_m²)` with motor torques `f` (unit-radius convention) and motor pulley radius
//! `R_m` (m). Stiffness `k_j` in N/m.

use super::position::pseudo_inverse;
use crate::error::{Result, TendonError};
use crate::matrix::StructureMatrix;
use nalgebra::DVector;

fn check(a: &StructureMatrix, v: &[f64], what: &str, len: usize) -> Result<()> {
    if v.len() != len {
        return Err(TendonError::Dimension {
            what: what.into(),
            expected: len,
            found: v.len(),
        });
    }
    let _ = a;
    Ok(())
}

/// The compliance term `K⁻¹ f / R_m²` of (60)-(61).
fn stretch(a: &StructureMatrix, forces: &[f64], stiffness: &[f64], r_m: f64) -> Result<Vec<f64>> {
    check(a, forces, "tendon forces", a.m())?;
    check(a, stiffness, "tendon stiffnesses", a.m())?;
    if !(r_m > 0.0 && r_m.is_finite()) {
        return Err(TendonError::InvalidArgument(format!(
            "motor pulley radius R_m = {r_m} must be positive"
        )));
    }
    if let Some(j) = stiffness.iter().position(|k| !(*k > 0.0 && k.is_finite())) {
        return Err(TendonError::InvalidArgument(format!(
            "tendon {} has stiffness {} (must be positive and finite)",
            j + 1,
            stiffness[j]
        )));
    }
    Ok(forces
        .iter()
        .zip(stiffness)
        .map(|(f, k)| f / (k * r_m * r_m))
        .collect())
}

/// Eq 60: motor positions `φ = A q + K⁻¹ f / R_m²` for joint positions `q` (rad) and the
/// tendon forces `f` that hold the torque (e.g. from [`fn@super::distribute`]).
pub fn motor_positions(
    a: &StructureMatrix,
    q: &[f64],
    forces: &[f64],
    stiffness: &[f64],
    r_m: f64,
) -> Result<Vec<f64>> {
    check(a, q, "joint positions", a.n())?;
    let s = stretch(a, forces, stiffness, r_m)?;
    let aq = a.to_dmatrix() * DVector::from_column_slice(q);
    Ok(aq.iter().zip(&s).map(|(x, e)| x + e).collect())
}

/// Eq 61: joint positions back from motor positions and forces,
/// `q = A⁺ (φ − K⁻¹ f / R_m²)` (A⁺ equals Ludvig's `B_sub⁻¹` on consistent data).
pub fn joint_positions(
    a: &StructureMatrix,
    phi: &[f64],
    forces: &[f64],
    stiffness: &[f64],
    r_m: f64,
) -> Result<Vec<f64>> {
    check(a, phi, "motor positions", a.m())?;
    let s = stretch(a, forces, stiffness, r_m)?;
    let rigid: Vec<f64> = phi.iter().zip(&s).map(|(p, e)| p - e).collect();
    let q = pseudo_inverse(a)? * DVector::from_vec(rigid);
    Ok(q.iter().copied().collect())
}
