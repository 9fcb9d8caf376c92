"""``vbicheck review`` (batch review of submissions) and ``vbicheck sweep`` (parametric study).

Thin: the work is :func:`vbicheck.batch.review` and :func:`vbicheck.batch.sweep`;
this module parses options, shows progress on a terminal and formats the
result objects. Results go to stdout, diagnostics to stderr.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Annotated

import typer

from ..batch.limits import (
    MAX_AXLE_SPACING,
    MAX_GRID_POINTS,
    MAX_SPAN,
    MAX_SPANS,
    MAX_SPEED,
    MAX_SPEEDS,
    MAX_WORKERS,
    MIN_AXLE_SPACING,
)
from ..safeio import shown_name
from ..units import speed_text
from . import output
from .params import Count, Grid

_WORKERS_HELP = "Local worker processes (1 = in this process)."
_SCHEDULER_HELP = ("Run on a Dask distributed scheduler at this address (tcp://host:8786); "
                   "needs the extra vbicheck[dask].")


def _review_table(result) -> str:
    rows = []
    for o in result.outcomes:
        g = o.governing
        daf = o.governing_daf  # from valid rows only (never a lift-off row's)
        shown = ("none valid" if o.max_daf is not None else "-") if daf is None \
            else f"{daf:.3f}"
        rows.append([shown_name(o.name), o.verdict.upper() if o.verdict != "pass" else "pass",
                     shown,
                     f"{g.code} @ {speed_text(g.speed, False)}, {g.surface}" if g else "-",
                     "-" if g is None else f"{g.margin:+.3f}"])
    return output.table(["submission", "verdict", "governing DAF", "governing check",
                         "margin"], rows)


def _sweep_table(result) -> str:
    """One row per grid point (number of spans x span x axle spacing x speed), one DAF
    column per surface and the validity (the surfaces with lift-off, as ``run`` marks
    them); a continuous sweep shows the number of spans and every length."""
    from ..batch.sweeping import lengths_text

    f = result.frame
    surfaces = list(dict.fromkeys(f["surface"]))
    multi_axle = result.case.vehicle.n_axles > 1
    shape = ["spans", "span lengths m"] if result.continuous else ["span m"]
    headers = shape + (["S m"] if multi_axle else []) + ["f1 Hz", "speed m/s"] + \
        [f"DAF {s}" for s in surfaces] + ["validity"]
    rows = []
    for (count, span, spacing, speed), g in f.groupby(["n_spans", "span", "axle_spacing",
                                                       "speed"], sort=False):
        by = dict(zip(g["surface"], g["daf"], strict=True))
        lifted = [str(s) for s, lift in zip(g["surface"], g["lift_off"], strict=True) if lift]
        lengths = lengths_text(g["spans"].iloc[0])
        rows.append(([f"{count:d}", lengths] if result.continuous else [f"{span:g}"])
                    + ([f"{spacing:g}"] if multi_axle else [])
                    + [f"{g['f1'].iloc[0]:.2f}", f"{speed:g}"]
                    + [f"{by[s]:.3f}" for s in surfaces]
                    # a row with lift-off is outside the model's validity: say on which surfaces
                    + [f"{output.validity(True)}: {', '.join(lifted)}" if lifted
                       else output.validity(False)])
    return output.table(headers, rows, text_columns=(1,) if result.continuous else ())


def _sweep_size(result) -> str:
    """``24 rows (3 span count(s) x 2 span(s) x ...)``: the grid's dimensions."""
    counts = f"{len(result.span_counts)} span count(s) x " if result.continuous else ""
    return (f"{len(result.frame)} rows ({counts}{len(result.spans)} span length(s) x "
            f"{len(result.axle_spacings)} axle spacing(s) x {len(result.speeds)} "
            f"speed(s) x {result.frame['surface'].nunique()} surface(s))")


def _review_inputs(subs, dirs) -> dict[str, list]:
    """The files a review reads: the provision files, the submissions and the profiles
    and PSD tables they name; and the entries it refuses to read (a symlink leading out,
    a dangling one, a FIFO), which an output must not replace or write through either."""
    inputs = output.input_files(None, dirs)
    inputs["a submission"] = [s.path for s in subs]
    for s in subs:
        if not s.problem:
            for label, files in output.case_inputs(s.path).items():
                inputs.setdefault(f"{s.name}'s {label}", []).extend(files)
    return inputs


def _write_junit(result, junit: Path) -> None:
    """The JUnit XML to the file ``junit``, or to standard output for ``-``."""
    from ..junit import junit_xml, write_junit

    if str(junit) == "-":
        output.write_text(junit_xml(result), "-", "--junit")
    else:
        write_junit(result, junit, label="--junit")


