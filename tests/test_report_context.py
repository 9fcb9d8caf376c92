"""The report's template context: a pure function of the result (rounding, units, citations)."""

from __future__ import annotations

import copy
import dataclasses
import math

import pytest

from vbicheck.errors import InputError
from vbicheck.properties import case_properties
from vbicheck.report.context import (
    NA,
    FigureInput,
    ProvisionInfo,
    ReportEnvironment,
    build_context,
    error_text,
    fixed,
    general,
    sci,
)
from vbicheck.report.render import resolve_date

ENV = ReportEnvironment(date="2024-05-31", versions={"python": "3.11.0", "numpy": "2.0.0"})
PROVISIONS = (
    ProvisionInfo(id="aashto-lrfd", code="AASHTO LRFD", edition="9th ed. (2020)",
                  clause="Art. 3.6.2.1", status="confirmed", source="engineerboards"),
    ProvisionInfo(id="as5100.2", code="AS 5100.2", edition="2004", clause="Cl. 6.7.2",
                  status="secondary source", source="Hindawi"),
)


@pytest.fixture(scope="module")
def props(example2_result):
    return case_properties(example2_result.case)


@pytest.fixture(scope="module")
def ctx(example2_result, props):
    return build_context(example2_result, props, environment=ENV, provisions=PROVISIONS,
                         figures=[FigureInput("daf_speed", "<svg></svg>")])


# --- number formatting ------------------------------------------------------------------


@pytest.mark.parametrize("value, decimals, expected", [
    (1.40049, 3, "1.400"), (0.0625, 3, "0.062"),  # an exact tie rounds half to even
    (1.40051, 3, "1.401"), (-0.0001, 3, "0.000"), (2.0, 0, "2"), (float("nan"), 3, NA),
    (None, 3, NA), (float("inf"), 2, NA),
])
def test_fixed_rounds_and_marks_missing(value, decimals, expected):
    assert fixed(value, decimals) == expected


def test_fixed_scale_and_sign():
    assert fixed(0.004088, 3, scale=1e3) == "4.088"  # m -> mm
    assert fixed(196200.0, 2, scale=1e-3) == "196.20"  # N -> kN
    assert fixed(0.0941, 3, sign=True) == "+0.094"
    assert fixed(-1.2494, 3, sign=True) == "-1.249"
    # a margin that rounds to zero keeps its sign and shows its first digit: -0.0003 of an
    # exceeded check read "+0.000" (an exploratory tester's case); a true zero is "+0.000"
    assert fixed(-0.0002, 3, sign=True) == "-0.0002"
    assert fixed(-0.000316, 3, sign=True) == "-0.0003"
    assert fixed(3e-5, 3, sign=True) == "+0.00003"
    # within the comparison's tolerance of zero a margin is a cover: "+0.000"
    assert fixed(-1e-9, 3, sign=True) == "+0.000"
    assert fixed(-4e-7, 3, sign=True) == "-0.0000004"
    assert fixed(0.0, 3, sign=True) == fixed(-0.0, 3, sign=True) == "+0.000"


def test_sci_uses_unicode_powers_of_ten():
    assert sci(2e-6) == "2.0 × 10⁻⁶"
    assert sci(3.2e-5, 3) == "3.20 × 10⁻⁵"
    assert sci(0.0) == "0"
    assert sci(5.0) == "5.0"
    assert sci(float("nan")) == NA


def test_general_and_error_text():
    assert general(40.0) == "40"
    assert general(1.275e11) == "1.275 × 10¹¹"
    assert general(0.02) == "0.02"
    assert general(12345.0) == "12345"
    assert error_text(2.14e-4) == "±0.0002"
    assert error_text(-3.46e-3) == "±0.0035"
    assert error_text(1e-5) == "<0.0001"
    assert error_text(None) == NA


# --- the context ------------------------------------------------------------------------


def test_context_is_pure_and_repeatable(example2_result, props):
    before = copy.deepcopy(props)
    a = build_context(example2_result, props, environment=ENV, provisions=PROVISIONS)
    b = build_context(example2_result, props, environment=ENV, provisions=PROVISIONS)
    assert a == b
    assert props == before


