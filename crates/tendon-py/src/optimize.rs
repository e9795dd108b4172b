//! Python bindings of the tension optimizer (Gabiccini, Branchetti & Bicchi 2011, section IV) and
//! the force-distribution model (sections II-III): `TensionOptimizer`, `optimize_problem`,
//! `analyze_model`. Layouts, contacts, tendons and models are plain dicts with the keys of the
//! JSON problem files (see `tendon optimize --help`).

use crate::convert::{matrix_rows, py_err, to_array1, to_array2, vector};
use nalgebra::DMatrix;
use numpy::{PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use tendon_core::model::Model;
use tendon_core::tension::problem::parse_problem;
use tendon_core::tension::{
    ContactSpec, ProblemLayout, Settings, TendonSpec, TensionOptimizer as Core, TensionSolution,
    Weights,
};

/// A Python object (dict, list, number) → a serde value via `json.dumps`.
fn from_py<T: serde::de::DeserializeOwned>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<T> {
    let text: String = obj
        .py()
        .import("json")?
        .call_method1("dumps", (obj,))?
        .extract()?;
    serde_json::from_str(&text).map_err(|e| PyValueError::new_err(format!("{what}: {e}")))
}

fn basis_matrix(obj: &Bound<'_, PyAny>) -> PyResult<DMatrix<f64>> {
    let rows = matrix_rows(obj)?;
    let e = rows.first().map_or(0, |r| r.len());
    if rows.iter().any(|r| r.len() != e) {
        return Err(PyValueError::new_err("basis rows have different lengths"));
    }
    Ok(DMatrix::from_fn(rows.len(), e, |i, j| rows[i][j]))
}

fn solution_dict<'py>(py: Python<'py>, sol: &TensionSolution) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("status", sol.status.name())?;
    d.set_item("y", to_array1(py, &sol.y))?;
    d.set_item("solution", to_array1(py, &sol.fbar))?;
    d.set_item("cost", sol.cost)?;
    d.set_item("iterations", sol.iterations)?;
    d.set_item("refinements", sol.refinements)?;
    d.set_item("max_sigma", sol.max_sigma)?;
    d.set_item("tensions", to_array1(py, &sol.tensions))?;
    d.set_item("tau", to_array1(py, &sol.tau))?;
    d.set_item("sigma", to_array1(py, &sol.sigma))?;
    let v = PyList::empty(py);
    for x in &sol.violations {
        let e = PyDict::new(py);
        e.set_item("constraint", x.constraint)?;
        e.set_item("kind", x.which.kind.name())?;
        e.set_item("item", x.which.item)?;
        e.set_item("sigma", x.sigma)?;
        v.append(e)?;
    }
    d.set_item("violations", v)?;
    Ok(d)
}

/// The dynamic tension optimizer (weighted barrier (28)-(30), damped Newton (32)).
///
/// Built once for the dimensions ``dim`` = s + r (length of f̄ = [f; t]) and ``free`` = e
/// (columns of E), with ``contacts`` and ``tendons`` as lists of dicts with the keys of the
/// problem files (contact: index, mu, f_min, f_max, torsion, weights; tendon: index, t_min,
/// t_max, weights), margin ``kappa`` (N), optional default ``weights`` dict, ``gamma`` (Γ rows)
/// and ``settings`` dict (max_iterations, tolerance, smoothing, armijo, regularization,
/// warm_start_mode, max_step).
///
/// ``smoothing`` (default 0.1): the Newton steps minimize a cost in which ‖f‖ and |m| are
/// smoothed to √(‖f‖² + ε²), √(m² + ε²) with ε = smoothing·κ; a smoothed constraint exceeds the
/// exact one by at most ε (the friction cone by α·ε + β·ε), so lower it for a large torsion
/// coefficient β. It only steers the steps: ``status``, ``max_sigma`` and ``violations`` are taken
/// on the exact constraints of Tables I/II at the returned point.
///
/// ``refinements`` (default 6): when the minimizer violates an exact constraint, up to that many
/// rounds divide κ and ε by 4 and minimize again from the point reached (0: the paper's single
/// minimization, a fixed cost per step); the result's ``refinements`` says how many ran.
#[pyclass(name = "TensionOptimizer", module = "tendon")]
pub struct PyTensionOptimizer {
    inner: Core,
}

