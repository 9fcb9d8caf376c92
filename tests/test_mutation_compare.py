"""The check at the places mutation testing found unpinned (compare.py).

Written against the survivors of ``benchmarks/mutation.sh check`` (docs/validation.md,
"Mutation testing"): the verdict at the exact edges of the tolerance and of the error
estimate, the governing choice on a tie, what a provision with no valid comparison reports,
the effects a row carries, and the bridge values refused. The allowance used at the edges is
CSA S6 for three axles, 1.25: exact in binary, so ``margin == error`` holds exactly and the
edges are the comparisons themselves, not round-off.
"""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import pytest
from test_compare import Row  # the result-row stand-in (pytest puts tests/ on the path)

from vbicheck.compare import (
    TOLERANCE,
    Check,
    governing,
    incomplete_reasons,
    overall_verdict,
    provision_warnings,
    row_effects,
    run_checks,
)
from vbicheck.errors import InputError

EXACT = {"f1_hz": 3.2, "span": 40.0, "n_axles": 3}   # csa-s6: 1.25 for three axles




def check(daf: float, error: float | None) -> Check:
    (c,) = run_checks([Row(20.0, "good", daf, daf, {"daf": error, "daf_moment": error})],
                      provision_ids=["csa-s6"], effect="deflection", **EXACT)
    assert c.allowance == 1.25
    return c


def test_a_margin_equal_to_the_error_estimate_does_not_decide():
    c = check(1.0, 0.25)             # margin 1.25 - 1.0 = 0.25 = error, exactly
    assert c.margin == 0.25 and c.verdict == "incomplete"
    assert check(1.0, 0.2499).verdict == "covered"
    assert check(1.5, 0.25).verdict == "incomplete"      # margin -0.25
    assert check(1.5, 0.2499).verdict == "exceeded"


def test_an_error_estimate_at_the_tolerance_does_not_make_a_check_undecided():
    # an estimate no larger than the comparison tolerance is round-off: decided
    assert check(1.25, TOLERANCE).verdict == "covered"
    assert check(1.25, 2 * TOLERANCE).verdict == "incomplete"


def test_a_daf_at_the_allowance_plus_the_tolerance_is_covered():
    edge = 1.25 + TOLERANCE
    assert check(edge, 0.0).verdict == "covered"
    assert check(math.nextafter(edge, 2.0), 0.0).verdict == "exceeded"


@pytest.mark.parametrize("f1", [0.0, -1.0, math.inf, math.nan, None])
def test_bad_frequencies_are_refused_by_the_check_itself(f1):
    with pytest.raises(InputError, match=r"^bridge fundamental frequency .* Hz must be a "
                                         r"positive number$"):
        run_checks([Row(20.0, "good", 1.1, 1.1)], provision_ids=["csa-s6"], f1_hz=f1,
                   span=40.0, n_axles=3)


def test_on_a_tie_the_higher_speed_governs():
    rows = [Row(15.0, "good", 1.10, 1.10), Row(35.0, "good", 1.10, 1.10),
            Row(25.0, "good", 1.10, 1.10)]
    checks = run_checks(rows, provision_ids=["aashto-lrfd"], effect="auto", **EXACT)
    g = governing(checks)["aashto-lrfd"]
    assert g.code == "aashto-lrfd" and g.check.speed == 35.0 and g.verdict == "covered"
    # on the deflection only, csa-s6's moments, shears and reactions were not compared
    g = governing(run_checks(rows, provision_ids=["csa-s6"], effect="deflection",
                             **EXACT))["csa-s6"]
    assert g.check.speed == 35.0 and g.check.verdict == "covered"
    assert g.verdict == "incomplete" and g.unchecked.startswith("its moment, shear, reaction")


def test_a_provision_never_applicable_reports_why_and_its_verdict():
    # sia160 is valid from 2 Hz; at 1.5 Hz it is not applicable on every row
    rows = [Row(15.0, "good", 1.10, 1.10), Row(35.0, "good", 1.20, 1.20)]
    checks = run_checks(rows, provision_ids=["sia160"], effect="deflection", f1_hz=1.5,
                        span=40.0, n_axles=2)
    assert [c.verdict for c in checks] == ["not applicable"] * 2
    g = governing(checks)["sia160"]
    assert g.code == "sia160" and g.check is None
    assert g.excluded == (checks[0],) and g.verdict == "not applicable"
    assert g.reason == checks[0].reason and g.reason
    assert overall_verdict(checks, ["sia160"]) == "incomplete"
    assert incomplete_reasons(checks, ["sia160"]) == [f"sia160: {checks[0].reason}",
                                                      f"sia160: {g.unchecked}"]


def test_a_provision_with_only_invalid_rows_says_how_many():
    rows = [Row(15.0, "poor", 1.10, 1.10, lift_off=True),
            Row(35.0, "poor", 1.20, 1.20, lift_off=True)]
    checks = run_checks(rows, provision_ids=["csa-s6"], effect="deflection", **EXACT)
    g = governing(checks)["csa-s6"]
    assert g.code == "csa-s6" and g.check is None and g.excluded == tuple(checks)
    assert g.reason == f"no valid comparison, 2 of 2 checks invalid: {checks[0].reason}"
    assert g.verdict == "incomplete"
    # verdicts mixed: counted each (a lift-off row was counted as the first one's verdict)
    mixed = [Row(15.0, "good", 1.10, 1.10, error={"daf": 0.5, "daf_moment": 0.5}), rows[0]]
    checks = run_checks(mixed, provision_ids=["csa-s6"], effect="deflection", **EXACT)
    assert governing(checks)["csa-s6"].reason.startswith(
        "no valid comparison, 2 of 2 checks excluded (1 incomplete, 1 invalid); the first "
        "incomplete: the margin")


