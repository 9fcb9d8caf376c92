"""The loaded part of every effect's influence line and the axles that fit on it.

Closed forms written here: a simply supported span is loaded over the whole span for
every effect (deflection, moment, shear and reaction lines keep one sign over it); for
two equal spans the three-moment equation gives the hogging moment over the interior
support per unit load at a in span 1 as -a(L^2 - a^2)/(4 L^2) (and mirrored in span 2),
negative everywhere, so the hogging line is loaded over both spans, while a sagging
mid-span moment or deflection of span 1 changes sign at the interior support (span 1
only); the sagging moment at a section p of span 1 is
a (L - p)/L - a (L^2 - a^2)/(4 L^2) p/L for a load at a < p, zero at
a0 = L sqrt((5p - 4L)/p). Axle counts follow from the offsets by hand. The last test runs a
case end to end: the loaded lengths and axle counts reach the checks and the JSON.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from vbicheck.case import parse_case
from vbicheck.core.bridge import Bridge, ContinuousBridge, axles_on, loaded_part, make_bridge
from vbicheck.core.model import Model
from vbicheck.workflow import run_case

ROOT = Path(__file__).resolve().parents[1]
M, EI = 12000.0, 1.275e11
THREE_AXLES = (0.0, 4.3, 8.6)  # offsets [m]: spread 8.6 m


def parts(bridge, sections=(), offsets=None):
    return {e.name: bridge.loaded_part(e.oriented(e.sense or 1.0), offsets)
            for e in bridge.effects(sections)}


def test_simple_span_every_effect_is_loaded_over_the_span():
    L = 40.0
    p = parts(Bridge(L, M, EI), sections=(10.0,), offsets=THREE_AXLES)
    for name, part in p.items():
        # the ends are the bridge ends, exactly
        assert (part.start, part.end, part.length) == (0.0, L, L), name
        assert part.axles == 3, name
    assert p["moment:span-1"].peak == pytest.approx(20.0, abs=L / 48)  # a sample near L/2
    assert p["shear:support-1"].peak == 0.0 and p["shear:support-2"].peak == L
    assert p["moment:x=10"].peak == pytest.approx(10.0, abs=L / 48)


def test_two_equal_spans_hogging_over_both_sagging_over_one():
    L = 30.0
    b = ContinuousBridge((L, L), M, EI)
    # the closed form the test relies on: the hogging line (design sense) keeps its sign
    hog = next(e for e in b.effects() if e.name == "moment:support-2")
    a = np.linspace(0.5, L - 0.5, 59)
    assert np.allclose(b.influence(hog, a), a * (L**2 - a**2) / (4 * L**2), rtol=1e-12)
    p = parts(b)
    assert (p["moment:support-2"].start, p["moment:support-2"].end) == (0.0, 2 * L)
    for name in ("moment:span-1", "deflection:span-1", "reaction:support-1",
                 "shear:support-1"):
        assert (p[name].start, p[name].end) == (0.0, L), name
    for name in ("moment:span-2", "deflection:span-2", "reaction:support-3"):
        assert (p[name].start, p[name].end) == (L, 2 * L), name
    # the interior reaction and the face shear of support 2 (span 1's face) lift for a
    # load on either span: +a/L + a(L^2 - a^2)/(4 L^3) in span 1, and the hogging moment
    # over L in span 2
    assert p["reaction:support-2"].length == p["shear:support-2"].length == 2 * L


def test_three_spans_hogging_over_the_two_adjacent_spans():
    spans = (25.0, 35.0, 25.0)
    p = parts(ContinuousBridge(spans, M, EI))
    assert (p["moment:support-2"].start, p["moment:support-2"].end) == (0.0, 60.0)
    assert (p["moment:support-3"].start, p["moment:support-3"].end) == (25.0, 85.0)
    assert (p["moment:span-2"].start, p["moment:span-2"].end) == (25.0, 60.0)


def test_a_zero_inside_a_span_against_the_three_moment_closed_form():
    L, x = 30.0, 28.0
    b = ContinuousBridge((L, L), M, EI)
    (e,) = [e for e in b.effects((x,)) if e.name == "moment:x=28"]
    part = b.loaded_part(e.oriented(1.0))
    a0 = L * np.sqrt((5 * x - 4 * L) / x)  # 25.3546... m
    # the cubic's root, to round-off of the fit (1e-9 m on a 30 m span)
    assert part.start == pytest.approx(a0, abs=1e-9) and part.end == L


def test_line_with_sign_changes_that_is_not_a_cubic_is_bisected():
    # positive on (0, 10) and (20, 30), larger on the first
    def line(x):
        x = np.asarray(x)
        return np.sin(np.pi * x / 10.0) * (1.0 - x / 100.0)

    part = loaded_part(line, 30.0, ())
    assert part.start == 0.0 and part.end == pytest.approx(10.0, abs=1e-9)
    lobe = loaded_part(lambda x: -line(x), 30.0, ())
    assert lobe.start == pytest.approx(10.0, abs=1e-9) and lobe.end == pytest.approx(20.0, abs=1e-9)
    nowhere = loaded_part(lambda x: -1.0 - np.asarray(x) ** 2, 10.0, ())
    assert nowhere.length == 0.0
    assert axles_on(THREE_AXLES, nowhere.length) == 0


@pytest.mark.parametrize("length, count", [
    (4.0, 1),    # shorter than one spacing: one axle at a time
    (4.3, 1),    # exactly one spacing: the other axle stands on the zero at the end
    (6.0, 2),
    (8.6, 2),    # exactly the spread: not three at once
    (8.7, 3),
    (20.0, 3),
])
def test_axles_that_fit_on_a_loaded_length(length, count):
    assert axles_on(THREE_AXLES, length) == count
    assert axles_on(THREE_AXLES[::-1], length) == count  # order of the offsets is free


@pytest.mark.parametrize("span, count", [(6.0, 2), (8.0, 2), (12.0, 3)])
def test_a_three_axle_vehicle_on_a_short_and_a_long_span(span, count):
    # spread 8.6 m longer than the span: fewer than three axles fit on the span at once
    for name, part in parts(Bridge(span, M, EI), offsets=THREE_AXLES).items():
        assert part.length == span and part.axles == count, name


def test_two_spans_count_per_effect():
    # 6 m + 30 m and a two-axle vehicle 8 m long: one axle on the short span's effects,
    # both on the long span's and on the hogging line (36 m)
    p = parts(ContinuousBridge((6.0, 30.0), M, EI), offsets=(0.0, 8.0))
    assert p["moment:span-1"].axles == p["reaction:support-1"].axles == 1
    assert p["moment:span-2"].axles == p["moment:support-2"].axles == 2
    assert p["moment:support-2"].length == 36.0


def test_loaded_parts_agree_with_a_fine_scan_of_the_line():
    # invariant: on unequal spans with values per span, every effect (user sections on
    # both sides of a zero included) against the positive run of a 1 mm scan
    b = make_bridge((18.0, 31.0, 22.0), (9000.0, 12000.0, 10000.0), (7e10, 1.3e11, 9e10))
    step = b.length / 71000
    xs = (np.arange(71000) + 0.5) * step  # between the supports: a touched zero is skipped
    for e in b.effects((2.0, 16.5, 20.0, 47.0, 69.0)):
        for sense in (1.0, -1.0):
            eff = e.oriented(sense) if e.sense == 0.0 else e
            part = b.loaded_part(eff)
            v = b.influence(eff, xs)
            pos = v > 1e-9 * np.abs(v).max()
            k = int(np.argmin(np.abs(xs - part.peak)))
            k = k if pos[k] else k + (1 if pos[min(k + 1, xs.size - 1)] else -1)
            assert pos[k], e.name
            lo, hi = k, k
            while lo > 0 and pos[lo - 1]:
                lo -= 1
            while hi < xs.size - 1 and pos[hi + 1]:
                hi += 1
            # the scan's run ends within a step of the part's ends
            assert part.start == pytest.approx(xs[lo], abs=2 * step), e.name
            assert part.end == pytest.approx(xs[hi], abs=2 * step), e.name


def sprung_mass_case(spans, sections):
    """A 40 t sprung mass on a continuous bridge of ``spans`` [m] (the paper's deck), one
    speed and class, with user ``sections`` [m]."""
    return parse_case(
        f"[bridge]\nspans = {list(spans)}\nmass_per_length = 12000.0\n"
        "flexural_rigidity = 1.275e11\n[vehicle]\nmodel = \"sprung-mass\"\n"
        "mass = 40000.0\nstiffness = 4.0e6\ndamping = 4.0e4\n[surface]\n"
        f"classes = [\"good\"]\n[analysis]\nspeeds = [25.0]\nsections = {list(sections)}\n")


def test_model_loaded_parts_use_the_vehicle_and_the_sections_sense():
    case = sprung_mass_case([6.0, 30.0], [35.0])
    model = Model(case.bridge, case.vehicle, settings=case.settings)
    p = model.loaded_parts
    assert list(p) == list(model.effect_names)
    assert all(part.axles == 1 for part in p.values())  # one axle
    assert p["moment:support-2"].length == 36.0
    # a section 1 m past the support: the sense of its larger static extreme, and the
    # part of that sign holding the line's extreme
    (sec,) = [e for e in model.effects if e.name == "moment:x=35"]
    assert p["moment:x=35"] == case.bridge.loaded_part(sec, case.vehicle.axle_offsets)


SHORT_END_SPAN = """
[bridge]
spans = [6.0, 30.0]
mass_per_length = 12000.0
flexural_rigidity = 1.275e11

[vehicle]
preset = "paper-half-car"  # the paper's half car, its axles 8 m apart
axle_spacing = 8.0

[surface]
classes = ["good"]

[analysis]
speeds = [20.0]
error_estimate = false

[check]
codes = ["ll", "ax"]
effect = "auto"
"""


def _provision(tmp_path: Path, shipped: str, old_id: str, new_id: str, effects: str,
               take: str) -> None:
    src = (ROOT / "codes" / shipped).read_text().replace(f'id = "{old_id}"',
                                                         f'id = "{new_id}"')
    path = tmp_path / new_id / "1" / f"{new_id}.toml"
    path.parent.mkdir(parents=True)
    path.write_text(src.partition("[[per_effect]]")[0] + f"""
[[per_effect]]
effects = {effects}
take = "{take}"
status = "unconfirmed"
source = "a test"
""")


def test_loaded_length_and_axles_on_the_influence_line_in_a_real_run(tmp_path):
    # 6 m + 30 m, two axles 8 m apart: one axle fits on the short span's lines, both on
    # the long span's and on the hogging line over both spans (36 m); the loaded-length
    # rule of a copy of irc6-rc (1 + 4.5/(6 + L)) and the axle-count rule of a copy of
    # csa-s6 (0.40 / 0.30 / 0.25 for 1 / 2 / 3+ axles) evaluate from the analysis
    _provision(tmp_path, "irc6/edition-not-stated/irc6-rc.toml", "irc6-rc", "ll",
               '["moment"]', "loaded-length")
    _provision(tmp_path, "csa-s6/s6-19/csa-s6.toml", "csa-s6", "ax", '["moment", "shear"]',
               "axles-on-influence-line")
    result = run_case(parse_case(SHORT_END_SPAN, codes_dirs=[tmp_path]), codes_dirs=[tmp_path])
    d = result.to_json_dict()
    parts = d["bridge"]["loaded_parts"]
    assert list(parts) == list(d["bridge"]["effects"])
    assert parts["moment:support-2"] == {"start": 0.0, "end": 36.0, "length": 36.0, "axles": 2}
    assert parts["moment:span-1"] == {"start": 0.0, "end": 6.0, "length": 6.0, "axles": 1}
    checks = {(c["code"], c["effect"]): c for c in d["checks"]}
    ll = checks["ll", "moment:support-2"]
    assert ll["allowance"] == 1 + 4.5 / 42 and ll["basis"] == (
        "L = 36 m, loaded length of moment:support-2")
    assert checks["ll", "moment:span-1"]["allowance"] == 1 + 4.5 / 12
    ax = checks["ax", "moment:span-1"]
    assert ax["allowance"] == 1.40 and ax["basis"] == (
        "n = 1, axle on the influence line of moment:span-1 (6 m)")
    assert checks["ax", "moment:support-2"]["allowance"] == 1.30
    # a kind without the rule: the vehicle's two axles, as before
    assert checks["ax", "reaction:support-1"]["basis"] == "n = 2"
