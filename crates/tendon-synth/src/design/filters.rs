//! Step 4 of Ludvig's Algorithm 4: admissible structures by heuristic criteria (section 7).
//!
//! Applied in this order, each off unless configured, with the survivors counted after each:
//!
//! 1. **pulley budget** (cost constraint): total pulleys ≤ `max_pulleys`, pulleys at every joint
//!    ≤ `max_pulleys_per_joint`;
//! 2. **proportionality**: pulleys per joint non-increasing toward the fingertip (`proportional`)
//!    and at most `profile[i]` at joint i. With `count_degenerate` every tendon passing a joint is
//!    counted there, so the count can only fall toward the fingertip and `proportional` always holds;
//!    the non-degenerate count (the default) is the informative one;
//! 3. **symmetry**: with unit radii, `F*(τ) ≤ ratio · F*(−τ)` for every sign vector τ ∈ {−1,0,1}ⁿ\{0}
//!    (the largest tendon force should not depend much on the direction of the load; eq 43);
//! 4. **passive tendons**: structures that stay feasible without one of their tendons are dropped
//!    (Ludvig 5.1).

use super::config::Filters;
use super::force::MinMaxDual;
use serde::Serialize;
use std::collections::BTreeMap;
use tendon_core::number::pulley_counts;
use tendon_core::{NormalizedMatrix, Result, StructureMatrix};

/// Survivors after one filter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FilterStage {
    /// `input`, `pulley_budget`, `proportionality`, `symmetry` or `passive_tendons`.
    pub name: String,
    /// Whether the filter was configured (a disabled filter passes everything).
    pub enabled: bool,
    /// Structures passing this and every earlier filter.
    pub passed: usize,
    /// The same, per number of tendons m.
    pub passed_by_tendons: BTreeMap<usize, usize>,
}

/// The admissible structures and the counts after each filter.
#[derive(Debug, Clone)]
pub struct Admissible {
    /// Structures passing every filter, in input order.
    pub structures: Vec<NormalizedMatrix>,
    /// `input` first, then one stage per filter.
    pub stages: Vec<FilterStage>,
}

type Test<'a> = Box<dyn Fn(&NormalizedMatrix) -> Result<bool> + Sync + 'a>;

/// Applies the filters to `structures` (feasible, pairwise non-isomorphic; any iterator).
pub fn admissible(
    structures: impl IntoIterator<Item = NormalizedMatrix>,
    filters: &Filters,
) -> Result<Admissible> {
    let mut current: Vec<NormalizedMatrix> = structures.into_iter().collect();
    let mut stages = vec![stage("input", true, &current)];
    let tests: Vec<(&str, bool, Test<'_>)> = vec![
        (
            "pulley_budget",
            filters.max_pulleys.is_some() || filters.max_pulleys_per_joint.is_some(),
            Box::new(|a| Ok(within_budget(a, filters))),
        ),
        (
            "proportionality",
            filters.proportional || filters.profile.is_some(),
            Box::new(|a| Ok(proportional(a, filters))),
        ),
        (
            "symmetry",
            filters.symmetry_ratio.is_some(),
            Box::new(|a| {
                Ok(symmetry_ratio(a)?
                    <= filters.symmetry_ratio.unwrap_or(f64::INFINITY) * (1.0 + 1e-9))
            }),
        ),
        (
            "passive_tendons",
            filters.exclude_passive,
            Box::new(|a| Ok(passive_tendons(a)?.is_empty())),
        ),
    ];
    for (name, enabled, test) in tests {
        if enabled {
            let mut kept = Vec::with_capacity(current.len());
            for a in current {
                if test(&a)? {
                    kept.push(a);
                }
            }
            current = kept;
        }
        stages.push(stage(name, enabled, &current));
    }
    Ok(Admissible {
        structures: current,
        stages,
    })
}

fn stage(name: &str, enabled: bool, set: &[NormalizedMatrix]) -> FilterStage {
    let mut by = BTreeMap::new();
    for a in set {
        *by.entry(a.m()).or_insert(0) += 1;
    }
    FilterStage {
        name: name.into(),
        enabled,
        passed: set.len(),
        passed_by_tendons: by,
    }
}

/// Pulleys per joint (Ludvig 5.3, `tendon_core::number`), with or without the degenerate ones.
pub fn pulleys_per_joint(a: &NormalizedMatrix, count_degenerate: bool) -> Vec<usize> {
    let c = pulley_counts(&StructureMatrix::from(a));
    if count_degenerate {
        c.per_joint
    } else {
        c.per_joint_nondegenerate
    }
}

