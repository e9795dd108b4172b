"""tendon.workspace on real MuJoCo models (issue 26): the planar finger's feasible region against
its closed form, the matrices against the closed-form moment arms, force bounds read from the
actuators, capacities and reachability against an independent LP (scipy's HiGHS), linear joint
couplings against finite differences of MuJoCo's tendon lengths, heat maps, the JSON lines'
round trip through the CLI, and bad input."""

import json
import math
import pathlib
import subprocess
import sys
import xml.etree.ElementTree as ET

import mujoco  # test dependencies (tests/python/requirements.txt)
import numpy as np
import pytest
from scipy.optimize import linprog

import tendon
from tendon.workspace import halton

MODELS = pathlib.Path(__file__).resolve().parent / "models"
FINGER = str(MODELS / "planar_finger.xml")
COUPLED = str(MODELS / "coupled_finger.xml")
# the planar finger's geometry (planar_finger.xml's comment)
L1, H, D, R = 0.05, 0.05, 0.03, 0.01


def cross2(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def finger_matrix(q1, q2):
    """The planar finger's A(q) in closed form: rows flex, ext1, cross (the moment arm of a
    straight segment pulling tip Q towards anchor P about each joint axis)."""
    j2 = L1 * np.stack([np.cos(q1), np.sin(q1)], -1)
    tip = j2 + D * np.stack([np.cos(q1 + q2), np.sin(q1 + q2)], -1)
    u = np.array([0.0, H]) - tip
    u = u / np.linalg.norm(u, axis=-1, keepdims=True)
    a1, a2 = cross2(tip, u), cross2(tip - j2, u)
    shape = np.shape(q1) + (3, 2)
    a = np.zeros(shape)
    a[..., 0, :] = [R, R]
    a[..., 1, :] = [-R, 0.0]
    a[..., 2, 0], a[..., 2, 1] = a1, a2
    return a


def finger_boundary(q1):
    """q2 at which the cross tendon's line passes through joint 2's axis (feasible below)."""
    return np.arctan2(L1 * np.sin(q1) - H, L1 * np.cos(q1)) - q1


@pytest.fixture(scope="module")
def finger():
    return mujoco.MjModel.from_xml_path(FINGER)


@pytest.fixture(scope="module")
def coupled():
    return mujoco.MjModel.from_xml_path(COUPLED)


# ---- the LP reference (scipy's HiGHS), independent of tendon's own solver ----


def lp_capacity(a, lo, hi, j, sign):
    """max t >= 0 with A^T f = sign t e_j, lo <= f <= hi (every other joint torque zero); None
    when no such t exists (the direction cannot be driven within the bounds)."""
    m, n = a.shape
    c = np.zeros(m + 1)
    c[m] = -1.0
    e = np.zeros((n, 1))
    e[j] = sign
    res = linprog(
        c,
        A_eq=np.hstack([a.T, -e]),
        b_eq=np.zeros(n),
        bounds=[(lo[i], hi[i]) for i in range(m)] + [(0.0, None)],
        method="highs",
        options={"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10},
    )
    if res.status == 2:
        return None
    assert res.status == 0, res.message
    return -res.fun


def lp_reach_slack(a, lo, hi, tau):
    """The largest s with A^T f = tau, lo + s <= f <= hi - s (s > 0: strictly reachable,
    s < 0: unreachable); None when tau is outside A^T's range (unreachable)."""
    m, n = a.shape
    c = np.zeros(m + 1)
    c[m] = -1.0
    a_ub = np.vstack(
        [np.hstack([-np.eye(m), np.ones((m, 1))]), np.hstack([np.eye(m), np.ones((m, 1))])]
    )
    b_ub = np.concatenate([-lo, hi])
    res = linprog(
        c,
        A_ub=a_ub,
        b_ub=b_ub,
        A_eq=np.hstack([a.T, np.zeros((n, 1))]),
        b_eq=tau,
        bounds=[(None, None)] * m + [(None, 1e3)],
        method="highs",
    )
    if res.status == 2:
        return None
    assert res.status == 0, res.message
    return -res.fun


def assert_capacity_matches(cap, a, lo, hi):
    """capacity (n x 2) of one pose against the LP, to 1e-7 relative."""
    n = a.shape[1]
    scale = np.max(np.abs(a)) * np.max(hi)
    unreachable = 0
    for j in range(n):
        for side, sign in ((0, 1.0), (1, -1.0)):
            ref = lp_capacity(a, lo, hi, j, sign)
            got = cap[j, side]
            if ref is None:  # no t >= 0: capacity 0
                assert got == 0.0, (j, sign, got)
                unreachable += 1
            else:
                assert abs(got - ref) <= 1e-7 * max(abs(ref), 1e-3 * scale), (j, sign, got, ref)
    return unreachable


# ---- the sampler ----


def test_halton_is_deterministic_stratified_and_seeded():
    a, b = halton(243, 3, seed=4), halton(243, 3, seed=4)
    np.testing.assert_array_equal(a, b)
    assert np.all((a >= 0.0) & (a < 1.0))
    assert not np.array_equal(a, halton(243, 3, seed=5))
    # the first b^k points of a base-b dimension fill every interval [i/b^k, (i+1)/b^k) once
    for d, base, k in ((0, 2, 7), (1, 3, 5), (2, 5, 3)):
        cells = np.floor(a[: base**k, d] * base**k).astype(int)
        assert len(set(cells.tolist())) == base**k, (d, base)
    with pytest.raises(ValueError, match="count >= 0"):
        halton(-1, 2)


# ---- the planar finger: closed form ----


def test_finger_matrices_are_the_closed_form_and_the_spring_is_left_out(finger):
    rep = tendon.workspace(finger, samples=64, seed=1)
    assert rep.joint_names == ["j1", "j2"]
    assert rep.tendon_names == ["flex", "ext1", "cross"]
    assert rep.summary["unactuated_tendons"] == ["spring"]
    assert rep.summary["sampled_joints"] == ["j1", "j2"]
    lo, hi = np.radians([-45.0, -90.0]), np.radians([45.0, 30.0])
    assert np.all((rep.q >= lo) & (rep.q <= hi))
    np.testing.assert_allclose(rep.joint_ranges, np.stack([lo, hi], 1), rtol=1e-12)
    want = finger_matrix(rep.q[:, 0], rep.q[:, 1])
    assert np.max(np.abs(rep.matrices - want)) < 1e-12
    # the results do not depend on the thread count
    one, two = (tendon.workspace(finger, samples=64, seed=1, threads=t) for t in (1, 2))
    for key in ("feasible", "rank", "margin", "ud1", "sigma_min", "capacity"):
        np.testing.assert_array_equal(getattr(one, key), getattr(two, key))
        np.testing.assert_array_equal(getattr(one, key), getattr(rep, key))
    # the same seed, the same poses; another seed, other poses
    again = tendon.workspace(finger, samples=64, seed=1)
    np.testing.assert_array_equal(again.q, rep.q)
    assert not np.array_equal(tendon.workspace(finger, samples=64, seed=2).q, rep.q)


def test_finger_boundary_on_a_grid_is_within_one_cell_of_the_closed_form(finger):
    k1, k2 = 13, 41
    rep = tendon.workspace(finger, grid={"j1": k1, "j2": k2})
    assert rep.summary["sampling"] == "grid" and rep.tendon_names == ["flex", "ext1", "cross"]
    # without bounds every tendon counts, the spring too (which drives joint 2 both ways)
    every = tendon.workspace(finger, grid={"j1": k1, "j2": k2}, forces=None)
    assert every.capacity is None and len(every.tendon_names) == 4 and every.feasible.all()
    q1s = np.linspace(*np.radians([-45.0, 45.0]), k1)
    q2s = np.linspace(*np.radians([-90.0, 30.0]), k2)
    np.testing.assert_allclose(rep.q[:, 0].reshape(k1, k2), np.repeat(q1s[:, None], k2, 1))
    np.testing.assert_allclose(rep.q[:, 1].reshape(k1, k2), np.repeat(q2s[None, :], k1, 0))
    cell = q2s[1] - q2s[0]
    verdict = rep.feasible.reshape(k1, k2)
    assert verdict.any() and not verdict.all()
    for i, q1 in enumerate(q1s):
        row = verdict[i]
        last = np.flatnonzero(row).max()  # feasible below the boundary, infeasible above
        assert row[: last + 1].all() and not row[last + 1 :].any(), (q1, row)
        found = 0.5 * (q2s[last] + q2s[last + 1])
        assert abs(found - finger_boundary(q1)) <= cell, (q1, found, finger_boundary(q1))
    # the infeasible poses say why: joint 2 cannot be driven one way
    bad = np.flatnonzero(~rep.feasible)
    assert all(rep.reason[p] is not None for p in bad)
    assert all(rep.reason[p] is None for p in np.flatnonzero(rep.feasible))
    # one at a time: tendon.check gives the same verdict and margin
    for p in range(0, len(rep.q), 7):
        one = tendon.check(rep.matrices[p])
        assert one.feasible == rep.feasible[p]
        assert abs(one.margin - rep.margin[p]) <= 1e-9 * max(1.0, abs(one.margin))
        assert one.rank == rep.rank[p]


def test_force_bounds_come_from_the_actuators(finger, coupled):
    rep = tendon.workspace(finger, samples=8)
    np.testing.assert_array_equal(rep.f_min, [0.0, 0.0, 0.0])
    np.testing.assert_allclose(rep.f_max, [20.0, 15.0, 30.0], rtol=1e-15)
    assert rep.summary["forces"] == "model"
    rep = tendon.workspace(coupled, samples=8)
    assert rep.summary["unactuated_tendons"] == []
    f0 = coupled.actuator_gainprm[0, 3] / coupled.actuator_acc0[0]  # force="-1": scale / acc0
    assert coupled.actuator_gainprm[0, 2] == -1.0
    # the motor: ctrl in [0, 5], gear -2, pulls up to 10 N
    np.testing.assert_allclose(rep.f_max, [f0, 25.0, 10.0], rtol=1e-12)
    assert 0.0 < f0 < 1e4


def test_capacity_and_reachability_agree_with_an_lp_on_the_finger(finger):
    rng = np.random.default_rng(7)
    # every tendon, the spring too; ext1 always pulls at least 6 N: some directions unreachable
    lo = np.array([0.0, 6.0, 0.0, 0.0])
    hi = np.array([20.0, 15.0, 30.0, 4.0])
    required = rng.uniform(-0.2, 0.2, (6, 2))
    rep = tendon.workspace(finger, samples=48, seed=3, forces=np.stack([lo, hi], 1), required=required)
    np.testing.assert_array_equal(rep.f_min, lo)
    assert rep.capacity.shape == (48, 2, 2) and rep.reachable.shape == (48, 6)
    unreachable = 0
    for p in range(48):
        a = rep.matrices[p]
        unreachable += assert_capacity_matches(rep.capacity[p], a, lo, hi)
        for r, tau in enumerate(required):
            s = lp_reach_slack(a, lo, hi, tau)
            if s is None or abs(s) > 1e-7:
                assert rep.reachable[p, r] == (s is not None and s > 0), (p, r, s)
    assert rep.reachable.any() and not rep.reachable.all()


def test_capacity_and_reachability_agree_with_an_lp_on_random_instances():
    rng = np.random.default_rng(26)
    poses, m, n = 40, 6, 3
    mats = rng.normal(size=(poses, m, n))
    mats[::5, :, 1] = np.abs(mats[::5, :, 1])  # joint 1 cannot be driven negative there
    lo = rng.uniform(0.0, 2.0, m)
    lo[0] = 0.0
    hi = lo + rng.uniform(0.5, 10.0, m)
    required = rng.normal(scale=2.0, size=(8, n))
    res = tendon._tendon.analyze_poses(mats, lo, hi, required)
    cap, reach = np.asarray(res["capacity"]), np.asarray(res["reachable"])
    assert cap.shape == (poses, n, 2) and reach.shape == (poses, 8)
    unreachable = 0
    for p in range(poses):
        unreachable += assert_capacity_matches(cap[p], mats[p], lo, hi)
        for r, tau in enumerate(required):
            s = lp_reach_slack(mats[p], lo, hi, tau)
            if s is None or abs(s) > 1e-7:
                assert reach[p, r] == (s is not None and s > 0), (p, r, s)
    assert unreachable > 0, "the instances include unreachable directions"
    assert reach.any() and not reach.all()


def test_sigma_min_and_dexterity_agree_with_lapack_on_badly_scaled_matrices():
    """The batch's sigma_min and tendon.dexterity's singular values (one-sided Jacobi) against
    LAPACK's SVD (numpy), on matrices whose rows and columns span four decades (where UD1's bias
    QP of m > n + 1 needs both of its formulations: each alone left clarabel at its iteration
    limit on one of these poses)."""
    rng = np.random.default_rng(3)
    for m, n in ((5, 4), (6, 3), (4, 4), (9, 4)):
        rows = 10.0 ** rng.uniform(-2, 2, size=(200, m, 1))
        cols = 10.0 ** rng.uniform(-2, 2, size=(200, 1, n))
        mats = rows * cols * rng.uniform(-1.0, 1.0, size=(200, m, n))
        res = tendon._tendon.analyze_poses(mats)
        ref = np.linalg.svd(mats, compute_uv=False)
        top = ref[:, 0]
        np.testing.assert_array_less(np.abs(res["sigma_min"] - ref[:, -1]), 1e-13 * top)
        # relative accuracy in the small σ as well (where a bidiagonal QR may lose digits)
        np.testing.assert_allclose(res["sigma_min"], ref[:, -1], rtol=1e-9)
        if m > n:
            for a, s in zip(mats[:40], ref[:40]):
                np.testing.assert_allclose(tendon.dexterity(a)["singular_values"], s, rtol=1e-9)


def test_blocked_directions_are_those_no_pull_drives():
    """The batch's blocked mask against scipy's HiGHS: A^T f = +-e_j, f >= 0 infeasible."""
    rng = np.random.default_rng(11)
    mats = rng.uniform(-1.0, 1.0, size=(60, 5, 4))
    mats[::4, :, 2] = np.abs(mats[::4, :, 2])  # joint 2 cannot be driven negative there
    mats[1::7] = rng.uniform(-1.0, 1.0, size=(len(mats[1::7]), 5, 4)) * [1, 1, 1, 0.0]
    res = tendon._tendon.analyze_poses(mats)
    mask = np.asarray(res["blocked"])
    assert mask.shape == (60, 4, 2) and mask.dtype == bool
    for p, a in enumerate(mats):
        for j in range(4):
            for side, sign in ((0, 1.0), (1, -1.0)):
                tau = np.zeros(4)
                tau[j] = sign
                lp = linprog(np.zeros(5), A_eq=a.T, b_eq=tau, bounds=[(0, None)] * 5, method="highs")
                assert mask[p, j, side] == (lp.status == 2), (p, j, sign, lp.status)
    feasible = np.asarray(res["feasible"])
    np.testing.assert_array_equal(feasible, ~mask.any(axis=(1, 2)))
    assert feasible.any() and not feasible.all()


# ---- equality-coupled joints ----


def coupled_positions(model, qa):
    """Full qpos for independent j1, j2 = qa, with j3, j4 following MuJoCo's polycoef
    (q_b - q0_b = c0 + c1 (q_a - q0_a)) worked out here independently of tendon.workspace."""
    q0 = model.qpos0.copy()
    q = q0.copy()
    adr = {n: int(model.jnt_qposadr[model.joint(n).id]) for n in ("j1", "j2", "j3", "j4")}
    q[adr["j1"]], q[adr["j2"]] = qa
    for e in range(model.neq):
        b, a = int(model.eq_obj1id[e]), int(model.eq_obj2id[e])
        c0, c1 = model.eq_data[e, :2]
        ab, aa = int(model.jnt_qposadr[b]), int(model.jnt_qposadr[a])
        q[ab] = q0[ab] + c0 + c1 * (q[aa] - q0[aa])
    return q


def lengths(model, data, qpos):
    data.qpos[:] = qpos
    mujoco.mj_fwdPosition(model, data)
    return data.ten_length.copy()


def test_coupled_joints_fold_into_the_joint_they_follow(coupled):
    rep = tendon.workspace(coupled, samples=24, seed=5)
    assert rep.joint_names == ["j1", "j2"]
    c = rep.summary["couplings"]
    assert c["j3"]["follows"] == "j2" and c["j3"]["equality"] == "pip_dip"
    assert c["j4"]["follows"] == "j2" and abs(c["j4"]["ratio"] - 0.7 * -0.5) < 1e-15
    data = mujoco.MjData(coupled)
    eq = int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)
    eps = 1e-6
    for p in range(len(rep.q)):
        qpos = coupled_positions(coupled, rep.q[p])
        # MuJoCo agrees that the followers sit on their constraints
        data.qpos[:] = qpos
        mujoco.mj_fwdPosition(coupled, data)
        rows = np.asarray(data.efc_type) == eq
        assert rows.sum() == 2 and np.max(np.abs(data.efc_pos[rows])) < 1e-12
        for k in range(2):
            step = np.zeros(2)
            step[k] = eps
            up = lengths(coupled, data, coupled_positions(coupled, rep.q[p] + step))
            dn = lengths(coupled, data, coupled_positions(coupled, rep.q[p] - step))
            fd = -(up - dn) / (2 * eps)  # A = -dL/dq along the coupled motion
            got = rep.matrices[p][:, k]
            assert np.max(np.abs(got - fd)) <= 1e-6 * np.max(np.abs(fd)), (p, k, got, fd)
    # the fold is not the unfolded matrix: j3 and j4 move the tendons
    plain = np.asarray(tendon.from_mujoco(coupled, data))
    assert plain.shape == (3, 4) and np.max(np.abs(plain[:, 2:])) > 1e-3


def test_a_non_linear_coupling_is_refused_by_name():
    xml = open(COUPLED).read().replace('polycoef="0.1 0.7 0 0 0"', 'polycoef="0.1 0.7 0.2 0 0"')
    model = mujoco.MjModel.from_xml_string(xml)
    with pytest.raises(ValueError, match=r"equality 'pip_dip'.*non-linear"):
        tendon.workspace(model, samples=4)


def test_a_follower_cannot_be_sampled(coupled):
    with pytest.raises(ValueError, match=r"joint 'j3' \(grid\) follows 'j2'"):
        tendon.workspace(coupled, grid={"j1": 3, "j3": 3})


# ---- heat maps, JSON, the CLI ----


def floats(e, *keys):
    return [float(e.get(k)) for k in keys]


def heat_map_parts(svg):
    """(cells, colour-bar rects, texts) of a heat map: the cells are the rects inside the plot
    frame (the project's heat map: 640 x 440 px, margins left 70, right 130, top 40, bottom 60),
    the colour bar the rects right of it."""
    root = ET.fromstring(svg)
    assert root.tag.endswith("svg")
    rects = [e for e in root.iter() if e.tag.endswith("rect")]
    inside = [r for r in rects if 70.0 - 1e-9 <= float(r.get("x", "0")) < 640.0 - 130.0]
    bar = [r for r in rects if float(r.get("x", "0")) >= 640.0 - 130.0]
    texts = [t.text or "" for t in root.iter() if t.tag.endswith("text")]
    return inside, bar, texts


def test_heat_maps_are_svg_with_one_cell_per_bin_and_a_legend(finger, tmp_path):
    rep = tendon.workspace(finger, samples=400, seed=2)
    for metric in ("feasible", "margin", "ud1", "capacity:+j2", "capacity:-j1"):
        path = tmp_path / f"{metric.replace(':', '_')}.svg"
        svg = rep.plot("j1", "j2", metric=metric, bins=(7, 5), path=str(path))
        assert path.read_text() == svg
        cells, bar, texts = heat_map_parts(svg)
        assert len(cells) == 7 * 5, metric
        corners = {tuple(round(v, 6) for v in floats(c, "x", "y")) for c in cells}
        assert len(corners) == 7 * 5  # one cell per bin, none twice
        widths = {round(float(c.get("width")), 6) for c in cells}
        heights = {round(float(c.get("height")), 6) for c in cells}
        assert len(widths) == 1 and len(heights) == 1
        assert len(bar) >= 10, "a colour bar as legend"
        joined = " ".join(texts)
        assert "j1" in joined and "j2" in joined
        # the legend spans the bins' means: their extremes are printed beside the bar
        values, label = rep.metric_values(metric)
        assert label in joined
        kx, ky = 7, 5
        lo, hi = rep.joint_ranges[0], rep.joint_ranges[1]
        ix = np.minimum(((rep.q[:, 0] - lo[0]) / (lo[1] - lo[0]) * kx).astype(int), kx - 1)
        iy = np.minimum(((rep.q[:, 1] - hi[0]) / (hi[1] - hi[0]) * ky).astype(int), ky - 1)
        means = [values[(ix == i) & (iy == j)].mean() for i in range(kx) for j in range(ky)]
        printed = []
        for t in texts:
            try:
                printed.append(float(t))
            except ValueError:
                pass
        for want in (max(means), min(means)):
            assert any(abs(v - want) <= 5e-4 * (1 + 1e-9) for v in printed), (metric, want, texts)
    # metric names as `tendon workspace --metric` takes them: a joint by name or by index
    for by_name, by_index, side in (("capacity:+j2", "capacity:+1", 0), ("capacity:-j1", "capacity:-0", 1)):
        values, label = rep.metric_values(by_name)
        np.testing.assert_array_equal(values, rep.metric_values(by_index)[0])
        np.testing.assert_array_equal(values, rep.capacity[:, int(by_index[-1]), side])
        assert label == f"capacity {by_name[9]}{by_name[10:]} (N·m)"
    assert rep.metric_values("feasible")[1] == "feasible fraction"
    with pytest.raises(ValueError, match="no joint named 'j9'"):
        rep.plot("j1", "j9")
    with pytest.raises(ValueError, match="unknown metric"):
        rep.plot("j1", "j2", metric="speed")
    with pytest.raises(ValueError, match="no joint named 'j9'"):
        rep.plot("j1", "j2", metric="capacity:+j9")


def test_to_json_and_the_jsonl_round_trip_through_the_cli(finger, tmp_path, tendon_bin):
    required = [[0.05, 0.0], [0.0, -0.05]]
    rep = tendon.workspace(finger, samples=120, seed=9, required=required)
    doc = json.loads(rep.to_json())
    assert doc["summary"] == rep.summary and len(doc["poses"]) == 120
    path = tmp_path / "poses.jsonl"
    rep.write_jsonl(str(path))
    lines = path.read_text().splitlines()
    assert len(lines) == 120
    first = json.loads(lines[0])
    for key in ("matrix", "q", "joint_names", "tendon_names", "f_min", "f_max", "required"):
        assert key in first, key
    np.testing.assert_array_equal(first["matrix"], rep.matrices[0])
    # the blocked directions: in the lines, and as `tendon check --batch` finds them per pose
    assert [json.loads(line)["blocked"] for line in lines] == rep.blocked
    assert any(rep.blocked) and all(bool(b) != f for b, f in zip(rep.blocked, rep.feasible))
    check = subprocess.run(
        [tendon_bin, "check", "--batch", str(path)], capture_output=True, text=True
    )
    assert check.returncode in (0, 1), check.stderr
    per_pose = [json.loads(line) for line in check.stdout.splitlines()][:120]
    assert [r["blocked"] for r in per_pose] == rep.blocked
    out = subprocess.run(
        [tendon_bin, "workspace", str(path), "--out", str(tmp_path / "cli")],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    cli = json.loads((tmp_path / "cli" / "summary.json").read_text())
    for key in ("feasible_fraction", "direction_fraction", "ud1_mean", "ud1_min"):
        assert key in cli
        np.testing.assert_allclose(cli[key], rep.summary[key], rtol=1e-12)


def run_module(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "tendon.mujoco", *args], capture_output=True, text=True, cwd=cwd
    )


def test_python_m_tendon_mujoco_workspace_writes_summary_poses_and_heat_maps(tmp_path):
    out = tmp_path / "ws"
    res = run_module("workspace", FINGER, "--samples", "300", "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert res.stderr == ""
    summary = json.loads((out / "summary.json").read_text())
    assert summary["poses"] == 300 and summary["unactuated_tendons"] == ["spring"]
    assert len((out / "poses.jsonl").read_text().splitlines()) == 300
    for metric in ("feasible", "margin", "ud1"):
        ET.parse(out / f"heatmap_{metric}_j1_j2.svg")
    rep = tendon.workspace(FINGER, samples=300)
    assert summary == rep.summary


@pytest.mark.parametrize(
    "args, message",
    [
        (["--samples", "10", "--plot", "j1,nope"], "no joint named 'nope'"),
        (["--grid", "j1=3,j7=4"], "no joint named 'j7'"),
        (["--grid", "j1=x"], "--grid entry 'j1=x' is not JOINT=K"),
        ([], "give --samples N or --grid"),
    ],
)
def test_the_module_cli_refuses_bad_input_in_one_line(tmp_path, args, message):
    out = tmp_path / "ws"
    res = run_module("workspace", FINGER, *args, "--out", str(out))
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], res.stderr
    assert not out.exists(), "nothing is written"
    res = run_module("workspace", str(tmp_path / "missing.xml"), "--samples", "3", "--out", str(out))
    assert res.returncode == 2 and "no such model file" in res.stderr
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody><body><joint type='hinge'/></worldbody></mujoco>")
    res = run_module("workspace", str(bad), "--samples", "3", "--out", str(out))
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1, res.stderr
    assert str(bad) in res.stderr and not out.exists()


# ---- bad input from Python ----

NO_JOINTS = """<mujoco><worldbody><site name="a" pos="0 0 0"/>
<body><freejoint/><geom size="0.01"/><site name="b" pos="0 0 0.1"/></body></worldbody>
<tendon><spatial><site site="a"/><site site="b"/></spatial></tendon></mujoco>"""
NO_TENDONS = """<mujoco><worldbody><body><joint range="-1 1"/><geom size="0.01"/></body>
</worldbody></mujoco>"""


@pytest.mark.parametrize(
    "xml, message", [(NO_TENDONS, "no tendons"), (NO_JOINTS, "no hinge or slide")]
)
def test_the_module_cli_refuses_models_without_tendons_or_joints(tmp_path, xml, message):
    model, out = tmp_path / "m.xml", tmp_path / "ws"
    model.write_text(xml)
    res = run_module("workspace", str(model), "--samples", "3", "--out", str(out))
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 2 and len(lines) == 1 and message in lines[0], res.stderr
    assert not out.exists(), "nothing is written"


def test_the_module_cli_refuses_an_out_that_is_a_file(tmp_path):
    out = tmp_path / "ws"
    out.write_text("x")
    res = run_module("workspace", FINGER, "--samples", "3", "--out", str(out))
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 2 and len(lines) == 1, res.stderr
    assert "--out" in lines[0] and "not a directory" in lines[0], res.stderr
    assert out.read_text() == "x"


def test_bad_input_raises_one_line_value_errors(finger):
    def refused(match, *args, model=finger, **kw):
        with pytest.raises(ValueError, match=match) as e:
            tendon.workspace(model, *args, **kw)
        assert "\n" not in str(e.value)

    refused("no tendons", samples=3, model=mujoco.MjModel.from_xml_string(NO_TENDONS))
    refused("no hinge or slide", samples=3, model=mujoco.MjModel.from_xml_string(NO_JOINTS))
    refused("no joint named 'j5'", grid={"j1": 3, "j5": 2})
    refused("no joint named 'wrist'", samples=3, joints=["wrist"])
    refused(r"forces has shape \(3,\) but the model has 4 tendons", samples=3, forces=[1, 2, 3])
    refused(r"f_min > f_max for tendon 'ext1' \(5.0 > 2.0\)", samples=3,
            forces=[[0, 1], [5, 2], [0, 1], [0, 1]])
    refused("f_min of tendon 'flex' is -1.0", samples=3, forces=[[-1, 1], [0, 2], [0, 1], [0, 1]])
    refused("either samples=N or grid", samples=3, grid={"j1": 2})
    refused("either samples=N or grid")
    refused("samples must be an integer >= 1", samples=0)
    refused("grid count of joint 'j1'", grid={"j1": 0})
    refused("required has shape", samples=3, required=[[1.0, 2.0, 3.0]])
    refused("required torques need tendon force bounds", samples=3, forces=None, required=[[0, 0]])
    refused("forces must be 'model'", samples=3, forces="muscles")
