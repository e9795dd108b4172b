"""Type stubs of the compiled module ``tendon._tendon`` (re-exported by ``tendon``)."""

import os
from typing import Any, Callable, Dict, Iterator, List, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

_ArrayLike = Union[npt.NDArray[Any], Sequence[Sequence[float]]]
_VectorLike = Union[npt.NDArray[Any], Sequence[float]]
_PathLike = Union[str, "os.PathLike[str]"]

__version__: str

# --- number analysis (Ludvig 5.3) ---
def number_analysis(n: int) -> Dict[str, Any]:
    """Bounds on tendons and pulleys for n joints (eqs 33, 36, 37, 39, 40, 41)."""
    ...

def pulley_counts(a: _ArrayLike) -> Dict[str, Any]:
    """Pulleys per joint of structure a (m x n), with and without degenerate pulleys."""
    ...
# --- canonical forms (Ludvig Algorithm 3) ---

@final
class Canonical:
    """Canonical form and the group element reaching it: canonical = A[permutation] * flips."""

    canonical: npt.NDArray[np.int64]
    codes: List[str]
    permutation: npt.NDArray[np.int64]
    flips: npt.NDArray[np.int64]

def canonical(a: _ArrayLike) -> Canonical:
    """The canonical form of a normalized structure matrix (m x n, entries in {-1, 0, 1})."""

def is_isomorphic(a: _ArrayLike, b: _ArrayLike) -> bool:
    """True when A and B are equal after permuting tendons and negating joint columns."""

# --- enumeration (Ludvig Algorithm 4, steps 1-3) ---

@final
class ClassIterator(Iterator[npt.NDArray[np.int64]]):
    """Iterator over canonical structure matrices (m x n int arrays), computed lazily: each batch
    of work units runs (GIL released) only when the classes before it have been taken."""

    def __iter__(self) -> "ClassIterator": ...
    def __next__(self) -> npt.NDArray[np.int64]: ...
    def __len__(self) -> int:
        """Classes not yet yielded (the first call counts the whole job, as count=True does)."""
        ...

def enumerate(
    n: int, m: int, include_infeasible: bool = False, count: bool = False, force: bool = False
) -> Union[ClassIterator, Dict[str, int]]:
    """Non-isomorphic (feasible) structures of n joints and m tendons, or their counts dict
    {"dof", "tendons", "subsets", "classes", "feasible_subsets", "feasible_classes"}."""

@final
class Shard:
    """Part `index` (0-based) of `count` of an enumeration job: a picklable work unit."""

    n: int
    m: int
    index: int
    count: int
    include_infeasible: bool

    def __new__(
        cls, n: int, m: int, index: int, count: int, include_infeasible: bool = False
    ) -> "Shard": ...
    def run(self, force: bool = False) -> Dict[str, Any]:
        """Counts of this shard (with "shard": (index, count))."""
    def classes(self, force: bool = False) -> List[npt.NDArray[np.int64]]:
        """Canonical matrices of this shard's classes."""
    @staticmethod
    def split(n: int, m: int, count: int, include_infeasible: bool = False) -> List["Shard"]:
        """All shards 0..count-1 of the job."""

def merge_counts(parts: Sequence[Dict[str, Any]]) -> Dict[str, int]:
    """Counts of the whole job from the counts of its shards 0..K-1 (each once)."""

# --- synthesis (Ludvig Algorithm 4, Steps 4-6) ---
_ConfigLike = Union[None, Dict[str, Any], str, Any]  # Any: a path-like

_ProgressFn = Callable[[str, int, int], Any]

