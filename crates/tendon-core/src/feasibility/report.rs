//! The feasibility report of `tendon check` / `tendon.check`: verdict, rank, margin, passive
//! tendons, the reason and certificate of an infeasible verdict, and input warnings.

use super::diagnosis::{Infeasibility, diagnose};
use super::directions::{DirectionTable, MAX_TABLE_JOINTS, vector_index};
use super::{exact, lp, passive};
use crate::error::{Result, TendonError};
use crate::matrix::{MatrixWarning, NormalizedMatrix, StructureMatrix, warnings};
use serde::Serialize;

/// How the verdict was reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Normalized, n ≤ 5: the direction table ([`DirectionTable`]).
    ExactTable,
    /// Normalized, n > 5: the general exact path ([`exact::exact_certificate`]).
    ExactGeneral,
    /// Real entries (or a normalized matrix too large for the exact paths): Lemma 3 by LP.
    Lp,
}

/// Everything `check` finds out about a structure matrix (JSON keys = field names).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FeasibilityReport {
    /// Joints.
    pub n: usize,
    /// Tendons.
    pub m: usize,
    /// Ludvig Def. 1: every joint torque is producible with tendon forces f ≥ 0.
    pub feasible: bool,
    /// rank A (exact for normalized matrices, SVD otherwise).
    pub rank: usize,
    /// The margin of Lemma 3 ([`lp::margin`]): max t with Aᵀh = 0, t ≤ h, ‖h‖∞ ≤ 1; 0 when
    /// rank A < n. Feasible ⇔ margin > 0 (> [`lp::MARGIN_TOL`] numerically).
    pub margin: f64,
    /// The optimal h of the margin LP when feasible (strictly positive null vector of Aᵀ,
    /// ‖h‖∞ = 1), else `None`.
    pub null_vector: Option<Vec<f64>>,
    /// 0-based tendons whose removal keeps the structure feasible (section 5.1).
    pub passive_tendons: Vec<usize>,
    /// The other tendons (all of them when infeasible).
    pub active_tendons: Vec<usize>,
    /// Why not feasible; `None` when feasible.
    pub reason: Option<Infeasibility>,
    /// `c ≠ 0` with `A c ≥ 0` when infeasible: no torque τ with c·τ < 0 is producible.
    pub certificate: Option<Vec<f64>>,
    /// Zero rows and parallel (equal) rows.
    pub warnings: Vec<MatrixWarning>,
    /// True when every entry is −1, 0 or 1.
    pub normalized: bool,
    /// How the verdict was reached.
    pub method: Method,
}

/// Feasibility: exact when `a` is normalized (table for n ≤ 5, general exact path otherwise),
/// Lemma 3 by LP for real entries.
pub fn is_feasible(a: &StructureMatrix) -> Result<bool> {
    if a.is_normalized() {
        match exact_certificate(&a.to_normalized()?) {
            Ok((c, _)) => return Ok(c.is_none()),
            Err(TendonError::TooLarge(_)) => {}
            Err(e) => return Err(e),
        }
    }
    lp::is_feasible_lemma3(a)
}

/// The full report for `a` (see [`FeasibilityReport`]).
pub fn check(a: &StructureMatrix) -> Result<FeasibilityReport> {
    let (m, n) = (a.m(), a.n());
    let exact = if a.is_normalized() {
        let na = a.to_normalized()?;
        match exact_report(&na) {
            Ok(r) => Some(r),
            Err(TendonError::TooLarge(_)) => None,
            Err(e) => return Err(e),
        }
    } else {
        None
    };
    let (feasible, rank, certificate, passive_tendons, method) = match exact {
        Some(r) => r,
        None => lp_report(a)?,
    };
    let lp_margin = if rank == n {
        Some(lp::margin(a)?)
    } else {
        None
    };
    let margin = lp_margin.as_ref().map_or(0.0, |mg| mg.margin);
    let null_vector = lp_margin.filter(|_| feasible).map(|mg| mg.null_vector);
    let reason = certificate.as_ref().map(|c| {
        let ac: Vec<f64> = (0..m)
            .map(|j| a.row(j).iter().zip(c).map(|(x, y)| x * y).sum())
            .collect();
        let scale = a
            .to_rows()
            .iter()
            .flatten()
            .fold(0.0f64, |s, x| s.max(x.abs()));
        let ac_zero = ac.iter().all(|x| x.abs() <= 1e-9 * scale.max(1.0));
        diagnose(m, n, rank, &column_signs(a), c, ac_zero)
    });
    let active_tendons = passive::active_tendons(m, &passive_tendons);
    Ok(FeasibilityReport {
        n,
        m,
        feasible,
        rank,
        margin,
        null_vector,
        passive_tendons,
        active_tendons,
        reason,
        certificate,
        warnings: warnings(a),
        normalized: a.is_normalized(),
        method,
    })
}