def test_results_rows_round_daf_dlc_and_errors(ctx, example2_result):
    rows = ctx["results"]["rows"]
    assert len(rows) == len(example2_result.rows) == 15
    for row, r in zip(rows, example2_result.rows, strict=True):
        assert row["daf"] == f"{r.daf:.3f}"
        assert row["daf_moment"] == f"{r.daf_moment:.3f}"
        assert row["dlc"] == [f"{d:.3f}" for d in r.dlc]
        assert row["max_rms_deflection"] == f"{r.max_rms_deflection * 1e3:.3f}"  # mm
        assert row["max_rms_axle_force"] == [f"{p / 1e3:.2f}" for p in r.max_rms_axle_force]
        assert row["daf_error"] == ("<0.0001" if r.error["daf"] < 5e-5
                                    else f"±{r.error['daf']:.4f}")
        assert row["lift_off"] is r.lift_off
    assert ctx["results"]["axle_numbers"] == ["1", "2"]
    assert ctx["results"]["error_estimated"] is True


def test_inputs_carry_units_and_sources(ctx):
    rows = {r["key"]: r for section in ctx["inputs"] for r in section["rows"]}
    assert rows["bridge.span"]["value"] == "40" and rows["bridge.span"]["unit"] == "m"
    assert rows["bridge.flexural_rigidity"]["unit"] == "N·m²"
    assert rows["vehicle.pitch_inertia"]["unit"] == "kg·m²"
    assert rows["vehicle.tyre_stiffness"]["unit"] == "N/m"
    assert rows["surface.band"]["unit"] == "rad/m"
    assert rows["analysis.speeds"]["value"] == "15, 25, 35"
    assert rows["analysis.speeds"]["unit"] == "m/s"
    # values the case file leaves to vbicheck are marked as defaults
    assert rows["analysis.time_step"]["source"] == "default"
    assert rows["bridge.span"]["source"] == "case file"
    surfaces = [r for section in ctx["inputs"] for r in section["rows"] if r["key"] == "surface"]
    assert [r["value"] for r in surfaces][:3] == ["0", "5.00 × 10⁻⁷", "2.00 × 10⁻⁶"]
    assert all(r["unit"] == "m³" for r in surfaces)


def test_settings_explain_the_paper_options(ctx):
    by_name = {s["name"]: s for s in ctx["settings"]}
    assert "independent" in by_name["axle roughness"]["meaning"]
    assert "40 m before the bridge" in by_name["start of the random part"]["meaning"]
    assert "+ 1·σ" in by_name["peak factor κ"]["meaning"]
    assert by_name["band"]["value"] == "0.06 – 18 rad/m"
    assert by_name["modes"]["value"] == "5"
    assert "estimated" == by_name["numerical error"]["value"]


def test_derived_properties_with_units(ctx, example2_result):
    d = ctx["derived"]
    assert d["static_deflection"] == f"{example2_result.statics.deflection * 1e3:.3f}"
    assert d["f1"] == f"{example2_result.bridge_frequencies[0]:.3f}"
    assert [a["load"] for a in d["axles"]] == ["196.20", "196.20"]
    assert [a["label"] for a in d["axles"]] == ["front", "rear"]  # as Figure 4 titles them
    assert d["total_weight"] == "392.40"
    assert len(d["bridge_modes"]) == 5 and d["bridge_modes"][0]["zeta"] == "0.020"
    assert len(d["vehicle_modes"]) == 4
    # an axle's wheel-hop mode names the axle by its number in the Axles table
    assert sorted(m["dominant"] for m in d["vehicle_modes"])[-2:] == [
        "front axle (axle\u00a01)", "rear axle (axle\u00a02)"]


