"""Structure matrices with names: :class:`StructureMatrix` and :func:`read_matrix`.

A structure matrix ``A`` is m x n: row j is tendon j, column i joint i, ``τ = Aᵀ f`` with
pulling tendon forces ``f ≥ 0`` (Ludvig eq 10). :class:`StructureMatrix` is a float64 numpy
array carrying the joint and tendon names, so every function that takes an array
(``check``, ``distribute``, ``canonical``, ...) takes it as it is.
"""

from typing import Optional, Sequence

import numpy as np

from . import _tendon


class StructureMatrix(np.ndarray):
    """A structure matrix (m x n float64 array) with optional ``joint_names`` (n),
    ``tendon_names`` (m) and ``name``. Arrays derived with the same shape keep the names."""

    def __new__(
        cls,
        a,
        joint_names: Optional[Sequence[str]] = None,
        tendon_names: Optional[Sequence[str]] = None,
        name: Optional[str] = None,
    ) -> "StructureMatrix":
        obj = np.array(a, dtype=np.float64).view(cls)
        if obj.ndim != 2:
            raise ValueError(
                f"a structure matrix is 2-D (tendons x joints), got {obj.ndim} dimensions"
            )
        m, n = obj.shape
        for what, names, count in (
            ("joint_names", joint_names, n),
            ("tendon_names", tendon_names, m),
        ):
            if names is not None and len(names) != count:
                raise ValueError(
                    f"dimension mismatch: {what}: expected {count}, found {len(names)}"
                )
        obj.joint_names = None if joint_names is None else [str(s) for s in joint_names]
        obj.tendon_names = None if tendon_names is None else [str(s) for s in tendon_names]
        obj.name = name
        return obj

    def __array_finalize__(self, obj) -> None:
        if obj is None:
            return
        same = getattr(obj, "shape", None) == self.shape
        self.joint_names = getattr(obj, "joint_names", None) if same else None
        self.tendon_names = getattr(obj, "tendon_names", None) if same else None
        self.name = getattr(obj, "name", None) if same else None


def read_matrix(path) -> StructureMatrix:
    """The structure matrix of a file, read as ``tendon check`` reads it: JSON
    (``{"matrix": [[...]], "joint_names": [...], ...}``), the text form, or an MJCF model
    (``.xml`` or a ``<mujoco>`` root: its ``<fixed>`` tendons, ``A = −coef``). Raises
    ``ValueError`` naming the file, line and element at fault."""
    d = _tendon._read_matrix(path)
    return StructureMatrix(
        d["matrix"],
        joint_names=d["joint_names"],
        tendon_names=d["tendon_names"],
        name=d["name"],
    )
