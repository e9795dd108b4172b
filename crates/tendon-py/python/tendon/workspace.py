"""Where in its range of motion a MuJoCo model's tendon routing works (issue 26).

:func:`workspace` samples the limited scalar joints of a loaded MuJoCo model (a scrambled
Halton sequence or a grid), reads the structure matrix ``A(q) = −dL/dq`` of its tendons at each
pose from MuJoCo's own kinematics, and analyses the whole stack at once in Rust
(``tendon._tendon.analyze_poses``, on every core): per pose the verdict of Ludvig's Definition 1 (rank
``A = n`` and ``Aᵀh = 0`` for some ``h > 0``), its margin, UD1 and, with tendon force bounds
``f_min ≤ f ≤ f_max``, each joint's torque capacity in both directions and whether each required
torque is reachable. The result is a :class:`WorkspaceReport`.

Joints that a MuJoCo ``<equality><joint>`` constraint with a linear ``polycoef``
(``q_b − q0_b = c0 + c1·(q_a − q0_a)``) makes follow another are folded into the joint they
follow: the matrix is over the independent joints, ``column_a += c1·column_b``.

Sign convention as everywhere in ``tendon``: pulling forces ``f ≥ 0`` give ``τ = Aᵀ f``, so a
tendon's row of ``A`` is minus MuJoCo's ``dL/dq``.
"""

import json
import math
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _tendon
from .mujoco import _import_mujoco, jacobian_layout, load_model, object_name, scalar_joints

__all__ = ["WorkspaceReport", "workspace", "halton"]

# the metrics a heat map can show (capacity needs a joint direction: "capacity:+NAME")
_METRICS = ("feasible", "margin", "ud1", "capacity")


def _primes(k: int) -> List[int]:
    out: List[int] = []
    c = 2
    while len(out) < k:
        if all(c % p for p in out if p * p <= c):
            out.append(c)
        c += 1
    return out


def halton(count: int, dim: int, seed: int = 0) -> np.ndarray:
    """``count`` points of the ``dim``-dimensional Halton sequence in ``[0, 1)^dim``, scrambled
    by random digit permutations (one permutation of ``0..b−1`` per dimension and digit,
    drawn from ``numpy.random.default_rng(seed)``): deterministic for a seed, low-discrepancy
    for every seed. Returns a ``count × dim`` float64 array."""
    count, dim = int(count), int(dim)
    if count < 0 or dim < 0:
        raise ValueError(f"halton needs count >= 0 and dim >= 0, got {count} and {dim}")
    rng = np.random.default_rng(seed)
    out = np.zeros((count, dim))
    idx = np.arange(count, dtype=np.int64)
    for d, b in enumerate(_primes(dim)):
        digits = max(1, math.ceil(math.log(max(count, 2)) / math.log(b)) + 1)
        # 53 bits of precision: further digits change nothing
        digits = max(digits, min(64, math.ceil(53 / math.log2(b))))
        i = idx.copy()
        scale = 1.0 / b
        x = np.zeros(count)
        for _ in range(digits):
            perm = rng.permutation(b)
            x += perm[i % b] * scale
            i //= b
            scale /= b
        out[:, d] = x
    return out


def _write_atomic(path: str, text: str) -> None:
    """Write ``text`` to ``path`` whole or not at all (tendon-io's atomic file)."""
    _tendon._write_text_atomic(path, text)


def _check_writable(path: str, what: str, directory: bool = False) -> None:
    """A one-line ``ValueError`` naming ``what`` when ``path`` cannot be written later (tendon-io's
    check: its nearest existing folder takes a probe file)."""
    try:
        _tendon._check_writable(path, directory)
    except ValueError as e:
        raise ValueError(f"{what}: {e}") from None


def _plain(x: Any) -> Any:
    """numpy values as JSON values (non-finite numbers as null)."""
    if isinstance(x, np.ndarray):
        return _plain(x.tolist())
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        v = float(x)
        return v if math.isfinite(v) else None
    return x