def test_axle_modes_are_numbered_as_the_axles_table_numbers_them():
    """A five-axle truck's modes said "trailer axle 2" while the Axles table numbers the
    axles 1-5 (steer, drive, trailer 1-3): the mode of the trailer's second axle is axle 4
    (a reviewer's finding, carried over several landings). A walking-beam group's bounce
    and pitch carry several axles (the pitch not the one at the pivot); a convoy numbers
    through its vehicles; a sprung mass's one DOF is the whole vehicle, not an axle, also
    in a convoy (a second reviewer's findings)."""
    from casetext import sprung_mass_case

    from vbicheck.case import parse_case
    from vbicheck.report.case_context import _axle_dofs

    own = 'model = "sprung-mass"\nmass = 40000.0\nstiffness = 1.42e7\ndamping = 4.8e4'
    base = sprung_mass_case(analysis='start = "rest"')
    assert own in base

    def axles(table: str) -> dict[str, str]:
        vehicle = parse_case(base.replace("[vehicle]\n" + own, table), "v").vehicle
        return {k: v.replace("\u00a0", " ") for k, v in _axle_dofs(vehicle).items()}

    truck = parse_case(base.replace(own, 'preset = "cantero-2a3"'), "truck").vehicle
    assert truck.labels == ("steer", "drive", "trailer 1", "trailer 2", "trailer 3")
    assert axles('[vehicle]\npreset = "cantero-2a3"') == {
        "tractor axle 1": "axle 1", "tractor axle 2": "axle 2", "trailer axle 1": "axle 3",
        "trailer axle 2": "axle 4", "trailer axle 3": "axle 5"}
    assert axles('[vehicle]\npreset = "veqmon2d-3a3"') == {
        "tractor axle 1": "axle 1", "tractor group 2-3 bounce": "axles 2–3",
        "tractor group 2-3 pitch": "axles 2–3", "trailer group 1-3 bounce": "axles 4–6",
        "trailer group 1-3 pitch": "axles 4, 6"}
    assert axles("[vehicle]\n" + own) == {}  # a sprung mass
    mixed = ('[[vehicles]]\npreset = "vbi2d-sprung-mass-5750"\n[[vehicles]]\n'
             'preset = "paper-half-car"\ngap = 5.0')
    assert axles(mixed) == {"2: front axle": "axle 2", "2: rear axle": "axle 3"}


def test_a_mode_names_its_axle_numbers_once():
    """The five-axle truck's page 4 read "tractor axle 1 (axle 1)": the numbers are added
    only where the part's own name does not give them (a convoy's vehicle number, "2: ",
    is not an axle's; a reviewer's finding: "tractor group 2-3 bounce (axles 2–3)")."""
    from vbicheck.report.case_context import _mode_part

    axle_of = {"tractor axle 1": "axle\u00a01", "trailer axle 2": "axle\u00a04",
               "front axle": "axle\u00a01", "2: axle 1": "axle\u00a03",
               "1: axle 1": "axle\u00a01", "tractor axle 11": "axle\u00a01",
               "2: front axle": "axle\u00a02", "2: tractor axle 1": "axle\u00a06",
               "tractor group 2-3 bounce": "axles\u00a02–3",
               "trailer group 1-3 bounce": "axles\u00a04–6",
               "trailer group 1-3 pitch": "axles\u00a04, 6"}
    same = ["tractor axle 1", "1: axle 1", "tractor group 2-3 bounce", "body bounce"]
    for name in same:
        assert _mode_part(name, axle_of) == name
    for name in ("trailer axle 2", "front axle", "2: axle 1", "tractor axle 11",
                 "2: front axle", "2: tractor axle 1", "trailer group 1-3 bounce",
                 "trailer group 1-3 pitch"):
        assert _mode_part(name, axle_of) == f"{name} ({axle_of[name]})"


def test_every_check_carries_its_citation(ctx, example2_result):
    checks = ctx["checks"]
    assert len(checks) == len(example2_result.checks) == 45
    for c, ch in zip(checks, example2_result.checks, strict=True):
        assert c["citation"] == ch.citation and c["citation"]
        assert c["daf"] == f"{ch.daf:.3f}"
        assert c["allowance"] == f"{ch.allowance:.3f}"
        assert c["margin"] == fixed(ch.margin, 3, sign=True)
        assert c["verdict"] == ch.verdict
    aashto = next(c for c in checks if c["code"] == "aashto-lrfd")
    assert aashto["short_citation"] == "AASHTO LRFD 9th ed. (2020), Art. 3.6.2.1"
    sia = next(c for c in checks if c["code"] == "sia160")  # no ProvisionInfo given
    assert sia["short_citation"] == sia["citation"]
    groups = ctx["check_groups"]
    assert [g["code"] for g in groups] == ["aashto-lrfd", "as5100.2", "sia160"]
    assert sum(len(g["rows"]) for g in groups) == 45


