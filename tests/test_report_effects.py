"""The report of a continuous bridge: elevation, a DAF table per effect, mode shapes and DAF
per effect against speed (issue 10 item 5, report side)."""

from __future__ import annotations

import pytest

from vbicheck.report.bridge_context import effect_context, effect_position, has_effect_section
from vbicheck.report.context import figure_keys


@pytest.fixture(scope="module")
def continuous_result(examples_dir):
    """The shipped three-span example, cut to two speeds and two classes (faster)."""
    from vbicheck.case import parse_case
    from vbicheck.workflow import run_case

    text = (examples_dir / "continuous" / "three-span-half-car.toml").read_text()
    text = text.replace('classes = ["smooth", "very-good", "good", "average", "poor"]',
                        'classes = ["good", "poor"]')
    text = text.replace("speeds = [15.0, 25.0, 35.0]", "speeds = [20.0, 30.0]")
    assert 'classes = ["good", "poor"]' in text and "speeds = [20.0, 30.0]" in text
    return run_case(parse_case(text, "three-span.toml"))


def test_effect_positions():
    supports = (0.0, 25.0, 60.0, 85.0)
    assert effect_position("deflection:span-2", supports) == 42.5
    assert effect_position("moment:support-3", supports) == 60.0
    assert effect_position("moment:x=12.5", supports) == 12.5
    assert effect_position("deflection", supports) is None


def test_a_daf_table_per_effect_with_its_static_reference(continuous_result):
    r = continuous_result
    assert has_effect_section(r)
    ctx = effect_context(r)
    names = list(r.rows[0].effects)
    assert [t["name"] for t in ctx["tables"]] == names and ctx["n_effects"] == len(names)
    assert ctx["spans"] == "25 + 35 + 25 m" and ctx["supports"] == "0, 25, 60, 85 m"
    by_name = {t["name"]: t for t in ctx["tables"]}
    hog = by_name["moment:support-2"]
    assert hog["label"] == "hogging moment over support 2"
    static = r.effect_statics["moment:support-2"]
    assert hog["static"] == f"{static / 1e3:.4g} kN·m"
    assert [row["speed"].replace("\u00a0", " ") for row in hog["rows"]] == ["20 m/s", "30 m/s"]
    for i, v in enumerate((20.0, 30.0)):
        for j, s in enumerate(("good", "poor")):
            row = r.row(v, s)
            cell = hog["rows"][i]["cells"][j]
            assert cell["daf"] == f"{row.effects['moment:support-2'].daf:.3f}"
            assert cell["lift_off"] is bool(row.lift_off)


def test_continuous_report_has_elevation_mode_shapes_and_daf_per_effect(continuous_result):
    from vbicheck.report import build_report_context
    from vbicheck.report.render import render_html

    r = continuous_result
    keys = figure_keys(r, has_curves=True)
    assert keys[0] == "bridge_elevation"
    assert {"mode_shapes", "effect_daf_speed"} <= set(keys)
    html = render_html(build_report_context(r, date="2024-05-31"))
    for fig_id in ("fig-bridge-elevation", "fig-mode-shapes", "fig-effect-daf-speed"):
        assert f'id="{fig_id}"' in html
    assert html.count('class="effect-table"') == len(r.rows[0].effects)
    assert "support 4" in html  # the elevation names every support
    assert f"{r.resolution.modes} modes" in html  # the mode-shape caption


