//! Global unilateral measures (Kurtz & Hayward eqs 37-39) over a workspace sampled uniformly
//! on SO(3), with a membership test per sample.
//!
//! Samples: the super-Fibonacci spiral on the unit quaternion sphere S³ (Alexa, CVPR 2022), a
//! deterministic low-discrepancy set whose density is the Haar measure, i.e. "equally spaced
//! points in the quaternion unit hypersphere" (section 5.2). Each rotation appears once per sign
//! of the quaternion, which does not change averages.

use super::measures::dexterity;
use super::spherical::{Spherical, euler_angles};
use crate::error::{Result, TendonError};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion};
use serde::Serialize;

/// `count` super-Fibonacci rotations.
pub fn so3_samples(count: usize) -> Vec<Matrix3<f64>> {
    let phi = std::f64::consts::SQRT_2;
    let psi = 1.533_751_168_755_204_3_f64;
    (0..count)
        .map(|i| {
            let s = i as f64 + 0.5;
            let t = s / count as f64;
            let (r, big_r) = (t.sqrt(), (1.0 - t).sqrt());
            let a = std::f64::consts::TAU * s / phi;
            let b = std::f64::consts::TAU * s / psi;
            let q = Quaternion::new(big_r * b.cos(), r * a.sin(), r * a.cos(), big_r * b.sin());
            UnitQuaternion::from_quaternion(q)
                .to_rotation_matrix()
                .into_inner()
        })
        .collect()
}

/// Global measures of one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GlobalMeasures {
    /// Unilateral global dexterity `UD_g` (eq 37): mean UD₁ over the workspace samples.
    pub ud_g: f64,
    /// Unilateral global force amplification `UF_g` (eq 38): mean UF₁.
    pub uf_g: f64,
    /// Unilateral maximum dexterity gradient `GUD_g` (eq 39): max ‖∇UD₁‖ over the samples,
    /// gradient with respect to the Euler angles in radians (central differences);
    /// `None` when not requested.
    pub gud_g: Option<f64>,
    /// Samples inside the workspace, `N_w`.
    pub samples: usize,
    /// Samples drawn on SO(3).
    pub drawn: usize,
}

/// Step of the central differences of ∇UD₁ (rad).
const GRAD_STEP: f64 = 1e-5;

/// `UD_g`, `UF_g` (and `GUD_g` when `gradient`) of the spherical design over `rotations`.
pub fn spherical_global(
    mech: &Spherical,
    rotations: &[Matrix3<f64>],
    gradient: bool,
) -> Result<GlobalMeasures> {
    if rotations.is_empty() {
        return Err(TendonError::InvalidArgument(
            "the global measures need at least one sampled rotation".into(),
        ));
    }
    let (mut ud, mut uf, mut gud, mut count) = (0.0, 0.0, 0.0f64, 0usize);
    for r in rotations {
        let e = euler_angles(r);
        if !mech.in_workspace(e) {
            continue;
        }
        let d = dexterity(&mech.jacobian(r))?;
        ud += d.ud1;
        uf += d.uf1;
        count += 1;
        if gradient {
            gud = gud.max(ud1_gradient(mech, e)?);
        }
    }
    let w = if count > 0 { 1.0 / count as f64 } else { 0.0 };
    Ok(GlobalMeasures {
        ud_g: ud * w,
        uf_g: uf * w,
        gud_g: gradient.then_some(gud),
        samples: count,
        drawn: rotations.len(),
    })
}

/// ‖∇UD₁‖ at Euler angles `e` by central differences.
pub fn ud1_gradient(mech: &Spherical, e: [f64; 3]) -> Result<f64> {
    let mut g2 = 0.0;
    for k in 0..3 {
        let (mut hi, mut lo) = (e, e);
        hi[k] += GRAD_STEP;
        lo[k] -= GRAD_STEP;
        let d = (dexterity(&mech.jacobian_euler(hi))?.ud1
            - dexterity(&mech.jacobian_euler(lo))?.ud1)
            / (2.0 * GRAD_STEP);
        g2 += d * d;
    }
    Ok(g2.sqrt())
}
