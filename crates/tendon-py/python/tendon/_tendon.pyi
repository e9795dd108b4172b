"""Type stubs of the compiled module ``tendon._tendon`` (re-exported by ``tendon``)."""

from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.NDArray[Any], Sequence[Sequence[float]]]
VectorLike = Union[npt.NDArray[Any], Sequence[float]]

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
