"""PDF smoke tests: page count, the numbers in the text, byte-identical output for a fixed date.

Skipped cleanly where WeasyPrint (or Pango) cannot load.
"""

from __future__ import annotations

import io
import re

import pytest

try:
    import weasyprint  # noqa: F401
except (ImportError, OSError) as exc:  # pragma: no cover - depends on the machine
    pytest.skip(f"WeasyPrint cannot load: {exc}", allow_module_level=True)

pypdf = pytest.importorskip("pypdf")

pytestmark = pytest.mark.pdf


def _text(data: bytes) -> tuple[int, str]:
    reader = pypdf.PdfReader(io.BytesIO(data))
    text = "\n".join(page.extract_text() for page in reader.pages)
    return len(reader.pages), " ".join(text.split())


@pytest.fixture(scope="module")
def pdf(example2_result, tmp_path_factory):
    from vbicheck.report import write_report

    folder = tmp_path_factory.mktemp("pdf")
    out = write_report(example2_result, pdf=folder / "check.pdf", html=folder / "check.html",
                       date="2024-05-31")
    return out, (folder / "check.pdf").read_bytes()


def test_pdf_pages_and_running_header(pdf):
    out, data = pdf
    assert data.startswith(b"%PDF-")
    pages, text = _text(data)
    assert pages == out.pages
    assert 8 <= pages <= 14
    assert f"page 1 of {pages}" in text and f"page {pages} of {pages}" in text
    assert text.count("vbicheck design check") >= pages  # running header on every page


def test_pdf_text_holds_verdicts_and_dafs_of_the_json_results(pdf, example2_result):
    _, data = pdf
    _, text = _text(data)
    results = example2_result.to_json_dict()
    for row in results["results"]:
        assert f"{row['daf']:.3f}" in text
        assert f"{row['daf_moment']:.3f}" in text
        for d in row["dlc"]:
            assert f"{d:.3f}" in text
    for check in results["checks"]:
        assert check["verdict"] in text
    assert results["verdict"].upper() in text
    assert results["case_sha256"] in text
    for code in example2_result.case.check.codes:
        assert code in text
    for heading in ("1. Verdict per provision", "Document control", "Sign-off",
                    "2. Inputs and assumptions", "3. Results", "4. Figures",
                    "5. Checks against the code provisions", "6. Method", "7. Audit trail"):
        assert heading in text


def test_pdf_fetches_nothing_and_reports_no_warning_but_fonts(pdf):
    out, _ = pdf
    assert out.refused == ()
    assert all("font" in w.lower() or "ignored" in w.lower() for w in out.warnings), out.warnings


def test_pdf_metadata_carries_the_report_date(pdf):
    _, data = pdf
    info = pypdf.PdfReader(io.BytesIO(data)).metadata
    assert info.get("/CreationDate", "").startswith("D:20240531")
    assert "Design check" in info.get("/Title", "")


def test_pdf_is_byte_identical_for_a_fixed_date(example2_result, tmp_path, monkeypatch):
    from vbicheck.report import write_report

    write_report(example2_result, pdf=tmp_path / "a.pdf", date="2024-05-31")
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1717113600")  # 2024-05-31T00:00:00Z
    write_report(example2_result, pdf=tmp_path / "b.pdf")
    a, b = (tmp_path / "a.pdf").read_bytes(), (tmp_path / "b.pdf").read_bytes()
    assert a == b
    write_report(example2_result, pdf=tmp_path / "c.pdf", date="2024-06-01")
    c = (tmp_path / "c.pdf").read_bytes()
    assert c != a
    assert "2024-06-01" in _text(c)[1]


def test_cli_run_writes_the_pdf(examples_dir, tmp_path):
    from typer.testing import CliRunner

    from vbicheck.cli import app

    target = tmp_path / "check.pdf"
    r = CliRunner().invoke(app, ["run", str(examples_dir / "paper-example-2.toml"), "--report",
                                 str(target), "--date", "2024-05-31", "-q"])
    assert r.exit_code == 1, r.output  # Example 2 exceeds AASHTO's allowance (paper, Section 6)
    assert target.read_bytes().startswith(b"%PDF-")


def test_cli_bad_date_is_exit_2_one_line(examples_dir, tmp_path):
    from typer.testing import CliRunner

    from vbicheck.cli import app

    r = CliRunner().invoke(app, ["run", str(examples_dir / "example-1-defaults.toml"),
                                 "--report", str(tmp_path / "x.pdf"), "--date", "31.05.2024"])
    assert r.exit_code == 2
    last = r.output.strip().splitlines()[-1]
    assert re.match(r"error: --date: '31\.05\.2024' is not a date; use YYYY-MM-DD", last)
    assert "Traceback" not in r.output


