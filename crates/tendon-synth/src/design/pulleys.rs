//! Pulley counts of a structure (Ludvig 5.3, eqs 37-41).
//!
//! Tendons are routed from the base (joint 1) toward the fingertip. Tendon j *reaches* the most
//! distal joint with a non-zero entry in row j and is fixed to the link beyond it. It passes every
//! joint from 1 to its reach on a pulley; where its entry is 0 the pulley is *degenerate* (the tendon
//! crosses the joint axis). Distal zeros beyond the reach are not pulleys at all (eq 40's "unnecessary
//! pulleys"). With degenerate pulleys counted, the count of all `3ⁿ − 1` tendons is eq 40,
//! `((2n − 1)3ⁿ + 1)/2`; without, eq 41, `2·3ⁿ⁻¹·n` (both checked in the tests).

use serde::Serialize;
use tendon_core::NormalizedMatrix;

/// Pulleys of one structure, per joint (index 0 = joint 1, the base).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct PulleyCount {
    /// Non-degenerate pulleys at each joint (non-zero entries of the column).
    pub active: Vec<usize>,
    /// Degenerate pulleys at each joint (zero entries proximal to the tendon's reach).
    pub degenerate: Vec<usize>,
}

impl PulleyCount {
    /// Counts the pulleys of `a` (m×n, rows = tendons).
    pub fn of(a: &NormalizedMatrix) -> Self {
        let n = a.n();
        let mut active = vec![0; n];
        let mut degenerate = vec![0; n];
        for j in 0..a.m() {
            let row = a.row(j);
            let Some(reach) = row.iter().rposition(|&e| e != 0) else {
                continue;
            };
            for (i, &e) in row[..=reach].iter().enumerate() {
                if e == 0 {
                    degenerate[i] += 1;
                } else {
                    active[i] += 1;
                }
            }
        }
        PulleyCount { active, degenerate }
    }

    /// Pulleys per joint, with or without the degenerate ones.
    pub fn per_joint(&self, count_degenerate: bool) -> Vec<usize> {
        self.active
            .iter()
            .zip(&self.degenerate)
            .map(|(&a, &d)| if count_degenerate { a + d } else { a })
            .collect()
    }

    /// Total pulleys, with or without the degenerate ones.
    pub fn total(&self, count_degenerate: bool) -> usize {
        self.per_joint(count_degenerate).iter().sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every tendon of `V_n` in one matrix (the `m_max = 3ⁿ − 1` structure of eq 36).
    fn all_tendons(n: usize) -> NormalizedMatrix {
        let mut rows = Vec::new();
        for code in 0..3usize.pow(n as u32) {
            let mut c = code;
            let row: Vec<i8> = (0..n)
                .map(|_| {
                    let d = (c % 3) as i8 - 1;
                    c /= 3;
                    d
                })
                .collect();
            if row.iter().any(|&e| e != 0) {
                rows.push(row);
            }
        }
        NormalizedMatrix::from_rows(&rows).unwrap()
    }

    #[test]
    fn maximum_counts_match_eqs_40_and_41() {
        for n in 1..=4usize {
            let c = PulleyCount::of(&all_tendons(n));
            let p = 3usize.pow(n as u32);
            assert_eq!(c.total(true), ((2 * n - 1) * p + 1) / 2, "eq 40, n = {n}");
            assert_eq!(c.total(false), 2 * (p / 3) * n, "eq 41, n = {n}");
        }
    }

    #[test]
    fn minimum_structure_38_has_2n_pulleys_eq_39() {
        // (38): Aᵀ rows [1,-1,0,0], [1,0,-1,0], [1,0,0,-1] for n = 3; A is its transpose.
        let a = NormalizedMatrix::from_rows(&[
            vec![1, 1, 1],
            vec![-1, 0, 0],
            vec![0, -1, 0],
            vec![0, 0, -1],
        ])
        .unwrap();
        let c = PulleyCount::of(&a);
        assert_eq!(c.total(false), 6);
        assert_eq!(c.active, vec![2, 2, 2]);
        // Tendons 3 and 4 cross the axes of the joints before their reach.
        assert_eq!(c.degenerate, vec![2, 1, 0]);
        assert_eq!(c.total(true), 9);
    }
}
