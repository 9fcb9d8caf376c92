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


# --- the report's HTML structure -------------------------------------------------------

import subprocess  # noqa: E402
import sys  # noqa: E402
from html.parser import HTMLParser  # noqa: E402

VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source",
        "track", "wbr"}


class Node:
    def __init__(self, tag: str, attrs: dict[str, str], parent: Node | None) -> None:
        self.tag, self.attrs, self.parent = tag, attrs, parent
        self.children: list[Node] = []
        self.content: list[str | Node] = []  # text and child nodes, in document order

    @property
    def classes(self) -> set[str]:
        return set(self.attrs.get("class", "").split())

    def text(self) -> str:
        return " ".join("".join(c if isinstance(c, str) else f" {c.text()} "
                                for c in self.content).split())

    def iter(self, tag: str | None = None, cls: str | None = None):
        for c in self.children:
            if (tag is None or c.tag == tag) and (cls is None or cls in c.classes):
                yield c
            yield from c.iter(tag, cls)


class _Tree(HTMLParser):
    """A small DOM built with the standard library (no WeasyPrint needed)."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.root = self.cur = Node("#root", {}, None)

    def handle_starttag(self, tag, attrs):
        node = Node(tag, {k: v or "" for k, v in attrs}, self.cur)
        self.cur.children.append(node)
        self.cur.content.append(node)
        if tag not in VOID:
            self.cur = node

    def handle_startendtag(self, tag, attrs):
        node = Node(tag, {k: v or "" for k, v in attrs}, self.cur)
        self.cur.children.append(node)
        self.cur.content.append(node)

    def handle_endtag(self, tag):
        node = self.cur
        while node is not None and node.tag != tag:
            node = node.parent
        if node is not None and node.parent is not None:
            self.cur = node.parent

    def handle_data(self, data):
        self.cur.content.append(data)


def parse(html: str) -> Node:
    tree = _Tree()
    tree.feed(html)
    tree.close()
    return tree.root


@pytest.fixture(scope="module")
def report_html(example2_result) -> str:
    from vbicheck.report import build_report_context
    from vbicheck.report.render import render_html

    return render_html(build_report_context(example2_result, date="2024-05-31"))


@pytest.fixture(scope="module")
def dom(report_html) -> Node:
    return parse(report_html)


def test_sections_in_order(dom):
    ids = [s.attrs.get("id") for s in dom.iter("section")]
    assert ids == ["summary", "inputs", "results", "figures", "checks", "method", "audit"]
    assert [h.text().split(".")[0] for h in dom.iter("h2")] == ["1", "2", "3", "4", "5", "6",
                                                                "7"]


def test_every_check_has_its_cell_with_margin_verdict_and_cited_allowance(dom, example2_result):
    cells = list(dom.iter("td", "check-cell"))
    assert len(cells) == len(example2_result.checks)
    by_row = {}
    for row in dom.iter("tr", "matrix-row"):
        tds = list(row.iter("td"))
        key = (float(tds[0].text()), tds[1].text().split()[0])
        by_row[key] = (row, tds)
    assert len(by_row) == len(example2_result.rows)
    heads = {th.attrs["data-code"]: th.text() for th in dom.iter("th", "k-code")}
    for ch in example2_result.checks:
        row, tds = by_row[(ch.speed, ch.surface)]
        assert tds[3].text() == f"{ch.daf:.3f}"  # the DAF compared
        cell = next(c for c in row.iter("td", "check-cell") if c.attrs["data-code"] == ch.code)
        assert cell.attrs["data-allowance"] == f"{ch.allowance:.3f}"
        assert cell.text() == f"{ch.margin:+.3f} {ch.verdict}"
        assert f"allowance {ch.allowance:.3f}" in heads[ch.code]
        lifted = example2_result.row(ch.speed, ch.surface).lift_off
        assert ("excluded" in row.attrs["class"].split()) is lifted
    # code, edition, clause and table head each provision's entry; the full title and the
    # provenance follow in their own column
    entries = {tr.attrs["data-code"]: tr for tr in dom.iter("tr", "check-head")}
    assert list(entries) == list(example2_result.case.check.codes)
    first = next(entries["aashto-lrfd"].iter("span", "code-cite")).text()
    assert first == "AASHTO LRFD 9th ed. (2020), Art. 3.6.2.1, Table 3.6.2.1-1"
    titles = [t.text() for t in dom.iter("span", "citation")]
    for ch in example2_result.checks:
        assert ch.citation in titles
    from vbicheck.provisions import get_provision, needs_verification

    for code, tr in entries.items():  # flagged exactly when the value is not confirmed
        flagged = "verify against the code text before signing" in next(
            tr.iter("td", "src")).text()
        assert flagged is needs_verification(get_provision(code).status), code


def test_every_figure_has_a_caption_and_inline_svg(dom):
    figures = list(dom.iter("figure"))
    assert [f.attrs["id"] for f in figures] == [
        "fig-deterministic-deflection", "fig-rms-deflection", "fig-axle-forces",
        "fig-daf-speed", "fig-code-allowances"]
    for n, f in enumerate(figures, start=1):
        caption = next(f.iter("figcaption"))
        assert caption.text().startswith(f"Figure {n}.") and len(caption.text()) > 60
        assert next(f.iter("svg"), None) is not None


def test_results_table_has_one_row_per_speed_and_surface(dom, example2_result):
    rows = list(dom.iter("tr", "result-row"))
    assert len(rows) == len(example2_result.rows)
    for row, r in zip(rows, example2_result.rows, strict=True):
        cells = [td.text() for td in row.iter("td")]
        assert cells[0] == f"{r.speed:g}" and cells[1] == r.surface
        assert f"{r.daf:.3f}" in cells and f"{r.daf_moment:.3f}" in cells
        assert all(f"{d:.3f}" in cells for d in r.dlc)
        assert ("LIFT-OFF" in cells) is r.lift_off
    lift = [r for r in example2_result.rows if r.lift_off]
    assert len(list(dom.iter("tr", "lift-off"))) == len(lift)


def test_summary_gives_the_verdict_per_code(dom, example2_result):
    rows = list(dom.iter("tr", "code-row"))
    assert [r.attrs["data-code"] for r in rows] == list(example2_result.case.check.codes)
    for r in rows:
        assert "exceeded" in r.text() or "covered" in r.text()
        assert "mid-span deflection" in r.text()
    overall = next(dom.iter("div", "overall"))
    assert overall.text().startswith(f"verdict {example2_result.verdict.upper()}:")


def test_page_one_warns_of_superseded_editions_and_local_effect_provisions(dom):
    notes = {tr.attrs["data-code"]: tr.text() for tr in dom.iter("tr", "code-notes")}
    assert "AS 5100.2 (2004) is superseded by AS 5100.2 (2017)" in notes["as5100.2"]
    assert "SIA 160 (1989) is superseded by SIA 261" in notes["sia160"]
    assert "warning: as5100.2 is for local effects" in notes["as5100.2"]
    assert "not deflection" in notes["aashto-lrfd"]
    summary = next(s for s in dom.iter("section") if s.attrs.get("id") == "summary")
    assert next(summary.iter("tr", "code-notes"), None) is not None


def test_audit_trail_and_pdf_metadata(report_html, example2_result):
    assert example2_result.case.sha256 in report_html
    assert '<meta name="dcterms.created" content="2024-05-31">' in report_html
    from vbicheck import __version__

    assert f"vbicheck {__version__}" in report_html


def test_html_is_self_contained(report_html):
    assert "<link" not in report_html and "<script" not in report_html
    css = report_html.split("<style>")[1].split("</style>")[0]
    assert "url(" not in css.replace("no url()", "") and "@import" not in css.replace(
        "no @import", "")
    assert "http://" not in report_html.replace('xmlns="http://www.w3.org/2000/svg"', "") \
        .replace('xmlns:xlink="http://www.w3.org/1999/xlink"', "")


def test_missing_context_key_is_a_render_error_not_an_empty_cell():
    from vbicheck.errors import RenderError
    from vbicheck.report.render import render_html

    with pytest.raises(RenderError, match="undefined"):
        render_html({"title": "x"})


def test_html_report_without_weasyprint(tmp_path, examples_dir):
    """--html needs no WeasyPrint (nor Pango); --report says what is missing, one line."""
    script = f"""
