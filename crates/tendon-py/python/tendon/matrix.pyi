from typing import Any, List, Optional, Sequence

import numpy as np

class StructureMatrix(np.ndarray):
    """A structure matrix (m x n float64 array, rows = tendons) with names."""

    joint_names: Optional[List[str]]
    tendon_names: Optional[List[str]]
    name: Optional[str]
    def __new__(
        cls,
        a: Any,
        joint_names: Optional[Sequence[str]] = None,
        tendon_names: Optional[Sequence[str]] = None,
        name: Optional[str] = None,
    ) -> "StructureMatrix": ...

def read_matrix(path: Any) -> StructureMatrix:
    """The structure matrix of a JSON, text or MJCF (fixed tendons) file, with names."""
    ...