class _Coupling:
    """Scalar joints of a model, with the linear joint equalities folded (see the module doc)."""

    def __init__(self, model, mujoco):
        scalar = scalar_joints(model)
        if not scalar:
            raise ValueError("the model has no hinge or slide joints")
        jname = {j: object_name(model, mujoco.mjtObj.mjOBJ_JOINT, j, "joint") for j in scalar}
        # follower joint -> (leader joint or None, c0, c1, equality name)
        follows: Dict[int, Tuple[Optional[int], float, float, str]] = {}
        self.ignored_equalities: List[str] = []
        eq_joint = int(mujoco.mjtEq.mjEQ_JOINT)
        for e in range(model.neq):
            ename = object_name(model, mujoco.mjtObj.mjOBJ_EQUALITY, e, "equality")
            if not bool(model.eq_active0[e]):
                continue
            if int(model.eq_type[e]) != eq_joint:
                self.ignored_equalities.append(ename)
                continue
            b, a = int(model.eq_obj1id[e]), int(model.eq_obj2id[e])
            poly = np.asarray(model.eq_data[e, :5], dtype=float)
            if np.any(poly[2:] != 0.0):
                raise ValueError(
                    f"equality {ename!r} couples joint {jname.get(b, b)!r} to "
                    f"{jname.get(a, a)!r} by the non-linear polycoef "
                    f"{' '.join(f'{c:g}' for c in poly)}: only linear couplings "
                    "(q_b = c0 + c1*q_a) can be folded"
                )
            if b not in jname or (a >= 0 and a not in jname):
                raise ValueError(
                    f"equality {ename!r} couples a joint that is not a hinge or slide"
                )
            if b in follows:
                raise ValueError(
                    f"joint {jname[b]!r} follows two equalities "
                    f"({follows[b][3]!r} and {ename!r})"
                )
            follows[b] = (a if a >= 0 else None, float(poly[0]), float(poly[1]), ename)
        # resolve chains: q_b - q0_b = off + gain * (q_root - q0_root)
        self.root: Dict[int, Tuple[Optional[int], float, float]] = {}
        for b in follows:
            off, gain, seen, j = 0.0, 1.0, [b], b
            while j in follows:
                a, c0, c1, ename = follows[j]
                off, gain = off + gain * c0, gain * c1
                if a is None:
                    j = None
                    break
                if a in seen:
                    raise ValueError(
                        f"equality {ename!r} closes a cycle of joint couplings "
                        f"({' -> '.join(jname[x] for x in seen + [a])})"
                    )
                seen.append(a)
                j = a
            self.root[b] = (j, off, gain if j is not None else 0.0)
        self.scalar = scalar
        self.independent = [j for j in scalar if j not in follows]
        self.followers = [j for j in scalar if j in follows]
        self.names = jname
        self.couplings = {
            jname[b]: {
                "equality": follows[b][3],
                "follows": jname[r] if r is not None else None,
                "offset": off,
                "ratio": gain,
            }
            for b, (r, off, gain) in self.root.items()
        }
        col = {j: k for k, j in enumerate(self.independent)}
        # fold: A over the independent joints = A over the scalar joints @ fold
        self.fold = np.zeros((len(scalar), len(self.independent)))
        for k, j in enumerate(scalar):
            if j in col:
                self.fold[k, col[j]] = 1.0
            else:
                r, _, gain = self.root[j]
                if r is not None:
                    self.fold[k, col[r]] = gain
        self.scalar_dofs = np.array([int(model.jnt_dofadr[j]) for j in scalar], dtype=np.intp)
        self.indep_qadr = np.array(
            [int(model.jnt_qposadr[j]) for j in self.independent], dtype=np.intp
        )
        self.foll_qadr = np.array(
            [int(model.jnt_qposadr[j]) for j in self.followers], dtype=np.intp
        )
        q0 = np.asarray(model.qpos0, dtype=float)
        self.foll_root = np.array(
            [
                col[self.root[j][0]] if self.root[j][0] is not None else 0
                for j in self.followers
            ],
            dtype=np.intp,
        )
        self.foll_gain = np.array([self.root[j][2] for j in self.followers])
        self.foll_base = np.array(
            [q0[int(model.jnt_qposadr[j])] + self.root[j][1] for j in self.followers]
        )
        self.foll_root_q0 = np.array(
            [
                q0[int(model.jnt_qposadr[self.root[j][0]])] if self.root[j][0] is not None else 0.0
                for j in self.followers
            ]
        )

    def follower_q(self, q: np.ndarray) -> np.ndarray:
        """The followers' positions (poses × followers) for independent positions ``q``."""
        if not self.followers:
            return np.zeros((q.shape[0], 0))
        return self.foll_base + self.foll_gain * (q[:, self.foll_root] - self.foll_root_q0)


