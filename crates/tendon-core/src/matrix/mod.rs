//! Structure matrices (Ludvig 1997/98, section 4): `A` is m×n, row j = tendon j, column i = joint i.
//! `φ̇ = A q̇` (eq 9), `τ = Aᵀ f` (eq 10), tendon forces `f ≥ 0`.
//!
//! [`StructureMatrix`] holds real entries (signed pulley radii in metres, or ±1/0 for a normalized
//! structure); [`NormalizedMatrix`] holds entries in {-1, 0, 1} as `i8` for exact integer arithmetic.

mod mjcf;
mod normalized;
mod parse;
mod warnings;

pub use mjcf::{looks_like_xml, parse_mjcf};
pub use normalized::NormalizedMatrix;
pub use parse::{parse_str, read_path, read_text};
pub use warnings::{MatrixWarning, warnings};

use crate::error::{Result, TendonError};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// A general structure matrix with optional names; the JSON form is
/// `{"matrix": [[1,-1,0], ...], "name": ..., "joint_names": [...], "tendon_names": [...]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MatrixDoc", into = "MatrixDoc")]
pub struct StructureMatrix {
    m: usize,
    n: usize,
    /// Row-major entries, `m * n` of them.
    data: Vec<f64>,
    /// Optional name of the structure.
    pub name: Option<String>,
    /// Optional joint names (n of them).
    pub joint_names: Option<Vec<String>>,
    /// Optional tendon names (m of them).
    pub tendon_names: Option<Vec<String>>,
}

/// The serde document of a [`StructureMatrix`] (the JSON input/output schema).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MatrixDoc {
    /// Rows = tendons, columns = joints.
    pub matrix: Vec<Vec<f64>>,
    /// Optional name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Optional joint names.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_names: Option<Vec<String>>,
    /// Optional tendon names.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tendon_names: Option<Vec<String>>,
}

impl TryFrom<MatrixDoc> for StructureMatrix {
    type Error = TendonError;
    fn try_from(doc: MatrixDoc) -> Result<Self> {
        let mut a = StructureMatrix::from_rows_named(&doc.matrix, "<input>")?;
        a.name = doc.name;
        a.set_joint_names(doc.joint_names)?;
        a.set_tendon_names(doc.tendon_names)?;
        Ok(a)
    }
}

impl From<StructureMatrix> for MatrixDoc {
    fn from(a: StructureMatrix) -> Self {
        MatrixDoc {
            matrix: a.to_rows(),
            name: a.name,
            joint_names: a.joint_names,
            tendon_names: a.tendon_names,
        }
    }
}

impl StructureMatrix {
    /// Builds from rows (tendons) of equal length; rejects empty, ragged and non-finite input.
    pub fn from_rows(rows: &[Vec<f64>]) -> Result<Self> {
        Self::from_rows_named(rows, "<input>")
    }

    /// As [`from_rows`](Self::from_rows), naming `source_name` in error messages.
    pub fn from_rows_named(rows: &[Vec<f64>], source_name: &str) -> Result<Self> {
        let n = rows.first().map_or(0, Vec::len);
        // the rows up to the first of another length: a non-finite entry before it is named
        // first, as when reading row by row
        let even = rows.iter().position(|r| r.len() != n).unwrap_or(rows.len());
        let a = Self::from_row_major_named(even, n, rows[..even].concat(), source_name)?;
        match rows.get(even) {
            Some(row) => Err(TendonError::Ragged {
                source_name: source_name.into(),
                row: even + 1,
                expected: n,
                found: row.len(),
            }),
            None => Ok(a),
        }
    }

    /// Builds from an nalgebra matrix (m×n), rejecting empty and non-finite input.
    pub fn from_dmatrix(a: &DMatrix<f64>) -> Result<Self> {
        let (m, n) = a.shape();
        Self::from_row_major(m, n, a.transpose().as_slice().to_vec())
    }

    /// Builds from `m · n` row-major entries (row j = tendon j), rejecting an empty shape, a
    /// wrong count and non-finite entries (named by row and column, as [`from_rows`](Self::from_rows)).
    pub fn from_row_major(m: usize, n: usize, data: Vec<f64>) -> Result<Self> {
        Self::from_row_major_named(m, n, data, "<input>")
    }