def test_simply_supported_report_tables_its_support_effects_without_the_section(
        example2_result):
    """A simply supported bridge without sections: no elevation, mode shapes or DAF per effect
    figure, but a DAF table for every effect the results tables do not show (shear and
    reaction at both supports), each cell the row's own DAF of that effect."""
    from vbicheck.report import build_report_context
    from vbicheck.report.render import render_html

    r = example2_result
    assert not has_effect_section(r)
    keys = figure_keys(r, has_curves=True)
    assert keys == ["deterministic_deflection", "rms_deflection", "axle_forces", "daf_speed",
                    "code_allowances"]
    ctx = effect_context(r)
    assert ctx["show"] and not ctx["full"]
    others = [n for n in r.rows[0].effects if n not in ("deflection:span-1", "moment:span-1")]
    assert others == ["shear:support-1", "shear:support-2", "reaction:support-1",
                      "reaction:support-2"]
    # on a simply supported span a support's shear is its reaction: one table for both
    assert [t["names"] for t in ctx["tables"]] == [["shear:support-1", "reaction:support-1"],
                                                    ["shear:support-2", "reaction:support-2"]]
    assert ctx["n_effects"] == 4
    assert ctx["heading"] == "Load effects at the supports"
    surfaces = [s.label for s in r.case.surfaces]
    for t in ctx["tables"]:
        assert t["surfaces"] == surfaces
        for name in t["names"]:  # every number is each effect's own
            assert t["static"] == f"{r.effect_statics[name] * 1e-3:.4g} kN"
            for v, line in zip(sorted({row.speed for row in r.rows}), t["rows"], strict=True):
                for s, cell in zip(surfaces, line["cells"], strict=True):
                    row = next(x for x in r.rows if x.speed == v and x.surface == s)
                    assert cell["daf"] == f"{row.effects[name].daf:.3f}"
                    assert cell["lift_off"] == row.lift_off
    assert ctx["tables"][0]["label"] == "shear at support 1 = reaction at support 1"
    html = render_html(build_report_context(r, date="2024-05-31"))
    assert html.count('class="effect-table"') == 2
    assert 'data-effect="shear:support-2, reaction:support-2"' in html
    assert "Load effects at the supports" in html and 'data-effect="deflection:span-1"' not in html


def test_only_equal_effect_tables_are_merged():
    from vbicheck.report.bridge_context import _merge_equal

    def table(name, daf):
        return {"name": name, "label": name, "static": "1 kN", "max_valid": daf,
                "rows": [{"speed": "10 m/s", "cells": [{"daf": daf, "lift_off": False}]}]}

    out = _merge_equal([table("a", "1.100"), table("b", "1.101"), table("c", "1.100")])
    assert [t["names"] for t in out] == [["a", "c"], ["b"]]
    assert out[0]["label"] == "a = c" and out[0]["name"] == "a, c"


def test_continuous_crossing_figures_run_along_the_bridge_in_metres(continuous_result):
    """On a continuous bridge the crossing figures are drawn against the position along the
    whole bridge [m] (not x / L of one span), with every support marked, and their captions
    and the maxima table say so."""
    import re

    from vbicheck.report import _provisions, build_report_context
    from vbicheck.report.figures import report_figures
    from vbicheck.report.render import render_html

    r = continuous_result
    _, curves = _provisions(r)
    figs = {f.key: f.svg for f in report_figures(r, curves)}
    n_supports = len(r.case.bridge.spans) + 1
    for key, label in (("deterministic_deflection", "front-axle position along the bridge x [m]"),
                       ("rms_deflection", "x [m]"), ("axle_forces", "axle position x [m]")):
        texts = re.findall(r">([^<>]+)</text>", figs[key])
        assert label in texts, key
        assert "x / L [-]" not in texts and "axle position / L [-]" not in texts
        for k in range(1, n_supports + 1):
            assert f"S{k}" in texts, (key, k)
    ticks = [float(t) for t in re.findall(r">(-?[\d.]+)</text>", figs["deterministic_deflection"])]
    assert max(ticks) >= 80.0  # the axis runs over the whole 85 m, not 0..1 of one span
    html = render_html(build_report_context(r, date="2024-05-31"))
    assert "along the bridge (25 + 35 + 25 m, 85 m long; dotted lines S1–S4" in html
    assert "<th class=\"num\">at x [m]</th>" in html and "at x/L" not in html