#[pymethods]
impl PyTensionOptimizer {
    #[new]
    #[pyo3(signature = (dim, free, kappa, contacts=None, tendons=None, weights=None, gamma=None, settings=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        dim: usize,
        free: usize,
        kappa: f64,
        contacts: Option<&Bound<'_, PyAny>>,
        tendons: Option<&Bound<'_, PyAny>>,
        weights: Option<&Bound<'_, PyAny>>,
        gamma: Option<&Bound<'_, PyAny>>,
        settings: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let contacts: Vec<ContactSpec> = match contacts {
            Some(c) => from_py(c, "contacts")?,
            None => Vec::new(),
        };
        let tendons: Vec<TendonSpec> = match tendons {
            Some(t) => from_py(t, "tendons")?,
            None => Vec::new(),
        };
        let mut layout = ProblemLayout::new(dim, free, kappa, contacts, tendons);
        if let Some(w) = weights {
            layout.weights = from_py::<Weights>(w, "weights")?;
        }
        if let Some(g) = gamma {
            layout.gamma = Some(matrix_rows(g)?);
        }
        let settings = match settings {
            Some(s) => from_py::<Settings>(s, "settings")?,
            None => Settings::default(),
        };
        Ok(PyTensionOptimizer {
            inner: Core::new(&layout, settings).map_err(py_err)?,
        })
    }

    /// Minimizes the cost for f̄ = particular + basis @ y. ``particular``: (s + r,) array;
    /// ``basis``: (s + r, e) array. With ``warm_start`` the iteration starts from the previous
    /// solution. Returns a dict: status, y, solution (f̄), cost, iterations, max_sigma, tensions,
    /// tau (Γ t), sigma (every constraint value), violations (list of dicts).
    #[pyo3(signature = (particular, basis, warm_start=false))]
    fn solve<'py>(
        &mut self,
        py: Python<'py>,
        particular: &Bound<'py, PyAny>,
        basis: &Bound<'py, PyAny>,
        warm_start: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let p = vector(particular)?;
        let e = basis_matrix(basis)?;
        let sol = self
            .inner
            .solve(&p, e.as_view(), warm_start)
            .map_err(py_err)?;
        solution_dict(py, sol)
    }

    /// Solves a batch: ``particulars`` is (k, s + r) (one particular solution per row, e.g.
    /// wrenches mapped by the right inverse), ``basis`` is (s + r, e) shared or (k, s + r, e) one
    /// per row. Each solve is warm-started from the previous one when ``warm_start``. Returns a
    /// dict of stacked arrays: status (list), y (k, e), solution (k, s + r), cost, iterations,
    /// max_sigma (k,), tensions (k, r), tau (k, q).
    #[pyo3(signature = (particulars, basis, warm_start=true))]
    fn solve_batch<'py>(
        &mut self,
        py: Python<'py>,
        particulars: &Bound<'py, PyAny>,
        basis: &Bound<'py, PyAny>,
        warm_start: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let ps = matrix_rows(particulars)?;
        self.batch(py, ps, basis, warm_start)
    }

    /// Solves a batch of wrenches: ``wrenches`` is (k, 6n), each mapped to its particular
    /// solution by ``right_inverse`` (Ḡ_K̄^R of (21), (s + r, 6n), e.g. from ``analyze_model``);
    /// otherwise as ``solve_batch``.
    #[pyo3(signature = (wrenches, right_inverse, basis, warm_start=true))]
    fn solve_wrenches<'py>(
        &mut self,
        py: Python<'py>,
        wrenches: &Bound<'py, PyAny>,
        right_inverse: &Bound<'py, PyAny>,
        basis: &Bound<'py, PyAny>,
        warm_start: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let ws = matrix_rows(wrenches)?;
        let r = basis_matrix(right_inverse)?;
        let mut ps = Vec::with_capacity(ws.len());
        for (k, w) in ws.iter().enumerate() {
            if w.len() != r.ncols() {
                return Err(PyValueError::new_err(format!(
                    "wrench {} has {} entries but right_inverse has {} columns",
                    k + 1,
                    w.len(),
                    r.ncols()
                )));
            }
            ps.push(
                (0..r.nrows())
                    .map(|i| (0..r.ncols()).map(|j| r[(i, j)] * w[j]).sum())
                    .collect(),
            );
        }
        self.batch(py, ps, basis, warm_start)
    }

    /// Forgets the previous solution (the next warm start is cold).
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// Every constraint as (kind, item) in the order of ``sigma``.
    #[getter]
    fn constraints(&self) -> Vec<(String, usize)> {
        self.inner
            .constraints()
            .iter()
            .map(|c| (c.kind.name().to_string(), c.item))
            .collect()
    }

    /// (dim, free) = (s + r, e).
    #[getter]
    fn shape(&self) -> (usize, usize) {
        (self.inner.layout().dim, self.inner.layout().free)
    }
}

