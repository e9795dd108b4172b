//! Normalized structure matrices: entries in {-1, 0, 1} (Ludvig section 3), exact integer arithmetic.

use crate::error::{Result, TendonError};
use serde::{Deserialize, Serialize};

/// An m×n matrix with entries in {-1, 0, 1}, row-major `i8`. Row j = tendon j, column i = joint i.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(try_from = "Vec<Vec<i8>>", into = "Vec<Vec<i8>>")]
pub struct NormalizedMatrix {
    m: usize,
    n: usize,
    entries: Vec<i8>,
}

impl NormalizedMatrix {
    /// Builds from row-major entries; checks the length and that every entry is -1, 0 or 1.
    pub fn new(m: usize, n: usize, entries: Vec<i8>) -> Result<Self> {
        if m == 0 || n == 0 {
            return Err(TendonError::Empty {
                source_name: "<input>".into(),
                message: format!("{m}x{n} matrix"),
            });
        }
        if entries.len() != m * n {
            return Err(TendonError::Dimension {
                what: "normalized matrix entries".into(),
                expected: m * n,
                found: entries.len(),
            });
        }
        if let Some(k) = entries.iter().position(|e| !(-1..=1).contains(e)) {
            return Err(TendonError::NotNormalized {
                source_name: "<input>".into(),
                row: k / n + 1,
                col: k % n + 1,
                value: f64::from(entries[k]),
            });
        }
        Ok(NormalizedMatrix { m, n, entries })
    }

    /// Builds from rows (tendons) of equal length.
    pub fn from_rows(rows: &[Vec<i8>]) -> Result<Self> {
        let n = rows.first().map_or(0, Vec::len);
        if let Some(j) = rows.iter().position(|r| r.len() != n) {
            return Err(TendonError::Ragged {
                source_name: "<input>".into(),
                row: j + 1,
                expected: n,
                found: rows[j].len(),
            });
        }
        Self::new(rows.len(), n, rows.concat())
    }

    /// Ludvig's feasible n×(n+1) structure (eq 34), stored as A ((n+1)×n): row 0 is all +1 and row
    /// k ≥ 1 is +1 on joints k+1..n, −1 on joint k, 0 before it. Its positive null vector is
    /// h ∝ (1, 1, 2, 4, …, 2ⁿ⁻¹) (eq 35 with the leading 1 restored).
    pub fn family_34(n: usize) -> Result<Self> {
        let rows: Vec<Vec<i8>> = (0..=n)
            .map(|k| {
                (0..n)
                    .map(|i| match k.cmp(&(i + 1)) {
                        std::cmp::Ordering::Less => 1,
                        std::cmp::Ordering::Equal => -1,
                        std::cmp::Ordering::Greater => 0,
                    })
                    .collect()
            })
            .collect();
        Self::from_rows(&rows)
    }

    /// Number of tendons (rows).
    pub fn m(&self) -> usize {
        self.m
    }

    /// Number of joints (columns).
    pub fn n(&self) -> usize {
        self.n
    }

    /// Entry of tendon `j`, joint `i` (0-based).
    pub fn get(&self, j: usize, i: usize) -> i8 {
        self.entries[j * self.n + i]
    }

    /// Row `j` (tendon j).
    pub fn row(&self, j: usize) -> &[i8] {
        &self.entries[j * self.n..(j + 1) * self.n]
    }

    /// All entries, row-major.
    pub fn entries(&self) -> &[i8] {
        &self.entries
    }

    /// The rows as nested vectors.
    pub fn to_rows(&self) -> Vec<Vec<i8>> {
        (0..self.m).map(|j| self.row(j).to_vec()).collect()
    }
}

impl TryFrom<Vec<Vec<i8>>> for NormalizedMatrix {
    type Error = TendonError;
    fn try_from(rows: Vec<Vec<i8>>) -> Result<Self> {
        Self::from_rows(&rows)
    }
}

impl From<NormalizedMatrix> for Vec<Vec<i8>> {
    fn from(a: NormalizedMatrix) -> Self {
        a.to_rows()
    }
}
