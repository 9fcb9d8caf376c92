"""``vbicheck run``, ``info`` and ``verify``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from . import output


def _summary_table(result) -> str:
    rows = []
    for r in result.rows:
        rows.append(
            [
                f"{r.speed:g}",
                r.surface,
                f"{r.daf:.3f}",
                f"{r.daf_moment:.3f}",
                " ".join(f"{d:.3f}" for d in r.dlc),
                f"{r.max_rms_deflection * 1e3:.2f}",
                f"{r.error.get('daf', float('nan')):.1e}" if r.error else "-",
                "LIFT-OFF" if r.lift_off else "",
            ]
        )
    return output.table(
        [
            "speed m/s",
            "surface",
            "DAF",
            "DAF moment",
            "DLC (axles)",
            "max RMS defl. mm",
            "DAF error",
            "",
        ],
        rows,
    )


def _checks_table(result) -> str:
    rows = []
    for c in result.checks:
        allowance = "-" if c.allowance is None else f"{c.allowance:.3f}"
        margin = "-" if c.margin is None else f"{c.margin:+.3f}"
        rows.append(
            [
                c.code,
                c.effect,
                f"{c.speed:g}",
                c.surface,
                allowance,
                f"{c.daf:.3f}",
                margin,
                c.verdict,
            ]
        )
    return output.table(
        ["code", "effect", "speed", "surface", "allowance", "DAF", "margin", "verdict"], rows
    )


def register(app: typer.Typer) -> None:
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
    ) -> None:
        """Analyse every speed x surface, compare with the codes, print a summary.

        Exit status 0 when every code allowance covers the computed DAF, 1 when
        at least one is exceeded, 2 on bad input.
        """
        from ..case import load_case
        from ..workflow import run_case

        dirs = tuple(codes_dir or ())
        output.one_stdout(json=json_out, csv=csv)
        output.check_outputs(inputs=output.input_files(case, dirs), report=report, html=html,
                             json=json_out, csv=csv)
        if report is not None or html is not None:  # a bad date fails before computing
            from ..report.render import resolve_date

            resolve_date(date)
        c = output.printable_source(load_case(case, codes_dirs=dirs))
        result = run_case(c, codes_dirs=dirs)
        if json_out is not None:
            output.write_json(result.to_json_dict(), json_out)
        if csv is not None:
            output.write_frame_csv(result.summary_frame(), csv, "--csv")
        if report is not None or html is not None:
            output.write_reports(result, pdf=report, html=html, date=date)
        if "-" not in (json_out, csv):
            output.echo(f"{c.title or case.name}")
            typer.echo(_summary_table(result))
            if result.checks:
                typer.echo("")
                typer.echo(_checks_table(result))
            typer.echo(f"\nverdict: {result.verdict}")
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
        raise typer.Exit(0 if result.verdict == "pass" else 1)

    @app.command()
    def info(
        case: Annotated[Path, typer.Argument(help="Case file (TOML).")],
        json_out: Annotated[
            str | None, typer.Option("--json", help="Write JSON to FILE or -.")
        ] = None,
    ) -> None:
        """Bridge frequencies, static deflection, vehicle modes and static axle loads."""
        from ..case import load_case
        from ..properties import case_properties

        output.check_outputs(inputs=output.input_files(case), json=json_out)
        c = load_case(case)
        props = case_properties(c)
        if json_out is not None:
            output.write_json(props, json_out)
            if json_out == "-":
                return
        b, v = props["bridge"], props["vehicle"]
        output.echo(c.title or str(case))
        typer.echo(f"bridge: span {b['span']:g} m, modes {b['modes']}")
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
        typer.echo(
            f"static mid-span deflection {b['static_midspan_deflection'] * 1e3:.3f} mm, "
            f"moment {b['static_midspan_moment'] / 1e3:.1f} kN m"
        )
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
                ["axle", "offset m", "static load kN"],
                [
                    [j + 1, f"{d:g}", f"{p / 1e3:.2f}"]
                    for j, (d, p) in enumerate(
                        zip(v["axle_offsets"], v["static_axle_loads"], strict=True)
                    )
                ],
            )
        )
        typer.echo(f"vehicle-to-bridge frequency ratio {props['frequency_ratio']:.3f}")

    @app.command()
    def verify(
        case: Annotated[Path, typer.Argument(help="Case file (TOML).")],
        monte_carlo: Annotated[
            int, typer.Option("--monte-carlo", min=10, max=100000, help="Ensemble size N.")
        ] = 400,
        seed: Annotated[int, typer.Option(help="Seed of the random phases (reported).")] = 12345,
        speed: Annotated[
            float | None,
            typer.Option(
                min=0.01,
                max=150.0,
                help="Speed to verify [m/s], 0.01 to 150 (default: the case's highest).",
            ),
        ] = None,
        json_out: Annotated[
            str | None, typer.Option("--json", help="Write JSON to FILE or -.")
        ] = None,
        quiet: Annotated[bool, typer.Option("--quiet", "-q")] = False,
    ) -> None:
        """Spectral sigma against a seeded Monte Carlo time-domain ensemble.

        Exit status 0 when every compared sigma agrees within three standard
        errors of the ensemble, 1 otherwise.
        """
        from ..case import load_case
        from ..verification import verify_case

        output.check_outputs(inputs=output.input_files(case), json=json_out)
        c = load_case(case)
        output.check_ensemble_cost(c, monte_carlo, seed, speed)
        with output.progress_bar(quiet, "Monte Carlo") as update:
            report = verify_case(
                c,
                n_samples=monte_carlo,
                seed=seed,
                speed=speed,
                progress=(lambda done, total: update("ensemble", done, total)) if update else None,
            )
        if json_out is not None:
            output.write_json(report, json_out)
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
                        "front at m",
                        "spectral sigma",
                        "ensemble sigma",
                        "ratio",
                        "3 SE band",
                        "agree",
                    ],
                    [
                        [
                            p["quantity"],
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
            typer.echo(
                f"\nagree: {'yes' if report['agree'] else 'no'} "
                f"(spectral {report['spectral_seconds']:.3f} s, "
                f"ensemble {report['ensemble_seconds']:.2f} s)"
            )
        raise typer.Exit(0 if report["agree"] else 1)
