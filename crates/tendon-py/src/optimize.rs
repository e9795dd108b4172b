//! Python bindings of the tension optimizer (Gabiccini, Branchetti & Bicchi 2011, section IV) and
//! the force-distribution model (sections II-III): `TensionOptimizer`, `optimize_problem`,
//! `analyze_model`. Layouts, contacts, tendons and models are plain dicts with the keys of the
//! JSON problem files (see `tendon optimize --help`).

use crate::convert::{from_py, matrix_rows, py_err, stack, to_array1, to_dict, to_py, vector};
use nalgebra::DMatrix;
use numpy::{PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use tendon_core::model::Model;
use tendon_core::tension::problem::{Problem, parse_problem};
use tendon_core::tension::{
    Bases, ContactSpec, ProblemLayout, Settings, TendonSpec, TensionOptimizer as Core,
    TensionSolution, Weights,
};

/// The keys of a [`TensionSolution`] (and of a problem report) that are numpy arrays in Python.
const SOLUTION_ARRAYS: [&str; 5] = ["y", "solution", "tensions", "tau", "sigma"];

fn basis_matrix(obj: &Bound<'_, PyAny>) -> PyResult<DMatrix<f64>> {
    let rows = matrix_rows(obj)?;
    let e = rows.first().map_or(0, |r| r.len());
    if rows.iter().any(|r| r.len() != e) {
        return Err(PyValueError::new_err("basis rows have different lengths"));
    }
    Ok(DMatrix::from_fn(rows.len(), e, |i, j| rows[i][j]))
}

/// The basis argument of a batch: one (s + r, e) matrix shared by every solve, or a
/// (k, s + r, e) array of one per solve.
fn batch_bases(basis: &Bound<'_, PyAny>, solves: usize) -> PyResult<Vec<DMatrix<f64>>> {
    match basis.extract::<PyReadonlyArrayDyn<'_, f64>>() {
        Ok(arr) if arr.shape().len() == 3 => {
            let view = arr.as_array();
            let s = arr.shape();
            if s[0] != solves {
                return Err(PyValueError::new_err(format!(
                    "basis has {} matrices for {solves} particular solutions",
                    s[0]
                )));
            }
            Ok((0..s[0])
                .map(|k| DMatrix::from_fn(s[1], s[2], |i, j| view[[k, i, j]]))
                .collect())
        }
        _ => Ok(vec![basis_matrix(basis)?]),
    }
}

/// A solution as the dict of `tendon optimize --json` (status, y, solution, cost, iterations,
/// hessians, max_sigma, tensions, tau, sigma, violations), vectors as numpy arrays.
fn solution_dict<'py>(py: Python<'py>, sol: &TensionSolution) -> PyResult<Bound<'py, PyDict>> {
    to_dict(py, sol, &SOLUTION_ARRAYS)
}

/// The dynamic tension optimizer (weighted barrier (28)-(30), damped Newton (32)).
///
/// Built once for the dimensions ``dim`` = s + r (length of f̄ = [f; t]) and ``free`` = e
/// (columns of E), with ``contacts`` and ``tendons`` as lists of dicts with the keys of the
/// problem files (contact: index, mu, f_min, f_max, torsion, weights; tendon: index, t_min,
/// t_max, weights), margin ``kappa`` (N), optional default ``weights`` dict, ``gamma`` (Γ rows)
/// and ``settings`` dict (max_iterations, tolerance, smoothing, armijo, regularization,
/// warm_start_mode, max_step, refinements).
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
    /// solution. Returns the solution as the dict of `tendon optimize --json`: status, y,
    /// solution (f̄), cost, iterations, hessians, max_sigma, tensions, tau (Γ t), sigma (every
    /// constraint value), violations (list of dicts); the vectors as numpy arrays.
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
    /// per row. Each solve is warm-started from the previous one when ``warm_start`` (the batch
    /// loop of tendon-core, run with the GIL released). Returns a dict of stacked arrays: status
    /// (list), y (k, e), solution (k, s + r), tensions (k, r), tau (k, q), sigma (k,
    /// constraints), cost, max_sigma, iterations, hessians (k,) and violations (a list per solve).
    #[pyo3(signature = (particulars, basis, warm_start=true))]
    fn solve_batch<'py>(
        &mut self,
        py: Python<'py>,
        particulars: &Bound<'py, PyAny>,
        basis: &Bound<'py, PyAny>,
        warm_start: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let ps = matrix_rows(particulars)?;
        let es = batch_bases(basis, ps.len())?;
        let inner = &mut self.inner;
        let sols = py
            .detach(|| inner.solve_batch(&ps, bases(&es), warm_start))
            .map_err(py_err)?;
        self.stacked(py, &sols)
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
        let es = batch_bases(basis, ws.len())?;
        let inner = &mut self.inner;
        let sols = py
            .detach(|| inner.solve_wrenches(&ws, r.as_view(), bases(&es), warm_start))
            .map_err(py_err)?;
        self.stacked(py, &sols)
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

