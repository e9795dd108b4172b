"""The MuJoCo bridge, Python side: :func:`from_mujoco` reads the structure matrix of a loaded
MuJoCo model from MuJoCo's own tendon Jacobian, so it works for spatial tendons that wrap
geoms as well as for fixed ones.

Sign convention: with MuJoCo's tendon length L, ``dL/dq = −A`` (a pulling force shortens the
tendon), so pulling forces ``f ≥ 0`` give joint torques ``τ = Aᵀ f`` as everywhere in
``tendon``. The ``mujoco`` package is optional (``pip install ./crates/tendon-py[mujoco]``) and
imported only when needed.
"""

from typing import Optional, Sequence, Union

import numpy as np

from .matrix import StructureMatrix

_HINGE = 3  # mujoco.mjtJoint.mjJNT_HINGE
_SLIDE = 2  # mujoco.mjtJoint.mjJNT_SLIDE


def _import_mujoco():
    try:
        import mujoco
    except ImportError as e:
        raise ImportError(
            "tendon.from_mujoco needs the mujoco package: "
            "pip install './crates/tendon-py[mujoco]' (or pip install mujoco)"
        ) from e
    return mujoco


def tendon_jacobian(model, data) -> np.ndarray:
    """MuJoCo's tendon Jacobian ``dL/dq`` (ntendon x nv, dense) at ``data``'s positions
    (``data`` must have been through ``mj_fwdPosition`` or ``mj_forward``)."""
    mujoco = _import_mujoco()
    nt, nv = model.ntendon, model.nv
    raw = np.asarray(data.ten_J)
    if raw.size == nt * nv and not hasattr(model, "ten_J_rownnz"):
        return raw.reshape(nt, nv).copy()
    dense = np.zeros((nt, nv))
    mujoco.mju_sparse2dense(
        dense, raw.ravel(), model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
    )
    return dense


def from_mujoco(
    model,
    data=None,
    tendons: Optional[Sequence[Union[int, str]]] = None,
) -> StructureMatrix:
    """The structure matrix ``A = −dL/dq`` of a MuJoCo model's tendons at a configuration.

    ``model`` is a ``mujoco.MjModel``; ``data`` an ``MjData`` whose ``qpos`` gives the
    configuration (default: the model's ``qpos0``; ``data`` itself is not modified).
    ``tendons`` selects rows by index or name (default: every tendon, in model order).
    Columns are the scalar joints (hinge and slide) in model order. Returns a
    :class:`StructureMatrix` with the joint and tendon names, which ``check``,
    ``distribute`` and the other functions take as any array.
    """
    mujoco = _import_mujoco()
    if model.ntendon == 0:
        raise ValueError("the model has no tendons")
    work = mujoco.MjData(model)
    if data is not None:
        work.qpos[:] = data.qpos
    mujoco.mj_fwdPosition(model, work)
    jac = tendon_jacobian(model, work)

    def name(obj, k, prefix):
        s = mujoco.mj_id2name(model, obj, k)
        return s if s else f"{prefix}{k + 1}"

    joints = [
        j for j in range(model.njnt) if int(model.jnt_type[j]) in (_HINGE, _SLIDE)
    ]
    if not joints:
        raise ValueError("the model has no hinge or slide joints")
    dofs = [int(model.jnt_dofadr[j]) for j in joints]
    all_names = [name(mujoco.mjtObj.mjOBJ_TENDON, t, "tendon") for t in range(model.ntendon)]
    if tendons is None:
        rows = list(range(model.ntendon))
    else:
        rows = []
        for t in tendons:
            if isinstance(t, str):
                if t not in all_names:
                    raise ValueError(f"no tendon named {t!r} in the model")
                rows.append(all_names.index(t))
            else:
                k = int(t)
                if not 0 <= k < model.ntendon:
                    raise ValueError(
                        f"tendon index {k} is out of range (the model has {model.ntendon})"
                    )
                rows.append(k)
    a = -jac[np.ix_(rows, dofs)]
    a[a == 0.0] = 0.0  # no negative zeros
    return StructureMatrix(
        a,
        joint_names=[name(mujoco.mjtObj.mjOBJ_JOINT, j, "joint") for j in joints],
        tendon_names=[all_names[t] for t in rows],
        name=bytes(model.names).split(b"\0", 1)[0].decode() or None,
    )
