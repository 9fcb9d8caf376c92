"""Time to render the default design-check report (HTML and PDF) of the paper's Example 2.

    python benchmarks/bench_report.py [--repeat N] [--check]

The analysis runs once first and is not part of the timing. The first report
is timed "cold" (it includes loading matplotlib, WeasyPrint and the fonts, as
``vbicheck run --report`` pays once per process); the next ones "warm". Then
the steps of one warm report: figures (matplotlib), context and HTML (Jinja),
PDF layout and PDF writing (WeasyPrint). Budget: 3 s for the cold report on
the project's 2-core machine; ``--check`` exits 1 when it is exceeded.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

BUDGET = 3.0  # s, cold HTML + PDF report
ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "paper-example-2.toml"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="warm repetitions (default 3)")
    parser.add_argument("--check", action="store_true", help="exit 1 over the budget")
    args = parser.parse_args()

    from vbicheck.case import load_case
    from vbicheck.workflow import run_case

    t = time.perf_counter()
    result = run_case(load_case(EXAMPLE))
    analysis = time.perf_counter() - t
    preloaded = [m for m in ("matplotlib", "weasyprint") if m in sys.modules]

    from vbicheck.report import write_report

    with tempfile.TemporaryDirectory() as tmp:
        pdf, html = Path(tmp) / "check.pdf", Path(tmp) / "check.html"
        t = time.perf_counter()
        out = write_report(result, pdf=pdf, html=html, date="2024-05-31")
        cold = time.perf_counter() - t
        warm = []
        for _ in range(max(0, args.repeat)):
            t = time.perf_counter()
            write_report(result, pdf=pdf, html=html, date="2024-05-31")
            warm.append(time.perf_counter() - t)
        size_pdf, size_html = pdf.stat().st_size, html.stat().st_size

    from vbicheck.report import _no_cyclic_gc

    with _no_cyclic_gc():  # as write_report runs them
        steps = _steps(result)
    print(f"case: {EXAMPLE.relative_to(ROOT)} ({len(result.rows)} speed x surface rows, "
          f"{len(result.checks)} checks); analysis {analysis:.2f} s (not timed below)")
    if preloaded:
        print(f"note: {', '.join(preloaded)} already imported before the cold run")
    print(f"report HTML + PDF, cold (first in this process): {cold:.2f} s "
          f"[{out.pages} pages, PDF {size_pdf / 1e3:.0f} kB, HTML {size_html / 1e3:.0f} kB]")
    if warm:
        print(f"report HTML + PDF, warm (median of {len(warm)}): {statistics.median(warm):.2f} s "
              f"(min {min(warm):.2f}, max {max(warm):.2f})")
    print("steps of one warm report, one after the other (write_report overlaps the figures "
          "with the PDF layout in a child process):")
    for name, seconds in steps:
        print(f"  {name:<28} {seconds:6.3f} s")
    print(f"machine: {os.cpu_count()} cores, load average {_load()} "
          "(other work on the machine slows this down)")
    ok = cold <= BUDGET
    print(f"budget {BUDGET:.1f} s (cold): {'OK' if ok else 'EXCEEDED'}")
    return 0 if ok or not args.check else 1


def _load() -> str:
    try:
        return Path("/proc/loadavg").read_text(encoding="ascii").split()[0]
    except OSError:
        return "n/a"


def _steps(result) -> list[tuple[str, float]]:
    from vbicheck.properties import case_properties
    from vbicheck.report import _provisions, library_versions
    from vbicheck.report.context import FigureInput, ReportEnvironment, build_context
    from vbicheck.report.figures import report_figures
    from vbicheck.report.render import _load_weasyprint, pdf_html, render_html

    weasyprint = _load_weasyprint()
    out = []
    t = time.perf_counter()
    infos, curves = _provisions(result)
    figs = report_figures(result, curves)
    out.append(("figures (matplotlib, SVG)", time.perf_counter() - t))
    t = time.perf_counter()
    ctx = build_context(result, case_properties(result.case),
                        environment=ReportEnvironment("2024-05-31", library_versions()),
                        provisions=infos, figures=[FigureInput(f.key, f.svg) for f in figs])
    render_html(ctx)
    out.append(("context and HTML (Jinja)", time.perf_counter() - t))
    text, fetcher = pdf_html(ctx)
    t = time.perf_counter()
    document = weasyprint.HTML(string=text, url_fetcher=fetcher).render()
    out.append(("PDF layout (WeasyPrint)", time.perf_counter() - t))
    t = time.perf_counter()
    document.write_pdf()
    out.append(("PDF writing (WeasyPrint)", time.perf_counter() - t))
    return out


if __name__ == "__main__":
    sys.exit(main())
