"""``vbicheck sweep``: the paper's Section 5 parametric study.

Fig. 11 (DAF against speed per surface class, Example 2, paper settings): DAF rises with
speed and with the surface class. Section 5.2: the span sets the bridge frequency
(3.18 / 5.66 / 12.72 Hz for 40 / 30 / 20 m) against the vehicle's 3.18 Hz body bounce.
Section 5.3: axle spacings 2 / 4 / 6 m with the pitch inertia 144e3 / 576e3 / 1296e3 kg m^2
keep the vehicle frequencies.
"""

from __future__ import annotations

import dataclasses
import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from vbicheck.batch import (
    MAX_GRID_POINTS,
    body_bounce_frequency,
    sweep,
    sweep_grid,
    vehicle_with_axle_spacing,
)
from vbicheck.case import load_case
from vbicheck.cli import app
from vbicheck.cli.params import parse_grid
from vbicheck.core import bridge as bm
from vbicheck.core import vehicle as vm
from vbicheck.errors import InputError

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE2 = ROOT / "examples" / "paper-example-2.toml"
CLASSES = ["smooth", "very-good", "good", "average", "poor"]
#: paper Section 5.1, DAF at 35 m/s for the classes above
PAPER_DAF_35 = [1.02, 1.21, 1.40, 1.78, 2.56]
runner = CliRunner()


def test_fig11_trend_as_csv_and_figure(tmp_path):
    res = runner.invoke(app, ["sweep", str(EXAMPLE2), "--speeds", "15:35:10", "--csv",
                              str(tmp_path / "fig11.csv"), "--figures", str(tmp_path / "fig"),
                              "-q"])
    assert res.exit_code == 0, res.output
    frame = pd.read_csv(tmp_path / "fig11.csv")
    assert len(frame) == 3 * len(CLASSES)  # one row per grid point x surface
    for col in ("speed", "span", "axle_spacing", "f1", "surface", "daf", "daf_moment",
                "dlc_1", "dlc_2", "max_rms_deflection", "max_deterministic_deflection"):
        assert col in frame.columns
    daf = frame.pivot(index="speed", columns="surface", values="daf")[CLASSES]
    assert list(daf.index) == [15.0, 25.0, 35.0]
    # rising with speed on every rough surface ...
    for c in CLASSES[1:]:
        assert np.all(np.diff(daf[c].to_numpy()) > 0), (c, daf[c].tolist())
    # ... and with the surface class at every speed
    for v in daf.index:
        assert np.all(np.diff(daf.loc[v].to_numpy()) > 0), (v, daf.loc[v].tolist())
    # the paper's values at 35 m/s, within its printed accuracy (method notes: 3 % or 0.02)
    for got, want in zip(daf.loc[35.0], PAPER_DAF_35, strict=True):
        assert abs(got - want) <= max(0.03 * want, 0.02), (got, want)
    # DLC rises with the class too (Fig. 12)
    dlc = frame.pivot(index="speed", columns="surface", values="dlc_1")[CLASSES]
    assert np.all(np.diff(dlc.loc[35.0].to_numpy()) > 0)
    figs = sorted(p.name for p in (tmp_path / "fig").iterdir())
    assert figs == ["daf-by-surface.svg", "dlc-by-surface.svg"]
    svg = ET.parse(tmp_path / "fig" / "daf-by-surface.svg").getroot()
    assert svg.tag.endswith("svg") and len(list(svg.iter("{http://www.w3.org/2000/svg}path"))) > 20
    assert "DAF good" in res.stdout  # the printed table
    # a simply supported sweep keeps its one span column (no number of spans)
    assert res.stdout.splitlines()[1].split()[:4] == ["span", "m", "S", "m"]


def test_spans_change_the_bridge_frequency_as_in_section_5_2():
    case = load_case(EXAMPLE2)
    assert body_bounce_frequency(case.vehicle) == pytest.approx(3.18, abs=0.01)
    points = sweep_grid(case, [35.0], spans=[40.0, 30.0, 20.0])
    f1 = [bm.natural_frequencies(p.case.bridge, 1)[0] / (2 * np.pi) for p in points]
    assert f1 == pytest.approx([3.18, 5.66, 12.72], rel=0.01)  # paper's values
    assert all(p.case.bridge.mass_per_length == 12000.0 for p in points)


