//! Python functions of the number analysis (Ludvig 5.3).

use crate::convert::{py_err, structure_matrix};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Number analysis for `n` joints (Ludvig 5.3): a dict with m_min, m_max (eqs 33, 36),
/// pulleys_min (37), pulleys_min_nondegenerate (39), pulleys_max (40), pulleys_max_nondegenerate (41)
/// and subsets, a list of (m, C(3^n - 1, m)) for m = n+1..2n.
#[pyfunction]
fn number_analysis(py: Python<'_>, n: usize) -> PyResult<Bound<'_, PyDict>> {
    let a = tendon_core::number::analyze(n).map_err(py_err)?;
    let d = PyDict::new(py);
    d.set_item("n", a.n)?;
    d.set_item("m_min", a.m_min)?;
    d.set_item("m_max", a.m_max)?;
    d.set_item("pulleys_min", a.pulleys_min)?;
    d.set_item("pulleys_min_nondegenerate", a.pulleys_min_nondegenerate)?;
    d.set_item("pulleys_max", a.pulleys_max)?;
    d.set_item("pulleys_max_nondegenerate", a.pulleys_max_nondegenerate)?;
    d.set_item("subsets", a.subsets)?;
    Ok(d)
}

/// Pulley counts of structure matrix `a` (m x n, rows = tendons): a dict with per_joint,
/// per_joint_nondegenerate, total, total_nondegenerate, reach (last joint of each tendon or None).
#[pyfunction]
fn pulley_counts<'py>(py: Python<'py>, a: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let c = tendon_core::number::pulley_counts(&structure_matrix(a)?);
    let d = PyDict::new(py);
    d.set_item("per_joint", c.per_joint)?;
    d.set_item("per_joint_nondegenerate", c.per_joint_nondegenerate)?;
    d.set_item("total", c.total)?;
    d.set_item("total_nondegenerate", c.total_nondegenerate)?;
    d.set_item("reach", c.reach)?;
    Ok(d)
}

/// Registers this module's functions on `m`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(number_analysis, m)?)?;
    m.add_function(wrap_pyfunction!(pulley_counts, m)?)?;
    Ok(())
}
