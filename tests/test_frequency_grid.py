"""The default spatial-frequency grid: dense bands where a lightly damped mode resonates.

Closed forms: a one-DOF vehicle's natural frequency and damping ratio; the integral of a
Lorentzian resonance peak (the shape |H|^2 of a lightly damped mode takes near its
resonance) against its arctangent antiderivative."""

from __future__ import annotations

import numpy as np
import pytest

from vbicheck.core import vehicle as vm
from vbicheck.core.bridge import Bridge
from vbicheck.core.settings import (
    AnalysisSettings,
    frequency_grid,
    resolve,
    resonance_bands,
)
from vbicheck.core.surface import Roughness

BAND = (0.06, 18.0)


def test_modal_damping_of_a_sprung_mass_is_the_closed_form():
    m, k, c = 20000.0, 8.0e5, 2.0e4
    w, zeta = vm.modal_damping(vm.sprung_mass(m, k, c))
    assert w == pytest.approx([np.sqrt(k / m)], rel=1e-12)
    assert zeta == pytest.approx([c / (2.0 * np.sqrt(k * m))], rel=1e-12)


def test_an_overdamped_mode_has_no_band():
    v = vm.sprung_mass(20000.0, 8.0e5, 1.0e7)  # zeta = 1.25: real eigenvalues
    assert vm.modal_damping(v)[0].size == 0
    assert resonance_bands(v, np.array([20.0]), BAND, 32.0) == ()


def test_a_band_covers_the_resonance_at_every_speed_with_two_over_zeta_per_efold():
    m, k = 20000.0, 8.0e5
    zeta = 0.01
    v = vm.sprung_mass(m, k, 2.0 * zeta * np.sqrt(k * m))
    w = np.sqrt(k / m)
    speeds = np.array([15.0, 35.0])
    (lo, hi, ratio), = resonance_bands(v, speeds, BAND, 32.0)
    # four nodes across the half-power band (2 zeta wide): 2 / zeta per e-fold
    assert ratio == pytest.approx(2.0 / zeta / 32.0)
    # the peak at w / v for each speed, with 0.1 + 5 zeta e-folds either side
    margin = np.exp(0.1 + 5 * zeta)
    assert lo == pytest.approx(w / 35.0 / margin) and hi == pytest.approx(w / 15.0 * margin)
    # damped more than 2/32: no band (6.25 % gives 32 per e-fold, the base's)
    stiff = vm.sprung_mass(m, k, 2.0 * 0.07 * np.sqrt(k * m))
    assert resonance_bands(stiff, speeds, BAND, 32.0) == ()
    # 5 %, which two nodes across the band (1 / zeta, before December 22) left unbanded
    assert len(resonance_bands(vm.sprung_mass(m, k, 2.0 * 0.05 * np.sqrt(k * m)),
                               speeds, BAND, 32.0)) == 1


def test_the_grid_is_denser_by_the_ratio_inside_a_band_and_integrates_exactly():
    dense = ((0.5, 1.5, 3.0),)
    nodes, weights = frequency_grid(BAND, 183, 0.0, dense=dense)
    assert weights.sum() == pytest.approx(BAND[1] - BAND[0], rel=1e-12)
    assert np.sum(weights * nodes**3) == pytest.approx((BAND[1] ** 4 - BAND[0] ** 4) / 4,
                                                       rel=1e-9)
    u = np.log(nodes)
    inside = np.sum((nodes > 0.5) & (nodes < 1.5)) / np.log(3.0)
    outside = np.sum(nodes < 0.5) / np.log(0.5 / 0.06)
    assert inside / outside == pytest.approx(3.0, rel=0.1)  # panels of 4 nodes round it
    assert np.all(np.diff(u) > 0)


