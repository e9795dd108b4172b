//! The overall model (section II-E) and the force distribution (section III): G (10)-(13), K_c (9),
//! T (4), Γ (5), J^B (6), Ḡ (16), K̄ and the stiffness map M (19), the K̄-weighted right inverse
//! (21) and the active internal-force basis E = colbasis(M B), B spanning N(Ḡ M) (22)-(23).
//!
//! Two matrices are called M in the paper: the mass matrix of (17), (20) is
//! [`Model::mass_matrix`]; the stiffness map of (19), (22), (23) is
//! [`ForceDistribution::stiffness_map`].

use super::connection::{Connection, ConnectionKind};
use super::rigid::{Body, wrench_transform};
use super::tendon::{Tendon, selection_matrix, tendon_matrix};
use crate::error::{Result, TendonError};
use crate::layout::{ContactSpec, ProblemLayout, TendonSpec};
use crate::linalg::{column_basis, null_space, pseudo_inverse, rank};
use nalgebra::{DMatrix, DMatrixView, DVector, Isometry3};
use serde::{Deserialize, Serialize};

/// Bodies, tendons, connections and the number of motors q.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// Bodies 1..n (index i − 1).
    pub bodies: Vec<Body>,
    /// Tendons 1..r.
    #[serde(default)]
    pub tendons: Vec<Tendon>,
    /// Connections (joints and contacts) in the order of f (12).
    #[serde(default)]
    pub connections: Vec<Connection>,
    /// Number q of motors (rows of Γ); default: one more than the largest motor index used.
    #[serde(default)]
    pub motors: Option<usize>,
}

/// The force-distribution quantities of one configuration θ (section III).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceDistribution {
    /// Ḡ = [G T] (6n × (s + r)), eq (16).
    pub gbar: DMatrix<f64>,
    /// Diagonal of K̄ = blkdiag(K_c, K_t) (s + r), eq (19).
    pub kbar: DVector<f64>,
    /// The stiffness map M = K̄ [Ḡᵀ J^B, −Γ̄ᵀ] ((s + r) × (6n + q)) of (19) (not the mass matrix).
    pub stiffness_map: DMatrix<f64>,
    /// Ḡ_K̄^R = K̄ Ḡᵀ (Ḡ K̄ Ḡᵀ)⁻¹ ((s + r) × 6n), eq (21); a pseudo-inverse replaces the inverse
    /// when Ḡ lacks full row rank (then only wrenches in R(Ḡ) are balanced).
    pub right_inverse: DMatrix<f64>,
    /// E = colbasis(M B) ((s + r) × e), orthonormal columns, eq (23): the active internal forces.
    pub basis: DMatrix<f64>,
    /// An orthonormal basis of N(Ḡ): all internal forces, active or not.
    pub internal: DMatrix<f64>,
    /// Rank of Ḡ (6n when every wrench can be produced).
    pub rank: usize,
}

impl ForceDistribution {
    /// Ḡ_K̄^R (21), E (23) and N(Ḡ) of a system given by Ḡ (6n × (s + r)), the diagonal of K̄
    /// (s + r) and the stiffness map M = K̄ [Ḡᵀ J^B, −Γ̄ᵀ] (19) ((s + r) × (6n + q)): the general
    /// path (pseudo-inverse, null spaces by SVD) that the hand simulation's sparse solve is
    /// checked against.
    pub fn from_parts(
        gbar: DMatrix<f64>,
        kbar: DVector<f64>,
        stiffness_map: DMatrix<f64>,
    ) -> ForceDistribution {
        let kdiag = DMatrix::from_diagonal(&kbar);
        // (21) with a pseudo-inverse when Ḡ K̄ Ḡᵀ is singular.
        let gkg = &gbar * &kdiag * gbar.transpose();
        let right_inverse = &kdiag * gbar.transpose() * pseudo_inverse(&gkg);
        // (22)-(23).
        let b = null_space(&(&gbar * &stiffness_map));
        // B has orthonormal columns, so ‖M B‖ ≤ ‖M‖: M B counts as zero relative to ‖M‖, and
        // its rank is relative to ‖M B‖ (not to ‖M‖, which the contact stiffness dominates).
        let scale = stiffness_map
            .clone()
            .svd(false, false)
            .singular_values
            .max();
        let basis = column_basis(&(&stiffness_map * b), Some(scale));
        let internal = null_space(&gbar);
        ForceDistribution {
            rank: rank(&gbar),
            gbar,
            kbar,
            stiffness_map,
            right_inverse,
            basis,
            internal,
        }
    }