def synthesize(
    config: _ConfigLike = None,
    top: Optional[int] = None,
    out: Optional[_PathLike] = None,
    force: bool = False,
    client: Any = None,
    units: Optional[int] = None,
    progress: Optional[_ProgressFn] = None,
) -> List[Dict[str, Any]]:
    """Ranked designs (best first) of a design configuration (None: the bundled finger; a dict,
    a TOML string or a path). Each design is a dict with numpy ``structure`` (int8, m x n),
    ``radii`` and ``matrix`` (m x n, metres), ``tendon_peak_forces`` and the scalar figures of
    report.json. ``out`` also writes report.json, report.md, timing.json and the SVG schematics
    there (checked before any work). A job estimated past the limit (an hour) raises ValueError
    unless ``force``. With a dask.distributed ``client`` the job runs there as ``units``
    SynthUnits (default four per worker thread) and gives the same report. ``progress(stage,
    done, total)`` is called as work units finish, ``progress(line, 0, 0)`` for the estimate."""
    ...

def synthesize_report(
    config: _ConfigLike = None,
    top: Optional[int] = None,
    out: Optional[_PathLike] = None,
    force: bool = False,
    client: Any = None,
    units: Optional[int] = None,
    progress: Optional[_ProgressFn] = None,
) -> Dict[str, Any]:
    """The whole report: ``config``, ``candidates``, ``filters`` (survivors after each Step 4
    filter), ``estimate`` (Step 5 counts), ``designs`` (all, best first, as in ``synthesize``)
    and ``timing`` (the measured times)."""
    ...

@final
class SynthUnit:
    """Part ``index`` (0-based) of ``count`` of a synthesis: a picklable work unit."""

    @property
    def index(self) -> int: ...
    @property
    def count(self) -> int: ...
    def __new__(cls, config: _ConfigLike = None, index: int = 0, count: int = 1) -> "SynthUnit": ...
    def run(self, progress: Optional[_ProgressFn] = None) -> Dict[str, Any]:
        """Steps 1-5 of this part (no size check): its result for SynthJob.merge (a dict of plain
        values: candidates, filter counts, Step 5 counts, unranked designs)."""
        ...
    def __getstate__(self) -> str: ...
    def __setstate__(self, state: str) -> None: ...

@final
class SynthJob:
    """The synthesis of a configuration split into picklable work units for a cluster."""

    @property
    def config(self) -> Dict[str, Any]: ...
    def __new__(cls, config: _ConfigLike = None) -> "SynthJob": ...
    def units(self, k: int) -> List[SynthUnit]:
        """The job as k >= 1 units."""
        ...
    def merge(
        self,
        results: Sequence[Dict[str, Any]],
        top: Optional[int] = None,
        out: Optional[_PathLike] = None,
    ) -> Dict[str, Any]:
        """The report (as synthesize_report) of the results of all units(k), in any order; with
        ``out`` also written there."""
        ...
    def __getstate__(self) -> str: ...
    def __setstate__(self, state: str) -> None: ...

# --- MuJoCo bridge (issue 11): MJCF export; from_mujoco and read_matrix are pure Python ---

def export_mjcf(
    report: Union[str, Dict[str, Any], Any],
    design: str,
    out: Optional[_PathLike] = None,
    fixed: bool = False,
) -> str:
    """MJCF text of design ``design`` (its id) of a synthesis report (path of report.json, its
    JSON text or the dict of synthesize_report, read without JSON text): spatial tendons wrapping one cylinder per pulley
    (``<fixed>`` tendons with coef = −a_ij when ``fixed``), pull-only motors (gear −1, control
    f ≥ 0 pulls with f N, limit tendons.max_force), tendonpos/actuatorfrc sensors. dL/dq = −A.
    ``out`` also writes the file (whole or not at all)."""
    ...

def _read_matrix(path: _PathLike) -> Dict[str, Any]: ...

# --- inverse torque task and unilateral dexterity (issue 4) ---

def distribute(
    a: _ArrayLike,
    tau: Union[_VectorLike, _ArrayLike],
    criterion: str = "sum",
    f_min: float = 0.0,
    f_max: Optional[float] = None,
    solver: bool = False,
) -> npt.NDArray[np.float64]:
    """Tendon forces with Aᵀf = τ, f_min ≤ f (≤ f_max), minimizing sum/max/norm.
    tau (n,) -> forces (m,); tau (k, n) -> forces (k, m)."""
    ...

