//! Rigid-body kinematics (section II-A): twists, the exponential map, the product of
//! exponentials (1), adjoints and body Jacobians. Conventions of Murray, Li & Sastry (the paper's
//! ref. \[16\]): a twist is ξ = (v, ω), a wrench F = (f, m), both 6-vectors.

use nalgebra::{Isometry3, Matrix3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// ŵ: the skew matrix of w (ŵ x = w × x).
pub fn hat(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// exp(ξ̂ θ) for the twist ξ = (v, ω) (ω need not be a unit vector).
pub fn twist_exp(xi: &Vector6<f64>, theta: f64) -> Isometry3<f64> {
    let v = Vector3::new(xi[0], xi[1], xi[2]);
    let w = Vector3::new(xi[3], xi[4], xi[5]);
    let wn = w.norm();
    if wn < 1e-12 {
        return Isometry3::from_parts(Translation3::from(v * theta), UnitQuaternion::identity());
    }
    let phi = wn * theta;
    let rot = UnitQuaternion::from_scaled_axis(w * theta);
    let wh = hat(&w);
    // V = Iθ + (1 − cos φ)/|ω|² ŵ + (φ − sin φ)/|ω|³ ŵ².
    let vmat = Matrix3::identity() * theta
        + wh * ((1.0 - phi.cos()) / (wn * wn))
        + wh * wh * ((phi - phi.sin()) / (wn * wn * wn));
    Isometry3::from_parts(Translation3::from(vmat * v), rot)
}

/// Ad_g = [[R, p̂R], [0, R]]: maps twists from the frame of g to the frame it is expressed in.
pub fn adjoint(g: &Isometry3<f64>) -> Matrix6<f64> {
    let r = g.rotation.to_rotation_matrix().into_inner();
    let p = g.translation.vector;
    let mut ad = Matrix6::zeros();
    ad.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    ad.fixed_view_mut::<3, 3>(0, 3).copy_from(&(hat(&p) * r));
    ad.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    ad
}

/// Ad_g^{-T} = Ad_{g⁻¹}ᵀ: maps wrenches given in frame C to frame B for g = g_BC (eqs (2), (10)).
pub fn wrench_transform(g_bc: &Isometry3<f64>) -> Matrix6<f64> {
    adjoint(&g_bc.inverse()).transpose()
}

/// A rigid body with its barycentric frame {B_i} (section II-A).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Name (for messages).
    #[serde(default)]
    pub name: String,
    /// g_PB(0): the initial pose of {B_i} in the palm frame {P} (JSON: see [`super::frame`]).
    #[serde(with = "super::frame::serde_frame", rename = "pose")]
    pub initial: Isometry3<f64>,
    /// The six twists ξ_ij of (1), in {P}; default the unit basis (v_x, v_y, v_z, ω_x, ω_y, ω_z).
    #[serde(default = "unit_twists")]
    pub twists: [Vector6<f64>; 6],
    /// Mass (kg).
    #[serde(default = "unit_mass")]
    pub mass: f64,
    /// Inertia about the barycentre in {B_i} (kg·m²; JSON: 9 numbers, column-major).
    #[serde(default = "Matrix3::identity")]
    pub inertia: Matrix3<f64>,
}

fn unit_twists() -> [Vector6<f64>; 6] {
    std::array::from_fn(|j| {
        let mut v = Vector6::zeros();
        v[j] = 1.0;
        v
    })
}

fn unit_mass() -> f64 {
    1.0
}

impl Body {
    /// A body at `initial` with unit-basis twists, unit mass and unit inertia.
    pub fn new(name: impl Into<String>, initial: Isometry3<f64>) -> Self {
        Body {
            name: name.into(),
            initial,
            twists: unit_twists(),
            mass: 1.0,
            inertia: Matrix3::identity(),
        }
    }

    /// g_PB(θ) = (Π_j exp(ξ̂_j θ_j)) g_PB(0), eq (1).
    pub fn pose(&self, theta: &[f64; 6]) -> Isometry3<f64> {
        let mut g = Isometry3::identity();
        for (xi, &t) in self.twists.iter().zip(theta) {
            g *= twist_exp(xi, t);
        }
        g * self.initial
    }

    /// Body Jacobian J^{B}_{PB}(θ) (6×6): the body twist of {B_i} is J θ̇. Column j is
    /// Ad_{g(θ)}⁻¹ Ad_{Π_{l<j} exp(ξ̂_l θ_l)} ξ_j (spatial column mapped to the body frame).
    pub fn body_jacobian(&self, theta: &[f64; 6]) -> Matrix6<f64> {
        let g = self.pose(theta);
        let ad_inv = adjoint(&g.inverse());
        let mut prefix = Isometry3::identity();
        let mut j = Matrix6::zeros();
        for (col, (xi, &t)) in self.twists.iter().zip(theta).enumerate() {
            let spatial = adjoint(&prefix) * xi;
            j.set_column(col, &(ad_inv * spatial));
            prefix *= twist_exp(xi, t);
        }
        j
    }

    /// Generalized inertia blkdiag(m I₃, I_b) in {B_i}: one block of the mass matrix of (17), (20)
    /// (not to be confused with the stiffness map M of (19)).
    pub fn spatial_inertia(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.mass));
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.inertia);
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_of_a_revolute_twist_rotates_about_its_axis() {
        // Axis z through q = (1, 0, 0): ξ = (−ω × q, ω).
        let w = Vector3::z();
        let q = Vector3::new(1.0, 0.0, 0.0);
        let v = -w.cross(&q);
        let xi = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
        let g = twist_exp(&xi, std::f64::consts::FRAC_PI_2);
        // The origin rotates a quarter turn about (1, 0, 0) → (1, −1, 0).
        let p = g * nalgebra::Point3::origin();
        assert!((p - nalgebra::Point3::new(1.0, -1.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn body_jacobian_matches_finite_differences() {
        let body = Body::new(
            "b",
            Isometry3::new(Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.2, 0.1, -0.3)),
        );
        let theta = [0.1, -0.3, 0.2, 0.4, -0.5, 0.25];
        let j = body.body_jacobian(&theta);
        let g = body.pose(&theta);
        let h = 1e-6;
        for col in 0..6 {
            let mut tp = theta;
            tp[col] += h;
            let mut tm = theta;
            tm[col] -= h;
            // Body twist: (g⁻¹ ġ)^∨ by central differences of the matrices.
            let dg =
                (body.pose(&tp).to_homogeneous() - body.pose(&tm).to_homogeneous()) / (2.0 * h);
            let xi = g.inverse().to_homogeneous() * dg;
            let twist = Vector6::new(
                xi[(0, 3)],
                xi[(1, 3)],
                xi[(2, 3)],
                xi[(2, 1)],
                xi[(0, 2)],
                xi[(1, 0)],
            );
            assert!((twist - j.column(col)).norm() < 1e-7, "column {col}");
        }
    }
}