    /// As [`from_row_major`](Self::from_row_major), naming `source_name` in error messages.
    fn from_row_major_named(m: usize, n: usize, data: Vec<f64>, source_name: &str) -> Result<Self> {
        let empty = |message: &str| TendonError::Empty {
            source_name: source_name.into(),
            message: message.into(),
        };
        if m == 0 {
            return Err(empty("no rows (tendons)"));
        }
        if n == 0 {
            return Err(empty("row 1 has no entries (joints)"));
        }
        if data.len() != m * n {
            return Err(TendonError::Dimension {
                what: format!("entries of a {m} × {n} matrix"),
                expected: m * n,
                found: data.len(),
            });
        }
        if let Some(k) = data.iter().position(|v| !v.is_finite()) {
            return Err(TendonError::NonFinite {
                source_name: source_name.into(),
                row: k / n + 1,
                col: k % n + 1,
                value: format!("{}", data[k]),
            });
        }
        Ok(StructureMatrix {
            m,
            n,
            data,
            name: None,
            joint_names: None,
            tendon_names: None,
        })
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
    pub fn get(&self, j: usize, i: usize) -> f64 {
        self.data[j * self.n + i]
    }

    /// Row `j` (tendon j) as a slice.
    pub fn row(&self, j: usize) -> &[f64] {
        &self.data[j * self.n..(j + 1) * self.n]
    }

    /// The row-major entries (m · n; row j = tendon j).
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// The rows as nested vectors.
    pub fn to_rows(&self) -> Vec<Vec<f64>> {
        (0..self.m).map(|j| self.row(j).to_vec()).collect()
    }

    /// The joint names, or `q1 … qn` when the matrix has none (what every output shows).
    pub fn joint_labels(&self) -> Vec<String> {
        labels(&self.joint_names, "q", self.n)
    }

    /// The tendon names, or `t1 … tm` when the matrix has none.
    pub fn tendon_labels(&self) -> Vec<String> {
        labels(&self.tendon_names, "t", self.m)
    }

    /// The matrix as nalgebra `DMatrix` (m×n).
    pub fn to_dmatrix(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(self.m, self.n, &self.data)
    }

    /// True when every entry is -1, 0 or 1.
    pub fn is_normalized(&self) -> bool {
        self.data.iter().all(|&v| v == 0.0 || v == 1.0 || v == -1.0)
    }

    /// The normalized form, or [`TendonError::NotNormalized`] naming the first entry outside {-1,0,1}.
    pub fn to_normalized(&self) -> Result<NormalizedMatrix> {
        self.to_normalized_named("<input>")
    }

    /// As [`to_normalized`](Self::to_normalized), naming `source_name` in the error.
    pub fn to_normalized_named(&self, source_name: &str) -> Result<NormalizedMatrix> {
        let mut entries = Vec::with_capacity(self.data.len());
        for (k, &v) in self.data.iter().enumerate() {
            let e = if v == 0.0 {
                0
            } else if v == 1.0 {
                1
            } else if v == -1.0 {
                -1
            } else {
                return Err(TendonError::NotNormalized {
                    source_name: source_name.into(),
                    row: k / self.n + 1,
                    col: k % self.n + 1,
                    value: v,
                });
            };
            entries.push(e);
        }
        NormalizedMatrix::new(self.m, self.n, entries)
    }

    /// The sign pattern `sign(A)` as a normalized matrix (the schematic structure of a real `A`).
    pub fn sign_pattern(&self) -> NormalizedMatrix {
        let entries = self
            .data
            .iter()
            .map(|&v| {
                if v > 0.0 {
                    1
                } else if v < 0.0 {
                    -1
                } else {
                    0
                }
            })
            .collect();
        NormalizedMatrix::new(self.m, self.n, entries).expect("shape is valid by construction")
    }

    /// Sets joint names, checking there are n of them.
    pub fn set_joint_names(&mut self, names: Option<Vec<String>>) -> Result<()> {
        check_names(&names, self.n, "joint_names")?;
        self.joint_names = names;
        Ok(())
    }

    /// Sets tendon names, checking there are m of them.
    pub fn set_tendon_names(&mut self, names: Option<Vec<String>>) -> Result<()> {
        check_names(&names, self.m, "tendon_names")?;
        self.tendon_names = names;
        Ok(())
    }
}

fn check_names(names: &Option<Vec<String>>, expected: usize, what: &str) -> Result<()> {
    match names {
        Some(v) if v.len() != expected => Err(TendonError::Dimension {
            what: what.into(),
            expected,
            found: v.len(),
        }),
        _ => Ok(()),
    }
}

impl From<&NormalizedMatrix> for StructureMatrix {
    fn from(a: &NormalizedMatrix) -> Self {
        StructureMatrix {
            m: a.m(),
            n: a.n(),
            data: a.entries().iter().map(|&e| f64::from(e)).collect(),
            name: None,
            joint_names: None,
            tendon_names: None,
        }
    }
}

/// `given`, or `prefix1 … prefixcount`.
fn labels(given: &Option<Vec<String>>, prefix: &str, count: usize) -> Vec<String> {
    given
        .clone()
        .unwrap_or_else(|| (1..=count).map(|k| format!("{prefix}{k}")).collect())
}