def test_governing_line_per_code_among_valid_rows_only(ctx, example2_result):
    from vbicheck.compare import governing

    lines = {s["code"]: s for s in ctx["governing"]}
    assert list(lines) == ["aashto-lrfd", "as5100.2", "sia160"]
    lifted = {(r.speed, r.surface) for r in example2_result.rows if r.lift_off}
    assert lifted  # Example 2: every speed on the poor class lifts off
    chosen = governing(example2_result.checks)  # the choice the console and review make
    for code, s in lines.items():
        mine = [c for c in example2_result.checks if c.code == code]
        valid = [c for c in mine if c.compared]
        gov = min(valid, key=lambda c: c.margin)
        assert gov is chosen[code].check and (gov.speed, gov.surface) not in lifted
        assert s["margin"] == fixed(gov.margin, 3, sign=True)
        assert s["governing"] == f"{gov.speed:g}\u00a0m/s, {gov.surface}"  # no break in "m/s"
        assert s["verdict"] == chosen[code].verdict
        n_exc = sum(c.verdict == "exceeded" for c in valid)
        assert s["exceeded_text"] == f"{n_exc} of {len(valid)}"
        assert s["n_excluded"] == len(chosen[code].excluded) >= 3
        assert s["effect"] == "mid-span deflection"
        # the provision covers moment, not the deflection compared: said beside the verdict
        assert any("not deflection" in n["text"] for n in s["notes"])
    assert any(n["kind"] == "warning" and "local effects" in n["text"]
               for n in lines["as5100.2"]["notes"])
    # a value not confirmed is flagged "verify before signing" (codes/README.md: the one
    # rule, vbicheck.provisions.needs_verification); a confirmed one is not
    assert not lines["aashto-lrfd"]["verify"] and lines["aashto-lrfd"]["verify_reason"] == ""
    assert lines["as5100.2"]["verify"] and lines["as5100.2"]["verify_reason"].endswith(
        "verify against the code text before signing")
    assert ctx["verdict"] == example2_result.verdict == "fail"
    assert ctx["verdict_line"].startswith("FAIL")
    lift = next(e for e in ctx["excluded"] if "lifts off" in e["reason"])
    assert lift["n"] == 3
    assert lift["rows"].replace("\u00a0", " ") == "15 m/s poor, 25 m/s poor, 35 m/s poor"


def test_figures_get_numbers_captions_and_safe_svg(ctx, example2_result):
    [fig] = ctx["figures"]
    assert fig["number"] == 1 and fig["title"] == "DAF against speed per surface class"
    assert "1·σ" in fig["caption"]
    assert str(fig["svg"]) == "<svg></svg>" and hasattr(fig["svg"], "__html__")
    assert fig["src"] is None


def test_audit_trail(ctx, example2_result):
    a = ctx["audit"]
    assert a["sha256"] == example2_result.case.sha256 and len(a["sha256"]) == 64
    assert a["case_file"] == "paper-example-2.toml"
    assert a["date"] == "2024-05-31"
    assert [p["id"] for p in a["provisions"]] == ["aashto-lrfd", "as5100.2", "sia160"]
    assert a["provisions"][0]["edition"] == "9th ed. (2020)"
    assert {"name": "numpy", "version": "2.0.0"} in a["versions"]
    assert "no random numbers" in a["seed"]


def test_strings_from_the_case_stay_plain_text(example2_result, props):
    case = dataclasses.replace(example2_result.case, title="<script>alert(1)</script>")
    result = dataclasses.replace(example2_result, case=case)
    ctx = build_context(result, props, environment=ENV)
    assert ctx["title"] == "<script>alert(1)</script>"
    assert not hasattr(ctx["title"], "__html__")  # escaped by the template, not marked safe


def test_long_title_is_shortened_only_in_the_running_header(example2_result, props):
    case = dataclasses.replace(example2_result.case, title="x" * 500)
    result = dataclasses.replace(example2_result, case=case)
    ctx = build_context(result, props, environment=ENV)
    assert ctx["title"] == "x" * 500
    assert len(ctx["header_title"]) == 70 and ctx["header_title"].endswith("…")


def test_untitled_case_uses_the_file_name(example2_result, props):
    case = dataclasses.replace(example2_result.case, title="  ")
    ctx = build_context(dataclasses.replace(example2_result, case=case), props, environment=ENV)
    assert ctx["title"] == "paper-example-2.toml"


