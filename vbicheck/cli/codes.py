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



def _dirs(codes_dir: list[Path] | None) -> tuple[Path, ...]:
    return tuple(codes_dir or ())


def number(x: float) -> str:
    """A DAF as one short number (6 significant digits, no trailing zeros)."""
    return f"{x:.6g}"


def _kwargs(name: str, x: float) -> dict[str, Any]:
    from ..quantities import VARIABLES

    key = VARIABLES[name].keyword
    return {key: int(x) if name == "axles" else x} if key else {}


def superseded_warning(p) -> str:
    """One line saying that ``p`` is of a superseded edition ("" when it is current)."""
    if not p.superseded_by:
        return ""
    where = f" ({p.superseded_note})" if p.superseded_note else ""
    return (f"warning: {p.id} ({p.code}, {p.edition}) is superseded by {p.superseded_by}"
            f"{where}")


def value_table(p) -> list[dict[str, Any]]:
    """Sample values of a provision: variable (SI and own unit), quantity, DAF, status."""
    from ..errors import NotApplicableError

    rows = []
    for x in p.variable.spec.samples:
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


def _show_text(p, dirs=()) -> str:
    from ..provisions import global_use, needs_verification

    a = p.applies_to
    lines = [f"{p.id}: {p.code} ({p.edition})",
             f"citation:     {p.citation}"]
    if p.superseded_by:
        lines.append(f"superseded:   by {p.superseded_by}"
                     + (f" ({p.superseded_note})" if p.superseded_note else ""))
    lines += [f"file:         {p.path}",
              f"applies to:   load model: {a.load_model}",
              f"              load effect: {a.load_effect}",
              f"              limit state: {a.limit_state}",
              f"effects:      {', '.join(a.effects) or 'not stated (format 1 file)'}; "
              f"{a.scope} effects; {a.effects_status}"
              + (f" ({a.effects_source})" if a.effects_source else ""),
              f"quantity:     {p.quantity.describe()}"]
    if p.scope == "local":  # as `vbicheck run` treats it
        lines.insert(-1, "              `vbicheck run` compares it with no global effect of a "
                         "span under check.effect = 'auto', and passes none under another "
                         f"effect; {global_use(p, dirs)}")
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
    for i, r in enumerate(p.per_effect):
        take = f"not evaluated: {r.reason}" if r.take == "none" else f"take {r.take}"
        lines.append(f"{'per effect:' if i == 0 else '':14}{', '.join(r.effects)}: {take}; "
                     f"{r.status} ({r.source})")
    lines.append(f"status:       {p.status}"
                 + (f" [{p.source.mark}]" if p.source.mark else ""))
    for r in p.status_ranges:
        lines.append(f"              {r.min:g} < {p.variable.symbol} < {r.max:g} "
                     f"{p.variable.unit}: {r.status} ({r.note})")
    if needs_verification(p.status):
        lines.append("              verify against the code text before signing")
    lines.append(f"source:       {p.source.transcribed_from}")
    if p.source.confidence:
        lines.append(f"confidence:   {p.source.confidence}")
    if p.source.reference:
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
            si = p.variable.spec.si_unit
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
    """Every provision: id, code, edition, variable, effects, scope, status, superseded_by.

    Provisions of superseded editions are listed with a warning on stderr.
    """
    from ..provisions import load_provisions

    provs = load_provisions(_dirs(codes_dir))
    old = [p for p in provs.values() if p.superseded_by]
    if json_out:
        output.write_json([{"id": p.id, "code": p.code, "edition": p.edition,
                            "variable": p.variable.label(), "quantity": p.quantity.kind,
                            "effects": list(p.effects), "scope": p.scope,
                            "status": p.status, "superseded_by": p.superseded_by or None,
                            "citation": p.citation, "path": p.path}
                           for p in provs.values()], "-")
    else:
        typer.echo(_text_table(
            ["id", "code", "edition", "variable", "effects", "scope", "status",
             "superseded_by"],
            [[p.id, p.code, p.edition, p.variable.label(), ",".join(p.effects) or "-",
              p.scope, p.status, p.superseded_by or "-"] for p in provs.values()]))
    if old:
        output.info(f"warning: {len(old)} provisions are of superseded editions: "
                    + ", ".join(f"{p.id} (by {p.superseded_by})" for p in old))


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
    else:
        typer.echo(_show_text(p, _dirs(codes_dir)))
    if p.superseded_by:
        output.info(superseded_warning(p))


