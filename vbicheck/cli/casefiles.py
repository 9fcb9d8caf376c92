"""``vbicheck init`` (a commented template case) and ``vbicheck schema`` (the JSON Schema)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

_HEAD = '''\
# vbicheck case file ({model}). Units are SI unless a key's name says otherwise.
# Check it before you submit:  vbicheck info case.toml   (frequencies, static loads)
# Run it:                      vbicheck run case.toml
# The JSON Schema of this format: vbicheck schema
title = "{title}"

[bridge]                       # simply supported beam
span = 40.0                    # m
mass_per_length = 12000.0      # kg/m
flexural_rigidity = 1.275e11   # EI in N m^2 (127500 MN m^2): f1 = 3.2 Hz with the above
damping_ratio = 0.02           # of critical, every mode (or one value per mode)
# modes = 5                    # bending modes; default: chosen from the frequencies in play

'''

_TAIL = '''
[surface]                      # road roughness, one-sided PSD G = Sd (Omega / 1 rad/m)^-waviness
classes = ["smooth", "very-good", "good", "average", "poor"]
# the paper's Table 1 classes as above, or ISO 8608 "iso-A" ... "iso-H"; or explicit values:
# roughness_coefficients = [2.0e-6]     # Sd in m^3 (= m^2 / (rad/m))
class_value = "upper"          # which value of a class band: "upper" (paper), "mean", "lower"
band = [0.06, 18.0]            # rad/m, low < high
waviness = 2.0

[analysis]
speeds = [15.0, 25.0, 35.0]    # m/s (or speeds_kmh = [54.0, 90.0, 126.0])
peak_factor = 1.0              # DAF = max(deterministic + peak_factor * sigma) / static
axle_roughness = "same-track"  # "same-track" (rear axle follows the front) | "independent" (paper)
start = "stationary"           # "stationary" | "rest" (paper: from rest approach_length before)
# approach_length = 40.0       # m, with start = "rest" only (a stationary start warns of it)

[check]
codes = ["aashto-lrfd", "as5100.2-2017-m1600", "sia160"]   # provision ids: vbicheck codes list
                               # (global-effect provisions; as5100.2 is W80/A160, local effects)
effect = "auto"                # "auto": each provision against the effects it covers |
                               # "deflection" (the paper's comparison) | "moment" | "both"
'''

def template(vehicle: str = "half-car") -> str:
    """The commented template case for a vehicle model (its table from
    :mod:`vbicheck.vehicles.templates`: no schema, no core to import)."""
    from ..vehicles import templates

    table = templates.template(vehicle)  # an InputError naming the models if unknown
    return _HEAD.format(model=vehicle, title=templates.title(vehicle)) + table + _TAIL


Vehicle = Annotated[str, typer.Option(
    "--vehicle", help="Vehicle model: sprung-mass, quarter-car, half-car, rigid-truck or "
                      "tractor-semitrailer (a library vehicle: preset = \"ID\", see "
                      "`vbicheck vehicles list`).")]
TemplateOut = Annotated[Path | None, typer.Option(
    "--output", "-o", help="Write the template here (default, or -: stdout).")]
Force = Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")]
SchemaOut = Annotated[Path | None, typer.Option(
    "--output", "-o", help="Write the schema here (default: stdout).")]


def schema_text() -> str:
    """The JSON Schema of case files as text: the generated file shipped in the package
    (equal to the models', a test keeps it so), or from the models if it is missing."""
    from ..resources import case_schema_file

    try:
        return case_schema_file().read_text(encoding="utf-8")
    except OSError:
        from ..case.schema import json_schema_text

        return json_schema_text()


def _refuse_existing(path: Path, force: bool) -> None:
    """Never replace a file (a case file, say) without --force."""
    from ..errors import InputError

    if path.is_dir():
        raise InputError(f"--output {path}: is a folder; give a file name")
    if (path.exists() or path.is_symlink()) and not force:
        raise InputError(f"--output {path}: the file exists; choose another name or add "
                         "--force")


def write_atomic(path: Path, text: str, option: str) -> None:
    from ..safeio import write_atomic as write

    write(path, text, option)


def register(app: typer.Typer) -> None:
    @app.command()
    def init(
        vehicle: Vehicle = "half-car",
        output_file: TemplateOut = None,
        force: Force = False,
    ) -> None:
        """Write a commented template case file that loads and runs as it is."""
        text = template(vehicle)
        if output_file is None or str(output_file) == "-":  # as schema: - is standard output
            typer.echo(text, nl=False)
            return
        _refuse_existing(output_file, force)
        write_atomic(output_file, text, "--output")
        typer.echo(f"wrote {output_file} ({vehicle}); check it with `vbicheck info "
                   f"{output_file}`", err=True)

    @app.command()
    def schema(
        output_file: SchemaOut = None,
        force: Force = False,
    ) -> None:
        """Print the JSON Schema of case files (validate a submission before submitting)."""
        text = schema_text()
        if output_file is None or str(output_file) == "-":
            typer.echo(text, nl=False)
            return
        _refuse_existing(output_file, force)
        write_atomic(output_file, text, "--output")
