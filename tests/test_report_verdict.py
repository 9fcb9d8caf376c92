"""Verdict first: the governing choice, banner states, excluded rows, document control,
sign-off and the generated method text of the design-check report."""

from __future__ import annotations

import dataclasses
import re
from types import SimpleNamespace

import pytest

from vbicheck.properties import case_properties
from vbicheck.report.context import ProvisionInfo, ReportEnvironment, build_context
from vbicheck.report.governing import (
    LIFT_OFF_REASON,
    governing_checks,
    invalid_rows,
    overall_verdict,
    row_key,
)
from vbicheck.report.verdict_context import effect_label, provision_notes, verify_reason

ENV = ReportEnvironment(date="2024-05-31", versions={"python": "3.11.0"})


def _check(code="p", speed=10.0, surface="good", allowance=1.3, daf=1.2, verdict=None,
           effect="deflection", reason=""):
    if verdict is None:
        verdict = "covered" if daf <= allowance else "exceeded"
    margin = None if allowance is None else allowance - daf
    return SimpleNamespace(code=code, speed=speed, surface=surface, allowance=allowance,
                           daf=daf, margin=margin, verdict=verdict, effect=effect,
                           reason=reason, citation=f"{code} citation", status="confirmed",
                           basis="")


# --- the governing choice (pure) ---------------------------------------------------------


def test_governing_is_the_smallest_margin_among_valid_rows():
    checks = [_check(daf=1.1), _check(speed=20.0, daf=1.25), _check(surface="poor", daf=2.0)]
    bad = {row_key(10.0, "poor"): LIFT_OFF_REASON}
    [g] = governing_checks(checks, invalid=bad)
    assert g.check is checks[1] and g.verdict == "covered"
    assert [e.check for e in g.excluded] == [checks[2]]
    assert g.excluded[0].reason == LIFT_OFF_REASON
    assert overall_verdict([g]) == "incomplete"  # a check was excluded: never pass
    [g0] = governing_checks(checks)  # without the validity flag the lifted row governs
    assert g0.check is checks[2] and g0.verdict == "exceeded"


def test_checks_marked_invalid_are_excluded_without_a_row_table():
    checks = [_check(daf=1.1), _check(surface="poor", daf=2.0, verdict="invalid",
                                      reason="lift-off at 10 m/s")]
    [g] = governing_checks(checks)
    assert g.check is checks[0] and g.excluded[0].reason == "lift-off at 10 m/s"


def test_only_invalid_rows_give_no_valid_comparison():
    checks = [_check(daf=2.0), _check(speed=20.0, daf=1.0)]
    bad = {row_key(10.0, "good"): "x", row_key(20.0, "good"): "x"}
    [g] = governing_checks(checks, invalid=bad)
    assert g.check is None and g.verdict == "invalid" and not g.valid
    assert overall_verdict([g]) == "incomplete"


@pytest.mark.parametrize("verdicts, expected", [
    (["covered", "covered"], "pass"),
    (["covered", "exceeded"], "fail"),
    (["not applicable"], "incomplete"),
    (["included"], "incomplete"),
    ([], "incomplete"),
])
def test_overall_verdict(verdicts, expected):
    checks = [_check(code=f"p{k}", allowance=None if v in ("not applicable", "included") else
                     1.3, daf=1.5 if v == "exceeded" else 1.0, verdict=v)
              for k, v in enumerate(verdicts)]
    assert overall_verdict(governing_checks(checks)) == expected


def test_a_valid_exceedance_fails_even_beside_an_inapplicable_provision():
    checks = [_check(code="a", daf=1.5), _check(code="b", allowance=None,
                                                  verdict="not applicable")]
    assert overall_verdict(governing_checks(checks)) == "fail"


def test_invalid_rows_from_lift_off_flags():
    rows = [SimpleNamespace(speed=15.0, surface="poor", lift_off=True),
            SimpleNamespace(speed=15.0, surface="good", lift_off=False)]
    assert invalid_rows(rows) == {(15.0, "poor"): LIFT_OFF_REASON}


# --- notes beside a verdict --------------------------------------------------------------