@codes_app.command("daf")
def daf(
    provision_id: Annotated[str, typer.Argument(metavar="ID", help="Provision id.")],
    frequency: Annotated[list[float] | None, typer.Option(
        "--frequency", metavar="HZ", help="Bridge natural frequency [Hz]; repeat for the further "
        "frequencies, fundamental first.")] = None,
    span: Annotated[list[float] | None, typer.Option(
        "--span", metavar="M",
        help="Span [m]; repeat for each span of a continuous bridge, from the left.")] = None,
    axles: Annotated[int | None, typer.Option(
        "--axles", help="Number of axles (with --effect: also the number on that effect's "
        "influence line, for a provision that takes it so).")] = None,
    distance: Annotated[float | None, typer.Option(
        "--distance", help="Distance of the section from an expansion joint [m].")] = None,
    effect: Annotated[str | None, typer.Option(
        "--effect", metavar="KIND:PLACE",
        help="Load effect <kind>:<place> (e.g. moment:support-2): the variable is taken"
        " as the code takes it for that effect. Without it: the fundamental frequency and "
        "the span.")] = None,
    codes_dir: CodesDirOption = None,
    json_out: JsonFlag = False,
) -> None:
    """The code's DAF (1 + increment, or the factor) for a bridge: one number.

    A provision outside its valid range is an error (exit 2), never extrapolated; one
    that includes the amplification in its load model prints "included".
    """
    from ..errors import InputError, NotApplicableError
    from ..provisions import evaluate, get_provision
    from ..provisions.evaluate import basis_text
    from ..quantities import VARIABLES, BridgeQuantities

    p = get_provision(provision_id, _dirs(codes_dir))
    given: dict[str, Any] = {"frequency": list(frequency or []), "span": list(span or []),
                             "axles": axles, "joint_distance": distance}
    _check_given(given)
    need = p.variable.name
    if need != "none" and not p.included and given[need] in (None, []):
        spec = VARIABLES[need]
        raise InputError(f"{p.id} depends on the {p.variable.description} "
                         f"{p.variable.symbol}: give {spec.option} ({spec.si_unit})")
    q = None if effect is None else BridgeQuantities(
        frequencies=tuple(given["frequency"]), spans=tuple(given["span"]), n_axles=axles,
        joint_distance=distance, axles_on_lines={} if axles is None else {effect: axles})
    if p.included:
        reason = (f"dynamic amplification is included in {p.applies_to.load_model}; "
                  "there is no separate factor")
        # the effect is checked (and whether the provision covers it said) all the same
        a = None if q is None else evaluate(p, q, str(effect))
        note = _with_global_use(p, a.note if a else "", _dirs(codes_dir))
        if note:
            output.info(f"note: {note}")
        if json_out:
            output.write_json(_daf_record(p, effect, status=p.status, verdict="included",
                                          reason=reason, covers=None if a is None else a.covers,
                                          note=note), "-")
        else:
            typer.echo("included")
            output.info(f"{p.id}: {reason}")
        _warn_unconfirmed(p, p.status)  # "included" is a statement of the code too
        _warn_superseded(p)
        return
    if q is not None:
        effect = str(effect)
        a = evaluate(p, q, effect)
        if a.value is None:
            hint = ""
            if a.reason.endswith("which is not given") and p.variable.name != "none":
                hint = f" (give it with {VARIABLES[p.variable.name].option}" + (
                    ", once per mode, the fundamental first)" if p.variable.name ==
                    "frequency" else ")")
            raise NotApplicableError(f"{p.id}: {effect}: {a.verdict}: {a.reason}{hint}")
        note = _with_global_use(p, a.note, _dirs(codes_dir))
        if note:
            output.info(f"note: {note}")
        sense = _sense_unknown(p, q, effect, a.value)
        if sense:
            output.info(f"warning: {sense}")
        if json_out:
            output.write_json(_daf_record(
                p, effect, status=a.status, daf=a.value, x=a.x, basis=a.basis,
                reason=a.reason, covers=a.covers,
                note="; ".join(t for t in (note, sense) if t)), "-")
        else:
            typer.echo(number(a.value))
        _warn_unconfirmed(p, a.status)
        _warn_superseded(p)
        return
    if len(given["span"]) > 1 and need == "span":
        raise InputError(f"--span given {len(given['span'])} times: say with --effect which "
                         "load effect the allowance is for (e.g. moment:support-2)")
    kw = {"frequency": (given["frequency"] or [None])[0], "span": (given["span"] or [None])[0],
          "n_axles": axles, "joint_distance": distance}
    value = p.daf(**kw)
    note = _with_global_use(p, "", _dirs(codes_dir))
    if json_out:
        x = p.variable_value(**kw)
        output.write_json(_daf_record(
            p, None, status=p.status_at(x), daf=value, x=x, note=note,
            basis="" if x is None else basis_text(p, x * p.variable.si_scale)), "-")
    else:
        typer.echo(number(value))
    if note:
        output.info(f"note: {note}")
    _warn_unconfirmed(p, p.status_at(p.variable_value(**kw)))
    _warn_superseded(p)


