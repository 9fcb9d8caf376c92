"""A hostile case file cannot inject markup into a report or pull a file into the PDF."""

from __future__ import annotations

import io

import pytest

from vbicheck.case import parse_case
from vbicheck.report.render import RestrictedFetcher

HOSTILE_TITLE = ('<script>alert("x")</script><img src="file:///etc/passwd">'
                 '<link rel="stylesheet" href="http://127.0.0.1:9/x.css">'
                 '<style>@import url(file:///etc/shadow);</style>{{ 7*7 }}')

CASE = f"""
title = '''{HOSTILE_TITLE}'''

[bridge]
span = 30.0
mass_per_length = 12000.0
flexural_rigidity = 1.275e11

[vehicle]
model = "quarter-car"
body_mass = 36000.0
axle_mass = 4000.0
suspension_stiffness = 1.8e7
suspension_damping = 1.44e5
tyre_stiffness = 7.2e7
tyre_damping = 1.44e5

[surface]
classes = ["good"]

[analysis]
speeds = [20.0]
"""


@pytest.fixture(scope="module")
def hostile_result():
    from vbicheck.workflow import run_case

    case = parse_case(CASE, source="cases/<img src=x onerror=alert(1)>.toml")
    assert case.title == HOSTILE_TITLE
    return run_case(case)


@pytest.fixture(scope="module")
def hostile_html(hostile_result):
    from vbicheck.report import build_report_context
    from vbicheck.report.render import render_html

    return render_html(build_report_context(hostile_result, date="2024-05-31"))


def test_markup_in_the_title_is_escaped_text(hostile_html):
    assert "<script" not in hostile_html
    assert '<img src="file:' not in hostile_html and "<img src=file:" not in hostile_html
    assert "<link" not in hostile_html
    assert "&lt;style&gt;@import url(file:///etc/shadow);&lt;/style&gt;" in hostile_html
    assert "&lt;script&gt;alert(&#34;x&#34;)&lt;/script&gt;" in hostile_html
    assert "&lt;img src=&#34;file:///etc/passwd&#34;&gt;" in hostile_html
    # no template evaluation of case text either
    assert "{{ 7*7 }}" in hostile_html and ">49<" not in hostile_html
    # the only <style> element is vbicheck's own stylesheet
    assert hostile_html.count("<style>") == 1


def test_hostile_file_name_is_escaped(hostile_html):
    assert "&lt;img src=x onerror=alert(1)&gt;.toml" in hostile_html
    assert "<img src=x" not in hostile_html


def test_fetcher_refuses_everything_it_did_not_register():
    f = RestrictedFetcher()
    url = f.register("figure-1.svg", b"<svg/>", "image/svg+xml")
    assert url == "vbicheck-resource:figure-1.svg"
    for bad in ("file:///etc/passwd", "http://127.0.0.1:9/x.css", "https://example.org/a.png",
                "data:text/plain,hello", "vbicheck-resource:../../etc/passwd", "/etc/passwd",
                "ftp://x/y"):
        with pytest.raises(ValueError, match="load no external resource"):
            f(bad)
    resp = f(url)
    data = resp.read() if hasattr(resp, "read") else resp["string"]
    assert data == b"<svg/>"
    assert f.refused[0] == "file:///etc/passwd" and f.requested[-1] == url


def test_pdf_of_a_hostile_case_fetches_nothing(hostile_result, tmp_path, monkeypatch):
    pytest.importorskip("weasyprint", exc_type=ImportError)
    pypdf = pytest.importorskip("pypdf")
    from vbicheck.report import write_report

    asked: list[str] = []
    original = RestrictedFetcher.__call__

    def spy(self, url, *args, **kwargs):
        asked.append(url)
        return original(self, url, *args, **kwargs)

    monkeypatch.setattr(RestrictedFetcher, "__call__", spy)
    out = write_report(hostile_result, pdf=tmp_path / "h.pdf", date="2024-05-31")
    assert out.refused == ()
    assert asked and all(u.startswith("vbicheck-resource:figure-") for u in asked), asked
    assert not any(u.startswith(("file:", "http:", "https:", "data:")) for u in asked)
    text = " ".join(p.extract_text() for p in pypdf.PdfReader(io.BytesIO(
        (tmp_path / "h.pdf").read_bytes())).pages)
    assert "<script>" in text and "file:///etc/passwd" in text  # shown, as plain text
    assert "root:" not in text


def test_the_fetcher_is_what_stops_an_injected_reference(tmp_path):
    """Even markup that reached the renderer could not read a local file or the network."""
    pytest.importorskip("weasyprint", exc_type=ImportError)
    from vbicheck.report.render import render_pdf

    secret = tmp_path / "secret.txt"
    secret.write_text("TOP-SECRET-CONTENT", encoding="utf-8")
    html = (f'<html><head><link rel="stylesheet" href="http://127.0.0.1:9/x.css">'
            f'<style>@import url("{secret.as_uri()}"); body {{ background: '
            f'url("file:///etc/passwd") }}</style></head><body>'
            f'<img src="{secret.as_uri()}"><object data="file:///etc/passwd"></object>'
            f'<iframe src="{secret.as_uri()}"></iframe><p>x</p></body></html>')
    out = render_pdf(html, date="2024-05-31")
    assert secret.as_uri() in out.refused
    assert "http://127.0.0.1:9/x.css" in out.refused
    assert "file:///etc/passwd" in out.refused
    assert b"TOP-SECRET" not in out.data and b"root:" not in out.data


def test_a_figure_that_cannot_be_served_is_an_error_not_a_gap():
    pytest.importorskip("weasyprint", exc_type=ImportError)
    from vbicheck.errors import RenderError
    from vbicheck.report.render import render_pdf

    f = RestrictedFetcher()

    def broken() -> bytes:
        raise KeyError("figure")

    url = f.register("figure-1.svg", broken, "image/svg+xml")
    with pytest.raises(RenderError, match="figure-1.svg was not drawn"):
        render_pdf(f'<html><body><img src="{url}"></body></html>', fetcher=f,
                   date="2024-05-31")


def test_a_figure_that_cannot_be_parsed_is_an_error_not_a_gap():
    """A served SVG that WeasyPrint cannot parse (it only warns) stops the PDF."""
    pytest.importorskip("weasyprint", exc_type=ImportError)
    from vbicheck.errors import RenderError
    from vbicheck.report.render import render_pdf

    f = RestrictedFetcher()
    bad = b'<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"><g></svg>'
    url = f.register("figure-1.svg", bad, "image/svg+xml")
    with pytest.raises(RenderError, match="figure-1.svg was not drawn"):
        render_pdf(f'<html><body><img src="{url}"></body></html>', fetcher=f,
                   date="2024-05-31")


def test_escape_sequences_and_control_characters_of_case_text_are_not_in_the_html():
    # a title's ESC bytes (a terminal colour, an OSC title) were kept in the HTML report
    # while the console and the PDF dropped them (found by a user test)
    from vbicheck.report import build_report_context
    from vbicheck.report.render import render_html
    from vbicheck.workflow import run_case

    text = CASE.replace(f"title = '''{HOSTILE_TITLE}'''",
                        'title = "Bridge \\u001b[31mred\\u001b[0m \\u001b]0;owned\\u0007 7\\u0001"')
    case = parse_case(text, source="cases/esc.toml")
    assert "\x1b" in case.title
    html = render_html(build_report_context(run_case(case), date="2024-05-31"))
    assert "\x1b" not in html and "\x07" not in html and "\x01" not in html
    assert "<title>Design check – Bridge red  7</title>" in html and "owned" not in html