def test_unwritable_target_is_one_line_error(example2_result, tmp_path):
    from vbicheck.errors import RenderError
    from vbicheck.report import write_report

    with pytest.raises(RenderError, match="does not exist") as exc:
        write_report(example2_result, pdf=tmp_path / "missing" / "x.pdf", date="2024-05-31")
    assert "\n" not in str(exc.value)


def test_forked_figures_give_the_same_bytes(example2_result, tmp_path, monkeypatch):
    """Figures drawn in a child process (the default where safe) or in-process: same PDF."""
    from vbicheck.report import write_report
    from vbicheck.report.parallel import ENV_SWITCH, FigureJob, fork_allowed

    monkeypatch.setenv(ENV_SWITCH, "1")
    if fork_allowed():
        job = FigureJob(example2_result, ())
        assert job.drawing_elsewhere  # a child is drawing
        assert [k for k, _ in job.figures()][0] == "deterministic_deflection"
        assert not job.drawing_elsewhere  # reaped
    write_report(example2_result, pdf=tmp_path / "fork.pdf", html=tmp_path / "fork.html",
                 date="2024-05-31")
    monkeypatch.setenv(ENV_SWITCH, "0")
    assert not fork_allowed()
    write_report(example2_result, pdf=tmp_path / "local.pdf", html=tmp_path / "local.html",
                 date="2024-05-31")
    assert (tmp_path / "fork.pdf").read_bytes() == (tmp_path / "local.pdf").read_bytes()
    assert (tmp_path / "fork.html").read_bytes() == (tmp_path / "local.html").read_bytes()


def test_failing_child_falls_back_to_drawing_here(example2_result, monkeypatch):
    import vbicheck.report.parallel as parallel

    job = parallel.FigureJob(example2_result, (), fork=True)

    def broken(data):
        raise ValueError("garbled")

    import vbicheck.forking as forking

    monkeypatch.setattr(forking.pickle, "loads", broken)  # what the child sent is unusable
    keys = [k for k, _ in job.figures()]
    assert keys == ["deterministic_deflection", "rms_deflection", "axle_forces", "daf_speed"]
    assert all(svg.startswith("<svg") for _, svg in job.figures())
    assert not job.drawing_elsewhere


def test_weasyprint_loads_without_searching_for_libraries(monkeypatch):
    """While WeasyPrint loads, ``ctypes.util.find_library`` (which runs ldconfig, gcc and ld
    for every library name that does not load at once) answers "not found"; the real
    function is back afterwards, and nothing changes in a process with other threads."""
    import ctypes.util
    import sys
    import threading

    from vbicheck.report.render import _no_library_search

    real = ctypes.util.find_library
    monkeypatch.setattr(threading, "active_count", lambda: 1)  # other tests may leave threads
    with _no_library_search():
        inside = ctypes.util.find_library("c")
    assert ctypes.util.find_library is real
    if sys.platform.startswith("linux"):
        assert inside is None
    monkeypatch.setattr(threading, "active_count", lambda: 2)
    with _no_library_search():
        assert ctypes.util.find_library is real


def test_weasyprint_load_retries_with_the_real_library_search(monkeypatch):
    """When WeasyPrint cannot load its libraries without the search, it is imported again
    with it (here: the first import fails, the second is the real module)."""
    import builtins
    import sys

    from vbicheck.report import render

    module = sys.modules["weasyprint"]
    monkeypatch.delitem(sys.modules, "weasyprint")
    calls = []
    real_import = builtins.__import__

    def fake_import(name, *args, **kwargs):
        if name == "weasyprint":
            calls.append(name)
            if len(calls) == 1:
                raise OSError("cannot load library 'libpango-1.0-0'")
            sys.modules["weasyprint"] = module
            return module
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", fake_import)
    assert render._load_weasyprint() is module
    assert calls == ["weasyprint", "weasyprint"]


# --- page 1: the verdict and the sign-off together, never a lone sign-off -----------------


def _page_texts(data: bytes) -> list[str]:
    reader = pypdf.PdfReader(io.BytesIO(data))
    return [" ".join(page.extract_text().split()) for page in reader.pages]


@pytest.fixture(scope="module")
def crowded(example2_result):
    """Example 2's report context with a page 1 too full for its excluded checks and the
    sign-off (the excluded list five times over: a case with many excluded reasons, such as
    two 30 m spans under four provisions, filled page 1 so). No figures: page 1 has none."""
    from vbicheck.report import _context, _provisions
    from vbicheck.report.render import pdf_html

    infos, _ = _provisions(example2_result)
    context = _context(example2_result, "2024-05-31", infos, [])
    many = [{**e, "reason": f"{e['reason']} ({k})"} for k in range(5) for e in context["excluded"]]
    crowded = {**context, "excluded": many}
    return crowded, pdf_html(crowded)