    /// f̄_p = Ḡ_K̄^R F^B (21) written into `out` without allocation. `wrench` is F^B (6n: per body
    /// (f, m) in its barycentric frame), the wrench contacts and tendons must exert, e.g. the
    /// left side of (17) or minus the external load in statics.
    pub fn particular_into(&self, wrench: &[f64], out: &mut [f64]) -> Result<()> {
        particular_into(self.right_inverse.as_view(), wrench, out)
    }

    /// f̄_p = Ḡ_K̄^R F^B (21).
    pub fn particular(&self, wrench: &[f64]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.right_inverse.nrows()];
        self.particular_into(wrench, &mut out)?;
        Ok(out)
    }

    /// ‖Ḡ f̄ − F^B‖_∞: how far `fbar` is from balancing `wrench` (16).
    pub fn residual(&self, fbar: &[f64], wrench: &[f64]) -> f64 {
        let f = DVector::from_column_slice(fbar);
        let r = &self.gbar * f - DVector::from_column_slice(wrench);
        r.amax()
    }
}

/// f̄_p = Ḡ_K̄^R F^B (21) for a right inverse given by itself ((s + r) × 6n), written into `out`
/// (s + r) without allocation; [`ForceDistribution::particular_into`] with only Ḡ_K̄^R at hand
/// (e.g. a right inverse computed once and sent to a controller).
pub fn particular_into(
    right_inverse: DMatrixView<'_, f64>,
    wrench: &[f64],
    out: &mut [f64],
) -> Result<()> {
    let (n, m) = right_inverse.shape();
    if wrench.len() != m {
        return Err(TendonError::Dimension {
            what: "entries of the wrench F^B (columns of Ḡ_K̄^R)".into(),
            expected: m,
            found: wrench.len(),
        });
    }
    if out.len() != n {
        return Err(TendonError::Dimension {
            what: "entries of the output f̄_p (rows of Ḡ_K̄^R)".into(),
            expected: n,
            found: out.len(),
        });
    }
    for (i, o) in out.iter_mut().enumerate() {
        *o = (0..m).map(|j| right_inverse[(i, j)] * wrench[j]).sum();
    }
    Ok(())
}

impl Model {
    /// Number n of bodies.
    pub fn num_bodies(&self) -> usize {
        self.bodies.len()
    }

    /// Number q of motors.
    pub fn num_motors(&self) -> usize {
        self.motors.unwrap_or_else(|| {
            self.tendons
                .iter()
                .filter_map(|t| t.motor)
                .max()
                .map_or(0, |m| m + 1)
        })
    }

    /// Offsets of each connection's components in f, and s (their total), eq (12).
    pub fn connection_offsets(&self) -> (Vec<usize>, usize) {
        let mut offs = Vec::with_capacity(self.connections.len());
        let mut s = 0;
        for c in &self.connections {
            offs.push(s);
            s += c.kind.size();
        }
        (offs, s)
    }

    /// Checks bodies, tendons, connections and motors; messages name the item (1-based).
    pub fn validate(&self) -> Result<()> {
        let n = self.bodies.len();
        if n == 0 {
            return Err(TendonError::InvalidArgument(
                "the model has no bodies".into(),
            ));
        }
        for (j, t) in self.tendons.iter().enumerate() {
            t.validate(j + 1, n)?;
        }
        for (k, c) in self.connections.iter().enumerate() {
            c.validate(k + 1, n)?;
        }
        let q = self.num_motors();
        for (j, t) in self.tendons.iter().enumerate() {
            if let Some(m) = t.motor
                && m >= q
            {
                return Err(TendonError::InvalidArgument(format!(
                    "tendon {}: motor {m} is not below the number of motors {q}",
                    j + 1
                )));
            }
        }
        Ok(())
    }

