//! Surfaces in Gauss coordinates α = (u, v) with their normalized Gauss frames and the metric,
//! curvature and torsion forms of Montana (1988), used by the rolling equations (14)-(15).
//!
//! Every surface is given in its own frame {S}; a [`PlacedSurface`] fixes {S} in a body frame.
//! The coordinates are orthogonal, so the metric is diagonal, `M = diag(‖f_u‖, ‖f_v‖)`, the Gauss
//! frame is `x = f_u/‖f_u‖`, `y = f_v/‖f_v‖`, `z = x × y` (outward normal), and
//!
//! ```text
//! K = [xᵀ; yᵀ] [z_u/‖f_u‖, z_v/‖f_v‖]   (curvature form, 2×2, symmetric)
//! T = yᵀ [x_u/‖f_u‖, x_v/‖f_v‖]         (torsion form, 1×2)
//! ```
//!
//! Sphere, cylinder and hyperboloid of one sheet are surfaces of revolution about the z axis of
//! {S}, `f(u, v) = (ρ(v) cos u, ρ(v) sin u, v)` (u the longitude, v the height), for which, with
//! `w = √(1 + ρ'²)`: `M = diag(ρ, w)`, `K = diag(1/(ρ w), −ρ''/w³)`, `T = [−ρ'/(ρ w), 0]`.
//! The plane is `f(u, v) = (u, v, 0)` with `M = I`, `K = 0`, `T = 0`.

use nalgebra::{Isometry3, Matrix2, Matrix3, RowVector2, Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// A surface of a body, in its own frame {S}. Lengths in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Surface {
    /// The plane z = 0, coordinates (x, y).
    Plane,
    /// Sphere of the given radius centred at the origin, axis z; coordinates (longitude, height).
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// Circular cylinder about the z axis; coordinates (angle, axial position).
    Cylinder {
        /// Radius (m).
        radius: f64,
    },
    /// Hyperboloid of one sheet x²/a² + y²/a² − z²/c² = 1 about the z axis (a saddle near its
    /// waist); coordinates (angle, height).
    Hyperboloid {
        /// Waist radius a (m).
        a: f64,
        /// Axial scale c (m); two crossed equal hyperboloids touch in a stable point contact when c > a.
        c: f64,
    },
}

/// Geometry of a surface at one point: position, Gauss frame (columns x, y, z) and the forms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalGeometry {
    /// Point f(α) in {S}.
    pub point: Vector3<f64>,
    /// Gauss frame in {S}: columns x, y (tangent) and z (outward normal).
    pub frame: Matrix3<f64>,
    /// Diagonal of the metric form M.
    pub metric: Vector2<f64>,
    /// Curvature form K.
    pub curvature: Matrix2<f64>,
    /// Torsion form T.
    pub torsion: RowVector2<f64>,
}

impl Surface {
    /// Checks the parameters (positive radii, c > 0).
    pub fn validate(&self) -> Result<(), String> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be positive, got {v}"))
            }
        };
        match *self {
            Surface::Plane => Ok(()),
            Surface::Sphere { radius } | Surface::Cylinder { radius } => pos("radius", radius),
            Surface::Hyperboloid { a, c } => pos("a", a).and(pos("c", c)),
        }
    }

    /// Profile ρ(v), ρ'(v), ρ''(v) of a surface of revolution (`None` for the plane).
    fn profile(&self, v: f64) -> Option<(f64, f64, f64)> {
        match *self {
            Surface::Plane => None,
            Surface::Cylinder { radius } => Some((radius, 0.0, 0.0)),
            Surface::Sphere { radius } => {
                let rho = (radius * radius - v * v).max(1e-300).sqrt();
                let d1 = -v / rho;
                let d2 = -radius * radius / (rho * rho * rho);
                Some((rho, d1, d2))
            }
            Surface::Hyperboloid { a, c } => {
                let k = a * a / (c * c);
                let rho = a * (1.0 + v * v / (c * c)).sqrt();
                let d1 = k * v / rho;
                let d2 = k * (1.0 / rho - v * d1 / (rho * rho));
                Some((rho, d1, d2))
            }
        }
    }

    /// Point, Gauss frame, metric, curvature and torsion at α = (u, v).
    pub fn local(&self, alpha: Vector2<f64>) -> LocalGeometry {
        let (u, v) = (alpha.x, alpha.y);
        match self.profile(v) {
            None => LocalGeometry {
                point: Vector3::new(u, v, 0.0),
                frame: Matrix3::identity(),
                metric: Vector2::new(1.0, 1.0),
                curvature: Matrix2::zeros(),
                torsion: RowVector2::zeros(),
            },
            Some((rho, d1, d2)) => {
                let (s, c) = u.sin_cos();
                let w = (1.0 + d1 * d1).sqrt();
                let x = Vector3::new(-s, c, 0.0);
                let y = Vector3::new(d1 * c, d1 * s, 1.0) / w;
                let z = Vector3::new(c, s, -d1) / w;
                LocalGeometry {
                    point: Vector3::new(rho * c, rho * s, v),
                    frame: Matrix3::from_columns(&[x, y, z]),
                    metric: Vector2::new(rho, w),
                    curvature: Matrix2::new(1.0 / (rho * w), 0.0, 0.0, -d2 / (w * w * w)),
                    torsion: RowVector2::new(-d1 / (rho * w), 0.0),
                }
            }
        }
    }

    /// Gauss coordinates of the point of the surface nearest to `p` (in {S}) along the normal:
    /// exact for the plane, the sphere and the cylinder; for the hyperboloid the angle is exact
    /// and the height is that of `p` (adequate near the waist, where it is used).
    pub fn coordinates_of(&self, p: Vector3<f64>) -> Vector2<f64> {
        match *self {
            Surface::Plane => Vector2::new(p.x, p.y),
            Surface::Sphere { radius } => {
                let n = p.norm().max(1e-300);
                Vector2::new(p.y.atan2(p.x), p.z * radius / n)
            }
            Surface::Cylinder { .. } | Surface::Hyperboloid { .. } => {
                Vector2::new(p.y.atan2(p.x), p.z)
            }
        }
    }
}

