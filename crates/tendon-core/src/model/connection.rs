//! Connections between bodies or with the environment (section II-C): contact (Gauss) frames,
//! the wrench bases B_{i,k} of (8)-(10) for each connection type, the contact stiffness K_{i,k}
//! of (9) and the limits of Table I. The one connection type of the workspace: the model's
//! analysis and the hand simulation (`tendon-sim`) both use [`ConnectionKind`].
//!
//! The line contact's axis. Section II-A fixes the normalized Gauss frame {C}: x and y span the
//! tangent plane along the surface's coordinate lines, z is the outward normal; section II-D
//! lets a connection roll (ω_x, ω_y of (14)-(15)) about the axes B^(a) leaves free; Table I
//! limits only ‖f‖, f_z and the torsion |m| about the normal, so it does not depend on the axis.
//! The 1-DoF cylindrical rolling joints of section VI are cylinders in line contact, and a
//! cylinder in Gauss coordinates (angle u, axial position v) — Montana's parametrization, the
//! one of the simulation's surfaces — has x = f_u/‖f_u‖ around the circumference and y = f_v/‖f_v‖
//! along its axis. The contact line is a generator, so it lies along **y**: the joint rolls about
//! y (ω_y free), and the springs (9) hold the tilt about x and the spin about z, B = [e₁ e₂ e₃
//! e₄ e₆]. The 2-DoF saddle of section VI (crossed hyperboloids in point contact that roll both
//! ways, unilateral, spin held) has the soft finger's B = [e₁ e₂ e₃ e₆] (c = 4, (8)), as has the
//! fingerpad on the object.

use crate::error::{Result, TendonError};
use nalgebra::{DMatrix, Isometry3};
use serde::{Deserialize, Serialize};

/// The type of a connection, i.e. which relative motions it constrains (columns of B).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConnectionKind {
    /// Unilateral point contact without friction: B = \[e₃\] (c = 1, normal force).
    FrictionlessPoint,
    /// Unilateral point contact with friction: B = [e₁ e₂ e₃] (c = 3).
    PointWithFriction,
    /// Soft finger: B = [e₁ e₂ e₃ e₆] (c = 4, forces and the torsional moment about the normal);
    /// rolls about x and y. Also the 2-DoF rolling saddle of section VI (see the module docs).
    SoftFinger,
    /// Line contact along the frame's y-axis (two cylinders rolling about it, see the module
    /// docs): B = [e₁ e₂ e₃ e₄ e₆] (c = 5: forces, tilt moment about x, torsional moment about
    /// z); free rotation about y.
    LineContact,
    /// Bilateral hinge about the frame's z-axis: B = [e₁ … e₅] (c = 5); no unilateral limits.
    Hinge,
}

impl ConnectionKind {
    /// Indices (0-based, in (f_x, f_y, f_z, m_x, m_y, m_z)) of the columns e_k of B.
    pub fn components(self) -> &'static [usize] {
        match self {
            ConnectionKind::FrictionlessPoint => &[2],
            ConnectionKind::PointWithFriction => &[0, 1, 2],
            ConnectionKind::SoftFinger => &[0, 1, 2, 5],
            ConnectionKind::LineContact => &[0, 1, 2, 3, 5],
            ConnectionKind::Hinge => &[0, 1, 2, 3, 4],
        }
    }

    /// The rotation axes of the frame (0 = x, 1 = y, 2 = z) whose moments the connection
    /// transmits, in the order of its moment components: the components ≥ 3 of
    /// [`ConnectionKind::components`], less three.
    pub fn moment_axes(self) -> &'static [usize] {
        match self {
            ConnectionKind::FrictionlessPoint | ConnectionKind::PointWithFriction => &[],
            ConnectionKind::SoftFinger => &[2],
            ConnectionKind::LineContact => &[0, 2],
            ConnectionKind::Hinge => &[0, 1],
        }
    }

    /// Number c of constrained components (columns of B).
    pub fn size(self) -> usize {
        self.components().len()
    }

    /// The wrench basis B (6 × c) of (8), (10).
    pub fn wrench_basis(self) -> DMatrix<f64> {
        let comps = self.components();
        let mut b = DMatrix::zeros(6, comps.len());
        for (col, &k) in comps.iter().enumerate() {
            b[(k, col)] = 1.0;
        }
        b
    }

    /// Local positions (into this connection's c components) of the constrained force and torsion
    /// components in the layout of [`crate::layout::ContactSpec::index`]: `[z]`, `[x, y, z]` or
    /// `[x, y, z, m_z]`; `None` for a bilateral hinge.
    pub fn limited_components(self) -> Option<&'static [usize]> {
        match self {
            ConnectionKind::FrictionlessPoint => Some(&[0]),
            ConnectionKind::PointWithFriction => Some(&[0, 1, 2]),
            ConnectionKind::SoftFinger => Some(&[0, 1, 2, 3]),
            ConnectionKind::LineContact => Some(&[0, 1, 2, 4]),
            ConnectionKind::Hinge => None,
        }
    }
}

