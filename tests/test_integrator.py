"""The exponential integrator's building blocks and its fallback path."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad_vec
from scipy.linalg import expm

from vbicheck.case import load_case
from vbicheck.core import crossing as cx
from vbicheck.core.amplification import amplification, statics
from vbicheck.core.settings import resolve


def test_harmonic_gain_matches_quadrature():
    # psi = int_0^h exp(lam (h - t)) exp(i w t) dt, including an undamped mode at resonance
    lam = np.array([[-0.4 + 20j], [0.0 + 150j], [-30.0 - 5j]])
    iw = np.array([[20j, 150j, 0.0, 630j]])
    h = 0.005
    got = cx._harmonic_gain(lam, iw, h)
    for i in range(lam.shape[0]):
        for k in range(iw.shape[1]):
            li, wk = lam[i, 0], iw[0, k]
            ref = quad_vec(lambda t, li=li, wk=wk: np.exp(li * (h - t)) * np.exp(wk * t), 0, h)[0]
            assert got[i, k] == pytest.approx(ref, rel=1e-10, abs=1e-16)


def test_direct_gain_matches_the_eigen_form():
    rng = np.random.default_rng(0)
    a = rng.normal(size=(6, 6)) - 3 * np.eye(6)
    b = rng.normal(size=(6, 1)).astype(complex)
    iw = np.array([0.7j, 3.0j])
    h = 0.01
    lam, v = np.linalg.eig(a)
    eig = v @ (cx._harmonic_gain(lam[:, None], iw[None, :], h) * (np.linalg.inv(v) @ b))
    np.testing.assert_allclose(cx._direct_gain(a, h, iw, np.repeat(b, 2, axis=1)), eig, rtol=1e-9)
    e = expm(a * h)
    const = cx._direct_gain(a, h, np.zeros(1), b.real)[:, 0].real
    np.testing.assert_allclose(const, np.linalg.solve(a, (e - np.eye(6)) @ b.real[:, 0]), rtol=1e-9)


def test_fallback_for_ill_conditioned_eigenbases_gives_the_same_answer(examples_dir, monkeypatch):
    case = load_case(examples_dir / "example-2-defaults.toml")
    res = resolve(case.bridge, case.vehicle, case.roughness, np.array([35.0]), case.settings)
    ref = statics(case.bridge, case.vehicle)
    normal = cx.analyse_crossing(
        case.bridge, case.vehicle, case.roughness, 35.0, case.settings, res
    )
    monkeypatch.setattr(cx, "MAX_EIGENBASIS_CONDITION", 0.0)  # every step takes the fallback
    direct = cx.analyse_crossing(
        case.bridge, case.vehicle, case.roughness, 35.0, case.settings, res
    )
    a, b = amplification(normal, ref, 2e-6, 1.0), amplification(direct, ref, 2e-6, 1.0)
    assert b.daf == pytest.approx(a.daf, rel=1e-3)  # fallback skips the dense output only
    # same states; the peaks differ only through the denser sampling of the normal path
    assert b.max_rms_deflection == pytest.approx(a.max_rms_deflection, rel=1e-4)
    assert b.max_rms_axle_force[0] == pytest.approx(a.max_rms_axle_force[0], rel=1e-4)


def test_time_grid_has_nodes_at_axle_events():
    from vbicheck.core.bridge import Bridge
    from vbicheck.core.vehicle import moving_forces

    t = cx.time_grid(Bridge(40.0, 1e4, 1e11), moving_forces([1.0, 1.0], [0.0, 3.0]), 10.0, 0.01)
    for event in (0.0, 0.3, 4.0, 4.3):
        assert np.min(np.abs(t - event)) < 1e-12
    assert np.diff(t).max() <= 0.01 + 1e-12 and t[-1] == pytest.approx(4.3)


def test_the_most_frequent_step_rotations_are_whole_arrays_with_the_same_products():
    # the step loop multiplies each state by its step's rotation: for the ROTATION_ARRAYS
    # most frequent step lengths a whole (states x cases) array (one pass), for the rest
    # the row (one pass per state); the product must be the row's, bit for bit
    from vbicheck.core.crossing import ROTATION_ARRAYS, _rotation_arrays

    rng = np.random.default_rng(3)
    rows = np.exp(1j * rng.uniform(-3.0, 3.0, (4, 37)))
    which = np.array([2] * 9 + [0] * 5 + [3] * 2 + [1])  # length 2 most often, then 0
    out = _rotation_arrays(rows, which, 6)
    whole = set([2, 0, 3, 1][:ROTATION_ARRAYS])  # the lengths by how often steps take them
    assert len(out) == 4 and 0 < ROTATION_ARRAYS < 4
    assert [o.shape for o in out] == [(6, 37) if d in whole else (37,) for d in range(4)]
    assert all(out[d].flags.c_contiguous for d in whole)
    state = rng.standard_normal((6, 37)) + 1j * rng.standard_normal((6, 37))
    for d in range(4):
        assert np.array_equal(state * out[d], state * rows[d])
        assert np.array_equal(out[d] if out[d].ndim == 1 else out[d][5], rows[d])
