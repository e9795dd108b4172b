//! Free rigid bodies, eq (17) per body.
//!
//! Coordinates: the velocity of body j is the twist of its barycentric frame in {P},
//! θ̇_j = (v_j, ω_j) (barycentre velocity and angular velocity, both in {P}); its wrench F_j is the
//! force and the moment about the barycentre in {P}. Then (17) reads
//! `F_j = M_j θ̈_j + C_j θ̇_j + N_j` with `M_j = blkdiag(m I, R I_B Rᵀ)`, `C_j θ̇_j = (0, ω × I ω)` and
//! `N_j = (−m g, 0)` (gravity g), the block form (20).
//!
//! The bodies are integrated together by the linearly implicit step of
//! [`super::dynamics::System::step`]; this module holds the body state, the inertia in {P} and
//! the pose update.

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

/// State of one body: pose in {P}, barycentre velocity and angular velocity in {P}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// Pose of the barycentric frame {B_j} in {P}.
    pub pose: Isometry3<f64>,
    /// Barycentre velocity (m/s).
    pub v: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub w: Vector3<f64>,
}

impl BodyState {
    /// At rest at `pose`.
    pub fn at_rest(pose: Isometry3<f64>) -> Self {
        BodyState {
            pose,
            v: Vector3::zeros(),
            w: Vector3::zeros(),
        }
    }

    /// Barycentre position.
    pub fn position(&self) -> Vector3<f64> {
        self.pose.translation.vector
    }

    /// Rotation matrix of the body frame.
    pub fn rotation(&self) -> Matrix3<f64> {
        *self.pose.rotation.to_rotation_matrix().matrix()
    }

    /// Velocity of the material point at `p` (in {P}).
    pub fn point_velocity(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.v + self.w.cross(&(p - self.position()))
    }
}

/// Below this sin²θ (θ < 1e-3 rad) [`rotation_vector`] takes the series; its first
/// neglected term is 5/112 sin⁶θ ≈ 5e-20 relative.
const SMALL_ANGLE_SIN2: f64 = 1e-6;

/// Rotation vector (axis · angle, angle in [0, π]) of a rotation matrix; robust near the
/// identity, where it tends to the vector of the skew-symmetric part. Small angles (the
/// contact misalignments and tracking errors of every step) take the series
/// θ/sin θ = 1 + sin²θ/6 + 3 sin⁴θ/40 on u = ½ vee(R − Rᵀ) = sin θ · axis, without the
/// quaternion and the arctangent.
pub fn rotation_vector(m: &Matrix3<f64>) -> Vector3<f64> {
    let u = 0.5
        * Vector3::new(
            m[(2, 1)] - m[(1, 2)],
            m[(0, 2)] - m[(2, 0)],
            m[(1, 0)] - m[(0, 1)],
        );
    let s2 = u.norm_squared();
    if s2 < SMALL_ANGLE_SIN2 && m.trace() > 1.0 {
        return u * (1.0 + s2 / 6.0 + 0.075 * s2 * s2);
    }
    let q = UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(*m));
    let (w, v) = (q.w, q.imag());
    let s = v.norm();
    let sign = if w < 0.0 { -1.0 } else { 1.0 };
    if s < 1e-12 {
        return 2.0 * sign * v;
    }
    2.0 * s.atan2(w.abs()) * sign * v / s
}

/// World inertia `R I_B Rᵀ` of a body with principal inertia `principal` along its axes.
pub fn world_inertia(rot: &Matrix3<f64>, principal: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::from_fn(|i, k| rot[(i, k)] * principal[k]) * rot.transpose()
}

/// Moves the pose by the twist over `h`: `p ← p + h v`, `R ← exp(h ω) R`.
pub fn advance_pose(s: &mut BodyState, h: f64) {
    let p = s.position() + h * s.v;
    let q = UnitQuaternion::from_scaled_axis(h * s.w) * s.pose.rotation;
    s.pose = Isometry3::from_parts(Translation3::from(p), q);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_vector_inverts_the_exponential() {
        for v in [
            Vector3::new(1e-9, -2e-9, 0.0),
            Vector3::new(0.3, -0.2, 0.9),
            Vector3::new(0.0, 3.0, 0.0),
            Vector3::zeros(),
        ] {
            let m = *UnitQuaternion::from_scaled_axis(v)
                .to_rotation_matrix()
                .matrix();
            assert!((rotation_vector(&m) - v).norm() < 1e-12, "{v:?}");
        }
    }

    /// The quaternion form of the rotation vector, the reference of the small-angle series.
    fn by_quaternion(m: &Matrix3<f64>) -> Vector3<f64> {
        UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(*m))
            .scaled_axis()
    }

    proptest::proptest! {
        #[test]
        fn rotation_vector_agrees_with_the_quaternion_form(
            axis in proptest::array::uniform3(-1.0f64..1.0),
            log_angle in -12.0f64..0.49,
        ) {
            let a = Vector3::from(axis);
            proptest::prop_assume!(a.norm() > 1e-3);
            // Angles from 1e-12 to 3.1 rad, both sides of the series threshold.
            let v = a.normalize() * 10f64.powf(log_angle);
            let m = *UnitQuaternion::from_scaled_axis(v).to_rotation_matrix().matrix();
            let (r, q) = (rotation_vector(&m), by_quaternion(&m));
            proptest::prop_assert!((r - q).norm() <= 1e-15 + 1e-12 * q.norm(), "{:?} vs {:?}", r, q);
            proptest::prop_assert!((r - v).norm() <= 1e-15 + 1e-9 * v.norm());
        }
    }

    #[test]
    fn poses_advance_by_the_twist() {
        let mut s = BodyState::at_rest(Isometry3::identity());
        s.v = Vector3::new(0.1, 0.0, -0.2);
        s.w = Vector3::new(0.0, 0.0, 5.0);
        for _ in 0..1000 {
            advance_pose(&mut s, 1e-3);
        }
        assert!((s.position() - Vector3::new(0.1, 0.0, -0.2)).norm() < 1e-12);
        assert!(
            s.pose
                .rotation
                .angle_to(&UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 5.0))
                < 1e-9
        );
    }
}