import sys
sys.modules["weasyprint"] = None  # import weasyprint -> ImportError
from typer.testing import CliRunner
from vbicheck.cli import app
r = CliRunner().invoke(app, ["run", {str(examples_dir / "example-1-defaults.toml")!r},
                              "--html", {str(tmp_path / "a.html")!r}, "--date", "2024-01-01", "-q"])
print("HTML", r.exit_code)
r = CliRunner().invoke(app, ["run", {str(examples_dir / "example-1-defaults.toml")!r},
                              "--report", {str(tmp_path / "a.pdf")!r}, "-q"])
print("PDF", r.exit_code)
print("ERR", r.output.strip().splitlines()[-1])
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr
    lines = dict(line.split(" ", 1) for line in out.stdout.strip().splitlines())
    assert lines["HTML"] in ("0", "1")
    assert (tmp_path / "a.html").read_text(encoding="utf-8").startswith("<!DOCTYPE html>")
    assert lines["PDF"] == "2"
    assert lines["ERR"].startswith("error: PDF output needs WeasyPrint with Pango")
    assert "--html" in lines["ERR"]
    assert not (tmp_path / "a.pdf").exists()


def test_write_report_restores_the_garbage_collector(example2_result, tmp_path):
    import gc

    from vbicheck.report import write_report

    assert gc.isenabled()
    write_report(example2_result, html=tmp_path / "a.html", date="2024-05-31")
    assert gc.isenabled()
    gc.disable()
    try:
        write_report(example2_result, html=tmp_path / "b.html", date="2024-05-31")
        assert not gc.isenabled()
    finally:
        gc.enable()
    assert (tmp_path / "a.html").read_bytes() == (tmp_path / "b.html").read_bytes()


