"""``vbicheck init`` (a commented template case) and ``vbicheck schema`` (the JSON Schema)."""

from __future__ import annotations

import json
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
peak_factor = 1.0              # DAF = max(|deterministic| + peak_factor * sigma) / static
axle_roughness = "same-track"  # "same-track" (rear axle follows the front) | "independent" (paper)
start = "stationary"           # "stationary" | "rest" (paper: from rest approach_length before)
approach_length = 40.0         # m, used with start = "rest"

[check]
codes = ["aashto-lrfd", "as5100.2", "sia160"]   # provision ids: vbicheck codes list
effect = "deflection"          # DAF compared: "deflection" (paper) | "moment" | "both"
'''

def template(vehicle: str = "half-car") -> str:
    """The commented template case for a vehicle model (its table from the registry)."""
    from ..vehicles import registry

    table = registry.template(vehicle)  # an InputError naming the models if unknown
    return _HEAD.format(model=vehicle, title=registry.title(vehicle)) + table + _TAIL


Vehicle = Annotated[str, typer.Option(
    "--vehicle", help="Vehicle model: sprung-mass, quarter-car, half-car, rigid-truck or "
                      "tractor-semitrailer (a library vehicle: preset = \"ID\", see "
                      "`vbicheck vehicles list`).")]
TemplateOut = Annotated[Path | None, typer.Option(
    "--output", "-o", help="Write the template here (default: stdout).")]
Force = Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")]
SchemaOut = Annotated[Path | None, typer.Option(
    "--output", "-o", help="Write the schema here (default: stdout).")]


def register(app: typer.Typer) -> None:
    @app.command()
    def init(
        vehicle: Vehicle = "half-car",
        output_file: TemplateOut = None,
        force: Force = False,
    ) -> None:
        """Write a commented template case file that loads and runs as it is."""
        from ..errors import InputError

        text = template(vehicle)
        if output_file is None:
            typer.echo(text, nl=False)
            return
        if output_file.exists() and not force:
            raise InputError(f"--output {output_file}: the file exists; choose another name "
                             "or add --force")
        try:
            output_file.write_text(text, encoding="utf-8")
        except OSError as exc:
            raise InputError(f"--output {output_file}: cannot write the file "
                             f"({exc.strerror})") from None
        typer.echo(f"wrote {output_file} ({vehicle}); check it with `vbicheck info "
                   f"{output_file}`", err=True)

    @app.command()
    def schema(
        output_file: SchemaOut = None,
    ) -> None:
        """Print the JSON Schema of case files (validate a submission before submitting)."""
        from ..case import json_schema
        from ..errors import InputError

        text = json.dumps(json_schema(), indent=2, ensure_ascii=False) + "\n"
        if output_file is None:
            typer.echo(text, nl=False)
            return
        try:
            output_file.write_text(text, encoding="utf-8")
        except OSError as exc:
            raise InputError(f"--output {output_file}: cannot write the file "
                             f"({exc.strerror})") from None