def test_not_applicable_and_included_checks(example2_result, props):
    base = example2_result.checks[0]
    checks = (
        dataclasses.replace(base, code="en1991-2-lm1", allowance=None, margin=None,
                            verdict="included", reason="included in LM1"),
        dataclasses.replace(base, code="ohbdc-1983", allowance=None, margin=None,
                            verdict="not applicable", reason="f0 outside 1-6 Hz"),
    )
    result = dataclasses.replace(example2_result, checks=checks, verdict="pass")
    ctx = build_context(result, props, environment=ENV)
    s = {x["code"]: x for x in ctx["governing"]}
    assert s["en1991-2-lm1"]["verdict"] == "included"
    assert s["en1991-2-lm1"]["exceeded_text"] == NA
    assert s["ohbdc-1983"]["reasons"] == ["f0 outside 1-6 Hz"]
    assert s["ohbdc-1983"]["margin"] == NA and s["ohbdc-1983"]["governing"] == NA
    assert [c["allowance"] for c in ctx["checks"]] == [NA, NA]
    # nothing was compared: never PASS, even if the result says so
    assert ctx["verdict"] == "incomplete"
    assert ctx["verdict_line"].startswith("INCOMPLETE: no valid comparison for en1991-2-lm1")


def test_no_error_estimate(example2_result, props):
    rows = tuple(dataclasses.replace(r, error={}) for r in example2_result.rows)
    result = dataclasses.replace(example2_result, rows=rows, coarse_resolution=None)
    ctx = build_context(result, props, environment=ENV)
    assert all(r["daf_error"] == NA and r["dlc_error"] == NA for r in ctx["results"]["rows"])
    assert ctx["results"]["error_estimated"] is False
    assert {s["name"]: s for s in ctx["settings"]}["numerical error"]["value"] == "not estimated"


# --- the date ---------------------------------------------------------------------------


def test_date_from_option_then_source_date_epoch_then_today():
    import datetime as dt

    assert resolve_date("2024-02-29", environ={}) == "2024-02-29"
    assert resolve_date(None, environ={"SOURCE_DATE_EPOCH": "1700000000"}) == "2023-11-14"
    assert resolve_date("2024-01-02", environ={"SOURCE_DATE_EPOCH": "0"}) == "2024-01-02"
    assert resolve_date(None, environ={}, today=dt.date(2025, 1, 1)) == "2025-01-01"


@pytest.mark.parametrize("bad", ["31/05/2024", "2024-02-30", "yesterday", "2024-5-1"])
def test_bad_date_is_one_line_input_error(bad):
    with pytest.raises(InputError, match="use YYYY-MM-DD") as exc:
        resolve_date(bad, environ={})
    assert "\n" not in str(exc.value)


def test_bad_source_date_epoch():
    with pytest.raises(InputError, match="SOURCE_DATE_EPOCH"):
        resolve_date(None, environ={"SOURCE_DATE_EPOCH": "soon"})


def test_nan_row_values_print_as_dash(example2_result, props):
    r0 = dataclasses.replace(example2_result.rows[0], daf=math.nan)
    result = dataclasses.replace(example2_result, rows=(r0,) + example2_result.rows[1:])
    ctx = build_context(result, props, environment=ENV)
    assert ctx["results"]["rows"][0]["daf"] == NA


def test_report_properties_are_the_case_properties(example2_result, props):
    """The report derives its properties from the result (no static recomputation); they
    are the values vbicheck.properties.case_properties gives."""
    from vbicheck.report import report_properties

    mine = report_properties(example2_result)
    for section in ("bridge", "vehicle"):
        for key, value in mine[section].items():
            assert props[section][key] == value, (section, key)
    assert mine["frequency_ratio"] == pytest.approx(props["frequency_ratio"], rel=1e-12)


def test_library_versions_match_the_package_metadata():
    from importlib import metadata

    from vbicheck.report import LIBRARIES, library_versions

    versions = library_versions()
    for name in LIBRARIES:
        try:
            assert versions[name] == metadata.version(name), name
        except metadata.PackageNotFoundError:
            assert versions[name] == "not installed"


