//! The tendon-actuated spherical mechanism with square platform (Kurtz & Hayward, section 5,
//! Fig. 4), with a geometry derived to reproduce eq 36 and the stated Euler-angle workspace.
//!
//! Derivation (`l_d = 1`). The platform pivots about its centre O (ball joint). Its four tendon
//! attachment points are the corners of a square at distance `l_d = 1` from O, at azimuths
//! 135°, 45°, 315°, 225° (tendons 1-4) in the platform plane z = 0. The tendons run to two base
//! points `b± = (0, ±l_b, l_p)`: tendons 1, 2 to `b+`, tendons 3, 4 to `b−`. With the platform
//! rotated by R, tendon i has length `L_i = ‖b_i − R r_i‖`, and a unit tension exerts the moment
//! `R r_i × b_i / L_i` about O; this is row i of J (`w = Jᵀf`, eq 1; `L̇_i = −J_i·ω` with ω the
//! spatial angular velocity). At R = I, `L² = 1 + l_b² + l_p² − √2 l_b`
//! `= 1/2 + (1/√2 − l_b)² + l_p²` and `J = J₍₃₆₎/√2` exactly: eq 36 up to scale.
//!
//! Workspace (Euler angles ψ about x, then φ about the new y, then θ about the new z, i.e.
//! `R = R_x(ψ) R_y(φ) R_z(θ)`): `|θ| ≤ 45°` (a corner passes under its base point and both of
//! its tendons lose their moment about the normal), `|φ| ≤ 90°`, `|ψ| ≤ arctan(l_p/l_b)` (a base
//! point enters the platform plane, eqs 42-43). UD₁ > 0 inside and falls to 0 on these faces
//! (tested); the other region with UD₁ > 0 (the platform turned by 180°, tendons through the
//! platform) is not reachable and not counted.
//!
//! Inversion: `b ↦ b/‖b‖²`, i.e. `(l_b, l_p) ↦ (l_b, l_p)/(l_b² + l_p²)`, keeps the corners on
//! the unit sphere and maps `‖b − Rr‖` to `‖b − Rr‖/‖b‖` for every R, so J is multiplied by
//! `1/√(l_b² + l_p²)` at every orientation: UD₁ and UD_g are invariant (Table 1, designs A, B).

use crate::error::{Result, TendonError};
use nalgebra::{DMatrix, Matrix3, Rotation3, Vector3};

/// Design of the spherical mechanism: base offset `l_b` and height `l_p`, with `l_d = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spherical {
    /// Lateral offset of the base points, in units of `l_d`.
    pub lb: f64,
    /// Height of the base points above the pivot, in units of `l_d`.
    pub lp: f64,
}

impl Spherical {
    /// A design; both lengths must be positive and finite.
    pub fn new(lb: f64, lp: f64) -> Result<Self> {
        for (name, v) in [("l_b", lb), ("l_p", lp)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(TendonError::InvalidArgument(format!(
                    "{name} = {v} must be positive and finite"
                )));
            }
        }
        Ok(Spherical { lb, lp })
    }

    /// The inverted design `(l_b, l_p)/(l_b² + l_p²)` with the same UD₁ everywhere.
    pub fn inverted(&self) -> Spherical {
        let s = self.lb * self.lb + self.lp * self.lp;
        Spherical {
            lb: self.lb / s,
            lp: self.lp / s,
        }
    }

    /// Corners (platform frame) and base points of tendons 1-4.
    fn points(&self) -> [(Vector3<f64>, Vector3<f64>); 4] {
        let c = std::f64::consts::FRAC_1_SQRT_2;
        let up = Vector3::new(0.0, self.lb, self.lp);
        let down = Vector3::new(0.0, -self.lb, self.lp);
        [
            (Vector3::new(-c, c, 0.0), up),
            (Vector3::new(c, c, 0.0), up),
            (Vector3::new(c, -c, 0.0), down),
            (Vector3::new(-c, -c, 0.0), down),
        ]
    }

    /// The 4×3 Jacobian at platform orientation `r` (rows = tendons, spatial angular velocity).
    pub fn jacobian(&self, r: &Matrix3<f64>) -> DMatrix<f64> {
        let mut j = DMatrix::zeros(4, 3);
        for (i, (corner, base)) in self.points().iter().enumerate() {
            let p = r * corner;
            let row = p.cross(base) / (base - p).norm();
            for k in 0..3 {
                j[(i, k)] = row[k];
            }
        }
        j
    }

    /// The Jacobian at Euler angles (ψ, φ, θ), radians.
    pub fn jacobian_euler(&self, euler: [f64; 3]) -> DMatrix<f64> {
        self.jacobian(&euler_matrix(euler))
    }

    /// Eq 36 as printed: J at the centre of the workspace.
    pub fn jacobian_36(&self) -> DMatrix<f64> {
        let (b, p) = (self.lb, self.lp);
        let s = (0.5 + (std::f64::consts::FRAC_1_SQRT_2 - b).powi(2) + p * p).sqrt();
        DMatrix::from_row_slice(4, 3, &[p, p, -b, p, -p, b, -p, -p, -b, -p, p, b]) / s
    }

    /// `arctan(l_p/l_b)`, the ψ limit of the workspace.
    pub fn psi_limit(&self) -> f64 {
        (self.lp / self.lb).atan()
    }

    /// Membership test of the workspace box (radians).
    pub fn in_workspace(&self, euler: [f64; 3]) -> bool {
        let [psi, phi, theta] = euler;
        psi.abs() <= self.psi_limit()
            && phi.abs() <= std::f64::consts::FRAC_PI_2
            && theta.abs() <= std::f64::consts::FRAC_PI_4
    }
}

/// `R_x(ψ) R_y(φ) R_z(θ)`.
pub fn euler_matrix([psi, phi, theta]: [f64; 3]) -> Matrix3<f64> {
    let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), psi);
    let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), phi);
    let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), theta);
    (rx * ry * rz).into_inner()
}

/// Euler angles (ψ, φ, θ) of `R = R_x(ψ) R_y(φ) R_z(θ)`, φ in [−90°, 90°].
pub fn euler_angles(r: &Matrix3<f64>) -> [f64; 3] {
    let phi = r[(0, 2)].clamp(-1.0, 1.0).asin();
    let psi = (-r[(1, 2)]).atan2(r[(2, 2)]);
    let theta = (-r[(0, 1)]).atan2(r[(0, 0)]);
    [psi, phi, theta]
}