@final
class RealtimeDistributor:
    """Least tendon forces at control rate for an n x (n+1) structure with a positive null vector
    (Ludvig eqs 52-58, factorized once): Aᵀf = τ, f ≥ f_min, minimizing sum, max and norm at once.
    ``distribute(tau, out)`` writes into ``out`` and allocates nothing; ValueError above f_max."""

    def __new__(
        cls, a: _ArrayLike, f_min: float = 0.0, f_max: Optional[float] = None
    ) -> "RealtimeDistributor": ...
    def distribute(
        self, tau: npt.NDArray[np.float64], out: Optional[npt.NDArray[np.float64]] = None
    ) -> npt.NDArray[np.float64]:
        """Forces (m,) in N for joint torques tau (n,) in N·m; ``out`` is returned when given."""
        ...
    @property
    def n(self) -> int: ...
    @property
    def m(self) -> int: ...
    @property
    def f_min(self) -> float: ...
    @property
    def f_max(self) -> Optional[float]: ...
    @property
    def pseudo_torque(self) -> float:
        """τ_p (eq 58) of the last call, NaN before the first."""
        ...

def dexterity(j: Union[_ArrayLike, npt.NDArray[Any]]) -> Dict[str, Any]:
    """ud1, uf1, h, h_min, singular_values, condition of J (m, n) or a batch (k, m, n)."""
    ...

def spherical_dexterity(
    lb: float,
    lp: float,
    global_: bool = False,
    euler: Tuple[float, float, float] = (0.0, 0.0, 0.0),
    samples_drawn: int = 20000,
) -> Dict[str, Any]:
    """Local (and with global_, ud_g/uf_g/gud_g/samples) measures of the spherical mechanism."""
    ...

# --- feasibility (Ludvig 5.1) ---

