//! Python functions of the feasibility capability (Ludvig 5.1): `check` and `is_feasible`.

use crate::convert::{py_err, structure_matrix, to_array1, to_py};
use numpy::PyArray1;
use pyo3::prelude::*;
use tendon_core::feasibility::{self, FeasibilityReport};

/// Feasibility report of a structure matrix (attributes named like the JSON keys of
/// `tendon check --json`): n, m, feasible, rank, margin, null_vector (numpy array or None),
/// passive_tendons and active_tendons (0-based numpy int arrays), reason (dict or None),
/// certificate (numpy array c with A c >= 0, or None), warnings (list of str), normalized, method.
#[pyclass(frozen, name = "FeasibilityReport", module = "tendon")]
pub struct PyFeasibilityReport {
    report: FeasibilityReport,
}

fn indices<'py>(py: Python<'py>, v: &[usize]) -> Bound<'py, PyArray1<i64>> {
    let v: Vec<i64> = v.iter().map(|&x| x as i64).collect();
    PyArray1::from_vec(py, v)
}

#[pymethods]
impl PyFeasibilityReport {
    /// Joints.
    #[getter]
    fn n(&self) -> usize {
        self.report.n
    }
    /// Tendons.
    #[getter]
    fn m(&self) -> usize {
        self.report.m
    }
    /// Every joint torque is producible with tendon forces f >= 0 (Ludvig Def. 1).
    #[getter]
    fn feasible(&self) -> bool {
        self.report.feasible
    }
    /// rank A.
    #[getter]
    fn rank(&self) -> usize {
        self.report.rank
    }
    /// Lemma 3 margin: max t with A^T h = 0, t <= h, |h|_inf <= 1 (0 when rank A < n).
    #[getter]
    fn margin(&self) -> f64 {
        self.report.margin
    }
    /// Strictly positive h with A^T h = 0 (max entry 1) when feasible, else None.
    #[getter]
    fn null_vector<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.report.null_vector.as_deref().map(|h| to_array1(py, h))
    }
    /// 0-based tendons that can be removed with the structure staying feasible.
    #[getter]
    fn passive_tendons<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        indices(py, &self.report.passive_tendons)
    }
    /// 0-based tendons that are not passive.
    #[getter]
    fn active_tendons<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        indices(py, &self.report.active_tendons)
    }
    /// None when feasible, else a dict {"kind": ..., ..., "message": ...} as in the JSON.
    #[getter]
    fn reason<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.report
            .reason
            .as_ref()
            .map(|r| to_py(py, r))
            .transpose()
    }
    /// c != 0 with A c >= 0 when infeasible (no torque with c . tau < 0 is producible), else None.
    #[getter]
    fn certificate<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.report.certificate.as_deref().map(|c| to_array1(py, c))
    }
    /// Zero rows and parallel rows, as sentences.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.report.warnings.iter().map(|w| w.to_string()).collect()
    }
    /// True when every entry is -1, 0 or 1.
    #[getter]
    fn normalized(&self) -> bool {
        self.report.normalized
    }
    /// "exact_table", "exact_general" or "lp".
    #[getter]
    fn method(&self, py: Python<'_>) -> PyResult<String> {
        to_py(py, &self.report.method)?.extract()
    }
    /// The report as the JSON text of `tendon check --json`.
    fn to_json(&self) -> String {
        serde_json::to_string(&self.report).expect("reports serialize")
    }
    fn __repr__(&self) -> String {
        format!(
            "FeasibilityReport(n={}, m={}, feasible={}, rank={}, margin={:.6})",
            self.report.n,
            self.report.m,
            if self.report.feasible {
                "True"
            } else {
                "False"
            },
            self.report.rank,
            self.report.margin
        )
    }
}

/// Feasibility report of structure matrix `a` (m x n numpy array or nested list, rows =
/// tendons): exact for normalized matrices, LP (Lemma 3) for real entries.
/// Bad input raises ValueError.
#[pyfunction]
fn check(py: Python<'_>, a: &Bound<'_, PyAny>) -> PyResult<PyFeasibilityReport> {
    let s = structure_matrix(a)?;
    let report = py.detach(|| feasibility::check(&s)).map_err(py_err)?;
    Ok(PyFeasibilityReport { report })
}

/// Whether structure matrix `a` is feasible: exact when normalized, LP otherwise.
#[pyfunction]
fn is_feasible(py: Python<'_>, a: &Bound<'_, PyAny>) -> PyResult<bool> {
    let s = structure_matrix(a)?;
    py.detach(|| feasibility::is_feasible(&s)).map_err(py_err)
}

/// Registers this module's functions and classes on `m`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyFeasibilityReport>()?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(is_feasible, m)?)?;
    Ok(())
}
