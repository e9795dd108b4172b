//! Evolution of the contact points under pure rolling: Montana's equations (14)-(15), with the
//! relative curvature inverted as in Montana (1988) and Murray, Li & Sastry ch. 5 (the extracted
//! text of (14) lost the ⁻¹).
//!
//! Conventions. Body i carries the contact frame {C_i} (Gauss frame of its surface at α_i, z the
//! outward normal); body k carries {C_k} at α_k. At contact the frames share their origin and
//! `x_k = cos ψ x_i − sin ψ y_i`, `y_k = −sin ψ x_i − cos ψ y_i`, `z_k = −z_i` ([`flip`]). With
//! ω = (ω_x, ω_y) the rolling components of the angular velocity of k relative to i, in {C_i}:
//!
//! ```text
//! u_i = (K_i + K̃_k)⁻¹ (ω_y, −ω_x),   K̃_k = R_ψ K_k R_ψ,   R_ψ = [cos ψ, −sin ψ; −sin ψ, −cos ψ]
//! α̇_i = M_i⁻¹ u_i,   α̇_k = M_k⁻¹ R_ψ u_i,   ψ̇ = T_i u_i + T_k R_ψ u_i
//! ```
//!
//! u_i is the velocity of the contact point over surface i in {C_i}. This is (14) with the
//! paper's `P ω = (−ω_y, ω_x)` written for the angular velocity of i relative to k. When the
//! relative curvature is singular (two parallel cylinders in line contact) the pseudo-inverse is
//! used: the rolling component must then lie in its range (ω_x = 0 for the cylinders), which the
//! line-contact model guarantees by rolling about the cylinder axis only.

use super::surface::{LocalGeometry, PlacedSurface};
use nalgebra::{Isometry3, Matrix2, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector2};

/// Gauss coordinates of one contact: α_i on body i, α_k on body k, and the angle ψ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactCoords {
    /// Coordinates on the surface of body i.
    pub alpha_i: Vector2<f64>,
    /// Coordinates on the surface of body k.
    pub alpha_k: Vector2<f64>,
    /// Angle from x_k to x_i (rad), see [`flip`].
    pub psi: f64,
}

/// Rates of the contact coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoordRates {
    /// α̇_i.
    pub alpha_i: Vector2<f64>,
    /// α̇_k.
    pub alpha_k: Vector2<f64>,
    /// ψ̇.
    pub psi: f64,
}

/// The 2×2 matrix R_ψ (symmetric and involutory): {C_i} tangent coordinates to {C_k}'s.
pub fn r_psi(psi: f64) -> Matrix2<f64> {
    let (s, c) = psi.sin_cos();
    Matrix2::new(c, -s, -s, -c)
}

/// Axes of {C_k} in {C_i} (columns x_k, y_k, z_k) for the angle ψ.
pub fn flip(psi: f64) -> Matrix3<f64> {
    let (s, c) = psi.sin_cos();
    Matrix3::new(c, -s, 0.0, -s, -c, 0.0, 0.0, 0.0, -1.0)
}

/// ψ of two frames given in a common frame (columns x, y, z), from x_k = cos ψ x_i − sin ψ y_i.
pub fn psi_between(frame_i: &Matrix3<f64>, frame_k: &Matrix3<f64>) -> f64 {
    let xk = frame_k.column(0);
    (-xk.dot(&frame_i.column(1))).atan2(xk.dot(&frame_i.column(0)))
}

/// Pseudo-inverse of a symmetric 2×2 matrix (eigenvalues below `1e-9 ·` the largest in
/// modulus are dropped), in closed form: both kept, the inverse; one kept, λ, with the other μ,
/// (A − μ I) / ((λ − μ) λ), since A − μ I = (λ − μ) v vᵀ for the unit eigenvector v of λ.
fn pinv_sym2(a: &Matrix2<f64>) -> Matrix2<f64> {
    let (p, q, b) = (a[(0, 0)], a[(1, 1)], a[(0, 1)]);
    let (m, r) = (0.5 * (p + q), (0.25 * (p - q) * (p - q) + b * b).sqrt());
    let (l1, l2) = (m + r, m - r);
    let lmax = l1.abs().max(l2.abs());
    let keep = |l: f64| l.abs() > 1e-9 * lmax && l != 0.0;
    match (keep(l1), keep(l2)) {
        (true, true) => Matrix2::new(q, -b, -b, p) / (p * q - b * b),
        (true, false) => (a - Matrix2::identity() * l2) / ((l1 - l2) * l1),
        (false, true) => (a - Matrix2::identity() * l1) / ((l2 - l1) * l2),
        (false, false) => Matrix2::zeros(),
    }
}

