"""Provision bounds pinned at exact values (issue 15): inclusive and exclusive ends of the
valid range, status ranges at their edges, caps and floors, and allowances that fall below
their printed value by round-off.

Each bound is tested at the bound itself and at the adjacent floating-point numbers
(``math.nextafter``), so a ``<`` written as ``<=`` (or a flag ignored) fails a test.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from vbicheck.compare import run_checks
from vbicheck.errors import NotApplicableError
from vbicheck.provisions import BridgeQuantities, evaluate, get_provision, load_file

FT = 0.3048  # m per international foot (exact)


def up(x: float) -> float:
    return math.nextafter(x, math.inf)


def down(x: float) -> float:
    return math.nextafter(x, -math.inf)


USER = """\
format = 2
id = "{pid}"

[code]
name = "Test"
title = "Test code"
edition = "1"
clause = "1"
table = "1"

[applies_to]
load_model = "test"
load_effect = "test"
limit_state = "test"
effects = ["moment"]

[quantity]
kind = "increment"
symbol = "I"
unit = "-"

[variable]
name = "span"
symbol = "L"
unit = "m"
description = "span"

[valid]
min = 10.0
max = 20.0
min_inclusive = {min_inc}
max_inclusive = {max_inc}

[rule]
form = "constant"
value = 0.25

[source]
transcribed_from = "a test"
status = "secondary source"
mark = "C1"

