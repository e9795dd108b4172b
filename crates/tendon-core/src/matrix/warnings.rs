//! Non-fatal findings on a structure matrix (Ludvig section 3: a schematic structure has no zero
//! row and no parallel tendons). `tendon check` reports them; enumeration never produces them.

use super::StructureMatrix;
use serde::Serialize;

/// A structural oddity that does not stop analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MatrixWarning {
    /// A tendon that acts on no joint (0-based row).
    ZeroRow {
        /// 0-based tendon index.
        row: usize,
    },
    /// Two tendons routed identically (parallel tendons), 0-based rows `first < second`.
    EqualRows {
        /// 0-based index of the first tendon.
        first: usize,
        /// 0-based index of the second tendon.
        second: usize,
    },
}

impl std::fmt::Display for MatrixWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MatrixWarning::ZeroRow { row } => {
                write!(f, "tendon {} (row {}) acts on no joint", row + 1, row + 1)
            }
            MatrixWarning::EqualRows { first, second } => write!(
                f,
                "tendons {} and {} are parallel (rows {} and {} are equal)",
                first + 1,
                second + 1,
                first + 1,
                second + 1
            ),
        }
    }
}

/// Zero rows and equal (parallel) rows of `a`.
pub fn warnings(a: &StructureMatrix) -> Vec<MatrixWarning> {
    let mut out = Vec::new();
    for j in 0..a.m() {
        if a.row(j).iter().all(|&v| v == 0.0) {
            out.push(MatrixWarning::ZeroRow { row: j });
        }
    }
    for j in 0..a.m() {
        for k in j + 1..a.m() {
            if a.row(j) == a.row(k) {
                out.push(MatrixWarning::EqualRows {
                    first: j,
                    second: k,
                });
            }
        }
    }
    out
}
