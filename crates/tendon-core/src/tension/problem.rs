//! Problem files: a tension-optimization problem as JSON, in reduced or model form, and the report
//! of its solution (the contract of `tendon optimize PROBLEM.json --json`).
//!
//! ## Reduced form
//! ```json
//! {
//!   "particular": [..],            // f̄_p, length s + r (N, N·m)
//!   "basis": [[..], ..],           // E as a list of s + r rows of e entries
//!   "kappa": 0.05,                 // margin κ > 0 (N)
//!   "contacts": [{"index": [ix, iy, iz] | [ix, iy, iz, im] | [iz],
//!                 "mu": 0.5, "f_min": 0.1, "f_max": 20.0,   // f_max optional
//!                 "torsion": 2.0,                           // optional β, default 1/μ
//!                 "weights": [1, 1, 1]}],                   // optional (max, min, cone)
//!   "tendons": [{"index": 12, "t_min": 0.1, "t_max": 40.0,  // t_max optional
//!                "weights": [1, 1]}],                       // optional (max, min)
//!   "weights": {"max_force": 1, "min_normal": 1, "friction_cone": 1,
//!               "max_tension": 1, "min_tension": 1},        // optional defaults
//!   "gamma": [[..], ..],           // optional Γ, q rows over the tendons (default I)
//!   "settings": {"max_iterations": 100, ...}                // optional, see Settings
//! }
//! ```
//! Indices are 0-based positions in f̄; `iz` is the normal component, `im` the torsional moment.
//!
//! ## Model form
//! ```json
//! {
//!   "model": {
//!     "bodies": [{"name": "box", "pose": {"origin": [0, 0, 0], "rotation": [0, 0, 0]},
//!                 "mass": 0.2}],
//!     "tendons": [{"route": [{"body": 0, "point": [..]}, {"body": 1, "point": [..]}],
//!                  "stiffness": 1e4, "motor": 0, "t_min": 0.1, "t_max": 40}],
//!     "connections": [{"kind": "soft_finger", "body": 1, "other": 0,
//!                      "frame": {"origin": [..], "z_axis": [..]},
//!                      "stiffness": [1e5], "mu": 0.5, "f_min": 0.1, "f_max": 20}],
//!     "motors": 1                  // optional q
//!   },
//!   "configuration": [..],         // optional θ (6n), default 0
//!   "wrench": [..],                // F^B (6n): what contacts and tendons must exert, or
//!   "external_wrench": [..],       // the external load per body (then F^B = −load)
//!   "internal": "active",          // "active" (E of (23), default) or "all" (N(Ḡ))
//!   "kappa": 0.05, "weights": {..}, "settings": {..}
//! }
//! ```
//! Bodies are numbered from 1 (0 is the environment); a route point and a contact frame are
//! given in the frame of their body ({P} for the environment). Connection kinds:
//! `frictionless_point`, `point_with_friction`, `soft_finger`, `line_contact` (the contact line
//! along y of the frame: components f_x, f_y, f_z, m_x, m_z), `hinge`
//! ([`crate::model::ConnectionKind`]); every kind but `hinge` becomes a contact of Table I, in
//! connection order.
//!
//! ## Report
//! `{"status": "converged" | "iteration_cap" | "infeasible", "y", "solution" (f̄), "cost",
//! "iterations", "hessians", "max_sigma", "tensions", "tau", "sigma" (every constraint value),
//! "violations": [{"constraint", "kind", "item", "sigma"}], "residual" (model form:
//! ‖Ḡ f̄ − F^B‖_∞), "margin" (when requested)}`: a [`TensionSolution`] with `residual` and
//! `margin` ([`ProblemReport`]).

use super::layout::{ContactSpec, ProblemLayout, TendonSpec, Weights};
use super::margin::max_margin;
use super::optimizer::{Settings, TensionOptimizer, TensionSolution};
use crate::error::{Result, TendonError};
use crate::model::Model;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// The reduced form: f̄_p, E and the layout's constraints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReducedProblem {
    /// f̄_p (s + r).
    pub particular: Vec<f64>,
    /// E, (s + r) rows of e entries.
    pub basis: Vec<Vec<f64>>,
    /// κ (N).
    pub kappa: f64,
    /// Contacts.
    #[serde(default)]
    pub contacts: Vec<ContactSpec>,
    /// Tendons.
    #[serde(default)]
    pub tendons: Vec<TendonSpec>,
    /// Default weights.
    #[serde(default)]
    pub weights: Weights,
    /// Γ (q × r); default I.
    #[serde(default)]
    pub gamma: Option<Vec<Vec<f64>>>,
    /// Optimizer settings.
    #[serde(default)]
    pub settings: Settings,
}

