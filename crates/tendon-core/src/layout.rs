//! The layout of a tension-optimization problem: which components of f̄ = [f; t] are contact
//! forces with which limits (25) and Table I, which are tendon tensions with which bounds (26) and
//! Table II, the margin κ and the weights of (30). A layout fixes the dimensions: the optimizer
//! built from it accepts any particular solution f̄_p (length s + r) and basis E ((s + r) × e).
//!
//! The layout stands between [`crate::model`] (which builds one from a model with
//! `Model::layout`) and [`crate::tension`] (whose optimizer is built for one), so that neither
//! module needs the other's types: the module graph stays acyclic.

use crate::error::{Result, TendonError};
use serde::{Deserialize, Serialize};

/// One unilateral contact: its components in f̄ and its limits (25), Table I. Forces in newtons,
/// the torsional moment in newton-metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// 0-based positions in f̄ of the contact components: `[iz]` (frictionless point: normal
    /// only), `[ix, iy, iz]` (tangential x, y and normal z) or `[ix, iy, iz, im]` (plus the
    /// torsional moment about the normal).
    pub index: Vec<usize>,
    /// Friction coefficient μ > 0 (ignored for a frictionless `[iz]` contact). The friction cone
    /// is `α‖f‖ + β|m| − f_z ≤ 0` with `α = (1 + μ²)^(-1/2)`.
    #[serde(default)]
    pub mu: f64,
    /// Minimum normal force f̂ᵐⁱⁿ (Table I, k = 2): `−f_z + f_min ≤ 0`.
    pub f_min: f64,
    /// Maximum force module f̂ᵐᵃˣ (Table I, k = 1): `‖f‖ − f_max ≤ 0`; `None` for no bound.
    #[serde(default)]
    pub f_max: Option<f64>,
    /// Torsion coefficient β of the friction cone (metres⁻¹ in SI); default `1/μ` as printed
    /// below (25).
    #[serde(default)]
    pub torsion: Option<f64>,
    /// Weights (max force, min normal, friction cone) of (30); default the layout's.
    #[serde(default)]
    pub weights: Option<[f64; 3]>,
}

/// One tendon: its position in f̄ and its tension bounds (26), Table II, in newtons.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TendonSpec {
    /// 0-based position of the tension t_h in f̄.
    pub index: usize,
    /// Minimum tension (Table II, l = 2): `−t + t_min ≤ 0`.
    pub t_min: f64,
    /// Maximum tension (Table II, l = 1): `t − t_max ≤ 0`; `None` for no bound.
    #[serde(default)]
    pub t_max: Option<f64>,
    /// Weights (max tension, min tension) of (30); default the layout's.
    #[serde(default)]
    pub weights: Option<[f64; 2]>,
}

/// Default positive weights of (30), one per constraint kind.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Weights {
    /// Maximum force module (Table I, k = 1).
    pub max_force: f64,
    /// Minimum normal force (k = 2).
    pub min_normal: f64,
    /// Friction cone (k = 3).
    pub friction_cone: f64,
    /// Maximum tension (Table II, l = 1).
    pub max_tension: f64,
    /// Minimum tension (l = 2).
    pub min_tension: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            max_force: 1.0,
            min_normal: 1.0,
            friction_cone: 1.0,
            max_tension: 1.0,
            min_tension: 1.0,
        }
    }
}

/// The kind of one constraint (Tables I and II).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstraintKind {
    /// `‖f‖ − f_max ≤ 0`.
    MaxForce,
    /// `−f_z + f_min ≤ 0`.
    MinNormal,
    /// `α‖f‖ + β|m| − f_z ≤ 0`.
    FrictionCone,
    /// `t − t_max ≤ 0`.
    MaxTension,
    /// `−t + t_min ≤ 0`.
    MinTension,
}

impl ConstraintKind {
    /// The snake_case name used in JSON output.
    pub fn name(self) -> &'static str {
        match self {
            ConstraintKind::MaxForce => "max_force",
            ConstraintKind::MinNormal => "min_normal",
            ConstraintKind::FrictionCone => "friction_cone",
            ConstraintKind::MaxTension => "max_tension",
            ConstraintKind::MinTension => "min_tension",
        }
    }

    /// True for the tendon constraints (26).
    pub fn is_tendon(self) -> bool {
        matches!(
            self,
            ConstraintKind::MaxTension | ConstraintKind::MinTension
        )
    }
}

/// One constraint: its kind and the 0-based contact or tendon (position in the layout's lists).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ConstraintRef {
    /// Kind (Table I or II).
    pub kind: ConstraintKind,
    /// Contact number (for contact kinds) or tendon number (for tendon kinds), 0-based.
    pub item: usize,
}

/// Dimensions, constraints, margin and weights of a problem (sections IV and V).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProblemLayout {
    /// Length s + r of f̄ = [f; t].
    pub dim: usize,
    /// Number e of free parameters y (columns of E).
    pub free: usize,
    /// Margin κ > 0 of (27)-(29), newtons.
    pub kappa: f64,
    /// Unilateral contacts with their limits.
    pub contacts: Vec<ContactSpec>,
    /// Tendons with their bounds.
    pub tendons: Vec<TendonSpec>,
    /// Default weights of (30).
    pub weights: Weights,
    /// Selection matrix Γ (5), q rows over the layout's tendons (r columns); `None` means
    /// Γ = I (every tendon has its own motor).
    pub gamma: Option<Vec<Vec<f64>>>,
}