impl PyTensionOptimizer {
    fn batch<'py>(
        &mut self,
        py: Python<'py>,
        ps: Vec<Vec<f64>>,
        basis: &Bound<'py, PyAny>,
        warm_start: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (n, e) = (self.inner.layout().dim, self.inner.layout().free);
        let bases: Vec<DMatrix<f64>> = match basis.extract::<PyReadonlyArrayDyn<'py, f64>>() {
            Ok(arr) if arr.shape().len() == 3 => {
                let view = arr.as_array();
                let s = arr.shape();
                if s[0] != ps.len() {
                    return Err(PyValueError::new_err(format!(
                        "basis has {} matrices for {} particular solutions",
                        s[0],
                        ps.len()
                    )));
                }
                (0..s[0])
                    .map(|k| DMatrix::from_fn(s[1], s[2], |i, j| view[[k, i, j]]))
                    .collect()
            }
            _ => vec![basis_matrix(basis)?],
        };
        let k = ps.len();
        let mut out: [Vec<Vec<f64>>; 5] = Default::default();
        let (mut cost, mut iters, mut maxs, mut status) = (vec![], vec![], vec![], vec![]);
        for (idx, p) in ps.iter().enumerate() {
            let b = &bases[if bases.len() == 1 { 0 } else { idx }];
            let sol = self
                .inner
                .solve(p, b.as_view(), warm_start && idx > 0)
                .map_err(py_err)?;
            out[0].push(sol.y.clone());
            out[1].push(sol.fbar.clone());
            out[2].push(sol.tensions.clone());
            out[3].push(sol.tau.clone());
            cost.push(sol.cost);
            iters.push(sol.iterations as f64);
            maxs.push(sol.max_sigma);
            status.push(sol.status.name());
        }
        let d = PyDict::new(py);
        let widths = [
            e,
            n,
            self.inner.layout().tendons.len(),
            self.inner.layout().motors(),
        ];
        for (key, (rows, w)) in ["y", "solution", "tensions", "tau"]
            .into_iter()
            .zip(out.iter().zip(widths))
        {
            if k == 0 || w == 0 {
                let np = py.import("numpy")?;
                d.set_item(key, np.call_method1("zeros", ((k, w),))?)?;
            } else {
                d.set_item(key, to_array2(py, rows)?)?;
            }
        }
        d.set_item("status", status)?;
        d.set_item("cost", to_array1(py, &cost))?;
        let np = py.import("numpy")?;
        d.set_item(
            "iterations",
            np.call_method1("asarray", (to_array1(py, &iters), "int64"))?,
        )?;
        d.set_item("max_sigma", to_array1(py, &maxs))?;
        Ok(d)
    }
}

/// Solves a problem file given as a dict (or JSON text), in reduced or model form; with
/// ``margin`` also the clarabel max-margin SOCP. Returns the report as a dict (status, y,
/// solution, cost, iterations, max_sigma, tensions, tau, violations, residual, margin).
#[pyfunction]
#[pyo3(signature = (problem, margin=false))]
fn optimize_problem<'py>(
    py: Python<'py>,
    problem: &Bound<'py, PyAny>,
    margin: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let text: String = match problem.extract::<String>() {
        Ok(s) => s,
        Err(_) => py
            .import("json")?
            .call_method1("dumps", (problem,))?
            .extract()?,
    };
    let report = parse_problem(&text, "<problem>")
        .and_then(|p| p.solve(margin))
        .map_err(py_err)?;
    let d = to_py(py, &report)?;
    let np = py.import("numpy")?;
    for key in ["y", "solution", "tensions", "tau"] {
        let v = d.get_item(key)?;
        d.set_item(key, np.call_method1("asarray", (v, "float64"))?)?;
    }
    Ok(d)
}

/// Force distribution of a model (dict with bodies, tendons, connections, motors) at the
/// configuration θ (6 per body, default 0): gbar (Ḡ, 6n × (s + r)), kbar (diagonal of K̄),
/// stiffness_map (M of (19)), right_inverse (Ḡ_K̄^R of (21)), basis (E of (23)), internal
/// (N(Ḡ)), rank, and the optimizer layout pieces contacts / tendons / gamma.
#[pyfunction]
#[pyo3(signature = (model, configuration=None))]
fn analyze_model<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyAny>,
    configuration: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let model: Model = from_py(model, "model")?;
    let theta = match configuration {
        Some(c) => vector(c)?,
        None => vec![0.0; 6 * model.num_bodies()],
    };
    let dist = model.analyze(&theta).map_err(py_err)?;
    let mat = |m: &DMatrix<f64>| -> PyResult<Bound<'py, PyAny>> {
        let np = py.import("numpy")?;
        let flat: Vec<f64> = m.transpose().iter().copied().collect();
        np.call_method1("reshape", (to_array1(py, &flat), (m.nrows(), m.ncols())))
    };
    let d = PyDict::new(py);
    d.set_item("gbar", mat(&dist.gbar)?)?;
    d.set_item("kbar", to_array1(py, dist.kbar.as_slice()))?;
    d.set_item("stiffness_map", mat(&dist.stiffness_map)?)?;
    d.set_item("right_inverse", mat(&dist.right_inverse)?)?;
    d.set_item("basis", mat(&dist.basis)?)?;
    d.set_item("internal", mat(&dist.internal)?)?;
    d.set_item("rank", dist.rank)?;
    let layout = model.layout(1.0, dist.basis.ncols());
    d.set_item("contacts", to_py(py, &layout.contacts)?)?;
    d.set_item("tendons", to_py(py, &layout.tendons)?)?;
    d.set_item("gamma", to_py(py, &layout.gamma)?)?;
    Ok(d)
}

/// A serde value → Python objects via `json.loads`.
fn to_py<'py, T: serde::Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Registers this module's functions on `m`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTensionOptimizer>()?;
    m.add_function(wrap_pyfunction!(optimize_problem, m)?)?;
    m.add_function(wrap_pyfunction!(analyze_model, m)?)?;
    Ok(())
}
