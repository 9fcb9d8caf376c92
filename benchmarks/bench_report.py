"""Time to render the default design-check report (HTML and PDF) of the paper's Example 2.

    python benchmarks/bench_report.py [--repeat N] [--cold N] [--check]

vbicheck's modules are compiled first, as an installation has them (a checkout run under
``PYTHONDONTWRITEBYTECODE=1`` would otherwise time the compiling of the report package in
every cold report). The analysis runs once first and is not part of the timing. The first report
is timed "cold" (it includes loading matplotlib, WeasyPrint and the fonts, as
``vbicheck run --report`` pays once per process); the next ones "warm". Each
is given as wall-clock time and as CPU time of this process and of the child
that draws the figures meanwhile (on a busy machine the wall clock mostly
measures the other work; the CPU times do not). ``--cold N`` repeats the cold
report in N fresh processes (each runs the analysis first, untimed) and gives
the median and the smallest of them: one cold run on a shared machine varies
by a fifth. Then the steps of one warm
report: figures (matplotlib), context and HTML (Jinja), PDF layout and PDF
writing (WeasyPrint). Budget: 1.5 s for the cold report (wall clock, idle
2-core machine); ``--check`` exits 1 when it is exceeded.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

BUDGET = 1.5  # s, cold PDF report (issue 13)
ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "paper-example-2.toml"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="warm repetitions (default 3)")
    parser.add_argument("--cold", type=int, default=1,
                        help="cold reports in N fresh processes (default 1: this one only)")
    parser.add_argument("--check", action="store_true", help="exit 1 over the budget")
    parser.add_argument("--one-cold", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one_cold:
        return _one_cold()
    _bytecode()

    from vbicheck.case import load_case
    from vbicheck.workflow import run_case

    t = time.perf_counter()
    result = run_case(load_case(EXAMPLE))
    analysis = time.perf_counter() - t
    preloaded = [m for m in ("matplotlib", "weasyprint") if m in sys.modules]

    from vbicheck.report import write_report

    with tempfile.TemporaryDirectory() as tmp:
        pdf, html = Path(tmp) / "check.pdf", Path(tmp) / "check.html"
        (cold, cold_own, cold_child), out = _timed(lambda: write_report(
            result, pdf=pdf, date="2024-05-31"))
        warm = []
        for _ in range(max(0, args.repeat)):
            warm.append(_timed(lambda: write_report(result, pdf=pdf, date="2024-05-31"))[0])
        size_pdf = pdf.stat().st_size
        write_report(result, html=html, date="2024-05-31")
        size_html = html.stat().st_size

    from vbicheck.report import _no_cyclic_gc

    with _no_cyclic_gc():  # as write_report runs them
        steps = _steps(result)
    print(f"case: {EXAMPLE.relative_to(ROOT)} ({len(result.rows)} speed x surface rows, "
          f"{len(result.checks)} checks); analysis {analysis:.2f} s (not timed below)")
    if preloaded:
        print(f"note: {', '.join(preloaded)} already imported before the cold run")
    print(f"report PDF, cold (first in this process): {cold:.2f} s wall, CPU {cold_own:.2f} s "
          f"this process + {cold_child:.2f} s figure child "
          f"[{out.pages} pages, PDF {size_pdf / 1e3:.0f} kB, HTML {size_html / 1e3:.0f} kB]")
    if args.cold > 1:
        runs = [(cold, cold_own, cold_child)] + _cold_processes(args.cold - 1)
        print(f"report PDF, cold in {len(runs)} processes: median {_med(runs, 0):.2f} s wall "
              f"(min {min(r[0] for r in runs):.2f}), CPU {_med(runs, 1):.2f} s this process "
              f"(min {min(r[1] for r in runs):.2f}) + {_med(runs, 2):.2f} s figure child")
        cold, cold_own = _med(runs, 0), _med(runs, 1)
    if warm:
        walls = [w[0] for w in warm]
        owns = [w[1] for w in warm]
        print(f"report PDF, warm (median of {len(warm)}): {statistics.median(walls):.2f} s wall, "
              f"CPU {statistics.median(owns):.2f} s this process (min {min(owns):.2f})")
    print("CPU time of the steps of one warm report, one after the other (write_report "
          "overlaps the figures with the PDF layout in a child process):")
    for name, seconds in steps:
        print(f"  {name:<28} {seconds:6.3f} s")
    print(f"machine: {os.cpu_count()} cores, load average {_load()} "
          "(other work on the machine slows this down); font subsetting by "
          f"{_subsetter()}")
    ok = cold <= BUDGET
    print(f"budget {BUDGET:.1f} s (cold, wall clock): {'OK' if ok else 'EXCEEDED'}; "
          f"CPU of this process {cold_own:.2f} s")
    return 0 if ok or not args.check else 1


def _med(runs, i):
    return statistics.median(r[i] for r in runs)


def _one_cold() -> int:
    """One cold report in this fresh process; prints wall, own CPU and child CPU [s]."""
    from vbicheck.case import load_case
    from vbicheck.report import write_report
    from vbicheck.workflow import run_case

    result = run_case(load_case(EXAMPLE))
    with tempfile.TemporaryDirectory() as tmp:
        (wall, own, child), _ = _timed(lambda: write_report(
            result, pdf=Path(tmp) / "check.pdf", date="2024-05-31"))
    print(f"{wall:.4f} {own:.4f} {child:.4f}")
    return 0


def _bytecode() -> None:
    """Compile vbicheck's modules as an installation has them (``.pyc`` files), so that a
    cold report does not time the compiling of the report package: a checkout run under
    ``PYTHONDONTWRITEBYTECODE=1`` never writes them, and then every process compiles every
    module it imports (about 0.4 s of CPU for a report)."""
    import compileall

    compileall.compile_dir(ROOT / "vbicheck", quiet=1)


def _cold_processes(n: int) -> list[tuple[float, float, float]]:
    import subprocess

    from bench_startup import installed_env  # this script's folder, as bench_analysis does

    env = installed_env()
    out = []
    for _ in range(n):
        done = subprocess.run([sys.executable, __file__, "--one-cold"], capture_output=True,
                              text=True, check=True, env=env)
        wall, own, child = (float(v) for v in done.stdout.split()[-3:])
        out.append((wall, own, child))
    return out


def _timed(fn):
    """(wall [s], CPU of this process [s], CPU of finished children [s]) of ``fn()``, and its
    value."""
    t0, c0, k0 = time.perf_counter(), time.process_time(), os.times()
    value = fn()
    k1 = os.times()
    child = (k1.children_user + k1.children_system) - (k0.children_user + k0.children_system)
    return (time.perf_counter() - t0, time.process_time() - c0, child), value


def _subsetter() -> str:
    """HarfBuzz (fast) or fontTools (the slow fallback WeasyPrint warns about)."""
    try:
        from weasyprint.text.ffi import harfbuzz_subset
    except ImportError:  # pragma: no cover
        return "unknown"
    return "HarfBuzz" if harfbuzz_subset else "fontTools (install libharfbuzz-subset0)"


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
    t = time.process_time()
    infos, curves = _provisions(result)
    figs = report_figures(result, curves)
    out.append(("figures (matplotlib, SVG)", time.process_time() - t))
    t = time.process_time()
    ctx = build_context(result, case_properties(result.case),
                        environment=ReportEnvironment("2024-05-31", library_versions()),
                        provisions=infos, figures=[FigureInput(f.key, f.svg) for f in figs])
    render_html(ctx)
    out.append(("context and HTML (Jinja)", time.process_time() - t))
    text, fetcher = pdf_html(ctx)
    t = time.process_time()
    document = weasyprint.HTML(string=text, url_fetcher=fetcher).render()
    out.append(("PDF layout (WeasyPrint)", time.process_time() - t))
    t = time.process_time()
    document.write_pdf()
    out.append(("PDF writing (WeasyPrint)", time.process_time() - t))
    return out


if __name__ == "__main__":
    sys.exit(main())
