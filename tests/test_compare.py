"""The compliance check: allowance for this bridge, computed DAF, margin, verdict, citation.

Rows here are stand-ins for :class:`vbicheck.results.ResultRow` (speed, surface, daf,
daf_moment); the paper's own numbers are checked through the real workflow in
``test_section6.py``.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from vbicheck.compare import Check, governing, incomplete_reasons, overall_verdict, run_checks
from vbicheck.errors import InputError, ProvisionError

DEFAULTS = ("aashto-lrfd", "as5100.2", "sia160")  # interface.md section 1
# Paper Example 2 bridge: 40 m span, f1 = pi/(2 L^2) sqrt(EI/m) = 3.2 Hz; half car, 2 axles
BRIDGE = {"f1_hz": 3.2, "span": 40.0, "n_axles": 2}


@dataclass(frozen=True)
class Row:
    speed: float
    surface: str
    daf: float
    daf_moment: float
    # an error estimate (zero: these DAFs are exact stand-ins), as every run reports one
    # (None: a run without the estimate)
    error: dict | None = field(default_factory=lambda: {"daf": 0.0, "daf_moment": 0.0})
    lift_off: bool = False


ROWS = [Row(35.0, "good", 1.44, 1.37), Row(35.0, "average", 1.85, 1.75),
        Row(15.0, "very-good", 1.10, 1.08)]


def by(checks: list[Check], code: str, surface: str, effect: str = "deflection:span-1") -> Check:
    (c,) = [c for c in checks if c.code == code and c.surface == surface and c.effect == effect]
    return c


def test_verdicts_allowances_margins_and_citations() -> None:
    checks = run_checks(ROWS, provision_ids=DEFAULTS, **BRIDGE)
    assert len(checks) == len(DEFAULTS) * len(ROWS)
    assert [c.code for c in checks[:3]] == ["aashto-lrfd"] * 3  # provision-major order
    # paper Section 6: DAF 1.44 (good surface, 35 m/s) exceeds AASHTO's 1.33, SIA's 1.8 covers
    c = by(checks, "aashto-lrfd", "good")
    assert (c.allowance, c.verdict) == (pytest.approx(1.33), "exceeded")
    assert c.margin == pytest.approx(1.33 - 1.44)
    assert c.citation.startswith("AASHTO LRFD Bridge Design Specifications, 9th ed. (2020)")
    assert c.status == "confirmed" and c.effect == "deflection:span-1" and c.speed == 35.0
    c = by(checks, "sia160", "good")
    assert (c.allowance, c.verdict) == (pytest.approx(1.8), "covered")
    assert c.margin == pytest.approx(0.36)
    assert c.status == "secondary source" and c.basis == "f0 = 3.2 Hz"
    # paper Section 6: average surface (max DAF 1.85) exceeds AS 5100.2's 1.4
    c = by(checks, "as5100.2", "average")
    assert (c.allowance, c.verdict) == (pytest.approx(1.4), "exceeded")
    # covered by a local-effect allowance (W80/A160): shown, not passed
    assert by(checks, "as5100.2", "very-good").verdict == "incomplete"
    assert overall_verdict(checks) == "fail"


def test_daf_equal_to_the_allowance_is_covered() -> None:
    # 1 + 33/100 happens to be exactly 1.33 in binary, so this cannot fail on round-off;
    # allowances that do fall below their printed value (irc6-rc at 6.5 m, sia160 at
    # 4.9 Hz) and a DAF 1e-6 above are in test_verdict_edges.py
    checks = run_checks([Row(20.0, "good", 1.33, 1.33)], provision_ids=["aashto-lrfd"],
                        effect="auto", **BRIDGE)
    assert checks[0].effect == "moment:span-1" and checks[0].verdict == "covered"
    assert overall_verdict(checks) == "pass"


def test_effect_moment_and_both() -> None:
    rows = [Row(35.0, "good", 1.40, 1.30)]
    (m,) = run_checks(rows, provision_ids=["aashto-lrfd"], effect="moment", **BRIDGE)
    assert (m.effect, m.daf, m.verdict) == ("moment:span-1", 1.30, "covered")
    both = run_checks(rows, provision_ids=["aashto-lrfd"], effect="both", **BRIDGE)
    assert [(c.effect, c.daf, c.verdict) for c in both] == [
        ("deflection:span-1", 1.40, "exceeded"), ("moment:span-1", 1.30, "covered")]
    with pytest.raises(InputError, match="check.effect: 'stress'"):
        run_checks(rows, provision_ids=["aashto-lrfd"], effect="stress", **BRIDGE)


def test_unknown_id_lists_valid_ids() -> None:
    with pytest.raises(ProvisionError) as exc:
        run_checks(ROWS, provision_ids=["aashto-lrfd", "sia-160"], **BRIDGE)
    msg = str(exc.value)
    assert "'sia-160'" in msg and "valid ids:" in msg and "sia160" in msg and "\n" not in msg


def test_outside_the_valid_range_is_not_applicable_with_the_reason() -> None:
    # SIA 160 below 2 Hz: not confirmed, never extrapolated
    checks = run_checks(ROWS, provision_ids=["sia160"], f1_hz=1.5, span=80.0, n_axles=2)
    for c in checks:
        assert c.verdict == "not applicable"
        assert c.allowance is None and c.margin is None
        assert "outside the valid range" in c.reason and "2 Hz" in c.reason
    # nothing was compared: never "pass" (issue 8)
    assert overall_verdict(checks, ["sia160"]) == "incomplete"


def test_included_and_missing_variable() -> None:
    checks = run_checks(ROWS[:1], provision_ids=["en1991-2-lm1", "en1991-2-fatigue-joint"],
                        **BRIDGE)
    lm1, fat = checks
    assert lm1.verdict == "included" and lm1.allowance is None and "included" in lm1.reason
    assert fat.verdict == "not applicable" and "expansion joint" in fat.reason
    assert overall_verdict(checks) == "incomplete"


def test_unconfirmed_part_of_a_range_carries_its_status() -> None:
    (c,) = run_checks(ROWS[:1], provision_ids=["sia160"], f1_hz=4.5, span=40.0, n_axles=2)
    assert c.allowance == pytest.approx(1.6)
    assert c.status == "unconfirmed" and "4 and 5 Hz" in c.reason


def test_bridge_variables_reach_each_provision() -> None:
    ids = ["aashto-standard", "csa-s6", "jtg-d60", "irc6-rc"]
    checks = {c.code: c for c in run_checks(ROWS[:1], provision_ids=ids, **BRIDGE)}
    ft = 40.0 / 0.3048
    assert checks["aashto-standard"].allowance == pytest.approx(1 + 50 / (ft + 125))
    assert "ft" in checks["aashto-standard"].basis and "40 m" in checks["aashto-standard"].basis
    assert checks["csa-s6"].allowance == pytest.approx(1.30)  # two axles, ref §6
    assert checks["csa-s6"].basis == "n = 2"
    assert checks["jtg-d60"].allowance == pytest.approx(1.18983, abs=1e-5)
    assert checks["irc6-rc"].allowance == pytest.approx(1 + 4.5 / 46)


def test_to_dict_has_the_interface_keys_and_is_json() -> None:
    checks = run_checks(ROWS[:1], provision_ids=["aashto-lrfd", "en1991-2-lm2"], **BRIDGE)
    for c in checks:
        d = c.to_dict()
        # interface.md section 3
        for key in ("code", "citation", "allowance", "speed", "surface", "daf", "verdict"):
            assert key in d
        for key in ("status", "effect", "margin", "reason"):
            assert key in d
        json.dumps(d)
    assert checks[1].to_dict()["allowance"] is None


def test_overall_verdict() -> None:
    assert overall_verdict([]) == "incomplete"  # nothing requested, nothing compared
    checks = run_checks([Row(25.0, "good", 1.2, 1.2)], provision_ids=list(DEFAULTS), **BRIDGE)
    # as5100.2's 1.4 (W80/A160, local effects) covers the deflection but cannot pass it
    assert overall_verdict(checks) == "incomplete"
    globals_only = ["aashto-lrfd", "as5100.2-m1600", "sia160"]
    checks = run_checks([Row(25.0, "good", 1.2, 1.2)], provision_ids=globals_only,
                        effect="auto", **BRIDGE)
    assert overall_verdict(checks) == "pass"
    # compared on the deflection only (the paper's comparison, run_checks' default), each
    # covers it, but the moments, shears and reactions each is for were not compared
    checks = run_checks([Row(25.0, "good", 1.2, 1.2)], provision_ids=globals_only, **BRIDGE)
    assert [c.verdict for c in checks] == ["covered"] * 3
    assert overall_verdict(checks) == "incomplete"
    assert incomplete_reasons(checks, globals_only) == [
        f"{code}: its moment, shear, reaction were not compared: check.effect = "
        "'deflection' compares deflection only, and the provision covers moment, shear, "
        "reaction (effect = 'auto' compares every effect a provision covers)"
        for code in globals_only]
    assert all(g.verdict == "incomplete" for g in governing(checks).values())


def test_no_codes_no_checks() -> None:
    assert run_checks(ROWS, provision_ids=[], **BRIDGE) == []


def test_user_codes_dir(tmp_path: Path) -> None:
    src = Path(__file__).parents[1] / "codes" / "aashto-lrfd" / "9th-2020" / "aashto-lrfd.toml"
    text = src.read_text().replace('id = "aashto-lrfd"', 'id = "my-im"').replace(
        "value = 33.0", "value = 50.0")
    (tmp_path / "mine" / "1").mkdir(parents=True)
    (tmp_path / "mine" / "1" / "my-im.toml").write_text(text)
    (c,) = run_checks(ROWS[:1], provision_ids=["my-im"], codes_dirs=[tmp_path], **BRIDGE)
    assert (c.allowance, c.verdict) == (pytest.approx(1.5), "covered")


def test_bad_bridge_values() -> None:
    with pytest.raises(InputError, match="frequency"):
        run_checks(ROWS, provision_ids=DEFAULTS, f1_hz=float("nan"), span=40.0, n_axles=2)


# --- verdict states (issue 8): no PASS without a valid comparison ---------------------------

@dataclass(frozen=True)
class FullRow:
    speed: float
    surface: str
    daf: float
    daf_moment: float
    lift_off: bool = False
    error: dict | None = field(default_factory=lambda: {"daf": 0.0, "daf_moment": 0.0})


def test_lift_off_rows_are_invalid_and_never_govern() -> None:
    from vbicheck.compare import governing

    rows = [FullRow(25.0, "good", 1.20, 1.20), FullRow(35.0, "poor", 2.50, 2.40, lift_off=True)]
    checks = run_checks(rows, provision_ids=["aashto-lrfd"], effect="deflection", **BRIDGE)
    ok, bad = checks
    assert ok.verdict == "covered"
    # DAF 2.5 > 1.33 but the row is outside the model's validity: not "exceeded", "invalid"
    assert bad.verdict == "invalid" and "lifts off" in bad.reason and bad.margin is not None
    g = governing(checks)["aashto-lrfd"]
    assert g.check is ok and g.excluded == (bad,)
    # nothing failed, but a check is invalid: incomplete, never pass
    assert overall_verdict(checks, ["aashto-lrfd"]) == "incomplete"


def test_only_invalid_rows_give_incomplete_even_when_they_would_pass() -> None:
    rows = [FullRow(35.0, "poor", 1.10, 1.10, lift_off=True)]
    checks = run_checks(rows, provision_ids=["aashto-lrfd"], effect="deflection", **BRIDGE)
    assert [c.verdict for c in checks] == ["invalid"]
    assert overall_verdict(checks, ["aashto-lrfd"]) == "incomplete"


def test_a_valid_exceedance_fails_whatever_else_is_incomplete() -> None:
    rows = [FullRow(25.0, "good", 1.40, 1.40), FullRow(35.0, "poor", 2.5, 2.5, lift_off=True)]
    checks = run_checks(rows, provision_ids=["aashto-lrfd", "sia160"], f1_hz=1.0, span=60.0,
                        n_axles=2, effect="deflection")
    assert overall_verdict(checks, ["aashto-lrfd", "sia160"]) == "fail"


def test_margin_within_the_error_estimate_is_not_decided() -> None:
    # DAF 1.325 with an error estimate of 0.01: the allowance 1.33 lies inside the band
    rows = [FullRow(25.0, "good", 1.325, 1.2, error={"daf": 0.01, "daf_moment": 1e-4})]
    (c,) = run_checks(rows, provision_ids=["aashto-lrfd"], effect="deflection", **BRIDGE)
    assert c.verdict == "incomplete" and "error estimate" in c.reason and c.error == 0.01
    assert overall_verdict([c], ["aashto-lrfd"]) == "incomplete"
    # the same margin with a small error is decided
    rows = [FullRow(25.0, "good", 1.325, 1.2, error={"daf": 1e-3, "daf_moment": 1e-4})]
    (c,) = run_checks(rows, provision_ids=["aashto-lrfd"], effect="deflection", **BRIDGE)
    assert c.verdict == "covered"
    # (decided, but aashto-lrfd's moments, shears and reactions were not compared)
    assert overall_verdict([c], ["aashto-lrfd"]) == "incomplete"
    rows = [FullRow(25.0, "good", 1.2, 1.325, error={"daf": 1e-4, "daf_moment": 1e-3})]
    (c,) = run_checks(rows, provision_ids=["aashto-lrfd"], effect="auto", **BRIDGE)
    assert c.verdict == "covered"
    assert overall_verdict([c], ["aashto-lrfd"]) == "pass"


def test_auto_compares_each_provision_with_the_effects_it_covers() -> None:
    rows = [FullRow(35.0, "good", 1.40, 1.30)]
    checks = run_checks(rows, provision_ids=["aashto-lrfd", "sia160"], effect="auto", **BRIDGE)
    # both provisions are for internal forces: compared with the moment DAF only
    assert {(c.code, c.effect) for c in checks} == {("aashto-lrfd", "moment:span-1"),
                                                   ("sia160", "moment:span-1")}
    assert all(c.note == "" for c in checks)


def test_deflection_comparison_notes_a_provision_that_does_not_cover_it() -> None:
    (c,) = run_checks([FullRow(35.0, "good", 1.40, 1.30)], provision_ids=["sia160"],
                      effect="deflection", **BRIDGE)
    assert c.effect == "deflection:span-1" and "not deflection" in c.note


def test_no_codes_requested_is_incomplete() -> None:
    from vbicheck.compare import incomplete_reasons

    assert overall_verdict([], []) == "incomplete"
    assert "nothing was compared" in incomplete_reasons([], [])[0]


def test_a_requested_provision_that_made_no_check_is_not_passed(tmp_path: Path) -> None:
    # an included provision whose file names no effects (format 2 allows it) gives no check
    # under check.effect = "auto": the others passing, the case had passed (a reviewer's
    # finding; `vbicheck review` had its own patch for it)
    from vbicheck.compare import incomplete_reasons

    src = next((Path(__file__).parents[1] / "codes").rglob("sia261.toml"))
    text = src.read_text().replace('id = "sia261"', 'id = "mine-incl"')
    text = re.sub(r"^effects = \[.*\]\n", "", text, count=1, flags=re.M)
    (tmp_path / "mine" / "1").mkdir(parents=True)
    (tmp_path / "mine" / "1" / "mine-incl.toml").write_text(text)
    codes = ["aashto-lrfd", "mine-incl"]
    checks = run_checks([FullRow(25.0, "good", 1.2, 1.2)], provision_ids=codes,
                        codes_dirs=[tmp_path], effect="auto", **BRIDGE)
    assert {c.code for c in checks} == {"aashto-lrfd"}
    assert overall_verdict(checks, ["aashto-lrfd"]) == "pass"
    assert overall_verdict(checks, codes) == "incomplete"
    assert "mine-incl: no check was made (it covers none of the effects computed)" in (
        incomplete_reasons(checks, codes))


@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
def test_a_check_whose_error_estimate_is_not_a_number_never_passes(bad) -> None:
    # abs(margin) <= nan is False: without its own rule such a check fell through to covered
    rows = [FullRow(25.0, "good", 1.20, 1.20, error={"daf": bad, "daf_moment": bad})]
    (c,) = run_checks(rows, provision_ids=["aashto-lrfd"], effect="deflection", **BRIDGE)
    assert c.verdict == "incomplete" and "not a number" in c.reason
    assert overall_verdict([c], ["aashto-lrfd"]) == "incomplete"


@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
def test_a_daf_that_is_not_a_number_is_never_compared(bad) -> None:
    # nan <= allowance is False: it read as exceeded, and whether it governed depended on
    # the order of the rows (a covered row first governed, beside an 'exceeded' nan)
    from vbicheck.compare import governing

    for rows in ([Row(25.0, "good", 1.10, 1.10), Row(35.0, "good", bad, bad)],
                 [Row(35.0, "good", bad, bad), Row(25.0, "good", 1.10, 1.10)]):
        checks = run_checks(rows, provision_ids=["aashto-lrfd"], effect="deflection",
                            **BRIDGE)
        (odd,) = [c for c in checks if c.speed == 35.0]
        assert odd.verdict == "incomplete" and "not a number" in odd.reason
        assert not odd.undecided  # no refinement makes a number of it
        assert governing(checks)["aashto-lrfd"].check.speed == 25.0
        assert overall_verdict(checks, ["aashto-lrfd"]) == "incomplete"


def test_a_covered_check_without_an_error_estimate_never_passes() -> None:
    # analysis.error_estimate = false: the comparison's accuracy is unknown (issue 8/14)
    rows = [FullRow(25.0, "good", 1.20, 1.20, error={})]
    (c,) = run_checks(rows, provision_ids=["aashto-lrfd"], effect="deflection", **BRIDGE)
    assert c.verdict == "covered" and c.error is None
    assert overall_verdict([c], ["aashto-lrfd"]) == "incomplete"
    # an exceedance far beyond any error still fails
    rows = [FullRow(25.0, "good", 2.0, 2.0, error={})]
    (c,) = run_checks(rows, provision_ids=["aashto-lrfd"], effect="deflection", **BRIDGE)
    assert overall_verdict([c], ["aashto-lrfd"]) == "fail"


def test_a_chosen_effect_that_leaves_covered_effects_unchecked_is_named():
    """``check.effect = "moment"`` with SIA 160 (moment, shear, reaction) compares the
    moments only: a pass says nothing of the shears (an exploratory tester's case, where
    the shear at a support exceeded 1.695 with 1.712), so a warning names them."""
    from vbicheck.compare import provision_warnings

    def left(effect):
        return [w for w in provision_warnings(["sia160"], effect=effect) if "unchecked" in w]

    assert left("moment") == ["sia160 covers moment, shear, reaction; check.effect = 'moment' "
                              "leaves its shear, reaction unchecked (effect = 'auto' checks "
                              "every effect a provision covers)"]
    assert "leaves its moment, shear, reaction unchecked" in left("deflection")[0]
    assert "leaves its shear, reaction unchecked" in left("both")[0]
    assert left("auto") == []


def test_an_effect_without_an_allowance_beside_covered_ones_is_not_a_pass():
    """AASHTO Standard gives no length for the shear or reaction at an interior support
    (its file: not evaluated). Every other effect covered used to make the provision and
    the case pass, the interior supports never compared and never named (an exploratory
    tester's case: 60 such checks missing from the verdict). Now the provision and the
    case are incomplete, the checks listed; an exceedance elsewhere still fails."""
    from types import SimpleNamespace

    from vbicheck.compare import governing, incomplete_reasons, overall_verdict, run_checks
    from vbicheck.quantities import BridgeQuantities

    names = ["moment:span-1", "moment:span-2", "moment:support-2", "shear:support-1",
             "shear:support-2", "reaction:support-2"]

    def row(daf):
        effects = {n: SimpleNamespace(daf=daf, error=0.0) for n in names}
        return SimpleNamespace(speed=25.0, surface="good", effects=effects, lift_off=False)

    q = BridgeQuantities(frequencies=(4.0, 5.0), spans=(30.0, 30.0), n_axles=2)
    checks = run_checks([row(1.05)], quantities=q, provision_ids=["aashto-standard"],
                        effect="auto")
    na = [c for c in checks if c.verdict == "not applicable"]
    assert {c.effect for c in na} == {"shear:support-2", "reaction:support-2"}
    g = governing(checks)["aashto-standard"]
    assert g.check is not None and g.verdict == "incomplete"
    assert overall_verdict(checks, ["aashto-standard"]) == "incomplete"
    assert any(r.startswith("2 check(s) not applicable (1 provision(s): aashto-standard), "
                            "for example aashto-standard for shear:support-2")
               for r in incomplete_reasons(checks, ["aashto-standard"]))
    failing = run_checks([row(1.5)], quantities=q, provision_ids=["aashto-standard"],
                         effect="auto")
    assert overall_verdict(failing, ["aashto-standard"]) == "fail"


def test_an_allowance_resting_on_a_weaker_rule_is_flagged_for_verification():
    """JTG D60 (confirmed) takes f2 for a hogging moment by a per-effect rule from a
    secondary source: on a continuous bridge its checks carry that status, and a warning
    says to verify them (the console, the JSON and the report said nothing; an exploratory
    tester's case). SIA 160's 4-5 Hz range is unconfirmed, its own status secondary source."""
    from types import SimpleNamespace

    from vbicheck.compare import check_status_warnings, run_checks
    from vbicheck.quantities import BridgeQuantities

    def row(names):
        return SimpleNamespace(speed=25.0, surface="good", lift_off=False,
                               effects={n: SimpleNamespace(daf=1.05, error=0.0) for n in names})

    two = BridgeQuantities(frequencies=(4.0, 5.0), spans=(30.0, 30.0), n_axles=2)
    checks = run_checks([row(["moment:support-2"])], quantities=two,
                        provision_ids=["jtg-d60"], effect="auto")
    (w,) = check_status_warnings(checks, ["jtg-d60"])
    assert w.startswith("jtg-d60: the allowance of moment:support-2 is secondary source (")
    assert w.endswith("verify against the code text before signing")
    one = BridgeQuantities(frequencies=(3.2,), spans=(40.0,), n_axles=2)
    plain = run_checks([row(["moment:span-1"])], quantities=one, provision_ids=["jtg-d60"],
                       effect="auto")
    assert check_status_warnings(plain, ["jtg-d60"]) == []
    sia = run_checks([row(["moment:span-1"])], quantities=BridgeQuantities(
        frequencies=(4.5,), spans=(40.0,), n_axles=2), provision_ids=["sia160"], effect="auto")
    (w,) = check_status_warnings(sia, ["sia160"])
    assert w.startswith("sia160: the allowance of moment:span-1 is unconfirmed")


def test_the_one_rule_of_a_weaker_status_per_provision():
    """weaker_status_checks: per provision, its checks with an allowance on a status that
    needs verification and is weaker than the provision's own (the console warnings, page 1
    and Section 5 of the report all read it; they had three versions of the rule)."""
    from types import SimpleNamespace

    from vbicheck.compare import weaker_status_checks

    def ck(code, status, allowance=1.2):
        return SimpleNamespace(code=code, status=status, allowance=allowance)

    a1, a2, a3 = ck("a", "secondary source"), ck("a", "unconfirmed"), ck("a", "confirmed")
    no_allowance = ck("a", "unconfirmed", None)
    b1, b2 = ck("b", "unconfirmed"), ck("b", "secondary source")
    c1, c2 = ck("c", "secondary source"), ck("c", "unconfirmed")
    statuses = {"a": "confirmed", "b": "secondary source"}
    out = weaker_status_checks([a1, b1, no_allowance, a2, a3, b2, c1, c2], statuses)
    assert list(out) == ["a", "b", "c"]
    assert out["a"] == [a1, a2]  # in order; without an allowance a check rests on no status
    assert out["b"] == [b1]  # as strong as its own, or stronger: not weaker
    assert out["c"] == [c2]  # not in statuses: its first check's status is its own
    assert weaker_status_checks([a3, b2, no_allowance], statuses) == {}


def test_a_provision_that_includes_the_amplification_lists_no_row_as_left_out(tmp_path):
    """SIA 261 includes the amplification in its load model: nothing is compared, so no
    effect is named as compared (the console's table, the report's page 1) and no row is
    listed as left out (the JSON's `excluded`, the report's box: they listed its first
    check, a tester's finding)."""
    import json

    from typer.testing import CliRunner

    from vbicheck.cli import app

    src = Path(__file__).resolve().parent / "cases" / "good" / "bridge-a-very-good-surface.toml"
    text = src.read_text(encoding="utf-8")
    head, sep, tail = text.partition("[check]")
    tail = re.sub(r"codes = \[[^\]]*\]", 'codes = ["aashto-lrfd", "sia261"]', tail, count=1)
    path = tmp_path / "case.toml"
    path.write_text(head + sep + tail, encoding="utf-8")
    out = tmp_path / "r.json"
    res = CliRunner().invoke(app, ["run", str(path), "--json", str(out)])
    assert res.exit_code == 3, res.output  # a provision with no comparison: incomplete
    (gov,) = [g for g in json.loads(out.read_text(encoding="utf-8"))["governing"]
              if g["code"] == "sia261"]
    assert gov["verdict"] == "included" and gov["check"] is None and gov["excluded"] == []
    (line,) = [ln for ln in res.stdout.splitlines() if ln.startswith("sia261 ")]
    assert line.split()[1] == "-", line

    from vbicheck.case import load_case
    from vbicheck.compare import governing
    from vbicheck.workflow import run_case

    g = governing(run_case(load_case(path)).checks)["sia261"]
    assert g.verdict == "included" and g.not_compared == ()


def test_a_local_effect_provision_is_not_compared_with_a_global_effect_under_auto() -> None:
    # AS 5100.2 (2004)'s 0.4 is for W80 wheel and A160 axle loads (local effects,
    # code-provisions.md section 4; the M1600 moving load's global effects take 0.3): with
    # effect = "auto" the tool chooses the effects, and it must not choose the span's
    # moment for it: a "covered" there (DAF 1.08 < 1.4) would be a pass the code never gave
    rows = [Row(15.0, "very-good", 1.10, 1.08)]
    (c,) = run_checks(rows, provision_ids=["as5100.2"], effect="auto", **BRIDGE)
    assert (c.effect, c.verdict, c.allowance) == ("moment:span-1", "not applicable", None)
    assert "for local effects (load model W80 wheel load and A160 axle load)" in c.reason
    assert "use as5100.2-m1600 for the global effects" in c.reason  # same code and edition
    assert overall_verdict([c]) == "incomplete"
    # the global-effect provision of the same edition is compared
    (g,) = run_checks(rows, provision_ids=["as5100.2-m1600"], effect="auto", **BRIDGE)
    assert (g.verdict, g.allowance) == ("covered", pytest.approx(1.3))
    # an explicit effect compares it as asked, with the note beside it, but an allowance
    # for another element never passes this one: covered becomes incomplete (a tester had
    # PASS, exit 0, for the AASHTO deck-joint 1.75 on the mid-span moment); exceeded stays
    (m,) = run_checks(rows, provision_ids=["as5100.2"], effect="moment", **BRIDGE)
    assert (m.verdict, m.allowance) == ("incomplete", pytest.approx(1.4))
    assert m.margin == pytest.approx(1.4 - 1.08) and "is for local effects" in m.note
    assert "cannot pass this one; use as5100.2-m1600 for the global effects" in m.reason
    assert overall_verdict([m]) == "incomplete"
    high = [Row(35.0, "poor", 2.3, 2.2)]
    (x,) = run_checks(high, provision_ids=["aashto-lrfd-joints"], effect="moment", **BRIDGE)
    assert x.verdict == "exceeded" and overall_verdict([x]) == "fail"
    assert "force effects on deck joints; load model HL-93" in x.note  # not the model alone


def test_a_local_provision_looks_up_its_global_alternatives_once(monkeypatch):
    # global_use walks every provision file (about 1 ms): called per check, 4200 checks of
    # as5100.2 took 5.3 s against 0.06 s for as5100.2-m1600 (a reviewer's finding)
    import vbicheck.compare as compare

    calls = []
    real = compare.global_use
    monkeypatch.setattr(compare, "global_use", lambda *a: calls.append(a) or real(*a))
    rows = [Row(v, s, 1.1, 1.08) for v in (15.0, 25.0, 35.0) for s in ("good", "poor")]
    for effect in ("auto", "both"):
        calls.clear()
        checks = run_checks(rows, provision_ids=["as5100.2"], effect=effect, **BRIDGE)
        assert len(checks) >= 6 and len(calls) == 1


def test_an_undecided_or_under_counted_local_check_gives_the_local_reason_first():
    # "refine the analysis" (a margin within the error estimate) or an under-counted DAF
    # alone hid that a local allowance can never pass the span's effect (a reviewer's)
    rows = [Row(15.0, "good", 1.39, 1.39, error={"daf": 0.02, "daf_moment": 0.02})]
    (c,) = run_checks(rows, provision_ids=["as5100.2"], effect="deflection", **BRIDGE)
    assert c.verdict == "incomplete" and c.reason.startswith("for local effects")
    assert "the margin" in c.reason  # the undecided reason follows
    # and it is not "undecided": no refinement can make it pass (it refined for nothing,
    # and the report listed it as undecided under "refine the analysis")
    from vbicheck.workflow import refinement_decides

    assert not c.undecided and not refinement_decides([c])
    assert "undecided" not in c.to_dict()
    (u,) = run_checks([Row(15.0, "good", 1.1, 1.1)], provision_ids=["as5100.2"],
                      effect="deflection", under_counted="the band leaves out f1", **BRIDGE)
    assert u.reason.startswith("for local effects") and u.reason.endswith("leaves out f1")
