"""The verdict part of the report context: banner, governing lines, checks, citations (pure).

Page 1 of the report opens with the overall verdict (``result.verdict``, from
:func:`vbicheck.compare.overall_verdict`) and one governing line per provision,
chosen by :func:`vbicheck.compare.governing` among valid rows only (the same
choice the console and ``review`` make), with the load effect each provision
was compared with and the effects it covers, and the notes a checker must read
before signing: the checks' own notes (an effect the provision does not cover,
a local-effect provision applied to a global effect), a superseded edition,
values not confirmed in the code text, and the result rows excluded from the
choice (lift-off, or a margin within the numerical error).
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Mapping, Sequence
from typing import Any

from ..compare import governing, incomplete_reasons, overall_verdict, weaker_status_checks
from ..provisions import VERIFY_TEXT, weakest
from ..verdicts import CheckVerdict, Verdict
from .bridge_context import spans_of
from .numbers import NA, fixed, general, is_finite, speed_label
from .records import ProvisionInfo

_EFFECT_NAME = re.compile(r"\b(?:deflection|moment|shear|reaction):[A-Za-z0-9=.\-]*[A-Za-z0-9]")

#: Flag beside every value not checked against the code text.
VERIFY = VERIFY_TEXT  # the provisions' one rule and wording (needs_verification)

_KIND_WORDS = {"bending moment": "moment", "moments": "moment", "shear force": "shear",
               "shears": "shear", "reactions": "reaction", "deflections": "deflection"}


def effect_kind(name: str) -> str:
    """The kind of a load effect name: ``moment:support-2`` -> ``moment``."""
    kind = str(name).split(":", 1)[0].strip().lower()
    return _KIND_WORDS.get(kind, kind)


def effect_label(name: str, spans: int = 1) -> str:
    """A load effect as a reader names it, on a bridge of ``spans`` spans.

    ``deflection`` / ``deflection:span-1`` -> ``mid-span deflection`` (``deflection at
    mid-span of span 1`` when the bridge has several, as the other spans),
    ``moment:support-2`` -> ``hogging moment over support 2``, ``shear:support-1`` ->
    ``shear at support 1``, ``moment:x=12.5`` -> ``moment at x = 12.5 m``.
    """
    kind, _, place = str(name).partition(":")
    word = {"moment": "bending moment"}.get(kind, kind)
    if not place or (place == "span-1" and spans <= 1):
        return f"mid-span {word}" if kind in ("deflection", "moment") else word
    if place.startswith("span-"):
        what = "sagging moment" if kind == "moment" else word
        return f"{what} at mid-span of {place.replace('-', ' ')}"
    if place.startswith("support-"):
        where = place.replace("-", " ")
        if kind == "moment":
            return f"hogging moment over {where}"
        return f"{word} at {where}"
    if place.startswith("x="):
        return f"{word} at x = {general(place[2:], 5)} m"
    return f"{word} at {place}"


def compared_effect(result: Any) -> str:
    """The load effect the report's figures of DAF against speed and of the allowances
    draw: that of the most critical governing check (the least margin over every
    provision's governing check: on a continuous bridge often a support's reaction or
    moment, not span 1's mid-span); without one, the effect the checks compare most often
    (the first when tied); the mid-span deflection when nothing was compared."""
    from ..compare import governing

    critical = [g.check for g in governing(result.checks).values() if g.check is not None]
    if critical:
        return str(min(critical, key=lambda c: (c.margin, -c.speed)).effect)
    names = [str(c.effect) for c in result.checks if c.allowance is not None]
    if not names:
        return "deflection:span-1"
    return max(dict.fromkeys(names), key=names.count)


def effect_daf(row: Any, name: str) -> float:
    """The DAF of effect ``name`` of a result row (``row.effects``; the mid-span pair
    ``daf``/``daf_moment`` of a row without it). [-]"""
    effects = getattr(row, "effects", None)
    if effects and name in effects:
        return float(effects[name].daf)
    return float(row.daf_moment if name.startswith("moment") else row.daf)


def covers_text(info: ProvisionInfo | None) -> str:
    """The effects a provision covers, in words (its file's own words when not machine-read)."""
    if info is None:
        return NA
    if info.effects:
        text = ", ".join(dict.fromkeys(
            {"moment": "bending moment"}.get(effect_kind(e), effect_kind(e))
            for e in info.effects))
        return f"{text} ({info.scope} effects)" if info.scope else text
    return info.load_effect or "not stated in the provision file"


def provision_notes(info: ProvisionInfo | None, check_notes: Sequence[str] = ()
                    ) -> list[dict[str, str]]:
    """The notes and warnings beside one provision's verdict: the checks' own notes (each
    part once; a note starts with the provision id, and a local-effect note is a warning)
    and a superseded edition."""
    out: list[dict[str, str]] = []
    split = re.compile(r"; (?=" + re.escape(info.id) + r"\b)") if info is not None else None
    parts = dict.fromkeys(p.strip() for n in check_notes if n
                          for p in (split.split(n) if split else [n]))
    merged: dict[str, list[str]] = {}  # the same note for several effects: said once
    for text in parts:
        if text:
            names = merged.setdefault(_EFFECT_NAME.sub("{}", text.replace("{", "(")), [])
            names += [m for m in _EFFECT_NAME.findall(text) if m not in names]
    for key, names in merged.items():
        text = key.replace("{}", ", ".join(names), 1).replace("{}", "the effect") \
            if names else key
        kind = "warning" if "local effects" in text else "note"
        out.append({"kind": kind, "text": text})
    if info is not None and info.superseded_by:
        out.append({"kind": "warning", "text": (
            f"{info.name} is superseded by {info.superseded_by}; confirm which edition the "
            "authority requires")})
    return out


def verify_reason(info: ProvisionInfo | None) -> str:
    """Why a provision's value must be verified before signing; "" when it need not be."""
    if info is None:
        return f"provenance of the value unknown: {VERIFY}"
    if info.needs_verification:
        return (f"value {info.status or 'of unknown status'}, not confirmed in the code text: "
                f"{VERIFY}")
    return ""


def _margin(check: Any) -> float | None:
    m = getattr(check, "margin", None)
    return float(m) if is_finite(m) else None


def _governing_line(g: Any, checks: Sequence[Any], info: ProvisionInfo | None,
                    kmh: bool, spans: int = 1, weaker: Sequence[Any] = ()) -> dict[str, Any]:
    """One provision's line on page 1; ``weaker``: its checks that rest on a weaker status
    than its own (:func:`vbicheck.compare.weaker_status_checks`)."""
    gov = g.check
    excluded = {id(c) for c in g.excluded}
    reasons = sorted({c.reason for c in checks if id(c) not in excluded and not c.compared
                      and getattr(c, "reason", "")})
    if gov is None and g.reason and g.reason not in reasons:
        reasons.insert(0, g.reason)
    # effects it covers that check.effect left uncompared: why a covering governing check
    # leaves it incomplete (beside no governing check, its own reason says why)
    if g.unchecked and gov is not None and g.verdict != CheckVerdict.EXCEEDED:
        reasons.append(g.unchecked)
    judged = [c for c in checks if c.compared]
    valued = [c for c in checks if getattr(c, "allowance", None) is not None]
    n_exceeded = sum(c.verdict == CheckVerdict.EXCEEDED for c in judged)
    verdict = str(g.verdict) or NA
    why_verify = verify_reason(info) or _weaker_checks(weaker, len(valued))
    return {
        "code": g.code,
        "name": info.name if info else g.code,
        "citation": info.code_citation if info else (checks[0].citation or g.code),
        "effect": effect_label(str(gov.effect), spans) if gov is not None else NA,
        "covers": covers_text(info),
        "verdict": verdict,
        "verdict_class": verdict.replace(" ", "-"),
        "allowance": fixed(gov.allowance, 3) if gov else NA,
        "daf": fixed(gov.daf, 3) if gov else NA,
        "margin": fixed(_margin(gov), 3, sign=True) if gov else NA,
        "governing": f"{speed_label(gov.speed, kmh)}, {gov.surface}" if gov else NA,
        "basis": getattr(gov or checks[0], "basis", "") or "",
        "exceeded_text": f"{n_exceeded} of {len(judged)}" if judged else NA,
        "n_excluded": len(g.excluded) if gov is not None else 0,
        "reasons": reasons,
        "notes": provision_notes(info, [getattr(c, "note", "") or "" for c in checks]),
        "status": (getattr(gov or checks[0], "status", "") or (info.status if info else "")),
        "verify": bool(why_verify),
        "verify_reason": why_verify,
    }


def _weaker_checks(weak: Sequence[Any], n_valued: int) -> str:
    """Why the checks of a provision confirmed itself must be verified: ``weak`` of its
    ``n_valued`` checks with an allowance rest on a weaker status (a per-effect rule, an
    unconfirmed range: :func:`vbicheck.compare.weaker_status_checks`); "" when none does."""
    if not weak:
        return ""
    status = weakest(*(c.status for c in weak))
    return (f"the allowance of {len(weak)} of {n_valued} checks is {status} "
            f"(per-effect rule or range of the rule), not confirmed in the code text: {VERIFY}")


def _own_statuses(provisions: Sequence[ProvisionInfo]) -> dict[str, str]:
    """Each provision's own status by id, for :func:`vbicheck.compare.weaker_status_checks`
    (a provision that could not be loaded has none: its first check's stands in)."""
    return {p.id: p.status for p in provisions if p.status}


#: the reason page 1 gives a check whose margin lies within the DAF's error estimate
UNDECIDED = "margin within the numerical error estimate (undecided)"


def _excluded_rows(chosen: Mapping[str, Any], kmh: bool, spans: int = 1
                   ) -> list[dict[str, Any]]:
    """The checks left out of the governing choice, grouped by reason: ``rows`` (speed and
    class, text; an undecided or under-counted check also names its effect, which may be
    one of several of the same row; a check not applicable is one of its effect, whatever
    the row: it depends on the effect alone), ``reason``, ``n`` (entries) and ``codes`` (the
    provisions whose checks they are: a lift-off row is excluded for every provision, a
    local-effect cover for that provision only; the list named none)."""
    by_reason: dict[str, dict[str, None]] = {}
    codes: dict[str, dict[str, None]] = {}
    for g in chosen.values():
        for c in g.not_compared:  # invalid, incomplete or not applicable
            effect = effect_label(c.effect, spans) if c.effect else ""
            where = f"{speed_label(float(c.speed), kmh)} {c.surface}"
            if c.verdict == CheckVerdict.NOT_APPLICABLE:
                key, entry = f"not applicable at every speed and class: {c.code}: " \
                    f"{c.reason}", effect
            else:  # undecided, invalid, or a cover by a DAF that leaves out part of the
                # roughness (its own reason); an invalid row is so for every effect of it
                key = UNDECIDED if c.undecided else c.reason
                named = effect and c.verdict != CheckVerdict.INVALID
                entry = f"{where} ({effect})" if named else where
            by_reason.setdefault(key, {})[entry] = None
            codes.setdefault(key, {})[c.code] = None
    return [{"reason": reason, "rows": _listing(list(entries)), "n": len(entries),
             "codes": ", ".join(codes[reason])}
            for reason, entries in by_reason.items()]


#: entries of one reason listed on page 1 at most (the checks section lists every check)
_LISTED = 6


def _listing(entries: list[str]) -> str:
    """``a, b, c`` and, beyond :data:`_LISTED` entries, how many more (a long list would push
    the sign-off onto a page of its own)."""
    if len(entries) <= _LISTED:
        return ", ".join(entries)
    return (", ".join(entries[:_LISTED - 1])
            + f" and {len(entries) - _LISTED + 1} more (Section 5 lists every check)")


def _headline_names(lines: Sequence[Mapping[str, Any]]) -> list[str]:
    """Each line's provision as the headline names it: code and edition, with the id where
    two provisions share them (as5100.2-2017 and as5100.2-2017-m1600 both read "AS 5100.2
    (2017)"; a reviewer's finding)."""
    counts = Counter(ln["name"] for ln in lines)
    return [f"{ln['name']} ({ln['code']})" if counts[ln["name"]] > 1 else ln["name"]
            for ln in lines]


def _headline(verdict: str, lines: Sequence[Mapping[str, Any]], why: Sequence[str]) -> str:
    named = list(zip(_headline_names(lines), lines, strict=True))
    if verdict == Verdict.FAIL:
        names = ", ".join(n for n, ln in named if ln["verdict"] == CheckVerdict.EXCEEDED)
        return f"FAIL: the computed DAF of a valid result exceeds the allowance of {names}"
    if verdict == Verdict.INCOMPLETE:
        missing = [n for n, ln in named if ln["allowance"] == NA]
        if not lines:
            return "INCOMPLETE: no provision was checked; nothing was compared"
        if missing:
            return ("INCOMPLETE: no valid comparison for " + ", ".join(missing)
                    + "; the check cannot be signed as passed")
        return "INCOMPLETE: " + (why[0] if why else "not every comparison could be made")
    if verdict == Verdict.PASS:
        return "PASS: every provision checked covers the computed DAF of every result"
    return f"{verdict.upper()}"


_SEVERITY = {str(Verdict.PASS): 0, str(Verdict.INCOMPLETE): 1, str(Verdict.FAIL): 2}


def _stricter(given: str, own: str) -> str:
    """The result's verdict, unless its own checks say worse: a report never shows a milder
    verdict than :func:`vbicheck.compare.overall_verdict` of the checks it prints."""
    return own if _SEVERITY.get(own, 1) > _SEVERITY.get(given, 1) else given


def weaker_checks(result: Any, provisions: Sequence[ProvisionInfo]) -> dict[str, list[Any]]:
    """Per provision id, its checks whose allowance rests on a weaker status than its own
    (:func:`vbicheck.compare.weaker_status_checks`), for page 1 and the checks section."""
    return weaker_status_checks(result.checks, _own_statuses(provisions))


def verdict_context(result: Any, provisions: Sequence[ProvisionInfo], *,
                    kmh: bool = False, weaker: Mapping[str, Sequence[Any]] | None = None
                    ) -> dict[str, Any]:
    """Overall verdict (``result.verdict``), its headline and the reasons it is incomplete,
    one governing line per provision (:func:`vbicheck.compare.governing`), excluded rows;
    ``weaker``: :func:`weaker_checks` (computed when not given)."""
    lookup = {p.id: p for p in provisions}
    checks = list(result.checks)
    chosen = governing(checks)
    by_code: dict[str, list[Any]] = {}
    for c in checks:
        by_code.setdefault(c.code, []).append(c)
    spans = len(spans_of(result))
    if weaker is None:
        weaker = weaker_checks(result, provisions)
    lines = [_governing_line(g, by_code[code], lookup.get(code), kmh, spans,
                             weaker.get(code, ()))
             for code, g in chosen.items()]
    requested = list(result.case.check.codes)
    verdict = _stricter(str(result.verdict), str(overall_verdict(checks, requested)))
    why = (incomplete_reasons(checks, requested, kmh) if verdict == Verdict.INCOMPLETE
           else [])
    return {
        "verdict": verdict,
        "verdict_line": _headline(verdict, lines, why),
        "incomplete_reasons": why,
        "governing": lines,
        "excluded": _excluded_rows(chosen, kmh, spans),
        "verify": VERIFY,
    }


def check_rows(result: Any, provisions: Sequence[ProvisionInfo], *,
               kmh: bool = False) -> list[dict[str, Any]]:
    """Every check as text, with its citation and whether its row was excluded."""
    lookup = {p.id: p for p in provisions}
    spans = len(spans_of(result))
    out = []
    for ch in result.checks:
        info = lookup.get(ch.code)
        status = getattr(ch, "status", "") or (info.status if info else "")
        verdict = str(ch.verdict)
        excluded = verdict == CheckVerdict.INVALID
        full = ch.citation or (info.citation if info else ch.code)
        out.append({
            "code": ch.code,
            "citation": full,
            "short_citation": info.code_citation if info and (info.code or info.clause)
            else full,
            "basis": getattr(ch, "basis", "") or "",
            "status": status,
            "effect": effect_label(ch.effect, spans),
            "speed": general(ch.speed, 4),
            "speed_kmh": fixed(ch.speed * 3.6, 0) if kmh else "",
            "surface": ch.surface,
            "allowance": fixed(ch.allowance, 3),
            "daf": fixed(ch.daf, 3),
            "margin": fixed(_margin(ch), 3, sign=True),
            "verdict": verdict,
            "verdict_class": verdict.replace(" ", "-"),
            "excluded": excluded,
            "excluded_text": ("excluded: lift-off" if "lift" in (ch.reason or "")
                              else "excluded: invalid") if excluded else "",
            "reason": getattr(ch, "reason", "") or "",
        })
    return out


def check_groups(checks: Sequence[Mapping[str, Any]], provisions: Sequence[ProvisionInfo],
                 weaker: Mapping[str, Sequence[Any]]) -> list[dict[str, Any]]:
    """One entry per provision for the checks section: citation first (code, edition, clause,
    table), then the title, the provenance apart, the verify flag, the allowance and the
    reasons of checks without one. ``checks``: the report's check rows; ``weaker``: per
    provision, its checks on a weaker status than its own (:func:`weaker_checks`), flagged
    as page 1 flags them."""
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
                "status": info.status if info else c["status"],
                "source": info.source if info else "",
                "verify": bool(verify_reason(info)),
                "basis": c["basis"], "allowances": [], "reasons": [], "rows": []}
        g["rows"].append(c)
        if c["allowance"] != NA and c["allowance"] not in g["allowances"]:
            g["allowances"].append(c["allowance"])
        if c["reason"] and c["reason"] not in g["reasons"] and not c["excluded"]:
            g["reasons"].append(c["reason"])
    for code, g in groups.items():
        # several allowances (one per effect, by its per-effect rule): their range here, the
        # one of each check in its cell ("1.242 / 1.208 / 1.224" said not which was which)
        values = sorted(g["allowances"], key=float)
        g["by_effect"] = len(values) > 1
        weak = weaker.get(code, ())
        g["verify"] = g["verify"] or bool(weak)
        g["weakest"] = weakest(*(c.status for c in weak)) if weak else ""
        g["allowance"] = (f"{values[0]}–{values[-1]}" if g["by_effect"] else
                          values[0] if values else NA)
        if g["by_effect"]:  # one basis per effect: each check's is its own (JSON, page 1)
            g["basis"] = ""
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
                               "excluded": False, "excluded_text": "", "cells": []}
        if c["excluded"]:
            row["excluded"], row["excluded_text"] = True, c["excluded_text"]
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


__all__ = ["VERIFY", "check_groups", "check_matrix", "check_rows", "compared_effect",
           "covers_text", "effect_daf",
           "effect_kind", "effect_label", "provision_notes", "provision_rows", "verdict_context",
           "verify_reason"]
