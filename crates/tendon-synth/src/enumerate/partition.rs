//! The split of a job into work units and of the units into shards.
//!
//! The orderly search tree is very lopsided: sets that start with the first points of `V_n` hold
//! most of the orbits. A fixed prefix depth therefore gives units of wildly different sizes (a
//! shard of n = 4, m = 7 held 18.8 M classes, another 126). Instead a prefix is split further
//! while its completion count `C(N − 1 − last, m − k)` — an upper bound of the sets below it —
//! exceeds a budget of `C(N, m) / UNITS` ([`budget`]), so no unit holds more than that. The units
//! are then dealt to the K shards greedily by that estimate, largest first, each to the shard with
//! the smallest estimated load so far ([`assign`]). The same partition serves `--shard I/K`, the
//! local rayon run (one shard, whose small units the thread pool balances) and `tendon.Shard`.

use super::space::Space;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Work units per job, about: the budget divides the job's upper bound `C(N, m)` by this.
const UNITS: f64 = 16384.0;

/// The largest completion count a work unit may have, `C(N, m) / UNITS` (at least 1).
pub fn budget(space: &Space, m: usize) -> f64 {
    let n = space.points() as f64;
    // C(N, m) as a product, in f64 (it overflows integers for n = 5).
    let total = (0..m).fold(1.0, |acc, i| acc * (n - i as f64) / (i as f64 + 1.0));
    (total / UNITS).max(1.0)
}

/// The shard (`0..count`) of each unit of estimated cost `costs[t]`: largest first (ties by
/// index), each to the shard of least estimated load (ties by shard index). Deterministic.
pub fn assign(costs: &[f64], count: usize) -> Vec<usize> {
    if count <= 1 {
        return vec![0; costs.len()];
    }
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    let mut loads: BinaryHeap<Reverse<(Load, usize)>> =
        (0..count).map(|s| Reverse((Load(0.0), s))).collect();
    let mut owner = vec![0; costs.len()];
    for t in order {
        let Reverse((Load(load), s)) = loads.pop().expect("count >= 1 shards");
        owner[t] = s;
        loads.push(Reverse((Load(load + costs[t]), s)));
    }
    owner
}

/// A load with a total order (costs are finite and non-negative).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Load(f64);

impl Eq for Load {}

impl PartialOrd for Load {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Load {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn greedy_assignment_balances_estimates() {
        let costs: Vec<f64> = (0..1000).map(|t| 1000.0 / (1.0 + t as f64)).collect();
        let owner = assign(&costs, 7);
        let mut loads = [0.0; 7];
        for (t, &s) in owner.iter().enumerate() {
            loads[s] += costs[t];
        }
        let max = loads.iter().copied().fold(0.0, f64::max);
        let mean = loads.iter().sum::<f64>() / 7.0;
        assert!(max <= mean + costs[0], "{loads:?}");
        assert!(max / mean < 1.2, "{loads:?}");
        assert_eq!(assign(&costs, 1), vec![0; 1000]);
    }
}