def test_simply_supported_crossing_figures_keep_x_over_l(example2_result):
    import re

    from vbicheck.report import _provisions
    from vbicheck.report.figures import report_figures

    _, curves = _provisions(example2_result)
    figs = {f.key: f.svg for f in report_figures(example2_result, curves)}
    assert "front-axle position x / L [-]" in figs["deterministic_deflection"]
    assert "x / L [-]" in figs["rms_deflection"]
    assert "axle position / L [-]" in figs["axle_forces"]
    assert not re.search(r">S1</text>", figs["deterministic_deflection"])


def test_axle_force_panels_fit_four_rows():
    """Two columns up to eight axles (as before), more beyond: a convoy of nine axles ran a
    fifth row over the page footer (an exploratory tester's report)."""
    from vbicheck.report.figures_crossing import axle_grid

    assert [axle_grid(n) for n in (1, 2, 3, 5, 8)] == [(1, 1), (1, 2), (2, 2), (3, 2), (4, 2)]
    for n in range(1, 41):
        rows, cols = axle_grid(n)
        assert rows <= 4 and rows * cols >= n and (rows - 1) * cols < n, n
    assert axle_grid(9) == (3, 3)


def test_the_allowance_figure_marks_the_allowance_the_checks_use(continuous_result):
    """On a continuous bridge a provision's allowance for the compared effect can differ from
    its curve's value at f1 (JTG D60 takes f2 for a hogging moment, AASHTO Standard a
    length per effect: an exploratory tester read 1.29 and 1.21 off the figure where the
    checks used 1.389 and 1.224). A bar of the provision's colour marks the allowance used
    wherever it differs; the hogging moment over support 2 has two such bars."""
    import numpy as np
    from matplotlib.lines import Line2D

    from vbicheck.report import _provisions
    from vbicheck.report import figures_checks as fc

    r = continuous_result
    curves = _provisions(r)[1]
    f1 = r.bridge_frequencies[0]
    for effect in ("moment:span-2", "moment:support-2"):
        used = {c.code: c.allowance for c in r.checks if c.effect == effect}
        expected = sorted(
            used[c.code] for c in curves if c.code in used
            and not abs(used[c.code] - float(np.interp(f1, c.frequencies, c.values))) <= 1e-6)
        original = fc.compared_effect
        fc.compared_effect = lambda _r, e=effect: e
        try:
            fig = fc.fig_code_allowances(r, curves)
        finally:
            fc.compared_effect = original
        bars = sorted(float(ln.get_ydata()[0]) for ln in fig.axes[0].get_lines()
                      if ln.get_marker() == "_")
        assert bars == pytest.approx(expected, abs=1e-12), effect
        named = "allowance used" in [t.get_text() for t in fig.legends[0].get_texts()]
        assert named == bool(bars)
        # its legend entry shows the bars in their provisions' colours (it was one grey bar)
        drawn = [ln.get_color() for ln in fig.axes[0].get_lines() if ln.get_marker() == "_"]
        shown = [ln.get_color() for ln in fig.legends[0].findobj(Line2D)
                 if ln.get_marker() == "_"]
        assert shown == drawn and len(set(drawn)) == len(drawn)
        if effect == "moment:support-2":
            assert len(bars) == 2  # JTG D60 (f2) and AASHTO Standard (mean of the spans)