/// One classical Runge–Kutta (RK4) step of Montana's equations (14) from `c` at time `t` over
/// `h` (s), for the rolling velocity `omega(t)` (in {C_i}) of k on the surfaces `si`, `sk`.
pub fn rk4_step(
    si: &PlacedSurface,
    sk: &PlacedSurface,
    c: &ContactCoords,
    omega: &impl Fn(f64) -> Vector2<f64>,
    t: f64,
    h: f64,
) -> ContactCoords {
    let f = |c: &ContactCoords, t: f64| {
        rates(
            &si.surface.local(c.alpha_i),
            &sk.surface.local(c.alpha_k),
            c.psi,
            omega(t),
        )
    };
    let add = |c: &ContactCoords, r: &CoordRates, s: f64| ContactCoords {
        alpha_i: c.alpha_i + r.alpha_i * s,
        alpha_k: c.alpha_k + r.alpha_k * s,
        psi: c.psi + r.psi * s,
    };
    let k1 = f(c, t);
    let k2 = f(&add(c, &k1, h / 2.0), t + h / 2.0);
    let k3 = f(&add(c, &k2, h / 2.0), t + h / 2.0);
    let k4 = f(&add(c, &k3, h), t + h);
    ContactCoords {
        alpha_i: c.alpha_i
            + (k1.alpha_i + 2.0 * k2.alpha_i + 2.0 * k3.alpha_i + k4.alpha_i) * h / 6.0,
        alpha_k: c.alpha_k
            + (k1.alpha_k + 2.0 * k2.alpha_k + 2.0 * k3.alpha_k + k4.alpha_k) * h / 6.0,
        psi: c.psi + (k1.psi + 2.0 * k2.psi + 2.0 * k3.psi + k4.psi) * h / 6.0,
    }
}

/// Montana's equations (14): rates of (α_i, α_k, ψ) for the rolling angular velocity
/// `omega = (ω_x, ω_y)` of k relative to i in {C_i}.
pub fn rates(gi: &LocalGeometry, gk: &LocalGeometry, psi: f64, omega: Vector2<f64>) -> CoordRates {
    let rp = r_psi(psi);
    let rel = gi.curvature + rp * gk.curvature * rp;
    let ui = pinv_sym2(&rel) * Vector2::new(omega.y, -omega.x);
    let uk = rp * ui;
    CoordRates {
        alpha_i: ui.component_div(&gi.metric),
        alpha_k: uk.component_div(&gk.metric),
        psi: (gi.torsion * ui)[0] + (gk.torsion * uk)[0],
    }
}

/// Pose of body k in the world when its surface touches that of body i (pose `gi`) at the
/// coordinates `c`, the frames related by [`flip`]: the forward kinematics of one rolling contact.
pub fn place_k(
    gi: &Isometry3<f64>,
    si: &PlacedSurface,
    sk: &PlacedSurface,
    c: &ContactCoords,
) -> Isometry3<f64> {
    let (ri, pi, _) = si.frame_in_body(c.alpha_i);
    let (rk, pk, _) = sk.frame_in_body(c.alpha_k);
    let rot_i = gi.rotation.to_rotation_matrix();
    let ci_rot = rot_i.matrix() * ri;
    let ci_pos = gi.translation.vector + rot_i * pi;
    let ck_rot = ci_rot * flip(c.psi);
    // g_k · (rk, pk) = (ck_rot, ci_pos)
    let rot_k = ck_rot * rk.transpose();
    let pos_k = ci_pos - rot_k * pk;
    Isometry3::from_parts(
        Translation3::from(pos_k),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rot_k)),
    )
}

