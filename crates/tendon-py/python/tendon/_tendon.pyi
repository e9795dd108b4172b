"""Type stubs of the compiled module ``tendon._tendon`` (re-exported by ``tendon``)."""

from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.NDArray[Any], Sequence[Sequence[float]]]
VectorLike = Union[npt.NDArray[Any], Sequence[float]]

# --- optimize: the dynamic tension optimizer (Gabiccini, Branchetti & Bicchi 2011) ---

class TensionOptimizer:
    """Weighted-barrier tension optimizer (28)-(32), built once for f̄ of length ``dim`` = s + r
    and ``free`` = e free parameters; contacts/tendons/weights/settings use the problem-file keys."""

    def __init__(
        self,
        dim: int,
        free: int,
        kappa: float,
        contacts: Optional[List[Dict[str, Any]]] = None,
        tendons: Optional[List[Dict[str, Any]]] = None,
        weights: Optional[Dict[str, float]] = None,
        gamma: Optional[ArrayLike] = None,
        settings: Optional[Dict[str, Any]] = None,
    ) -> None: ...
    def solve(
        self, particular: VectorLike, basis: ArrayLike, warm_start: bool = False
    ) -> Dict[str, Any]:
        """status, y, solution (f̄), cost, iterations, max_sigma, tensions, tau, sigma, violations."""
        ...
    def solve_batch(
        self, particulars: ArrayLike, basis: npt.NDArray[Any], warm_start: bool = True
    ) -> Dict[str, Any]:
        """Stacked results for (k, s + r) particular solutions; basis (s + r, e) or (k, s + r, e)."""
        ...
    def solve_wrenches(
        self,
        wrenches: ArrayLike,
        right_inverse: ArrayLike,
        basis: npt.NDArray[Any],
        warm_start: bool = True,
    ) -> Dict[str, Any]:
        """Like solve_batch for (k, 6n) wrenches mapped by the right inverse (21)."""
        ...
    def reset(self) -> None: ...
    @property
    def constraints(self) -> List[Tuple[str, int]]: ...
    @property
    def shape(self) -> Tuple[int, int]: ...

def optimize_problem(
    problem: Union[Dict[str, Any], str], margin: bool = False
) -> Dict[str, Any]:
    """Solve a problem file (reduced or model form) given as a dict or JSON text."""
    ...

def analyze_model(
    model: Dict[str, Any], configuration: Optional[VectorLike] = None
) -> Dict[str, Any]:
    """gbar, kbar, stiffness_map, right_inverse, basis (E), internal (N(Ḡ)), rank, contacts, tendons, gamma."""
    ...