def test_a_full_page_1_keeps_the_sign_off_with_the_verdict(crowded):
    # the excluded checks follow the sign-off on every report: placed before it, a page 1
    # full of them (two 30 m spans under four provisions) left the sign-off alone on page 2
    from vbicheck.report.render import render_pdf

    context, (html, fetcher) = crowded
    out = render_pdf(html, fetcher=fetcher, date="2024-05-31")
    pages = _page_texts(out.data)
    assert out.pages == len(pages)
    # page 1: the verdict table, the governing note pointing on, the sign-off
    assert "1. Verdict per provision" in pages[0] and "Sign-off" in pages[0]
    assert "Approved" in pages[0] and "listed after the sign-off" in pages[0]
    # the excluded checks follow (here on page 2, as one block), nothing of them is lost;
    # then Section 2
    head = "Excluded from the governing choice"
    assert head not in pages[0][:pages[0].index("Approved")] and head in pages[1]
    rest = " ".join(pages[:2])
    for e in context["excluded"]:
        assert " ".join(e["reason"].split()) in rest
    assert "Sign-off" not in pages[1] and "2. Inputs and assumptions" in pages[2]


def test_the_excluded_checks_follow_the_sign_off(pdf):
    # the paper's Example 2: the governing note and the sign-off on page 1, then the
    # excluded checks (on page 2 here, as one block), before Section 2
    _, data = pdf
    pages = _page_texts(data)
    assert "listed after the sign-off" in pages[0] and "Approved" in pages[0]
    both = " ".join(pages[:2])
    assert both.index("Approved") < both.index("Excluded from the governing choice")
    assert "2. Inputs and assumptions" not in both


def test_a_sign_off_that_cannot_stay_on_page_1_takes_the_last_provision_with_it(crowded):
    """No excluded checks to move, and more provisions than page 1 holds with the sign-off
    (five lines of Example 2's three): the last provision's line, its notes and the governing
    note go to page 2 with the sign-off (it stood alone there)."""
    from vbicheck.report.render import pdf_html, render_pdf

    context, _ = crowded
    # five distinct lines (copies would let the last one be found on page 1 as another)
    lines = [{**g, "citation": f"Code {k} of five, {g['citation']}"}
             for k, g in enumerate((context["governing"] * 2)[:5], start=1)]
    html, fetcher = pdf_html({**context, "governing": lines, "excluded": []})
    pages = _page_texts(render_pdf(html, fetcher=fetcher, date="2024-05-31").data)
    (where,) = [k for k, p in enumerate(pages) if "Sign-off" in p]
    assert where == 1  # the setting: page 1 cannot hold it
    before = pages[1][:pages[1].index("Sign-off")]
    assert "provision (code, edition, clause, table)" in before  # the table goes on
    assert "Code 5 of five" in before and "Governing:" in before
    assert "Code 5 of five" not in pages[0]
    assert all(f"Code {k} of five" in pages[0] for k in (1, 2, 3, 4))  # the others stay


def test_a_long_case_file_key_breaks_after_a_dot_and_copies_whole():
    # the key column of the input tables marks a break opportunity after each dot (<wbr>;
    # inline-block parts cost about a tenth of the report's layout) and every KEY_CHUNK
    # characters of a longer part; a key too long for the column breaks there and nowhere
    # else, and the PDF's text gains no invisible character (a zero-width space copied into
    # a case file would make a key that does not exist)
    from vbicheck.report.render import KEY_CHUNK, environment, render_pdf, stylesheet

    long_part = "x" * (KEY_CHUNK + 10)
    for key, want in [
        ("vehicle.suspension_stiffness.front_to_rear.of_every_axle.in_the_convoy",
         ["vehicle.suspension_stiffness.", "front_to_rear.of_every_axle.", "in_the_convoy"]),
        (f"vehicle.{long_part}.x",
         ["vehicle.", long_part[:KEY_CHUNK], long_part[KEY_CHUNK:] + ".x"]),
    ]:
        row = {"label": "q", "key": key, "value": "1", "unit": "m", "source": "case file",
               "note": ""}
        page = environment().from_string(
            '{% from "macros.html.j2" import input_table %}<html><head><style>{{ css }}'
            "</style></head><body>{{ input_table(section) }}</body></html>"
        ).render(section={"title": "t", "rows": [row]}, css=stylesheet())
        raw = pypdf.PdfReader(io.BytesIO(render_pdf(page).data)).pages[0].extract_text()
        assert "\u200b" not in raw
        lines = [ln.strip().removeprefix("q ") for ln in raw.splitlines()]
        i = lines.index(want[0])
        assert lines[i:i + len(want)] == want

