"""Invariants of the random part and convergence of the numerical settings.

Tolerances: the issue asks for DAF converged to 0.1 % at default accuracy; a
run at twice the resolution (half the time step, twice the frequency points,
two more modes) is taken as the reference.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from refined import refined_resolution

from vbicheck.case import load_case
from vbicheck.core.amplification import amplification, statics
from vbicheck.core.crossing import analyse_crossing
from vbicheck.core.settings import resolve
from vbicheck.validation import crawl_amplification
from vbicheck.workflow import case_model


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


def test_error_estimate_is_bounded_by_the_actual_error_from_both_sides(example2):
    # The reported estimate of X = DAF and moment DAF is max(|X(run) - X(coarse run)| + m
    # + t, 2e-4 X) with m = |X(run on a quarter of the panels) - X(two modes fewer on the
    # same panels)| + the same with two modes more, and t the same with 1.5 times the step
    # instead (workflow.daf_error;
    # recomputed here from the resolutions the result reports: a scaled or shifted
    # estimate fails at 1e-12). Against a run at twice the
    # resolution (tests/refined.py: half the step, twice the frequency points, twelve modes
    # more, knots for them), with
    # actual = |X(run) - X(fine)|:
    # * lower bound: estimate >= actual / 2 in every row (observed actual/estimate
    #   0.002 ... 0.6 over the 20 values of Example 2 at 15 and 35 m/s). The coarse
    #   companion alone lets the sources cancel: at 15 m/s, 'average', the moment DAF moves
    #   -1.6e-4 with twice the frequency points and +4.6e-4 with six modes more, and the
    #   companion (half the points, two modes fewer) lands 1.3e-4 away against an actual
    #   3.2e-4 (2.5x under); the truncation measured alone (m) removes that.
    # * upper bound: estimate <= actual + |X(coarse) - X(fine)| + m + t (the triangle
    #   inequality with the refined run); a doubled estimate breaks it in most rows.
    # (The three-span bridge and the five-axle truck: tests/test_estimates_cases.py.)
    from vbicheck.core.settings import SUBSET_STRIDE, companions
    from vbicheck.workflow import ERROR_FLOOR, run_case

    case, res, ref = example2
    r = run_case(case, max_refinements=0)  # the first analysis and its companions
    assert r.coarse_resolution is not None and r.refinements == 0
    fine = refined_resolution(case, res)
    model = case_model(case)
    doubled_breaks = 0
    ratios = []
    for speed in (15.0, 35.0):
        cr = _run(case, fine, speed)
        coarse_cr = _run(case, r.coarse_resolution, speed)
        sub = model.crossing(speed, r.resolution, subset=SUBSET_STRIDE)
        sub = dataclasses.replace(sub, variance=sub.variance_subset)
        fewer = model.crossing(speed, r.resolution.modes_companion())
        assert fewer.resolution.modes == res.modes - 2
        # the truncation is measured from both sides on a simple span too
        # (settings.companions): modes fewer alone understated Example 2 at 20 and 30 m/s
        # and on a 25 m span (docs/method.md section 5)
        kinds = dict(companions(r.resolution, case.bridge))
        assert list(kinds) == ["coarse", "modes", "more", "step"]
        more = model.crossing(speed, kinds["more"])
        assert more.resolution.modes == res.modes + 2
        longer = model.crossing(speed, r.resolution.step_companion())
        assert longer.resolution.time_step == pytest.approx(
            min(1.5 * res.time_step, res.max_time_step))
        for s in case.surfaces:
            row = r.row(speed, s.label)
            fine_a = amplification(cr, ref, s.coefficient, 1.0)
            coarse_a = amplification(coarse_cr, ref, s.coefficient, 1.0)
            sub_a = amplification(sub, ref, s.coefficient, 1.0)
            fewer_a = amplification(fewer, ref, s.coefficient, 1.0)
            more_a = amplification(more, ref, s.coefficient, 1.0)
            longer_a = amplification(longer, ref, s.coefficient, 1.0)
            for key in ("daf", "daf_moment"):
                value, reference = getattr(row, key), getattr(fine_a, key)
                coarse = getattr(coarse_a, key)
                m = (abs(getattr(sub_a, key) - getattr(fewer_a, key))
                     + abs(getattr(sub_a, key) - getattr(more_a, key)))
                t = abs(getattr(sub_a, key) - getattr(longer_a, key))
                estimate = row.error[key]
                assert row.error["modes"][key] == pytest.approx(m, rel=1e-12, abs=1e-15)
                assert row.error["step"][key] == pytest.approx(t, rel=1e-12, abs=1e-15)
                effect = {"daf": "deflection:span-1", "daf_moment": "moment:span-1"}[key]
                assert row.effects[effect].error_modes == pytest.approx(m, rel=1e-12, abs=1e-15)
                assert row.effects[effect].error_step == pytest.approx(t, rel=1e-12, abs=1e-15)
                assert row.effects[effect].error == pytest.approx(row.error[key], rel=1e-12)
                assert estimate == pytest.approx(
                    max(abs(value - coarse) + m + t, ERROR_FLOOR * value), rel=1e-12, abs=1e-15)
                actual = abs(value - reference)
                ratios.append(actual / estimate)
                assert estimate >= actual / 2, (speed, s.label, key, estimate, actual)
                bound = max(actual + abs(coarse - reference) + m + t, ERROR_FLOOR * value)
                assert estimate <= bound + 1e-15, (speed, s.label, key)
                doubled_breaks += 2 * estimate > bound
                # DAF converged to 0.1 % (the target); the moment DAF, whose
                # higher modes matter more, to 0.2 %
                assert actual <= (1e-3 if key == "daf" else 2e-3) * reference, (speed, s.label, key)
            assert row.error["daf"] < 1e-2
    assert doubled_breaks >= 15
    print("actual/estimate", min(ratios), max(ratios), doubled_breaks)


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


# ------------------------------------------------------------------ solver-level invariants
# The invariants above re-process one crossing (variance per unit Sd, any class and
# peak factor); the ones below run the solver itself.


def _rigid_road_variances(speed: float, band=(0.06, 18.0)) -> np.ndarray:
    """Variance per unit Sd of (front force, rear force, body acceleration) of the paper's
    half car in stationary random motion on a rigid road, same-track axles, from its own
    frequency response (assembled here from the equations of motion) and adaptive
    quadrature of the one-sided PSD Omega^-2 over the band."""
    from scipy.integrate import quad

    mv, iv, s, a1, ma, ks, cs, kt, ct = 36000.0, 144e3, 2.0, 0.5, 2000.0, 9e6, 7.2e4, 3.6e7, 7.2e4
    a2, j = 1 - a1, iv / s**2
    m = np.diag([0.0, 0.0, ma, ma])
    m[:2, :2] = [[mv * a2**2 + j, mv * a1 * a2 - j], [mv * a1 * a2 - j, mv * a1**2 + j]]
    k, c = np.zeros((4, 4)), np.zeros((4, 4))
    for body, axle in ((0, 2), (1, 3)):
        e = np.zeros(4)
        e[body], e[axle] = 1.0, -1.0
        k += ks * np.outer(e, e)
        c += cs * np.outer(e, e)
    k[2, 2] += kt
    k[3, 3] += kt
    c[2, 2] += ct
    c[3, 3] += ct
    offsets = np.array([0.0, s])

    def response(om):
        w = om * speed
        r = np.exp(-1j * om * offsets)  # the profile under each axle at t = 0 (front at 0)
        f = np.zeros(4, complex)
        f[2:] = (kt + 1j * w * ct) * r
        y = np.linalg.solve(-(w**2) * m + 1j * w * c + k, f)
        p = (kt + 1j * w * ct) * (y[2:] - r)
        return np.array([p[0], p[1], -(w**2) * (a2 * y[0] + a1 * y[1])])

    def var(i):
        # substitution Omega = e^u: G dOmega = e^-2u e^u du
        return quad(lambda u: np.exp(-u) * abs(response(np.exp(u))[i]) ** 2, np.log(band[0]),
                    np.log(band[1]), limit=400, epsabs=0.0, epsrel=1e-11)[0]

    return np.array([var(i) for i in range(3)])


def test_stationary_start_is_the_rigid_road_random_vibration(examples_dir):
    # At t = 0 the front axle reaches the bridge, which is at rest: the axle forces and
    # the body acceleration are those of the vehicle's stationary random vibration on the
    # rigid road, int G(Omega) |H(i Omega v)|^2 dOmega (random vibration theory with the
    # one-sided PSD). This checks the PSD convention, the tyre input kt + i Omega v ct, the
    # same-track phase and the stationary start of the solver. At 4x the default
    # frequency points vbicheck's panel quadrature agrees to 4e-7 (1.3e-3 at the default
    # 183 points, 3e-10 at 8x): tolerance 2e-6.
    case = load_case(examples_dir / "example-2-defaults.toml")
    res = resolve(case.bridge, case.vehicle, case.roughness, np.array([35.0]), case.settings)
    res = dataclasses.replace(res, frequency_points=4 * 183)
    cr = _run(case, res, 35.0)
    ours = cr.variance[[2, 3, 4], 0]
    np.testing.assert_allclose(ours, _rigid_road_variances(35.0), rtol=2e-6)
    # the bridge is at rest and the front axle at the support: no mid-span response yet
    assert cr.variance[0, 0] <= 1e-30 and cr.variance[1, 0] <= 1e-20


def test_deterministic_part_does_not_see_the_random_settings(example2):
    # smooth at the solver level: the deterministic crossing is the same whatever the
    # surface, band, axle correlation or start, and random=False leaves no variance
    case, res, _ = example2
    base = analyse_crossing(case.bridge, case.vehicle, case.roughness, 25.0, case.settings, res,
                            random=False)
    assert not np.any(base.variance)
    other = dataclasses.replace(case.settings, axle_roughness="independent", start="rest")
    rough = dataclasses.replace(case.roughness, band=(0.1, 10.0), waviness=2.5)
    with_random = analyse_crossing(case.bridge, case.vehicle, rough, 25.0, other, res)
    assert np.all(with_random.variance[2:4] > 0)
    np.testing.assert_array_equal(with_random.deterministic, base.deterministic)


def test_peak_factor_reaches_the_result_only_through_post_processing(examples_dir):
    # the solver does not see the peak factor; run_case's DAF with kappa = 2.5 is
    # max(|deterministic| + 2.5 sigma) / delta_st of the same crossing, recomputed here
    from vbicheck.workflow import run_case

    case = load_case(examples_dir / "example-1-defaults.toml")
    case = dataclasses.replace(case, speeds=(25.0,))
    res = resolve(case.bridge, case.vehicle, case.roughness, np.asarray(case.speeds),
                  case.settings)
    kappa = 2.5
    other = dataclasses.replace(case, settings=dataclasses.replace(
        case.settings, peak_factor=kappa, error_estimate=False))
    a = _run(case, res, 25.0)
    b = analyse_crossing(other.bridge, other.vehicle, other.roughness, 25.0, other.settings, res)
    np.testing.assert_array_equal(a.variance, b.variance)
    np.testing.assert_array_equal(a.deterministic, b.deterministic)
    r = run_case(other)
    row = r.row(25.0, "good")
    sig = np.sqrt(b.variance[0] * row.roughness_coefficient)
    sampled = float(np.max(np.abs(b.deterministic[0]) + kappa * sig)) / r.statics.deflection
    # parabolic refinement may only raise the sampled maximum (observed by 1.2e-5 here);
    # 5e-5 is 20x below the 0.1 % accuracy target of a DAF
    assert sampled - 1e-12 <= row.daf <= sampled + 5e-5