@pytest.mark.parametrize("zeta", [0.02, 0.01])
def test_a_banded_grid_resolves_a_resonance_peak_the_base_grid_misses(zeta):
    # |H|^2 of a mode near resonance: 1 / ((x - x0)^2 + (zeta x0)^2), whose integral is
    # (atan((b - x0) / g) - atan((a - x0) / g)) / g with g = zeta x0
    x0 = 1.3
    g = zeta * x0

    def exact(a, b):
        return (np.arctan((b - x0) / g) - np.arctan((a - x0) / g)) / g

    def quad(nodes, weights):
        return np.sum(weights / ((nodes - x0) ** 2 + g**2))

    from vbicheck.core.settings import RESONANCE_POINTS

    m = np.exp(0.1 + 5 * zeta)
    dense = ((x0 / m, x0 * m,
              (RESONANCE_POINTS / zeta) / (183 / np.log(BAND[1] / BAND[0]))),)
    base_error = abs(quad(*frequency_grid(BAND, 183)) / exact(*BAND) - 1)
    banded_error = abs(quad(*frequency_grid(BAND, 183, dense=dense)) / exact(*BAND) - 1)
    # observed for zeta = 2 % / 1 %: base 3.1e-2 / 0.23, banded (RESONANCE_POINTS = 2,
    # four points across the half-power band) 4.2e-4 / 3.8e-4; with two points across it
    # (1 / zeta, before December 22) 2.9e-3 / 2.0e-2, which fails here; 3 / zeta would give
    # 2e-5 for 50 % more nodes in the bands
    assert banded_error < 1e-3
    assert banded_error < base_error / 50


def test_the_default_resolution_bands_the_bridge_modes_and_a_given_count_is_uniform():
    bridge = Bridge(span=40.0, mass_per_length=12000.0, flexural_rigidity=1.275e11,
                    damping_ratio=0.02)
    vehicle = vm.sprung_mass(40000.0, 2.0e6, 1.2e5)  # zeta = 0.21: no vehicle band
    res = resolve(bridge, vehicle, Roughness(), np.array([15.0, 35.0]), AnalysisSettings())
    base = res.frequency_points / np.log(res.band[1] / res.band[0])
    # 2 % damping: 2 / zeta = 100 per e-fold
    bridge_bands = [b for b in res.dense_bands if b[2] == pytest.approx(100.0 / base)]
    assert len(bridge_bands) == len(res.dense_bands) >= 1
    f1 = float(bridge.frequencies(1)[0])
    lo, hi, _ = bridge_bands[0]
    assert lo < f1 / 35.0 and hi > f1 / 15.0  # the first mode's resonance at both speeds
    # a given frequency_points is a uniform grid: no bands
    given = resolve(bridge, vehicle, Roughness(), np.array([15.0, 35.0]),
                    AnalysisSettings(frequency_points=300))
    assert given.dense_bands == () and given.frequency_points == 300


def test_the_json_states_the_nodes_the_quadrature_evaluates(example2_result):
    from vbicheck.core.settings import analysis_grid

    settings = example2_result.to_json_dict()["settings"]
    case = example2_result.case
    nodes = analysis_grid(example2_result.resolution, case.vehicle, case.settings.axle_roughness)
    assert settings["frequency_nodes"] == nodes[0].size > settings["frequency_points"]
    assert settings["dense_bands"] == [list(b) for b in example2_result.resolution.dense_bands]
    assert settings["error_estimate_from"]["frequency_nodes"] < settings["frequency_nodes"]


def test_the_four_point_rule_is_numpys():
    # every analysis grid uses four nodes per panel: literals save importing
    # numpy.polynomial in each process; they are numpy 2.4's values bit for bit, and any
    # numpy's within two units in the last place (its weights carry 3e-16 of rounding)
    from vbicheck.core.settings import _gauss_legendre

    for order in (3, 4, 5):
        x, w = _gauss_legendre(order)
        want_x, want_w = np.polynomial.legendre.leggauss(order)
        np.testing.assert_array_max_ulp(x, want_x, maxulp=2)
        np.testing.assert_array_max_ulp(w, want_w, maxulp=2)
    x, w = _gauss_legendre(4)
    assert abs(x.sum()) < 1e-15 and abs(w.sum() - 2.0) < 1e-15
    with pytest.raises(ValueError):  # a caller cannot change them for the next grid
        x[0] = 0.0
