//! Python functions of the workspace analysis (tendon_core::workspace): `analyze_poses` (the
//! batch of per-pose structure matrices, in parallel) and `workspace_heatmap` (the binned heat
//! map over two coordinates, drawn by tendon_io::workspace). Conversion only; `tendon.workspace` (Python) builds on them.

use crate::convert::{py_err, to_py, vector};
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use tendon_core::progress::NoProgress;
use tendon_core::workspace::{
    BatchOptions, ForceBounds, Metric, PoseStack, analyze_batch, bin_means, resolve_joint,
};
use tendon_io::workspace::{heatmap_file_name, heatmap_svg};

/// A float64 array of `ndim` dimensions from any numpy array or nested sequence: (shape, data).
fn float_array(
    obj: &Bound<'_, PyAny>,
    ndim: usize,
    what: &str,
) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let np = obj.py().import("numpy")?;
    let arr = np
        .call_method1("asarray", (obj, "float64"))
        .map_err(|e| PyValueError::new_err(format!("{what}: {e}")))?;
    let arr = arr.extract::<PyReadonlyArrayDyn<'_, f64>>()?;
    let shape = arr.shape().to_vec();
    if shape.len() != ndim {
        return Err(PyValueError::new_err(format!(
            "{what} must have {ndim} dimensions, got shape {shape:?}"
        )));
    }
    let data = match arr.as_slice() {
        Ok(contiguous) => contiguous.to_vec(),
        Err(_) => arr.as_array().iter().copied().collect(),
    };
    Ok((shape, data))
}

fn pairs_array<'py>(py: Python<'py>, rows: &[[f64; 2]]) -> Bound<'py, PyAny> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    Array2::from_shape_vec((rows.len(), 2), flat)
        .expect("n × 2")
        .into_pyarray(py)
        .into_any()
}

