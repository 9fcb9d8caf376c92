"""The load-effect part of the report context: continuous bridges and named effects (pure).

A result whose rows carry named load effects (``row.effects``: ``deflection:span-1``,
``moment:support-2``, ``shear:support-1``, ``moment:x=12.5`` ...) on a bridge of several
spans, or with user sections, gets a section of its own: the spans and supports, and a
DAF table per effect (speeds down, surface classes across) with the effect's static
reference. A simply supported bridge without sections keeps its mid-span deflection and
moment in the tables of the results section and gets a DAF table for each of its other
effects (shear and reaction at the supports) in the same form, without the section's
figures. Everything is read with ``getattr``: a result without effects gets nothing here.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from .numbers import NA, fixed, general, speed_label
from .records import speeds_in_kmh

#: Display unit and scale of each effect kind (SI value x scale).
UNITS = {"deflection": ("mm", 1e3), "moment": ("kN·m", 1e-3), "shear": ("kN", 1e-3),
         "reaction": ("kN", 1e-3)}


def effect_names(result: Any) -> list[str]:
    """The effect names of the result's rows, in the rows' order (empty without effects)."""
    for row in getattr(result, "rows", ()):
        effects = getattr(row, "effects", None)
        if effects:
            return list(effects)
    return []


def spans_of(result: Any) -> tuple[float, ...]:
    """Span lengths [m]: ``result.spans`` when the result has them, else the single span."""
    spans = getattr(result, "spans", None)
    if spans:
        return tuple(float(s) for s in spans)
    return (float(result.case.bridge.span),)


def supports_of(result: Any) -> tuple[float, ...]:
    """Support positions from the left end [m]."""
    supports = getattr(result, "supports", None)
    if supports is not None and len(supports):
        return tuple(float(x) for x in supports)
    out, x = [0.0], 0.0
    for s in spans_of(result):
        x += s
        out.append(x)
    return tuple(out)


def has_effect_section(result: Any) -> bool:
    """True when the report shows the load-effect section: named effects on a bridge of
    several spans, or user sections."""
    names = effect_names(result)
    if not names:
        return False
    return len(spans_of(result)) > 1 or any(":x=" in n for n in names)


def effect_position(name: str, supports: Sequence[float]) -> float | None:
    """Where an effect is taken [m from the left end]: mid-span of span N, support K, or a
    user section ``x=…``; None when the name says no place."""
    _, _, place = name.partition(":")
    try:
        if place.startswith("span-"):
            n = int(place[5:])
            return 0.5 * (supports[n - 1] + supports[n])
        if place.startswith("support-"):
            return float(supports[int(place[8:]) - 1])
        if place.startswith("x="):
            return float(place[2:])
    except (ValueError, IndexError):
        return None
    return None


def _unit(name: str) -> tuple[str, float]:
    return UNITS.get(name.split(":", 1)[0], ("", 1.0))


#: The effects of a simply supported bridge that the results tables already show (DAF and
#: DAF moment columns).
MIDSPAN_EFFECTS = ("deflection:span-1", "moment:span-1")


def effect_tables(result: Any, *, kmh: bool = False,
                  names: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """One DAF table per effect (``names``, default all of the result's): speeds down,
    surface classes across; a lift-off cell is marked (outside the model's validity)."""
    from .verdict_context import effect_label

    names = effect_names(result) if names is None else list(names)
    statics = dict(getattr(result, "effect_statics", None) or {})
    surfaces = list(dict.fromkeys(r.surface for r in result.rows))
    speeds = list(dict.fromkeys(r.speed for r in result.rows))
    cells = {(r.speed, r.surface): r for r in result.rows}
    out = []
    for name in names:
        unit, scale = _unit(name)
        rows = []
        best: tuple[float, str] | None = None
        for v in speeds:
            line = []
            for s in surfaces:
                r = cells.get((v, s))
                e = (getattr(r, "effects", None) or {}).get(name) if r is not None else None
                daf = float(e.daf) if e is not None else None
                lift = bool(getattr(r, "lift_off", False))
                line.append({"daf": fixed(daf, 3), "lift_off": lift})
                if daf is not None and not lift and (best is None or daf > best[0]):
                    best = (daf, f"{speed_label(v, kmh)}, {s}")
            rows.append({"speed": speed_label(v, kmh), "cells": line})
        static = statics.get(name)
        out.append({
            "name": name, "label": effect_label(name, len(spans_of(result))), "unit": unit,
            "static": f"{general(static * scale, 4)} {unit}" if static is not None else NA,
            "rows": rows, "surfaces": surfaces,
            "max_valid": f"{best[0]:.3f} ({best[1]})" if best else NA,
        })
    return out


def _merge_equal(tables: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One table for effects whose tables print the same numbers (on a simply supported
    span the shear at a support is its reaction): ``shear at support 1 = reaction at
    support 1``, both names; every number shown is still each effect's own."""
    out: list[dict[str, Any]] = []
    for t in tables:
        same = next((o for o in out if o["rows"] == t["rows"] and o["static"] == t["static"]
                     and o["max_valid"] == t["max_valid"]), None)
        if same is None:
            out.append({**t, "names": [t["name"]]})
        else:
            same["names"].append(t["name"])
            same["label"] = f"{same['label']} = {t['label']}"
            same["name"] = ", ".join(same["names"])
    return out


def effect_context(result: Any) -> dict[str, Any]:
    """The load-effect section: ``show``, ``full`` (the section of a continuous bridge or
    one with sections; else only the effects the results tables do not show), the spans and
    supports in words, the tables."""
    full = has_effect_section(result)
    names = effect_names(result)
    if not full:
        names = [n for n in names if n not in MIDSPAN_EFFECTS]
    if not names:
        return {"show": False, "full": False, "heading": "", "spans": "", "supports": "",
                "tables": [], "n_effects": 0}
    spans = spans_of(result)
    kmh = speeds_in_kmh(result.case)
    tables = effect_tables(result, kmh=kmh, names=names)
    if not full:
        tables = _merge_equal(tables)
    at_supports = all(":support-" in n for n in names)
    return {
        "show": True,
        "full": full,
        "heading": "Load effects at the supports" if at_supports else "Other load effects",
        "spans": " + ".join(general(s, 4) for s in spans) + " m",
        "supports": ", ".join(general(x, 5) for x in supports_of(result)) + " m",
        "n_spans": len(spans),
        "tables": tables,
        "n_effects": len(names),
    }


__all__ = ["MIDSPAN_EFFECTS", "UNITS", "effect_context", "effect_names", "effect_position",
           "effect_tables", "has_effect_section", "spans_of", "supports_of"]
