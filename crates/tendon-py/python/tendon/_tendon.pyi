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
    ...
