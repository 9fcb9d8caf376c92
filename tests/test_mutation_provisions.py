"""Provision rules and allowances at the places mutation testing found unpinned.

Written against the survivors of ``benchmarks/mutation.sh check`` (docs/validation.md,
"Mutation testing"). Every expected value here is worked by hand from the rule's formula
(closed form) and the interval's ends; the tolerances are round-off (1e-12) because the
rules are evaluated in a few floating-point operations.
"""

from __future__ import annotations

import math

import pytest

from vbicheck.provisions.rules import (
    Interval,
    LinearDecay,
    Logarithmic,
    Piecewise,
    Reciprocal,
    Table,
    parse,
)

INF = math.inf
EPS = 1e-12  # round-off of a few floating-point operations on numbers of order 1


def iv(lo: float, hi: float, lo_closed: bool = True, hi_closed: bool = True) -> Interval:
    return Interval(lo=lo, hi=hi, lo_closed=lo_closed, hi_closed=hi_closed)


# a table falling to a minimum at x = 10 and rising to a constant tail from x = 20
TABLE = Table(points=[[0.0, 1.4], [10.0, 1.2], [20.0, 1.3], [INF, 1.3]])


@pytest.mark.parametrize("interval, expected", [
    (iv(5, 15), (1.2, 1.3)),        # the minimum at the inner point x = 10; ends 1.3 and 1.25
    (iv(12, 25), (1.22, 1.3)),      # no outer point (x = 0, y = 1.4) may enter the range
    (iv(25, INF), (1.3, 1.3)),      # the constant tail, not the y of the second point
    (iv(0, INF), (1.2, 1.4)),
    (iv(-INF, -5), (1.4, 1.4)),     # below the table the first y holds (np.interp's clamp)
])
def test_table_value_range_is_the_range_of_its_values(interval, expected):
    lo, hi = TABLE.value_range(interval)
    assert lo == pytest.approx(expected[0], abs=EPS)
    assert hi == pytest.approx(expected[1], abs=EPS)


@pytest.mark.parametrize("x, expected", [(15.0, 1.25), (20.0, 1.3), (25.0, 1.3), (1e300, 1.3)])
def test_table_with_an_infinite_last_point_continues_the_last_value(x, expected):
    assert TABLE.evaluate(x) == pytest.approx(expected, abs=EPS)
    short = Table(points=[[0.0, 1.4], [INF, 1.4]])
    assert short.evaluate(x) == 1.4


def test_reciprocal_value_range():
    # I = 50 / (L + 125) (AASHTO Standard, L in ft): monotone falling to 0 at infinity
    r = Reciprocal(a=50.0, b=125.0)
    assert r.value_range(iv(0, INF)) == pytest.approx((0.0, 0.4), abs=EPS)
    assert r.value_range(iv(10, 100)) == pytest.approx((50 / 225, 50 / 135), abs=EPS)
    capped = Reciprocal(a=50.0, b=125.0, cap=0.3)
    assert capped.value_range(iv(0, INF)) == pytest.approx((0.0, 0.3), abs=EPS)
    # a pole at an end is an infinite supremum with the sign of a
    assert Reciprocal(a=2.0, b=-1.0).value_range(
        iv(1, 3, lo_closed=False)) == (1.0, INF)


def test_logarithmic_value_range():
    unit = Logarithmic(c0=0.0, c1=1.0)   # ln(x)
    assert unit.value_range(iv(1, math.e)) == pytest.approx((0.0, 1.0), abs=EPS)
    # at x -> 0 ln(x) -> -inf (c1 > 0): no math domain error at the open end
    assert Logarithmic(c0=1.5, c1=0.1).value_range(
        iv(0, 1, lo_closed=False)) == (-INF, 1.5)
    assert Logarithmic(c0=1.5, c1=0.0).value_range(
        iv(0, INF, lo_closed=False)) == (1.5, 1.5)


