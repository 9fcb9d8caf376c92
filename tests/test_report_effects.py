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


def test_simply_supported_report_has_no_effect_section(example2_result):
    assert not has_effect_section(example2_result)
    assert effect_context(example2_result)["show"] is False
    keys = figure_keys(example2_result, has_curves=True)
    assert keys == ["deterministic_deflection", "rms_deflection", "axle_forces", "daf_speed",
                    "code_allowances"]