def test_report_svg_keeps_every_drawn_element_when_groups_are_flattened():
    import re

    import pandas as pd

    from vbicheck.report.figures import _flatten_groups

    frame = pd.DataFrame({"x": [1.0, 2.0, 3.0], "y": [1.0, 1.2, 1.1], "g": ["a", "a", "a"]})
    fig = sweep_figure(frame, "x", "y", "g", xlabel="x [m]", ylabel="y [-]")
    full = figure_svg(fig, inline=False)
    flat = figure_svg(fig, inline=True)
    for tag in ("path", "text", "use", "clipPath"):
        assert len(re.findall(rf"<{tag}\b", flat)) == len(re.findall(rf"<{tag}\b", full)), tag
    assert len(re.findall(r"<g\b", flat)) < len(re.findall(r"<g\b", full)) / 3
    assert flat.count("<g") == flat.count("</g>")
    # a group with a transform or clip path stays, with its closing tag; an empty one goes
    text = '<g id="a"><g transform="x"><g id="e"/><g><path/></g></g><g id="f" /></g>'
    assert _flatten_groups(text) == '<g transform="x"><path/></g>'


def test_every_report_figure_is_well_formed_svg(example2_result):
    """Each figure parses as XML (a figure WeasyPrint cannot parse would be left out of the
    PDF with no more than a warning)."""
    import xml.etree.ElementTree as ET

    from vbicheck.report import _provisions
    from vbicheck.report.figures import report_figures

    _, curves = _provisions(example2_result)
    figures = report_figures(example2_result, curves)
    assert len(figures) == 5
    for f in figures:
        ET.fromstring(f.svg)


def test_lean_svg_keeps_every_element_and_moves_styles_to_attributes(example2_result):
    """The report figures carry presentation attributes instead of ``style`` (the same
    drawing, read faster by WeasyPrint): every declaration of the full SVG is still there
    as an attribute, and the ``*`` line-join/cap rule became attributes of the root."""
    import re

    from vbicheck.report import _provisions
    from vbicheck.report import figures as F

    _, curves = _provisions(example2_result)
    captured = []
    real = F.figure_svg

    def keep(fig, **kw):
        captured.append(fig)
        return real(fig, **kw)

    F.figure_svg = keep
    try:
        figures = F.report_figures(example2_result, curves)
    finally:
        F.figure_svg = real
    for fig, lean in zip(captured, figures, strict=True):
        full = real(fig, inline=False)
        svg = lean.svg
        assert "style=" not in svg and "<style" not in svg
        assert svg.startswith('<svg stroke-linejoin="round" stroke-linecap="butt" ')
        for tag in ("path", "text", "use", "clipPath"):
            assert len(re.findall(rf"<{tag}\b", svg)) == len(re.findall(rf"<{tag}\b", full)), tag
        for style in re.findall(r'style="([^"]*)"', full):
            for name, value in re.findall(r"([\w-]+): ([^;]+)", style):
                assert f'{name}="{value.strip()}"' in svg, name
        assert re.findall(r">([^<>]+)</text>", svg) == re.findall(r">([^<>]+)</text>", full)


