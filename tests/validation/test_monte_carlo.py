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
from vbicheck.verification import compare_with_ensemble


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
    quantities = {p["quantity"] for p in rep["points"]}
    assert {"mid-span deflection", "axle 1 force"} <= quantities
    bad = [p for p in rep["points"] if not p["agree"]]
    assert not bad, f"{note}: {bad}"


def test_same_track_half_car_short_ensemble(examples_dir):
    # the default same-track phases e^{-i Omega S} with a stationary start;
    # a smaller ensemble (N = 150, band 3/sqrt(300) = 17 %) keeps the long run-in affordable
    case = load_case(examples_dir / "example-2-defaults.toml")
    rep = compare_with_ensemble(case, n_samples=150, seed=7, speed=35.0, fractions=(0.5, 1.0))
    assert rep["agree"], [p for p in rep["points"] if not p["agree"]]
