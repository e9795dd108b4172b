"""tendon.dexterity and tendon.spherical_dexterity."""

import numpy as np
import pytest

import tendon


def test_isotropic_jacobian_has_unit_dexterity():
    s = np.sqrt(3) / 2
    j = np.array([[1, 0], [-0.5, s], [-0.5, -s]])
    d = tendon.dexterity(j)
    assert d["ud1"] == pytest.approx(1.0)
    assert np.allclose(d["h"], 1 / np.sqrt(3))


def test_batch_matches_single_and_numpy_svd():
    rng = np.random.default_rng(1)
    js = rng.normal(size=(20, 4, 3))
    d = tendon.dexterity(js)
    assert d["ud1"].shape == (20,) and d["h"].shape == (20, 4)
    for k in range(20):
        one = tendon.dexterity(js[k])
        assert one["ud1"] == pytest.approx(d["ud1"][k])
        assert np.allclose(np.linalg.svd(js[k], compute_uv=False), d["singular_values"][k])
        # ĥ spans the null space of Jᵀ.
        assert np.allclose(js[k].T @ d["h"][k], 0, atol=1e-12)


def test_spherical_inversion_and_errors():
    a = tendon.spherical_dexterity(1.024091, 1.100127, global_=True, samples_drawn=3000)
    s = 1.024091**2 + 1.100127**2
    b = tendon.spherical_dexterity(1.024091 / s, 1.100127 / s, global_=True, samples_drawn=3000)
    assert a["ud_g"] == pytest.approx(b["ud_g"], rel=1e-12)
    assert a["samples"] == b["samples"] > 0
    with pytest.raises(ValueError, match="more tendons than joints"):
        tendon.dexterity(np.eye(3))
    with pytest.raises(ValueError, match="l_b"):
        tendon.spherical_dexterity(-1.0, 1.0)