def test_effect_labels():
    assert effect_label("deflection") == "mid-span deflection"
    assert effect_label("moment:support-2") == "hogging moment over support 2"
    assert effect_label("moment:span-1") == "sagging moment, mid-span span 1"
    assert effect_label("shear:support-1") == "shear at support 1"
    assert effect_label("deflection:x=12.5") == "deflection at x = 12.5 m"


def test_notes_for_uncovered_effect_local_scope_and_superseded_edition():
    sia = ProvisionInfo(id="sia160", code="SIA 160", edition="1989", status="secondary source",
                        effects=("moment", "shear"), scope="global", superseded_by="SIA 261")
    notes = provision_notes(sia, ["deflection"])
    kinds = [n["kind"] for n in notes]
    assert kinds == ["note", "warning"]
    assert "SIA 160 (1989) covers bending moment, shear (global effects), not the mid-span " \
           "deflection" in notes[0]["text"]
    assert "superseded by SIA 261" in notes[1]["text"]
    assert verify_reason(sia).endswith("verify against the code text before signing")
    assert [n["kind"] for n in provision_notes(sia, ["moment"])] == ["warning"]  # covered
    local = ProvisionInfo(id="as5100.2", code="AS 5100.2", edition="2004", scope="local",
                          effects=("moment",), load_model="W80 wheel, A160 axle",
                          status="code text")
    assert verify_reason(local) == ""  # checked in the code text: no flag
    [warning] = provision_notes(local, ["moment"])
    assert warning["kind"] == "warning" and "local effects (W80 wheel, A160 axle)" in \
        warning["text"] and "global effect" in warning["text"]


# --- the report: banner, excluded rows, document control, sign-off, method ----------------


@pytest.fixture(scope="module")
def props(example2_result):
    return case_properties(example2_result.case)


def _html(result, props, provisions=()):
    from test_report_html import parse

    from vbicheck.report.render import render_html

    ctx = build_context(result, props, environment=ENV, provisions=provisions)
    return ctx, parse(render_html(ctx))


def _banner(dom):
    div = next(dom.iter("div", "overall"))
    return div.attrs["class"], div.text()


def test_banner_fail_names_the_provisions_exceeded_by_valid_rows(example2_result, props):
    ctx, dom = _html(example2_result, props)
    cls, text = _banner(dom)
    assert "overall-fail" in cls.split()
    assert text.startswith("verdict FAIL: the computed DAF of a valid result exceeds")
    # the banner comes before the first section heading: verdict first
    html_order = [n.tag for n in dom.iter() if n.tag in ("div", "h2") and
                  (n.tag == "h2" or "overall" in n.attrs.get("class", "").split())]
    assert html_order[0] == "div"


def test_banner_pass_and_incomplete(example2_result, props):
    valid = [r for r in example2_result.rows if not r.lift_off]
    keep = {(r.speed, r.surface) for r in valid}
    base = [c for c in example2_result.checks if (c.speed, c.surface) in keep]
    covered = tuple(dataclasses.replace(c, allowance=3.0, margin=3.0 - c.daf,
                                        verdict="covered") for c in base)
    passing = dataclasses.replace(example2_result, rows=tuple(valid), checks=covered,
                                  verdict="pass", warnings=())
    _, dom = _html(passing, props)
    cls, text = _banner(dom)
    assert "overall-pass" in cls.split() and text.startswith("verdict PASS:")
    assert next(dom.iter("div", "excluded"), None) is None
    # the same all-covered checks with the lift-off rows back: never pass
    lifted = tuple(dataclasses.replace(c, allowance=3.0, margin=3.0 - c.daf, verdict="covered")
                   for c in example2_result.checks)
    result = dataclasses.replace(example2_result, checks=lifted, verdict="pass")
    ctx, dom = _html(result, props)
    cls, text = _banner(dom)
    assert ctx["verdict"] == "incomplete" and "overall-incomplete" in cls.split()
    assert text.startswith("verdict INCOMPLETE: 3 result rows are outside the model's validity")
    # a result that already says incomplete keeps it
    ctx, _ = _html(dataclasses.replace(result, verdict="incomplete"), props)
    assert ctx["verdict"] == "incomplete"


