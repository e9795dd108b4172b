//! Active and passive tendons (Ludvig 5.1): a tendon is **passive** if the structure stays
//! feasible without it, and **active** otherwise. Each tendon is judged on its own, with all
//! others present: two passive tendons may not be removable together (two parallel tendons are
//! each passive, but not both), which is the paper's "active and passive tendons can often be
//! selected in various combinations". An infeasible structure stays infeasible when a tendon is
//! removed, so it has no passive tendon and every tendon counts as active.

use crate::error::Result;

/// The 0-based tendons `j < m` for which `feasible_without(j)` holds (the structure without
/// tendon `j` is feasible), given that the whole structure is feasible; empty otherwise.
pub fn passive_tendons(
    m: usize,
    whole_feasible: bool,
    mut feasible_without: impl FnMut(usize) -> Result<bool>,
) -> Result<Vec<usize>> {
    if !whole_feasible {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for j in 0..m {
        if feasible_without(j)? {
            out.push(j);
        }
    }
    Ok(out)
}

/// The complement of `passive` in `0..m`.
pub fn active_tendons(m: usize, passive: &[usize]) -> Vec<usize> {
    (0..m).filter(|j| !passive.contains(j)).collect()
}