#[cfg(test)]
mod tests {
    use super::super::surface::Surface;
    use super::*;
    use nalgebra::Vector3;

    fn placed(surface: Surface, columns: [Vector3<f64>; 3]) -> PlacedSurface {
        let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&columns));
        PlacedSurface {
            surface,
            pose: Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_rotation_matrix(&r),
            ),
        }
    }

    /// RK4 integration of (14) for a rolling velocity ω(t) (in {C_i}) with body i fixed at the origin.
    fn integrate(
        si: &PlacedSurface,
        sk: &PlacedSurface,
        c0: ContactCoords,
        omega: impl Fn(f64) -> Vector2<f64>,
        t_end: f64,
        steps: usize,
    ) -> Vec<ContactCoords> {
        let h = t_end / steps as f64;
        let mut out = vec![c0];
        let mut c = c0;
        for n in 0..steps {
            c = rk4_step(si, sk, &c, &omega, n as f64 * h, h);
            out.push(c);
        }
        out
    }

    /// Checks that the poses of k composed from the coordinates roll on the fixed body i: the
    /// angular velocity of k (finite differences of the composed poses) equals the prescribed ω
    /// (no spin about the normal) and the material point of k at the contact is at rest.
    fn assert_rolls(
        si: &PlacedSurface,
        sk: &PlacedSurface,
        path: &[ContactCoords],
        omega: impl Fn(f64) -> Vector2<f64>,
        h: f64,
    ) {
        let gi = Isometry3::identity();
        for n in (1..path.len() - 1).step_by(path.len() / 10) {
            let g0 = place_k(&gi, si, sk, &path[n - 1]);
            let g1 = place_k(&gi, si, sk, &path[n]);
            let g2 = place_k(&gi, si, sk, &path[n + 1]);
            let rot = g1.rotation.to_rotation_matrix();
            let rdot = (g2.rotation.to_rotation_matrix().matrix()
                - g0.rotation.to_rotation_matrix().matrix())
                / (2.0 * h);
            let w_hat = rdot * rot.matrix().transpose();
            let w = Vector3::new(w_hat[(2, 1)], w_hat[(0, 2)], w_hat[(1, 0)]);
            let (rci, pci, _) = si.frame_in_body(path[n].alpha_i);
            let om = omega(n as f64 * h);
            let expected = rci * Vector3::new(om.x, om.y, 0.0);
            assert!(
                (w - expected).norm() < 1e-5 * (1.0 + expected.norm()),
                "ω {w:?} vs {expected:?}"
            );
            let vel = (g2.translation.vector - g0.translation.vector) / (2.0 * h);
            let contact_vel = vel + w.cross(&(pci - g1.translation.vector));
            assert!(
                contact_vel.norm() < 1e-6,
                "contact point slips at {contact_vel:?}"
            );
        }
    }

    /// A sphere of radius 0.02 resting on the plane z = 0, its revolution axis along `axis`
    /// (a horizontal body axis), so that the bottom point lies on its equator.
    fn sphere_on_plane(axis: Vector3<f64>) -> (PlacedSurface, PlacedSurface, ContactCoords, f64) {
        let r = 0.02;
        let plane = placed(Surface::Plane, [Vector3::x(), Vector3::y(), Vector3::z()]);
        let sphere = placed(
            Surface::Sphere { radius: r },
            [-Vector3::z(), axis.cross(&-Vector3::z()), axis],
        );
        let bottom = sphere
            .pose
            .inverse_transform_point(&(-r * Vector3::z()).into())
            .coords;
        let alpha_k = sphere.surface.coordinates_of(bottom);
        let (fk, _, _) = sphere.frame_in_body(alpha_k);
        let psi = psi_between(&Matrix3::identity(), &fk);
        let c0 = ContactCoords {
            alpha_i: Vector2::zeros(),
            alpha_k,
            psi,
        };
        // The composed pose puts the sphere centre at height r.
        let g = place_k(&Isometry3::identity(), &plane, &sphere, &c0);
        assert!((g.translation.vector - Vector3::new(0.0, 0.0, r)).norm() < 1e-12);
        (plane, sphere, c0, r)
    }

    #[test]
    fn sphere_rolls_on_plane_along_a_straight_line() {
        let (plane, sphere, c0, r) = sphere_on_plane(Vector3::y());
        let w0 = 3.0;
        let omega = |_t: f64| Vector2::new(0.0, w0);
        let (t_end, steps) = (0.5, 500);
        let path = integrate(&plane, &sphere, c0, omega, t_end, steps);
        for (n, c) in path.iter().enumerate() {
            let t = n as f64 * t_end / steps as f64;
            // Known answer: the contact advances r·θ along x on the plane and on the sphere's equator.
            assert!((c.alpha_i - Vector2::new(r * w0 * t, 0.0)).norm() < 1e-12);
            assert!((c.alpha_k.y - c0.alpha_k.y).abs() < 1e-12);
            assert!(((c.alpha_k.x - c0.alpha_k.x).abs() - w0 * t).abs() < 1e-9);
            let g = place_k(&Isometry3::identity(), &plane, &sphere, c);
            let expected = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), w0 * t);
            assert!(g.rotation.angle_to(&expected) < 1e-9);
            assert!((g.translation.vector - Vector3::new(r * w0 * t, 0.0, r)).norm() < 1e-12);
        }
        assert_rolls(&plane, &sphere, &path, omega, t_end / steps as f64);
    }

    #[test]
    fn sphere_rolls_on_plane_along_a_circle() {
        let (plane, sphere, c0, r) = sphere_on_plane(Vector3::x());
        let (v, rho) = (0.05, 0.03);
        // Contact velocity on the plane v (−sin(vt/ρ), cos(vt/ρ)): ω = (−v/r cos, −v/r sin).
        let omega = move |t: f64| {
            let a = v * t / rho;
            Vector2::new(-v / r * a.cos(), -v / r * a.sin())
        };
        let (t_end, steps) = (0.6, 1200);
        let h = t_end / steps as f64;
        let path = integrate(&plane, &sphere, c0, omega, t_end, steps);
        let mut rot = UnitQuaternion::identity();
        for (n, c) in path.iter().enumerate() {
            let t = n as f64 * h;
            let a = v * t / rho;
            let expected = Vector2::new(rho * (a.cos() - 1.0), rho * a.sin());
            assert!(
                (c.alpha_i - expected).norm() < 1e-9,
                "plane path {:?} vs {expected:?}",
                c.alpha_i
            );
            // Orientation integrated independently from ω (midpoint exponential steps).
            let g = place_k(&Isometry3::identity(), &plane, &sphere, c);
            assert!(
                g.rotation.angle_to(&rot) < 1e-5,
                "orientation drift at t = {t}"
            );
            assert!((g.translation.vector.z - r).abs() < 1e-9);
            let om = omega(t + h / 2.0);
            rot = UnitQuaternion::from_scaled_axis(Vector3::new(om.x, om.y, 0.0) * h) * rot;
        }
        // The sphere's contact left its equator: the torsion form took part.
        assert!(path.iter().any(|c| c.alpha_k.y.abs() > 0.1 * r));
        assert_rolls(&plane, &sphere, &path, omega, h);
    }

    #[test]
    fn cylinder_rolls_on_cylinder() {
        let (r1, r2) = (0.006, 0.004);
        // Fixed cylinder i, axis along world y, u = 0 at the top; rolling cylinder k on top of it.
        let ci = placed(
            Surface::Cylinder { radius: r1 },
            [Vector3::z(), Vector3::x(), Vector3::y()],
        );
        let ck = placed(
            Surface::Cylinder { radius: r2 },
            [-Vector3::z(), -Vector3::x(), Vector3::y()],
        );
        let (fi, _, _) = ci.frame_in_body(Vector2::zeros());
        let (fk0, _, _) = ck.frame_in_body(Vector2::zeros());
        let psi = psi_between(&fi, &fk0);
        assert!((psi.abs() - std::f64::consts::PI).abs() < 1e-12);
        let c0 = ContactCoords {
            alpha_i: Vector2::zeros(),
            alpha_k: Vector2::zeros(),
            psi,
        };
        let w0 = 2.0;
        let omega = |_t: f64| Vector2::new(0.0, w0);
        let (t_end, steps) = (0.6, 600);
        let path = integrate(&ci, &ck, c0, omega, t_end, steps);
        for (n, c) in path.iter().enumerate() {
            let theta = w0 * n as f64 * t_end / steps as f64;
            // Equal arcs on both cylinders: r1·u_i = r2·|u_k|, and θ = u_i (r1 + r2)/r2.
            let ui = theta * r2 / (r1 + r2);
            assert!((c.alpha_i - Vector2::new(ui, 0.0)).norm() < 1e-12);
            assert!((c.alpha_k.x.abs() - theta * r1 / (r1 + r2)).abs() < 1e-12);
            let g = place_k(&Isometry3::identity(), &ci, &ck, c);
            let centre = (r1 + r2) * Vector3::new(ui.sin(), 0.0, ui.cos());
            assert!((g.translation.vector - centre).norm() < 1e-12);
            let expected = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta);
            assert!(g.rotation.angle_to(&expected) < 1e-9);
        }
        assert_rolls(&ci, &ck, &path, omega, t_end / steps as f64);
    }

    #[test]
    fn crossed_hyperboloids_roll_in_two_directions() {
        let (a, c) = (0.008, 0.014);
        let hi = placed(
            Surface::Hyperboloid { a, c },
            [Vector3::z(), Vector3::x(), Vector3::y()],
        );
        let hk = placed(
            Surface::Hyperboloid { a, c },
            [Vector3::x(), Vector3::y(), Vector3::z()],
        );
        // Crossed at the waists (ψ = π/2): the relative curvature is positive definite.
        let psi = std::f64::consts::FRAC_PI_2;
        let c0 = ContactCoords {
            alpha_i: Vector2::zeros(),
            alpha_k: Vector2::zeros(),
            psi,
        };
        let rel = hi.surface.local(Vector2::zeros()).curvature
            + r_psi(psi) * hk.surface.local(Vector2::zeros()).curvature * r_psi(psi);
        assert!(rel.symmetric_eigenvalues().min() > 0.0);
        let omega = |t: f64| Vector2::new(1.5 * (3.0 * t).cos(), 2.0);
        let (t_end, steps) = (0.3, 600);
        let path = integrate(&hi, &hk, c0, omega, t_end, steps);
        assert_rolls(&hi, &hk, &path, omega, t_end / steps as f64);
    }

    #[test]
    fn closed_form_pseudo_inverse_matches_the_eigen_decomposition() {
        let eigen_pinv = |a: &Matrix2<f64>| {
            let s = nalgebra::SymmetricEigen::new(*a);
            let lmax = s.eigenvalues.amax();
            let mut out = Matrix2::zeros();
            for j in 0..2 {
                let l = s.eigenvalues[j];
                if l.abs() > 1e-9 * lmax && l != 0.0 {
                    let v = s.eigenvectors.column(j);
                    out += v * v.transpose() / l;
                }
            }
            out
        };
        let mut cases = vec![
            Matrix2::new(2.0, 0.0, 0.0, 0.0),
            Matrix2::new(1.0, 1.0, 1.0, 1.0),
            Matrix2::new(0.0, 0.0, 0.0, 0.0),
            Matrix2::new(-3.0, 0.5, 0.5, 2.0),
            Matrix2::new(0.0, -1.0, -1.0, 0.0),
        ];
        for k in 0..200 {
            let t = k as f64 * 0.37;
            cases.push(Matrix2::new(
                t.sin() * 50.0,
                t.cos(),
                t.cos(),
                (1.7 * t).sin() * 80.0,
            ));
        }
        for a in cases {
            let (x, y) = (pinv_sym2(&a), eigen_pinv(&a));
            assert!((x - y).amax() <= 1e-9 * (1.0 + y.amax()), "{a} {x} {y}");
        }
    }
}
