//! The batch: a stack of structure matrices of one shape analysed in parallel (rayon), results in
//! input order and independent of the thread count (every pose is computed on its own by the same
//! deterministic steps; the summary is reduced sequentially afterwards).

use super::aggregate::{Summary, summarize};
use super::capacity::{
    blocked_directions_except, blocked_of_cofactors, capacities, reachable_bounded,
};
use crate::dexterity::dexterity;
use crate::error::{Result, TendonError};
use crate::feasibility::{ReasonKind, verdict};
use crate::matrix::StructureMatrix;
use crate::parallel::ordered_map;
use crate::progress::Progress;
use serde::Serialize;

/// P structure matrices of one shape m × n, stored pose after pose, each row-major (rows =
/// tendons).
#[derive(Debug, Clone, PartialEq)]
pub struct PoseStack {
    m: usize,
    n: usize,
    data: Vec<f64>,
}

impl PoseStack {
    /// A stack from `data` (P·m·n entries, pose-major, each pose row-major). Errors name the pose
    /// (0-based), tendon row and joint column (1-based) of a non-finite entry.
    pub fn new(m: usize, n: usize, data: Vec<f64>) -> Result<Self> {
        if m == 0 || n == 0 {
            return Err(TendonError::InvalidArgument(format!(
                "a pose stack needs m ≥ 1 tendons and n ≥ 1 joints, got m = {m}, n = {n}"
            )));
        }
        if !data.len().is_multiple_of(m * n) {
            return Err(TendonError::InvalidArgument(format!(
                "{} entries are no whole number of {m} × {n} matrices",
                data.len()
            )));
        }
        if let Some(k) = data.iter().position(|x| !x.is_finite()) {
            let (p, r) = (k / (m * n), k % (m * n));
            return Err(TendonError::NonFinite {
                source_name: format!("pose {p}"),
                row: r / n + 1,
                col: r % n + 1,
                value: format!("{}", data[k]),
            });
        }
        Ok(PoseStack { m, n, data })
    }

    /// Tendons.
    pub fn m(&self) -> usize {
        self.m
    }

    /// Joints.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Poses.
    pub fn len(&self) -> usize {
        self.data.len() / (self.m * self.n)
    }

    /// True when there are no poses.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The entries of pose `p` (row-major m × n).
    pub fn pose(&self, p: usize) -> &[f64] {
        let s = self.m * self.n;
        &self.data[p * s..(p + 1) * s]
    }

    /// Pose `p` as a structure matrix.
    pub fn matrix(&self, p: usize) -> StructureMatrix {
        StructureMatrix::from_row_major(self.m, self.n, self.pose(p).to_vec())
            .expect("entries were checked finite")
    }
}

/// Tendon force bounds `0 ≤ f_min ≤ f ≤ f_max` (N), one pair per tendon; `f_max` may be `+∞`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForceBounds {
    /// Lower bounds (finite, ≥ 0).
    pub f_min: Vec<f64>,
    /// Upper bounds (≥ f_min, may be +∞).
    pub f_max: Vec<f64>,
}

impl ForceBounds {
    /// Checked bounds for `m` tendons: both of length m, `0 ≤ f_min` finite, `f_min ≤ f_max`,
    /// no NaN. Errors name the tendon (1-based) and the values.
    pub fn new(f_min: Vec<f64>, f_max: Vec<f64>, m: usize) -> Result<Self> {
        for (what, v) in [("f_min", &f_min), ("f_max", &f_max)] {
            if v.len() != m {
                return Err(TendonError::Dimension {
                    what: format!("{what} (one bound per tendon)"),
                    expected: m,
                    found: v.len(),
                });
            }
        }
        for (j, (&lo, &hi)) in f_min.iter().zip(&f_max).enumerate() {
            if !lo.is_finite() || lo < 0.0 {
                return Err(TendonError::InvalidArgument(format!(
                    "f_min of tendon {} is {lo}: lower bounds must be finite and ≥ 0",
                    j + 1
                )));
            }
            if hi.is_nan() || hi < lo {
                return Err(TendonError::InvalidArgument(format!(
                    "tendon {}: f_min = {lo} > f_max = {hi}",
                    j + 1
                )));
            }
        }
        Ok(ForceBounds { f_min, f_max })
    }
}