def test_linear_decay_value_range():
    # a (1 - x / b): falls without bound for a, b > 0
    d = LinearDecay(a=1.0, b=10.0)
    assert d.value_range(iv(0, INF)) == (-INF, 1.0)
    assert d.value_range(iv(0, 5)) == pytest.approx((0.5, 1.0), abs=EPS)
    rising = LinearDecay(a=-0.5, b=10.0)
    assert rising.value_range(iv(0, INF)) == (-0.5, INF)
    zero = LinearDecay(a=0.0, b=10.0)
    assert zero.value_range(iv(0, INF)) == (0.0, 0.0)   # identically zero, not nan


# 0.3 up to 5 inclusive, 3/(5 + x) from 5 (exclusive) to 20 (exclusive), 0.1 from 20 on
PIECEWISE = parse(dict(form="piecewise", segments=[
    dict(form="constant", value=0.3, to=5.0),
    dict(form="reciprocal", a=3.0, b=5.0, to=20.0, include_to=False),
    dict(form="constant", value=0.1, to=INF)]), Piecewise)


@pytest.mark.parametrize("interval, parts", [
    (iv(0, INF), [(0, 0, 5, True, True), (1, 5, 20, False, False), (2, 20, INF, True, True)]),
    (iv(5, 5), [(0, 5, 5, True, True)]),
    (iv(0, 5, hi_closed=False), [(0, 0, 5, True, False)]),
    (iv(5, 30, lo_closed=False), [(1, 5, 20, False, False), (2, 20, 30, True, True)]),
    (iv(6, 8), [(1, 6, 8, True, True)]),
    (iv(20, 40, lo_closed=False), [(2, 20, 40, False, True)]),
    (iv(25, 30), [(2, 25, 30, True, True)]),
    # x = 20 belongs to the last segment (the middle one excludes its end)
    (iv(20, 20), [(2, 20, 20, True, True)]),
    (iv(2, 20), [(0, 2, 5, True, True), (1, 5, 20, False, False), (2, 20, 20, True, True)]),
    (iv(2, 20, hi_closed=False), [(0, 2, 5, True, True), (1, 5, 20, False, False)]),
])
def test_piecewise_segment_intervals_follow_the_segment_ends(interval, parts):
    got = [(i, p.lo, p.hi, p.lo_closed, p.hi_closed)
           for i, p in PIECEWISE.segment_intervals(interval)]
    assert got == parts
    # each part is where its segment applies: the rule's own choice of segment agrees
    for i, p in PIECEWISE.segment_intervals(interval):
        for x in (p.lo, (p.lo + p.hi) / 2 if math.isfinite(p.hi) else p.lo + 1, p.hi):
            if math.isfinite(x) and p.contains(x):
                assert PIECEWISE.evaluate(x) == PIECEWISE.segments[i].evaluate(x)


def test_piecewise_value_range_at_a_closed_end_uses_the_segment_that_applies():
    assert PIECEWISE.evaluate(20.0) == 0.1
    assert PIECEWISE.value_range(iv(20, 20)) == (0.1, 0.1)
    assert PIECEWISE.value_range(iv(2, 20)) == pytest.approx((0.1, 0.3), abs=EPS)
    assert PIECEWISE.value_range(iv(6, 8)) == pytest.approx((3 / 13, 3 / 11), abs=EPS)


# --------------------------------------------------------------------------------------
# the loader: what a provision file may say (a refusal is exit 2 naming file and field;
# an acceptance lets its value reach a verdict)

from pathlib import Path  # noqa: E402

from test_provisions_loading import BASE, refused  # noqa: E402

from vbicheck.errors import ProvisionError  # noqa: E402
from vbicheck.provisions import load_file  # noqa: E402
from vbicheck.provisions.model import PerEffect  # noqa: E402

TABLE_RULE = '[rule]\nform = "table"\npoints = {points}\n'
SANE_POINTS = "[[0.0, 1.3], [10.0, 1.4], [inf, 1.4]]"


