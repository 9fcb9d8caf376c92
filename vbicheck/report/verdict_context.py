"""The verdict part of the report context: banner, governing lines, checks, citations (pure).

Page 1 of the report opens with the overall verdict and one governing line
per provision (chosen by :func:`vbicheck.report.governing.governing_checks`
among valid rows only), the load effect each provision was compared with and
the effects it covers, and the notes a checker must read before signing: an
effect the provision does not cover, a local-effect provision applied to a
global effect, a superseded edition, values not confirmed in the code text,
and the result rows excluded from the choice (lift-off).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ..verdicts import CheckVerdict, Verdict
from .governing import Governing, governing_checks, invalid_rows, overall_verdict, row_key
from .numbers import NA, fixed, general, is_finite, speed_label
from .records import ProvisionInfo

#: Flag beside every value not checked against the code text.
VERIFY = "verify against the code text before signing"

#: Load effects that are global (of the whole span or support), by kind.
GLOBAL_KINDS = ("deflection", "moment", "shear", "reaction")

_KIND_WORDS = {"bending moment": "moment", "moments": "moment", "internal forces": "moment",
               "shear force": "shear", "shears": "shear", "reactions": "reaction",
               "support reaction": "reaction", "deflections": "deflection",
               "displacement": "deflection"}

#: Order of severity of the overall verdicts (a report never shows a milder one than its rows).
_SEVERITY = {Verdict.PASS: 0, Verdict.INCOMPLETE: 1, Verdict.FAIL: 2}


def effect_kind(name: str) -> str:
    """The kind of a load effect name: ``moment:support-2`` -> ``moment``; ``bending moment``
    -> ``moment``."""
    kind = str(name).split(":", 1)[0].strip().lower()
    return _KIND_WORDS.get(kind, kind)


def effect_label(name: str) -> str:
    """A load effect as a reader names it.

    ``deflection`` / ``deflection:span-1`` -> ``mid-span deflection`` (span 1 named when
    the name says so), ``moment:support-2`` -> ``hogging moment over support 2``,
    ``shear:support-1`` -> ``shear at support 1``, ``moment:x=12.5`` -> ``moment at x = 12.5 m``.
    """
    kind, _, place = str(name).partition(":")
    word = {"moment": "bending moment", "reaction": "reaction", "shear": "shear"}.get(kind, kind)
    if not place:
        return f"mid-span {word}" if kind in ("deflection", "moment") else word
    if place.startswith("span-"):
        what = "sagging moment" if kind == "moment" else word
        return f"{what}, mid-span {place.replace('-', ' ')}"
    if place.startswith("support-"):
        where = place.replace("-", " ")
        if kind == "moment":
            return f"hogging moment over {where}"
        return f"{word} at {where}"
    if place.startswith("x="):
        return f"{word} at x = {general(place[2:], 5)} m"
    return f"{word} at {place}"


def covers(info: ProvisionInfo | None, effect: str) -> bool | None:
    """Whether the provision covers a load effect: None when its file does not say."""
    if info is None or not info.effects:
        return None
    return effect_kind(effect) in {effect_kind(e) for e in info.effects}


def covers_text(info: ProvisionInfo | None) -> str:
    """The effects a provision covers, in words (its file's own words when not machine-read)."""
    if info is None:
        return NA
    if info.effects:
        text = ", ".join(dict.fromkeys(effect_label(effect_kind(e)).removeprefix("mid-span ")
                                       for e in info.effects))
        return f"{text} ({info.scope} effects)" if info.scope else text
    return info.load_effect or "not stated in the provision file"


def provision_notes(info: ProvisionInfo | None, effects: Sequence[str],
                    check_notes: Sequence[str] = ()) -> list[dict[str, str]]:
    """The notes and warnings beside one provision's verdict.

    ``effects``: the load effects it was compared with; ``check_notes``: notes the
    checks carry themselves (shown once each).
    """
    out: list[dict[str, str]] = []
    name = info.name if info else "the provision"
    for effect in effects:
        if covers(info, effect) is False:
            out.append({"kind": "note", "text": (
                f"{name} covers {covers_text(info)}, not the {effect_label(effect)} it is "
                "compared with here: the comparison shows how the allowance relates to this "
                "effect, it is not the code's check of it")})
    if info is not None and info.scope == "local" and any(
            effect_kind(e) in GLOBAL_KINDS for e in effects):
        model = f" ({info.load_model})" if info.load_model else ""
        out.append({"kind": "warning", "text": (
            f"{name} is an allowance for local effects{model}, applied here to a global "
            "effect; use the code's provision for global effects")})
    if info is not None and info.superseded_by:
        out.append({"kind": "warning", "text": (
            f"{name} is superseded by {info.superseded_by}; confirm which edition the "
            "authority requires")})
    for text in dict.fromkeys(n for n in check_notes if n):
        if not any(text in o["text"] for o in out):
            out.append({"kind": "note", "text": text})
    return out


def verify_reason(info: ProvisionInfo | None) -> str:
    """Why a provision's value must be verified before signing; "" when it need not be."""
    if info is None:
        return f"provenance of the value unknown: {VERIFY}"
    if info.needs_verification:
        return f"value {info.status or 'of unknown status'}, not checked in the code text: {VERIFY}"
    return ""


def _margin(check: Any) -> float | None:
    m = getattr(check, "margin", None)
    return float(m) if is_finite(m) else None


def _governing_line(g: Governing, info: ProvisionInfo | None, kmh: bool) -> dict[str, Any]:
    gov = g.check
    checks = g.checks
    reasons = sorted({c.reason for c in checks if c.verdict not in
                      (CheckVerdict.COVERED, CheckVerdict.EXCEEDED, CheckVerdict.INVALID)
                      and getattr(c, "reason", "")})
    effect = str(gov.effect) if gov is not None else (g.effects[0] if g.effects else "")
    notes = provision_notes(info, g.effects, [getattr(c, "note", "") or "" for c in checks])
    judged = g.judged
    return {
        "code": g.code,
        "name": info.name if info else g.code,
        "citation": info.code_citation if info else (checks[0].citation or g.code),
        "title": checks[0].citation or (info.citation if info else g.code),
        "effect": effect_label(effect) if effect else NA,
        "effect_name": effect,
        "effects": [effect_label(e) for e in g.effects],
        "covers": covers_text(info),
        "verdict": g.verdict,
        "verdict_class": g.verdict.replace(" ", "-"),
        "allowance": fixed(gov.allowance, 3) if gov else NA,
        "daf": fixed(gov.daf, 3) if gov else NA,
        "margin": fixed(_margin(gov), 3, sign=True) if gov else NA,
        "governing": f"{speed_label(gov.speed, kmh)}, {gov.surface}" if gov else NA,
        "basis": getattr(gov or checks[0], "basis", "") or "",
        "exceeded_text": f"{g.n_exceeded} of {len(judged)}" if judged else NA,
        "n_excluded": len(g.excluded),
        "reasons": reasons,
        "notes": notes,
        "status": (getattr(gov or checks[0], "status", "") or (info.status if info else "")),
        "verify": bool(verify_reason(info)),
        "verify_reason": verify_reason(info),
    }


def _excluded_rows(governing: Sequence[Governing], kmh: bool) -> list[dict[str, Any]]:
    """The excluded result rows grouped by reason: ``rows`` (text), ``reason``, ``n``."""
    by_reason: dict[str, dict[tuple[float, str], None]] = {}
    for g in governing:
        for e in g.excluded:
            by_reason.setdefault(e.reason, {})[(float(e.check.speed), str(e.check.surface))] = None
    out = []
    for reason, keys in by_reason.items():
        rows = [f"{speed_label(v, kmh)} {surface}" for v, surface in keys]
        out.append({"reason": reason, "rows": ", ".join(rows), "n": len(rows)})
    return out


def _headline(verdict: str, lines: Sequence[Mapping[str, Any]], n_excluded: int) -> str:
    if verdict == Verdict.FAIL:
        names = ", ".join(ln["name"] for ln in lines if ln["verdict"] == CheckVerdict.EXCEEDED)
        return f"FAIL: the computed DAF of a valid result exceeds the allowance of {names}"
    if verdict == Verdict.INCOMPLETE:
        if not lines:
            return "INCOMPLETE: no provision was checked"
        missing = [ln["name"] for ln in lines if ln["allowance"] == NA]
        if missing:
            return ("INCOMPLETE: no valid comparison for " + ", ".join(missing)
                    + "; the check cannot be signed as passed")
        return (f"INCOMPLETE: {n_excluded} result row{'s are' if n_excluded != 1 else ' is'} "
                "outside the model's validity and could not be checked")
    return "PASS: every provision checked covers the computed DAF of every result"


def verdict_context(result: Any, provisions: Sequence[ProvisionInfo], *,
                    kmh: bool = False) -> dict[str, Any]:
    """Overall verdict, its headline, one governing line per provision, excluded rows.

    The verdict is ``result.verdict``, except that the report never shows a milder verdict
    than :func:`~vbicheck.report.governing.overall_verdict` of its own governing lines.
    """
    lookup = {p.id: p for p in provisions}
    governing = governing_checks(result.checks, invalid=invalid_rows(result.rows))
    lines = [_governing_line(g, lookup.get(g.code), kmh) for g in governing]
    own = overall_verdict(governing)
    verdict = str(result.verdict)
    if _SEVERITY.get(Verdict(own), 0) > _SEVERITY.get(_as_verdict(verdict), 0):
        verdict = own
    excluded = _excluded_rows(governing, kmh)
    return {
        "verdict": verdict,
        "verdict_line": _headline(verdict, lines, sum(e["n"] for e in excluded)),
        "governing": lines,
        "excluded": excluded,
        "verify": VERIFY,
        "n_verify": sum(ln["verify"] for ln in lines),
    }


def _as_verdict(text: str) -> Verdict:
    try:
        return Verdict(text)
    except ValueError:
        return Verdict.INCOMPLETE


def check_rows(result: Any, provisions: Sequence[ProvisionInfo], *,
               kmh: bool = False) -> list[dict[str, Any]]:
    """Every check as text, with its citation and whether its row was excluded."""
    lookup = {p.id: p for p in provisions}
    bad = invalid_rows(result.rows)
    out = []
    for ch in result.checks:
        info = lookup.get(ch.code)
        status = getattr(ch, "status", "") or (info.status if info else "")
        verdict = str(ch.verdict)
        excluded = verdict == CheckVerdict.INVALID or (
            verdict in (CheckVerdict.COVERED, CheckVerdict.EXCEEDED)
            and row_key(ch.speed, ch.surface) in bad)
        full = ch.citation or (info.citation if info else ch.code)
        out.append({
            "code": ch.code,
            "citation": full,
            "short_citation": info.code_citation if info and (info.code or info.clause)
            else full,
            "basis": getattr(ch, "basis", "") or "",
            "status": status,
            "effect": effect_label(ch.effect),
            "speed": general(ch.speed, 4),
            "speed_kmh": fixed(ch.speed * 3.6, 0) if kmh else "",
            "surface": ch.surface,
            "allowance": fixed(ch.allowance, 3),
            "daf": fixed(ch.daf, 3),
            "margin": fixed(_margin(ch), 3, sign=True),
            "verdict": verdict,
            "verdict_class": verdict.replace(" ", "-"),
            "excluded": excluded,
            "reason": getattr(ch, "reason", "") or "",
        })
    return out


def check_groups(checks: Sequence[Mapping[str, Any]],
                 provisions: Sequence[ProvisionInfo]) -> list[dict[str, Any]]:
    """One entry per provision for the checks section: citation first (code, edition, clause,
    table), then the title, the provenance apart, the verify flag, the allowance and the
    reasons of checks without one."""
    lookup = {p.id: p for p in provisions}
    groups: dict[str, dict[str, Any]] = {}
    for c in checks:
        g = groups.get(c["code"])
        if g is None:
            info = lookup.get(c["code"])
            g = groups[c["code"]] = {
                "code": c["code"], "citation": c["citation"],
                "name": info.name if info else c["code"],
                "code_citation": info.code_citation if info else c["citation"],
                "status": c["status"], "source": info.source if info else "",
                "verify": bool(verify_reason(info)),
                "basis": c["basis"], "allowances": [], "reasons": [], "rows": []}
        g["rows"].append(c)
        if c["allowance"] != NA and c["allowance"] not in g["allowances"]:
            g["allowances"].append(c["allowance"])
        if c["reason"] and c["reason"] not in g["reasons"] and not c["excluded"]:
            g["reasons"].append(c["reason"])
    for g in groups.values():
        g["allowance"] = " / ".join(g["allowances"]) if g["allowances"] else NA
    return list(groups.values())


def check_matrix(checks: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The checks as one table: a row per result row and effect (speed, surface, effect, DAF)
    and a cell per provision (margin and verdict), in the order of the checks."""
    rows: dict[tuple[str, str, str], dict[str, Any]] = {}
    for c in checks:
        key = (c["speed"], c["surface"], c["effect"])
        row = rows.get(key)
        if row is None:
            row = rows[key] = {"speed": c["speed"], "speed_kmh": c["speed_kmh"],
                               "surface": c["surface"], "effect": c["effect"], "daf": c["daf"],
                               "excluded": False, "cells": []}
        row["excluded"] = row["excluded"] or c["excluded"]
        row["cells"].append(c)
    return list(rows.values())


def provision_rows(codes: Sequence[str], provisions: Sequence[ProvisionInfo]
                   ) -> list[dict[str, Any]]:
    """The audit trail's provision table: citation columns first, provenance apart."""
    lookup = {p.id: p for p in provisions}
    rows = []
    for pid in codes:
        info = lookup.get(pid)
        rows.append({
            "id": pid,
            "code": info.code if info else "",
            "edition": info.edition if info else "",
            "clause": info.clause if info else "",
            "table": info.table if info else "",
            "status": info.status if info else "",
            "source": info.source if info else "",
            "superseded_by": info.superseded_by if info else "",
            "covers": covers_text(info),
            "verify": VERIFY if info is None or info.needs_verification else "",
        })
    return rows


__all__ = ["VERIFY", "check_groups", "check_matrix", "check_rows", "covers", "covers_text",
           "effect_kind", "effect_label", "provision_notes", "provision_rows", "verdict_context",
           "verify_reason"]
