"""``vbicheck vehicles list | show ID``: the library of published vehicle models."""

from __future__ import annotations

import textwrap
from typing import Annotated, Any

import typer

from . import output

vehicles_app = typer.Typer(no_args_is_help=True, add_completion=False, rich_markup_mode=None,
                           help="The library of published vehicle models (use one with "
                                "[vehicle] preset = \"ID\").")
JsonFlag = Annotated[bool, typer.Option("--json", help="Print JSON instead of text.")]


def describe(pid: str) -> dict[str, Any]:
    """A library vehicle with what vbicheck computes from it: static axle loads [N],
    natural frequencies on a rigid road [Hz], axle positions [m] and labels."""
    from pydantic import TypeAdapter

    from ..core import vehicle as vm
    from ..vehicles import library, registry

    p = library.preset(pid, "ID")
    v = registry.build_vehicle(TypeAdapter(registry.VehicleModel).validate_python(p.table))
    loads = vm.static_axle_loads(v)
    d = p.data
    return {
        "id": d.id, "name": d.name, "model": v.model, "description": d.description,
        # the static loads' sum over g, rid of its round-off (5749.999999999999 for 5750 kg
        # printed 5.7 t)
        "axles": v.n_axles, "total_mass": round(float(loads.sum() / vm.GRAVITY), 6),
        "axle_labels": list(v.labels), "axle_positions": list(v.axle_offsets),
        "static_axle_loads": loads.tolist(),
        "frequencies_hz": registry.natural_frequencies_hz(v).tolist(),
        "source": d.source.model_dump(),
        "expected": d.expected.model_dump(exclude_none=True) if d.expected else None,
        "vehicle": p.table, "file": p.path.name,
    }


@vehicles_app.command("list")
def list_(json_out: JsonFlag = False) -> None:
    """Every library vehicle: id, model, axles, mass, status and mark."""
    from ..vehicles import library

    rows = [describe(pid) for pid in library.presets()]
    if json_out:
        output.write_json(rows, "-")
        return
    typer.echo(output.table(
        ["id", "model", "axles", "mass [t]", "status", "mark"],
        [[r["id"], r["model"], str(r["axles"]), f"{r['total_mass'] / 1e3:.1f}",
          r["source"]["status"], f"[{r['source']['mark']}]"] for r in rows]))
    typer.echo("\nvbicheck vehicles show ID prints the source; use one in a case with "
               "[vehicle] preset = \"ID\" (keys beside it override).")


def _wrap(label: str, text: str) -> list[str]:
    lines = textwrap.wrap(text, 88 - 14) or [""]
    return [f"{label:<14}{lines[0]}"] + [" " * 14 + t for t in lines[1:]]


@vehicles_app.command("show")
def show(vehicle_id: Annotated[str, typer.Argument(metavar="ID", help="Library id.")],
         json_out: JsonFlag = False) -> None:
    """A library vehicle: its citation, where the values come from, what was derived, the
    axles with their static loads and the natural frequencies."""
    d = describe(vehicle_id)
    if json_out:
        output.write_json(d, "-")
        return
    s = d["source"]
    lines = [f"{d['id']}: {d['name']}", *_wrap("model:", f"{d['model']}, {d['axles']} axles, "
                                                       f"{d['total_mass'] / 1e3:.2f} t"),
             *_wrap("", d["description"]), *_wrap("citation:", s["citation"]),
             *_wrap("values from:", s["values_from"]),
             *_wrap("status:", f"{s['status']} [{s['mark']}]")]
    for i, text in enumerate(s["derived"]):
        lines += _wrap("derived:" if i == 0 else "", text)
    if s["notes"]:
        lines += _wrap("notes:", s["notes"])
    lines += ["", output.table(["axle", "position [m]", "static load [kN]"],
                               [[lab, f"{x:.3f}", f"{p / 1e3:.2f}"] for lab, x, p in
                                zip(d["axle_labels"], d["axle_positions"],
                                    d["static_axle_loads"], strict=True)]), ""]
    lines += _wrap("frequencies:", ", ".join(f"{f:.5g}" for f in d["frequencies_hz"]) +
                   " Hz (undamped, rigid road)")
    if d["expected"]:
        lines += _wrap("expected:", d["expected"]["basis"])
    lines += ["", f'use it:       [vehicle] preset = "{d["id"]}"']
    typer.echo("\n".join(lines))


def register(app: typer.Typer) -> None:
    app.add_typer(vehicles_app, name="vehicles")
