"""Type stubs of the compiled module ``tendon._tendon`` (re-exported by ``tendon``)."""

from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.NDArray[Any], Sequence[Sequence[float]]]
VectorLike = Union[npt.NDArray[Any], Sequence[float]]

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
