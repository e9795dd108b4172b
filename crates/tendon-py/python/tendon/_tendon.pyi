"""Type stubs of the compiled module ``tendon._tendon`` (re-exported by ``tendon``)."""

from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.NDArray[Any], Sequence[Sequence[float]]]
VectorLike = Union[npt.NDArray[Any], Sequence[float]]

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

# --- feasibility (Ludvig 5.1) ---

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

def check(a: ArrayLike) -> FeasibilityReport:
    """Feasibility report of structure matrix ``a`` (m x n, rows = tendons)."""

def is_feasible(a: ArrayLike) -> bool:
    """Whether ``a`` is feasible: exact when normalized, LP (Lemma 3) otherwise."""