[[status_range]]
min = 12.0
max = 15.0
status = "unconfirmed"
note = "between 12 and 15 m"
"""


def user(tmp_path: Path, min_inc: bool, max_inc: bool):
    pid = f"bounds-{int(min_inc)}{int(max_inc)}"
    path = tmp_path / "t" / "1" / f"{pid}.toml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(USER.format(pid=pid, min_inc=str(min_inc).lower(),
                                max_inc=str(max_inc).lower()))
    return load_file(path)


def applicable(p, span: float) -> bool:
    try:
        p.daf(span=span)
    except NotApplicableError:
        return False
    return True


@pytest.mark.parametrize("min_inc", [True, False])
@pytest.mark.parametrize("max_inc", [True, False])
def test_valid_range_ends_exactly(tmp_path: Path, min_inc: bool, max_inc: bool) -> None:
    p = user(tmp_path, min_inc, max_inc)
    assert applicable(p, 10.0) is min_inc
    assert applicable(p, 20.0) is max_inc
    assert applicable(p, up(10.0)) and applicable(p, down(20.0))   # just inside: always
    assert not applicable(p, down(10.0)) and not applicable(p, up(20.0))  # just outside
    assert p.valid.contains(10.0) is min_inc and p.valid.contains(20.0) is max_inc
    # the message states the range with the right operators
    with pytest.raises(NotApplicableError) as exc:
        p.daf(span=25.0)
    lo, hi = ("<=" if min_inc else "<"), ("<=" if max_inc else "<")
    assert f"10 {lo} L {hi} 20 m" in str(exc.value)


def test_status_range_is_open_at_both_ends(tmp_path: Path) -> None:
    p = user(tmp_path, True, True)
    assert p.status_at(12.0) == "secondary source"  # the ends keep the file's status
    assert p.status_at(15.0) == "secondary source"
    assert p.status_at(up(12.0)) == "unconfirmed"
    assert p.status_at(down(15.0)) == "unconfirmed"
    assert p.status_at(down(12.0)) == "secondary source"
    q = BridgeQuantities(spans=(12.0,))
    assert evaluate(p, q, "moment:span-1").status == "secondary source"
    a = evaluate(p, BridgeQuantities(spans=(13.0,)), "moment:span-1")
    assert a.status == "unconfirmed" and a.reason == "between 12 and 15 m"


def test_sia160_status_range_edges() -> None:
    # shipped: 4 < f0 < 5 Hz unconfirmed (the presumed linear transition), ends secondary
    p = get_provision("sia160")
    for f, status in ((4.0, "secondary source"), (up(4.0), "unconfirmed"),
                      (down(5.0), "unconfirmed"), (5.0, "secondary source")):
        assert p.status_at(f) == status, f
        q = BridgeQuantities.simple_span(f, 40.0, 2)
        assert evaluate(p, q, "moment:span-1").status == status, f


def test_sia160_lower_end_is_inclusive() -> None:
    p = get_provision("sia160")
    assert p.daf(frequency=2.0) == 1.8
    with pytest.raises(NotApplicableError):
        p.daf(frequency=down(2.0))


@pytest.mark.parametrize("pid", ["aashto-standard", "irc6-rc", "irc6-steel", "jra-steel",
                                 "jtg-d60", "ohbdc-1983"])
def test_exclusive_zero_lower_end(pid: str) -> None:
    # min = 0 exclusive: a span or frequency of exactly 0 is not applicable, the next
    # number up is (jtg-d60 and ohbdc-1983 have a frequency, the others a span)
    p = get_provision(pid)
    kw = "frequency" if p.variable.name == "frequency" else "span"
    with pytest.raises(NotApplicableError):
        p.daf(**{kw: 0.0})
    assert 1.0 <= p.daf(**{kw: 5e-324}) <= 3.0


def test_irc6_rc_cap_reached_at_exactly_3_m() -> None:
    # 4.5/(6 + L) <= 0.5: equal at L = 3 m (4.5/9 = 0.5 exactly in binary)
    p = get_provision("irc6-rc")
    assert p.daf(span=3.0) == 1.5
    assert p.daf(span=1.0) == 1.5          # capped (uncapped: 1 + 4.5/7 = 1.643)
    assert p.daf(span=3.0 + 1e-9) < 1.5   # (one ulp above 3 still rounds to 0.5)
    assert p.daf(span=4.0) == 1 + 4.5 / 10


def test_irc6_steel_and_aashto_standard_caps() -> None:
    steel = get_provision("irc6-steel")
    assert steel.daf(span=1.0) == 1.545    # capped (uncapped: 1 + 9/14.5 = 1.621)
    assert steel.daf(span=10.0) == 1 + 9 / 23.5
    # L clamped to 45 m above it (the notes' [C2] clamp; it kept falling: 1.1224 at 60 m)
    assert steel.daf(span=45.0) == pytest.approx(1 + 9 / 58.5, rel=1e-15)
    assert steel.daf(span=60.0) == pytest.approx(1 + 9 / 58.5, rel=1e-15)
    assert steel.daf(span=500.0) == steel.daf(span=60.0)
    std = get_provision("aashto-standard")
    # 50/(L + 125) = 0.30 at L = 41.67 ft = 12.70 m
    L_cap = (50 / 0.30 - 125) * FT
    assert std.daf(span=L_cap * 0.999) == 1.30
    assert std.daf(span=L_cap * 1.001) < 1.30
    assert std.daf(span=L_cap * 1.001) == pytest.approx(1.30, abs=1e-3)


def test_fatigue_joint_floor() -> None:
    # 1.30(1 - D/26) >= 1.0: equal at D = 6 m; beyond, the floor holds (uncapped 0.9 at 8 m)
    p = get_provision("en1991-2-fatigue-joint")
    assert p.daf(joint_distance=6.0) == pytest.approx(1.0, abs=1e-15)
    assert p.daf(joint_distance=8.0) == 1.0
    assert p.daf(joint_distance=100.0) == 1.0
    assert p.daf(joint_distance=5.0) == pytest.approx(1.05, abs=1e-15)


def test_jtg_d60_segment_ends() -> None:
    # mu = 0.05 for f < 1.5 (exclusive), the log branch from 1.5 to 14 Hz inclusive,
    # 0.45 above 14 Hz
    p = get_provision("jtg-d60")
    assert p.daf(frequency=down(1.5)) == 1.05
    assert p.daf(frequency=1.5) == 1 + (-0.0157 + 0.1767 * math.log(1.5))
    assert p.daf(frequency=14.0) == 1 + (-0.0157 + 0.1767 * math.log(14.0))
    assert p.daf(frequency=up(14.0)) == 1.45


def test_csa_s6_axle_steps() -> None:
    p = get_provision("csa-s6")
    assert [p.daf(n_axles=n) for n in (1, 2, 3)] == [1.4, 1.3, 1.25]


# --------------------------------------------------------------------------------------
# allowances below their printed value by round-off


def test_round_off_allowances_are_what_they_are() -> None:
    # 1 + 4.5/12.5 and the SIA 160 interpolation at 4.9 Hz fall one or two ulps below
    # their printed values 1.36 and 1.44
    irc = get_provision("irc6-rc").daf(span=6.5)
    sia = get_provision("sia160").daf(frequency=4.9)
    assert irc == 1.3599999999999999 and irc < 1.36
    assert sia == 1.4399999999999997 and sia < 1.44


class _Row:
    def __init__(self, daf: float) -> None:
        self.speed, self.surface, self.daf, self.daf_moment = 20.0, "good", daf, daf


@pytest.mark.parametrize("pid, kw, printed", [
    ("irc6-rc", {"f1_hz": 3.0, "span": 6.5}, 1.36),
    ("sia160", {"f1_hz": 4.9, "span": 40.0}, 1.44),
])
def test_daf_equal_to_printed_allowance_is_covered(pid: str, kw: dict, printed: float
                                                   ) -> None:
    # a DAF equal to the allowance in its printed digits is covered (not exceeded by the
    # allowance's round-off); 1e-6 above it is exceeded
    rows = [_Row(printed), _Row(printed + 1e-6), _Row(printed - 1e-6)]
    checks = run_checks(rows, n_axles=2, provision_ids=[pid], **kw)
    assert [c.verdict for c in checks] == ["covered", "exceeded", "covered"]
    assert checks[0].allowance < printed