def test_page_one_lists_at_most_six_entries_per_reason():
    """A long list of excluded rows pushed the sign-off onto a page of its own (a tester's
    report of a two-span bridge, four provisions): page 1 names five and counts the rest;
    Section 5 lists every check."""
    from vbicheck.report.verdict_context import _listing

    assert _listing(["a", "b"]) == "a, b"
    six = [str(i) for i in range(6)]
    assert _listing(six) == "0, 1, 2, 3, 4, 5"
    assert _listing([*six, "6", "7"]) == ("0, 1, 2, 3, 4 and 3 more (Section 5 lists every "
                                          "check)")


def test_warnings_about_provisions_stay_on_page_one(example2_result, props):
    """Section 3's box is about the analysis: a provision's superseded edition, a value or
    a per-effect allowance to verify are said beside its verdict on page 1 (the box was
    titled "validity warnings" and held provenance warnings; a tester's finding). They are
    told apart by what made them (the workflow records them as provision_notes), not by
    how they read: the warnings are those vbicheck makes, a per-effect allowance from a
    secondary source among them (jtg-d60's f2 for a hogging moment on two spans, as in
    test_compare)."""
    from types import SimpleNamespace

    from vbicheck.compare import check_status_warnings, provision_warning_items, run_checks
    from vbicheck.quantities import BridgeQuantities

    row = SimpleNamespace(speed=25.0, surface="good", lift_off=False, effects={
        "moment:support-2": SimpleNamespace(daf=1.05, error=0.0)})
    jtg = run_checks([row], quantities=BridgeQuantities(frequencies=(4.0, 5.0),
                                                        spans=(30.0, 30.0), n_axles=2),
                     provision_ids=["jtg-d60"], effect="auto")
    codes = ("aashto-lrfd", "jtg-d60", "sia160")
    checks = (*example2_result.checks, *jtg)
    (weaker,) = check_status_warnings(checks, codes)
    assert weaker.startswith("jtg-d60: the allowance of moment:support-2 is secondary source")
    items = provision_warning_items(codes, effect="deflection")  # superseded, verify, unchecked
    about = [w for _, w in items]
    own = [w for is_own, w in items if is_own]
    unchecked = [w for w in about if "unchecked" in w]
    assert len(unchecked) == 3 and len(about) > 3 and sorted(own + unchecked) == sorted(about)
    lift = "lift-off: at 35 m/s on 'poor' the contact force drops below zero"
    case = dataclasses.replace(example2_result.case, check=dataclasses.replace(
        example2_result.case.check, codes=codes))
    result = dataclasses.replace(example2_result, case=case, checks=checks,
                                 warnings=(lift, *about, weaker),
                                 provision_notes=(*own, weaker))
    ctx = build_context(result, props, environment=ENV)
    # the effects the chosen check.effect leaves unchecked are about the analysis: they stay
    assert ctx["results"]["warnings"] == [lift, *unchecked]
    # a warning that reads like a provision's but is none of vbicheck's stays as well
    odd = "sia160: the value read from a note"
    result = dataclasses.replace(result, warnings=(odd, *result.warnings))
    assert build_context(result, props, environment=ENV)["results"]["warnings"][0] == odd
    # a result without the record hides nothing
    result = dataclasses.replace(result, provision_notes=())
    assert build_context(result, props, environment=ENV)["results"]["warnings"] == list(
        result.warnings)


