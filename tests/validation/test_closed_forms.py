"""Closed forms: beam frequencies, static deflection and moment, a moving constant force."""

from __future__ import annotations

import numpy as np
import pytest

from vbicheck.core import bridge as bm
from vbicheck.core.bridge import Bridge
from vbicheck.validation import (
    closed_form_items,
    fd_beam_frequencies,
    moving_force_daf,
    moving_force_daf_series,
)

PAPER = Bridge(40.0, 12000.0, 1.275e11, 0.02)


def test_frequencies_formula_against_finite_differences():
    # Independent discretisation of EI w'''' = m w'' (600 nodes): its O(h^2) error is
    # 2.3e-6 / 9.1e-6 / 2.1e-5 for modes 1 / 2 / 3 (observed); tolerance 2.4x the largest
    fd = fd_beam_frequencies(PAPER, modes=3)
    np.testing.assert_allclose(bm.natural_frequencies(PAPER, 3), fd, rtol=5e-5)


def test_fundamental_frequency_of_the_paper_bridge():
    # method notes Section 3: f1 ~ 3.2 Hz, omega1 ~ 20.1 rad/s
    f1 = bm.natural_frequencies(PAPER, 1)[0] / (2 * np.pi)
    assert f1 == pytest.approx(3.2001, abs=1e-4)


def test_static_deflection_one_axle():
    # P L^3 / 48 EI with P = 392.4 kN: 4.10 mm (method notes Section 2)
    d = bm.static_midspan_deflection(PAPER, [392.4e3], [0.0])
    assert d == pytest.approx(392.4e3 * 40**3 / (48 * 1.275e11), rel=1e-12)
    assert d == pytest.approx(4.10e-3, abs=0.005e-3)


def test_static_deflection_two_axles_is_maximised_over_position():
    # Paper Section 4.2.1: 4.10 mm for two 196 kN axles 2 m apart; the beam
    # formula's maximum is with the axles symmetric about mid-span (4.088 mm).
    d = bm.static_midspan_deflection(PAPER, [196.2e3, 196.2e3], [0.0, 2.0])
    b = 19.0
    assert d == pytest.approx(2 * 196.2e3 * b * (3 * 40**2 - 4 * b**2) / (48 * 1.275e11), rel=1e-12)


@pytest.mark.parametrize("spacing, expected_mm", [(2.0, 4.09), (4.0, 4.04), (6.0, 3.97)])
def test_static_deflection_for_the_paper_spacings(spacing, expected_mm):
    # method notes Section 2: the beam formula gives 4.09 / 4.04 / 3.97 mm
    d = bm.static_midspan_deflection(PAPER, [196.2e3, 196.2e3], [0.0, spacing])
    assert d * 1e3 == pytest.approx(expected_mm, abs=0.005)


def test_modal_series_converges_to_the_exact_influence_line():
    x = np.linspace(0, 40, 81)
    modes = 400
    phi_mid = bm.mode_shapes(PAPER, np.array(20.0), modes)
    w = bm.natural_frequencies(PAPER, modes)
    series = (bm.mode_shapes(PAPER, x, modes) * phi_mid * bm.modal_mass_inverse(PAPER) / w**2).sum(
        -1
    )
    # truncation error of sum 1/i^4 beyond 400 modes is ~1e-8 relative
    np.testing.assert_allclose(
        series, bm.midspan_deflection_influence(PAPER, x), rtol=1e-6, atol=1e-18
    )


def test_moving_force_daf_at_alpha_one():
    # Frýba Ch. 1: (96/pi^4)(pi/2) = 1.5481 at alpha = 1, reached as the force leaves.
    assert moving_force_daf_series(1.0) == pytest.approx(96 / np.pi**4 * np.pi / 2, rel=1e-6)
    # vbicheck against the series: observed 7e-6 relative (peak sampling and the
    # frozen-step error); the same 5e-5 as below
    assert moving_force_daf(PAPER, 1.0) == pytest.approx(moving_force_daf_series(1.0), rel=5e-5)
    assert moving_force_daf(PAPER, 1.0) == pytest.approx(1.5481, abs=5e-5)  # printed digits


@pytest.mark.parametrize("alpha", [0.1, 0.25, 0.5, 0.62])
def test_moving_force_against_the_series(alpha):
    # tolerance: peak sampling and the frozen-step error of the integrator, observed
    # 7e-6 / 2.1e-5 / 2.2e-5 / 1.5e-5 relative at alpha 0.1 / 0.25 / 0.5 / 0.62: 2.3x the largest
    assert moving_force_daf(PAPER, alpha) == pytest.approx(moving_force_daf_series(alpha), rel=5e-5)


def test_moving_force_many_mode_maximum():
    # method notes Section 4: the many-mode maximum over alpha is about 1.732 near alpha ~ 0.62
    alphas = np.linspace(0.55, 0.7, 16)
    values = [moving_force_daf_series(a) for a in alphas]
    k = int(np.argmax(values))
    assert values[k] == pytest.approx(1.732, abs=2e-3)
    assert alphas[k] == pytest.approx(0.62, abs=0.03)


def test_closed_form_items_all_pass():
    assert all(item.passed for item in closed_form_items())