def test_incomplete_reasons_name_the_blind_and_the_bad_checks():
    rows = [Row(15.0, "good", 1.10, 1.10, error=None),
            Row(35.0, "poor", 1.20, 1.20, lift_off=True)]
    checks = run_checks(rows, provision_ids=["aashto-lrfd"], effect="auto", **EXACT)
    reasons = incomplete_reasons(checks, ["aashto-lrfd"])
    assert reasons[0].startswith("1 covered check(s) without a numerical-error estimate")
    assert reasons[1].startswith("1 check(s) invalid: aashto-lrfd for moment:span-1 at 35 m/s "
                                 "on 'poor' (a wheel lifts off")
    assert incomplete_reasons([], [])[0].startswith("no code provision was requested")


def test_row_effects_reads_the_effects_of_a_row_first():
    effects = {"moment:support-2": SimpleNamespace(daf=1.3, error=0.01),
               "deflection:span-1": SimpleNamespace(daf=1.2)}         # no error estimate
    row = SimpleNamespace(effects=effects, daf=9.0, daf_moment=9.0, error={"daf": 0.5})
    assert row_effects(row) == {"moment:support-2": (1.3, 0.01),
                                "deflection:span-1": (1.2, None)}
    plain = SimpleNamespace(daf=1.1, daf_moment=1.05, error={"daf": 0.02})
    assert row_effects(plain) == {"deflection:span-1": (1.1, 0.02),
                                  "moment:span-1": (1.05, None)}
    assert row_effects(SimpleNamespace(daf=1.1, daf_moment=1.05)) == {
        "deflection:span-1": (1.1, None), "moment:span-1": (1.05, None)}


def test_provision_warnings_name_supersession_and_status():
    (sup, status) = provision_warnings(["as5100.2"], effect="deflection")
    assert sup.startswith("as5100.2 (") and "is superseded by as5100.2-2017: " in sup
    assert status == ("as5100.2: the value is secondary source, not confirmed in the code "
                      "text: verify against the code text before signing")
    # the same under 'auto', where a local-effect provision compares nothing: the report
    # flags the value as to verify all the same, and the console agrees with it
    assert provision_warnings(["as5100.2"]) == [sup, status]
    assert provision_warnings(["aashto-lrfd"]) == []     # confirmed, current
    assert provision_warnings([]) == []


@pytest.mark.parametrize("span", [0.0, -1.0, math.inf, math.nan, None])
def test_bad_spans_are_refused_by_the_check_itself(span):
    with pytest.raises(InputError, match=r"^bridge\.span .* m must be a positive number$"):
        run_checks([Row(20.0, "good", 1.1, 1.1)], provision_ids=["csa-s6"], f1_hz=3.2,
                   span=span, n_axles=3)


def test_an_unknown_effect_lists_the_allowed():
    with pytest.raises(InputError, match=r"^check\.effect: 'torque' is not allowed; use one "
                                         r"of 'auto', 'deflection', 'moment', 'both'$"):
        run_checks([], provision_ids=[], effect="torque", **EXACT)


def test_provision_warnings_read_the_extra_codes_folders(tmp_path):
    src = Path(__file__).parent.parent / "codes" / "as5100.2" / "2017" / "as5100.2-2017.toml"
    folder = tmp_path / "mine" / "x"
    folder.mkdir(parents=True)
    (folder / "mine-1.toml").write_text(src.read_text().replace('id = "as5100.2-2017"',
                                                                  'id = "mine-1"'))
    (w,) = provision_warnings(["mine-1"], [tmp_path / "mine"], "moment")
    assert w.startswith("mine-1: the value is unconfirmed")


def test_an_undecided_check_names_the_parts_of_its_error_estimate():
    """The reason gives the mode-truncation and time-step parts (each measured alone) and
    the coarse companion's remainder, and names a part that makes more than half of the
    estimate as the one to refine first; without the parts, the three keys alone."""
    def undecided(error, modes, step):
        e = SimpleNamespace(daf=1.24, error=error, error_modes=modes, error_step=step)
        row = SimpleNamespace(speed=20.0, surface="good", daf=1.24, daf_moment=1.24,
                              effects={"deflection:span-1": e}, lift_off=False)
        (c,) = run_checks([row], provision_ids=["csa-s6"], effect="deflection", **EXACT)
        assert c.verdict == "incomplete"  # margin 0.01 within the estimate
        return c.reason

    keys = "refine the analysis (bridge.modes, analysis.time_step, analysis.frequency_points)"
    # 0.02 = 0.012 (modes) + 0.0005 (step) + 0.0075 (the coarse companion's remainder)
    text = undecided(0.02, 0.012, 0.0005)
    assert text == ("the margin +0.0100 is within the DAF's numerical error estimate 2.0e-02 "
                    f"(mode truncation 1.2e-02, time step 5.0e-04, coarse companion 7.5e-03): "
                    f"{keys}, bridge.modes first")
    assert undecided(0.02, 0.001, 0.011).endswith(f"{keys}, analysis.time_step first")
    # no part above half (0.01 is not more than half of 0.02): no "first"
    assert undecided(0.02, 0.01, 0.0).endswith(f"coarse companion 1.0e-02): {keys}")
    # the case fixes the modes: the time step alone
    assert "(time step 1.0e-03, coarse companion 1.9e-02)" in undecided(0.02, None, 0.001)
    assert undecided(0.02, None, None) == (
        f"the margin +0.0100 is within the DAF's numerical error estimate 2.0e-02: {keys}")
