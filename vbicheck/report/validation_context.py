"""The validation report's template context (``vbicheck validate --report``): pure.

Validation items in, rounded text out: reference, value, deviation,
tolerance and result of every item, grouped as :data:`.labels.VALIDATION_GROUPS`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from .. import __version__
from .labels import STATUS_TEXT, VALIDATION_GROUPS
from .numbers import general, plain, signed
from .records import ReportEnvironment


def item_status(item: Any) -> str:
    """"pass", "fail" or "documented deviation" of a validation item."""
    status = getattr(item, "status", "") or ""
    if status:
        return status
    return "pass" if item.passed else "fail"


def validation_row(item: Any) -> dict[str, str]:
    """One validation item as text: reference, value, deviation, tolerance, result."""
    relative = item.tolerance_kind == "relative"
    unit = f" {item.unit}" if item.unit else ""
    if relative:
        deviation = signed(item.deviation * 100) + " %"
        tolerance = "±" + general(item.tolerance * 100, 3) + " %"
    else:
        deviation = signed(item.deviation) + unit
        tolerance = "±" + general(item.tolerance, 3) + unit
    status = item_status(item)
    reference, value = general(item.reference, 5), general(item.value, 5)
    return {
        "group": item.group,
        "name": item.name,
        "source": item.source,
        "reference": reference + unit,
        "value": value + unit,
        "deviation": deviation,
        "tolerance": tolerance,
        "unit": item.unit or "",
        "plain": {"reference": plain(reference), "value": plain(value),
                  "deviation": plain(deviation.removesuffix(unit) if unit else deviation),
                  "tolerance": plain(tolerance.removesuffix(unit) if unit else tolerance)},
        "kind": item.tolerance_kind,
        "status": status,
        "status_text": STATUS_TEXT.get(status, status),
        "status_class": status.replace(" ", "-"),
        "note": item.note or "",
    }


def build_validation_context(items: Sequence[Any], *, environment: ReportEnvironment,
                             quick: bool = False) -> dict[str, Any]:
    """Template context of the validation report (pure: items in, text out)."""
    rows = [validation_row(i) for i in items]
    order = list(VALIDATION_GROUPS) + [g for g in dict.fromkeys(r["group"] for r in rows)
                                       if g not in VALIDATION_GROUPS]
    groups = []
    for g in order:
        mine = [r for r in rows if r["group"] == g]
        if not mine:
            continue
        title, intro = VALIDATION_GROUPS.get(g, (g, ""))
        groups.append({"key": g, "id": "group-" + g.replace(" ", "-"), "title": title,
                       "intro": intro, "rows": mine, "n": len(mine),
                       "n_pass": sum(r["status"] == "pass" for r in mine),
                       "n_fail": sum(r["status"] == "fail" for r in mine),
                       "n_documented": sum(r["status"] == "documented deviation" for r in mine)})
    n_fail = sum(r["status"] == "fail" for r in rows)
    n_doc = sum(r["status"] == "documented deviation" for r in rows)
    verdict = "fail" if n_fail else "pass"
    if n_fail:
        line = f"FAIL: {n_fail} of {len(rows)} validation cases are outside their tolerance"
    else:
        line = f"PASS: all {len(rows) - n_doc} validation cases agree within their tolerance"
        if n_doc:
            line += f"; {n_doc} documented deviation{'s' if n_doc != 1 else ''} from the paper"
    return {
        "title": "vbicheck validation report",
        "header_title": "vbicheck validation report",
        "date": environment.date,
        "vbicheck_version": __version__,
        "verdict": verdict,
        "verdict_line": line,
        "quick": quick,
        "n_items": len(rows),
        "n_fail": n_fail,
        "n_documented": n_doc,
        "groups": groups,
        "rows": rows,
        "versions": [{"name": k, "version": v} for k, v in environment.versions.items()],
    }