/// The cost constraint (total and per-joint pulley budget).
pub fn within_budget(a: &NormalizedMatrix, f: &Filters) -> bool {
    let per = pulleys_per_joint(a, f.count_degenerate);
    f.max_pulleys.is_none_or(|t| per.iter().sum::<usize>() <= t)
        && f.max_pulleys_per_joint
            .is_none_or(|t| per.iter().all(|&p| p <= t))
}

/// The proportionality constraint (non-increasing toward the fingertip, and/or under a profile).
pub fn proportional(a: &NormalizedMatrix, f: &Filters) -> bool {
    let per = pulleys_per_joint(a, f.count_degenerate);
    (!f.proportional || per.windows(2).all(|w| w[0] >= w[1]))
        && f.profile
            .as_ref()
            .is_none_or(|p| per.iter().zip(p).all(|(c, cap)| c <= cap))
}

/// The symmetry figure: the largest `F*(τ)/F*(−τ)` over sign vectors τ, with unit radii.
pub fn symmetry_ratio(a: &NormalizedMatrix) -> Result<f64> {
    let dual = MinMaxDual::new(&StructureMatrix::from(a).to_dmatrix())?;
    let n = a.n();
    let mut worst: f64 = 1.0;
    for code in 0..3usize.pow(n as u32) {
        let mut c = code;
        let tau: Vec<f64> = (0..n)
            .map(|_| {
                let d = (c % 3) as f64 - 1.0;
                c /= 3;
                d
            })
            .collect();
        if tau.iter().all(|&t| t == 0.0) {
            continue;
        }
        let neg: Vec<f64> = tau.iter().map(|t| -t).collect();
        worst = worst.max(dual.peak(&tau) / dual.peak(&neg));
    }
    Ok(worst)
}

/// The passive tendons of a feasible structure (0-based rows): those whose removal leaves it
/// feasible (Ludvig 5.1).
pub fn passive_tendons(a: &NormalizedMatrix) -> Result<Vec<usize>> {
    let full = StructureMatrix::from(a).to_dmatrix();
    Ok((0..a.m())
        .filter(|&j| MinMaxDual::new(&full.clone().remove_row(j)).is_ok())
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nm(rows: &[[i8; 3]]) -> NormalizedMatrix {
        NormalizedMatrix::from_rows(&rows.iter().map(|r| r.to_vec()).collect::<Vec<_>>()).unwrap()
    }

    #[test]
    fn symmetric_pairs_are_symmetric() {
        // (47): n × 2n with symmetric tendon pairs: F*(τ) = F*(−τ).
        let a = nm(&[
            [1, 0, 0],
            [-1, 0, 0],
            [1, 1, 0],
            [-1, -1, 0],
            [1, 1, 1],
            [-1, -1, -1],
        ]);
        assert!((symmetry_ratio(&a).unwrap() - 1.0).abs() < 1e-9);
        assert!(passive_tendons(&a).unwrap().is_empty());
        // (34)-like 3×4: one tendon pulls against three, so it is not symmetric.
        let b = nm(&[[1, 1, 1], [-1, 1, 1], [0, -1, 1], [0, 0, -1]]);
        assert!(symmetry_ratio(&b).unwrap() > 1.5);
    }

    #[test]
    fn counts_after_each_filter() {
        let pairs = nm(&[
            [1, 0, 0],
            [-1, 0, 0],
            [1, 1, 0],
            [-1, -1, 0],
            [1, 1, 1],
            [-1, -1, -1],
        ]);
        let b34 = nm(&[[1, 1, 1], [-1, 1, 1], [0, -1, 1], [0, 0, -1]]);
        let f = Filters {
            max_pulleys: Some(9),
            symmetry_ratio: Some(1.2),
            ..Filters::default()
        };
        let out = admissible([pairs.clone(), b34.clone()], &f).unwrap();
        let passed: Vec<usize> = out.stages.iter().map(|s| s.passed).collect();
        // pairs: 12 pulleys, b34: 9 → the budget keeps b34, which is not symmetric.
        assert_eq!(passed, vec![2, 1, 1, 0, 0]);
        assert!(!out.stages[2].enabled && out.stages[3].enabled);
        let none = admissible([pairs, b34], &Filters::default()).unwrap();
        assert!(none.stages.iter().all(|s| s.passed == 2));
    }
}
