"""The error estimate against a refined run beyond Example 2 (tests/test_invariants.py): the
three-span bridge at 15, 25 and 35 m/s and the five-axle truck at 15, 25 and 30 m/s, every
effect and surface class.

The refined run (tests/refined.py, ``refined_resolution``): half the step (and at most 2.5
rad per step of its highest mode), twice the frequency points, twelve modes more and knots
at half the spacing the default rule gives its own highest mode; actual = |DAF -
DAF(refined)|.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import numpy as np
import pytest
from refined import refined_resolution

from vbicheck.case import parse_case
from vbicheck.core.amplification import amplification
from vbicheck.workflow import case_model, run_case

ROOT = Path(__file__).resolve().parents[1]


def _truck_case():
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        from bench_vehicles import CASE
    finally:
        sys.path.pop(0)
    return parse_case(CASE.format(preset="cantero-2a3").replace(
        "speeds = [15.0, 25.0, 35.0]", "speeds = [25.0]"), "five-axle truck")


def _three_span_case(speed: float = 25.0):
    text = (ROOT / "examples" / "continuous" / "three-span-half-car.toml").read_text()
    text = text.replace("speeds = [15.0, 25.0, 35.0]", f"speeds = [{speed}]")
    assert f"speeds = [{speed}]" in text
    return parse_case(text, "three-span")


def _ratios(case):
    """actual / estimate for every effect and class at the case's one speed."""
    model = case_model(case)
    ref = model.statics()
    r = run_case(case, max_refinements=0)
    res = r.resolution
    fine = refined_resolution(case, res)
    (speed,) = case.speeds
    cr = model.crossing(speed, fine)
    out = []
    for s in case.surfaces:
        row = r.row(speed, s.label)
        fa = amplification(cr, ref, s.coefficient, case.settings.peak_factor)
        for name, e in row.effects.items():
            out.append(abs(e.daf - fa.effects[name].daf) / e.error)
    return np.array(out)


def _truck_at(speed: float):
    return lambda: dataclasses.replace(_truck_case(), speeds=(speed,))


@pytest.mark.parametrize("make, median", [
    # three spans (the truncation measured with one mode per span fewer and as many more,
    # their differences added: settings.companions, workflow._both): at most 0.84, 0.81 and
    # 0.82 observed at 15, 25 and 35 m/s, medians 0.05, 0.10, 0.18 (refined run with twelve
    # modes more, tests/refined.py). With modes fewer alone 0, 5 and 2 values were above 1
    # (up to 1.87, against six modes more: the hogging moment over support 2 on the smooth
    # surface at 25 m/s, 4.5e-4 against 2.4e-4, the last group of modes dropped giving less
    # than the next group adds); with modes more alone 13, 0 and 11 (up to 1.7); with the
    # larger of the two and a floor of 1e-4, 2, 2 and 2 (up to 1.83, 1.10 and 1.43 against
    # 18 modes more: the end support's reaction on the smooth surface)
    (lambda: _three_span_case(15.0), 0.05),
    (_three_span_case, 0.10),
    (lambda: _three_span_case(35.0), 0.18),
    # the truck: at 25 m/s at most 0.25 observed, median 0.08 (the estimate is safe and about
    # 13x); at 15 m/s at most 0.33, median 0.05 (the half grid's quadrature, 21x); at 30 m/s
    # at most 0.61, median 0.16 (with the floor at 1e-4 the end support's reaction on the
    # smooth surface was 1.5 times above its estimate, against 18 modes more)
    (_truck_case, 0.08),
    (_truck_at(15.0), 0.05),
    (_truck_at(30.0), 0.16),
], ids=["three-span-15", "three-span-25", "three-span-35", "truck-25", "truck-15", "truck-30"])
def test_the_estimate_bounds_the_actual_error_on_other_cases(make, median):
    ratios = _ratios(make())
    assert ratios.size >= 30
    # every DAF within its own estimate of the refined run
    assert ratios.max() <= 1.0, ratios.max()
    # not wildly overstated: the median at least a third of the observed one (three spans:
    # half the values within 20x of their actual error; the truck: within 43x)
    assert np.median(ratios) >= median / 3, np.median(ratios)