def test_lean_svg_leaves_what_it_cannot_convert_unchanged():
    from vbicheck.report.figures import _presentation_attributes

    star = '<style type="text/css">*{stroke-linejoin: round; stroke-linecap: butt}</style>'
    ok = (f'<svg width="1"><defs>{star}</defs>'
          '<path d="M 0 0" style="fill: none; stroke: #000"/></svg>')
    assert _presentation_attributes(ok) == (
        '<svg stroke-linejoin="round" stroke-linecap="butt" width="1"><defs></defs>'
        '<path d="M 0 0" fill="none" stroke="#000"/></svg>')
    for bad in (
            ok.replace("fill: none", "font: 8px serif"),  # not a presentation attribute
            ok.replace('d="M 0 0"', 'd="M 0 0" fill="red"'),  # given twice
            ok.replace("<path", '<g style="stroke-linecap: square"></g><path'),  # inherited
            ok.replace(star, "")):  # no star rule: nothing to move to the root
        assert _presentation_attributes(bad) == bad


def test_template_bytecode_cache_reuses_checks_and_never_fails(tmp_path, monkeypatch):
    """The compiled templates are kept between processes; a damaged or unwritable cache is
    not used (the report is the same), and ``VBICHECK_TEMPLATE_CACHE=0`` switches it off."""
    import jinja2

    from vbicheck.report import render
    from vbicheck.resources import templates_dir

    def env(cache):
        e = jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates_dir())),
                               bytecode_cache=cache, autoescape=True,
                               undefined=jinja2.StrictUndefined)
        e.filters.update(render.FILTERS)
        return e

    cache = render._QuietBytecodeCache(str(tmp_path))
    env(cache).get_template("macros.html.j2")
    files = list(tmp_path.iterdir())
    assert len(files) == 1 and files[0].stat().st_size > 0
    fresh = env(render._QuietBytecodeCache(str(tmp_path))).get_template("macros.html.j2")
    assert fresh.module.verdict("covered", "covered") == env(None).get_template(
        "macros.html.j2").module.verdict("covered", "covered")
    files[0].write_bytes(b"not a cache")
    env(render._QuietBytecodeCache(str(tmp_path))).get_template("macros.html.j2")
    env(render._QuietBytecodeCache(str(tmp_path / "missing"))).get_template("macros.html.j2")
    monkeypatch.setenv(render.CACHE_SWITCH, "0")
    assert render._bytecode_cache() is None
    monkeypatch.delenv(render.CACHE_SWITCH)
    assert isinstance(render._bytecode_cache(), jinja2.BytecodeCache)


def test_the_bytecode_cache_is_keyed_by_the_compile_options(monkeypatch):
    # Jinja keys its cache by a template's name and source only: a template compiled
    # without `finalize` (the control-character filter) was reused after it was added
    from vbicheck.report import render

    tag = render._options_tag()
    assert render._bytecode_cache().pattern == f"__vbicheck_{tag}_%s.cache"
    options = render._options()
    monkeypatch.setattr(render, "_options", lambda: {**options, "finalize": None})
    assert render._options_tag() != tag


def test_a_unit_with_a_slash_stays_on_one_line_in_a_caption():
    # a line may break after a slash: Figure 3's caption broke "22.22 m/" from "s)" (a
    # tester's finding); the text is escaped first, so markup in it stays text
    from vbicheck.report.render import units_nowrap

    out = str(units_nowrap("at <b>22.22 m/s</b>, band 0.06-18 rad/m, force / static"))
    assert out == ('at &lt;b&gt;<span class="nowrap">22.22 m/s</span>&lt;/b&gt;, band '
                   '0.06-<span class="nowrap">18 rad/m</span>, force / static')


def test_key_breaks_escapes_and_marks_every_break():
    # the input tables' case-file keys: a break after each dot and within a long part
    from vbicheck.report.render import KEY_CHUNK, key_breaks

    assert str(key_breaks("bridge.span")) == "bridge.<wbr>span"
    assert str(key_breaks("a<b.c")) == "a&lt;b.<wbr>c"
    assert str(key_breaks("y" * (2 * KEY_CHUNK + 1))).split("<wbr>") == [
        "y" * KEY_CHUNK, "y" * KEY_CHUNK, "y"]
    assert str(key_breaks("")) == ""
