//! Conversions between Python values (numpy arrays, nested lists) and core types, and the error
//! mapping: every `TendonError` becomes `ValueError` with the same message as the CLI's.

use numpy::{PyArray1, PyArray2, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use tendon_core::{StructureMatrix, TendonError};

/// `TendonError` → `ValueError` with the library's message.
pub fn py_err(e: TendonError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// Reads a 2-D matrix from a numpy array (any numeric dtype) or nested sequences of numbers.
pub fn matrix_rows(obj: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<f64>>> {
    if let Ok(arr) = obj.extract::<PyReadonlyArrayDyn<'_, f64>>() {
        return array_rows(&arr);
    }
    if let Ok(np) = obj.py().import("numpy")
        && obj.is_instance(&np.getattr("ndarray")?)?
    {
        let as_f64 = np.call_method1("asarray", (obj, "float64"))?;
        let arr = as_f64.extract::<PyReadonlyArrayDyn<'_, f64>>()?;
        return array_rows(&arr);
    }
    obj.extract::<Vec<Vec<f64>>>().map_err(|_| {
        PyValueError::new_err("expected a 2-D numpy array or a list of rows of numbers")
    })
}

fn array_rows(arr: &PyReadonlyArrayDyn<'_, f64>) -> PyResult<Vec<Vec<f64>>> {
    let shape = arr.shape();
    if shape.len() != 2 {
        return Err(PyValueError::new_err(format!(
            "expected a 2-D array (tendons x joints), got {} dimensions",
            shape.len()
        )));
    }
    let view = arr.as_array();
    Ok((0..shape[0])
        .map(|j| (0..shape[1]).map(|i| view[[j, i]]).collect())
        .collect())
}

/// Reads a structure matrix (m×n) from a numpy array or nested list, validated like the CLI's input.
pub fn structure_matrix(obj: &Bound<'_, PyAny>) -> PyResult<StructureMatrix> {
    let rows = matrix_rows(obj)?;
    StructureMatrix::from_rows(&rows).map_err(py_err)
}

/// Reads a 1-D float vector from a numpy array or a sequence.
pub fn vector(obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(arr) = obj.extract::<PyReadonlyArrayDyn<'_, f64>>()
        && arr.shape().len() == 1
    {
        return Ok(arr.as_array().iter().copied().collect());
    }
    obj.extract::<Vec<f64>>()
        .map_err(|_| PyValueError::new_err("expected a 1-D array or a sequence of numbers"))
}

/// A row-major m×n buffer as a 2-D numpy float array.
pub fn to_array2<'py>(py: Python<'py>, rows: &[Vec<f64>]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray2::from_vec2(py, rows).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// A slice as a 1-D numpy float array.
pub fn to_array1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}
