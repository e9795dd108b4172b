//! Python functions of the `enumerate` capability (filled in by its issue).

use pyo3::prelude::*;

/// Registers this module's functions on `m`.
pub fn register(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}
