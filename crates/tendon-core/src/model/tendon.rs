//! Tendons (section II-B): routes over bodies, the wrench blocks T^P_ij of the appendix
//! (37)-(38), the tendon matrix T (2)-(4), the selection matrix Γ (5), stiffness and preload (7).

use super::rigid::wrench_transform;
use crate::error::{Result, TendonError};
use nalgebra::{DMatrix, Isometry3, Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// A point of a tendon route: a fixed end, a sheath or a motor outlet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoutePoint {
    /// Body number, 1-based (0 = environment / palm frame {P}).
    pub body: usize,
    /// The point p_{i,j}, in {B_i} (in {P} for the environment), metres.
    pub point: [f64; 3],
}

/// A tendon: its route from one fixed end through sheaths to the other end (a motor outlet on the
/// environment, or a fixed point on a body), its stiffness k_j and preload t̂_j of (7), its motor
/// and tension bounds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tendon {
    /// Name (for messages).
    #[serde(default)]
    pub name: String,
    /// Route points in order (at least two).
    pub route: Vec<RoutePoint>,
    /// Stiffness k_j (N/m) of (7).
    #[serde(default = "unit")]
    pub stiffness: f64,
    /// Preload t̂_j (N) of (7).
    #[serde(default)]
    pub preload: f64,
    /// Motor number (0-based) driving this tendon, a column entry of Γ (5); `None` for a passive
    /// tendon.
    #[serde(default)]
    pub motor: Option<usize>,
    /// Minimum tension (N), Table II.
    #[serde(default)]
    pub t_min: f64,
    /// Maximum tension (N), Table II; `None` for no bound.
    #[serde(default)]
    pub t_max: Option<f64>,
}

fn unit() -> f64 {
    1.0
}

impl Tendon {
    /// Wrench T^P_ij (in {P}, per unit tension) exerted by this tendon on body `body` (1-based),
    /// given the route points in {P}. Every route point on the body contributes the unit vectors
    /// towards its neighbours along the route, applied at the point: this is (37) at an end and,
    /// in a sheath, the sum u_h + u_k of the two unit vectors. (The printed (38) normalizes
    /// p_h + p_k − 2p_i instead, which has the same direction but unit magnitude whatever the
    /// wrap angle, and is singular for a straight pass; we keep the physical magnitude.)
    pub fn wrench_on(&self, body: usize, points_p: &[Vector3<f64>]) -> Vector6<f64> {
        let mut w = Vector6::zeros();
        for (a, rp) in self.route.iter().enumerate() {
            if rp.body != body {
                continue;
            }
            let pi = points_p[a];
            let mut u = Vector3::zeros();
            for b in [a.wrapping_sub(1), a + 1] {
                if b < self.route.len() {
                    let d = points_p[b] - pi;
                    u += d / d.norm();
                }
            }
            let m = pi.cross(&u);
            w += Vector6::new(u.x, u.y, u.z, m.x, m.y, m.z);
        }
        w
    }

    /// Checks the route against `bodies` bodies; messages name the tendon (1-based).
    pub fn validate(&self, number: usize, bodies: usize) -> Result<()> {
        let who = format!("tendon {number}");
        if self.route.len() < 2 {
            return Err(TendonError::InvalidArgument(format!(
                "{who}: a route needs at least two points, got {}",
                self.route.len()
            )));
        }
        for (a, rp) in self.route.iter().enumerate() {
            if rp.body > bodies {
                return Err(TendonError::InvalidArgument(format!(
                    "{who}: route point {} is on body {} but there are {bodies} bodies",
                    a + 1,
                    rp.body
                )));
            }
            if rp.point.iter().any(|v| !v.is_finite()) {
                return Err(TendonError::InvalidArgument(format!(
                    "{who}: route point {} is not finite",
                    a + 1
                )));
            }
        }
        if !(self.stiffness.is_finite() && self.stiffness > 0.0) {
            return Err(TendonError::InvalidArgument(format!(
                "{who}: stiffness must be positive, got {}",
                self.stiffness
            )));
        }
        Ok(())
    }
}

/// Route points of `tendon` in {P}, given the body poses g_PB_i (index i − 1).
pub fn route_in_palm(tendon: &Tendon, poses: &[Isometry3<f64>]) -> Vec<Vector3<f64>> {
    tendon
        .route
        .iter()
        .map(|rp| {
            let p = nalgebra::Point3::from(Vector3::from(rp.point));
            if rp.body == 0 {
                p.coords
            } else {
                (poses[rp.body - 1] * p).coords
            }
        })
        .collect()
}

/// Tendon matrix T (6n × r) of (4): block (i, j) is T^{B_i}_ij = Ad^{-T}_{g_{B_i P}} T^P_ij (2).
pub fn tendon_matrix(tendons: &[Tendon], poses: &[Isometry3<f64>]) -> DMatrix<f64> {
    let n = poses.len();
    let mut t = DMatrix::zeros(6 * n, tendons.len());
    for (j, tendon) in tendons.iter().enumerate() {
        let pts = route_in_palm(tendon, poses);
        for (i, g) in poses.iter().enumerate() {
            let wp = tendon.wrench_on(i + 1, &pts);
            if wp.iter().all(|v| *v == 0.0) {
                continue;
            }
            // Ad^{-T}_{g_{B P}} with g_BP = g_PB⁻¹.
            let wb = wrench_transform(&g.inverse()) * wp;
            t.view_mut((6 * i, j), (6, 1)).copy_from(&wb);
        }
    }
    t
}

/// Selection matrix Γ (q × r) of (5): Γ_ij = 1 when tendon j is driven by motor i.
pub fn selection_matrix(tendons: &[Tendon], motors: usize) -> DMatrix<f64> {
    let mut g = DMatrix::zeros(motors, tendons.len());
    for (j, t) in tendons.iter().enumerate() {
        if let Some(m) = t.motor {
            g[(m, j)] = 1.0;
        }
    }
    g
}
