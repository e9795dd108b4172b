//! Number analysis (Ludvig 1997/98, section 5.3): bounds on the numbers of tendons and pulleys, and
//! the pulley counts of a given structure.
//!
//! Pulley model. A tendon is routed from the base towards the fingertip and fastened to the segment
//! just distal to the last joint it acts on (section 3: a tendon that only crosses joint axes beyond
//! some joint counts as fastened proximal to it). Tendon j therefore meets joints `1..=k_j`, where
//! `k_j` is the last joint with a nonzero entry; at a joint with entry 0 before `k_j` it crosses the
//! axis on a *degenerate* pulley. Counting degenerate pulleys, tendon j has `k_j` pulleys; without
//! them, as many as its nonzero entries.
//!
//! Bounds, for n joints:
//! - `m_min = n + 1` (eq 33, Lemma 8) and `m_max = 3ⁿ − 1` (eq 36) tendons;
//! - `t_min = (n² + 3n)/2` pulleys with degenerate ones (eq 37): the distal joint needs two tendons,
//!   each more proximal joint one more. Structure (34) attains it with its joint order reversed
//!   (as printed, (34) puts the short tendons' zeros at the proximal joints);
//! - `t_min = 2n` without degenerate pulleys (eq 39, attained by (38));
//! - `t_max = ((2n − 1)3ⁿ + 1)/2` with degenerate pulleys (eq 40): every vector of V_n once, each
//!   contributing its last nonzero index (2·3^(k−1) vectors end at joint k);
//! - `t_max = 2n·3^(n−1)` without (eq 41): every nonzero entry of every vector of V_n.

use crate::error::{Result, TendonError};
use crate::matrix::StructureMatrix;
use serde::Serialize;

/// Largest n for which the bounds are computed (3ⁿ stays far below `u128::MAX`).
pub const MAX_DOF: usize = 60;

/// The bounds of section 5.3 for `n` joints, and the number of candidate structures per m.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NumberAnalysis {
    /// Joints.
    pub n: usize,
    /// Minimum tendons of a feasible structure, n + 1 (eq 33).
    pub m_min: u128,
    /// Maximum tendons of a schematic normalized structure, 3ⁿ − 1 (eq 36).
    pub m_max: u128,
    /// Minimum pulleys of a feasible structure, degenerate pulleys counted (eq 37).
    pub pulleys_min: u128,
    /// Minimum pulleys, degenerate pulleys not counted (eq 39).
    pub pulleys_min_nondegenerate: u128,
    /// Maximum pulleys, degenerate distal pulleys not counted (eq 40).
    pub pulleys_max: u128,
    /// Maximum pulleys, no degenerate pulley counted (eq 41).
    pub pulleys_max_nondegenerate: u128,
    /// `(m, C(3ⁿ − 1, m))` for m = n+1 ..= 2n: how many normalized structures an enumeration visits.
    pub subsets: Vec<(usize, u128)>,
}

/// The number analysis for `n` joints (1 ≤ n ≤ [`MAX_DOF`]).
pub fn analyze(n: usize) -> Result<NumberAnalysis> {
    if n == 0 || n > MAX_DOF {
        return Err(TendonError::InvalidArgument(format!(
            "number of joints must be between 1 and {MAX_DOF}, got {n}"
        )));
    }
    let nn = n as u128;
    let p3 = 3u128.pow(n as u32);
    let vectors = p3 - 1;
    let subsets = (n + 1..=2 * n)
        .map(|m| (m, binomial(vectors, m as u128)))
        .collect();
    Ok(NumberAnalysis {
        n,
        m_min: nn + 1,
        m_max: vectors,
        pulleys_min: (nn * nn + 3 * nn) / 2,
        pulleys_min_nondegenerate: 2 * nn,
        pulleys_max: ((2 * nn - 1) * p3).div_ceil(2),
        pulleys_max_nondegenerate: 2 * 3u128.pow(n as u32 - 1) * nn,
        subsets,
    })
}

/// Binomial coefficient C(n, k), saturating at `u128::MAX`.
pub fn binomial(n: u128, k: u128) -> u128 {
    if k > n {
        return 0;
    }
    let k = k.min(n - k);
    let mut acc: u128 = 1;
    for i in 0..k {
        // acc * (n - i) / (i + 1) stays exact: acc * (n-i) is divisible by (i+1).
        match acc.checked_mul(n - i) {
            Some(v) => acc = v / (i + 1),
            None => return u128::MAX,
        }
    }
    acc
}