/// Which internal forces the model form optimizes over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InternalForces {
    /// The active internal forces E = colbasis(M B) of (23).
    #[default]
    Active,
    /// Every internal force, N(Ḡ) (including passive ones).
    All,
}

/// The model form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelProblem {
    /// The model.
    pub model: Model,
    /// θ (6n); default zeros.
    #[serde(default)]
    pub configuration: Option<Vec<f64>>,
    /// F^B (6n).
    #[serde(default)]
    pub wrench: Option<Vec<f64>>,
    /// External load per body (6n); F^B = −load.
    #[serde(default)]
    pub external_wrench: Option<Vec<f64>>,
    /// Basis choice.
    #[serde(default)]
    pub internal: InternalForces,
    /// κ (N).
    pub kappa: f64,
    /// Default weights.
    #[serde(default)]
    pub weights: Weights,
    /// Optimizer settings.
    #[serde(default)]
    pub settings: Settings,
}

/// A problem file.
#[derive(Debug, Clone, PartialEq)]
pub enum Problem {
    /// Reduced form.
    Reduced(Box<ReducedProblem>),
    /// Model form.
    Model(Box<ModelProblem>),
}

/// The solution of a problem file: the optimizer's [`TensionSolution`] (its keys at the top
/// level of the JSON) and what only a problem file knows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProblemReport {
    /// status, y, solution (f̄), cost, iterations, hessians, max_sigma, tensions, tau, sigma,
    /// violations.
    #[serde(flatten)]
    pub solution: TensionSolution,
    /// Model form: ‖Ḡ f̄ − F^B‖_∞ (N, N·m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub residual: Option<f64>,
    /// Max-margin s* of the SOCP (clarabel), when requested (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub margin: Option<f64>,
}

/// Parses a problem file; `source_name` names it in messages.
pub fn parse_problem(text: &str, source_name: &str) -> Result<Problem> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| parse_error(source_name, &e))?;
    Problem::from_value(value, source_name)
}

fn parse_error(source_name: &str, e: &serde_json::Error) -> TendonError {
    TendonError::Parse {
        source_name: source_name.to_string(),
        line: e.line(),
        message: e.to_string(),
    }
}

impl Problem {
    /// A problem from its JSON value (e.g. a Python dict converted by pythonize): the model form
    /// when it has `"model"`, the reduced form when it has `"particular"`.
    pub fn from_value(value: serde_json::Value, source_name: &str) -> Result<Problem> {
        let parse_err = |e: serde_json::Error| parse_error(source_name, &e);
        let obj = value.as_object().ok_or_else(|| TendonError::Parse {
            source_name: source_name.to_string(),
            line: 0,
            message: "a problem file is a JSON object".into(),
        })?;
        match (obj.contains_key("model"), obj.contains_key("particular")) {
            (true, false) => Ok(Problem::Model(Box::new(
                serde_json::from_value(value).map_err(parse_err)?,
            ))),
            (false, true) => Ok(Problem::Reduced(Box::new(
                serde_json::from_value(value).map_err(parse_err)?,
            ))),
            (true, true) => Err(TendonError::Parse {
                source_name: source_name.to_string(),
                line: 0,
                message:
                    "give either \"model\" (model form) or \"particular\" (reduced form), not both"
                        .into(),
            }),
            (false, false) => Err(TendonError::Parse {
                source_name: source_name.to_string(),
                line: 0,
                message: "missing \"particular\" (reduced form) or \"model\" (model form)".into(),
            }),
        }
    }
}

fn rows_to_matrix(rows: &[Vec<f64>], n: usize) -> Result<DMatrix<f64>> {
    if rows.len() != n {
        return Err(TendonError::Dimension {
            what: "rows of \"basis\" (length of \"particular\")".into(),
            expected: n,
            found: rows.len(),
        });
    }
    let e = rows.first().map_or(0, |r| r.len());
    for (i, r) in rows.iter().enumerate() {
        if r.len() != e {
            return Err(TendonError::Dimension {
                what: format!("entries of basis row {}", i + 1),
                expected: e,
                found: r.len(),
            });
        }
    }
    Ok(DMatrix::from_fn(n, e, |i, j| rows[i][j]))
}

fn check_len(what: &str, v: &[f64], n: usize) -> Result<()> {
    if v.len() != n {
        return Err(TendonError::Dimension {
            what: what.into(),
            expected: n,
            found: v.len(),
        });
    }
    Ok(())
}