    /// Body poses g_PB_i(θ_i) by (1); θ has 6n entries (θ_i = θ[6(i−1)..6i]).
    pub fn poses(&self, theta: &[f64]) -> Result<Vec<Isometry3<f64>>> {
        let n = self.bodies.len();
        if theta.len() != 6 * n {
            return Err(TendonError::Dimension {
                what: "configuration θ".into(),
                expected: 6 * n,
                found: theta.len(),
            });
        }
        Ok(self
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| b.pose(&theta_block(theta, i)))
            .collect())
    }

    /// J^B = blkdiag(J^{B_i}_{PB_i}(θ_i)) (6n × 6n), eq (6).
    pub fn jacobian(&self, theta: &[f64]) -> Result<DMatrix<f64>> {
        let n = self.bodies.len();
        self.poses(theta)?;
        let mut j = DMatrix::zeros(6 * n, 6 * n);
        for (i, b) in self.bodies.iter().enumerate() {
            let ji = b.body_jacobian(&theta_block(theta, i));
            j.view_mut((6 * i, 6 * i), (6, 6)).copy_from(&ji);
        }
        Ok(j)
    }

    /// The mass matrix blkdiag(M_1, …, M_n) of (20), each block the generalized inertia of a body
    /// in its barycentric frame (not the stiffness map of (19)).
    pub fn mass_matrix(&self) -> DMatrix<f64> {
        let n = self.bodies.len();
        let mut m = DMatrix::zeros(6 * n, 6 * n);
        for (i, b) in self.bodies.iter().enumerate() {
            m.view_mut((6 * i, 6 * i), (6, 6))
                .copy_from(&b.spatial_inertia());
        }
        m
    }

    /// G (6n × s), eqs (10)-(13): the block of connection (i, k) is Ad^{-T}_{g_{B_i C}} B on the
    /// rows of body i and −Ad^{-T}_{g_{B_k C}} B on those of body k.
    pub fn grasp_matrix(&self, poses: &[Isometry3<f64>]) -> DMatrix<f64> {
        let n = self.bodies.len();
        let (offs, s) = self.connection_offsets();
        let mut g = DMatrix::zeros(6 * n, s);
        for (c, off) in self.connections.iter().zip(offs) {
            let b = c.kind.wrench_basis();
            let gi = wrench_transform(&c.frame) * &b;
            let cols = b.ncols();
            g.view_mut((6 * (c.body - 1), off), (6, cols))
                .copy_from(&gi);
            if c.other > 0 {
                // g_{B_k C} = g_{B_k P} g_{P B_i} g_{B_i C}.
                let g_kc = poses[c.other - 1].inverse() * poses[c.body - 1] * c.frame;
                let gk = -(wrench_transform(&g_kc) * &b);
                g.view_mut((6 * (c.other - 1), off), (6, cols))
                    .copy_from(&gk);
            }
        }
        g
    }

    /// K_c = blkdiag(K_{i,k}) (s × s diagonal), eq (9), as its diagonal.
    pub fn contact_stiffness(&self) -> DVector<f64> {
        let diag: Vec<f64> = self
            .connections
            .iter()
            .flat_map(|c| c.stiffness_diagonal())
            .collect();
        DVector::from_vec(diag)
    }

    /// T (6n × r), eq (4).
    pub fn tendon_matrix(&self, poses: &[Isometry3<f64>]) -> DMatrix<f64> {
        tendon_matrix(&self.tendons, poses)
    }

    /// Γ (q × r), eq (5).
    pub fn selection_matrix(&self) -> DMatrix<f64> {
        selection_matrix(&self.tendons, self.num_motors())
    }

    /// Ḡ, K̄, M (19), Ḡ_K̄^R (21), E (23) and N(Ḡ) at configuration θ (6n entries).
    pub fn analyze(&self, theta: &[f64]) -> Result<ForceDistribution> {
        self.validate()?;
        let poses = self.poses(theta)?;
        let n6 = 6 * self.bodies.len();
        let g = self.grasp_matrix(&poses);
        let t = self.tendon_matrix(&poses);
        let (s, r) = (g.ncols(), t.ncols());
        let mut gbar = DMatrix::zeros(n6, s + r);
        gbar.view_mut((0, 0), (n6, s)).copy_from(&g);
        gbar.view_mut((0, s), (n6, r)).copy_from(&t);
        let mut kbar = DVector::zeros(s + r);
        kbar.rows_mut(0, s).copy_from(&self.contact_stiffness());
        for (j, tendon) in self.tendons.iter().enumerate() {
            kbar[s + j] = tendon.stiffness;
        }
        let jb = self.jacobian(theta)?;
        let gamma = self.selection_matrix();
        let q = gamma.nrows();
        // M = K̄ [Ḡᵀ J^B, −Γ̄ᵀ], Γ̄ = [0 Γ].
        let mut inner = DMatrix::zeros(s + r, n6 + q);
        inner
            .view_mut((0, 0), (s + r, n6))
            .copy_from(&(gbar.transpose() * &jb));
        inner
            .view_mut((s, n6), (r, q))
            .copy_from(&(-gamma.transpose()));
        let stiffness_map = DMatrix::from_diagonal(&kbar) * inner;
        Ok(ForceDistribution::from_parts(gbar, kbar, stiffness_map))
    }

    /// The optimizer layout of this model ([`problem_layout`] of its connections and tendons)
    /// with Γ from the motors. `free` is e, the column count of the basis that will be passed.
    pub fn layout(&self, kappa: f64, free: usize) -> ProblemLayout {
        let connections: Vec<ConnectionLimits> = self
            .connections
            .iter()
            .map(|c| ConnectionLimits {
                kind: c.kind,
                mu: c.mu,
                f_min: c.f_min,
                f_max: c.f_max,
                torsion: c.torsion,
            })
            .collect();
        let tendons: Vec<_> = self.tendons.iter().map(|t| (t.t_min, t.t_max)).collect();
        let mut layout = problem_layout(&connections, &tendons, kappa, free);
        let gamma = self.selection_matrix();
        layout.gamma = Some(
            (0..gamma.nrows())
                .map(|i| gamma.row(i).iter().copied().collect())
                .collect(),
        );
        layout
    }
}

