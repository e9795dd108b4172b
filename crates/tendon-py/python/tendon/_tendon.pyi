"""Type stubs of the compiled module ``tendon._tendon`` (re-exported by ``tendon``)."""

from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.NDArray[Any], Sequence[Sequence[float]]]
VectorLike = Union[npt.NDArray[Any], Sequence[float]]

# --- number analysis (Ludvig 5.3) ---
def number_analysis(n: int) -> Dict[str, Any]:
    """Bounds on tendons and pulleys for n joints (eqs 33, 36, 37, 39, 40, 41)."""
    ...

def pulley_counts(a: ArrayLike) -> Dict[str, Any]:
    """Pulleys per joint of structure a (m x n), with and without degenerate pulleys."""
    ...
# --- canonical forms (Ludvig Algorithm 3) ---

class Canonical:
    """Canonical form and the group element reaching it: canonical = A[permutation] * flips."""

    canonical: npt.NDArray[np.int64]
    codes: List[str]
    permutation: npt.NDArray[np.int64]
    flips: npt.NDArray[np.int64]

def canonical(a: ArrayLike) -> Canonical:
    """The canonical form of a normalized structure matrix (m x n, entries in {-1, 0, 1})."""

def is_isomorphic(a: ArrayLike, b: ArrayLike) -> bool:
    """True when A and B are equal after permuting tendons and negating joint columns."""

# --- enumeration (Ludvig Algorithm 4, steps 1-3) ---

class ClassIterator(Iterator[npt.NDArray[np.int64]]):
    """Iterator over canonical structure matrices (m x n int arrays)."""

    def __iter__(self) -> "ClassIterator": ...
    def __next__(self) -> npt.NDArray[np.int64]: ...
    def __len__(self) -> int: ...

def enumerate(
    n: int, m: int, include_infeasible: bool = False, count: bool = False, force: bool = False
) -> Union[ClassIterator, Dict[str, int]]:
    """Non-isomorphic (feasible) structures of n joints and m tendons, or their counts dict
    {"dof", "tendons", "subsets", "classes", "feasible_subsets", "feasible_classes"}."""

class Shard:
    """Part `index` (0-based) of `count` of an enumeration job: a picklable work unit."""

    n: int
    m: int
    index: int
    count: int
    include_infeasible: bool

    def __init__(self, n: int, m: int, index: int, count: int, include_infeasible: bool = False) -> None: ...
    def run(self, force: bool = False) -> Dict[str, Any]:
        """Counts of this shard (with "shard": (index, count))."""
    def classes(self, force: bool = False) -> List[npt.NDArray[np.int64]]:
        """Canonical matrices of this shard's classes."""
    @staticmethod
    def split(n: int, m: int, count: int, include_infeasible: bool = False) -> List["Shard"]:
        """All shards 0..count-1 of the job."""

def merge_counts(parts: Sequence[Dict[str, Any]]) -> Dict[str, int]:
    """Counts of the whole job from the counts of its shards 0..K-1 (each once)."""
# --- number analysis (Ludvig 5.3) ---
def number_analysis(n: int) -> Dict[str, Any]:
    """Bounds on tendons and pulleys for n joints (eqs 33, 36, 37, 39, 40, 41)."""
    ...

def pulley_counts(a: ArrayLike) -> Dict[str, Any]:
    """Pulleys per joint of structure a (m x n), with and without degenerate pulleys."""
    ...

# --- synthesis (Ludvig Algorithm 4, Steps 4-6) ---
ConfigLike = Union[None, Dict[str, Any], str, Any]  # Any: a path-like

def synthesize(
    config: ConfigLike = None, top: Optional[int] = None, out: Optional[str] = None
) -> List[Dict[str, Any]]:
    """Ranked designs (best first) of a design configuration (None: the bundled finger; a dict,
    a TOML string or a path). Each design is a dict with numpy ``structure`` (int8, m x n),
    ``radii`` and ``matrix`` (m x n, metres), ``tendon_peak_forces`` and the scalar figures of
    report.json. ``out`` also writes report.json, report.md and the SVG schematics there."""
    ...

def synthesize_report(
    config: ConfigLike = None, top: Optional[int] = None, out: Optional[str] = None
) -> Dict[str, Any]:
    """The whole report: ``config``, ``candidates``, ``filters`` (survivors after each Step 4
    filter) and ``designs`` (all, best first, as in ``synthesize``)."""
# --- inverse torque task and unilateral dexterity (issue 4) ---

def distribute(
    a: ArrayLike,
    tau: Union[VectorLike, ArrayLike],
    criterion: str = "sum",
    f_min: float = 0.0,
    f_max: Optional[float] = None,
    solver: bool = False,
) -> npt.NDArray[np.float64]:
    """Tendon forces with Aᵀf = τ, f_min ≤ f (≤ f_max), minimizing sum/max/norm.
    tau (n,) -> forces (m,); tau (k, n) -> forces (k, m)."""
    ...

def dexterity(j: Any) -> Dict[str, Any]:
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