def _model_bounds(model, mujoco) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pull-force bounds of each tendon from the actuators that drive it (module doc of
    :func:`workspace`); returns ``(f_min, f_max, driven)`` over all the model's tendons."""
    nt = model.ntendon
    lo, hi = np.zeros(nt), np.zeros(nt)
    driven = np.zeros(nt, dtype=bool)
    trn_tendon = int(mujoco.mjtTrn.mjTRN_TENDON)
    muscle = int(mujoco.mjtGain.mjGAIN_MUSCLE)
    fixed = int(mujoco.mjtGain.mjGAIN_FIXED)
    no_bias = int(mujoco.mjtBias.mjBIAS_NONE)
    integrator = int(mujoco.mjtDyn.mjDYN_INTEGRATOR)
    for i in range(model.nu):
        if int(model.actuator_trntype[i]) != trn_tendon:
            continue
        t = int(model.actuator_trnid[i, 0])
        aname = object_name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, i, "actuator")
        tname = object_name(model, mujoco.mjtObj.mjOBJ_TENDON, t, "tendon")
        gain = model.actuator_gainprm[i]
        gear = float(model.actuator_gear[i, 0])
        # the interval of MuJoCo's actuator force (along +gear*L)
        if int(model.actuator_gaintype[i]) == muscle:
            f0 = float(gain[2])
            if f0 <= 0.0:  # force="-1": MuJoCo uses scale / acc0
                f0 = float(gain[3]) / float(model.actuator_acc0[i])
            lo_a, hi_a = -f0, 0.0
        else:
            lo_a, hi_a = -math.inf, math.inf
            bounded = False
            dyn = int(model.actuator_dyntype[i])
            if dyn == integrator:
                if bool(model.actuator_actlimited[i]):
                    c = model.actuator_actrange[i]
                    bounded = True
                else:
                    c = None
            elif bool(model.actuator_ctrllimited[i]):
                c = model.actuator_ctrlrange[i]
                bounded = True
            else:
                c = None
            if (
                c is not None
                and int(model.actuator_gaintype[i]) == fixed
                and int(model.actuator_biastype[i]) == no_bias
            ):
                ends = sorted((float(gain[0]) * float(c[0]), float(gain[0]) * float(c[1])))
                lo_a, hi_a = ends[0], ends[1]
            else:
                bounded = False
            if bool(model.actuator_forcelimited[i]):
                fr = model.actuator_forcerange[i]
                lo_a, hi_a = max(lo_a, float(fr[0])), min(hi_a, float(fr[1]))
                bounded = True
            if not bounded:
                raise ValueError(
                    f"actuator {aname!r} on tendon {tname!r} has no force bound (neither a "
                    "forcerange nor a control range with a fixed gain and no bias): pass forces="
                )
        # pulling force f = -gear * actuator force, pull-only
        ends = sorted((-gear * lo_a, -gear * hi_a))
        lo[t] += max(0.0, ends[0])
        hi[t] += max(0.0, ends[1])
        driven[t] = True
    return lo, hi, driven


