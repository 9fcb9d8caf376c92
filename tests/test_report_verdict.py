"""Verdict first: the governing choice, banner states, excluded rows, document control,
sign-off and the generated method text of the design-check report."""

from __future__ import annotations

import dataclasses
import re
from types import SimpleNamespace

import pytest

from vbicheck.properties import case_properties
from vbicheck.report.context import ProvisionInfo, ReportEnvironment, build_context
from vbicheck.report.verdict_context import effect_label, provision_notes, verify_reason

ENV = ReportEnvironment(date="2024-05-31", versions={"python": "3.11.0"})


# --- notes beside a verdict --------------------------------------------------------------


def test_effect_labels():
    assert effect_label("deflection") == "mid-span deflection"
    assert effect_label("moment:support-2") == "hogging moment over support 2"
    assert effect_label("moment:span-1") == "mid-span bending moment"
    assert effect_label("moment:span-2") == "sagging moment at mid-span of span 2"
    assert effect_label("shear:support-1") == "shear at support 1"
    assert effect_label("deflection:x=12.5") == "deflection at x = 12.5 m"


def test_notes_from_the_checks_once_each_with_superseded_edition_and_verify_flag():
    sia = ProvisionInfo(id="sia160", code="SIA 160", edition="1989", status="secondary source",
                        effects=("moment", "shear"), scope="global",
                        superseded_by="SIA 261 (2020) (sia261)")
    local = ("sia160 is for local effects (W80 wheel); moment:span-1 is a global effect; "
             "sia160 covers moment, not deflection: compared as asked")
    notes = provision_notes(sia, [local, local.replace("moment:span-1", "moment:support-2")])
    assert [n["kind"] for n in notes] == ["warning", "note", "warning"]
    # the same note for two effects is said once, naming both
    assert notes[0]["text"] == ("sia160 is for local effects (W80 wheel); moment:span-1, "
                                "moment:support-2 is a global effect")
    assert notes[1]["text"] == "sia160 covers moment, not deflection: compared as asked"
    assert "SIA 160 (1989) is superseded by SIA 261 (2020) (sia261)" in notes[2]["text"]
    assert verify_reason(sia).endswith("verify against the code text before signing")
    checked = ProvisionInfo(id="x", code="X", edition="1", status="code text")
    assert verify_reason(checked) == "" and provision_notes(checked) == []
    assert verify_reason(None).endswith("verify against the code text before signing")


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
    # (as if every effect each provision covers had been compared: Example 2 compares the
    # deflection only, which leaves them unchecked and the verdict incomplete)
    covered = tuple(dataclasses.replace(c, allowance=3.0, margin=3.0 - c.daf,
                                        verdict="covered", unchecked="") for c in base)
    passing = dataclasses.replace(example2_result, rows=tuple(valid), checks=covered,
                                  verdict="pass", warnings=())
    _, dom = _html(passing, props)
    cls, text = _banner(dom)
    assert "overall-pass" in cls.split() and text.startswith("verdict PASS:")
    assert next(dom.iter("div", "excluded"), None) is None
    # the lift-off rows back (invalid, never compared): incomplete, with the reasons
    lifted = tuple(dataclasses.replace(c, allowance=3.0, margin=3.0 - c.daf,
                                       verdict="covered" if (c.speed, c.surface) in keep
                                       else "invalid",
                                       reason="" if (c.speed, c.surface) in keep else "lift-off",
                                       unchecked="")
                   for c in example2_result.checks)
    result = dataclasses.replace(example2_result, checks=lifted, verdict="incomplete")
    ctx, dom = _html(result, props)
    cls, text = _banner(dom)
    assert ctx["verdict"] == "incomplete" and "overall-incomplete" in cls.split()
    assert text.startswith("verdict INCOMPLETE: 9 check(s) invalid")
    assert ctx["incomplete_reasons"] and "lift-off" in ctx["incomplete_reasons"][0]
    lines = {g["code"]: g for g in ctx["governing"]}
    assert all(g["verdict"] == "incomplete" for g in lines.values())
    assert all((c.speed, c.surface) in keep for c in lifted if c.verdict == "covered")
    # nothing compared at all: the provisions are named
    none = tuple(dataclasses.replace(c, allowance=None, margin=None, verdict="not applicable",
                                     reason="f0 outside 2-inf Hz") for c in example2_result.checks)
    ctx, _ = _html(dataclasses.replace(example2_result, checks=none, verdict="incomplete"), props)
    assert ctx["verdict_line"].startswith("INCOMPLETE: no valid comparison for aashto-lrfd")