def _check_given(given: dict[str, Any]) -> None:
    """Every value given to ``codes daf`` checked, whether or not the provision uses it:
    one line naming the option, the value and what is allowed."""
    from ..errors import InputError
    from ..limits import MAX_SPAN, MIN_SPAN
    from ..quantities import VARIABLES

    for name, val in given.items():
        spec = VARIABLES[name]
        for v in val if isinstance(val, list) else [val]:
            if v is None:
                continue
            if name == "axles":
                if v < 1:
                    raise InputError(f"{spec.option} {v}: must be a whole number >= 1")
                continue
            if not math.isfinite(v) or (name in ("frequency", "span") and v <= 0) or (
                    name == "joint_distance" and v < 0):
                raise InputError(f"{spec.option} {v:g}: must be a finite number"
                                 + (" > 0" if name in ("frequency", "span") else " >= 0")
                                 + f" [{spec.si_unit}]")
            if name == "span" and not MIN_SPAN <= v <= MAX_SPAN:
                unit = "mm" if v > MAX_SPAN else "km"
                raise InputError(f"{spec.option} {v:g}: must be {MIN_SPAN:g} to {MAX_SPAN:g} "
                                 f"[m], as in a case file (is it in {unit}?)")
    f = given["frequency"]  # each a positive number now
    if any(b < a for a, b in zip(f, f[1:], strict=False)):
        raise InputError(f"--frequency {' '.join(f'{x:g}' for x in f)}: must be given in "
                         "increasing order, the fundamental first [Hz]")


def _with_global_use(p, note: str, dirs) -> str:
    """``note`` (the allowance's, or "") with, for a local-effect provision, what it is for
    and which provisions of its edition serve a span's global effects (`vbicheck run`
    does not compare it with them under check.effect = 'auto')."""
    if p.scope != "local":
        return note
    from ..provisions import global_use

    head = note or f"{p.id} is for local effects ({p.local_effects})"
    return f"{head}; {global_use(p, dirs)}"


def _sense_unknown(p, q, effect: str, value: float) -> str:
    """Why the value of a section's moment on a continuous bridge may not be the one: a
    hogging moment takes the provision's negative-moment rule (that of the moment over
    the nearest interior support), and without an analysis the sense is not known. "" when
    the sense does not change the value (or the effect is no section's moment)."""
    import dataclasses

    from ..provisions import evaluate
    from ..quantities import parse_effect

    eff = parse_effect(effect)
    if eff.kind != "moment" or eff.place != "x" or len(q.spans) < 2:
        return ""
    hog = evaluate(p, dataclasses.replace(q, hogging_sections=frozenset({str(eff)})), effect)
    if hog.value == value:
        return ""
    other = (number(hog.value) if hog.value is not None
             else f"{hog.verdict} ({hog.reason})")
    basis = f" ({hog.basis})" if hog.basis else ""
    return (f"{p.id}: {effect}: the value is the sagging moment's; without an analysis the "
            f"section's sense is not known, and as a hogging moment{basis} it is "
            f"{other} (`vbicheck run` takes the sense it computes)")


def _daf_record(p, effect: str | None, *, status: str, daf: float | None = None,
                x: float | None = None, verdict: str | None = None, basis: str = "",
                reason: str = "", covers: bool | None = None, note: str = "") -> dict:
    """The ``codes daf --json`` object: the same keys with and without ``--effect`` and for
    a provision that includes the amplification (``null`` where there is nothing).

    ``daf`` [-]; ``x``: the variable in the provision's unit; ``value``: the code's own
    quantity there (increment or factor in its unit); ``covers``: whether the provision
    covers the effect's kind (``null`` without ``--effect``).
    """
    var = None if x is None else {"name": p.variable.name, "symbol": p.variable.symbol,
                                  "unit": p.variable.unit, "value": x}
    value = None if daf is None else p.value(x)
    return {"id": p.id, "citation": p.citation, "effect": effect, "status": status,
            "verdict": verdict, "quantity": p.quantity.kind, "symbol": p.quantity.symbol,
            "unit": p.quantity.unit, "value": value, "daf": daf, "variable": var,
            "basis": basis, "covers": covers, "note": note, "reason": reason}


def _warn_unconfirmed(p, status: str) -> None:
    """One stderr line when the value printed is not confirmed in the code text, with or
    without --json (whose ``status`` says it too): the bare number on stdout does not."""
    from ..provisions import needs_verification

    if needs_verification(status):
        output.info(f"warning: {p.id}: the value is {status}, not confirmed in the code "
                    "text: verify against the code text before signing")


def _warn_superseded(p) -> None:
    if p.superseded_by:
        output.info(superseded_warning(p))


def register(app: typer.Typer) -> None:
    """Add ``vbicheck codes ...`` to the main app."""
    app.add_typer(codes_app, name="codes")
