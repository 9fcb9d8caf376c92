"""``vbicheck run``, ``info`` and ``verify``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from . import output, params


def _speed_text(result, v: float) -> str:
    """A speed in m/s (a table cell), with km/h beside it when the case gave ``speeds_kmh``."""
    from ..units import speed_text

    return speed_text(v, getattr(result.case, "speeds_in_kmh", False), unit=False)


def _speed_head(result) -> str:
    """The head of a column of :func:`_speed_text` cells."""
    return "speed m/s (km/h)" if getattr(result.case, "speeds_in_kmh", False) else "speed m/s"


def _dlc_text(vehicle, dlc) -> str:
    """The axles' DLCs, front first; a convoy's vehicle by vehicle, ``|`` between them (its
    12 unlabelled numbers did not say whose they were: a tester's finding)."""
    groups = [m.n_axles for m in vehicle.members] or [len(dlc)]
    out, k = [], 0
    for n in groups:
        out.append(" ".join(f"{d:.3f}" for d in dlc[k:k + n]))
        k += n
    return " | ".join(out)


def _summary_table(result) -> str:
    rows = []
    for r in result.rows:
        rows.append(
            [
                _speed_text(result, r.speed),
                r.surface,
                f"{r.daf:.3f}",
                f"{r.daf_moment:.3f}",
                _dlc_text(result.case.vehicle, r.dlc),
                f"{r.max_rms_deflection * 1e3:.2f}",
                f"{r.error.get('daf', float('nan')):.1e}" if r.error else "-",
                output.validity(r.lift_off),
            ]
        )
    # a continuous bridge: these columns are span 1's mid-span (every effect's DAF is in the
    # governing table below, the JSON and the report)
    where = " span 1" if result.case.bridge.n_spans > 1 else ""
    return output.table(
        [
            _speed_head(result),
            "surface",
            f"DAF defl.{where}",
            f"DAF moment{where}",
            "DLC per axle" + (" (| between vehicles)" if result.case.vehicle.members else ""),
            f"max RMS defl.{where} mm",
            f"DAF defl. error{where}",  # (each effect's: the JSON, the report)
            "validity",
        ],
        rows,
    )


def _governing_table(result) -> str:
    """One line per provision: the governing check among valid rows, or why there is none."""
    from ..compare import governing

    rows = []
    for code, g in governing(result.checks).items():
        c = g.check
        if c is None:  # nothing compared: no effect governs
            rows.append([code, "-", "-", "-", "-", "-", "-", "-", g.verdict,
                         output.one_line(g.reason, 90)])
            continue
        note = c.note or c.reason
        if g.unchecked and g.verdict != "exceeded":  # (the whole reason is under "why:")
            head = g.unchecked.split(":")[0]
            note = f"{head}; {note}" if note else head
        if g.excluded:
            excluded = f"{len(g.excluded)} invalid, undecided or not applicable check(s) excluded"
            note = f"{note}; {excluded}" if note else excluded
        # the DAF's error estimate, which the margin is decided against (a margin within it
        # is undecided): without it the table did not show what "incomplete" rests on
        error = f"{c.error:.1e}" if c.error is not None else "-"
        rows.append([code, c.effect, _speed_text(result, c.speed), c.surface,
                     f"{c.allowance:.3f}", f"{c.daf:.3f}", error, f"{c.margin:+.3f}", g.verdict,
                     output.one_line(note, 90)])
    return output.table(
        ["provision", "effect", _speed_head(result), "surface", "allowance", "DAF",
         "DAF error", "margin", "verdict", "note"], rows)


#: longest text of a document-control field (as the case file's [project] table)
_PROJECT_TEXT = 200
#: characters of a reason the console shows: the longest vbicheck writes (an undecided
#: check's estimate parts and the setting to refine first, ~420) in whole; only a very
#: long label in it (a surface's, a provision's) is cut
_REASON_TEXT = 600


def ProjectOpt(what: str):  # noqa: N802 - an Annotated type factory, used like a type
    """A document-control option: overrides the case file's ``[project]`` field."""
    return Annotated[str | None, typer.Option(
        help=f"Document control: {what} (overrides [project] in the case file).")]


def with_project(case, **fields: str | None):
    """The case with the given ``[project]`` fields replaced (None leaves a field as it is)."""
    import dataclasses

    given = {k: v for k, v in fields.items() if v is not None}
    for key, value in given.items():
        if len(value) > _PROJECT_TEXT or not value.isprintable():
            raise typer.BadParameter(
                f"{value[:40]!r}: at most {_PROJECT_TEXT} printable characters",
                param_hint="--" + key.replace("_", "-"))
    if not given:
        return case
    return dataclasses.replace(case, project=dataclasses.replace(case.project, **given))


def register(app: typer.Typer) -> None:  # noqa: C901 - a table of commands, each measured alone
    @app.command()
    def run(
        case: Annotated[Path, typer.Argument(help="Case file (TOML).")],
        report: Annotated[Path | None, typer.Option(help="Write the PDF report here.")] = None,
        html: Annotated[Path | None, typer.Option(help="Write the HTML report here.")] = None,
        json_out: Annotated[
            str | None, typer.Option("--json", help="Write JSON results to FILE, or - for stdout.")
        ] = None,
        csv: Annotated[
            str | None,
            typer.Option(help="Write the summary table as CSV to FILE, or - for stdout."),
        ] = None,
        codes_dir: Annotated[
            list[Path] | None, typer.Option("--codes-dir", help="Extra folder of provision files.")
        ] = None,
        date: Annotated[
            str | None,
            typer.Option(
                help="Date printed in the report (YYYY-MM-DD); default SOURCE_DATE_EPOCH or today."
            ),
        ] = None,
        quiet: Annotated[
            bool, typer.Option("--quiet", "-q", help="No progress or diagnostics.")
        ] = False,
        project: ProjectOpt("project") = None,
        structure: ProjectOpt("structure") = None,
        client: ProjectOpt("client") = None,
        document_number: ProjectOpt("document number") = None,
        revision: ProjectOpt("revision") = None,
        prepared_by: ProjectOpt("prepared by") = None,
        checked_by: ProjectOpt("checked by") = None,
        approved_by: ProjectOpt("approved by") = None,
    ) -> None:
        """Analyse every speed x surface, compare with the codes, print a summary.

        Exit status 0 pass (every requested provision compared and covering the DAF of
        the effects it covers), 1 fail (an allowance is exceeded by a valid result),
        2 bad input, 3 incomplete (a provision could not be compared: not applicable,
        included, only invalid results, a margin within the numerical error, or effects it
        covers that check.effect leaves uncompared).
        """
        from ..compare import incomplete_reasons
        from ..verdicts import EXIT_STATUS
        from ..workflow import run_case

        if report is not None and report.suffix.lower() in (".html", ".htm"):
            raise typer.BadParameter(
                f"{report} is an HTML name; --report writes PDF (use --html for HTML)",
                param_hint="--report")

        dirs = tuple(codes_dir or ())
        output.check_outputs(inputs=output.input_files(case, dirs), report=report, html=html,
                             json=json_out, csv=csv)
        # a bad --date (given, even without a report) or, for a report, a bad
        # SOURCE_DATE_EPOCH fails before computing
        if date is not None or report is not None or html is not None:
            from ..report.render import resolve_date

            resolve_date(date)
        c = output.load_case_file(case, codes_dirs=dirs)
        c = with_project(c, project=project, structure=structure, client=client,
                         document_number=document_number, revision=revision,
                         prepared_by=prepared_by, checked_by=checked_by,
                         approved_by=approved_by)
        result = run_case(c, codes_dirs=dirs)
        if json_out is not None:
            output.write_json(result.to_json_dict(), json_out)
        if csv is not None:
            output.write_frame_csv(result.summary_frame(), csv, "--csv")
        if report is not None or html is not None:
            output.write_reports(result, pdf=report, html=html, date=date)
        if "-" not in (json_out, csv):
            output.echo_line(c.title or case.name)
            typer.echo(_summary_table(result))
            if result.checks:
                typer.echo("")
                typer.echo("governing check per provision (valid rows only):")
                typer.echo(_governing_table(result))
            typer.echo(f"\nverdict: {result.verdict}")
            label = "why" if result.verdict == "incomplete" else "also not decided"
            for reason in incomplete_reasons(result.checks, result.case.check.codes,
                                             result.case.speeds_in_kmh):
                typer.echo(f"  {label}: {output.one_line(reason, _REASON_TEXT)}")
        for w in result.warnings:
            output.info(f"warning: {w}", quiet)
        output.info(
            f"analysis {result.timings['analysis']:.2f} s "
            f"(modes {result.resolution.modes}, time step "
            f"{result.resolution.time_step * 1e3:.2f} ms, "
            f"{result.resolution.frequency_points} frequency points)",
            quiet,
        )
        for p in (report, html, csv):
            if p is not None and str(p) != "-":
                output.info(f"wrote {p}", quiet)
        raise typer.Exit(EXIT_STATUS[result.verdict])

    @app.command()
    def info(
        case: Annotated[Path, typer.Argument(help="Case file (TOML).")],
        json_out: Annotated[
            str | None, typer.Option("--json", help="Write JSON to FILE or -.")
        ] = None,
    ) -> None:
        """Bridge frequencies, the static value of every load effect, vehicle modes and
        static axle loads (no analysis)."""
        from ..properties import bounce_text, case_properties

        output.check_outputs(inputs=output.input_files(case), json=json_out)
        c = output.load_case_file(case)
        props = case_properties(c)
        if json_out is not None:
            from ..case.objects import provenance

            output.write_json({**provenance(c), **props}, json_out)
            if json_out == "-":
                return
        b, v = props["bridge"], props["vehicle"]
        output.echo_line(c.title or str(case))
        typer.echo(f"bridge: {b['description']}, modes {b['modes']}")
        typer.echo("supports at " + ", ".join(f"{x:g}" for x in b["supports"]) + " m")
        typer.echo(
            output.table(
                ["mode", "frequency Hz", "omega rad/s", "damping"],
                [
                    [i + 1, f"{f:.3f}", f"{f * 6.283185307179586:.2f}", f"{z:.3f}"]
                    for i, (f, z) in enumerate(
                        zip(b["frequencies_hz"], b["damping_ratios"], strict=True)
                    )
                ],
            )
        )
        where = "mid-span" if len(b["spans"]) == 1 else "mid-span of span 1"
        typer.echo(
            f"static deflection {b['static_midspan_deflection'] * 1e3:.3f} mm, "
            f"moment {b['static_midspan_moment'] / 1e3:.1f} kN m ({where})"
        )
        # (the decimals of the line above, so that the same value reads the same: four
        # significant digits gave 1854 below 1853.7 and 385 beside 373.2)
        scale = {"m": (1e3, "mm", 3), "N m": (1e-3, "kN m", 1), "N": (1e-3, "kN", 1)}
        typer.echo(
            output.table(
                ["effect", "static value", "unit"],
                [
                    [name, f"{value * factor:.{decimals}f}", unit]
                    for name, value in b["effects"].items()
                    for factor, unit, decimals in [scale[b["effect_units"][name]]]
                ],
            )
        )
        if b["hogging_sections"]:  # the sense a provision takes their allowance in
            typer.echo("hogging (the larger static extreme; a provision takes the negative-"
                       f"moment rule): {', '.join(b['hogging_sections'])}")
        typer.echo(f"\nvehicle: {v['model']}, {len(v['static_axle_loads'])} axle(s)")
        typer.echo(
            output.table(
                ["vehicle mode", "frequency Hz", "omega rad/s"],
                [
                    [i + 1, f"{f:.3f}", f"{f * 6.283185307179586:.2f}"]
                    for i, f in enumerate(v["frequencies_hz"])
                ],
            )
        )
        typer.echo(
            output.table(
                ["axle", "name", "offset m", "static load kN"],
                [
                    [j + 1, name, f"{d:g}", f"{p / 1e3:.2f}"]
                    for j, (name, d, p) in enumerate(
                        zip(v["axle_labels"], v["axle_offsets"], v["static_axle_loads"],
                            strict=True)
                    )
                ],
            )
        )
        which = bounce_text(v)
        typer.echo(f"vehicle-to-bridge frequency ratio {props['frequency_ratio']:.3f}"
                   + (f" (body bounce: {which})" if which else ""))

    @app.command()
    def verify(
        case: Annotated[Path, typer.Argument(help="Case file (TOML).")],
        monte_carlo: Annotated[
            int | None, typer.Option(
                "--monte-carlo", parser=params.Count(10, 100000), metavar="INTEGER",
                help="Ensemble size N, 10 to 100000 (default: the smallest that resolves "
                     "10 % over the points compared, e.g. 638 for Example 1).")
        ] = None,
        seed: Annotated[int, params.seed_option("Seed of the random phases (reported).")
                        ] = 12345,
        speed: Annotated[
            float | None,
            typer.Option(
                parser=params.Finite("m/s", 0.01, 150.0), metavar="FLOAT",
                help="Speed to verify [m/s], 0.01 to 150 (default: the case's highest).",
            ),
        ] = None,
        speed_kmh: Annotated[
            float | None,
            typer.Option(
                "--speed-kmh", parser=params.Finite("km/h", 0.036, 540.0), metavar="FLOAT",
                help="Speed to verify [km/h] (instead of --speed).",
            ),
        ] = None,
        json_out: Annotated[
            str | None, typer.Option("--json", help="Write JSON to FILE or -.")
        ] = None,
        quiet: Annotated[bool, typer.Option("--quiet", "-q",
                                            help="No progress or diagnostics.")] = False,
    ) -> None:
        """Spectral sigma against a seeded Monte Carlo time-domain ensemble.

        Exit status 0 when every compared sigma agrees with the ensemble's within z
        standard errors (z = 3, or more when many points are compared: a 1 % chance of a
        false alarm over all of them) and that band is at most 10 % wide, 1 when one does
        not agree, 2 on bad input (an ensemble estimated to run longer than 30 min
        included, refused before it runs), 3 when nothing could be compared or the band
        is wider than 10 % (too few samples to decide agreement).
        """
        from ..verification import verify_case

        if speed is not None and speed_kmh is not None:
            raise typer.BadParameter("give --speed [m/s] or --speed-kmh [km/h], not both",
                                     param_hint="--speed-kmh")
        if speed_kmh is not None:
            speed = speed_kmh / 3.6
        output.check_outputs(inputs=output.input_files(case), json=json_out)
        c = output.load_case_file(case)
        from ..case.cost import check_ensemble_cost

        # without --monte-carlo, a refusal names the default and why it is so big
        option = ("--monte-carlo" if monte_carlo is not None else
                  "the default ensemble (the smallest that resolves 10 %), --monte-carlo")
        with output.progress_bar(quiet, "Monte Carlo") as update:
            report = verify_case(
                c,
                n_samples=monte_carlo,
                seed=seed,
                speed=speed,
                progress=(lambda done, total: update("ensemble", done, total)) if update else None,
                # the cost guard, before the ensemble is integrated (the spectral crossing
                # that counts the default's points comes first, once)
                before_ensemble=lambda n: check_ensemble_cost(c, n, speed, option=option),
            )
        if json_out is not None:
            from ..case.objects import provenance

            output.write_json({**provenance(c), **report.to_dict()}, json_out)
        if json_out != "-":
            typer.echo(
                f"Monte Carlo check at {report['speed']:g} m/s, N = {report['n_samples']}, "
                f"seed = {report['seed']}, unit roughness coefficient scaled to "
                f"Sd = {report['roughness_coefficient']:.3g} m^3"
            )
            typer.echo(
                output.table(
                    [
                        "quantity",
                        "unit",
                        "front at m",
                        "spectral sigma",
                        "ensemble sigma",
                        "ratio",
                        # the band is z standard errors of the ensemble sigma, z as in
                        # the JSON's standard_errors (3 or more, see verification.py)
                        f"band ({report['standard_errors']:.2f} SE)",
                        "agree",
                    ],
                    [
                        [
                            p["quantity"],
                            p["unit"],
                            f"{p['position']:.2f}",
                            f"{p['spectral']:.4g}",
                            f"{p['ensemble']:.4g}",
                            f"{p['ratio']:.4f}",
                            f"±{p['band']:.4f}",
                            "yes" if p["agree"] else "NO",
                        ]
                        for p in report["points"]
                    ],
                )
            )
            said = ("yes" if report["decided"] else "not decided") if report["agree"] else "no"
            typer.echo(
                f"\nagree: {said} "
                f"(spectral {report['spectral_seconds']:.3f} s, "
                f"ensemble {report['ensemble_seconds']:.2f} s)"
            )
            if report["note"]:
                typer.echo(f"note: {report['note']}")
        if not report["decided"]:
            raise typer.Exit(3)
        raise typer.Exit(0 if report["agree"] else 1)
