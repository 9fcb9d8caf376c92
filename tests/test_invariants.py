"""Invariants of the random part and convergence of the numerical settings.

Tolerances: the issue asks for DAF converged to 0.1 % at default accuracy; a
run at twice the resolution (half the time step, twice the frequency points,
two more modes) is taken as the reference.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vbicheck.case import load_case
from vbicheck.core.amplification import amplification, statics
from vbicheck.core.crossing import analyse_crossing
from vbicheck.core.settings import resolve
from vbicheck.validation import crawl_amplification


@pytest.fixture(scope="module")
def example2(examples_dir):
    case = load_case(examples_dir / "example-2-defaults.toml")
    res = resolve(case.bridge, case.vehicle, case.roughness, np.asarray(case.speeds), case.settings)
    return case, res, statics(case.bridge, case.vehicle)


def _run(case, res, speed):
    return analyse_crossing(case.bridge, case.vehicle, case.roughness, speed, case.settings, res)


def test_sigma_scales_with_sqrt_of_the_roughness_coefficient(example2):
    case, res, ref = example2
    cr = _run(case, res, 35.0)
    a1, a4 = (amplification(cr, ref, sd, 1.0) for sd in (2e-6, 8e-6))
    assert a4.max_rms_deflection == pytest.approx(2 * a1.max_rms_deflection, rel=1e-12)
    # the DAF is a maximum over time of |det| + sigma, so doubling sigma gives exact
    # bounds: at least twice the increment (max is convex), at most max|det| + 2 max sigma
    smooth = amplification(cr, ref, 0.0, 1.0).daf
    assert a4.daf - smooth >= 2 * (a1.daf - smooth) - 1e-12
    assert a4.daf <= smooth + 2 * a1.max_rms_deflection / ref.deflection + 1e-12


def test_smooth_surface_has_no_random_part(example2):
    case, res, ref = example2
    a = amplification(_run(case, res, 25.0), ref, 0.0, 1.0)
    assert a.max_rms_deflection == 0.0 and a.max_rms_axle_force == (0.0, 0.0)
    assert a.daf == pytest.approx(a.max_deterministic_deflection / ref.deflection)


def test_peak_factor_is_post_processing(example2):
    case, res, ref = example2
    cr = _run(case, res, 35.0)
    one = amplification(cr, ref, 2e-6, 1.0)
    two = amplification(cr, ref, 2e-6, 2.0)
    assert two.daf > one.daf and two.max_rms_deflection == one.max_rms_deflection


def test_crawl_speed_gives_daf_one():
    # alpha = v / (2 f1 L) = 0.004 at 1 m/s; the moving-force series gives an increment
    # of order alpha, so DAF, moment DAF and DLC must be within alpha of 1
    a, alpha = crawl_amplification(1.0)
    assert alpha == pytest.approx(1.0 / (2 * 3.2 * 40.0), rel=1e-3)
    for value in (a.daf, a.daf_moment, *a.dlc):
        assert value == pytest.approx(1.0, abs=alpha)


@pytest.mark.parametrize("speed", [15.0, 35.0])
@pytest.mark.parametrize("refine", ["time_step", "frequency_points", "modes"])
def test_defaults_are_converged(example2, speed, refine):
    case, res, ref = example2
    fine = {
        "time_step": dataclasses.replace(res, time_step=res.time_step / 2),
        "frequency_points": dataclasses.replace(res, frequency_points=2 * res.frequency_points),
        "modes": dataclasses.replace(res, modes=res.modes + 2),
    }[refine]
    base, finer = _run(case, res, speed), _run(case, fine, speed)
    for sd in (0.0, 2e-6, 32e-6):
        a, b = amplification(base, ref, sd, 1.0), amplification(finer, ref, sd, 1.0)
        assert a.daf == pytest.approx(b.daf, rel=1e-3), (refine, sd)
        assert a.daf_moment == pytest.approx(b.daf_moment, rel=3e-3), (refine, sd)
        for x, y in zip(a.dlc, b.dlc, strict=True):
            assert x == pytest.approx(y, rel=2e-3), (refine, sd)


def test_results_converge_as_the_step_shrinks(example2):
    case, res, ref = example2
    dafs = [
        amplification(
            _run(case, dataclasses.replace(res, time_step=res.time_step * k), 35.0), ref, 2e-6, 1.0
        ).daf
        for k in (1.0, 0.5, 0.25)
    ]
    assert abs(dafs[1] - dafs[2]) <= abs(dafs[0] - dafs[2]) + 1e-6


def test_error_estimate_has_the_size_of_the_actual_error(examples_dir, example2):
    # the reported estimate (difference from a run at lower resolution) is of the
    # size of the actual error against a run at twice the resolution: within a
    # factor 2, with 1e-4 (0.01 % of a DAF, ten times below the 0.1 % target) for
    # the peak-sampling noise of both runs
    from vbicheck.workflow import run_case

    case, res, ref = example2
    r = run_case(case)
    assert r.coarse_resolution is not None
    fine = dataclasses.replace(
        res,
        time_step=res.time_step / 2,
        frequency_points=2 * res.frequency_points,
        modes=res.modes + 6,
    )
    for speed in (15.0, 35.0):
        cr = _run(case, fine, speed)
        for s in case.surfaces:
            row = r.row(speed, s.label)
            fine_a = amplification(cr, ref, s.coefficient, 1.0)
            for key, value, reference in (
                ("daf", row.daf, fine_a.daf),
                ("daf_moment", row.daf_moment, fine_a.daf_moment),
            ):
                actual = abs(value - reference)
                assert actual <= 2 * row.error[key] + 1e-4, (speed, s.label, key)
                # DAF converged to 0.1 % (the target); the moment DAF, whose
                # higher modes matter more, to 0.2 %
                assert actual <= (1e-3 if key == "daf" else 2e-3) * reference, (speed, s.label, key)
            assert row.error["daf"] < 1e-2


def test_independent_and_same_track_differ_as_the_notes_say(examples_dir):
    # method notes Section 1: same-track changes Example 2's DAF at 35 m/s, good,
    # by about +5 % and the DLC by about -5 % against independent profiles
    paper = load_case(examples_dir / "paper-example-2.toml")
    res = resolve(paper.bridge, paper.vehicle, paper.roughness, np.array([35.0]), paper.settings)
    ref = statics(paper.bridge, paper.vehicle)
    out = {}
    for mode in ("independent", "same-track"):
        s = dataclasses.replace(paper.settings, axle_roughness=mode)
        cr = analyse_crossing(paper.bridge, paper.vehicle, paper.roughness, 35.0, s, res)
        out[mode] = amplification(cr, ref, 2e-6, 1.0)
    assert out["same-track"].daf / out["independent"].daf - 1 == pytest.approx(0.05, abs=0.02)
    assert out["same-track"].dlc[0] / out["independent"].dlc[0] - 1 == pytest.approx(
        -0.05, abs=0.02
    )