/// Analyses a stack of structure matrices, one per pose, in parallel (results in input order,
/// the same for every thread count).
///
/// matrices: (P, m, n) float array (rows = tendons). f_min, f_max: (m,) tendon force bounds (N)
/// or None (then no capacity or reachability); f_min alone is refused, f_max alone means
/// f_min = 0. required: (R, n) joint torques (N·m) tested for reachability within the bounds,
/// or None. threads: worker threads (None: all cores).
///
/// Returns a dict of numpy arrays: "feasible" (P,) bool, "rank" (P,) int64, "margin", "ud1",
/// "sigma_min" (P,) float64, "reason" (list of str or None: "too_few_tendons",
/// "one_way_joint", "synergetic", "limited", the kinds of `tendon check`), "blocked" ((P, n, 2)
/// bool: [p, j, 0] when no f >= 0 drives +tau_j at pose p, [p, j, 1] for -tau_j), "capacity" ((P, n, 2) N·m or
/// None: [:, :, 0] the largest +tau_j, [:, :, 1] the largest -tau_j magnitude, every other joint
/// torque zero, f_min <= f <= f_max), "reachable" ((P, R) bool or None) and "summary" (dict:
/// poses, n, m, threads, feasible_fraction, direction_fraction (n, 2), ud1_mean, ud1_min,
/// margin_mean, margin_min, capacity_quantiles {"q05", "q50", "q95": (n, 2)} or None,
/// reachable_fraction (R,) or None). Bad input raises ValueError.
#[pyfunction]
#[pyo3(signature = (matrices, f_min=None, f_max=None, required=None, threads=None))]
fn analyze_poses<'py>(
    py: Python<'py>,
    matrices: &Bound<'py, PyAny>,
    f_min: Option<&Bound<'py, PyAny>>,
    f_max: Option<&Bound<'py, PyAny>>,
    required: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let (shape, data) = float_array(matrices, 3, "matrices (poses x tendons x joints)")?;
    let (p, m, n) = (shape[0], shape[1], shape[2]);
    let stack = PoseStack::new(m, n, data).map_err(py_err)?;
    let bounds = match (f_min, f_max) {
        (None, None) => None,
        (Some(_), None) => {
            return Err(PyValueError::new_err(
                "f_min without f_max: give the upper bounds too (f_max may hold inf)",
            ));
        }
        (lo, Some(hi)) => {
            let hi = vector(hi)?;
            let lo = lo.map(vector).transpose()?.unwrap_or(vec![0.0; hi.len()]);
            Some(ForceBounds::new(lo, hi, m).map_err(py_err)?)
        }
    };
    let required = match required {
        Some(r) => {
            let (shape, data) = float_array(r, 2, "required (torques x joints)")?;
            data.chunks(shape[1].max(1))
                .map(<[f64]>::to_vec)
                .collect::<Vec<_>>()
        }
        None => Vec::new(),
    };
    let r_count = required.len();
    let options = BatchOptions {
        bounds,
        required,
        threads,
    };
    if threads == Some(0) {
        return Err(PyValueError::new_err(
            "threads must be at least 1 (or None)",
        ));
    }
    let report = py
        .detach(|| analyze_batch(&stack, &options, &NoProgress))
        .map_err(py_err)?;
    let poses = &report.poses;
    let out = PyDict::new(py);
    let bools = |f: &dyn Fn(usize) -> bool| -> Vec<bool> { (0..p).map(f).collect() };
    let floats = |f: &dyn Fn(usize) -> f64| -> Vec<f64> { (0..p).map(f).collect() };
    out.set_item(
        "feasible",
        PyArray1::from_vec(py, bools(&|k| poses[k].feasible)),
    )?;
    let ranks: Vec<i64> = poses.iter().map(|r| r.rank as i64).collect();
    out.set_item("rank", PyArray1::from_vec(py, ranks))?;
    out.set_item(
        "margin",
        PyArray1::from_vec(py, floats(&|k| poses[k].margin)),
    )?;
    out.set_item("ud1", PyArray1::from_vec(py, floats(&|k| poses[k].ud1)))?;
    out.set_item(
        "sigma_min",
        PyArray1::from_vec(py, floats(&|k| poses[k].sigma_min)),
    )?;
    // One Python string per kind of reason, made once and shared by the poses.
    let mut kinds: Vec<(&'static str, Bound<'py, PyAny>)> = Vec::new();
    let none = py.None().into_bound(py);
    let reasons: Vec<Bound<'py, PyAny>> = poses
        .iter()
        .map(|r| match r.reason {
            Some(k) => {
                let name = k.as_str();
                match kinds.iter().find(|(x, _)| *x == name) {
                    Some((_, s)) => s.clone(),
                    None => {
                        let s = PyString::intern(py, name).into_any();
                        kinds.push((name, s.clone()));
                        s
                    }
                }
            }
            None => none.clone(),
        })
        .collect();
    out.set_item("reason", PyList::new(py, reasons)?)?;
    // A mask, not P lists: lists are tracked by Python's garbage collector, whose passes over
    // P fresh lists cost more than the analysis of small poses.
    let mut mask = Array3::from_elem((p, n, 2), false);
    for (k, r) in poses.iter().enumerate() {
        for &(j, s) in &r.blocked {
            mask[(k, j, usize::from(s < 0))] = true;
        }
    }
    out.set_item("blocked", mask.into_pyarray(py))?;
    if options.bounds.is_some() {
        let mut flat: Vec<f64> = Vec::with_capacity(p * n * 2);
        for r in poses {
            flat.extend(r.capacity.iter().flatten().flatten());
        }
        let cap = Array3::from_shape_vec((p, n, 2), flat)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        out.set_item("capacity", cap.into_pyarray(py))?;
    } else {
        out.set_item("capacity", py.None())?;
    }
    if r_count > 0 {
        let flat: Vec<bool> = poses
            .iter()
            .flat_map(|r| r.reachable.clone().unwrap_or_default())
            .collect();
        let reach = Array2::from_shape_vec((p, r_count), flat)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        out.set_item("reachable", reach.into_pyarray(py))?;
    } else {
        out.set_item("reachable", py.None())?;
    }
    let s = &report.summary;
    let summary = to_py(py, s)?.cast_into::<PyDict>()?;
    summary.set_item("direction_fraction", pairs_array(py, &s.direction_fraction))?;
    if let Some(q) = &s.capacity_quantiles {
        let d = PyDict::new(py);
        d.set_item("q05", pairs_array(py, &q.q05))?;
        d.set_item("q50", pairs_array(py, &q.q50))?;
        d.set_item("q95", pairs_array(py, &q.q95))?;
        summary.set_item("capacity_quantiles", d)?;
    }
    if let Some(f) = &s.reachable_fraction {
        summary.set_item("reachable_fraction", PyArray1::from_slice(py, f))?;
    }
    out.set_item("summary", summary)?;
    Ok(out)
}

/// SVG text of a heat map over coordinates x and y (column indices of q, (P, k)): the mean of
/// `values` (P,) over the poses in each bin, the other coordinates marginalized, one cell per
/// bin and a colour bar as legend (the project's heat-map writer). bins = (kx, ky); ranges =
/// ((x_lo, x_hi), (y_lo, y_hi)) or None (the coordinates' extent). Non-finite values are left
/// out; empty bins take the colour of the smallest mean. The title defaults to "<metric> over
/// <x_label>, <y_label>". Bad input raises ValueError.
#[pyfunction]
#[pyo3(
    signature = (q, values, x, y, bins=(10, 10), ranges=None, x_label=None, y_label=None, title=None, metric=None),
    // pyo3 shows a tuple default as `...`; the signature of help() and the stubs names it.
    text_signature = "(q, values, x, y, bins=(10, 10), ranges=None, x_label=None, y_label=None, title=None, metric=None)"
)]
#[allow(clippy::too_many_arguments)]
fn workspace_heatmap(
    q: &Bound<'_, PyAny>,
    values: &Bound<'_, PyAny>,
    x: usize,
    y: usize,
    bins: (usize, usize),
    ranges: Option<((f64, f64), (f64, f64))>,
    x_label: Option<String>,
    y_label: Option<String>,
    title: Option<String>,
    metric: Option<String>,
) -> PyResult<String> {
    let (shape, q) = float_array(q, 2, "q (poses x coordinates)")?;
    let (_, values) = float_array(values, 1, "values (one per pose)")?;
    let grid = bin_means(
        &q,
        shape[1],
        &values,
        (x, y),
        bins,
        ranges.map(|(a, b)| [a, b]),
    )
    .map_err(py_err)?;
    let x_label = x_label.unwrap_or_else(|| format!("q[{x}]"));
    let y_label = y_label.unwrap_or_else(|| format!("q[{y}]"));
    let metric = metric.unwrap_or_else(|| "value".into());
    let title = title.unwrap_or_else(|| format!("{metric} over {x_label}, {y_label}"));
    Ok(heatmap_svg(&grid, &title, &x_label, &y_label))
}

