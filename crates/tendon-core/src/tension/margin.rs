//! The max-margin program, an independent check of the barrier optimizer: maximize s subject to
//! σ_k(y) ≤ −s for every constraint (25)-(26), a second-order-cone program solved with clarabel
//! through [`crate::conic::ConicProblem`].
//!
//! The margin s* is the largest κ for which the sets Ω of (27) have a common point: s* < 0
//! means that no y satisfies every constraint (the optimizer must report infeasible), and the
//! maximizer is the most robust force distribution in the sense of (27).
//!
//! Variables: (y, s, v_c) with v_c ≥ |m_c| for every contact with a torsional moment. Cones:
//! `‖f_c‖ ≤ f_max − s`, `‖f_c‖ ≤ (f_z − s − β v_c)/α`; the rest are linear inequalities.

use super::layout::ProblemLayout;
use crate::conic::{ConicProblem, ConicStatus};
use crate::error::{Result, TendonError};
use nalgebra::DMatrixView;

/// The optimum of the max-margin program.
#[derive(Debug, Clone, PartialEq)]
pub struct MarginResult {
    /// s* (newtons): the largest uniform margin; `+∞` when unbounded (no bounding constraint).
    pub margin: f64,
    /// A maximizer y (length e); empty when unbounded.
    pub y: Vec<f64>,
}

/// Solves the max-margin SOCP for f̄ = f̄_p + E y under the layout's constraints.
pub fn max_margin(
    layout: &ProblemLayout,
    particular: &[f64],
    basis: DMatrixView<'_, f64>,
) -> Result<MarginResult> {
    layout.validate()?;
    let (n, e) = (layout.dim, layout.free);
    if particular.len() != n || basis.nrows() != n || basis.ncols() != e {
        return Err(TendonError::Dimension {
            what: "particular solution / basis rows".into(),
            expected: n,
            found: if particular.len() != n {
                particular.len()
            } else {
                basis.nrows()
            },
        });
    }
    let torsional: Vec<usize> = (0..layout.contacts.len())
        .filter(|&c| layout.contacts[c].index.len() == 4)
        .collect();
    let nv = e + 1 + torsional.len();
    let is = e; // position of s
    // a·x for f̄_i = p_i + E_i y: returns (a, b) with b − a·x = f̄_i.
    let comp = |i: usize| -> (Vec<f64>, f64) {
        let mut a = vec![0.0; nv];
        for j in 0..e {
            a[j] = -basis[(i, j)];
        }
        (a, particular[i])
    };
    // Row vector of f̄_i in terms of x (E_i on y), and its offset p_i.
    let lin = |i: usize, sign: f64| -> Vec<f64> {
        let mut a = vec![0.0; nv];
        for j in 0..e {
            a[j] = sign * basis[(i, j)];
        }
        a
    };
    let mut prob = ConicProblem::new(nv);
    let mut q = vec![0.0; nv];
    q[is] = -1.0;
    prob.minimize(&q);
    let mut tors = 0;
    for spec in &layout.contacts {
        let nf = if spec.index.len() == 1 { 1 } else { 3 };
        let iz = spec.index[nf - 1];
        let pz = particular[iz];
        // Max force module: ‖f‖ ≤ f_max − s.
        if let Some(fmax) = spec.f_max {
            if nf == 1 {
                for sign in [1.0, -1.0] {
                    let mut a = lin(iz, sign);
                    a[is] = 1.0;
                    prob.le(&a, fmax - sign * pz);
                }
            } else {
                let mut top = vec![0.0; nv];
                top[is] = 1.0;
                let mut rows = vec![(top, fmax)];
                rows.extend(spec.index[..3].iter().map(|&i| comp(i)));
                prob.soc(rows);
            }
        }
        // Min normal force: −f_z + f_min ≤ −s.
        let mut a = lin(iz, -1.0);
        a[is] = 1.0;
        prob.le(&a, pz - spec.f_min);
        // Friction cone: α‖f‖ ≤ f_z − s − β v, v ≥ |m|.
        if nf == 3 {
            let alpha = 1.0 / (1.0 + spec.mu * spec.mu).sqrt();
            let mut top = lin(iz, -1.0 / alpha);
            top[is] = 1.0 / alpha;
            if spec.index.len() == 4 {
                let beta = spec.torsion.unwrap_or(1.0 / spec.mu);
                let iv = e + 1 + tors;
                tors += 1;
                top[iv] = beta / alpha;
                let im = spec.index[3];
                for sign in [1.0, -1.0] {
                    let mut a = lin(im, sign);
                    a[iv] = -1.0;
                    prob.le(&a, -sign * particular[im]);
                }
            }
            let mut rows = vec![(top, pz / alpha)];
            rows.extend(spec.index[..3].iter().map(|&i| comp(i)));
            prob.soc(rows);
        }
    }
    debug_assert_eq!(tors, torsional.len());
    for spec in &layout.tendons {
        let pt = particular[spec.index];
        if let Some(tmax) = spec.t_max {
            let mut a = lin(spec.index, 1.0);
            a[is] = 1.0;
            prob.le(&a, tmax - pt);
        }
        let mut a = lin(spec.index, -1.0);
        a[is] = 1.0;
        prob.le(&a, pt - spec.t_min);
    }
    let sol = prob.solve()?;
    match sol.status {
        ConicStatus::Optimal => Ok(MarginResult {
            margin: sol.x[is],
            y: sol.x[..e].to_vec(),
        }),
        ConicStatus::Unbounded => Ok(MarginResult {
            margin: f64::INFINITY,
            y: Vec::new(),
        }),
        ConicStatus::Infeasible => Err(TendonError::Solver(
            "clarabel reports the max-margin program infeasible, which it cannot be".into(),
        )),
    }
}
