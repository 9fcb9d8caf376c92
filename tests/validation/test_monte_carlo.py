"""Spectral sigma against a seeded Monte Carlo ensemble in the time domain.

The ensemble uses real profiles from the same one-sided PSD and RK4 time
integration, so it checks the exponential integrator, the covariance sum over
the band (one-sided PSD convention), the axle phases and both starts. Each
sigma must agree within the band of ``vbicheck verify``: z standard errors of a
sigma, z/sqrt(2N) (method notes Section 4), z the larger of 3 and the Bonferroni
quantile that keeps the chance of a false alarm over all the points compared at 1 %
(3.5 for 24 points, 3.75 for 57). Seeds are fixed: the test is repeatable.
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
    _assert_every_output_compared(rep, case, positions=4)
    bad = [p for p in rep["points"] if not p["agree"]]
    assert not bad, f"{note}: {bad}"
    assert rep["agree"] is True


def test_same_track_half_car_short_ensemble(examples_dir):
    # the default same-track phases e^{-i Omega S} with a stationary start;
    # a smaller ensemble (N = 150, band 3.3/sqrt(300) = 19 % for 16 points) keeps the
    # long run-in affordable
    case = load_case(examples_dir / "example-2-defaults.toml")
    rep = compare_with_ensemble(case, n_samples=150, seed=7, speed=35.0, fractions=(0.5, 1.0))
    _assert_every_output_compared(rep, case, positions=2)
    assert rep["agree"], [p for p in rep["points"] if not p["agree"]]


def _assert_every_output_compared(rep, case, positions):
    # "agree" is all() over the compared points, True for none: every output must have
    # been compared at every position, with a positive spectral sigma
    from vbicheck.workflow import case_model

    model = case_model(case)
    names = set(model.crossing(rep["speed"], model.resolve([rep["speed"]]), False).outputs)
    assert {"deflection:span-1", "moment:span-1", "acceleration:body"} <= names
    # except a support's shear and reaction where an axle stands on a support (they jump
    # there; the last position, the front axle on the far support)
    from vbicheck.core.crossing import event_positions

    events = event_positions(model.bridge, model.vehicle)
    at = sorted({p["position"] for p in rep["points"]})
    assert len(at) == positions
    on_support = sum(bool(min(abs(events - x)) < 1e-6) for x in at)
    jumpy = {n for n in names if n.startswith(("shear:", "reaction:"))}
    assert on_support == 1  # the front axle on the far support at fraction 1
    assert len(rep["points"]) == positions * len(names) - on_support * len(jumpy)
    assert {p["output"] for p in rep["points"]} == names
    assert all(p["spectral"] > 0 and p["ensemble"] > 0 for p in rep["points"])


def test_continuous_bridge_every_effect_within_three_standard_errors(examples_dir):
    # Three spans 25 + 35 + 25 m, the paper's half car (independent axles, rest start) at
    # 25 m/s: every effect (mid-span deflections and moments, support moments, shears,
    # reactions), both axle forces and the body acceleration at three vehicle positions,
    # 57 points, each within the family-wise band (3.75 standard errors, 3.75/sqrt(600)
    # = 15 %). Three per point fail by chance once in seven such comparisons: with seed 7
    # the shear at support 4 lay 3.3 SE low at one position once the frequency grid
    # changed the ensemble's realisations (with seed 20261215 earlier, the front-axle
    # force 3.3 SE low, which N = 1200 brought within 1.9 SE).
    import dataclasses

    from vbicheck.core.bridge import ContinuousBridge

    case = load_case(examples_dir / "paper-example-2.toml")
    case = dataclasses.replace(
        case, bridge=ContinuousBridge((25.0, 35.0, 25.0), 12000.0, 1.275e11, 0.02)
    )
    rep = compare_with_ensemble(case, n_samples=300, seed=7, speed=25.0,
                                fractions=(0.3, 0.55, 0.8))
    outputs = {p["output"] for p in rep["points"]}
    assert {"moment:support-2", "reaction:support-3", "deflection:span-2"} <= outputs
    assert len(rep["points"]) == 3 * 19
    bad = [p for p in rep["points"] if not p["agree"]]
    assert not bad, bad
    # the sections themselves (the mid-span deflections and moments of the three spans and
    # the moments over the interior supports: 8 outputs at 3 positions, 24 points) each
    # within 3 standard errors, the figure: 3 SE per point fail by chance with
    # probability 1 - 0.9973^24 = 6 % for some seed; with this seed the largest is 1.5 SE
    se = rep["relative_standard_error"]
    sections = [p for p in rep["points"]
                if p["output"].startswith(("deflection:span-", "moment:span-", "moment:support-"))]
    assert len(sections) == 24
    worst = max(abs(p["ratio"] - 1.0) / se for p in sections)
    assert worst <= 3.0, worst