class WorkspaceReport:
    """The analysis of a model over a sample of its poses (:func:`workspace`).

    Attributes (numpy arrays, one row per pose):
      ``q`` (poses × joints, rad or m; the independent scalar joints in model order),
      ``matrices`` (poses × tendons × joints: ``A(q)``), ``feasible`` (bool), ``rank``,
      ``margin``, ``ud1``, ``sigma_min``, ``capacity`` (poses × joints × 2, N·m: the largest
      ``+τ_j`` and ``−τ_j`` reachable with every other joint torque zero; ``None`` without
      force bounds), ``reachable`` (poses × required torques, bool; ``None`` without
      ``required``); ``blocked_mask`` (poses × joints × 2, bool: ``[p, j, 0]`` when no pull
      drives ``+τ_j`` at pose p, ``[p, j, 1]`` for ``−τ_j``); ``reason`` and ``blocked``
      (lists per pose: why a pose is infeasible and the joint directions, ``[joint, sign]``,
      it cannot drive; ``blocked`` is made from ``blocked_mask`` when first read).
      ``f_min``, ``f_max`` (per tendon, N, or ``None``), ``required`` (torques × joints),
      ``joint_names``, ``tendon_names``, ``joint_ranges`` (joints × 2), ``summary`` (dict).
    """

    def __init__(self, **fields: Any) -> None:
        self.__dict__.update(fields)
        self._blocked: Optional[List[List[List[int]]]] = None

    @property
    def blocked(self) -> List[List[List[int]]]:
        """Per pose the joint directions ``[joint, sign]`` (sign ±1) that no pull drives."""
        if self._blocked is None:
            self._blocked = [
                [[int(j), 1 - 2 * int(side)] for j, side in zip(*np.nonzero(pose))]
                for pose in self.blocked_mask
            ]
        return self._blocked

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"WorkspaceReport({len(self.q)} poses, {len(self.joint_names)} joints, "
            f"{len(self.tendon_names)} tendons, feasible_fraction="
            f"{s.get('feasible_fraction')})"
        )

    def _joint(self, name: Union[str, int], what: str) -> int:
        try:
            return _tendon._workspace_joint(str(name), list(self.joint_names))
        except ValueError as e:
            raise ValueError(f"{what}: {e}") from None

    def metric_values(self, metric: str = "feasible") -> Tuple[np.ndarray, str]:
        """The per-pose values a heat map of ``metric`` averages, and their legend's name:
        ``"feasible"`` (1 or 0: the bins show the feasible fraction), ``"margin"``,
        ``"ud1"``, or ``"capacity:+J"`` / ``"capacity:-J"`` (joint J's torque capacity in that
        direction, N·m; J a joint name or index), the names ``tendon workspace --metric``
        takes."""
        kind, joint, side, _, title = _tendon._workspace_metric(metric, list(self.joint_names))
        if kind != "capacity":
            return np.asarray(getattr(self, kind), dtype=float), title
        if self.capacity is None:
            raise ValueError(f"metric {metric!r} needs tendon force bounds (the report has none)")
        return np.asarray(self.capacity[:, joint, side], dtype=float), title

    def plot(
        self,
        x: Union[str, int],
        y: Union[str, int],
        metric: str = "feasible",
        path: Optional[str] = None,
        bins: Optional[Tuple[int, int]] = None,
        title: Optional[str] = None,
    ) -> str:
        """A heat map (SVG) over joints ``x`` and ``y`` of ``metric`` (see
        :meth:`metric_values`): each cell the mean over the poses in it, the other joints
        marginalized. ``bins`` (kx, ky) defaults to a grid's counts for gridded joints, else
        to about sqrt(poses / 4) per axis (at most 40). Written atomically to ``path`` if given;
        returns the SVG text."""
        ix, iy = self._joint(x, "plot x"), self._joint(y, "plot y")
        if ix == iy:
            raise ValueError(f"plot needs two different joints, got {self.joint_names[ix]!r} twice")
        values, label = self.metric_values(metric)
        if bins is None:
            bins = (self._default_bins(ix), self._default_bins(iy))
        kx, ky = int(bins[0]), int(bins[1])
        if kx < 1 or ky < 1:
            raise ValueError(f"plot bins must be at least 1, got {bins}")
        if path is not None:
            _check_writable(path, "plot path")
        # the joints' ranges (a joint without one: the extent of its positions)
        lim = self.joint_ranges[[ix, iy]]
        ranges = (
            ((float(lim[0, 0]), float(lim[0, 1])), (float(lim[1, 0]), float(lim[1, 1])))
            if lim[0, 0] < lim[0, 1] and lim[1, 0] < lim[1, 1]
            else None
        )
        svg = _tendon.workspace_heatmap(
            np.ascontiguousarray(self.q, dtype=float),
            np.ascontiguousarray(values, dtype=float),
            ix,
            iy,
            bins=(kx, ky),
            ranges=ranges,
            x_label=self.joint_names[ix],
            y_label=self.joint_names[iy],
            title=title
            or f"{self.summary.get('model') or 'model'}: {label} over "
            f"{self.joint_names[ix]} and {self.joint_names[iy]} ({len(self.q)} poses)",
            metric=label,
        )
        if path is not None:
            _write_atomic(path, svg)
        return svg

    def _default_bins(self, j: int) -> int:
        grid = self.summary.get("grid") or {}
        name = self.joint_names[j]
        if name in grid:
            return int(grid[name])
        return int(min(40, max(1, round(math.sqrt(len(self.q) / 4.0)))))

    def _pose(self, p: int) -> Dict[str, Any]:
        line: Dict[str, Any] = {
            "matrix": self.matrices[p],
            "q": self.q[p],
            "joint_names": self.joint_names,
            "tendon_names": self.tendon_names,
        }
        if self.f_min is not None:
            line["f_min"] = self.f_min
            line["f_max"] = self.f_max
        if self.required is not None:
            line["required"] = self.required
        line.update(
            feasible=bool(self.feasible[p]),
            rank=int(self.rank[p]),
            margin=self.margin[p],
            ud1=self.ud1[p],
            sigma_min=self.sigma_min[p],
            reason=self.reason[p],
            blocked=self.blocked[p],
        )
        if self.capacity is not None:
            line["capacity"] = self.capacity[p]
        if self.reachable is not None:
            line["reachable"] = self.reachable[p]
        return _plain(line)

    def to_json(self, poses: bool = True) -> str:
        """The report as JSON: ``summary``, ``joint_names``, ``tendon_names``,
        ``joint_ranges``, ``f_min``, ``f_max``, ``required`` and (``poses=True``) ``poses``, a
        list of the per-pose records :meth:`write_jsonl` writes."""
        doc: Dict[str, Any] = {
            "summary": self.summary,
            "joint_names": self.joint_names,
            "tendon_names": self.tendon_names,
            "joint_ranges": self.joint_ranges,
            "f_min": self.f_min,
            "f_max": self.f_max,
            "required": self.required,
        }
        if poses:
            doc["poses"] = [self._pose(p) for p in range(len(self.q))]
        return json.dumps(_plain(doc), indent=1 if not poses else None)

    def write_jsonl(self, path: str) -> None:
        """One JSON line per pose (``matrix``, ``q``, ``joint_names``, ``tendon_names``,
        ``f_min``, ``f_max``, ``required`` and the results), the format ``tendon check --batch``
        and ``tendon workspace FILE.jsonl`` read; written atomically."""
        _check_writable(path, "jsonl path")
        _write_atomic(
            path,
            "".join(json.dumps(self._pose(p)) + "\n" for p in range(len(self.q))),
        )