def provision(tmp_path: Path, rule: str = TABLE_RULE.format(points=SANE_POINTS), *,
              kind: str = "factor", vmin: str = "1.0", vmax: str = "inf",
              min_inc: str = "true", replace: tuple[tuple[str, str], ...] = (),
              extra: str = "") -> Path:
    text = BASE.format(kind=kind, vmin=vmin, vmax=vmax, min_inc=min_inc, rule=rule)
    for old, new in replace:
        assert old in text, old
        text = text.replace(old, new, 1)
    path = tmp_path / "x" / "1" / "t.toml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text + extra)
    return path


INCLUDED = (('kind = "included"\nsymbol = "X"\nunit = "-"', 'kind = "included"'),
            ('name = "frequency"\nsymbol = "f"\nunit = "Hz"\ndescription = "frequency"',
             'name = "none"'),
            ("[valid]\nmin = 1.0\nmax = inf\nmin_inclusive = true\n", ""))


@pytest.mark.parametrize("points, field, hint", [
    ("[[0.0, 1.3], [10.0, inf]]", "rule.points[1]", "must be finite"),
    ("[[0.0, nan], [10.0, 1.3]]", "rule.points[0]", "must be finite"),
    ("[[nan, 1.3], [10.0, 1.3]]", "rule.points[0]", "must be finite"),
    ("[[-inf, 1.3], [10.0, 1.3]]", "rule.points[0]", "must be finite"),
    ("[[1.0, 1.3], [5.0, 1.4], [3.0, 1.3], [inf, 1.3]]", "rule.points[2]",
     "x = 3 must be above the previous x = 5 "),
    ("[[1.0, 1.3], [5.0, 1.4], [5.0, 1.2], [inf, 1.2]]", "rule.points[2]",
     "x = 5 must be above the previous x = 5 "),
    ("[[0.0, 1.3], [10.0, 1.4], [inf, 1.5]]", "rule.points[2]",
     "its y must equal the previous y = 1.4, got 1.5"),
])
def test_table_points_refused(tmp_path, points, field, hint):
    refused(provision(tmp_path, TABLE_RULE.format(points=points)), f": {field}: ", hint)


def test_cap_and_floor(tmp_path):
    rule = TABLE_RULE.format(points=SANE_POINTS)
    refused(provision(tmp_path, rule + "cap = 1.3\nfloor = 1.35\n"), ": rule.floor: ",
            "1.35 is above cap 1.3")
    same = load_file(provision(tmp_path, rule + "cap = 1.35\nfloor = 1.35\n"))
    assert same.daf(frequency=1.0) == 1.35 and same.daf(frequency=50.0) == 1.35


PIECE = ('[rule]\nform = "piecewise"\n\n[[rule.segments]]\nto = {to0}\n{seg0}\n\n'
         '[[rule.segments]]\nto = inf\nform = "constant"\nvalue = 1.3\n')


@pytest.mark.parametrize("to0, seg0, second_to, field, hint", [
    ("3.0", 'form = "constant"\nvalue = 1.4', "3.0", "rule.segments[1].to",
     "3 must be above the previous segment's end 3"),
    ("3.0", 'form = "table"\npoints = [[0.0, 1.4], [2.0, 1.3], [1.0, 1.3]]', "inf",
     "rule.segments[0].points[2]", "must be above the previous x = 2"),
    ("3.0", 'form = "reciprocal"\na = 0.5\nb = -2.0', "inf", "rule.segments[0].b",
     "a/(b + x) must stay finite"),
    ("3.0", 'form = "logarithmic"\nc0 = 1.3\nc1 = 0.01', "inf", "valid.min",
     "the logarithmic form needs x > 0"),
])
def test_piecewise_segments_are_checked_with_their_own_field(tmp_path, to0, seg0, second_to,
                                                            field, hint):
    rule = PIECE.format(to0=to0, seg0=seg0).replace("to = inf", f"to = {second_to}", 1)
    vmin = "0.0" if "logarithmic" in seg0 else "1.0"
    refused(provision(tmp_path, rule, vmin=vmin), f": {field}: ", hint)


