//! Aggregates of a batch over its poses: the feasible fraction (the share of the sampled
//! workspace that is wrench-closure, CASPR's term), the fraction of poses in which each joint
//! direction can be driven, mean and minimum UD₁ (the mean is Kurtz & Hayward's global UD_g,
//! eq 37, with joint space in place of SO(3)), and quantiles of the torque capacities.

use super::batch::PoseResult;
use serde::{Deserialize, Serialize};

/// Quantiles of the capacity of every joint direction over the poses (N·m), each n × 2
/// (`[+, −]` per joint), by linear interpolation between order statistics (numpy's default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CapacityQuantiles {
    /// 5 % quantile.
    pub q05: Vec<[f64; 2]>,
    /// Median.
    pub q50: Vec<[f64; 2]>,
    /// 95 % quantile.
    pub q95: Vec<[f64; 2]>,
}

/// The aggregates of a batch (JSON keys = field names).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Poses analysed.
    pub poses: usize,
    /// Joints n.
    pub n: usize,
    /// Tendons m.
    pub m: usize,
    /// Worker threads used (the results do not depend on it).
    pub threads: usize,
    /// Fraction of the poses that are feasible.
    pub feasible_fraction: f64,
    /// Per joint `[+, −]`: fraction of the poses in which that direction can be driven.
    pub direction_fraction: Vec<[f64; 2]>,
    /// Mean UD₁ over the poses (a joint-space UD_g, eq 37).
    pub ud1_mean: f64,
    /// Smallest UD₁ over the poses.
    pub ud1_min: f64,
    /// Mean margin over the poses.
    pub margin_mean: f64,
    /// Smallest margin over the poses.
    pub margin_min: f64,
    /// With force bounds: the capacity quantiles, else `None`.
    pub capacity_quantiles: Option<CapacityQuantiles>,
    /// With required torques: per torque, the fraction of poses in which it is reachable.
    pub reachable_fraction: Option<Vec<f64>>,
}

/// The `p`-quantile (0 ≤ p ≤ 1) of `sorted` (ascending, not empty), interpolating linearly.
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    if lo == hi || sorted[lo] == sorted[hi] {
        sorted[lo]
    } else {
        sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
    }
}

/// The summary of `poses` (not empty) of m × n matrices analysed on `threads` threads.
pub fn summarize(poses: &[PoseResult], m: usize, n: usize, threads: usize) -> Summary {
    let count = poses.len() as f64;
    let fraction = |k: usize| k as f64 / count;
    let feasible = poses.iter().filter(|p| p.feasible).count();
    // poses in which each direction is blocked (a pose lists a direction at most once)
    let mut blocked = vec![[0usize; 2]; n];
    for p in poses {
        for &(i, sign) in &p.blocked {
            blocked[i][usize::from(sign < 0)] += 1;
        }
    }
    let direction_fraction = blocked
        .iter()
        .map(|b| [fraction(poses.len() - b[0]), fraction(poses.len() - b[1])])
        .collect();
    let mean = |f: &dyn Fn(&PoseResult) -> f64| poses.iter().map(f).sum::<f64>() / count;
    let min = |f: &dyn Fn(&PoseResult) -> f64| poses.iter().map(f).fold(f64::INFINITY, f64::min);
    let capacity_quantiles = poses.iter().all(|p| p.capacity.is_some()).then(|| {
        let column = |i: usize, slot: usize| {
            let mut v: Vec<f64> = poses
                .iter()
                .map(|p| p.capacity.as_ref().expect("checked")[i][slot])
                .collect();
            v.sort_by(f64::total_cmp);
            v
        };
        let columns: Vec<[Vec<f64>; 2]> = (0..n).map(|i| [column(i, 0), column(i, 1)]).collect();
        let at = |p: f64| -> Vec<[f64; 2]> {
            columns
                .iter()
                .map(|[a, b]| [quantile(a, p), quantile(b, p)])
                .collect()
        };
        CapacityQuantiles {
            q05: at(0.05),
            q50: at(0.5),
            q95: at(0.95),
        }
    });
    let reachable_fraction = poses
        .first()
        .and_then(|p| p.reachable.as_ref())
        .map(|first| {
            (0..first.len())
                .map(|r| {
                    fraction(
                        poses
                            .iter()
                            .filter(|p| p.reachable.as_ref().is_some_and(|v| v[r]))
                            .count(),
                    )
                })
                .collect()
        });
    Summary {
        poses: poses.len(),
        n,
        m,
        threads,
        feasible_fraction: fraction(feasible),
        direction_fraction,
        ud1_mean: mean(&|p| p.ud1),
        ud1_min: min(&|p| p.ud1),
        margin_mean: mean(&|p| p.margin),
        margin_min: min(&|p| p.margin),
        capacity_quantiles,
        reachable_fraction,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_like_numpy() {
        let v = [1.0, 2.0, 3.0, 4.0, 10.0];
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert!((quantile(&v, 0.95) - 8.8).abs() < 1e-12);
        assert!((quantile(&v, 0.05) - 1.2).abs() < 1e-12);
        assert_eq!(quantile(&[7.0], 0.3), 7.0);
    }
}