impl ProblemLayout {
    /// A layout with unit weights and Γ = I.
    pub fn new(
        dim: usize,
        free: usize,
        kappa: f64,
        contacts: Vec<ContactSpec>,
        tendons: Vec<TendonSpec>,
    ) -> Self {
        ProblemLayout {
            dim,
            free,
            kappa,
            contacts,
            tendons,
            weights: Weights::default(),
            gamma: None,
        }
    }

    /// Checks indices, limits, κ, weights and Γ; the messages name the contact or tendon
    /// (1-based) and the value at fault.
    pub fn validate(&self) -> Result<()> {
        let bad = |m: String| Err(TendonError::InvalidArgument(m));
        if !(self.kappa.is_finite() && self.kappa > 0.0) {
            return bad(format!(
                "kappa must be positive and finite, got {}",
                self.kappa
            ));
        }
        if self.dim == 0 {
            return bad("the force vector f̄ has length 0".into());
        }
        let w = &self.weights;
        for (name, v) in [
            ("max_force", w.max_force),
            ("min_normal", w.min_normal),
            ("friction_cone", w.friction_cone),
            ("max_tension", w.max_tension),
            ("min_tension", w.min_tension),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(format!("weight {name} must be positive, got {v}"));
            }
        }
        let mut used = vec![None::<String>; self.dim];
        let mut claim = |i: usize, who: String| -> Result<()> {
            if i >= self.dim {
                return bad(format!(
                    "{who}: index {i} is outside f̄ (length {})",
                    self.dim
                ));
            }
            if let Some(prev) = &used[i] {
                return bad(format!("{who}: index {i} is already used by {prev}"));
            }
            used[i] = Some(who);
            Ok(())
        };
        for (c, spec) in self.contacts.iter().enumerate() {
            let who = format!("contact {}", c + 1);
            if ![1, 3, 4].contains(&spec.index.len()) {
                return bad(format!(
                    "{who}: index must have 1, 3 or 4 entries ([iz], [ix, iy, iz], [ix, iy, iz, im]), got {}",
                    spec.index.len()
                ));
            }
            for &i in &spec.index {
                claim(i, who.clone())?;
            }
            if spec.index.len() > 1 && !(spec.mu.is_finite() && spec.mu > 0.0) {
                return bad(format!("{who}: mu must be positive, got {}", spec.mu));
            }
            if !spec.f_min.is_finite() {
                return bad(format!("{who}: f_min must be finite, got {}", spec.f_min));
            }
            if let Some(fm) = spec.f_max
                && !(fm.is_finite() && fm > spec.f_min.max(0.0))
            {
                return bad(format!(
                    "{who}: f_max {fm} must exceed max(f_min, 0) = {}",
                    spec.f_min.max(0.0)
                ));
            }
            if let Some(b) = spec.torsion
                && !(b.is_finite() && b >= 0.0)
            {
                return bad(format!("{who}: torsion must be ≥ 0, got {b}"));
            }
            if let Some(ws) = spec.weights
                && ws.iter().any(|v| !(v.is_finite() && *v > 0.0))
            {
                return bad(format!("{who}: weights must be positive, got {ws:?}"));
            }
        }
        for (h, spec) in self.tendons.iter().enumerate() {
            let who = format!("tendon {}", h + 1);
            claim(spec.index, who.clone())?;
            if !spec.t_min.is_finite() {
                return bad(format!("{who}: t_min must be finite, got {}", spec.t_min));
            }
            if let Some(tm) = spec.t_max
                && !(tm.is_finite() && tm > spec.t_min)
            {
                return bad(format!(
                    "{who}: t_max {tm} must exceed t_min {}",
                    spec.t_min
                ));
            }
            if let Some(ws) = spec.weights
                && ws.iter().any(|v| !(v.is_finite() && *v > 0.0))
            {
                return bad(format!("{who}: weights must be positive, got {ws:?}"));
            }
        }
        if let Some(g) = &self.gamma {
            for (row, r) in g.iter().enumerate() {
                if r.len() != self.tendons.len() {
                    return Err(TendonError::Dimension {
                        what: format!("gamma row {}", row + 1),
                        expected: self.tendons.len(),
                        found: r.len(),
                    });
                }
                if r.iter().any(|v| !v.is_finite()) {
                    return bad(format!("gamma row {}: non-finite entry", row + 1));
                }
            }
        }
        Ok(())
    }

    /// Every constraint in the order of the σ/ν values reported by the optimizer: per contact
    /// (max force if bounded, min normal, friction cone unless frictionless), then per tendon
    /// (max tension if bounded, min tension).
    pub fn constraints(&self) -> Vec<ConstraintRef> {
        let mut out = Vec::new();
        for (item, c) in self.contacts.iter().enumerate() {
            if c.f_max.is_some() {
                out.push(ConstraintRef {
                    kind: ConstraintKind::MaxForce,
                    item,
                });
            }
            out.push(ConstraintRef {
                kind: ConstraintKind::MinNormal,
                item,
            });
            if c.index.len() > 1 {
                out.push(ConstraintRef {
                    kind: ConstraintKind::FrictionCone,
                    item,
                });
            }
        }
        for (item, t) in self.tendons.iter().enumerate() {
            if t.t_max.is_some() {
                out.push(ConstraintRef {
                    kind: ConstraintKind::MaxTension,
                    item,
                });
            }
            out.push(ConstraintRef {
                kind: ConstraintKind::MinTension,
                item,
            });
        }
        out
    }

    /// Number q of motors (rows of Γ).
    pub fn motors(&self) -> usize {
        self.gamma.as_ref().map_or(self.tendons.len(), |g| g.len())
    }
}