def test_resonance_gives_the_largest_daf():
    """Section 5.2: good surface, 35 m/s: DAF 1.40 at L = 40 m (ratio 1.0), 1.22 at 20 m."""
    case = load_case(EXAMPLE2)
    result = sweep(case, [35.0], spans=[20.0, 40.0])
    good = result.frame[result.frame["surface"] == "good"].set_index("span")
    assert good.loc[40.0, "frequency_ratio"] == pytest.approx(1.0, abs=0.02)
    assert good.loc[20.0, "frequency_ratio"] == pytest.approx(0.25, abs=0.01)
    assert good.loc[40.0, "daf"] == pytest.approx(1.40, abs=0.042)
    assert good.loc[20.0, "daf"] == pytest.approx(1.22, abs=0.037)
    assert good.loc[40.0, "daf"] > good.loc[20.0, "daf"]


def test_axle_spacing_keeps_the_vehicle_frequencies_as_in_section_5_3():
    case = load_case(EXAMPLE2)
    f0 = vm.natural_frequencies(case.vehicle)
    for s, inertia in ((2.0, 144e3), (4.0, 576e3), (6.0, 1296e3)):
        v = vehicle_with_axle_spacing(case, s)
        assert v.axle_offsets == (0.0, s)
        assert v.parameters["pitch_inertia"] == pytest.approx(inertia)
        assert vm.natural_frequencies(v) == pytest.approx(f0, rel=1e-12)


