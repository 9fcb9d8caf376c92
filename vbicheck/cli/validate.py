"""``vbicheck validate``: the validation cases of the test suite, as a table and a report.

The cases themselves (closed forms, the paper's published numbers, invariants,
Monte Carlo agreement) live in :mod:`vbicheck.validation`; this command only
runs them and shows reference value, vbicheck value, deviation and tolerance.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from . import output


def _table(rows: list[dict[str, str]]) -> str:
    return output.table(
        ["group", "case", "reference", "vbicheck", "unit", "deviation", "tolerance", "result"],
        [[r["group"], r["name"], r["plain"]["reference"], r["plain"]["value"], r["unit"],
          r["plain"]["deviation"], r["plain"]["tolerance"], r["status_text"]] for r in rows])


def _json(items: list[Any], rows: list[dict[str, str]], quick: bool, verdict: str) -> dict:
    from .. import __version__

    records = []
    for item, row in zip(items, rows, strict=True):
        d = item.to_dict() if hasattr(item, "to_dict") else dict(vars(item))
        d["status"] = row["status"]
        records.append(d)
    counts: dict[str, int] = {}
    for row in rows:
        counts[row["status"]] = counts.get(row["status"], 0) + 1
    return {"vbicheck_version": __version__, "quick": quick, "verdict": verdict,
            "counts": counts, "items": records}


def register(app: typer.Typer) -> None:
    """Add ``validate`` to the main app."""

    @app.command()
    def validate(
        report: Annotated[Path | None, typer.Option(
            help="Write the validation report as PDF.")] = None,
        html: Annotated[Path | None, typer.Option(
            help="Write the validation report as HTML.")] = None,
        json_out: Annotated[str | None, typer.Option(
            "--json", help="Write the items as JSON to FILE, or - for stdout.")] = None,
        quick: Annotated[bool, typer.Option(
            "--quick", help="Smaller Monte Carlo ensemble (faster, wider tolerance).")] = False,
        date: Annotated[str | None, typer.Option(
            help="Date printed in the report (YYYY-MM-DD); default SOURCE_DATE_EPOCH or "
                 "today.")] = None,
        quiet: Annotated[bool, typer.Option(
            "--quiet", "-q", help="No progress or diagnostics.")] = False,
    ) -> None:
        """Run the validation cases and print reference, vbicheck value, deviation, tolerance.

        The cases are those the test suite asserts: closed forms, the paper's
        published numbers, invariants and Monte Carlo agreement. Exit status 0
        when every case is within its tolerance (documented deviations from
        the paper are listed, with their reason, and do not fail), 1 otherwise,
        2 on bad usage.
        """
        from ..report.context import build_validation_context, validation_row
        from ..report.render import resolve_date
        from ..validation import run_validation

        if date is not None or report is not None or html is not None:
            resolve_date(date)  # a bad --date or SOURCE_DATE_EPOCH fails before computing
        output.one_stdout(json=json_out)
        output.check_outputs(report=report, html=html, json=json_out)
        output.info("running the validation cases (closed forms, the paper's numbers, "
                    "invariants, Monte Carlo)" + (" [quick]" if quick else "") + " ...", quiet)
        items = list(run_validation(quick=quick))
        rows = [validation_row(i) for i in items]
        verdict = "fail" if any(r["status"] == "fail" for r in rows) else "pass"
        if json_out is not None:
            output.write_json(_json(items, rows, quick, verdict), json_out)
        if json_out != "-":
            typer.echo(_table(rows))
            from ..report.context import ReportEnvironment

            summary = build_validation_context(
                items, environment=ReportEnvironment(date=""), quick=quick)["verdict_line"]
            typer.echo(f"\n{summary}")
            # the ensembles' size and seed, as the JSON and the report give them
            for source in dict.fromkeys(i.source for i in items if i.group == "Monte Carlo"):
                typer.echo(f"Monte Carlo: {source}")
            for r in rows:
                if r["status"] == "documented deviation" and r["note"]:
                    typer.echo(f"documented deviation: {r['name']}: {r['note']}")
        if report is not None or html is not None:
            from contextlib import ExitStack

            from ..report import write_validation_report
            from ..safeio import staged

            with ExitStack() as stack:
                tmp_pdf = stack.enter_context(staged(report, "--report")) if report else None
                tmp_html = stack.enter_context(staged(html, "--html")) if html else None
                write_validation_report(items, pdf=tmp_pdf, html=tmp_html, date=date,
                                        quick=quick)
            for p in (report, html):
                if p is not None:
                    output.info(f"wrote {p}", quiet)
        raise typer.Exit(0 if verdict == "pass" else 1)