@pytest.mark.parametrize("rule, vmin, min_inc, field", [
    ('form = "logarithmic"\nc0 = 1.3\nc1 = 0.01', "0.0", "true", "valid.min"),
    # ln x needs x > 0 (floor: ln x -> -inf at x -> 0; cap: ln x -> inf)
    ('form = "logarithmic"\nc0 = 1.3\nc1 = 0.01\nfloor = 1.0\ncap = 2.0', "0.0", "false",
     None),
    ('form = "logarithmic"\nc0 = 1.3\nc1 = 0.01\nfloor = 1.0\ncap = 2.0', "0.5", "true", None),
    ('form = "reciprocal"\na = 0.5\nb = -2.0', "1.0", "true", "rule.b"),   # b + x < 0
    ('form = "reciprocal"\na = 0.5\nb = -1.0', "1.0", "true", "rule.b"),   # b + x = 0
    ('form = "reciprocal"\na = 0.5\nb = -1.0', "2.0", "true", None),       # b + x >= 1
])
def test_domain_of_the_rule_over_the_valid_range(tmp_path, rule, vmin, min_inc, field):
    kind = "increment" if "reciprocal" in rule else "factor"
    path = provision(tmp_path, "[rule]\n" + rule + "\n", kind=kind, vmin=vmin,
                     min_inc=min_inc)
    if field:
        refused(path, f": {field}: ")
    else:
        p = load_file(path)
        x = float(vmin) + 1.0
        expected = (1.3 + 0.01 * math.log(x) if "logarithmic" in rule
                    else 1.0 + 0.5 / (x - 1.0))
        assert p.daf(frequency=x) == pytest.approx(expected, abs=EPS)


@pytest.mark.parametrize("replace, extra, field, hint", [
    ((("edition = \"1\"", "edition = \"1\"\nsuperseded_by = \"t\""),), "",
     "code.superseded_by", "the id of the provision"),
    ((('symbol = "X"', 'symbol = "-"'),), "", "quantity.symbol", "required"),
    ((('unit = "-"', 'unit = "%"'),), "", "quantity.unit", "not allowed for a factor"),
    ((("max = inf", "max = -inf"),), "", "valid.max", "must be a number or inf"),
    ((("max = inf", "max = 1.0"),), "", "valid.max", "must be above valid.min"),
    ((), "\n[[status_range]]\nmin = 2.0\nmax = 2.0\nstatus = \"unconfirmed\"\nnote = \"n\"\n",
     "status_range[0].max", "must be above min"),
    ((), "\n[[status_range]]\nmin = 2.0\nmax = nan\nstatus = \"unconfirmed\"\nnote = \"n\"\n",
     "status_range[0].max", "must be above min"),
    (INCLUDED[:1] + INCLUDED[2:], "", "variable.name", "an included provision has no "),
    (INCLUDED[:2], "", "valid", "has no rule or valid range"),
])
def test_provision_fields_refused(tmp_path, replace, extra, field, hint):
    included = any("included" in new for _, new in replace)
    rule = "" if included else TABLE_RULE.format(points=SANE_POINTS)
    kind = "included" if included else "factor"
    refused(provision(tmp_path, rule, kind=kind, replace=replace, extra=extra),
            f": {field}: ", hint)


def test_an_included_provision_without_effects_symbol_or_rule_loads(tmp_path):
    path = provision(tmp_path, "", kind="included",
                     replace=INCLUDED + (('effects = ["moment"]\n', ""),))
    p = load_file(path)
    assert p.included and p.effects == ()


def test_a_loaded_provision_keeps_its_citation_and_supersession(tmp_path):
    path = provision(tmp_path, replace=(
        ('name = "T"', 'name = " T "'), ('title = "Test code"', 'title = " Test code "'),
        ('edition = "1"', 'edition = " 1 "\nsuperseded_by = "aashto-lrfd"\n'
                          'superseded_note = "replaced in 2 (a test)"'),
        ('clause = "1"', 'clause = " 2.3 "'), ('table = "1"', 'table = " 4 "')))
    p = load_file(path)
    assert (p.code, p.title, p.edition, p.clause, p.table) == ("T", "Test code", "1", "2.3", "4")
    assert p.citation == "Test code, 1, 2.3, 4"
    assert (p.superseded_by, p.superseded_note) == ("aashto-lrfd", "replaced in 2 (a test)")


