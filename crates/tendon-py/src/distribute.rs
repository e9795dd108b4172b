//! Python functions of the inverse torque task: `distribute`, vectorized over batches of τ, and
//! the allocation-free `RealtimeDistributor` for control loops.

use crate::convert::{matrix_rows, py_err, structure_matrix, to_array1, to_array2, vector};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use tendon_core::inverse::{
    Criterion, Options, RealtimeDistributor, RealtimeError, distribute as core_distribute,
};

/// Tendon forces for joint torques (Ludvig eq 15): ``Aᵀf = τ``, ``f_min ≤ f (≤ f_max)``,
/// minimizing ``criterion`` = "sum" (eq 42), "max" (eq 43) or "norm".
///
/// ``A`` is m×n (rows = tendons). ``tau`` of shape (n,) gives forces of shape (m,); ``tau`` of
/// shape (k, n) gives forces of shape (k, m). Closed forms (eqs 47-50, 52-58) are used where they
/// are exact unless ``solver=True``. Raises ``ValueError`` naming the bound or joint that
/// cannot be met.
#[pyfunction]
#[pyo3(signature = (a, tau, criterion = "sum", f_min = 0.0, f_max = None, solver = false))]
fn distribute<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    criterion: &str,
    f_min: f64,
    f_max: Option<f64>,
    solver: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let a = structure_matrix(a)?;
    let opts = Options {
        criterion: Criterion::parse(criterion).map_err(py_err)?,
        f_min,
        f_max,
        solver_only: solver,
    };
    let np = py.import("numpy")?;
    let arr = np.call_method1("asarray", (tau, "float64"))?;
    let ndim: usize = arr.getattr("ndim")?.extract()?;
    match ndim {
        1 => {
            let t = vector(&arr)?;
            let d = core_distribute(&a, &t, &opts).map_err(py_err)?;
            Ok(to_array1(py, &d.forces).into_any())
        }
        2 => {
            let rows = matrix_rows(&arr)?;
            let forces = py
                .detach(|| {
                    rows.iter()
                        .enumerate()
                        .map(|(k, t)| {
                            core_distribute(&a, t, &opts)
                                .map(|d| d.forces)
                                .map_err(|e| format!("tau[{k}]: {e}"))
                        })
                        .collect::<Result<Vec<_>, String>>()
                })
                .map_err(PyValueError::new_err)?;
            if forces.is_empty() {
                return np.call_method1("zeros", ((0, a.m()),));
            }
            Ok(to_array2(py, &forces)?.into_any())
        }
        _ => Err(PyValueError::new_err("tau must have shape (n,) or (k, n)")),
    }
}

/// Least tendon forces at control rate for an n×(n+1) structure ``A`` with a positive null
/// vector (Ludvig eqs 52-58, factorized once): ``distribute(tau)`` returns ``f`` with
/// ``Aᵀf = τ`` and ``f_min ≤ f``, minimizing the sum, the maximum and (``f_min ≥ 0``) the norm
/// at once; with ``out`` (a float64 array of shape (m,)) it writes into ``out`` and allocates
/// nothing. Raises ``ValueError`` when a tendon would need more than ``f_max``.
#[pyclass(name = "RealtimeDistributor", module = "tendon")]
struct PyRealtimeDistributor {
    inner: RealtimeDistributor,
    f_min: f64,
    f_max: Option<f64>,
    pseudo_torque: f64,
}

#[pymethods]
impl PyRealtimeDistributor {
    #[new]
    #[pyo3(signature = (a, f_min = 0.0, f_max = None))]
    fn new(a: &Bound<'_, PyAny>, f_min: f64, f_max: Option<f64>) -> PyResult<Self> {
        let a = structure_matrix(a)?;
        Ok(PyRealtimeDistributor {
            inner: RealtimeDistributor::new(&a, f_min, f_max).map_err(py_err)?,
            f_min,
            f_max,
            pseudo_torque: f64::NAN,
        })
    }

    /// Forces (N, shape (m,)) for joint torques ``tau`` (N·m, shape (n,)); into ``out`` if given.
    #[pyo3(signature = (tau, out = None))]
    fn distribute<'py>(
        &mut self,
        py: Python<'py>,
        tau: PyReadonlyArray1<'py, f64>,
        out: Option<Bound<'py, PyArray1<f64>>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let out = match out {
            Some(o) => o,
            None => PyArray1::zeros(py, self.inner.m(), false),
        };
        let tau = tau
            .as_slice()
            .map_err(|_| PyValueError::new_err("tau must be a contiguous float64 array"))?;
        let mut view = out.try_readwrite()?;
        let slice = view
            .as_slice_mut()
            .map_err(|_| PyValueError::new_err("out must be a contiguous float64 array"))?;
        match self.inner.distribute(tau, slice) {
            Ok(tp) => self.pseudo_torque = tp,
            Err(RealtimeError::Dimension { expected, found }) => {
                return Err(PyValueError::new_err(format!(
                    "dimension mismatch: expected {expected}, found {found} (tau has n entries, out m)"
                )));
            }
            Err(RealtimeError::UpperBound { tendon, force }) => {
                return Err(PyValueError::new_err(format!(
                    "infeasible: tendon {} needs at least {force} N, above f_max",
                    tendon + 1
                )));
            }
        }
        drop(view);
        Ok(out)
    }

    /// Joints n.
    #[getter]
    fn n(&self) -> usize {
        self.inner.n()
    }

    /// Tendons m = n + 1.
    #[getter]
    fn m(&self) -> usize {
        self.inner.m()
    }

    /// Lower force bound (N).
    #[getter]
    fn f_min(&self) -> f64 {
        self.f_min
    }

    /// Upper force bound (N), None when unbounded.
    #[getter]
    fn f_max(&self) -> Option<f64> {
        self.f_max
    }

    /// The pseudo torque τ_p (eq 58) of the last call (NaN before the first).
    #[getter]
    fn pseudo_torque(&self) -> f64 {
        self.pseudo_torque
    }
}

/// Registers this module's functions on `m`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(distribute, m)?)?;
    m.add_class::<PyRealtimeDistributor>()?;
    Ok(())
}
