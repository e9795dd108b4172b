from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__all__ = ["WorkspaceReport", "workspace", "halton"]

def halton(count: int, dim: int, seed: int = 0) -> npt.NDArray[np.float64]:
    """count x dim points of the scrambled Halton sequence in [0, 1)^dim (deterministic per seed)."""
    ...

class WorkspaceReport:
    """The analysis of a MuJoCo model over a sample of its poses (tendon.workspace)."""

    q: npt.NDArray[np.float64]
    matrices: npt.NDArray[np.float64]
    feasible: npt.NDArray[np.bool_]
    rank: npt.NDArray[np.int64]
    margin: npt.NDArray[np.float64]
    ud1: npt.NDArray[np.float64]
    sigma_min: npt.NDArray[np.float64]
    capacity: Optional[npt.NDArray[np.float64]]
    reachable: Optional[npt.NDArray[np.bool_]]
    reason: List[Optional[str]]
    blocked_mask: npt.NDArray[np.bool_]
    @property
    def blocked(self) -> List[List[List[int]]]:
        """Per pose the joint directions [joint, sign] (sign +-1) that no pull drives."""
        ...
    f_min: Optional[npt.NDArray[np.float64]]
    f_max: Optional[npt.NDArray[np.float64]]
    required: Optional[npt.NDArray[np.float64]]
    joint_names: List[str]
    tendon_names: List[str]
    joint_ranges: npt.NDArray[np.float64]
    summary: Dict[str, Any]
    def metric_values(self, metric: str = "feasible") -> Tuple[npt.NDArray[np.float64], str]:
        """Per-pose values of feasible, margin, ud1 or capacity:+JOINT / capacity:-JOINT."""
        ...
    def plot(
        self,
        x: Union[str, int],
        y: Union[str, int],
        metric: str = "feasible",
        path: Optional[str] = None,
        bins: Optional[Tuple[int, int]] = None,
        title: Optional[str] = None,
    ) -> str:
        """SVG heat map of metric over joints x and y (other joints marginalized)."""
        ...
    def to_json(self, poses: bool = True) -> str:
        """The summary, names, bounds and (poses=True) every pose's record as JSON."""
        ...
    def write_jsonl(self, path: str) -> None:
        """One JSON line per pose (matrix, q, names, bounds, results), written atomically."""
        ...

def workspace(
    model: Any,
    samples: Optional[int] = None,
    grid: Optional[Dict[str, int]] = None,
    joints: Optional[Sequence[str]] = None,
    seed: int = 0,
    forces: Union[str, Sequence[float], npt.ArrayLike, None] = "model",
    required: Optional[npt.ArrayLike] = None,
    threads: Optional[int] = None,
) -> WorkspaceReport:
    """Analyse a MuJoCo model's tendon routing over a sample or grid of its joint ranges."""
    ...

# The file helpers of the package's own command line (tendon.mujoco's __main__).
def _write_atomic(path: str, text: str) -> None: ...
def _check_writable(path: str, what: str, directory: bool = False) -> None: ...