@final
class FeasibilityReport:
    """Feasibility report; attributes are named like the keys of ``tendon check --json``."""

    @property
    def n(self) -> int: ...
    @property
    def m(self) -> int: ...
    @property
    def feasible(self) -> bool: ...
    @property
    def rank(self) -> int: ...
    @property
    def margin(self) -> float: ...
    @property
    def null_vector(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def passive_tendons(self) -> npt.NDArray[np.int64]: ...
    @property
    def active_tendons(self) -> npt.NDArray[np.int64]: ...
    @property
    def reason(self) -> Optional[Dict[str, Any]]: ...
    @property
    def certificate(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def normalized(self) -> bool: ...
    @property
    def method(self) -> str: ...
    def to_json(self) -> str: ...

def check(a: _ArrayLike) -> FeasibilityReport:
    """Feasibility report of structure matrix ``a`` (m x n, rows = tendons)."""

def is_feasible(a: _ArrayLike) -> bool:
    """Whether ``a`` is feasible: exact when normalized, LP (Lemma 3) otherwise."""
# --- optimize: the dynamic tension optimizer (Gabiccini, Branchetti & Bicchi 2011) ---

@final
class TensionOptimizer:
    """Weighted-barrier tension optimizer (28)-(32), built once for f̄ of length ``dim`` = s + r
    and ``free`` = e free parameters; contacts/tendons/weights/settings use the problem-file keys.

    ``settings["smoothing"]`` (default 0.1): the Newton steps minimize a cost in which ‖f‖ and
    |m| are smoothed to √(‖f‖² + ε²), √(m² + ε²), ε = smoothing·κ; a smoothed constraint exceeds
    the exact one by at most ε (the friction cone by α·ε + β·ε). It only steers the steps:
    ``status``, ``max_sigma`` and ``violations`` are taken on the exact constraints.

    ``settings["refinements"]`` (default 6): when the minimizer violates an exact constraint, up
    to that many rounds divide κ and ε by 4 and minimize again from the point reached (0: the
    paper's single minimization); the result's ``refinements`` says how many ran."""

    def __new__(
        cls,
        dim: int,
        free: int,
        kappa: float,
        contacts: Optional[List[Dict[str, Any]]] = None,
        tendons: Optional[List[Dict[str, Any]]] = None,
        weights: Optional[Dict[str, float]] = None,
        gamma: Optional[_ArrayLike] = None,
        settings: Optional[Dict[str, Any]] = None,
    ) -> "TensionOptimizer": ...
    def solve(
        self, particular: _VectorLike, basis: _ArrayLike, warm_start: bool = False
    ) -> Dict[str, Any]:
        """The solution as the dict of ``tendon optimize --json``: status, y, solution (f̄), cost,
        iterations, hessians, refinements, max_sigma, tensions, tau, sigma, violations (numpy arrays
        for the vectors)."""
        ...
    def solve_batch(
        self, particulars: _ArrayLike, basis: _ArrayLike, warm_start: bool = True
    ) -> Dict[str, Any]:
        """Stacked results for (k, s + r) particular solutions; basis (s + r, e) or (k, s + r, e).
        Keys: status (list), y (k, e), solution (k, s + r), tensions (k, r), tau (k, q), sigma
        (k, constraints), cost, max_sigma, iterations, hessians (k,), violations (list per solve).
        Solve k > 0 is warm-started from solve k - 1; the GIL is released meanwhile."""
        ...
    def solve_wrenches(
        self,
        wrenches: _ArrayLike,
        right_inverse: _ArrayLike,
        basis: _ArrayLike,
        warm_start: bool = True,
    ) -> Dict[str, Any]:
        """Like solve_batch for (k, 6n) wrenches, each mapped to f̄_p = Ḡ_K̄^R F^B by the right
        inverse (21), (s + r, 6n)."""
        ...
    def reset(self) -> None: ...
    @property
    def constraints(self) -> List[Tuple[str, int]]: ...
    @property
    def shape(self) -> Tuple[int, int]: ...

def optimize_problem(
    problem: Union[Dict[str, Any], str], margin: bool = False
) -> Dict[str, Any]:
    """Solve a problem file (reduced or model form) given as a dict or JSON text: the report of
    ``tendon optimize --json`` (the solve keys plus residual and margin), vectors as numpy arrays."""
    ...

def analyze_model(
    model: Dict[str, Any], configuration: Optional[_VectorLike] = None
) -> Dict[str, Any]:
    """gbar, kbar, stiffness_map, right_inverse, basis (E), internal (N(Ḡ)), rank, contacts, tendons, gamma."""
# --- simulate (hand simulation of Gabiccini et al., section VI) ---
def simulate_hand(
    hand: Optional[_PathLike] = None,
    hand_toml: Optional[str] = None,
    duration: float = 3.0,
    out: Optional[_PathLike] = None,
    viz_every: int = 10,
    compression: str = "lz4",
    precision: str = "single",
    trajectory: str = "ellipse",
    plots: Optional[_PathLike] = None,
    live: Optional[str] = None,
    speed: float = 1.0,
) -> Dict[str, Any]:
    """Simulate the three-finger hand with the arguments of ``tendon simulate``, checked by the
    same library code (the same bad value gives the same message, as ValueError; nothing is
    written then). Returns numpy arrays of time, object pose, reference, tensions, contact
    forces and Table I values, the list ``plots`` (SVG files written into ``plots``),
    ``out`` (the MCAP file or None), ``live`` (the ws:// address or None) and ``summary`` (the
    keys of ``tendon simulate --json``). With ``out`` the MCAP log is streamed under a temporary
    name and named at the end, its chunks compressed with ``compression`` ("lz4", "zstd" or
    "none"), the numbers of its own JSON topics in ``precision`` ("single" or "double"); the
    returned arrays are 64-bit. ``live="host:port"`` serves the run to Foxglove, paced at
    ``speed`` simulated seconds per second. Ctrl-C stops the run at its next control step, writes
    the log of the steps simulated and the plots, and raises KeyboardInterrupt."""
    ...

# --- workspace analysis (issue 26: batches of poses) ---

def analyze_poses(
    matrices: npt.ArrayLike,
    f_min: Optional[_VectorLike] = None,
    f_max: Optional[_VectorLike] = None,
    required: Optional[npt.ArrayLike] = None,
    threads: Optional[int] = None,
) -> Dict[str, Any]:
    """Analyse a stack of structure matrices, one per pose, in parallel (input order, the same
    results for every thread count).

    matrices: (P, m, n) float array (rows = tendons). f_min, f_max: (m,) tendon force bounds in
    N, or None (then "capacity" and "reachable" are None); f_max alone means f_min = 0.
    required: (R, n) joint torques in N·m tested within the bounds, or None. threads: worker
    threads (None: all cores).

    Returns a dict: "feasible" (P,) bool, "rank" (P,) int64, "margin", "ud1", "sigma_min" (P,)
    float64 (verdict, rank and margin as ``check``, UD1 as ``dexterity``), "reason" list of
    str | None ("too_few_tendons", "one_way_joint", "synergetic", "limited"), "blocked" (P, n, 2)
    bool ([p, j, 0] when no f >= 0 drives +tau_j at pose p, [p, j, 1] for -tau_j), "capacity" (P, n, 2) N·m or None
    ([:, :, 0] largest +tau_j, [:, :, 1] largest -tau_j magnitude, every other joint torque zero,
    f_min <= f <= f_max), "reachable" (P, R) bool or None, and "summary": {"poses", "n", "m",
    "threads", "feasible_fraction", "direction_fraction" (n, 2), "ud1_mean", "ud1_min",
    "margin_mean", "margin_min", "capacity_quantiles" ({"q05", "q50", "q95"}: (n, 2) each) or
    None, "reachable_fraction" (R,) or None}. Bad input raises ValueError.
    """
    ...

def workspace_heatmap(
    q: npt.ArrayLike,
    values: _VectorLike,
    x: int,
    y: int,
    bins: Tuple[int, int] = ...,  # (10, 10)
    ranges: Optional[Tuple[Tuple[float, float], Tuple[float, float]]] = None,
    x_label: Optional[str] = None,
    y_label: Optional[str] = None,
    title: Optional[str] = None,
    metric: Optional[str] = None,
) -> str:
    """SVG text of a heat map over coordinates x, y (column indices of q, (P, k)): per bin the
    mean of values (P,) over its poses, the other coordinates marginalized; one cell per bin and
    a colour bar. Non-finite values are left out. Bad input raises ValueError."""
    ...

def _write_text_atomic(path: Union[str, os.PathLike], text: str) -> None:
    """Write text to path whole or not at all (a temporary file beside it, synced and renamed);
    ValueError naming the path on failure."""
    ...

def _check_writable(path: Union[str, os.PathLike], directory: bool = False) -> None:
    """Check before long work that path can be written later as a file (or made and filled as a
    directory); ValueError naming the path and the problem."""
    ...

def _workspace_heatmap_file_name(metric: str, x: str, y: str) -> str:
    """"heatmap_<metric>_<x>_<y>.svg" as `tendon workspace` names its maps (metric "feasible",
    "margin", "ud1", "capacity+J" or "capacity-J"; other characters than ASCII letters, digits
    and "._+-" become "_")."""
    ...

def _workspace_metric(
    metric: str, joint_names: List[str]
) -> Tuple[str, Optional[int], Optional[int], str, str]:
    """A heat-map metric by name: (kind, joint, side, label, title); kind "feasible", "margin",
    "ud1" or "capacity" (joint index and side 0 = +, 1 = - for capacity, else None). ValueError
    for an unknown name or joint."""
    ...

def _workspace_joint(name: str, joint_names: List[str]) -> int:
    """The index of joint `name` (a name of joint_names or a 0-based index). ValueError otherwise."""
    ...