type Parts = (bool, usize, Option<Vec<f64>>, Vec<usize>, Method);

/// The exact certificate (integer `c`, `A c ≥ 0`) and the method used.
fn exact_certificate(a: &NormalizedMatrix) -> Result<(Option<Vec<i64>>, Method)> {
    if a.n() <= MAX_TABLE_JOINTS {
        let table = DirectionTable::get(a.n())?;
        let c = table
            .certificate(a)
            .map(|d| d.iter().map(|&x| i64::from(x)).collect());
        // A rank-deficient matrix may also be caught by a direction with A d ≥ 0, A d ≠ 0;
        // report the dependency (A c = 0) instead, the more telling certificate.
        let c = match c {
            Some(c) => Some(exact::null_vector(a)?.unwrap_or(c)),
            None => None,
        };
        Ok((c, Method::ExactTable))
    } else {
        Ok((exact::exact_certificate(a)?, Method::ExactGeneral))
    }
}

fn exact_report(a: &NormalizedMatrix) -> Result<Parts> {
    let (c, method) = exact_certificate(a)?;
    let feasible = c.is_none();
    let rank = exact::matrix_rank(a)?;
    let passive = passive::passive_tendons(a.m(), feasible, |j| {
        if a.m() <= a.n() + 1 {
            return Ok(false); // Lemma 8: m − 1 < n + 1 tendons are never feasible.
        }
        if a.n() <= MAX_TABLE_JOINTS {
            let table = DirectionTable::get(a.n())?;
            let rows: Vec<usize> = (0..a.m())
                .filter(|&k| k != j)
                .map(|k| vector_index(a.row(k)))
                .collect();
            Ok(table.is_feasible_indices(&rows))
        } else {
            exact::is_feasible_general(&without_row(a, j)?)
        }
    })?;
    let certificate = c.map(|c| c.iter().map(|&x| x as f64).collect());
    Ok((feasible, rank, certificate, passive, method))
}

fn without_row(a: &NormalizedMatrix, j: usize) -> Result<NormalizedMatrix> {
    let rows: Vec<Vec<i8>> = (0..a.m())
        .filter(|&k| k != j)
        .map(|k| a.row(k).to_vec())
        .collect();
    NormalizedMatrix::from_rows(&rows)
}

fn lp_report(a: &StructureMatrix) -> Result<Parts> {
    let rank = lp::numerical_rank(a);
    let feasible = lp::is_feasible_lemma3(a)?;
    let certificate = if feasible {
        None
    } else {
        lp::lp_certificate(a)?
    };
    let passive = passive::passive_tendons(a.m(), feasible, |j| {
        if a.m() <= a.n() + 1 {
            return Ok(false);
        }
        let rows: Vec<Vec<f64>> = (0..a.m())
            .filter(|&k| k != j)
            .map(|k| a.row(k).to_vec())
            .collect();
        lp::is_feasible_lemma3(&StructureMatrix::from_rows(&rows)?)
    })?;
    Ok((feasible, rank, certificate, passive, Method::Lp))
}

/// (has a positive entry, has a negative entry) of every joint column (Lemma 5).
fn column_signs(a: &StructureMatrix) -> Vec<(bool, bool)> {
    (0..a.n())
        .map(|i| {
            let col = (0..a.m()).map(|j| a.get(j, i));
            (col.clone().any(|x| x > 0.0), col.clone().any(|x| x < 0.0))
        })
        .collect()
}
