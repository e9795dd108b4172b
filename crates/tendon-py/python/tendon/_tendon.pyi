"""Type stubs of the compiled module ``tendon._tendon`` (re-exported by ``tendon``)."""

from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.NDArray[Any], Sequence[Sequence[float]]]
VectorLike = Union[npt.NDArray[Any], Sequence[float]]

# --- simulate (hand simulation of Gabiccini et al., section VI) ---
def simulate_hand(
    hand: Optional[str] = None,
    hand_toml: Optional[str] = None,
    duration: float = 3.0,
    out: Optional[str] = None,
    viz_every: int = 10,
) -> Dict[str, Any]:
    """Simulate the three-finger hand; numpy arrays of time, object pose, reference, tensions,
    contact forces and Table I values, plus the JSON summary (see the Rust docs)."""
    ...
