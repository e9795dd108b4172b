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
