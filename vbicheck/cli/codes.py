"""``vbicheck codes list | show ID | daf ID``: command-line queries of the code provisions."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any

import typer

from . import output

codes_app = typer.Typer(no_args_is_help=True, add_completion=False, rich_markup_mode=None,
                        help="Query the design-code provisions (codes/ and --codes-dir).")

CodesDirOption = Annotated[
    list[Path] | None,
    typer.Option("--codes-dir", help="Extra folder of provision files (may be repeated)."),
]
JsonFlag = Annotated[bool, typer.Option("--json", help="Print JSON instead of text.")]

# sample values of each variable for the small table of `codes show` (SI units)
_SAMPLES: dict[str, tuple[float, ...]] = {
    "none": (0.0,),
    "frequency": (1.0, 1.5, 2.0, 3.0, 4.0, 4.5, 5.0, 6.0, 8.0, 10.0, 15.0),
    "span": (3.0, 5.0, 10.0, 20.0, 30.0, 40.0, 60.0, 100.0),
    "axles": (1, 2, 3, 4),
    "joint_distance": (0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0),
}
_OPTION = {"frequency": "--frequency", "span": "--span", "axles": "--axles",
           "joint_distance": "--distance"}


def _dirs(codes_dir: list[Path] | None) -> tuple[Path, ...]:
    return tuple(codes_dir or ())


def number(x: float) -> str:
    """A DAF as one short number (6 significant digits, no trailing zeros)."""
    return f"{x:.6g}"


def _kwargs(name: str, x: float) -> dict[str, Any]:
    key = {"frequency": "frequency", "span": "span", "axles": "n_axles",
           "joint_distance": "joint_distance"}.get(name)
    return {key: int(x) if name == "axles" else x} if key else {}


def value_table(p) -> list[dict[str, Any]]:
    """Sample values of a provision: variable (SI and own unit), quantity, DAF, status."""
    from ..errors import NotApplicableError

    rows = []
    for x in _SAMPLES[p.variable.name]:
        rec: dict[str, Any] = {"x": x}
        try:
            xv = p.variable_value(**_kwargs(p.variable.name, x))
            rec["x_own_unit"] = xv
            rec["value"] = p.value(xv)
            rec["daf"] = p.quantity.to_daf(rec["value"])
            rec["status"] = p.status_at(xv)
        except NotApplicableError:
            rec.update(value=None, daf=None, status="not applicable")
        rows.append(rec)
    return rows


def _show_text(p) -> str:
    lines = [f"{p.id}: {p.code} ({p.edition})",
             f"citation:     {p.citation}",
             f"file:         {p.path}",
             f"applies to:   load model: {p.applies_to.load_model}",
             f"              load effect: {p.applies_to.load_effect}",
             f"              limit state: {p.applies_to.limit_state}",
             f"quantity:     {p.quantity.describe()}"]
    if p.variable.name == "none":
        lines.append("variable:     none")
    else:
        lines.append(f"variable:     {p.variable.symbol} [{p.variable.unit}], "
                     f"{p.variable.description}")
    lines.append(f"rule:         {p.describe_rule()}")
    if p.valid is not None:
        v = p.valid.describe(p.variable.symbol, p.variable.unit)
        lines.append(f"valid range:  {v}; outside it not applicable, never extrapolated"
                     + (f" ({p.valid.reason})" if p.valid.reason else ""))
    lines.append(f"status:       {p.status}")
    for r in p.status_ranges:
        lines.append(f"              {r.min:g} < {p.variable.symbol} < {r.max:g} "
                     f"{p.variable.unit}: {r.status} ({r.note})")
    lines.append(f"source:       {p.source.transcribed_from}")
    lines.append(f"reference:    {p.source.reference}")
    if p.source.notes:
        lines.append(f"notes:        {p.source.notes}")
    if not p.included:
        lines.append("")
        rows = value_table(p)
        if p.variable.name == "none":
            headers = [f"{p.quantity.symbol} [{p.quantity.unit}]", "DAF"]
            table_rows = [[number(r["value"]), number(r["daf"])] for r in rows]
        else:
            si = {"frequency": "Hz", "span": "m", "axles": "axles", "joint_distance": "m"}[
                p.variable.name]
            headers = [f"{p.variable.symbol} [{si}]"]
            own = p.variable.unit != si
            if own:
                headers.append(f"{p.variable.symbol} [{p.variable.unit}]")
            headers += [f"{p.quantity.symbol} [{p.quantity.unit}]", "DAF", "status"]
            table_rows = []
            for r in rows:
                row = [f"{r['x']:g}"]
                if own:
                    row.append(f"{r['x_own_unit']:.4g}" if r.get("x_own_unit") is not None
                               else "-")
                row += ["-" if r["value"] is None else f"{r['value']:.4g}",
                        "-" if r["daf"] is None else f"{r['daf']:.4f}", r["status"]]
                table_rows.append(row)
        lines.append(output.table(headers, table_rows))
    return "\n".join(lines)


@codes_app.command("list")
def list_(codes_dir: CodesDirOption = None, json_out: JsonFlag = False) -> None:
    """Every provision: id, code, edition, variable, status."""
    from ..provisions import load_provisions

    provs = load_provisions(_dirs(codes_dir))
    if json_out:
        output.write_json([{"id": p.id, "code": p.code, "edition": p.edition,
                            "variable": p.variable.label(), "quantity": p.quantity.kind,
                            "status": p.status, "citation": p.citation, "path": p.path}
                           for p in provs.values()], "-")
        return
    typer.echo(_text_table(["id", "code", "edition", "variable", "status"],
                           [[p.id, p.code, p.edition, p.variable.label(), p.status]
                            for p in provs.values()]))


def _text_table(headers: list[str], rows: list[list[str]]) -> str:
    """A left-aligned table of text (editions like "2004" are text, not numbers)."""
    cells = [headers, *rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(headers))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


@codes_app.command("show")
def show(provision_id: Annotated[str, typer.Argument(metavar="ID", help="Provision id.")],
         codes_dir: CodesDirOption = None, json_out: JsonFlag = False) -> None:
    """Everything in a provision file, its citation and a small table of values."""
    from ..provisions import get_provision

    p = get_provision(provision_id, _dirs(codes_dir))
    if json_out:
        d = p.to_dict()
        d["values"] = [] if p.included else value_table(p)
        output.write_json(d, "-")
        return
    typer.echo(_show_text(p))


@codes_app.command("daf")
def daf(
    provision_id: Annotated[str, typer.Argument(metavar="ID", help="Provision id.")],
    frequency: Annotated[float | None, typer.Option(
        "--frequency", help="Bridge fundamental frequency [Hz].")] = None,
    span: Annotated[float | None, typer.Option("--span", help="Span [m].")] = None,
    axles: Annotated[int | None, typer.Option("--axles", help="Number of axles.")] = None,
    distance: Annotated[float | None, typer.Option(
        "--distance", help="Distance of the section from an expansion joint [m].")] = None,
    codes_dir: CodesDirOption = None,
    json_out: JsonFlag = False,
) -> None:
    """The code's DAF (1 + increment, or the factor) for a bridge: one number.

    A provision outside its valid range is an error (exit 2), never extrapolated; one
    that includes the amplification in its load model prints "included".
    """
    from ..errors import InputError
    from ..provisions import get_provision

    p = get_provision(provision_id, _dirs(codes_dir))
    given = {"frequency": frequency, "span": span, "axles": axles, "joint_distance": distance}
    for name, val in given.items():
        if val is not None and isinstance(val, float) and not math.isfinite(val):
            raise InputError(f"{_OPTION[name]} {val}: must be a finite number")
    need = p.variable.name
    if need not in ("none",) and not p.included and given[need] is None:
        raise InputError(f"{p.id} depends on the {p.variable.description} "
                         f"{p.variable.symbol}: give {_OPTION[need]} "
                         f"({'m' if need in ('span', 'joint_distance') else p.variable.unit})")
    if p.included:
        reason = (f"dynamic amplification is included in {p.applies_to.load_model}; "
                  "there is no separate factor")
        if json_out:
            output.write_json({"id": p.id, "citation": p.citation, "status": p.status,
                               "daf": None, "verdict": "included", "reason": reason}, "-")
        else:
            typer.echo("included")
            output.info(f"{p.id}: {reason}")
        return
    value = p.daf(frequency=frequency, span=span, n_axles=axles, joint_distance=distance)
    if json_out:
        x = p.variable_value(frequency=frequency, span=span, n_axles=axles,
                             joint_distance=distance)
        var = None if x is None else {"name": need, "symbol": p.variable.symbol,
                                      "unit": p.variable.unit, "value": x}
        output.write_json({"id": p.id, "citation": p.citation, "status": p.status_at(x),
                           "quantity": p.quantity.kind, "symbol": p.quantity.symbol,
                           "unit": p.quantity.unit, "value": p.value(x), "daf": value,
                           "variable": var}, "-")
        return
    typer.echo(number(value))


def register(app: typer.Typer) -> None:
    """Add ``vbicheck codes ...`` to the main app."""
    app.add_typer(codes_app, name="codes")
