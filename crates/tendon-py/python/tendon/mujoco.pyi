from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from .matrix import StructureMatrix

def tendon_jacobian(model: Any, data: Any) -> npt.NDArray[np.float64]:
    """MuJoCo's dense tendon Jacobian dL/dq (ntendon x nv) at data's positions."""
    ...

def from_mujoco(
    model: Any, data: Any = None, tendons: Optional[Sequence[Union[int, str]]] = None
) -> StructureMatrix:
    """A = −dL/dq of the model's tendons over its hinge and slide joints, with names."""
    ...