def test_excluded_rows_are_listed_with_their_reason(example2_result, props):
    _, dom = _html(example2_result, props)
    box = next(dom.iter("div", "excluded"))
    [item] = list(box.iter("li", "excluded-reason"))
    text = item.text().replace(" :", ":")
    assert text.startswith("15 m/s poor, 25 m/s poor, 35 m/s poor: lift-off")
    excluded = list(dom.iter("tr", "excluded"))
    assert len(excluded) == sum(r.lift_off for r in example2_result.rows)
    assert all("excluded: lift-off" in tr.text() for tr in excluded)


def _with_project(result, **fields):
    names = ("project", "structure", "client", "document_number", "revision", "prepared_by",
             "checked_by", "approved_by", "date")
    project = SimpleNamespace(**{n: fields.get(n, "") for n in names})
    case = dataclasses.replace(result.case)
    object.__setattr__(case, "project", project)
    return dataclasses.replace(result, case=case)


def test_document_control_and_sign_off_with_blanks(example2_result, props):
    result = _with_project(example2_result, project="A1 widening", structure="Bridge 12",
                           document_number="DC-0042", revision="B", prepared_by="J. Smith",
                           date="2024-05-30")
    _, dom = _html(result, props)
    control = next(t for t in dom.iter("table") if t.attrs.get("id") == "document-control")
    cells = {td.attrs["data-field"]: td for td in control.iter("td")}
    assert cells["project"].text() == "A1 widening"
    assert cells["document_number"].text() == "DC-0042" and cells["revision"].text() == "B"
    assert cells["client"].text() == "" and "blank" in cells["client"].attrs["class"]
    assert cells["date"].text() == "2024-05-30"
    signoff = next(t for t in dom.iter("table") if t.attrs.get("id") == "sign-off")
    rows = {r.attrs["data-role"]: [td.text() for td in r.iter("td")]
            for r in signoff.iter("tr", "signoff-row")}
    assert list(rows) == ["prepared", "checked", "approved"]
    assert rows["prepared"] == ["J. Smith", "", "2024-05-30"]
    assert rows["checked"] == ["", "", ""] and rows["approved"] == ["", "", ""]
    # both on page 1, in the summary section
    summary = next(s for s in dom.iter("section") if s.attrs.get("id") == "summary")
    ids = {t.attrs.get("id") for t in summary.iter("table")}
    assert {"document-control", "sign-off"} <= ids


def test_document_control_without_a_project_table(example2_result, props):
    ctx, _ = _html(example2_result, props)
    assert all(r["value"] == "" for r in ctx["control"]["rows"])
    assert [s["name"] for s in ctx["control"]["signoff"]] == ["", "", ""]
    assert ctx["control"]["any_given"] is False


def test_method_text_equals_the_settings_used(example2_result, props):
    ctx, dom = _html(example2_result, props)
    res, cr = example2_result.resolution, example2_result.coarse_resolution
    para = next(p for p in dom.iter("p") if p.attrs.get("id") == "method-accuracy").text()
    assert f"{res.modes} bridge modes" in para
    assert f"{res.time_step * 1e3:.2f} ms" in para and f"{res.frequency_points} spatial" in para
    assert f"repeated with {cr.modes} modes ({res.modes - cr.modes} fewer)" in para
    assert f"a {cr.time_step * 1e3:.2f} ms step ({cr.time_step / res.time_step:.2f} times" in para
    assert f"{cr.frequency_points} frequency points" in para
    assert "twice the step" not in para
    # the settings table says the same sentence
    row = next(s for s in ctx["settings"] if s["name"] == "numerical error")
    assert row["meaning"] in para
    # and so does the JSON
    settings = example2_result.to_json_dict()["settings"]
    assert settings["error_estimate_from"]["modes"] == cr.modes
    assert re.search(rf"\b{cr.frequency_points} frequency points", para)


def test_method_text_without_an_error_estimate(example2_result, props):
    result = dataclasses.replace(example2_result, coarse_resolution=None)
    ctx, _ = _html(result, props)
    assert "No numerical-error estimate was made" in ctx["method"]["accuracy"]