def test_per_effect_selector_with_a_place_loads(tmp_path):
    extra = ('\n[[per_effect]]\neffects = ["moment:span", "shear:end-support"]\n'
             'take = "mode-1"\nstatus = "unconfirmed"\nsource = "a test"\n')
    p = load_file(provision(tmp_path, extra=extra))
    assert p.per_effect[0].effects == ("moment:span", "shear:end-support")


def test_per_effect_matches_each_selector():
    pe = PerEffect(effects=("deflection", "moment:support", "shear:end-support",
                            "reaction:interior-support"),
                   take="span", status="unconfirmed", source="a test")
    assert pe.matches("deflection", "span", False)
    assert pe.matches("moment", "support", False) and pe.matches("moment", "support", True)
    assert not pe.matches("moment", "span", False)
    assert pe.matches("shear", "support", True) and not pe.matches("shear", "support", False)
    assert pe.matches("reaction", "support", False)
    assert not pe.matches("reaction", "support", True)
    assert not pe.matches("shear", "span", False)


def test_refusals_are_provision_errors_not_crashes(tmp_path):
    # every refusal above is a ProvisionError (exit 2), never another exception
    with pytest.raises(ProvisionError):
        load_file(provision(tmp_path, TABLE_RULE.format(points="[[0.0, 1.3], [10.0, inf]]")))


# --------------------------------------------------------------------------------------
# the allowance of a provision for one effect: the length it takes and how it says so

from vbicheck.compare import run_checks  # noqa: E402
from vbicheck.provisions import evaluate, get_provision  # noqa: E402
from vbicheck.provisions.evaluate import allowance_curve  # noqa: E402
from vbicheck.quantities import BridgeQuantities  # noqa: E402

TWO = BridgeQuantities(frequencies=(3.0,), spans=(30.0, 40.0))
EQUAL = BridgeQuantities(frequencies=(3.0,), spans=(30.0, 30.0))
ONE = BridgeQuantities(frequencies=(3.0,), spans=(30.0,))


@pytest.mark.parametrize("pid, q, effect, basis, value", [
    # AASHTO Standard I = 50/(L + 125) with L in ft (30 m = 98.43 ft), the span the section
    # lies in for a positive moment, the mean of the adjacent spans for a negative moment
    ("aashto-standard", TWO, "moment:span-2", "L = 131.2 ft (40 m), span 2",
     1 + 50 / (40 / 0.3048 + 125)),
    ("aashto-standard", TWO, "moment:support-2", "L = 114.8 ft (35 m), mean of spans 30 and 40 m",
     1 + 50 / (35 / 0.3048 + 125)),
    ("aashto-standard", TWO, "reaction:support-1", "L = 98.43 ft (30 m), end span",
     1 + 50 / (30 / 0.3048 + 125)),
    ("aashto-standard", ONE, "moment:span-1", "L = 98.43 ft (30 m)",
     1 + 50 / (30 / 0.3048 + 125)),
    # IRC:6 (RC) 4.5/(6 + L), no per-effect rule: the one adjacent span at an end support,
    # the common length of two equal spans at an interior one
    ("irc6-rc", TWO, "shear:support-1", "L = 30 m, end span", 1 + 4.5 / 36),
    ("irc6-rc", TWO, "shear:support-3", "L = 40 m, end span", 1 + 4.5 / 46),
    ("irc6-rc", EQUAL, "moment:support-2", "L = 30 m", 1 + 4.5 / 36),
    ("irc6-rc", ONE, "shear:support-1", "L = 30 m", 1 + 4.5 / 36),
    ("irc6-rc", ONE, "moment:span-1", "L = 30 m", 1 + 4.5 / 36),
])
def test_allowance_basis_names_the_length_taken(pid, q, effect, basis, value):
    a = evaluate(get_provision(pid), q, effect)
    assert a.basis == basis
    assert a.value == pytest.approx(value, abs=EPS)


