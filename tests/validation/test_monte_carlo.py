"""Spectral sigma against a seeded Monte Carlo ensemble in the time domain.

The ensemble uses real profiles from the same one-sided PSD and RK4 time
integration, so it checks the exponential integrator, the covariance sum over
the band (one-sided PSD convention), the axle phases and both starts. Each
sigma must agree within three standard errors, 3/sqrt(2N) (method notes
Section 4). Seeds are fixed: the test is repeatable.
"""

from __future__ import annotations

import pytest

from vbicheck.case import load_case
from vbicheck.verification import compare_with_ensemble, output_names


@pytest.mark.parametrize(
    "example, speed, note",
    [
        ("example-1-defaults.toml", 35.0, "quarter car, stationary start"),
        ("paper-example-2.toml", 25.0, "half car, independent axles, rest start 40 m before"),
    ],
)
def test_spectral_sigma_within_three_standard_errors(examples_dir, example, speed, note):
    case = load_case(examples_dir / example)
    rep = compare_with_ensemble(case, n_samples=400, seed=20261214, speed=speed)
    assert rep["relative_standard_error"] == pytest.approx(1 / (2 * 400) ** 0.5)
    _assert_every_output_compared(rep, case, positions=4)
    bad = [p for p in rep["points"] if not p["agree"]]
    assert not bad, f"{note}: {bad}"
    assert rep["agree"] is True


def test_same_track_half_car_short_ensemble(examples_dir):
    # the default same-track phases e^{-i Omega S} with a stationary start;
    # a smaller ensemble (N = 150, band 3/sqrt(300) = 17 %) keeps the long run-in affordable
    case = load_case(examples_dir / "example-2-defaults.toml")
    rep = compare_with_ensemble(case, n_samples=150, seed=7, speed=35.0, fractions=(0.5, 1.0))
    _assert_every_output_compared(rep, case, positions=2)
    assert rep["agree"], [p for p in rep["points"] if not p["agree"]]


def _assert_every_output_compared(rep, case, positions):
    # "agree" is all() over the compared points, True for none: every output must have
    # been compared at every position, with a positive spectral sigma
    names = output_names(case.vehicle.n_axles)
    assert len(rep["points"]) == positions * len(names)
    assert {p["quantity"] for p in rep["points"]} == set(names)
    assert all(p["spectral"] > 0 and p["ensemble"] > 0 for p in rep["points"])
