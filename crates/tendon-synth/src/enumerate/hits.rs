//! The direction bit sets of the candidate tendons, in the enumerator's point order: an adapter
//! over [`tendon_core::feasibility::directions::DirectionTable`] (the exact fast path; the
//! theorem and its proof are in that module). A set of tendons is feasible exactly when the union
//! of their bit sets is full, so the union can be accumulated along the search.

use tendon_core::feasibility::directions::{DirectionTable, vector_index};
use tendon_core::feasibility::exact;
use tendon_core::{NormalizedMatrix, Result};

/// Hit sets of the points of `V_n` (enumerator order) and the full pattern.
#[derive(Debug, Clone)]
pub struct HitTable {
    /// Words per bit set.
    pub words: usize,
    /// `points × words` words: the hit set of point `v` is `hits[v·words..(v+1)·words]`.
    hits: Vec<u64>,
    /// Every direction.
    pub full: Vec<u64>,
}

impl HitTable {
    /// The hit sets of the given row-major points (rows of length `n`).
    pub fn new(n: usize, rows: &[i8]) -> Result<Self> {
        let table = DirectionTable::get(n)?;
        let words = table.words();
        let hits = rows
            .chunks_exact(n)
            .flat_map(|row| table.hits(vector_index(row)).iter().copied())
            .collect();
        let mut full = vec![0u64; words];
        for k in 0..table.len() {
            full[k / 64] |= 1 << (k % 64);
        }
        Ok(HitTable { words, hits, full })
    }

    /// The hit set of point `v`.
    #[inline]
    pub fn of(&self, v: usize) -> &[u64] {
        &self.hits[v * self.words..(v + 1) * self.words]
    }
}

/// Why the infeasible `a` (n ≤ 5) is infeasible: rank deficiency (synergetic joints, eq 26) or a
/// direction `d` with `A d ≥ 0`, so that no torque `τ` with `d·τ < 0` can be produced (limited
/// joints, eqs 27-28).
pub fn reason(a: &NormalizedMatrix) -> String {
    let n = a.n();
    let d = DirectionTable::get(n)
        .ok()
        .and_then(|t| t.certificate(a))
        .map(|d| format!("{d:?}"))
        .unwrap_or_else(|| "?".into());
    match exact::rank(&a.to_rows(), n) {
        Ok(r) if r < n => format!("rank {r} < {n}: synergetic joints (eq 26); A d = 0 for d = {d}"),
        _ => format!(
            "limited joints (eqs 27-28): A d >= 0 for d = {d}, so no torque with d·tau < 0 is reachable"
        ),
    }
}
