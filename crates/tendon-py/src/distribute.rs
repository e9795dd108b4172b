//! Python functions of the inverse torque task: `distribute`, vectorized over batches of τ.

use crate::convert::{matrix_rows, py_err, structure_matrix, to_array1, to_array2, vector};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use tendon_core::inverse::{Criterion, Options, distribute as core_distribute};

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

/// Registers this module's functions on `m`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(distribute, m)?)?;
    Ok(())
}