/// What to compute besides the verdict, and on how many threads.
#[derive(Debug, Clone, Default)]
pub struct BatchOptions {
    /// Force bounds: capacities and reachability are computed only with them.
    pub bounds: Option<ForceBounds>,
    /// Required joint torques (N·m, n each), tested for reachability within the bounds.
    pub required: Vec<Vec<f64>>,
    /// Worker threads (`None`: all cores). The results do not depend on it.
    pub threads: Option<usize>,
}

/// The analysis of one pose (JSON keys = field names).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseResult {
    /// Ludvig Def. 1, decided as `tendon check` does (scale-free).
    pub feasible: bool,
    /// rank A.
    pub rank: usize,
    /// The margin of Lemma 3 of the equilibrated matrix (as `tendon check`).
    pub margin: f64,
    /// Local unilateral dexterity UD₁ (Kurtz & Hayward eq 26, every m as `tendon dexterity`);
    /// 0 when m ≤ n.
    pub ud1: f64,
    /// The smallest singular value σ_n of A (0 when m < n).
    pub sigma_min: f64,
    /// The kind of reason when infeasible (as in `tendon check`), else `None`.
    pub reason: Option<ReasonKind>,
    /// Joint directions `(joint, sign)` (0-based joint, ±1) that no `f ≥ 0` drives
    /// (Algorithm 2, eqs 24-25); empty when feasible.
    pub blocked: Vec<(usize, i8)>,
    /// With bounds: per joint `[largest +τ_j, largest −τ_j magnitude]` (N·m) with every other
    /// joint torque zero ([`super::capacity::capacities`]).
    pub capacity: Option<Vec<[f64; 2]>>,
    /// With bounds and required torques: whether each is reachable within the bounds.
    pub reachable: Option<Vec<bool>>,
}

/// The results of a batch, in input order, and their summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchReport {
    /// One result per pose.
    pub poses: Vec<PoseResult>,
    /// The aggregates.
    pub summary: Summary,
}

/// Analyses one pose `a` (see [`PoseResult`]).
pub fn analyze_pose(
    a: &StructureMatrix,
    bounds: Option<&ForceBounds>,
    required: &[Vec<f64>],
) -> Result<PoseResult> {
    let (m, n) = (a.m(), a.n());
    let v = verdict(a)?;
    let capacity = bounds.map(|b| capacities(a, b)).transpose()?;
    let blocked = if v.feasible {
        Vec::new()
    } else {
        // the verdict's cofactors of Â when it had them (the same as recomputed)
        match v
            .cofactors
            .as_deref()
            .and_then(|h| blocked_of_cofactors(&v.scaled.hat, h))
        {
            Some(b) => b,
            None => {
                let driven = capacity
                    .as_deref()
                    .zip(bounds)
                    .and_then(|(c, b)| clearly_driven(a, b, c));
                blocked_directions_except(&v.scaled.hat, driven.as_deref())?
            }
        }
    };
    let (ud1, sigma_min) = if m > n && v.margin == 0.0 {
        // No positive null vector of Aᵀ (or rank < n): UD₁ (eq 26) is 0 since it needs ĥ ≥ 0
        // with a positive minimum (m = n + 1: the null line's cofactor vector has entries of
        // both signs or a zero; m > n + 1: `dexterity` would find the same after its bias QP),
        // so only σ_n is needed (one-sided Jacobi; `dexterity`'s SVD with U for larger poses).
        (0.0, sigma_n(a))
    } else if m > n {
        let d = dexterity(&a.to_dmatrix())?;
        (d.ud1, d.singular_values[n - 1])
    } else if m == n {
        (0.0, sigma_n(a))
    } else {
        (0.0, 0.0)
    };
    let reachable = match bounds {
        Some(b) if !required.is_empty() => Some(
            required
                .iter()
                .map(|tau| reachable_bounded(a, b, tau))
                .collect::<Result<Vec<bool>>>()?,
        ),
        _ => None,
    };
    Ok(PoseResult {
        feasible: v.feasible,
        rank: v.rank,
        margin: v.margin,
        ud1,
        sigma_min,
        reason: v.reason,
        blocked,
        capacity,
        reachable,
    })
}

