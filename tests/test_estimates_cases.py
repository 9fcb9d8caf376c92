"""The error estimate against a refined run beyond Example 2 at its own speeds
(tests/test_invariants.py): the three-span bridge at 15, 25 and 35 m/s, the five-axle truck
at 15, 25 and 30 m/s, and Example 2 at 20 and 30 m/s and on a 25 m span, every effect and
surface class.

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


def _varied(text: str, title: str, speeds: str, span: str = "40.0"):
    """The case of ``text`` (three speeds on a 40 m span: asserted) at ``speeds`` (TOML
    list) [m/s] on a ``span`` [m]."""
    for old, new in (("speeds = [15.0, 25.0, 35.0]", f"speeds = {speeds}"),
                     ("span = 40.0", f"span = {span}")):
        assert old in text, old
        text = text.replace(old, new)
    return parse_case(text, title)


def _library_case(preset: str, speeds: str, span: str = "40.0"):
    """A library vehicle on the paper's bridge (benchmarks/bench_vehicles.py's case) at
    ``speeds`` [m/s] on a ``span`` [m]."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        from bench_vehicles import CASE
    finally:
        sys.path.pop(0)
    return _varied(CASE.format(preset=preset), preset, speeds, span)


def _truck_case():
    return _library_case("cantero-2a3", "[25.0]")


def _three_span_case(speed: float = 25.0):
    text = (ROOT / "examples" / "continuous" / "three-span-half-car.toml").read_text()
    text = text.replace("speeds = [15.0, 25.0, 35.0]", f"speeds = [{speed}]")
    assert f"speeds = [{speed}]" in text
    return parse_case(text, "three-span")


def _labelled(case) -> dict:
    """(speed [m/s], surface, effect) -> actual / estimate for every effect, class and speed
    of the case."""
    model = case_model(case)
    ref = model.statics()
    r = run_case(case, max_refinements=0)
    res = r.resolution
    fine = refined_resolution(case, res)
    out = {}
    for speed in case.speeds:
        cr = model.crossing(speed, fine)
        for s in case.surfaces:
            row = r.row(speed, s.label)
            fa = amplification(cr, ref, s.coefficient, case.settings.peak_factor)
            for name, e in row.effects.items():
                out[(speed, s.label, name)] = abs(e.daf - fa.effects[name].daf) / e.error
    return out


def _ratios(case):
    """actual / estimate for every effect, class and speed of the case."""
    return np.array(list(_labelled(case).values()))


def _truck_at(speed: float):
    return lambda: dataclasses.replace(_truck_case(), speeds=(speed,))


def _example_2(speeds: str, span: str = "40.0"):
    """Example 2 with vbicheck's defaults at other speeds or on another span [m]."""
    text = (ROOT / "examples" / "example-2-defaults.toml").read_text()
    return lambda: _varied(text, "example 2", speeds, span)


@pytest.mark.parametrize("make, median", [
    # three spans (the truncation measured with one mode per span fewer and as many more,
    # their differences added: settings.companions, workflow._both): at most 0.84, 0.82 and
    # 0.80 observed at 15, 25 and 35 m/s, medians 0.10, 0.17, 0.25 (refined run with twelve
    # modes more, tests/refined.py). With modes fewer alone 0, 5 and 2 values were above 1
    # (up to 1.87, against six modes more: the hogging moment over support 2 on the smooth
    # surface at 25 m/s, 4.5e-4 against 2.4e-4, the last group of modes dropped giving less
    # than the next group adds); with modes more alone 13, 0 and 11 (up to 1.7); with the
    # larger of the two and a floor of 1e-4, 2, 2 and 2 (up to 1.83, 1.10 and 1.43 against
    # 18 modes more: the end support's reaction on the smooth surface)
    (lambda: _three_span_case(15.0), 0.10),
    (_three_span_case, 0.17),
    (lambda: _three_span_case(35.0), 0.25),
    # the truck: at 25 m/s at most 0.16 observed, median 0.066 (the estimate is safe and
    # about 15x); at 15 m/s at most 0.46, median 0.115; at 30 m/s at most 0.61, median 0.125
    # (with the floor at 1e-4 the end support's reaction on the smooth surface was 1.5 times
    # above its estimate, against 18 modes more). Before the resonance bands took 2 / zeta
    # per e-fold (settings.RESONANCE_POINTS) the truck at 15 m/s had median 0.05: the
    # half grid's quadrature, 21x
    (_truck_case, 0.066),
    (_truck_at(15.0), 0.115),
    (_truck_at(30.0), 0.125),
    # Example 2 at 20 and 30 m/s, where the truncation measured with modes fewer alone
    # understated (settings.companions): 4 DAFs up to 1.48 times above their estimate; at
    # most 0.89 now, median 0.12
    (_example_2("[20.0, 30.0]"), 0.12),
    # on a 25 m span: with modes fewer alone 2 DAFs up to 2.02 times above; with modes more
    # on the run's knots too, the end reaction and its equal the end shear on the smooth
    # surface at 35 m/s 1.03 times (the knots' error of its highest mode, 0.5 rad apart,
    # in the truncation part); on its own knots at most 0.97 (that reaction; 1.00 and 1.05
    # against 18 and 24 modes more: its truncation converges slowly), median 0.02
    (_example_2("[15.0, 25.0, 35.0]", "25.0"), 0.02),
], ids=["three-span-15", "three-span-25", "three-span-35", "truck-25", "truck-15", "truck-30",
        "example-2-20-30", "example-2-span-25"])
def test_the_estimate_bounds_the_actual_error_on_other_cases(make, median):
    ratios = _ratios(make())
    assert ratios.size >= 30
    # every DAF within its own estimate of the refined run
    assert ratios.max() <= 1.0, ratios.max()
    # not wildly overstated: the median at least a third of the observed one (three spans:
    # half the values within 10x of their actual error; the truck: within 15x)
    assert np.median(ratios) >= median / 3, np.median(ratios)

