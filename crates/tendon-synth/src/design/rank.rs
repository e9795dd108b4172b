//! Ranking by a weighted score (lower is better). Ratio figures are divided by the best value over
//! the designs so that the weights are comparable:
//!
//! ```text
//! score = w_peak · peak/peak_min + w_total · total/total_min + w_mod · modularity
//!       + w_radii · distinct/distinct_min + w_pulleys · pulleys/pulleys_min + w_ud1 · (1 − UD1)
//! ```
//!
//! (UD1 is set for every design: eq 26 of Kurtz & Hayward for m = n + 1 and its extension to
//! m > n + 1, see [`Design::ud1`], so the term compares designs of every m alike). Designs within
//! the tendon force limit come first; ties are broken by fewer tendons, then by enumeration order.

use super::config::Rank;
use super::figures::Design;

/// Scores and sorts `designs`, setting `score` and the 1-based `rank`.
pub fn rank(designs: &mut [Design], w: &Rank) {
    if designs.is_empty() {
        return;
    }
    let best = |f: &dyn Fn(&Design) -> f64| {
        designs
            .iter()
            .map(f)
            .fold(f64::INFINITY, f64::min)
            .max(f64::MIN_POSITIVE)
    };
    let peak = best(&|d| d.peak_force);
    let total = best(&|d| d.total_force);
    let radii = best(&|d| d.distinct_radii as f64);
    let pulleys = best(&|d| d.pulleys as f64);
    for d in designs.iter_mut() {
        d.score = w.peak_force * d.peak_force / peak
            + w.total_force * d.total_force / total
            + w.modularity * d.modularity
            + w.distinct_radii * d.distinct_radii as f64 / radii
            + w.pulleys * d.pulleys as f64 / pulleys
            + d.ud1.map_or(0.0, |u| w.ud1 * (1.0 - u));
    }
    designs.sort_by(|a, b| {
        b.within_limit
            .cmp(&a.within_limit)
            .then(a.score.total_cmp(&b.score))
            .then(a.tendons.cmp(&b.tendons))
    });
    for (k, d) in designs.iter_mut().enumerate() {
        d.rank = k + 1;
    }
}
