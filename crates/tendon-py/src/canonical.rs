//! Python functions of the canonical-form capability (Ludvig Algorithm 3):
//! `tendon.canonical(A)` and `tendon.is_isomorphic(A, B)`.

use crate::convert::{py_err, structure_matrix};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use tendon_core::NormalizedMatrix;
use tendon_core::canonical;

/// Reads a normalized matrix (entries in {-1, 0, 1}) from a numpy array or nested list.
pub fn normalized(obj: &Bound<'_, PyAny>) -> PyResult<NormalizedMatrix> {
    structure_matrix(obj)?.to_normalized().map_err(py_err)
}

/// A normalized matrix as a 2-D numpy int64 array (rows = tendons).
pub fn int_array<'py>(
    py: Python<'py>,
    a: &NormalizedMatrix,
) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let rows: Vec<Vec<i64>> = a
        .to_rows()
        .iter()
        .map(|r| r.iter().map(|&e| i64::from(e)).collect())
        .collect();
    PyArray2::from_vec2(py, &rows).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The canonical form of a normalized structure matrix and the group element reaching it.
///
/// `canonical` (int array m×n), `codes` (list of base-3 strings, one per joint), `permutation`
/// (int array: canonical row p is input row permutation[p]) and `flips` (int array of +1/-1 per
/// joint: canonical = input[permutation] * flips).
#[pyclass(name = "Canonical", module = "tendon", frozen)]
pub struct PyCanonical {
    /// The canonical matrix.
    #[pyo3(get)]
    canonical: Py<PyArray2<i64>>,
    /// Base-3 row codes of C = A^T.
    #[pyo3(get)]
    codes: Vec<String>,
    /// Tendon permutation (0-based).
    #[pyo3(get)]
    permutation: Py<PyArray1<i64>>,
    /// Joint flips (+1/-1).
    #[pyo3(get)]
    flips: Py<PyArray1<i64>>,
}

#[pymethods]
impl PyCanonical {
    fn __repr__(&self) -> String {
        format!("Canonical(codes={:?})", self.codes)
    }
}

/// canonical(A) -> Canonical
///
/// The canonical form (Ludvig Algorithm 3) of a normalized structure matrix A (m x n, rows =
/// tendons, entries in {-1, 0, 1}; numpy array or nested list): the isomorphic matrix (tendons
/// permuted, joint columns negated) whose code rows of C = A^T (0 -> 0, -1 -> 1, +1 -> 2) are
/// lexicographically largest. Raises ValueError on bad input.
#[pyfunction(name = "canonical")]
fn py_canonical(py: Python<'_>, a: &Bound<'_, PyAny>) -> PyResult<PyCanonical> {
    let a = normalized(a)?;
    let c = canonical::canonical(&a).map_err(py_err)?;
    let perm: Vec<i64> = c.permutation.iter().map(|&j| j as i64).collect();
    let flips: Vec<i64> = c.flips.iter().map(|&f| i64::from(f)).collect();
    Ok(PyCanonical {
        canonical: int_array(py, &c.canonical)?.unbind(),
        codes: c.codes,
        permutation: PyArray1::from_vec(py, perm).unbind(),
        flips: PyArray1::from_vec(py, flips).unbind(),
    })
}

/// is_isomorphic(A, B) -> bool
///
/// True when the normalized matrices A and B are isomorphic: equal after permuting tendons and
/// negating joint columns (Ludvig Lemmas 6-7). Matrices of different shapes are not.
#[pyfunction]
fn is_isomorphic(a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>) -> PyResult<bool> {
    canonical::is_isomorphic(&normalized(a)?, &normalized(b)?).map_err(py_err)
}

/// Registers this module's functions on `m`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCanonical>()?;
    m.add_function(wrap_pyfunction!(py_canonical, m)?)?;
    m.add_function(wrap_pyfunction!(is_isomorphic, m)?)?;
    Ok(())
}