def _resolve_joints(names: Sequence[str], coupling: _Coupling, what: str) -> List[int]:
    """Columns (of the independent joints) of the joints named ``names``."""
    by_name = {coupling.names[j]: j for j in coupling.scalar}
    out = []
    for n in names:
        if n not in by_name:
            raise ValueError(
                f"no joint named {n!r} in the model ({what}; its hinge and slide joints: "
                f"{', '.join(by_name)})"
            )
        j = by_name[n]
        if j not in coupling.independent:
            c = coupling.couplings[n]
            raise ValueError(
                f"joint {n!r} ({what}) follows {c['follows']!r} through equality "
                f"{c['equality']!r}: sample {c['follows']!r} instead"
            )
        k = coupling.independent.index(j)
        if k in out:
            raise ValueError(f"joint {n!r} is named twice ({what})")
        out.append(k)
    return out


def _bounds_from(forces, model, mujoco, nt: int, tendon_names: List[str]):
    """(rows kept, f_min, f_max, unactuated names, source) for ``forces``."""
    if forces is None:
        return list(range(nt)), None, None, [], None
    if isinstance(forces, str):
        if forces != "model":
            raise ValueError(f"forces must be 'model', an array or None, got {forces!r}")
        lo, hi, driven = _model_bounds(model, mujoco)
        rows = [t for t in range(nt) if driven[t]]
        if not rows:
            raise ValueError(
                "forces='model': no actuator of the model drives a tendon (pass forces=[...] "
                "or None)"
            )
        unact = [tendon_names[t] for t in range(nt) if not driven[t]]
        return rows, lo[rows], hi[rows], unact, "model"
    arr = np.asarray(forces, dtype=float)
    if arr.ndim == 1 and arr.shape[0] == nt:
        f_min, f_max = np.zeros(nt), arr.copy()
    elif arr.ndim == 2 and arr.shape == (nt, 2):
        f_min, f_max = arr[:, 0].copy(), arr[:, 1].copy()
    else:
        raise ValueError(
            f"forces has shape {arr.shape} but the model has {nt} tendons (give f_max per "
            "tendon, or rows [f_min, f_max])"
        )
    for t in range(nt):
        if not (math.isfinite(f_min[t]) and math.isfinite(f_max[t])):
            raise ValueError(
                f"forces of tendon {tendon_names[t]!r} are not finite ({f_min[t]}, {f_max[t]})"
            )
        if f_min[t] < 0.0:
            raise ValueError(
                f"f_min of tendon {tendon_names[t]!r} is {f_min[t]}: tendons only pull (f_min >= 0)"
            )
        if f_min[t] > f_max[t]:
            raise ValueError(
                f"f_min > f_max for tendon {tendon_names[t]!r} ({f_min[t]} > {f_max[t]})"
            )
    return list(range(nt)), f_min, f_max, [], "given"