def test_excluded_rows_are_listed_with_their_reason(example2_result, props):
    _, dom = _html(example2_result, props)
    box = next(dom.iter("div", "excluded"))
    items = [i.text().replace(" :", ":") for i in box.iter("li", "excluded-reason")]
    # (each reason with the provisions whose checks it excludes: the list named none)
    assert ("aashto-lrfd, as5100.2, sia160 — 15 m/s poor, 25 m/s poor, 35 m/s poor: a wheel "
            "lifts off") in " ".join(items)
    # the paper's AS 5100.2 1.4 (a local-effect allowance) covering the deflection: each
    # such check listed once under its reason, never governing (the undecided ones are
    # in the test below, on Example 2 with the defaults)
    local = [c for c in example2_result.checks if c.verdict == "incomplete"]
    assert local and all(c.code == "as5100.2" and c.reason.startswith("for local effects")
                         for c in local)
    (item,) = [i for i in items if "for local effects" in i]
    assert item.startswith("as5100.2 — ")
    import re

    shown = sum(f"{c.speed:g} m/s {c.surface} (" in item for c in local)
    more = re.search(r"and (\d+) more", item)  # the box names a few, counts the rest
    assert shown >= 1 and shown + (int(more[1]) if more else 0) == len(local)
    excluded = list(dom.iter("tr", "excluded"))
    assert len(excluded) == sum(r.lift_off for r in example2_result.rows)
    assert all("excluded: lift-off" in tr.text() for tr in excluded)


def test_an_undecided_check_is_listed_with_its_effect():
    # Example 2 with vbicheck's defaults compares six effects per row; four checks are
    # undecided, each for one effect (the shear and the reaction at support 2) of a row
    # whose other effects were decided: the list must say which effect it was
    from pathlib import Path

    from vbicheck.case import load_case
    from vbicheck.workflow import run_case

    examples = Path(__file__).resolve().parents[1] / "examples"
    result = run_case(load_case(examples / "example-2-defaults.toml"))
    undecided = [c for c in result.checks if c.verdict == "incomplete"]
    assert undecided and {c.effect for c in undecided} == {"shear:support-2",
                                                          "reaction:support-2"}
    _, dom = _html(result, case_properties(result.case))
    box = next(dom.iter("div", "excluded"))
    [item] = [i.text().replace("\u00a0", " ") for i in box.iter("li", "excluded-reason")
              if "undecided" in i.text()]
    for c in undecided:
        assert f"{c.speed:g} m/s {c.surface} ({effect_label(c.effect)})" in item
    assert item.count("(") == len({(c.speed, c.surface, c.effect) for c in undecided}) + 1
    assert item.startswith(f"{', '.join(dict.fromkeys(c.code for c in undecided))} — ")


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
    fewer = res.modes - cr.modes
    assert f"repeated with {cr.modes} modes (" + (f"{fewer} fewer" if fewer else "the same") \
        + ")" in para
    if example2_result.refinements:  # the paper example's SIA 160 margin is refined (issue 14)
        assert f"refined {example2_result.refinements} time" in para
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


def test_a_provision_with_an_allowance_per_effect_gives_their_range_and_flags_weaker_ones():
    """Three allowances (one per effect, by per-effect rules) were printed '1.242 / 1.208 /
    1.224' with no effect to each, overflowing into the provenance column; a per-effect
    rule of weaker status than its provision carried no verify flag there."""
    from types import SimpleNamespace

    from vbicheck.report.verdict_context import check_groups, weaker_checks

    def row(effect, allowance, status):
        return {"code": "jtg-d60", "citation": "JTG D60", "status": status,
                "basis": "", "allowance": allowance, "reason": "", "excluded": False,
                "effect": effect}

    def weaker(rows):  # the result's checks behind the rows, as the report reads them
        return weaker_checks(SimpleNamespace(checks=[SimpleNamespace(
            code=r["code"], status=r["status"], allowance=float(r["allowance"]))
            for r in rows]), info)

    from vbicheck.provisions import get_provision
    from vbicheck.report import _provision_info

    # jtg-d60 is confirmed itself: only a weaker check flags it
    info = [_provision_info("jtg-d60", get_provision("jtg-d60"), ())]
    assert not info[0].needs_verification
    rows = [row("moment:span-1", "1.242", "confirmed"),
            row("moment:support-2", "1.224", "secondary source"),
            row("moment:span-2", "1.208", "confirmed")]
    (g,) = check_groups(rows, info, weaker(rows))
    assert g["allowance"] == "1.208–1.242" and g["by_effect"] and g["verify"]
    (one,) = check_groups(rows[:1], info, weaker(rows[:1]))
    assert one["allowance"] == "1.242" and not one["by_effect"] and not one["verify"]


def test_the_headline_tells_two_provisions_of_one_edition_apart():
    # as5100.2-2017 (W80/A160) and as5100.2-2017-m1600 both read "AS 5100.2 (2017)": a
    # headline "no valid comparison for AS 5100.2 (2017)" did not say which (a reviewer's)
    from vbicheck.report.verdict_context import _headline

    lines = [{"name": "AS 5100.2 (2017)", "code": "as5100.2-2017", "allowance": "–",
              "verdict": "not applicable"},
             {"name": "AS 5100.2 (2017)", "code": "as5100.2-2017-m1600", "allowance": "1.300",
              "verdict": "exceeded"},
             {"name": "AASHTO LRFD 9th ed. (2020)", "code": "aashto-lrfd", "allowance": "1.330",
              "verdict": "exceeded"}]
    assert _headline("fail", lines, []) == (
        "FAIL: the computed DAF of a valid result exceeds the allowance of AS 5100.2 (2017) "
        "(as5100.2-2017-m1600), AASHTO LRFD 9th ed. (2020)")
    assert _headline("incomplete", lines, []).startswith(
        "INCOMPLETE: no valid comparison for AS 5100.2 (2017) (as5100.2-2017);")
