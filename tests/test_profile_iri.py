"""IRI (golden car, ASTM E1926 / Sayers): published reference values and closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from vbicheck.core import iri


def _bump(dx: float = 0.25, length: float = 30.0) -> tuple[np.ndarray, np.ndarray]:
    x = np.arange(0.0, length + 1e-9, dx)
    y = np.where(x < 1, 0, np.where(x <= 3, x - 1, np.where(x <= 5, 5 - x, 0))) * 10.0
    return x, y


#: World Bank bump test: cumulative IRI from 0 to x of the triangular bump above (peak 20
#: elevation units, dx = 0.25 m, no moving average, zero initial state). Sayers, Gillespie &
#: Paterson (1986), "Guidelines for conducting and calibrating road roughness measurements",
#: World Bank Technical Paper 46 (document 851131468160775725), printed pp. 41-42, as
#: transcribed in gislas3/quartercar tests/test_roadprofile.py. Values printed to 5 decimals.
BUMP_TABLE = {1.25: 0.44424, 1.5: 1.46822, 2.0: 3.77380, 2.5: 4.80554, 3.0: 4.75180,
              4.75: 7.84294, 5.0: 7.82931, 7.5: 5.98287, 10.0: 5.08670, 15.0: 3.71304,
              20.0: 2.95143, 25.0: 2.41392, 30.0: 2.04955}


def test_world_bank_bump_table():
    _, y = _bump()
    r = iri.rectified_slope(y, 0.25, moving_average=False)
    cumulative = np.cumsum(r) / np.arange(1, r.size + 1)
    for x, ref in BUMP_TABLE.items():
        # the table prints 5 decimals (+-0.5e-5); the largest difference seen is 0.65e-5
        # (at 5.0 m), within the table's own rounding plus its single-precision arithmetic
        assert cumulative[int(round(x / 0.25)) - 1] == pytest.approx(ref, abs=1e-5), x


def test_transition_matrices_match_the_published_coefficients():
    # Sayers' ST and PR for dx = 0.25 m (as printed in rroad R/iri.R and michalsorel/iri,
    # 7 significant digits)
    st_ref = np.array([
        [0.9966071, 1.091514e-2, -2.083274e-3, 3.190145e-4],
        [-0.5563044, 0.9438768, -0.8324718, 5.064701e-2],
        [2.153176e-2, 2.126763e-3, 0.7508714, 8.221888e-3],
        [3.335013, 0.3376467, -39.12762, 0.4347564]])
    pr_ref = np.array([5.476107e-3, 1.388776, 0.2275968, 35.79262])
    st, pr = iri.transition(0.25)
    np.testing.assert_allclose(st, st_ref, rtol=2e-6, atol=1e-9)  # 7 printed digits
    np.testing.assert_allclose(pr[1:], pr_ref[1:], rtol=2e-6)
    # PR1 as printed differs in its 5th digit (5.476107e-3 against 5.476206e-3 from
    # A^-1 (ST - I) B); rroad's 0.1 m PR1 shows the same kind of slip. The computed value is
    # the one that reproduces the World Bank table above to 1e-5.
    assert pr[0] == pytest.approx(pr_ref[0], rel=2e-5)


def test_modal_filter_equals_the_step_by_step_recursion():
    rng = np.random.default_rng(2)
    dx = 0.05
    y = np.cumsum(rng.normal(0, 1e-3, 3000))
    fast = iri.rectified_slope(y, dx)
    k = 5  # round(0.25 / 0.05)
    s = (y[k:] - y[:-k]) / (k * dx)
    lead = int(round(11 / dx))
    s0 = (y[lead] - y[0]) / (lead * dx)
    st, pr = iri.transition(dx)
    x = np.array([s0, 0.0, s0, 0.0])
    slow = []
    for si in s:
        x = st @ x + pr * si
        slow.append(abs(x[0] - x[2]))
    np.testing.assert_allclose(fast, slow, rtol=1e-9, atol=1e-12 * np.max(slow))


def test_flat_and_inclined_profiles_give_zero():
    x = 0.1 * np.arange(2000)
    assert iri.iri(np.zeros_like(x), 0.1).overall == 0.0
    # a constant grade: the 11 m initial slope is the steady state, so nothing moves
    assert iri.iri(0.03 * x + 2.0, 0.1).overall == pytest.approx(0.0, abs=1e-9)


def test_iri_scales_linearly_with_amplitude_and_segments_average():
    rng = np.random.default_rng(4)
    y = np.cumsum(rng.normal(0, 2e-4, 8001))
    a = iri.iri(y, 0.025, segment=50.0)
    b = iri.iri(3.0 * y, 0.025, segment=50.0)
    assert b.overall == pytest.approx(3.0 * a.overall, rel=1e-12)
    np.testing.assert_allclose(b.values, 3.0 * a.values, rtol=1e-12)
    assert a.starts.tolist() == [0.0, 50.0, 100.0, 150.0]
    # 8001 samples less the moving-average base (k = 10) give 7991 steps, ending at
    # 0.025 ... 199.775 m: the last segment holds 1991 of them; the step-weighted mean of
    # the segments is the overall value
    counts = np.array([2000, 2000, 2000, 1991])
    assert (a.values * counts).sum() / counts.sum() == pytest.approx(a.overall, rel=1e-12)
    assert a.moving_average == 0.25


def test_sinusoid_closed_form():
    # a long sinusoid y = A sin(2 pi x / L): after the start transient the rectified slope is
    # |H(f)| A (2 pi / L) |cos|, mean (2/pi) |H| A 2 pi / L, with H the golden car's response
    # of z_s' - z_u' to the input slope at f = v / L (no moving average, L = 10 m).
    a_amp, lam, dx = 0.01, 10.0, 0.05
    x = dx * np.arange(int(2000 / dx) + 1)
    y = a_amp * np.sin(2 * np.pi * x / lam)
    r = iri.rectified_slope(y, dx, moving_average=False)
    A, B = iri.golden_car()
    w = 2 * np.pi * iri.SPEED / lam
    h = np.array([-1.0, 0, 1.0, 0]) @ np.linalg.solve(1j * w * np.eye(4) - A, B)
    # the forward-difference input slope carries the gain sinc(dx / L) and a half-step lag
    gain = abs(h) * np.sinc(dx / lam)
    expected = (2 / np.pi) * gain * a_amp * 2 * np.pi / lam
    tail = r[int(200 / dx):]  # 200 m: the body mode (decay 2.6/s) has died out (e^-23)
    assert tail.mean() == pytest.approx(expected, rel=2e-3)  # sampling of |cos| at 200 points
