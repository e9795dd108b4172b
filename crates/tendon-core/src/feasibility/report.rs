//! The feasibility report of `tendon check` / `tendon.check`: verdict, rank, margin, passive
//! tendons, the reason and certificate of an infeasible verdict, and input warnings.

use super::diagnosis::{Infeasibility, ReasonKind, diagnose, reason_kind};
use super::directions::{DirectionTable, MAX_TABLE_JOINTS, vector_index};
use super::scaled::Scaled;
use super::{exact, lp, passive};
use crate::error::{Result, TendonError};
use crate::matrix::{MatrixWarning, NormalizedMatrix, StructureMatrix, warnings};
use crate::progress::{NoProgress, Progress};
use serde::Serialize;

/// How the verdict was reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Normalized, n ≤ 5: the direction table ([`DirectionTable`]).
    ExactTable,
    /// Normalized, n > 5: the general exact path ([`exact::exact_certificate`]).
    ExactGeneral,
    /// Real entries that are no rescaled sign matrix (or a normalized matrix too large for the
    /// exact paths): Lemma 3 by LP on the equilibrated matrix.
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
    /// rank A (exact for normalized matrices and rescaled ones, SVD of the equilibrated matrix
    /// otherwise).
    pub rank: usize,
    /// The margin of Lemma 3 ([`lp::margin`]) of the equilibrated matrix `Â = D_r A D_c`
    /// ([`super::scaled`]): max t with Âᵀĥ = 0, t ≤ ĥ, ‖ĥ‖∞ ≤ 1; 0 when rank A < n.
    /// Dimensionless and unchanged when joints or tendons are rescaled; for a normalized A,
    /// `Â = A` and this is the margin of A itself. Feasible ⇔ margin > 0 (> [`lp::MARGIN_TOL`]
    /// numerically).
    pub margin: f64,
    /// When feasible, a strictly positive null vector of Aᵀ in A's units, `h = D_r ĥ` from the
    /// optimal ĥ of the margin LP, scaled to ‖h‖∞ = 1 (for a normalized A the optimal h itself);
    /// else `None`.
    pub null_vector: Option<Vec<f64>>,
    /// 0-based tendons whose removal keeps the structure feasible (section 5.1).
    pub passive_tendons: Vec<usize>,
    /// The other tendons (all of them when infeasible).
    pub active_tendons: Vec<usize>,
    /// Why not feasible; `None` when feasible.
    pub reason: Option<Infeasibility>,
    /// `c ≠ 0` with `A c ≥ 0` when infeasible, in A's units (`c = D_c ĉ`, ‖c‖∞ = 1 unless A is
    /// normalized): no torque τ with c·τ < 0 is producible.
    pub certificate: Option<Vec<f64>>,
    /// Zero rows and parallel (equal) rows.
    pub warnings: Vec<MatrixWarning>,
    /// True when every entry is −1, 0 or 1.
    pub normalized: bool,
    /// How the verdict was reached.
    pub method: Method,
}

/// Feasibility, decided on the equilibrated matrix `Â` ([`super::scaled`]): exact when `Â` is
/// a sign matrix (table for n ≤ 5, general exact path otherwise), Lemma 3 by LP otherwise.
pub fn is_feasible(a: &StructureMatrix) -> Result<bool> {
    let hat = Scaled::new(a).hat;
    if hat.is_normalized() {
        match super::directions::is_feasible_exact(&hat.to_normalized()?) {
            Ok(verdict) => return Ok(verdict),
            Err(TendonError::TooLarge(_)) => {}
            Err(e) => return Err(e),
        }
    }
    lp::lemma3_as_given(&hat)
}

/// The full report for `a` (see [`FeasibilityReport`]), decided on the equilibrated matrix `Â`
/// ([`super::scaled`]) and reported in `a`'s units.
pub fn check(a: &StructureMatrix) -> Result<FeasibilityReport> {
    check_with_progress(a, &NoProgress)
}

