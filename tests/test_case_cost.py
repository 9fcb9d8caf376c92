"""The cost guard counts what the core will do and holds its memory estimate to measurement.

The memory estimate is compared with the tracemalloc peak of real (small) analyses: it must
not fall below it and not exceed it twice (issue 14 item 4). Time is not asserted (it
depends on the machine and its load); ``benchmarks/bench_cost_guard.py`` prints it.
"""

from __future__ import annotations

import dataclasses
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from vbicheck.case import check_cost, estimate_cost, load_case
from vbicheck.case.cost import output_substeps, step_count
from vbicheck.core import coupled
from vbicheck.core.crossing import _substeps, time_grid
from vbicheck.core.model import Model
from vbicheck.core.settings import analysis_grid, resolve
from vbicheck.errors import CaseFileError
from vbicheck.limits import MAX_ESTIMATED_BYTES
from vbicheck.workflow import analyse

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "example-2-defaults.toml"


def _case(modes: int, speed: float, points: int, axles: str = "same-track"):
    case = load_case(EXAMPLE)
    settings = dataclasses.replace(case.settings, frequency_points=points, axle_roughness=axles)
    return dataclasses.replace(case, bridge=dataclasses.replace(case.bridge, modes=modes),
                               speeds=(speed,), settings=settings,
                               surfaces=tuple(s for s in case.surfaces if s.label == "good"))


def _estimate(case):
    return estimate_cost(case.bridge, case.vehicle, case.roughness, case.speeds, case.settings)


@pytest.mark.parametrize("size", [(3, 35.0, 64), (5, 25.0, 183), (3, 30.0, 96, "independent"),
                                  (None, 25.0, 183)])
def test_memory_estimate_within_2x_of_measured_peak(size, monkeypatch):
    """Estimate / measured was 1.26, 1.32 and 1.19 when the guard was calibrated; the bounds
    1 and 2 are the requirement (never below what is used, at most twice it). In this
    process alone (tracemalloc sees no forked child: with one, the peak here depends on how
    the crossings fell between the two, and on a loaded machine it was 2.4x below)."""
    monkeypatch.setenv("VBICHECK_ANALYSIS_FORK", "0")
    case = _case(*size)
    est = _estimate(case)
    tracemalloc.start()
    try:
        analyse(case)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak <= est.memory <= 2 * peak, (est.memory / 1e6, peak / 1e6)


def test_counts_are_the_cores_own():
    case = _case(5, 25.0, 183)
    res = resolve(case.bridge, case.vehicle, case.roughness, np.asarray(case.speeds),
                  case.settings)
    est = _estimate(case)
    assert est.modes == res.modes and est.states == 2 * (res.modes + case.vehicle.n_dof)
    assert est.steps == (time_grid(case.bridge, case.vehicle, 25.0, res.time_step).size - 1,)
    assert est.frequency_points == analysis_grid(res, case.vehicle, "same-track")[0].size
    model = Model(case.bridge, case.vehicle, case.roughness, case.settings)
    for r in (res, res.coarsened()):
        system = coupled.build_system(case.bridge, case.vehicle, 25.0, r.modes, model.effects)
        h = np.diff(time_grid(case.bridge, case.vehicle, 25.0, r.time_step))
        assert output_substeps(model, r, 25.0) == (_substeps(system, h), system.n_outputs)


def test_absurd_inputs_are_counted_without_building_anything():
    case = load_case(EXAMPLE)
    tracemalloc.start()
    try:
        n = step_count(case.bridge, case.vehicle, 0.01, 1e-6)  # 4.2e9 steps
        huge = step_count(case.bridge, case.vehicle, 1e-300, 1e-6)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert n == pytest.approx(42.0 / 0.01 / 1e-6, rel=1e-6) and huge == 10**15
    assert peak < 1e6


def test_companion_run_is_counted():
    case = _case(5, 25.0, 183)
    with_companion = _estimate(case)
    alone = _estimate(dataclasses.replace(
        case, settings=dataclasses.replace(case.settings, error_estimate=False)))
    # with the modes fixed the companions add 30-80 % (estimated 60 % here): the coarse one
    # (2 modes fewer, half the points, 1.19-1.5 x the step) and the time-step one (a
    # quarter of the panels, 1.5 x the step); no mode-truncation companion runs
    assert 1.3 * alone.seconds < with_companion.seconds < 1.8 * alone.seconds
    assert with_companion.steps == alone.steps
    # with the modes left to vbicheck the two mode-truncation companions run too (a quarter
    # of the panels each, two modes fewer, or two more with the step cut for the seventh):
    # estimated 2.9 times the analysis alone (measured 3.7 times in one process on
    # Example 2 at three speeds, bench_analysis.py)
    free = dataclasses.replace(case, bridge=dataclasses.replace(case.bridge, modes=None))
    free_alone = _estimate(dataclasses.replace(
        free, settings=dataclasses.replace(free.settings, error_estimate=False)))
    assert 2.3 * free_alone.seconds < _estimate(free).seconds < 3.5 * free_alone.seconds


def test_memory_cap_refuses_what_an_8_gb_runner_cannot_hold():
    assert MAX_ESTIMATED_BYTES <= 3e9  # two workers and the parent fit in 8 GB
    case = dataclasses.replace(_case(40, 3.0, 64), speeds=(3.0,))
    est = _estimate(case)
    assert est.memory > MAX_ESTIMATED_BYTES
    with pytest.raises(CaseFileError, match=r"GB of memory \(at most .* and 2\.5 GB\)"):
        check_cost(case, max_seconds=np.inf)


def test_a_long_convoy_refused_for_its_cost_is_told_to_be_shorter():
    from casetext import vehicle_case

    from vbicheck.case import parse_case

    convoy = ('[[vehicles]]\npreset = "vbi2d-e01-2axle"\n[[vehicles]]\npreset = "cantero-2a3"\n'
              "gap = 5.0\nrepeat = 19\n")
    with pytest.raises(CaseFileError) as info:
        parse_case(vehicle_case(convoy), "convoy")
    text = str(info.value)
    assert "vehicles: 20 vehicles: " in text, text
    assert text.endswith("use fewer vehicles (a smaller repeat) or fewer speeds"), text
    # without a repeat, no repeat to make smaller
    three = ('[[vehicles]]\npreset = "cantero-2a3"\n'
             + '[[vehicles]]\npreset = "cantero-2a3"\ngap = 400.0\n' * 2)
    with pytest.raises(CaseFileError) as info:
        parse_case(vehicle_case(three).replace("speeds = [", "speeds = [5.0, 6.0, 7.0, 8.0, "),
                   "convoy")
    assert str(info.value).endswith("use fewer vehicles or fewer speeds"), str(info.value)


def test_a_crawl_given_in_km_h_is_named_in_km_h():
    from casetext import sprung_mass_case

    from vbicheck.case import parse_case

    text = sprung_mass_case().replace("speeds = [25.0]", "speeds_kmh = [0.04]")
    with pytest.raises(CaseFileError) as info:
        parse_case(text, "crawl")
    assert "analysis.speeds_kmh: 0.04 km/h: " in str(info.value), str(info.value)
    with pytest.raises(CaseFileError) as info:
        parse_case(sprung_mass_case().replace("speeds = [25.0]", "speeds = [0.011]"), "crawl")
    assert "analysis.speeds: 0.011 m/s: " in str(info.value), str(info.value)