# Options (type aliases keep the command signatures readable)
Paths = Annotated[list[Path], typer.Argument(
    help="Case files, or folders of *.toml case files (searched recursively).")]
Junit = Annotated[Path | None, typer.Option(
    "--junit", help="Write a JUnit XML report (one test case per submission) to FILE, or - "
                    "for stdout.")]
Summary = Annotated[str | None, typer.Option(
    "--summary", help="Write a CSV with one row per submission to FILE, or - for stdout.")]
FollowSymlinks = Annotated[bool, typer.Option(
    "--follow-symlinks", help="Follow symlinks that lead out of the submitted folders "
                              "(by default they are reported, not read).")]
Reports = Annotated[Path | None, typer.Option(
    "--reports", help="Write an HTML (and, with WeasyPrint, a PDF) report per submission "
                      "into this folder, named from the submission.")]
JsonOut = Annotated[str | None, typer.Option(
    "--json", help="Write the results as JSON to FILE, or - for stdout (then no table).")]
Workers = Annotated[int, typer.Option("--workers", "-j", parser=Count(1, MAX_WORKERS),
                                      metavar="INTEGER",
                                      help=f"{_WORKERS_HELP} 1 to {MAX_WORKERS}.")]
Scheduler = Annotated[str | None, typer.Option("--scheduler", help=_SCHEDULER_HELP)]
CodesDir = Annotated[list[Path] | None, typer.Option(
    "--codes-dir", help="Extra folder of provision files.")]
Date = Annotated[str | None, typer.Option(help="Date printed in the reports (YYYY-MM-DD).")]
Quiet = Annotated[bool, typer.Option("--quiet", "-q", help="No progress or diagnostics.")]
CaseArg = Annotated[Path, typer.Argument(help="Case file (TOML).")]
Speeds = Annotated[str | None, typer.Option(
    "--speeds", parser=Grid("m/s", upper=MAX_SPEED, limit=MAX_SPEEDS), metavar=Grid.METAVAR,
    help="Speeds FROM:TO:STEP (TO included) or v1,v2,... [m/s]; default: the case's.")]
SpeedsKmh = Annotated[str | None, typer.Option(
    "--speeds-kmh", parser=Grid("km/h", upper=MAX_SPEED * 3.6, limit=MAX_SPEEDS),
    metavar=Grid.METAVAR, help="Speeds FROM:TO:STEP or v1,v2,... [km/h] (instead of --speeds).")]
Spans = Annotated[str | None, typer.Option(
    "--spans", parser=Grid("m", upper=MAX_SPAN, limit=MAX_GRID_POINTS), metavar=Grid.METAVAR,
    help="Spans L1,L2,... or FROM:TO:STEP [m]; mass and EI are kept, so the bridge "
         "frequency changes (paper 5.2). A continuous bridge is scaled whole: its longest "
         "span takes the value and every other span keeps its proportion to it (25+35+25 "
         "with --spans 70 gives 50+70+50); sections move with their span.")]
SpanCounts = Annotated[str | None, typer.Option(
    "--span-counts", parser=Grid("spans", upper=MAX_SPANS, limit=MAX_SPANS),
    metavar=Grid.METAVAR,
    help="Numbers of equal spans N1,N2,... or FROM:TO:STEP: the longest span of the case "
         "repeated, pinned supports between (continuous bridges; one mass and EI for the "
         "whole bridge). A section keeps its span and its place in it (x/L of that span); "
         "a section in a span a count does not have is left out there, with a warning.")]
Spacings = Annotated[str | None, typer.Option(
    "--axle-spacings", parser=Grid("m", lower=MIN_AXLE_SPACING, lower_inclusive=True,
                                   upper=MAX_AXLE_SPACING, limit=MAX_GRID_POINTS),
    metavar=Grid.METAVAR,
    help=f"Front-to-last-axle lengths S1,S2,... [m] (at least {MIN_AXLE_SPACING:g} m; vehicles "
         "with two or more axles): positions scale with S, pitch inertias with S^2, so the "
         "vehicle frequencies stay (paper 5.3).")]
Csv = Annotated[str | None, typer.Option(
    "--csv", help="Write the tidy table (one row per grid point x surface) as CSV to FILE, "
                  "or - for stdout.")]
Figures = Annotated[Path | None, typer.Option(
    "--figures", help="Write the paper's Section 5 figures into this folder.")]
Format = Annotated[str, typer.Option("--format", help="Figure format: svg or png.")]
FigureSurface = Annotated[str | None, typer.Option(
    "--figure-surface", help="Surface of the span and axle-spacing figures (default: good).")]