def workspace(
    model,
    samples: Optional[int] = None,
    grid: Optional[Dict[str, int]] = None,
    joints: Optional[Sequence[str]] = None,
    seed: int = 0,
    forces: Union[str, Sequence[float], np.ndarray, None] = "model",
    required: Optional[Union[Sequence[Sequence[float]], np.ndarray]] = None,
    threads: Optional[int] = None,
) -> WorkspaceReport:
    """Analyse a MuJoCo model's tendon routing over its range of motion.

    ``model``: a ``mujoco.MjModel`` (or a path to an MJCF file). Poses: ``samples=N`` points
    of a scrambled Halton sequence (:func:`halton`, seeded by ``seed``) over the ranges of
    ``joints`` (names; default every limited independent hinge and slide joint), or
    ``grid={joint: k, ...}`` (``k`` evenly spaced positions over each named joint's range,
    ends included; the last joint varies fastest). Every other coordinate stays at
    ``qpos0``; joints coupled by linear ``<equality><joint>`` constraints follow their joint
    and are folded into it (``summary["couplings"]``).

    ``forces``: ``"model"`` (per tendon, the sum over the actuators that drive it: a muscle's
    peak force ``gainprm[2]``, or ``gainprm[3] / actuator_acc0`` when it is −1; a motor or
    general actuator's ``forcerange``, or its ``ctrlrange`` times its gain; pulling force
    ``f = −gear · actuator force``, pull-only, so ``f_min = 0`` unless the model says more;
    tendons no actuator drives are left out and listed in ``summary["unactuated_tendons"]``),
    an array of ``f_max`` per tendon (``f_min = 0``) or of rows ``[f_min, f_max]``, or ``None``
    (no bounds: no capacity). ``required``: torques (rows over the independent joints, N·m)
    whose reachability within the bounds is checked at every pose. ``threads``: worker
    threads of the analysis (default: all cores; results do not depend on it).

    Returns a :class:`WorkspaceReport`. Bad input raises ``ValueError`` naming it.
    """
    mujoco = _import_mujoco()
    if isinstance(model, (str, os.PathLike)):
        model = load_model(os.fspath(model))
    if model.ntendon == 0:
        raise ValueError("the model has no tendons")
    coupling = _Coupling(model, mujoco)
    nt = model.ntendon
    tendon_names = [object_name(model, mujoco.mjtObj.mjOBJ_TENDON, t, "tendon") for t in range(nt)]
    rows, f_min, f_max, unactuated, source = _bounds_from(forces, model, mujoco, nt, tendon_names)
    indep = coupling.independent
    n = len(indep)
    joint_names = [coupling.names[j] for j in indep]
    limited = np.array([bool(model.jnt_limited[j]) for j in indep])
    ranges = np.array([model.jnt_range[j] for j in indep], dtype=float).reshape(n, 2)
    q0 = np.asarray(model.qpos0, dtype=float)[coupling.indep_qadr]

    req = None
    if required is not None:
        if f_min is None:
            raise ValueError("required torques need tendon force bounds (forces=None given)")
        req = np.asarray(required, dtype=float)
        if req.ndim == 1:
            req = req[None, :]
        if req.ndim != 2 or req.shape[1] != n:
            raise ValueError(
                f"required has shape {np.asarray(required).shape}, but the matrix has {n} "
                f"joints ({', '.join(joint_names)})"
            )
        if not np.all(np.isfinite(req)):
            raise ValueError("required torques contain NaN or infinite entries")

    if (samples is None) == (grid is None):
        raise ValueError("give either samples=N or grid={joint: count, ...}")
    sampled_names: List[str]
    if grid is not None:
        if joints is not None and list(joints) != list(grid):
            raise ValueError("joints= and grid= name different joints (grid alone suffices)")
        if not grid:
            raise ValueError("grid names no joint")
        cols = _resolve_joints(list(grid), coupling, "grid")
        counts = []
        for name, k in zip(grid, cols):
            c = grid[name]
            if isinstance(c, bool) or not isinstance(c, (int, np.integer)) or c < 1:
                raise ValueError(f"grid count of joint {name!r} must be an integer >= 1, got {c!r}")
            counts.append(int(c))
        total = int(np.prod(counts))
        axes = [np.linspace(ranges[k, 0], ranges[k, 1], c) for k, c in zip(cols, counts)]
        mesh = np.meshgrid(*axes, indexing="ij")
        points = np.stack([m.ravel() for m in mesh], axis=1).reshape(total, len(cols))
        sampling: Dict[str, Any] = {"kind": "grid", "grid": dict(zip(grid, counts))}
    else:
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 1:
            raise ValueError(f"samples must be an integer >= 1, got {samples!r}")
        if joints is None:
            cols = [k for k in range(n) if limited[k] and ranges[k, 0] < ranges[k, 1]]
            if not cols:
                raise ValueError("the model has no limited hinge or slide joint to sample")
        else:
            cols = _resolve_joints(list(joints), coupling, "joints")
        total = int(samples)
        u = halton(total, len(cols), seed)
        points = ranges[cols, 0] + (ranges[cols, 1] - ranges[cols, 0]) * u
        sampling = {"kind": "halton", "seed": int(seed)}
    for k in cols:
        if not (limited[k] and ranges[k, 0] < ranges[k, 1]):
            raise ValueError(
                f"joint {joint_names[k]!r} has no range to sample (it is not limited)"
            )
    sampled_names = [joint_names[k] for k in cols]

    q = np.tile(q0, (total, 1))
    q[:, cols] = points
    qf = coupling.follower_q(q)

    # MuJoCo's kinematics per pose: mj_kinematics + mj_comPos + mj_tendon give ten_J
    # (mj_fwdPosition's inertia, collision and constraint stages are not needed); the stored
    # entries of ten_J are kept per pose and scattered into the matrices at the end
    data = mujoco.MjData(model)
    lay_rows, lay_cols = jacobian_layout(model)
    row_pos = {t: k for k, t in enumerate(rows)}
    col_pos = {int(d): k for k, d in enumerate(coupling.scalar_dofs)}
    ns = len(coupling.scalar)
    src, dst = [], []
    for e, (r, c) in enumerate(zip(lay_rows.tolist(), lay_cols.tolist())):
        if r in row_pos and c in col_pos:
            src.append(e)
            dst.append(row_pos[r] * ns + col_pos[c])
    stored = np.asarray(data.ten_J).ravel()[: lay_rows.size]
    if not np.shares_memory(stored, data.ten_J):
        raise RuntimeError("MuJoCo's ten_J is not an array view")  # pragma: no cover
    vals = np.empty((total, stored.size))
    ia, fa = coupling.indep_qadr, coupling.foll_qadr
    kin, com, ten = mujoco.mj_kinematics, mujoco.mj_comPos, mujoco.mj_tendon
    qpos = data.qpos
    for p in range(total):
        qpos[ia] = q[p]
        if len(fa):
            qpos[fa] = qf[p]
        kin(model, data)
        com(model, data)
        ten(model, data)
        vals[p] = stored
    sel = np.zeros((total, len(rows) * ns))
    sel[:, dst] = vals[:, src]
    sel = sel.reshape(total, len(rows), ns)
    matrices = np.ascontiguousarray(-(sel @ coupling.fold))
    matrices[matrices == 0.0] = 0.0  # no negative zeros

    res = _tendon.analyze_poses(matrices, f_min, f_max, req, threads)
    summary = dict(res["summary"])
    summary.update(
        model=bytes(model.names).split(b"\0", 1)[0].decode() or None,
        poses=total,
        joints=joint_names,
        tendons=[tendon_names[t] for t in rows],
        sampled_joints=sampled_names,
        sampling=sampling["kind"],
        unactuated_tendons=unactuated,
        forces=source,
        couplings=coupling.couplings,
        ignored_equalities=coupling.ignored_equalities,
    )
    if "seed" in sampling:
        summary["seed"] = sampling["seed"]
    if "grid" in sampling:
        summary["grid"] = sampling["grid"]
    capacity = res.get("capacity")
    reachable = res.get("reachable")
    return WorkspaceReport(
        q=q,
        matrices=matrices,
        feasible=np.asarray(res["feasible"], dtype=bool),
        rank=np.asarray(res["rank"]),
        margin=np.asarray(res["margin"], dtype=float),
        ud1=np.asarray(res["ud1"], dtype=float),
        sigma_min=np.asarray(res["sigma_min"], dtype=float),
        reason=list(res["reason"]),
        blocked_mask=np.asarray(res["blocked"], dtype=bool),
        capacity=None if capacity is None else np.asarray(capacity, dtype=float),
        reachable=None if reachable is None else np.asarray(reachable, dtype=bool),
        f_min=None if f_min is None else np.asarray(f_min, dtype=float),
        f_max=None if f_max is None else np.asarray(f_max, dtype=float),
        required=req,
        joint_names=joint_names,
        tendon_names=[tendon_names[t] for t in rows],
        joint_ranges=ranges,
        summary=_plain(summary),
    )