def test_page_one_section_five_and_the_console_flag_weaker_checks_by_one_rule(example2_result,
                                                                             props):
    """Which checks rest on a weaker status than their provision's own: one rule
    (compare.weaker_status_checks) for the console warning, page 1's verify flag and
    Section 5's "some allowances" (three copies of it had drifted apart)."""
    from types import SimpleNamespace

    from vbicheck.compare import check_status_warnings, run_checks
    from vbicheck.provisions import get_provision
    from vbicheck.quantities import BridgeQuantities
    from vbicheck.report import _provision_info

    # on two spans jtg-d60's allowance of a hogging moment rests on a per-effect rule from
    # a secondary source, that of a reaction on its own (confirmed) rule
    rows = [SimpleNamespace(speed=25.0, surface=s, lift_off=False, effects={
        "moment:support-2": SimpleNamespace(daf=1.05, error=0.0),
        "reaction:support-1": SimpleNamespace(daf=1.05, error=0.0)}) for s in ("good", "poor")]
    jtg = run_checks(rows, quantities=BridgeQuantities(frequencies=(4.0, 5.0),
                                                       spans=(30.0, 30.0), n_axles=2),
                     provision_ids=["jtg-d60"], effect="auto")
    codes = ("aashto-lrfd", "jtg-d60")
    checks = (*[c for c in example2_result.checks if c.code == "aashto-lrfd"], *jtg)
    case = dataclasses.replace(example2_result.case, check=dataclasses.replace(
        example2_result.case.check, codes=codes))
    result = dataclasses.replace(example2_result, case=case, checks=checks)
    infos = [_provision_info(pid, get_provision(pid)) for pid in codes]
    ctx = build_context(result, props, environment=ENV, provisions=infos)
    line = {g["code"]: g for g in ctx["governing"]}
    group = {g["code"]: g for g in ctx["check_groups"]}
    (warning,) = check_status_warnings(checks, codes)
    assert warning.startswith("jtg-d60: the allowance of moment:support-2 is secondary source")
    assert [c.status for c in jtg] == ["secondary source", "confirmed"] * 2
    assert line["jtg-d60"]["verify_reason"].startswith(
        "the allowance of 2 of 4 checks is secondary source")
    assert group["jtg-d60"]["verify"] and group["jtg-d60"]["weakest"] == "secondary source"
    assert not line["aashto-lrfd"]["verify"] and not group["aashto-lrfd"]["verify"]
    assert group["aashto-lrfd"]["weakest"] == ""


def test_span_one_is_named_as_the_others_on_a_continuous_bridge():
    """On two spans "mid-span bending moment" (span 1) stood beside "sagging moment,
    mid-span span 2" (a tester's finding): span 1 is named as the others there."""
    from vbicheck.report.verdict_context import effect_label

    assert effect_label("moment:span-1") == "mid-span bending moment"
    assert effect_label("moment:span-1", 2) == "sagging moment at mid-span of span 1"
    assert effect_label("deflection:span-1", 3) == "deflection at mid-span of span 1"
    assert effect_label("moment:span-2", 2) == "sagging moment at mid-span of span 2"
    assert effect_label("shear:support-1", 2) == "shear at support 1"


def test_a_provision_is_named_with_its_edition_as_a_reader_names_it():
    # IRC 6's file gives "edition not stated in the sources": the banner read "IRC 6
    # edition not stated in the sources, ..." as one phrase (a tester's finding)
    from vbicheck.report.records import ProvisionInfo

    def name(edition: str) -> str:
        return ProvisionInfo(id="x", code="CODE", edition=edition).name

    assert name("9th ed. (2020)") == "CODE 9th ed. (2020)"
    assert name("2004") == "CODE (2004)"
    assert name("edition not stated in the sources") == "CODE (edition not stated in the sources)"
    assert name("") == "CODE" and ProvisionInfo(id="x").name == "x"


def test_the_workflow_records_the_provision_warnings_it_makes(example2_result):
    """run_case records which of its warnings are about the provisions themselves (the
    report took them out by regenerating them and comparing the text): every one of them
    is among the warnings, superseded sia160 and the values to verify among them, and no
    lift-off warning."""
    notes, warnings = example2_result.provision_notes, example2_result.warnings
    assert notes and set(notes) <= set(warnings)
    assert any("superseded" in w for w in notes) and any("verify" in w for w in notes)
    assert not any(w.startswith("lift-off") for w in notes)
    assert any(w.startswith("lift-off") for w in warnings)


def test_section_2_and_the_method_say_alike_how_a_default_setting_was_chosen(
        example2_result, props):
    # Section 2 said the frequency points were "chosen from the band", the Method section
    # "chosen from the physics" (a tester's finding): one text for both, CHOSEN
    from vbicheck.report.method import CHOSEN

    ctx = build_context(example2_result, props, environment=ENV)
    rows = {r["key"]: r for sec in ctx["inputs"] for r in sec["rows"]}
    for key, what in (("analysis.time_step", "time step"),
                      ("analysis.frequency_points", "frequency points")):
        assert rows[key]["source"] == "default" and rows[key]["note"] == CHOSEN[what]
        assert f"{what} {CHOSEN[what]}" in ctx["method"]["resolution"]["origin"]