def test_a_provision_has_one_colour_in_every_figure():
    """Figure 4 draws the allowances of the provisions that give one for the compared
    effect, Figure 6 every provision's curve over f1: coloured each by its own order, a
    local-effect provision (a curve, no allowance for the span's effect) shifted every
    colour after it in one figure only (a reviewer's finding). One colour per provision,
    by its place among the case's codes, in both (read off the curves' labels at the right
    edge, which take the curve's colour)."""
    import dataclasses
    from pathlib import Path

    from matplotlib.colors import to_hex

    from vbicheck.case import load_case
    from vbicheck.report import _provisions
    from vbicheck.report import figures_checks as fc
    from vbicheck.workflow import run_case

    case = load_case(Path(__file__).resolve().parents[1] / "examples"
                     / "example-2-defaults.toml")
    case = dataclasses.replace(case, speeds=(15.0, 25.0), check=dataclasses.replace(
        case.check, codes=("aashto-lrfd", "as5100.2", "sia160")))
    r = run_case(case)
    _, curves = _provisions(r)
    assert [c.code for c in curves] == ["aashto-lrfd", "as5100.2", "sia160"]
    names = {c.code: c.label for c in curves}

    def colours(fig) -> dict[str, str]:
        by_name = {}  # Figure 4's labels end in the allowance, Figure 6's do not
        for t in fig.axes[0].texts:
            text = t.get_text()
            by_name[text if text in names.values() else text.rsplit(" ", 1)[0]] = to_hex(
                t.get_color())
        return {code: by_name[n] for code, n in names.items() if n in by_name}

    six = colours(fc.fig_code_allowances(r, curves))
    four = colours(fc.fig_daf_speed(r, names))
    assert set(six) == set(names) and set(four) == {"aashto-lrfd", "sia160"}
    assert four == {code: six[code] for code in four}
    assert len(set(six.values())) == 3


def test_the_allowance_figure_marks_each_classs_largest_valid_daf_beside_a_lift_off(
        example2_result):
    """Figure 5 marked per class only its largest DAF over the speeds; where that came from
    a lift-off row, the valid row of the class (which may govern a provision) was not drawn
    (a tester's finding on the three-span bridge: 'poor 2.26 (lift-off)' and not 1.617)."""
    import dataclasses

    from vbicheck.report import _provisions
    from vbicheck.report import figures_checks as fc

    r = example2_result  # 'poor' lifts off at every speed, 'average' at none
    effect = fc.compared_effect(r)
    # 'average' lifting off at 35 m/s only: its 15 and 25 m/s rows stay valid
    rows = tuple(dataclasses.replace(x, lift_off=True) if (x.surface, x.speed) == (
        "average", 35.0) else x for x in r.rows)
    lifted = dataclasses.replace(r, rows=rows)
    dafs = {(x.surface, x.speed): fc.effect_daf(x, effect) for x in rows}
    assert fc.class_tops(lifted, "average", effect) == [
        (max(dafs["average", 15.0], dafs["average", 25.0]), False), (dafs["average", 35.0], True)]
    assert fc.class_tops(lifted, "poor", effect) == [(max(
        dafs["poor", v] for v in (15.0, 25.0, 35.0)), True)]
    assert fc.class_tops(lifted, "good", effect) == [(max(
        dafs["good", v] for v in (15.0, 25.0, 35.0)), False)]
    texts = [t.get_text() for t in
             fc.fig_code_allowances(lifted, _provisions(lifted)[1]).legends[0].get_texts()]
    assert [t for t in texts if t.startswith("average")] == [
        f"average {max(dafs['average', 15.0], dafs['average', 25.0]):.2f}",
        f"average {dafs['average', 35.0]:.2f} (lift-off)"]


def test_the_allowance_figure_draws_the_classes_side_by_side_about_f1(example2_result):
    """Two classes with close DAFs hid one marker under the other at f1 (poor 1.62 under
    average 1.64 on the three-span bridge): each class a little apart, centred on f1."""
    import numpy as np

    from vbicheck.report import _provisions
    from vbicheck.report import figures_checks as fc

    r = example2_result
    curves = _provisions(r)[1]
    fig = fc.fig_code_allowances(r, curves)
    marks = [ln for ln in fig.axes[0].get_lines() if ln.get_marker() in fc.MARKERS]
    xs = sorted({float(ln.get_xdata()[0]) for ln in marks})
    classes = list(dict.fromkeys(x.surface for x in r.rows))
    assert len(xs) == len(classes)  # one position per class (a lift-off mark beside its own)
    assert np.mean(xs) == pytest.approx(r.bridge_frequencies[0], abs=1e-9)
    # evenly MARK_DODGE of the frequency axis apart
    step = fc.MARK_DODGE * float(np.ptp(curves[0].frequencies))
    np.testing.assert_allclose(np.diff(xs), step, rtol=1e-9)