/// A surface fixed in a body: the pose of its frame {S} in the body frame {B}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedSurface {
    /// The surface in {S}.
    pub surface: Surface,
    /// Pose of {S} in {B}.
    pub pose: Isometry3<f64>,
}

impl PlacedSurface {
    /// Contact frame at α in the body frame: rotation (columns x, y, z) and origin.
    pub fn frame_in_body(
        &self,
        alpha: Vector2<f64>,
    ) -> (Matrix3<f64>, Vector3<f64>, LocalGeometry) {
        let g = self.surface.local(alpha);
        let r = self.pose.rotation.to_rotation_matrix();
        (
            r.matrix() * g.frame,
            self.pose.translation.vector + r * g.point,
            g,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Finite-difference forms from the parametrization alone, to check the closed forms.
    fn numeric_forms(
        s: &Surface,
        a: Vector2<f64>,
    ) -> (Vector2<f64>, Matrix2<f64>, RowVector2<f64>) {
        let h = 1e-6;
        let du = Vector2::new(h, 0.0);
        let dv = Vector2::new(0.0, h);
        let g = s.local(a);
        let (gup, gum) = (s.local(a + du), s.local(a - du));
        let (gvp, gvm) = (s.local(a + dv), s.local(a - dv));
        let fu = (gup.point - gum.point) / (2.0 * h);
        let fv = (gvp.point - gvm.point) / (2.0 * h);
        let col = |m: &Matrix3<f64>, i: usize| -> Vector3<f64> { m.column(i).into() };
        let zu = (col(&gup.frame, 2) - col(&gum.frame, 2)) / (2.0 * h) / fu.norm();
        let zv = (col(&gvp.frame, 2) - col(&gvm.frame, 2)) / (2.0 * h) / fv.norm();
        let xu = (col(&gup.frame, 0) - col(&gum.frame, 0)) / (2.0 * h) / fu.norm();
        let xv = (col(&gvp.frame, 0) - col(&gvm.frame, 0)) / (2.0 * h) / fv.norm();
        let (x, y) = (col(&g.frame, 0), col(&g.frame, 1));
        (
            Vector2::new(fu.norm(), fv.norm()),
            Matrix2::new(x.dot(&zu), x.dot(&zv), y.dot(&zu), y.dot(&zv)),
            RowVector2::new(y.dot(&xu), y.dot(&xv)),
        )
    }

    #[test]
    fn closed_forms_match_finite_differences() {
        let surfaces = [
            Surface::Plane,
            Surface::Sphere { radius: 0.02 },
            Surface::Cylinder { radius: 0.006 },
            Surface::Hyperboloid { a: 0.008, c: 0.012 },
        ];
        for s in &surfaces {
            for &(u, v) in &[(0.0, 0.0), (0.7, 0.004), (-2.0, -0.006)] {
                let a = Vector2::new(u, v);
                let g = s.local(a);
                let (m, k, t) = numeric_forms(s, a);
                assert!(
                    (g.metric - m).norm() < 1e-6,
                    "{s:?} metric {:?} vs {m:?}",
                    g.metric
                );
                assert!(
                    (g.curvature - k).norm() < 1e-4 * (1.0 + k.norm()),
                    "{s:?} K {:?} vs {k:?}",
                    g.curvature
                );
                assert!(
                    (g.torsion - t).norm() < 1e-4 * (1.0 + t.norm()),
                    "{s:?} T {:?} vs {t:?}",
                    g.torsion
                );
                // Right-handed orthonormal frame with z along the outward normal.
                assert!((g.frame.transpose() * g.frame - Matrix3::identity()).norm() < 1e-12);
                assert!((g.frame.determinant() - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn known_curvatures() {
        let g = Surface::Sphere { radius: 0.02 }.local(Vector2::new(0.3, 0.01));
        assert!((g.curvature - Matrix2::identity() * 50.0).norm() < 1e-9);
        let g = Surface::Cylinder { radius: 0.005 }.local(Vector2::new(1.0, 0.3));
        assert!((g.curvature - Matrix2::new(200.0, 0.0, 0.0, 0.0)).norm() < 1e-9);
        // Hyperboloid waist: convex 1/a around, concave −a/c² along the meridian (a saddle).
        let (a, c) = (0.008, 0.012);
        let g = Surface::Hyperboloid { a, c }.local(Vector2::new(0.0, 0.0));
        assert!((g.curvature[(0, 0)] - 1.0 / a).abs() < 1e-9);
        assert!((g.curvature[(1, 1)] + a / (c * c)).abs() < 1e-9);
    }

    #[test]
    fn coordinates_invert_points() {
        for s in [
            Surface::Plane,
            Surface::Sphere { radius: 0.02 },
            Surface::Cylinder { radius: 0.006 },
        ] {
            let a = Vector2::new(0.4, 0.003);
            let p = s.local(a).point;
            assert!((s.coordinates_of(p) - a).norm() < 1e-12);
        }
    }
}