/// With `f_min = 0`, the directions whose capacity is clearly above 0 (more than 1e-6 of the
/// joint's torque scale `Σ_j |a_ji| f_max_j`): a force of the box drives them, so pulls do
/// (Algorithm 2 need not be asked). `None` with a positive `f_min` or an infinite `f_max`.
fn clearly_driven(a: &StructureMatrix, b: &ForceBounds, c: &[[f64; 2]]) -> Option<Vec<[bool; 2]>> {
    if b.f_min.iter().any(|&x| x != 0.0) || b.f_max.iter().any(|x| !x.is_finite()) {
        return None;
    }
    Some(
        c.iter()
            .enumerate()
            .map(|(i, pair)| {
                let scale: f64 = (0..a.m()).map(|j| a.get(j, i).abs() * b.f_max[j]).sum();
                let tol = 1e-6 * scale;
                [pair[0] > tol, pair[1] > tol]
            })
            .collect(),
    )
}

/// The smallest singular value σ_n of `a` (m ≥ n), by the one-sided Jacobi of `dexterity`
/// ([`crate::linalg::smallest_singular_value_jacobi`], the same σ bit for bit), nalgebra's SVD
/// should its sweeps not converge.
fn sigma_n(a: &StructureMatrix) -> f64 {
    let (m, n) = (a.m(), a.n());
    match crate::linalg::smallest_singular_value_jacobi(a.as_slice(), m, n) {
        Some(s) => s,
        None => a.to_dmatrix().svd(true, false).singular_values[n - 1],
    }
}

/// Poses per unit of parallel work (and per progress step).
const CHUNK: usize = 64;

/// Analyses every pose of `stack` in parallel and summarizes them. `progress` gets one stage
/// "poses" of `stack.len()` steps. Bad options (bounds of the wrong length, a required torque
/// of the wrong length or not finite, an empty stack) are refused before any work.
pub fn analyze_batch(
    stack: &PoseStack,
    options: &BatchOptions,
    progress: &dyn Progress,
) -> Result<BatchReport> {
    let (m, n) = (stack.m(), stack.n());
    if stack.is_empty() {
        return Err(TendonError::InvalidArgument("no poses to analyse".into()));
    }
    if let Some(b) = &options.bounds {
        ForceBounds::new(b.f_min.clone(), b.f_max.clone(), m)?;
    }
    for (r, tau) in options.required.iter().enumerate() {
        if tau.len() != n {
            return Err(TendonError::Dimension {
                what: format!("required torque {r}"),
                expected: n,
                found: tau.len(),
            });
        }
        if let Some(x) = tau.iter().find(|x| !x.is_finite()) {
            return Err(TendonError::InvalidArgument(format!(
                "required torque {r} has the entry {x}, not finite"
            )));
        }
    }
    if !options.required.is_empty() && options.bounds.is_none() {
        return Err(TendonError::InvalidArgument(
            "required torques are tested within force bounds: give f_min and f_max".into(),
        ));
    }
    // All cores unless a count is given (rayon's, which honours RAYON_NUM_THREADS); the work on
    // scoped threads with the caller among them (crate::parallel says why not rayon's pool).
    let threads = match options.threads {
        Some(0) => {
            return Err(TendonError::InvalidArgument(
                "threads must be at least 1".into(),
            ));
        }
        Some(t) => t,
        None => rayon::current_num_threads(),
    };
    progress.start("poses", stack.len() as u64);
    let chunks = ordered_map(stack.len().div_ceil(CHUNK), threads, |c| {
        let range = c * CHUNK..((c + 1) * CHUNK).min(stack.len());
        let out = range
            .clone()
            .map(|p| {
                analyze_pose(&stack.matrix(p), options.bounds.as_ref(), &options.required).map_err(
                    |e| match e {
                        TendonError::Solver(msg) => {
                            TendonError::Solver(format!("pose {p} (0-based): {msg}"))
                        }
                        other => other,
                    },
                )
            })
            .collect::<Result<Vec<_>>>();
        progress.advance(range.len() as u64);
        out
    });
    let mut poses = Vec::with_capacity(stack.len());
    for chunk in chunks {
        poses.extend(chunk?);
    }
    let summary = summarize(&poses, m, n, threads);
    Ok(BatchReport { poses, summary })
}