/// Pulley counts of one structure, per joint and in total, with and without degenerate pulleys.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct PulleyCounts {
    /// Pulleys at each joint (0-based), degenerate ones counted.
    pub per_joint: Vec<usize>,
    /// Pulleys at each joint, degenerate ones not counted (= nonzero entries of the column).
    pub per_joint_nondegenerate: Vec<usize>,
    /// Sum of `per_joint`.
    pub total: usize,
    /// Sum of `per_joint_nondegenerate`.
    pub total_nondegenerate: usize,
    /// For each tendon, the 0-based last joint it acts on (`None` for a zero row).
    pub reach: Vec<Option<usize>>,
}

/// Pulley counts of `a` (normalized or real: an entry is a pulley when nonzero, see the module doc).
pub fn pulley_counts(a: &StructureMatrix) -> PulleyCounts {
    let n = a.n();
    let mut per_joint = vec![0; n];
    let mut per_joint_nondegenerate = vec![0; n];
    let mut reach = Vec::with_capacity(a.m());
    for j in 0..a.m() {
        let row = a.row(j);
        let last = row.iter().rposition(|&v| v != 0.0);
        if let Some(k) = last {
            for (i, &v) in row.iter().enumerate().take(k + 1) {
                per_joint[i] += 1;
                if v != 0.0 {
                    per_joint_nondegenerate[i] += 1;
                }
            }
        }
        reach.push(last);
    }
    PulleyCounts {
        total: per_joint.iter().sum(),
        total_nondegenerate: per_joint_nondegenerate.iter().sum(),
        per_joint,
        per_joint_nondegenerate,
        reach,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every vector of V_n as a 1×n structure row, by counting in base 3.
    fn all_vectors(n: usize) -> Vec<Vec<f64>> {
        (1..3usize.pow(n as u32))
            .map(|mut code| {
                (0..n)
                    .map(|_| {
                        let d = code % 3;
                        code /= 3;
                        [0.0, -1.0, 1.0][d]
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn maxima_equal_brute_force_over_all_vectors() {
        for n in 1..=6 {
            let rows = all_vectors(n);
            let a = StructureMatrix::from_rows(&rows).unwrap();
            let c = pulley_counts(&a);
            let r = analyze(n).unwrap();
            assert_eq!(r.m_max, rows.len() as u128, "eq 36, n = {n}");
            assert_eq!(c.total as u128, r.pulleys_max, "eq 40, n = {n}");
            assert_eq!(
                c.total_nondegenerate as u128, r.pulleys_max_nondegenerate,
                "eq 41, n = {n}"
            );
        }
    }

    #[test]
    fn structures_38_and_reversed_34_attain_the_minima() {
        for n in 1..=6 {
            let r = analyze(n).unwrap();
            // (38): tendon 1 = all +1, tendon k+1 = -1 at joint k only.
            let mut rows = vec![vec![1.0; n]];
            for k in 0..n {
                let mut row = vec![0.0; n];
                row[k] = -1.0;
                rows.push(row);
            }
            let a38 = StructureMatrix::from_rows(&rows).unwrap();
            assert_eq!(
                pulley_counts(&a38).total_nondegenerate as u128,
                r.pulleys_min_nondegenerate
            );
            // (34) with joints reversed: tendon 1 all +1; tendon k+1 = +1 on joints 1..n-k, -1 at n-k+1.
            let mut rows = vec![vec![1.0; n]];
            for k in 1..=n {
                let mut row = vec![0.0; n];
                for v in row.iter_mut().take(n - k) {
                    *v = 1.0;
                }
                row[n - k] = -1.0;
                rows.push(row);
            }
            let a34r = StructureMatrix::from_rows(&rows).unwrap();
            assert_eq!(
                pulley_counts(&a34r).total as u128,
                r.pulleys_min,
                "eq 37, n = {n}"
            );
        }
    }

    #[test]
    fn binomials_and_bad_n() {
        assert_eq!(binomial(80, 8), 28_987_537_150);
        assert_eq!(binomial(26, 4), 14_950);
        assert_eq!(binomial(3, 5), 0);
        assert!(analyze(0).is_err());
        assert!(analyze(MAX_DOF + 1).is_err());
        assert_eq!(analyze(4).unwrap().subsets[3], (8, 28_987_537_150));
    }

    #[test]
    fn counts_per_joint_with_degenerate_pulleys() {
        let a = StructureMatrix::from_rows(&[vec![0.0, -1.0, 0.0], vec![1.0, 0.0, 1.0]]).unwrap();
        let c = pulley_counts(&a);
        assert_eq!(c.per_joint, vec![2, 2, 1]);
        assert_eq!(c.per_joint_nondegenerate, vec![1, 1, 1]);
        assert_eq!(c.reach, vec![Some(1), Some(2)]);
    }
}
