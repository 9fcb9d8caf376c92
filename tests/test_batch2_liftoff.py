"""Rows with lift-off (a wheel leaves the surface: outside the linear model's validity) are
never presented as valid by ``sweep`` or ``review``: the sweep's table marks them as
``run`` does, its figures draw them hollow (legend says so), its JSON warnings list each
and the console prints one summary line; a review's governing DAF comes from valid rows.

The case: the smallest realistic case (tests/casetext.py) on 'good' and 'poor'; 'poor'
lifts off at 20 and 35 m/s (the contact force minus 1 sigma drops to about -20 and
-150 kN, far from the 0 N boundary, so the flag is no rounding accident), 'good' does not.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from casetext import sprung_mass_case
from typer.testing import CliRunner

from vbicheck.cli import app

runner = CliRunner()


@pytest.fixture(scope="module")
def case_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("lift")
    p = d / "lift.toml"
    p.write_text(sprung_mass_case(surface='classes = ["good", "poor"]', codes="[]")
                 .replace("speeds = [25.0]", "speeds = [20.0, 35.0]"))
    return p


@pytest.fixture(scope="module")
def swept(case_file):
    from vbicheck.batch import sweep
    from vbicheck.case import load_case

    return sweep(load_case(case_file), [20.0, 35.0], spans=[30.0, 40.0])


def test_the_sweep_table_marks_lift_off_rows_as_run_does(swept):
    from vbicheck.cli.batch import _sweep_table
    from vbicheck.cli.output import LIFT_OFF

    f = swept.frame
    assert f[f["surface"] == "poor"]["lift_off"].all()
    assert not f[f["surface"] == "good"]["lift_off"].any()
    lines = _sweep_table(swept).splitlines()
    assert lines[0].split()[-1] == "validity"
    assert all(line.endswith(f"{LIFT_OFF}: poor") for line in lines[2:]), lines


def test_the_json_lists_every_lift_off_row_and_the_console_summarises(swept, case_file,
                                                                        tmp_path):
    data = swept.to_json_dict()
    lifted = [w for w in data["warnings"] if "lift-off" in w]
    assert len(lifted) == 4  # 2 spans x 2 speeds on 'poor'
    assert lifted[0].startswith("span 30 m: lift-off: at 20 m/s on 'poor'")
    out = tmp_path / "sw.json"
    res = runner.invoke(app, ["sweep", str(case_file), "--speeds", "20,35", "--spans",
                              "30,40", "--json", str(out)])
    assert res.exit_code == 0, res.output
    warn = [ln for ln in res.stderr.splitlines() if ln.startswith("warning: lift-off")]
    assert warn == ["warning: lift-off (invalid) in 4 of 8 rows (on 'poor', at 20-35 m/s): a "
                    "wheel would leave the surface and the linear model no longer holds "
                    "there; marked in the table, hollow in the figures, each listed in the "
                    "JSON's warnings"]
    assert json.loads(out.read_text())["warnings"] == data["warnings"]
    assert f"wrote {out}" in res.stderr  # every file written is named


def test_a_sweep_without_lift_off_has_no_such_warning(case_file):
    from vbicheck.batch import sweep
    from vbicheck.case import load_case

    r = sweep(load_case(case_file), [20.0], spans=[40.0])
    good = r.frame["surface"] == "good"
    assert r.frame[good]["lift_off"].sum() == 0
    import dataclasses

    only_good = dataclasses.replace(r, frame=r.frame[good].reset_index(drop=True),
                                    lift_off_warnings=())
    assert only_good.lift_off_summary() is None


def test_sweep_figures_draw_lift_off_points_hollow_and_say_so(swept):
    from vbicheck.batch import sweep_figures
    from vbicheck.report.figures import LIFT_OFF_LEGEND

    figs = sweep_figures(swept)
    fig = figs["daf-by-surface"]
    ax = fig.axes[0]
    hollow = [ln for ln in ax.get_lines() if ln.get_markerfacecolor() == "white"]
    # 'poor' at both speeds, hollow; 'good' filled
    assert len(hollow) == 1 and list(hollow[0].get_xdata()) == [20.0, 35.0]
    poor = swept.frame[(swept.frame["surface"] == "poor") & (swept.frame["span"] == 40.0)]
    assert np.allclose(hollow[0].get_ydata(), poor.sort_values("speed")["daf"])
    texts = [t.get_text() for t in fig.legends[0].get_texts()]
    assert texts == ["good", "poor", LIFT_OFF_LEGEND]
    # the other figures, over the frequency ratio (surface 'good': no lift-off), have none
    assert LIFT_OFF_LEGEND not in [t.get_text() for t in
                                   figs["daf-by-frequency-ratio"].legends[0].get_texts()]



def test_a_review_without_provisions_never_governs_with_a_lift_off_row(case_file, tmp_path):
    from vbicheck.batch import review
    from vbicheck.batch.submissions import collect_submissions
    from vbicheck.cli.batch import _review_table

    result = review(collect_submissions([case_file]))
    o = result.outcomes[0]
    # 'poor' (lift-off) has the largest DAF; 'good' at 35 m/s (valid) governs
    assert o.governing is None and o.max_daf > 3.0
    assert o.max_valid_daf == pytest.approx(1.808, abs=5e-4) and o.max_valid_daf < o.max_daf
    assert o.to_dict()["governing_daf"] == o.max_valid_daf
    assert result.summary_rows()[0]["governing_daf"] == o.max_valid_daf
    assert f"{o.max_valid_daf:.3f}" in _review_table(result).splitlines()[2]
    # the JUnit file gives the same governing DAF beside the largest of every row
    from vbicheck.junit import junit_xml

    props = {p.get("name"): p.get("value")
             for p in ET.fromstring(junit_xml(result)).iter("property")}
    assert props["governing_daf"] == f"{o.max_valid_daf:.4f}"
    assert props["max_daf"] == f"{o.max_daf:.4f}"
    # only lift-off rows: no governing DAF at all
    only_poor = tmp_path / "poor.toml"
    only_poor.write_text(case_file.read_text().replace('["good", "poor"]', '["poor"]'))
    out = review(collect_submissions([only_poor]))
    o = out.outcomes[0]
    assert o.governing_daf is None and o.to_dict()["governing_daf"] is None
    assert out.summary_rows()[0]["governing_daf"] is None
    assert "none valid" in _review_table(out).splitlines()[2]
    res = runner.invoke(app, ["review", str(only_poor), "--summary", "-"])
    assert res.exit_code == 1, res.output
    assert res.stdout.splitlines()[1].split(",")[3] == ""  # governing_daf empty in the CSV