/// The limits of Table I of one connection, for [`problem_layout`] (forces in N, β in m⁻¹).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConnectionLimits {
    /// The connection type (its components and which of them Table I limits).
    pub kind: ConnectionKind,
    /// Friction coefficient μ.
    pub mu: f64,
    /// Minimum normal force f̂ᵐⁱⁿ.
    pub f_min: f64,
    /// Maximum force module f̂ᵐᵃˣ; `None` for no bound.
    pub f_max: Option<f64>,
    /// Torsion coefficient β; `None` for 1/μ.
    pub torsion: Option<f64>,
}

/// The workspace's one builder of an optimizer layout from connections and tendons, in the
/// order of f̄ = [f; t] (12), (16): connection i takes the c_i components after those of the
/// connections before it, every unilateral connection (all kinds but the hinge) becomes a
/// contact of Table I on its [`ConnectionKind::limited_components`], and tendon j, given as
/// its bounds `(t_min, t_max)` of Table II, sits at s + j. Γ is left unset; `free` is e.
pub fn problem_layout(
    connections: &[ConnectionLimits],
    tendons: &[(f64, Option<f64>)],
    kappa: f64,
    free: usize,
) -> ProblemLayout {
    let mut s = 0;
    let contacts = connections
        .iter()
        .filter_map(|c| {
            let off = s;
            s += c.kind.size();
            c.kind.limited_components().map(|local| ContactSpec {
                index: local.iter().map(|&a| off + a).collect(),
                mu: c.mu,
                f_min: c.f_min,
                f_max: c.f_max,
                torsion: c.torsion,
                weights: None,
            })
        })
        .collect();
    let tendons = tendons
        .iter()
        .enumerate()
        .map(|(j, &(t_min, t_max))| TendonSpec {
            index: s + j,
            t_min,
            t_max,
            weights: None,
        })
        .collect::<Vec<_>>();
    ProblemLayout::new(s + tendons.len(), free, kappa, contacts, tendons)
}

fn theta_block(theta: &[f64], i: usize) -> [f64; 6] {
    std::array::from_fn(|k| theta[6 * i + k])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Connection, ConnectionKind};

    #[test]
    fn layout_maps_connection_components() {
        let kinds = [
            ConnectionKind::Hinge,
            ConnectionKind::LineContact,
            ConnectionKind::SoftFinger,
            ConnectionKind::FrictionlessPoint,
        ];
        let model = Model {
            bodies: vec![Body::new("a", Isometry3::identity())],
            tendons: vec![],
            connections: kinds
                .iter()
                .map(|&k| Connection::new(k, 1, 0, Isometry3::identity()))
                .collect(),
            motors: None,
        };
        let layout = model.layout(0.1, 0);
        let idx: Vec<_> = layout.contacts.iter().map(|c| c.index.clone()).collect();
        // Hinge: 0..5 (no limits); line contact 5..10, torsion m_z at 9; soft finger 10..14;
        // frictionless point: its normal at 14.
        assert_eq!(idx, vec![vec![5, 6, 7, 9], vec![10, 11, 12, 13], vec![14]]);
        assert_eq!(layout.dim, 15);
        layout.validate().unwrap();
    }

    #[test]
    fn bad_models_are_named() {
        let mut model = Model {
            bodies: vec![Body::new("a", Isometry3::identity())],
            tendons: vec![],
            connections: vec![Connection::new(
                ConnectionKind::SoftFinger,
                1,
                2,
                Isometry3::identity(),
            )],
            motors: None,
        };
        let err = model.analyze(&[0.0; 6]).unwrap_err().to_string();
        assert!(
            err.contains("connection 1") && err.contains("other body 2"),
            "{err}"
        );
        model.connections[0].other = 0;
        let err = model.analyze(&[0.0; 5]).unwrap_err().to_string();
        assert!(err.contains("configuration"), "{err}");
    }
}