/// [`check`], reporting the passive-tendon scan (one step per tendon, the part whose cost grows
/// with m) to `progress`.
pub fn check_with_progress(
    a: &StructureMatrix,
    progress: &dyn Progress,
) -> Result<FeasibilityReport> {
    let (m, n) = (a.m(), a.n());
    let scaled = Scaled::new(a);
    let hat = &scaled.hat;
    let exact = if hat.is_normalized() {
        let na = hat.to_normalized()?;
        match exact_report(&na) {
            Ok(r) => Some(r),
            Err(TendonError::TooLarge(_)) => None,
            Err(e) => return Err(e),
        }
    } else {
        None
    };
    let (parts, lp_margin) = match exact {
        Some(parts) => {
            let lp_margin = if parts.rank == n {
                Some(lp::margin(hat)?)
            } else {
                None
            };
            (parts, lp_margin)
        }
        None => lp_report(hat, progress)?,
    };
    let Parts {
        feasible,
        rank,
        certificate,
        passive: passive_tendons,
        method,
    } = parts;
    let margin = lp_margin.as_ref().map_or(0.0, |mg| mg.margin);
    let null_vector = lp_margin
        .filter(|_| feasible)
        .map(|mg| scaled.null_vector(&mg.null_vector));
    let mut reason = None;
    let certificate = certificate.map(|c_hat| {
        let ac: Vec<f64> = (0..m)
            .map(|j| hat.row(j).iter().zip(&c_hat).map(|(x, y)| x * y).sum())
            .collect();
        let scale = hat
            .to_rows()
            .iter()
            .flatten()
            .fold(0.0f64, |s, x| s.max(x.abs()));
        let ac_zero = ac.iter().all(|x| x.abs() <= 1e-9 * scale.max(1.0));
        let c = scaled.certificate(&c_hat);
        reason = Some(diagnose(m, n, rank, &column_signs(a), &c, ac_zero));
        c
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

/// The verdict of [`check`] without what only a single report needs (certificate, passive
/// tendons, warnings): what the workspace analysis ([`crate::workspace`]) asks of every pose.
/// `feasible`, `rank` and `margin` are those of [`check`] (the same steps on the same `Â`).
#[derive(Debug, Clone)]
pub struct Verdict {
    /// Ludvig Def. 1 ([`FeasibilityReport::feasible`]).
    pub feasible: bool,
    /// rank A ([`FeasibilityReport::rank`]).
    pub rank: usize,
    /// The margin of `Â` ([`FeasibilityReport::margin`]).
    pub margin: f64,
    /// The reason's kind when infeasible ([`super::diagnosis::reason_kind`]; a dependency is
    /// rank A < n).
    pub reason: Option<ReasonKind>,
    /// The equilibrated matrix the verdict was decided on.
    pub scaled: Scaled,
    /// How the verdict was reached.
    pub method: Method,
    /// The cofactor vector of `Â` (m = n + 1) when it decided rank and margin, for callers
    /// that need the null line of `Âᵀ` again ([`crate::workspace`]'s blocked directions).
    pub(crate) cofactors: Option<Vec<f64>>,
}

/// [`Verdict`] of `a`: the exact paths when `Â` is a sign matrix (n ≤ 5 by the table, larger n
/// by the general exact test), else rank by SVD and the margin LP of `Â` ([`lp::margin`]).
pub fn verdict(a: &StructureMatrix) -> Result<Verdict> {
    let (m, n) = (a.m(), a.n());
    let scaled = Scaled::new(a);
    let hat = &scaled.hat;
    let mut exact = None;
    let mut cofactors = None;
    if hat.is_normalized() {
        let na = hat.to_normalized()?;
        match exact_certificate(&na) {
            Ok((c, method)) => exact = Some((c.is_none(), exact::matrix_rank(&na)?, method)),
            Err(TendonError::TooLarge(_)) => {}
            Err(e) => return Err(e),
        }
    }
    let (feasible, rank, margin, method) = match exact {
        Some((feasible, rank, method)) => {
            let margin = if rank == n {
                lp::margin(hat)?.margin
            } else {
                0.0
            };
            (feasible, rank, margin, method)
        }
        None => {
            let (rank, margin, h) = lp::rank_and_margin(hat)?;
            cofactors = h;
            (
                margin > lp::MARGIN_TOL && rank == n,
                rank,
                margin,
                Method::Lp,
            )
        }
    };
    let reason = (!feasible).then(|| reason_kind(m, n, rank < n, &column_signs(a)).0);
    Ok(Verdict {
        feasible,
        rank,
        margin,
        reason,
        scaled,
        method,
        cofactors,
    })
}

/// The verdict's parts that the exact and the LP paths each find.
struct Parts {
    feasible: bool,
    rank: usize,
    /// A direction c with A c ≥ 0, c ≠ 0 (infeasible only), in the coordinates of the path.
    certificate: Option<Vec<f64>>,
    passive: Vec<usize>,
    method: Method,
}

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
    Ok(Parts {
        feasible,
        rank,
        certificate,
        passive,
        method,
    })
}

fn without_row(a: &NormalizedMatrix, j: usize) -> Result<NormalizedMatrix> {
    let rows: Vec<Vec<i8>> = (0..a.m())
        .filter(|&k| k != j)
        .map(|k| a.row(k).to_vec())
        .collect();
    NormalizedMatrix::from_rows(&rows)
}

/// The LP parts of the report for an equilibrated `a`, with the margin LP when rank `a` = n.
/// The certificate is polished ([`polish`]). The passive tendons come from the margin LP's
/// strictly positive null vector ([`passive::passive_from_null_vector`]).
fn lp_report(a: &StructureMatrix, progress: &dyn Progress) -> Result<(Parts, Option<lp::Margin>)> {
    let rank = lp::rank_as_given(a);
    let margin = if rank == a.n() {
        Some(lp::margin(a)?)
    } else {
        None
    };
    let feasible = margin.as_ref().is_some_and(|mg| mg.margin > lp::MARGIN_TOL);
    let certificate = if feasible {
        None
    } else {
        lp::lp_certificate(a)?.map(|c| polish(a, c))
    };
    let passive = match &margin {
        Some(mg) if feasible => passive::passive_from_null_vector(a, &mg.null_vector, progress)?,
        _ => Vec::new(),
    };
    let parts = Parts {
        feasible,
        rank,
        certificate,
        passive,
        method: Method::Lp,
    };
    Ok((parts, margin))
}

/// Removes the solver noise from an LP certificate `c` (`A c ≥ 0` up to about 1e-8) of an
/// equilibrated `A`, which the column scales of the original matrix would otherwise magnify
/// into entries that spoil `A c ≥ 0` there: `c` is projected onto the null space of its tight
/// rows ((A c)_j ≤ 1e-7·‖a_j‖₁), which makes them exactly 0 up to round-off, and entries below
/// 1e-12 of the largest are set to 0. The polished vector is kept when it is still a
/// certificate (`A c ≥ −1e-9·‖a_j‖₁` row by row, `c ≠ 0`), otherwise `c` with only its zeroed
/// noise.
fn polish(a: &StructureMatrix, c: Vec<f64>) -> Vec<f64> {
    let (m, n) = (a.m(), a.n());
    let reach: Vec<f64> = (0..m)
        .map(|j| a.row(j).iter().map(|x| x.abs()).sum())
        .collect();
    let ac = |c: &[f64], j: usize| -> f64 { a.row(j).iter().zip(c).map(|(x, y)| x * y).sum() };
    let clean = |c: Vec<f64>| -> Vec<f64> {
        let top = c.iter().fold(0.0f64, |t, x| t.max(x.abs()));
        c.iter()
            .map(|&x| if x.abs() <= 1e-12 * top { 0.0 } else { x / top })
            .collect()
    };
    let tight: Vec<usize> = (0..m).filter(|&j| ac(&c, j) <= 1e-7 * reach[j]).collect();
    let projected = if tight.is_empty() {
        c.clone()
    } else {
        let b = nalgebra::DMatrix::from_fn(tight.len(), n, |r, i| a.get(tight[r], i));
        let basis = crate::linalg::null_space(&b);
        let v = nalgebra::DVector::from_column_slice(&c);
        (&basis * (basis.transpose() * v)).as_slice().to_vec()
    };
    if projected.iter().any(|x| x.abs() > 1e-6) {
        let p = clean(projected);
        if (0..m).all(|j| ac(&p, j) >= -1e-9 * reach[j]) {
            return p;
        }
    }
    clean(c)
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
