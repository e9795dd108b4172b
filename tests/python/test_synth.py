"""tendon.synthesize / tendon.synthesize_report: Ludvig's Algorithm 4, Steps 4-6."""

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import tendon

STRUCTURES = [
    [[1, 1, 1], [-1, 1, 1], [0, -1, 1], [0, 0, -1]],
    [[1, 1, 1], [-1, 0, 0], [0, -1, 0], [0, 0, -1]],
    [[1, 0, 0], [-1, 0, 0], [1, 1, 0], [-1, -1, 0], [1, 1, 1], [-1, -1, -1]],
]


def config(**filters):
    return {
        "structures": {"matrices": STRUCTURES},
        "filters": filters,
        "mechanism": {
            "link_lengths": [0.045, 0.03, 0.025],
            "joint_ranges": [[0.0, 1.5708]] * 3,
            "samples_per_joint": 2,
            "max_radius": [0.010, 0.008, 0.006],
        },
        "task": {"kind": "fingertip_force", "force": 10.0},
        "tendons": {"max_force": 400.0},
    }


def test_dict_config_returns_ranked_designs_with_numpy_matrices():
    designs = tendon.synthesize(config())
    assert [d["rank"] for d in designs] == [1, 2, 3]
    for d in designs:
        a, r = d["matrix"], d["radii"]
        assert isinstance(a, np.ndarray) and a.shape == (d["tendons"], 3)
        assert d["structure"].dtype == np.int8
        # A = sign pattern * radii, radii from the catalogue (or 0: no pulley).
        np.testing.assert_allclose(a, d["structure"] * r)
        assert set(np.round(r[r > 0] * 1000).astype(int)) <= {4, 5, 6, 8, 10}
        assert d["peak_force"] == pytest.approx(d["tendon_peak_forces"].max(), rel=2e-2)
        assert d["ud1"] is not None and d["ud1"] > 0  # every m (issue 14: eq 26 and its extension)
    scores = [d["score"] for d in designs]
    assert scores == sorted(scores)
    assert len(tendon.synthesize(config(), top=1)) == 1


def test_toml_string_and_path_give_the_same_designs(tmp_path):
    toml = """
[structures]
matrices = [[[1, 1, 1], [-1, 0, 0], [0, -1, 0], [0, 0, -1]]]
[mechanism]
link_lengths = [0.045, 0.03, 0.025]
joint_ranges = [[0.0, 1.5708], [0.0, 1.5708], [0.0, 1.5708]]
samples_per_joint = 2
[task]
kind = "torque_box"
torque_min = [-0.5, -0.3, -0.2]
torque_max = [0.5, 0.3, 0.2]
"""
    a = tendon.synthesize(toml)
    path = tmp_path / "design.toml"
    path.write_text(toml)
    b = tendon.synthesize(str(path))
    c = tendon.synthesize(path)
    assert len(a) == 1
    for x in (b, c):
        np.testing.assert_array_equal(a[0]["radii"], x[0]["radii"])
        assert a[0]["peak_force"] == x[0]["peak_force"]


def test_report_counts_and_files(tmp_path):
    rep = tendon.synthesize_report(config(max_pulleys=9), out=str(tmp_path), top=2)
    stages = {s["name"]: s for s in rep["filters"]}
    assert stages["input"]["passed"] == 3
    assert stages["pulley_budget"]["passed"] == 2  # the 3x6 has 12 pulleys
    assert stages["pulley_budget"]["passed_by_tendons"] == {"4": 2}
    assert not stages["symmetry"]["enabled"]
    assert len(rep["designs"]) == 2
    on_disk = json.loads((tmp_path / "report.json").read_text())
    assert [d["id"] for d in on_disk["designs"]] == [d["id"] for d in rep["designs"]]
    svgs = sorted(p.name for p in tmp_path.glob("*.svg"))
    assert len(svgs) == 2
    for name in svgs:
        root = ET.parse(tmp_path / name).getroot()
        assert root.tag.endswith("svg")
    assert "| 1 |" in (tmp_path / "report.md").read_text()


def test_bad_configs_raise_value_error_naming_the_key():
    bad = config()
    bad["task"]["force"] = -2.0
    with pytest.raises(ValueError, match="task.force"):
        tendon.synthesize(bad)
    bad = config()
    bad["pulleys"] = {"radii": [0.004], "colour": "red"}
    with pytest.raises(ValueError, match="pulleys.colour"):
        tendon.synthesize(bad)
    with pytest.raises(ValueError, match="mechanism"):
        tendon.synthesize('[task]\nkind = "fingertip_force"\nforce = 1.0\n')
    with pytest.raises(ValueError):
        tendon.synthesize(42)