def test_unequal_spans_at_an_interior_support_without_a_rule_are_not_applicable():
    a = evaluate(get_provision("irc6-rc"), TWO, "moment:support-2")
    assert a.value is None and a.verdict == "not applicable"
    assert a.reason == ("at support 2 between spans of 30 and 40 m the provision does not say "
                        "which length to take")


def test_an_included_allowance_carries_the_provision_status():
    p = get_provision("sia261")
    a = evaluate(p, ONE, "moment:span-1")
    assert a.value is None and a.verdict == "included" and a.status == p.status


def test_allowance_curve_passes_axles_and_joint_distance():
    # CSA S6 by number of axles (1.4, 1.3, 1.25 for 1, 2, 3 axles); EN 1991-2 fatigue
    # near a joint by the distance from it (1.3 at the joint falling to 1 at 6 m)
    csa = get_provision("csa-s6")
    for n in (1, 2, 3):
        (v,) = allowance_curve(csa, [3.0], n_axles=n)
        assert v == csa.daf(frequency=3.0, n_axles=n)
    assert list(allowance_curve(csa, [3.0], n_axles=2)) == [1.3]
    joint = get_provision("en1991-2-fatigue-joint")
    assert list(allowance_curve(joint, [1.0, 3.0], joint_distance=3.0)) == [1.15, 1.15]
    assert math.isnan(allowance_curve(joint, [3.0])[0])   # not given: not applicable


def test_check_to_dict_verdict_is_the_plain_string():
    (c,) = run_checks([type("R", (), {"speed": 20.0, "surface": "good", "daf": 1.1,
                                      "daf_moment": 1.1, "error": {"daf": 0.0}})()],
                      provision_ids=["aashto-lrfd"], effect="deflection", f1_hz=3.0,
                      span=40.0, n_axles=2)
    d = c.to_dict()
    assert type(d["verdict"]) is str and d["verdict"] == "covered"


def q1(f: float | None) -> BridgeQuantities:
    return BridgeQuantities(frequencies=() if f is None else (f,), spans=(40.0,))


SIA160_OUT = ("f0 = 1.5 Hz is outside the valid range f0 >= 2 Hz (below 2 Hz the SIA 160 value "
              "was not found in any source; a branch falling to about 1.4 is only recalled); "
              "not extrapolated")


@pytest.mark.parametrize("pid, q, effect, fields", [
    ("sia160", q1(1.5), "moment:span-1",
     (None, "not applicable", SIA160_OUT, "secondary source", "f0 = 1.5 Hz", True, "")),
    ("sia160", q1(3.0), "moment:span-1", (1.8, None, "", "secondary source", "f0 = 3 Hz", True,
                                          "")),
    ("sia160", q1(4.5), "moment:span-1",
     (1.6, None, "the transition between 4 and 5 Hz is presumed linear; whether the plateau "
      "ends at 4 or 4.5 Hz is not confirmed", "unconfirmed", "f0 = 4.5 Hz", True, "")),
    ("sia160", q1(None), "moment:span-1",
     (None, "not applicable", "needs the fundamental frequency of the bridge f0 [Hz], which is "
      "not given", "secondary source", "", True, "")),
    ("aashto-lrfd", q1(3.0), "deflection:span-1",
     (1.33, None, "", "confirmed", "", False,
      "aashto-lrfd covers moment, shear, reaction, not deflection: compared as asked")),
    ("sia261", q1(3.0), "moment:span-1",
     (None, "included", "dynamic amplification is included in the characteristic values of "
      "SIA 261 road traffic load model (Eurocode LM1-based with alpha factors); no separate "
      "factor to compare", "unconfirmed", "", True, "")),
])
def test_every_field_of_an_allowance(pid, q, effect, fields):
    a = evaluate(get_provision(pid), q, effect)
    got = (a.value, a.verdict, a.reason, a.status, a.basis, a.covers, a.note)
    assert got[0] == pytest.approx(fields[0], abs=EPS) if fields[0] else got[0] is None
    assert got[1:] == fields[1:]