#: submissions a repeated warning names before it counts the rest
_NAMED = 3


def submission_warnings(outcomes) -> list[str]:
    """The review's warning lines: each warning once, with the submissions it is of."""
    said: dict[str, list[str]] = {}
    for o in outcomes:
        for w in o.warnings:
            said.setdefault(w, []).append(shown_name(o.name))
    return [f"warning: {_of_submissions(names)}: {w}" for w, names in said.items()]


def _of_submissions(names: list[str]) -> str:
    """Whose a warning is: one submission's name, or how many and the first few (40 alike
    submissions printed a provision's "superseded" warning 40 times: a tester's finding)."""
    if len(names) == 1:
        return names[0]
    first = ", ".join(names[:_NAMED])
    rest = f" and {len(names) - _NAMED} more" if len(names) > _NAMED else ""
    return f"{len(names)} submissions ({first}{rest})"


def register(app: typer.Typer) -> None:  # noqa: C901 - a table of commands, each measured alone
    @app.command()
    def review(
        paths: Paths,
        junit: Junit = None,
        summary: Summary = None,
        reports: Reports = None,
        json_out: JsonOut = None,
        workers: Workers = 1,
        scheduler: Scheduler = None,
        codes_dir: CodesDir = None,
        date: Date = None,
        quiet: Quiet = False,
        follow_symlinks: FollowSymlinks = False,
    ) -> None:
        """Review submissions: one verdict per case file; one bad submission never stops
        the others.

        Exit status 0 when every submission passes, 1 when any fails, is incomplete
        (no valid comparison with a code allowance) or is invalid, 2 on bad usage (nothing
        to review: no case files, or only paths that do not exist; a broken --codes-dir,
        no scheduler, an output that cannot be written), 130/143 when interrupted or
        terminated.
        """
        from ..batch import collect_submissions
        from ..batch import review as run_review
        from ..batch.reviewing import REPORT_NOT_WRITTEN
        from ..errors import InputError
        from ..verdicts import Verdict

        dirs = tuple(codes_dir or ())
        output.one_stdout(summary=summary, json=json_out, junit=junit)
        hidden: list[tuple[str, int]] = []
        subs = collect_submissions(paths, follow_symlinks=follow_symlinks, hidden=hidden)
        notes: tuple[str, ...] = ()
        if hidden:  # documented, and said: a hidden folder is never passed over silently
            listing = ", ".join(f"{shown_name(name)} ({n})" for name, n in hidden[:5])
            more = f" and {len(hidden) - 5} more" if len(hidden) > 5 else ""
            notes = (f"hidden folders are not searched: {listing}{more} hold *.toml files "
                     "that are not reviewed; name a folder to review it",)
            output.info(f"warning: {notes[0]}", quiet)
        inputs = _review_inputs(subs, dirs)
        output.check_outputs(inputs=inputs, folders={"--reports": reports}, junit=junit,
                             summary=summary, json=json_out)
        if reports is not None:  # every report file is an output too
            from ..safeio import check_distinct

            produced: dict[str, Path | str | None] = {
                "--junit": junit, "--summary": summary, "--json": json_out}
            for s in subs:
                for ext in ("html", "pdf"):
                    produced[f"--reports ({s.report_stem}.{ext})"] = (
                        reports / f"{s.report_stem}.{ext}")
            check_distinct(produced, inputs)
        with output.progress_bar(quiet, "reviewing") as bar:
            result = run_review(subs, codes_dirs=dirs, reports_dir=reports, date=date,
                                workers=workers, scheduler=scheduler, progress=bar)
        # what the review says of the run as a whole, in the JSON too
        said_after = result.notes  # the review's own (said at the end; hidden folders were)
        result = dataclasses.replace(result, notes=notes + said_after)
        if junit is not None:
            _write_junit(result, junit)
        if summary is not None:
            output.write_text(result.summary_csv(), summary, "--summary")
        if json_out is not None:
            output.write_json(result.to_json_dict(), json_out)
        if "-" not in (json_out, summary, str(junit)):
            output.echo(_review_table(result))
            details = [o for o in result.outcomes if not o.passed]
            if details:
                output.echo("")
                for o in details:
                    # the message may start with the name (an invalid file's reason) or the
                    # verdict ("incomplete: ..."): each is said once
                    text = o.message.removeprefix("incomplete: ")
                    for name in (o.name, " ".join(o.name.split())):  # as the message has it
                        text = text.removeprefix(f"{name}: ")
                    label = "incomplete" if o.verdict == Verdict.INCOMPLETE else o.verdict
                    output.echo(f"{label}: {shown_name(o.name)}: {text}")
            output.echo(f"\n{result.tally()}")
        for o in result.outcomes:
            if o.traceback:  # a bug in vbicheck: keep the evidence, on stderr
                output.echo(f"internal error reviewing {shown_name(o.name)}:\n{o.traceback}",
                            err=True)
        for line in submission_warnings(result.outcomes):
            output.info(line, quiet)
        where = f"on {scheduler}" if scheduler else f"with {workers} worker(s)"
        output.info(f"reviewed {len(result.outcomes)} submission(s) in {result.seconds:.1f} s "
                    f"{where} ({result.throughput:.0f} per minute)", quiet)
        for p in (junit, summary, json_out):  # every file written
            if p is not None and str(p) != "-":
                output.info(f"wrote {p}", quiet)
        unwritten = [o for o in result.outcomes
                     if any(w.startswith(REPORT_NOT_WRITTEN) for w in o.warnings)]
        if unwritten:
            first = next(w for w in unwritten[0].warnings if w.startswith(REPORT_NOT_WRITTEN))
            raise InputError(f"--reports {reports}: {len(unwritten)} report(s) could not be "
                             f"written ({first})")
        if reports is not None:
            output.info(f"wrote the reports into {reports}", quiet)
        for note in said_after:
            output.info(f"warning: {note}", quiet)
        raise typer.Exit(result.exit_code)

    @app.command()
    def sweep(
        case: CaseArg,
        speeds: Speeds = None,
        speeds_kmh: SpeedsKmh = None,
        spans: Spans = None,
        axle_spacings: Spacings = None,
        span_counts: SpanCounts = None,
        csv: Csv = None,
        figures: Figures = None,
        fmt: Format = "svg",
        figure_surface: FigureSurface = None,
        json_out: JsonOut = None,
        workers: Workers = 1,
        scheduler: Scheduler = None,
        quiet: Quiet = False,
    ) -> None:
        """Parametric study over speed, span, number of spans and axle spacing (the
        paper's Section 5): DAF, DLC and maxima for every grid point and surface class.

        Sections ([analysis] sections, m from the left end) move with their span: a
        section at x in span k keeps its place (x - x_k)/L_k in span k when the spans are
        scaled or their number changes, and keeps its name from the case in the CSV and
        JSON (the sections column says where it is); where span k does not exist it is
        left out, with a warning.

        Exit status 0, or 2 on bad input.
        """
        from ..batch import check_figure_options, check_workers, write_sweep_figures
        from ..batch import sweep as run_sweep

        check_workers(workers)
        if speeds and speeds_kmh:
            raise typer.BadParameter("give --speeds [m/s] or --speeds-kmh [km/h], not both",
                                     param_hint="--speeds-kmh")
        if speeds_kmh:
            speeds = tuple(v / 3.6 for v in speeds_kmh)
        if span_counts and any(k != int(k) for k in span_counts):
            raise typer.BadParameter("give whole numbers of spans", param_hint="--span-counts")
        output.one_stdout(csv=csv, json=json_out)
        output.check_outputs(inputs=output.input_files(case), folders={"--figures": figures},
                             csv=csv, json=json_out)
        c = output.load_case_file(case, codes_dirs=None)  # the sweep checks no provisions
        check_figure_options(c, fmt, figure_surface)
        with output.progress_bar(quiet, "sweeping") as bar:
            result = run_sweep(c, speeds or c.speeds, spans, axle_spacings, workers=workers,
                               scheduler=scheduler, progress=bar,
                               span_counts=[int(k) for k in span_counts] if span_counts else None)
        if csv is not None:
            from ..safeio import csv_text

            output.write_text(csv_text(list(result.frame.columns),
                                       result.frame.to_dict(orient="records")), csv, "--csv")
        written = []
        if figures is not None:
            written = write_sweep_figures(result, figures, fmt, figure_surface)
        if json_out is not None:
            output.write_json(result.to_json_dict(), json_out)
        if "-" not in (json_out, csv):
            output.echo_line(c.title or str(case))
            output.echo(_sweep_table(result))
            if result.continuous:
                output.echo("DAF: deflection:span-1; the CSV and JSON have every effect's.")
        for w in result.warnings:
            output.info(f"warning: {w}", quiet)
        lifted = result.lift_off_summary()
        if lifted:
            output.info(f"warning: {lifted}", quiet)
        output.info(f"{_sweep_size(result)} in {result.seconds:.1f} s", quiet)
        for p in [csv, json_out, *written]:  # every file written
            if p is not None and str(p) != "-":
                output.info(f"wrote {p}", quiet)