def test_axle_spacing_figures_and_json(tmp_path):
    case_file = ROOT / "examples" / "example-2-defaults.toml"
    res = runner.invoke(app, ["sweep", str(case_file), "--speeds", "35", "--axle-spacings",
                              "2,4", "--spans", "30,40", "--figures", str(tmp_path), "--format",
                              "png", "--json", "-", "-q"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["spans"] == [30.0, 40.0] and data["axle_spacings"] == [2.0, 4.0]
    assert len(data["results"]) == 2 * 2 * 5
    rec = data["results"][0]
    assert rec["length_ratio"] == pytest.approx(rec["axle_spacing"] / rec["span"])
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        f"{q}-by-{g}.png" for q in ("daf", "dlc")
        for g in ("surface", "frequency-ratio", "axle-spacing"))
    assert (tmp_path / "daf-by-surface.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_axle_spacing_needs_a_half_car(tmp_path):
    quarter = ROOT / "examples" / "paper-example-1.toml"
    res = runner.invoke(app, ["sweep", str(quarter), "--speeds", "20", "--axle-spacings", "2,4"])
    assert res.exit_code == 2
    assert res.stderr.startswith("error: axle spacings: the case's vehicle is a quarter-car")
    assert len(res.stderr.splitlines()) == 1


@pytest.mark.parametrize("text, message", [
    ("15:35:0", "STEP 0 must be > 0"),
    ("35:15:5", "B 15 is below A 35"),
    ("1:100:0.001", "at most 200"),
    ("a:b:c", "must be numbers"),
    ("15:35", "give A:B:STEP"),
    ("10,x", "separated by commas"),
    ("-5,10", "must be > 0"),
    ("20,20", "given twice"),
    ("1e9", "<= 150"),
])
def test_grid_values_are_validated(text, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        parse_grid(text, unit="m/s", upper=150.0)
    res = runner.invoke(app, ["sweep", str(EXAMPLE2), "--speeds", text])
    assert res.exit_code == 2 and res.stdout == ""
    assert res.stderr.startswith("error: Invalid value for '--speeds': ")
    assert message in res.stderr and len(res.stderr.splitlines()) == 1


def test_range_includes_the_end_and_rounds_cleanly():
    assert parse_grid("15:35:5", unit="m/s") == (15, 20, 25, 30, 35)
    assert parse_grid("0.1:0.3:0.1", unit="m/s") == (0.1, 0.2, 0.3)
    assert parse_grid("10:21:5", unit="m/s") == (10, 15, 20)


def test_grid_size_and_absurd_spans_refused():
    case = load_case(EXAMPLE2)
    speeds = parse_grid("10:50:0.5", unit="m/s")
    with pytest.raises(InputError, match=f"at most {MAX_GRID_POINTS}"):
        sweep_grid(case, speeds, spans=list(range(10, 40)))
    with pytest.raises(InputError, match="fundamental frequency"):
        sweep_grid(case, [20.0], spans=[4000.0])  # f1 far below any bridge
    res = runner.invoke(app, ["sweep", str(EXAMPLE2), "--speeds", "1:150:0.001"])
    assert res.exit_code == 2 and res.stderr.startswith("error: Invalid value for '--speeds': ")
    assert "Traceback" not in res.output


def test_dask_sweep_matches_in_process():
    distributed = pytest.importorskip("distributed")
    case = load_case(ROOT / "examples" / "example-2-defaults.toml")
    local = sweep(case, [30.0], spans=[30.0, 40.0])
    with distributed.LocalCluster(processes=False, n_workers=1, threads_per_worker=2,
                                  dashboard_address=None) as cluster:
        remote = sweep(case, [30.0], spans=[30.0, 40.0], scheduler=cluster.scheduler_address)
    # bit for bit: the suite runs with one BLAS thread, as the command does (conftest.py;
    # with two, the in-process worker's threads summed some products in another order, the
    # last bit of 2 of 10 DAFs)
    pd.testing.assert_frame_equal(local.frame, remote.frame, check_exact=True)


# ---------------------------------------------------------------- continuous bridges
# Issue 10 item 6: a sweep scales every span of a continuous bridge together and varies
# the number of spans; the shipped example has sections at 12.5 m (span 1) and 42.5 m
# (span 2), which move with their span.

CONTINUOUS = ROOT / "examples" / "continuous" / "three-span-half-car.toml"


def _continuous_file(folder: Path, classes: str = '["good"]') -> Path:
    """The shipped three-span example with fewer surface classes (a faster sweep)."""
    text = CONTINUOUS.read_text(encoding="utf-8")
    lines = [f"classes = {classes}" if ln.startswith("classes =") else ln
             for ln in text.splitlines()]
    path = folder / "three-span.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_sections_keep_their_span_and_place_in_it():
    from vbicheck.batch.sweeping import moved_sections

    case = load_case(CONTINUOUS)
    b = case.bridge  # 25 + 35 + 25 m
    sections = (12.5, 42.5, 80.0)  # mid of span 1, mid of span 2, 0.8 of span 3
    # scaled 2x (longest 70 m): every position doubles, each in the same span
    assert moved_sections(b, b.with_span(70.0), sections) == pytest.approx((25.0, 85.0, 160.0),
                                                                           rel=1e-15)
    # two equal spans of 35 m: spans 1 and 2 keep their sections at the same place, span 3
    # does not exist
    two = moved_sections(b, b.with_span_count(2), sections)
    assert two[:2] == pytest.approx((17.5, 52.5), rel=1e-15) and two[2] is None
    # four spans of 35 m: 80 m lies at 0.8 of span 3 -> 70 + 0.8 * 35
    assert moved_sections(b, b.with_span_count(4), sections) == pytest.approx(
        (17.5, 52.5, 98.0), rel=1e-15)
    # the case's own bridge leaves them where they are
    assert moved_sections(b, b.with_span(35.0), sections) == pytest.approx(sections, rel=1e-15)
    # invariant: the same span and the same fraction of it, for any scale
    for scale in (0.3, 1.7):
        nb = b.with_span(35.0 * scale)
        moved = moved_sections(b, nb, sections)
        for x, y in zip(sections, moved, strict=True):
            k = int(b.span_of(x))
            assert int(nb.span_of(y)) == k
            assert (y - nb.supports[k]) / nb.spans[k] == pytest.approx(
                (x - b.supports[k]) / b.spans[k], rel=1e-12)


def test_the_shipped_continuous_example_sweeps_over_span_and_span_count():
    """It used to stop at "analysis.sections: 42.5 must lie on the bridge" (exit 2)."""
    case = load_case(CONTINUOUS)
    points = sweep_grid(case, [20.0], spans=[15.0], span_counts=[1, 2, 3])
    by_count = {p.n_spans: p for p in points}
    assert by_count[1].case.bridge.spans == (15.0,)
    assert by_count[1].case.settings.sections == pytest.approx((7.5,))  # 42.5 dropped
    assert by_count[1].sections[0] == pytest.approx(7.5) and by_count[1].sections[1] is None
    assert by_count[3].case.settings.sections == pytest.approx((7.5, 22.5))
    only_scaled = sweep_grid(case, [20.0], spans=[15.0])[0]
    assert only_scaled.case.bridge.spans == pytest.approx((75 / 7, 15.0, 75 / 7), rel=1e-15)
    assert only_scaled.case.settings.sections == pytest.approx((37.5 / 7, 127.5 / 7), rel=1e-15)
    many = [10.0 + 0.01 * i for i in range(MAX_GRID_POINTS // 3 + 1)]
    with pytest.raises(InputError, match=rf"3 span count\(s\) x 1 span\(s\) x 1 axle "
                                         rf"spacing\(s\) x {len(many)} speed\(s\)"):
        sweep_grid(case, many, span_counts=[1, 2, 3])


def test_the_case_span_of_a_span_sweep_reproduces_the_case_with_its_sections(tmp_path):
    """Invariant: the grid point at the case's own spans is the case (sections where the
    case put them, under their names); the scaled point has them moved, under the same
    names, with their positions in ``sections``."""
    from vbicheck.workflow import run_case

    case = load_case(_continuous_file(tmp_path))
    result = sweep(case, [25.0], spans=[30.0, 35.0])
    frame = result.frame.set_index("span")
    # a sweep point is one analysis, never refined: compare with the case's first run
    direct = run_case(dataclasses.replace(case, speeds=(25.0,)),
                      max_refinements=0).summary_frame().iloc[0]
    for col in ("daf", "daf moment:x=42.5", "daf deflection:x=12.5", "daf moment:support-2"):
        assert frame.loc[35.0, col] == pytest.approx(direct[col], rel=1e-12), col
    assert frame.loc[35.0, "spans"] == "25;35;25" and frame.loc[35.0, "sections"] == "12.5;42.5"
    assert frame.loc[30.0, "spans"] == "21.428571428571427;30;21.428571428571427"  # x 6/7
    assert [float(v) for v in frame.loc[30.0, "sections"].split(";")] == pytest.approx(
        [75 / 7, 255 / 7], rel=1e-15)
    assert np.isfinite(frame.loc[30.0, "daf moment:x=42.5"])
    assert not any(c.startswith("daf moment:x=") and c not in ("daf moment:x=12.5",
                                                              "daf moment:x=42.5")
                   for c in result.frame.columns)  # one column per section over the grid
    assert result.warnings == ()
    from vbicheck.batch import sweep_figures

    fig = sweep_figures(result)["daf-by-frequency-ratio"]
    assert fig.legends[0].get_title().get_text() == "frequency ratio (3 spans)"
    assert [ln.get_label().split(" (")[1].split(",")[0] for ln in fig.axes[0].get_lines()] == [
        "Lmax = 35 m", "Lmax = 30 m"]


@pytest.fixture(scope="module")
def count_sweep(tmp_path_factory):
    """The shipped example over 1 and 3 spans of 35 m, two speeds, the good surface."""
    case = load_case(_continuous_file(tmp_path_factory.mktemp("counts")))
    return sweep(case, [20.0, 30.0], span_counts=[1, 3])


def test_span_count_is_a_dimension_of_the_table_rows_and_json(count_sweep):
    from vbicheck.cli.batch import _sweep_size, _sweep_table

    r, f = count_sweep, count_sweep.frame
    assert r.span_counts == (1, 3) and r.continuous
    assert list(f["n_spans"]) == [1, 1, 3, 3] and list(f["speed"]) == [20, 30] * 2
    assert list(f["spans"]) == ["35"] * 2 + ["35;35;35"] * 2
    # sections: 12.5 m is mid-span 1 (kept at 17.5 m), 42.5 m is mid-span 2 (52.5 m, none
    # on one span)
    assert list(f["sections"]) == ["17.5;-"] * 2 + ["17.5;52.5"] * 2
    assert f["daf moment:x=42.5"].isna().tolist() == [True] * 2 + [False] * 2
    assert f["daf moment:support-3"].isna().tolist() == [True] * 2 + [False] * 2
    # the printed table: one row per (number of spans, speed), with its own DAF
    lines = _sweep_table(r).splitlines()
    assert lines[0].split() == ["spans", "span", "lengths", "m", "S", "m", "f1", "Hz", "speed",
                                "m/s", "DAF", "good", "validity"]
    rows = [ln.split() for ln in lines[2:]]
    assert len(rows) == 4
    for row, (_, rec) in zip(rows, f.iterrows(), strict=True):
        assert row[-1] == "valid" and not rec["lift_off"]
        row = row[:-1]
        assert int(row[0]) == rec["n_spans"] and float(row[-2]) == rec["speed"]
        assert float(row[-1]) == pytest.approx(rec["daf"], abs=5e-4)  # printed to 3 decimals
        assert " ".join(row[1:-4]) == " + ".join(["35"] * rec["n_spans"])
    assert _sweep_size(r).startswith("4 rows (2 span count(s) x 1 span length(s) x ")
    assert r.warnings == ("analysis.sections: 42.5 m lies in span 2, which a bridge of 1 "
                          "span(s) does not have; its effects are left out there (empty in "
                          "the CSV and JSON rows)",)
    data = r.to_json_dict()
    assert data["span_counts"] == [1, 3] and data["spans"] == [35.0]
    assert data["case_spans"] == [25.0, 35.0, 25.0] and data["sections"] == [12.5, 42.5]
    assert data["warnings"] == list(r.warnings)
    assert [d["spans"] for d in data["results"][::2]] == [[35.0], [35.0] * 3]
    assert data["results"][0]["sections"] == [17.5, None]
    assert data["results"][2]["sections"] == [17.5, 52.5]


def test_span_count_figures_draw_one_line_per_number_of_spans(count_sweep):
    from vbicheck.batch import sweep_figures

    f = count_sweep.frame
    figs = sweep_figures(count_sweep)
    assert sorted(figs) == ["daf-by-span-count", "daf-by-surface", "dlc-by-span-count",
                            "dlc-by-surface"]
    # by surface: the case's number of spans (3) only, one point per speed (no zigzag)
    (line,) = figs["daf-by-surface"].axes[0].get_lines()
    assert list(line.get_xdata()) == [20.0, 30.0]
    assert list(line.get_ydata()) == list(f[f["n_spans"] == 3]["daf"])
    assert "35 + 35 + 35 m" in figs["daf-by-surface"].axes[0].get_title()
    # by span count: a line per number of spans, against speed
    lines = figs["daf-by-span-count"].axes[0].get_lines()
    assert [ln.get_label() for ln in lines] == [f"{n} × 35 m (f1 = 4.18 Hz)" for n in (1, 3)]
    for n, ln in zip((1, 3), lines, strict=True):
        assert list(ln.get_xdata()) == [20.0, 30.0]
        assert list(ln.get_ydata()) == list(f[f["n_spans"] == n]["daf"])
    dlc = figs["dlc-by-span-count"].axes[0].get_lines()
    assert list(dlc[1].get_ydata()) == list(f[f["n_spans"] == 3]["dlc_1"])


def test_cli_span_counts_at_one_speed_put_the_count_on_the_x_axis(tmp_path):
    case_file = _continuous_file(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    res = runner.invoke(app, ["sweep", str(case_file), "--speeds", "25", "--span-counts", "1,2",
                              "--csv", str(out / "s.csv"), "--json", str(out / "s.json"),
                              "--figures", str(out / "fig")])
    assert res.exit_code == 0, res.output
    table = res.stdout.splitlines()
    assert table[1].split()[:3] == ["spans", "span", "lengths"]
    assert [ln.split()[0] for ln in table[3:5]] == ["1", "2"]
    assert table[5:] == ["DAF: deflection:span-1; the CSV and JSON have every effect's."]
    err = res.stderr.splitlines()
    assert err[0].startswith("warning: analysis.sections: 42.5 m lies in span 2, which a "
                             "bridge of 1 span(s)")
    assert err[1].startswith("2 rows (2 span count(s) x 1 span length(s) x 1 axle spacing(s) "
                             "x 1 speed(s) x 1 surface(s))")
    csv = pd.read_csv(out / "s.csv")
    assert list(csv.columns[:5]) == ["speed", "span", "spans", "n_spans", "sections"]
    assert list(csv["spans"]) == ["35", "35;35"] and list(csv["n_spans"]) == [1, 2]
    data = json.loads((out / "s.json").read_text(encoding="utf-8"))
    assert data["span_counts"] == [1, 2] and data["results"][0]["daf moment:x=42.5"] is None
    assert data["results"][1]["sections"] == [17.5, 52.5]
    svg = (out / "fig" / "daf-by-span-count.svg").read_text(encoding="utf-8")
    assert "number of spans [-]" in svg and "against the number of spans of 35 m" in svg


def test_sweep_help_says_how_spans_and_sections_are_scaled():
    res = runner.invoke(app, ["sweep", "--help"])
    text = " ".join(res.stdout.split())
    assert "its longest span takes the value and every other span keeps its proportion" in text
    assert "sections move with their span" in text
    assert "a section in a span a count does not have is left out there, with a warning" in text