/// The file name of a heat map, "heatmap_<metric>_<x>_<y>.svg", as `tendon workspace` names
/// its maps (`metric` "feasible", "margin", "ud1", "capacity+J", "capacity-J"); characters other
/// than ASCII letters, digits and "._+-" become "_".
#[pyfunction]
#[pyo3(name = "_workspace_heatmap_file_name")]
fn workspace_heatmap_file_name(metric: &str, x: &str, y: &str) -> String {
    heatmap_file_name(metric, x, y)
}

/// (kind, joint, side, label, title) of a metric, as `workspace_metric` returns it.
type MetricParts = (&'static str, Option<usize>, Option<usize>, String, String);

/// A heat-map metric by its name (tendon_core::workspace::Metric::parse, the names of
/// `WorkspaceReport.plot` and `tendon workspace --metric`): (kind, joint, side, label, title),
/// kind "feasible", "margin", "ud1" or "capacity" (then joint is its index in `joint_names`
/// and side 0 for +, 1 for -, else both None), label the file-name form ("capacity+pip"), title
/// the legend's ("feasible fraction", "capacity +pip (N·m)"). An unknown name or joint raises
/// ValueError.
#[pyfunction]
#[pyo3(name = "_workspace_metric")]
fn workspace_metric(metric: &str, joint_names: Vec<String>) -> PyResult<MetricParts> {
    let m = Metric::parse(metric, Some(&joint_names), joint_names.len()).map_err(py_err)?;
    let (kind, joint, side) = match m {
        Metric::Feasible => ("feasible", None, None),
        Metric::Margin => ("margin", None, None),
        Metric::Ud1 => ("ud1", None, None),
        Metric::Capacity { joint, sign } => ("capacity", Some(joint), Some(usize::from(sign < 0))),
    };
    Ok((
        kind,
        joint,
        side,
        m.label(Some(&joint_names)),
        m.title(Some(&joint_names)),
    ))
}

/// The index of a joint named `name` in `joint_names`, or of the 0-based index `name` spells
/// (tendon_core::workspace::resolve_joint). Otherwise ValueError naming the joints.
#[pyfunction]
#[pyo3(name = "_workspace_joint")]
fn workspace_joint(name: &str, joint_names: Vec<String>) -> PyResult<usize> {
    resolve_joint(name, Some(&joint_names), joint_names.len()).map_err(py_err)
}

/// Writes `text` to `path` whole or not at all (tendon_io::atomic::write_atomic: a temporary
/// file beside it, synced and renamed). Failure raises ValueError naming the path.
#[pyfunction]
#[pyo3(name = "_write_text_atomic")]
fn write_text_atomic(path: std::path::PathBuf, text: &str) -> PyResult<()> {
    tendon_io::atomic::write_atomic(&path, text.as_bytes()).map_err(py_err)
}

/// Checks before long work that `path` can be written later: as a file (`directory` False) or
/// made and filled as a directory (True); tendon_io::atomic::check_writable. ValueError names
/// the path and the problem.
#[pyfunction]
#[pyo3(name = "_check_writable", signature = (path, directory=false))]
fn check_writable(path: std::path::PathBuf, directory: bool) -> PyResult<()> {
    tendon_io::atomic::check_writable(&path, directory).map_err(py_err)
}

/// Registers this module's functions on `m`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(analyze_poses, m)?)?;
    m.add_function(wrap_pyfunction!(workspace_heatmap, m)?)?;
    m.add_function(wrap_pyfunction!(workspace_heatmap_file_name, m)?)?;
    m.add_function(wrap_pyfunction!(workspace_metric, m)?)?;
    m.add_function(wrap_pyfunction!(workspace_joint, m)?)?;
    m.add_function(wrap_pyfunction!(write_text_atomic, m)?)?;
    m.add_function(wrap_pyfunction!(check_writable, m)?)?;
    Ok(())
}
