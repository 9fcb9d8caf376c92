"""The report's HTML structure and the figures module (inline SVG, sweep plots)."""

from __future__ import annotations

import pandas as pd
import pytest

from vbicheck.errors import InputError
from vbicheck.report.figures import figure_svg, save_figure, sweep_figure


def _sweep_frame() -> pd.DataFrame:
    return pd.DataFrame({"speed": [35.0, 15.0, 25.0] * 2,
                         "surface": ["good"] * 3 + ["poor"] * 3,
                         "daf": [1.40, 1.10, 1.20, 2.50, 1.30, 1.80]})


def test_sweep_figure_one_line_per_group_sorted_by_x():
    fig = sweep_figure(_sweep_frame(), "speed", "daf", "surface", xlabel="speed [m/s]",
                       ylabel="DAF [-]", title="DAF against speed")
    ax = fig.axes[0]
    assert [line.get_label() for line in ax.get_lines()] == ["good", "poor"]
    assert list(ax.get_lines()[0].get_xdata()) == [15.0, 25.0, 35.0]
    assert list(ax.get_lines()[1].get_ydata()) == [1.30, 1.80, 2.50]
    assert ax.get_xlabel() == "speed [m/s]" and ax.get_title() == "DAF against speed"


def test_save_figure_svg_and_png_are_byte_reproducible(tmp_path):
    paths = []
    for name in ("a", "b"):
        fig = sweep_figure(_sweep_frame(), "speed", "daf", "surface", xlabel="v [m/s]",
                           ylabel="DAF [-]")
        paths.append((save_figure(fig, tmp_path / f"{name}.svg"),
                      save_figure(fig, tmp_path / f"{name}.png")))
    (sa, pa), (sb, pb) = paths
    assert sa.read_bytes() == sb.read_bytes()
    assert pa.read_bytes() == pb.read_bytes()
    assert pa.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = sa.read_text()
    assert text.startswith("<?xml") and "<dc:date>" not in text


def test_save_figure_rejects_unknown_suffix(tmp_path):
    fig = sweep_figure(_sweep_frame(), "speed", "daf", "surface", xlabel="x", ylabel="y")
    with pytest.raises(InputError, match="use a .svg or .png"):
        save_figure(fig, tmp_path / "plot.pdf")


def test_sweep_figure_names_a_missing_column():
    with pytest.raises(InputError, match="no column 'span'"):
        sweep_figure(_sweep_frame(), "span", "daf", "surface", xlabel="x", ylabel="y")


def test_inline_svg_has_no_prologue_and_prefixed_ids():
    fig = sweep_figure(_sweep_frame(), "speed", "daf", "surface", xlabel="x", ylabel="y")
    svg = figure_svg(fig, prefix="f9-")
    assert svg.startswith("<svg") and "<!DOCTYPE" not in svg and "<metadata>" not in svg
    import re

    ids = re.findall(r'\bid="([^"]+)"', svg)
    assert ids and all(i.startswith("f9-") for i in ids)
    refs = re.findall(r'(?:href="|url\()#([^")]+)', svg)
    assert refs and all(r.startswith("f9-") for r in refs)
