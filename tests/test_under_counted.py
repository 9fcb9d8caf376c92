"""A DAF that leaves out part of the roughness's random part decides no "covered".

A peak factor below 1 (the paper's mean + 1 sigma) or a ``surface.band`` that leaves out
the spatial frequency at which the bridge or a vehicle mode is excited at a case's speed
makes every DAF a lower bound: a check it exceeds is exceeded, one it covers is not
decided (incomplete, with the reason). Exploratory testers' cases: ``peak_factor = 0`` and
``band = [17.9, 18.0]`` turned failing submissions into unflagged passes.
"""

from __future__ import annotations

import math

import pytest
from casetext import sprung_mass_case

from vbicheck.case import parse_case
from vbicheck.verdicts import CheckVerdict
from vbicheck.workflow import run_case


def _run(**kw):
    return run_case(parse_case(sprung_mass_case(**kw), "under-counted"))


@pytest.mark.parametrize("kappa", [0.0, 1e-9, 0.5])
def test_a_peak_factor_below_one_covers_nothing(kappa):
    res = _run(surface='classes = ["good"]', analysis=f"peak_factor = {kappa!r}")
    # every DAF under the 1.33 allowance (at kappa 1 the same case fails with 1.56)...
    assert all(c.daf < c.allowance for c in res.checks)
    # ...and still no check covered, none refined for it
    assert {c.verdict for c in res.checks} == {CheckVerdict.INCOMPLETE}
    assert str(res.verdict) == "incomplete" and res.refinements == 0
    assert all(c.reason.startswith(f"analysis.peak_factor {kappa:g} is below 1")
               for c in res.checks)


def test_an_exceedance_stays_decided_below_one():
    res = _run(surface='classes = ["average"]', analysis="peak_factor = 0.5")
    assert str(res.verdict) == "fail"
    assert any(c.verdict == CheckVerdict.EXCEEDED for c in res.checks)


def test_a_band_that_leaves_out_the_bridges_excitation_covers_nothing():
    res = _run(surface='classes = ["good"]\nband = [17.9, 18.0]')
    assert all(c.daf < c.allowance for c in res.checks)
    assert str(res.verdict) == "incomplete"
    # f1 of the 40 m span, 3.20 Hz, is excited at 2 pi f1 / 25 m/s = 0.804 rad/m
    reason = res.checks[0].reason
    assert reason.startswith("surface.band [17.9, 18] rad/m leaves out 0.804 rad/m")
    assert "the bridge's fundamental" in reason and "at 25 m/s" in reason


def test_without_a_random_part_the_peak_factor_counts_nothing():
    # a smooth deck: sigma is 0 whatever kappa, and the comparison is complete
    res = _run(surface='classes = ["smooth"]', analysis="peak_factor = 0.0")
    assert str(res.verdict) == "pass"
    # the default band and kappa 1: decided as before
    assert str(_run(surface='classes = ["good"]').verdict) == "fail"


def test_a_band_that_leaves_out_a_higher_bridge_mode_covers_nothing():
    """A band that keeps f1's excitation but leaves out mode 2's: the support shear's DAF
    fell from 1.294 to 1.282 (ten times its error estimate) and stayed covered (a
    reviewer's finding). Mode 2 of the 40 m simply supported span, f_n = n^2 f1 (Euler-
    Bernoulli beam) = 4 x 3.20 = 12.8 Hz, is excited at 2 pi 12.8 / 25 m/s = 3.22 rad/m,
    outside [0.06, 0.9]."""
    from vbicheck.properties import case_properties

    fb = case_properties(parse_case(sprung_mass_case(), "f"))["bridge"]["frequencies_hz"]
    assert fb[0] == pytest.approx(3.20, abs=0.01) and fb[1] == pytest.approx(4 * fb[0])
    from vbicheck.workflow import DEFAULT_BAND

    # inside the default band, not this one
    assert 0.9 < 2 * math.pi * fb[1] / 25.0 < DEFAULT_BAND[1]
    res = _run(surface='classes = ["very-good"]\nband = [0.06, 0.9]')
    reason = next(c.reason for c in res.checks if c.reason)
    assert reason.startswith("surface.band [0.06, 0.9] rad/m leaves out")
    assert "the bridge's mode 2" in reason
    assert CheckVerdict.COVERED not in {c.verdict for c in res.checks}