/// A connection between `body` (i) and `other` (k, 0 for the environment). The contact frame C
/// is fixed to body i by `frame` = g_{B_i C}: origin at the contact point, z-axis along the
/// outward normal of the other body (into body i), x/y in the tangent plane (the Gauss frame
/// {C_{k,i}} of section II-A). The connection force f (c components in C) is exerted by k on i;
/// −f acts on k.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Connection {
    /// Name (for messages).
    #[serde(default)]
    pub name: String,
    /// Type.
    pub kind: ConnectionKind,
    /// Body i (1-based), which receives +f.
    pub body: usize,
    /// Body k (1-based), or 0 for the environment; receives −f.
    pub other: usize,
    /// g_{B_i C}: the contact frame in the frame of body i (JSON: see [`super::frame`]).
    #[serde(with = "super::frame::serde_frame")]
    pub frame: Isometry3<f64>,
    /// Diagonal of K_{i,k} (9), c entries (N/m for forces, N·m/rad for moments); one entry means
    /// the same for all.
    #[serde(default = "unit_stiffness")]
    pub stiffness: Vec<f64>,
    /// Friction coefficient μ (Table I).
    #[serde(default = "half")]
    pub mu: f64,
    /// Minimum normal force (N).
    #[serde(default)]
    pub f_min: f64,
    /// Maximum force module (N); `None` for no bound.
    #[serde(default)]
    pub f_max: Option<f64>,
    /// Torsion coefficient β; default 1/μ.
    #[serde(default)]
    pub torsion: Option<f64>,
}

fn unit_stiffness() -> Vec<f64> {
    vec![1.0]
}

fn half() -> f64 {
    0.5
}

impl Connection {
    /// A connection with unit stiffness, μ = 0.5 and no force limits.
    pub fn new(kind: ConnectionKind, body: usize, other: usize, frame: Isometry3<f64>) -> Self {
        Connection {
            name: String::new(),
            kind,
            body,
            other,
            frame,
            stiffness: unit_stiffness(),
            mu: half(),
            f_min: 0.0,
            f_max: None,
            torsion: None,
        }
    }

    /// The diagonal of K_{i,k} (c entries).
    pub fn stiffness_diagonal(&self) -> Vec<f64> {
        let c = self.kind.size();
        if self.stiffness.len() == 1 {
            vec![self.stiffness[0]; c]
        } else {
            self.stiffness.clone()
        }
    }

    /// Checks bodies and stiffness; messages name the connection (1-based).
    pub fn validate(&self, number: usize, bodies: usize) -> Result<()> {
        let who = format!("connection {number}");
        let bad = |m: String| Err(TendonError::InvalidArgument(format!("{who}: {m}")));
        if self.body == 0 || self.body > bodies {
            return bad(format!("body {} is not in 1..={bodies}", self.body));
        }
        if self.other > bodies || self.other == self.body {
            return bad(format!(
                "other body {} must be 0 (environment) or another body in 1..={bodies}",
                self.other
            ));
        }
        let c = self.kind.size();
        if self.stiffness.len() != 1 && self.stiffness.len() != c {
            return bad(format!(
                "stiffness needs 1 or {c} entries for a {:?}, got {}",
                self.kind,
                self.stiffness.len()
            ));
        }
        if self.stiffness.iter().any(|k| !(k.is_finite() && *k > 0.0)) {
            return bad(format!(
                "stiffness must be positive, got {:?}",
                self.stiffness
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The line contact lies along y of {C}: it transmits the tilt moment about x and the spin
    /// about z and leaves the rolling about y free (module docs); the moment axes agree with the
    /// components for every kind.
    #[test]
    fn line_contact_lies_along_y() {
        let line = ConnectionKind::LineContact;
        assert_eq!(line.components(), &[0, 1, 2, 3, 5]);
        assert_eq!(line.moment_axes(), &[0, 2]);
        let b = line.wrench_basis();
        let free_rotation_y = (0..line.size()).all(|col| b[(4, col)] == 0.0);
        assert!(free_rotation_y && (0..line.size()).any(|col| b[(3, col)] == 1.0));
        // Table I's torsion |m| is the spin about the normal: the last limited component.
        assert_eq!(line.limited_components(), Some(&[0, 1, 2, 4][..]));
        assert_eq!(line.components()[4], 5);
        for kind in [
            ConnectionKind::FrictionlessPoint,
            ConnectionKind::PointWithFriction,
            ConnectionKind::SoftFinger,
            line,
            ConnectionKind::Hinge,
        ] {
            let moments: Vec<usize> = kind
                .components()
                .iter()
                .filter(|&&k| k >= 3)
                .map(|k| k - 3)
                .collect();
            assert_eq!(moments, kind.moment_axes(), "{kind:?}");
        }
    }
}