/// The core's view of the bases of a batch (one shared, or one per solve).
fn bases(es: &[DMatrix<f64>]) -> Bases<'_> {
    if es.len() == 1 {
        Bases::Shared(es[0].as_view())
    } else {
        Bases::Each(es)
    }
}

impl PyTensionOptimizer {
    /// The solutions of a batch stacked: status (list), y (k, e), solution (k, s + r), tensions
    /// (k, r), tau (k, q), sigma (k, constraints), cost, max_sigma (k,), iterations, hessians,
    /// refinements (k,, int64) and violations (a list per solve).
    fn stacked<'py>(
        &self,
        py: Python<'py>,
        sols: &[TensionSolution],
    ) -> PyResult<Bound<'py, PyDict>> {
        let layout = self.inner.layout();
        let d = PyDict::new(py);
        let rows = |f: fn(&TensionSolution) -> &[f64], w: usize| stack(py, sols.iter().map(f), w);
        d.set_item("y", rows(|s| &s.y, layout.free)?)?;
        d.set_item("solution", rows(|s| &s.fbar, layout.dim)?)?;
        d.set_item("tensions", rows(|s| &s.tensions, layout.tendons.len())?)?;
        d.set_item("tau", rows(|s| &s.tau, layout.motors())?)?;
        d.set_item("sigma", rows(|s| &s.sigma, self.inner.constraints().len())?)?;
        let status: Vec<&str> = sols.iter().map(|s| s.status.name()).collect();
        d.set_item("status", status)?;
        let col =
            |f: fn(&TensionSolution) -> f64| to_array1(py, &sols.iter().map(f).collect::<Vec<_>>());
        d.set_item("cost", col(|s| s.cost))?;
        d.set_item("max_sigma", col(|s| s.max_sigma))?;
        let ints = |f: fn(&TensionSolution) -> usize| {
            numpy::PyArray1::from_vec(py, sols.iter().map(|s| f(s) as i64).collect())
        };
        d.set_item("iterations", ints(|s| s.iterations))?;
        d.set_item("hessians", ints(|s| s.hessians))?;
        d.set_item("refinements", ints(|s| s.refinements))?;
        let violations: Vec<_> = sols.iter().map(|s| &s.violations).collect();
        d.set_item("violations", to_py(py, &violations)?)?;
        Ok(d)
    }
}

/// Solves a problem file given as a dict (or JSON text), in reduced or model form; with
/// ``margin`` also the clarabel max-margin SOCP. Returns the report of `tendon optimize --json`
/// as a dict (status, y, solution, cost, iterations, hessians, max_sigma, tensions, tau, sigma,
/// violations, residual, margin), the vectors as numpy arrays; the GIL is released while solving.
#[pyfunction]
#[pyo3(signature = (problem, margin=false))]
fn optimize_problem<'py>(
    py: Python<'py>,
    problem: &Bound<'py, PyAny>,
    margin: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let parsed = match problem.cast::<PyString>() {
        Ok(text) => parse_problem(&text.to_cow()?, "<problem>"),
        Err(_) => Problem::from_value(from_py(problem, "<problem>")?, "<problem>"),
    };
    let problem = parsed.map_err(py_err)?;
    let report = py.detach(|| problem.solve(margin)).map_err(py_err)?;
    Ok(to_dict(py, &report, &SOLUTION_ARRAYS)?.into_any())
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
    let dist = py.detach(|| model.analyze(&theta)).map_err(py_err)?;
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

/// Registers this module's functions on `m`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTensionOptimizer>()?;
    m.add_function(wrap_pyfunction!(optimize_problem, m)?)?;
    m.add_function(wrap_pyfunction!(analyze_model, m)?)?;
    Ok(())
}
