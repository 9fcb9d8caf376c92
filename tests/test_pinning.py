"""Tests that pin what a result promises: the lift-off flag and the contact-force
minimum, DLC over the time an axle is on the span (the paper's Eqs. 25-26), and the
exact exit status of ``vbicheck run`` and ``vbicheck verify``.

Every expected value here is recomputed in the test from the crossing's own
histories (deterministic force and variance per unit Sd) with plain numpy, not
through :mod:`vbicheck.core.amplification`, so a wrong mask, sign or comparison
there fails.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from vbicheck.case import load_case
from vbicheck.cli import app
from vbicheck.workflow import run_case

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "tests" / "cases"
runner = CliRunner()


def _sigma(crossing, coefficient: float) -> np.ndarray:
    return np.sqrt(np.clip(crossing.variance, 0.0, None) * coefficient)


# ------------------------------------------------------------------------- lift-off


def test_example2_poor_lifts_off_at_every_speed_and_the_minimum_is_the_on_span_one(
    example2_result,
):
    # paper Example 2 (paper settings), poor class Sd = 32e-6 m^3: the RMS axle force
    # (~0.5 x 196 kN at 35 m/s) exceeds the static load, so P - sigma < 0 at all speeds
    r = example2_result
    ref = r.statics
    for v in (15.0, 25.0, 35.0):
        row = r.row(v, "poor")
        assert row.lift_off is True, v
        cr = r.crossings[v]
        sig = _sigma(cr, row.roughness_coefficient)
        for j, reported in enumerate(row.min_contact_force):
            on = cr.on_span[j]
            sampled = float(np.min((cr.deterministic[2 + j] - sig[2 + j])[on]))
            # the parabola through the smallest sample and its neighbours may only go
            # lower, by far less than 1e-4 of the static axle load (sampling at
            # <= 0.5 rad of the fastest symmetric mode)
            assert sampled - 1e-4 * ref.axle_loads[j] <= reported <= sampled + 1e-9, (v, j)
        assert min(row.min_contact_force) < 0.0
    # the warnings name each lifted-off row once
    lift = [w for w in r.warnings if w.startswith("lift-off")]
    assert len(lift) == sum(row.lift_off for row in r.rows) == 3
    assert all("'poor'" in w for w in lift)
    # and the JSON rows carry the flag
    rows = r.to_json_dict()["results"]
    assert [(x["speed"], x["surface"]) for x in rows if x["lift_off"]] == [
        (15.0, "poor"),
        (25.0, "poor"),
        (35.0, "poor"),
    ]


def test_example2_classes_below_poor_keep_contact(example2_result):
    # the largest other class (average, Sd = 8e-6) keeps at least 39 kN at 35 m/s
    for row in example2_result.rows:
        if row.surface != "poor":
            assert row.lift_off is False and min(row.min_contact_force) > 35e3, row


@pytest.mark.parametrize("name", ["example-1-defaults.toml", "example-2-defaults.toml"])
def test_a_smooth_surface_never_lifts_off(examples_dir, name):
    r = run_case(load_case(examples_dir / name))
    for row in r.rows:
        if row.surface != "smooth":
            continue
        assert row.lift_off is False
        cr = r.crossings[row.speed]
        for j, p in enumerate(row.min_contact_force):
            # no random part: the minimum is the deterministic on-span minimum, within
            # 5 % of the static load (the smooth-surface DLCs are at most 1.04)
            det = cr.deterministic[2 + j][cr.on_span[j]]
            assert p == pytest.approx(float(det.min()), abs=1e-4 * r.statics.axle_loads[j])
            assert p > 0.95 * r.statics.axle_loads[j]


# ----------------------------------------------------------------------------- DLC

def _rest_case_text() -> str:
    """Example 2 with vbicheck defaults (same-track), but the random part from rest 40 m
    before the bridge, 25 m/s, smooth and poor, sia160 only."""
    import re

    text = (ROOT / "examples" / "example-2-defaults.toml").read_text(encoding="utf-8")
    for key, line in (
        ("start", 'start = "rest"\napproach_length = 40.0\nerror_estimate = false'),
        ("speeds", "speeds = [25.0]"),
        ("classes", 'classes = ["smooth", "poor"]'),
        ("codes", 'codes = ["sia160"]'),
    ):
        text, n = re.subn(rf"^{key} = .*$", line, text, count=1, flags=re.M)
        assert n == 1, key
    return text


def test_dlc_is_the_maximum_while_the_axle_is_on_the_span(tmp_path):
    # Eqs. (25)-(26): DLC_j = max over the time axle j is on the bridge of
    # (P_j + sigma_j) / P_st,j. In this case the front axle's force peaks after it has
    # left the span (0.7 % above its on-span maximum), so an unmasked maximum differs.
    path = tmp_path / "rest.toml"
    path.write_text(_rest_case_text(), encoding="utf-8")
    r = run_case(load_case(path))
    row = r.row(25.0, "poor")
    cr = r.crossings[25.0]
    sig = _sigma(cr, row.roughness_coefficient)
    for j, dlc in enumerate(row.dlc):
        p_st = r.statics.axle_loads[j]
        upper = cr.deterministic[2 + j] + sig[2 + j]
        on = cr.on_span[j]
        on_max = float(upper[on].max()) / p_st
        # parabolic refinement may only raise the sampled maximum, by < 1e-5 here
        assert on_max - 1e-12 <= dlc <= on_max + 1e-5, (j, dlc, on_max)
    front = cr.deterministic[2] + sig[2]
    assert float(front.max()) / r.statics.axle_loads[0] > row.dlc[0] * (1 + 5e-3)
    # the on-span mask: an axle is on the span from its entry to its exit
    for j, d in enumerate(cr_offsets(r)):
        x = cr.front - d
        np.testing.assert_array_equal(cr.on_span[j], (x >= 0) & (x <= r.case.bridge.span))


def cr_offsets(result) -> tuple[float, ...]:
    return tuple(result.case.vehicle.axle_offsets)


# ----------------------------------------------------------------------- exit codes


@pytest.mark.parametrize(
    "path, code",
    [(p, 0) for p in sorted((CASES / "good").glob("*.toml"))]
    + [(p, 1) for p in sorted((CASES / "failing").glob("*.toml"))],
    ids=lambda x: x.name if isinstance(x, Path) else str(x),
)
def test_run_exit_status_is_exactly_the_verdict(path, code):
    res = runner.invoke(app, ["run", str(path), "--json", "-", "--quiet"])
    data = json.loads(res.stdout)
    verdicts = {c["verdict"] for c in data["checks"]}
    if code == 0:
        assert data["verdict"] == "pass" and verdicts <= {"covered"}, verdicts
    else:
        assert data["verdict"] == "fail" and "exceeded" in verdicts
    assert res.exit_code == code, res.output


def _verify(args, case="example-1-defaults.toml"):
    return runner.invoke(
        app,
        ["verify", str(ROOT / "examples" / case), "--monte-carlo", "60", "--seed", "3",
         "--json", "-", *args],
    )


def test_verify_exit_1_when_the_ensemble_disagrees(monkeypatch):
    # an ensemble sigma 50 % off is far outside 3 standard errors (3/sqrt(120) = 27 %)
    import vbicheck.verification as verification

    name = "model_ensemble" if hasattr(verification, "model_ensemble") else "ensemble"
    real = getattr(verification, name)

    def off(*args, **kwargs):
        out = real(*args, **kwargs)
        object.__setattr__(out, "sigma", 1.5 * out.sigma)
        return out

    monkeypatch.setattr(verification, name, off)
    res = _verify([])
    data = json.loads(res.stdout)
    assert data["points"] and not data["agree"]
    assert res.exit_code == 1, res.output


def test_verify_exit_0_when_it_agrees_and_every_output_is_compared():
    from vbicheck.workflow import case_model

    # (the default ensemble, the smallest that resolves 10 %: at N = 60 an agreement
    # decides nothing, exit 3)
    res = runner.invoke(app, ["verify", str(ROOT / "examples" / "example-1-defaults.toml"),
                              "--seed", "3", "--json", "-"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["decided"] and data["n_samples"] > 600
    assert _verify([]).exit_code == 3
    # 4 positions x every output of the crossing, each with a positive spectral sigma:
    # agreement is never claimed over an empty or partial comparison
    model = case_model(load_case(ROOT / "examples" / "example-1-defaults.toml"))
    names = set(model.crossing(35.0, model.resolve([35.0]), False).outputs)
    assert {"deflection:span-1", "force:axle-1", "acceleration:body"} <= names
    # ...except a support's shear and reaction where the axle stands on the far support
    # (x = L, the last position): they jump there, and the two methods may take either side
    # (the sprung mass gave 0.64 of the spectral sigma, an exploratory tester's case)
    jumpy = {n for n in names if n.startswith(("shear:", "reaction:"))}
    assert jumpy and len(data["points"]) == 4 * len(names) - len(jumpy)
    assert {p["output"] for p in data["points"]} == names
    last = max(p["position"] for p in data["points"])
    assert not {p["output"] for p in data["points"] if p["position"] == last} & jumpy
    assert all(p["spectral"] > 0 and p["agree"] for p in data["points"])


def test_verify_must_not_pass_without_a_random_part(monkeypatch):
    # a zero spectral sigma against a non-zero ensemble disagrees, and nothing compared
    # is never agreement (all([]) is True)
    # the spectral path returns no random part (variance zero everywhere)
    from vbicheck.core.model import Model

    real = Model.crossing
    monkeypatch.setattr(
        Model, "crossing", lambda self, speed, resolution, random=True: real(
            self, speed, resolution, False)
    )
    res = _verify([])
    assert res.exit_code == 1, res.output


# ------------------------------------------------------------ every reported maximum


def test_every_reported_maximum_is_the_maximum_of_its_history(example2_result):
    # Each number of a result row is the extreme of one history of the crossing
    # (the paper's Eqs. 25-26 for DAF and DLC), recomputed here with numpy. The reported
    # value is the sampled extreme refined by a parabola, which may only move it outwards,
    # by less than 1e-4 relative (observed below 1e-5; the accuracy target is 1e-3).
    r = example2_result
    ref = r.statics
    cr = r.crossings[35.0]
    det = cr.deterministic
    na = cr.n_axles

    def between(reported, sampled, scale=None):
        scale = abs(sampled) if scale is None else scale
        assert sampled - 1e-12 * scale <= reported <= sampled + 1e-4 * scale, (reported, sampled)

    for label in ("smooth", "good", "poor"):
        row = r.row(35.0, label)
        sig = _sigma(cr, row.roughness_coefficient)
        between(row.daf, float(np.max(np.abs(det[0]) + sig[0])) / ref.deflection)
        between(row.daf_moment, float(np.max(np.abs(det[1]) + sig[1])) / ref.moment)
        between(row.max_deterministic_deflection, float(np.max(np.abs(det[0]))))
        between(row.max_deterministic_moment, float(np.max(np.abs(det[1]))))
        between(row.max_rms_deflection, float(np.max(sig[0])))
        between(row.max_rms_moment, float(np.max(sig[1])))
        between(row.max_rms_body_acceleration, float(np.max(sig[2 + na])))
        for j in range(na):
            on = cr.on_span[j]
            between(row.max_rms_axle_force[j], float(np.max(sig[2 + j][on])),
                    ref.axle_loads[j])
            between(row.dlc[j], float(np.max((det[2 + j] + sig[2 + j])[on])) / ref.axle_loads[j])
        if label != "smooth":
            k = int(np.argmax(sig[0]))
            assert row.position_of_max_rms_deflection == pytest.approx(cr.front[k], abs=1e-9)
    # the static references: Eq. (24) superposed over the two 196.2 kN axles 2 m apart,
    # symmetric about mid-span (b = 19 m); the moment P (L/4 + (L/2 - S)/2) with one axle
    # at mid-span (the influence line b/2 is linear on each half, so 19 P either way)
    L, ei, p = 40.0, 1.275e11, 196.2e3
    b = 19.0
    assert ref.deflection == pytest.approx(2 * p * b * (3 * L**2 - 4 * b**2) / (48 * ei),
                                           rel=1e-9)
    assert ref.moment == pytest.approx(p * (L / 4 + (L / 2 - 2.0) / 2), rel=1e-9)
    assert ref.axle_loads == pytest.approx((p, p), rel=1e-12)


def test_peak_refinement_stops_at_the_ends_masks_and_jumps():
    # every maximum above is a sampled maximum refined by the parabola through the largest
    # sample and its neighbours: the sample itself at an end of the history, never across
    # a masked-out sample or a jump
    from vbicheck.core.amplification import peak

    assert peak(np.array([3.0, 2.0, 0.5])) == (3.0, 0)  # at the first sample
    assert peak(np.array([0.5, 2.0, 3.0])) == (3.0, 2)  # at the last sample
    # masked: the largest sample (9) is off the span, the on-span maximum is 3 at index 3
    on = np.array([False, True, True, True, True])
    value, k = peak(np.array([9.0, 1.0, 2.5, 3.0, 2.0]), on)
    assert k == 3 and 3.0 < value < 3.1
    assert peak(np.array([9.0, 1.0, 2.5, 3.0]), np.array([False, True, True, True])) == (3.0, 3)
    # no parabola across a jump next to the maximum
    x = np.arange(10.0)
    assert peak(5.0 - 0.7 * (x - 4.3) ** 2, jumps=np.array([5]))[0] == 5.0 - 0.7 * 0.3**2


# the refinement once used 0.25 for 1/8 (twice the correction): fixed, pinned here
def test_peak_refinement_is_the_vertex_of_the_parabola():
    from vbicheck.core.amplification import peak

    x = np.arange(10.0)
    value, k = peak(5.0 - 0.7 * (x - 4.3) ** 2)
    assert k == 4
    assert value == pytest.approx(5.0, abs=1e-12)
