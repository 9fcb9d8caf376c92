"""``vbicheck sweep``: the paper's Section 5 parametric study.

Fig. 11 (DAF against speed per surface class, Example 2, paper settings): DAF rises with
speed and with the surface class. Section 5.2: the span sets the bridge frequency
(3.18 / 5.66 / 12.72 Hz for 40 / 30 / 20 m) against the vehicle's 3.18 Hz body bounce.
Section 5.3: axle spacings 2 / 4 / 6 m with the pitch inertia 144e3 / 576e3 / 1296e3 kg m^2
keep the vehicle frequencies.
"""

from __future__ import annotations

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
    pd.testing.assert_frame_equal(local.frame, remote.frame, check_exact=True)