/// A problem in the optimizer's terms: what [`Problem::reduce`] returns.
struct Reduction {
    /// Dimensions, constraints, κ and weights.
    layout: ProblemLayout,
    /// f̄_p (s + r).
    particular: Vec<f64>,
    /// E ((s + r) × e).
    basis: DMatrix<f64>,
    /// Optimizer settings.
    settings: Settings,
    /// Model form: Ḡ and the wrench F^B, for the residual ‖Ḡ f̄ − F^B‖_∞.
    balance: Option<Balance>,
}

/// The equilibrium Ḡ f̄ = F^B (16) a model-form solution must satisfy.
struct Balance {
    /// Ḡ (6n × (s + r)).
    gbar: DMatrix<f64>,
    /// F^B (6n).
    wrench: Vec<f64>,
}

impl Problem {
    /// The layout, f̄_p, E, settings and (model form) the wrench and Ḡ for the residual.
    fn reduce(&self) -> Result<Reduction> {
        match self {
            Problem::Reduced(p) => {
                let n = p.particular.len();
                let basis = rows_to_matrix(&p.basis, n)?;
                let mut layout = ProblemLayout::new(
                    n,
                    basis.ncols(),
                    p.kappa,
                    p.contacts.clone(),
                    p.tendons.clone(),
                );
                layout.weights = p.weights;
                layout.gamma = p.gamma.clone();
                Ok(Reduction {
                    layout,
                    particular: p.particular.clone(),
                    basis,
                    settings: p.settings,
                    balance: None,
                })
            }
            Problem::Model(p) => {
                let n6 = 6 * p.model.num_bodies();
                let theta = p.configuration.clone().unwrap_or_else(|| vec![0.0; n6]);
                check_len("\"configuration\" (6 per body)", &theta, n6)?;
                let wrench = match (&p.wrench, &p.external_wrench) {
                    (Some(w), None) => w.clone(),
                    (None, Some(x)) => x.iter().map(|v| -v).collect(),
                    (None, None) => vec![0.0; n6],
                    (Some(_), Some(_)) => {
                        return Err(TendonError::InvalidArgument(
                            "give \"wrench\" or \"external_wrench\", not both".into(),
                        ));
                    }
                };
                check_len("\"wrench\" (6 per body)", &wrench, n6)?;
                let dist = p.model.analyze(&theta)?;
                let basis = match p.internal {
                    InternalForces::Active => dist.basis.clone(),
                    InternalForces::All => dist.internal.clone(),
                };
                let mut layout = p.model.layout(p.kappa, basis.ncols());
                layout.weights = p.weights;
                let fp = dist.particular(&wrench)?;
                let residual = dist.residual(&fp, &wrench);
                if residual > 1e-9 * (1.0 + wrench.iter().fold(0.0f64, |m, v| m.max(v.abs()))) {
                    return Err(TendonError::Infeasible(format!(
                        "the wrench is not in the range of Ḡ (rank {} < {n6}): no contact forces and tensions balance it (residual {residual:.3e})",
                        dist.rank
                    )));
                }
                Ok(Reduction {
                    layout,
                    particular: fp,
                    basis,
                    settings: p.settings,
                    balance: Some(Balance {
                        gbar: dist.gbar,
                        wrench,
                    }),
                })
            }
        }
    }

    /// The reduced form of this problem (for a model: f̄_p and E at its configuration).
    pub fn to_reduced(&self) -> Result<ReducedProblem> {
        let Reduction {
            layout,
            particular,
            basis,
            settings,
            ..
        } = self.reduce()?;
        Ok(ReducedProblem {
            particular,
            basis: (0..basis.nrows())
                .map(|i| basis.row(i).iter().copied().collect())
                .collect(),
            kappa: layout.kappa,
            contacts: layout.contacts,
            tendons: layout.tendons,
            weights: layout.weights,
            gamma: layout.gamma,
            settings,
        })
    }

    /// Solves the problem; with `margin` also the max-margin SOCP (clarabel).
    pub fn solve(&self, margin: bool) -> Result<ProblemReport> {
        let Reduction {
            layout,
            particular,
            basis,
            settings,
            balance,
        } = self.reduce()?;
        let mut opt = TensionOptimizer::new(&layout, settings)?;
        let sol = opt.solve(&particular, basis.as_view(), false)?;
        let residual = balance.map(|Balance { gbar, wrench }| {
            let f = nalgebra::DVector::from_column_slice(&sol.fbar);
            (gbar * f - nalgebra::DVector::from_vec(wrench)).amax()
        });
        let margin = if margin {
            Some(max_margin(&layout, &particular, basis.as_view())?.margin)
        } else {
            None
        };
        Ok(ProblemReport {
            solution: sol.clone(),
            residual,
            margin,
        })
    }
}