def test_not_applicable_allowances_keep_their_note(tmp_path):
    # an effect the provision does not cover, outside its valid range / without its variable
    p = get_provision("sia160")
    for q in (q1(1.5), q1(None)):
        a = evaluate(p, q, "deflection:span-1")
        assert a.value is None and not a.covers and a.note.startswith("sia160 covers ")
        assert a.status == "secondary source"


def test_a_per_effect_rule_never_raises_the_provision_status(tmp_path):
    # the provision is unconfirmed; a rule marked confirmed must not make it so
    extra = ('\n[[per_effect]]\neffects = ["moment"]\ntake = "mode-1"\nstatus = "confirmed"\n'
             'source = "a test"\n')
    p = load_file(provision(tmp_path, extra=extra))
    a = evaluate(p, BridgeQuantities(frequencies=(3.0,), spans=(30.0, 40.0)), "moment:span-2")
    assert a.status == "unconfirmed" and a.reason == ""


def test_daf_without_a_finite_variable_is_not_applicable():
    from vbicheck.errors import NotApplicableError

    p = get_provision("irc6-rc")
    for span in (INF, math.nan):
        with pytest.raises(NotApplicableError, match="irc6-rc: needs a finite L"):
            p.daf(span=span)
    with pytest.raises(NotApplicableError, match="irc6-rc: needs a finite L"):
        p.value(None)
    with pytest.raises(NotApplicableError, match="irc6-rc: needs the span"):
        p.daf()
    assert math.isnan(allowance_curve(p, [3.0])[0])


@pytest.mark.parametrize("vmin, vmax, lo_inc, hi_inc, text", [
    (2.0, 10.0, True, True, "2 <= f <= 10 Hz"),
    (2.0, 10.0, False, False, "2 < f < 10 Hz"),
    (2.0, INF, True, True, "f >= 2 Hz"),
    (2.0, INF, False, True, "f > 2 Hz"),
    (-INF, 10.0, True, False, "f < 10 Hz"),
    (-INF, INF, True, True, "any f"),
])
def test_valid_range_text(vmin, vmax, lo_inc, hi_inc, text):
    import msgspec

    from vbicheck.provisions.model import ValidRange

    # the text of any range, an infinite min too (a file's min must be finite)
    r = ValidRange(min=0.0, max=vmax, min_inclusive=lo_inc, max_inclusive=hi_inc)
    msgspec.structs.force_setattr(r, "min", vmin)
    assert r.describe("f", "Hz") == text
    assert r.describe("n", "-") == text.replace("f", "n").replace(" Hz", "")


def test_valid_range_text_without_a_unit():
    from vbicheck.provisions.model import ValidRange

    r = ValidRange(min=1.0, max=INF, min_inclusive=True, max_inclusive=True)
    assert r.describe("n", "") == "n >= 1"


def test_out_of_range_reason_without_a_stated_reason(tmp_path):
    from vbicheck.errors import NotApplicableError

    p = load_file(provision(tmp_path))       # valid f >= 1 Hz, no reason given
    with pytest.raises(NotApplicableError) as exc:
        p.daf(frequency=0.5)
    assert str(exc.value) == ("t: f = 0.5 Hz is outside the valid range f >= 1 Hz; "
                              "not extrapolated")


def test_the_last_segment_keeps_a_closed_end_it_excludes():
    # the last segment applies beyond its end (Piecewise._segment), so a closed end of the
    # range at its excluded `to` is still its own
    p = parse(dict(form="piecewise", segments=[
        dict(form="constant", value=0.3, to=5.0),
        dict(form="constant", value=0.1, to=20.0, include_to=False)]), Piecewise)
    got = [(i, q.lo, q.hi, q.lo_closed, q.hi_closed) for i, q in p.segment_intervals(iv(0, 20))]
    assert got == [(0, 0, 5, True, True), (1, 5, 20, False, True)]
    assert p.evaluate(20.0) == 0.1
