"""The check: does each code's dynamic allowance cover the computed DAF of the effect it covers?

For every speed x surface result, every provision of the case and every load effect the
provision is compared with, the allowance is evaluated for this bridge (fundamental
frequency, span, number of vehicle axles) and compared with that effect's computed DAF.

Which effects a provision is compared with (``effect`` of the case's ``[check]`` table):

``"auto"`` (default)
    the effects the provision covers (its ``effects`` data: bending moment for most codes),
    among the effects the analysis computed; a local-effect provision (``scope = "local"``:
    deck, joints, a wheel) is not applicable to these global effects of the span;
``"deflection"``, ``"moment"``, ``"both"``
    every computed effect of that kind, whatever the provision covers (``"deflection"``
    reproduces the paper's comparison); a check whose effect the provision does not cover
    carries a note; a local-effect provision's allowance that covers the DAF does not pass
    it (incomplete: it is for another element), one it falls below is exceeded.

Check verdicts (:class:`~vbicheck.verdicts.CheckVerdict`): ``covered`` (DAF <= allowance),
``exceeded``, ``not applicable`` (the bridge lies outside the provision's valid range, or a
variable it needs is not part of the case; nothing is extrapolated), ``included`` (the code
includes the amplification in its load model), ``invalid`` (the result row is outside the
model's validity, e.g. a wheel lifts off: never compared) and ``incomplete`` (the margin is
smaller than the numerical error estimate of the DAF, or that estimate is not a number: the
comparison does not decide; or a cover that cannot pass: a local-effect provision's, or a
DAF that leaves out part of the response, ``under_counted``).

Overall verdict (:func:`overall_verdict`): ``fail`` when a valid row exceeds an allowance;
otherwise ``incomplete`` when nothing was requested, when a requested provision has no valid
comparison at all (no check, or none valid and decided), when ``check.effect`` leaves
effects a requested provision covers uncompared (``"moment"`` with a provision for moment,
shear and reaction: its reactions could exceed it), when any check is invalid,
incomplete or not applicable (an effect the provision covers, for which it gives no allowance
on this bridge), or when a covered check has no numerical-error estimate
(``analysis.error_estimate = false``); otherwise ``pass``.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from .errors import InputError
from .provisions import (
    Allowance,
    Provision,
    evaluate,
    global_use,
    needs_verification,
    provisions_by_id,
    weakest,
)
from .quantities import BridgeQuantities
from .units import speed_text
from .verdicts import CheckVerdict, Verdict

EFFECTS = ("auto", "deflection", "moment", "both")
VERDICTS = tuple(v.value for v in CheckVerdict)
#: verdicts of a valid, decided comparison
COMPARED = (CheckVerdict.COVERED, CheckVerdict.EXCEEDED)

# Allowances and DAFs are compared to this absolute tolerance, so that a DAF equal to the
# allowance in its printed digits is not "exceeded" by floating-point round-off: allowances
# such as irc6-rc at 6.5 m (1.3599999999999999) and sia160 at 4.9 Hz (1.4399999999999997)
# fall below their printed value by about 2e-16. 1e-9 is far below any modelling accuracy
# and far above round-off.
TOLERANCE = 1e-9

#: the keys of a check in the JSON (``run``'s ``checks[]``, ``review``'s governing and
#: exceeded checks), in order
CHECK_KEYS = ("code", "citation", "allowance", "speed", "surface", "daf", "verdict",
              "margin", "effect", "status", "edition", "basis", "reason", "error", "note")


@dataclass(frozen=True)
class Check:
    """One provision against one computed DAF.

    Attributes
    ----------
    code : str
        Provision id, e.g. "aashto-lrfd".
    citation : str
        Title, edition, clause and table of the provision.
    status : str
        Confirmation status of the provision at this bridge
        ("confirmed" | "secondary source" | "unconfirmed").
    effect : str
        The load effect compared, ``<kind>:<place>`` (e.g. "deflection:span-1").
    allowance : float or None
        The code's DAF (1 + increment, or the factor) for this bridge; None when not
        applicable or included. [-]
    speed : float
        Vehicle speed. [m/s]
    surface : str
        Surface label.
    daf : float
        The computed DAF compared. [-]
    margin : float or None
        allowance - daf; None without an allowance. [-]
    verdict : str
        A :class:`~vbicheck.verdicts.CheckVerdict` value.
    reason : str
        Why not applicable, included, invalid or incomplete, or a status note.
    edition : str
        Edition of the code.
    basis : str
        The bridge quantity the allowance was evaluated at (e.g. "f0 = 3.2 Hz").
    error : float or None
        Estimated numerical error of ``daf`` (absolute); None when not estimated. [-]
    note : str
        How the comparison is to be read (e.g. the provision does not cover this effect).
    undecided : bool
        True when the margin lies within the DAF's numerical error estimate, so that a finer
        analysis could decide it; set where the verdict is decided, never for a check no
        refinement can make pass (a local-effect provision compared with a global effect,
        an under-counted cover). Not in the JSON.
    unchecked : str
        Why the provision cannot pass on its checks: the effects it covers that
        ``check.effect`` leaves uncompared (the same text on every check of the
        provision; empty under ``"auto"``). Its verdict and the case's are then at best
        ``incomplete``, never covered or pass. Not in the JSON (the case's
        ``verdict_reasons`` say it).
    """

    code: str
    citation: str
    status: str
    effect: str
    allowance: float | None
    speed: float
    surface: str
    daf: float
    margin: float | None
    verdict: str
    reason: str = ""
    edition: str = ""
    basis: str = ""
    error: float | None = None
    note: str = ""
    undecided: bool = False
    unchecked: str = ""

    @property
    def compared(self) -> bool:
        """True for a valid, decided comparison (covered or exceeded)."""
        return self.verdict in COMPARED

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: code, citation, allowance, speed, surface, daf, verdict and the rest."""
        d = {k: getattr(self, k) for k in CHECK_KEYS}  # scalars only: no asdict deep copy
        d["verdict"] = str(self.verdict)
        return d


def resolve_provisions(provision_ids: Iterable[str], codes_dirs: Iterable[str | Path] = ()
                       ) -> list[Provision]:
    """The provisions named by ``provision_ids``, in order (an unknown id lists the valid)."""
    ids = list(provision_ids)
    if not ids:
        return []
    found = provisions_by_id(ids, codes_dirs, prefix="check.codes: ")
    return [found[pid] for pid in ids]


def weaker_status_checks(checks: Iterable[Any], statuses: dict[str, str]
                         ) -> dict[str, list[Any]]:
    """The one rule of "which compared checks rest on a weaker confirmation status than
    their provision's own" (a per-effect rule recalled or from a secondary source, a range
    of the rule marked unconfirmed).

    Parameters
    ----------
    checks : iterable of Check
        The checks, or objects alike with ``code``, ``status`` and ``allowance`` (None: the
        check has no allowance, and rests on no status).
    statuses : dict of str to str
        Each provision's own status by id; a provision not in it takes the status of its
        first check with an allowance.

    Returns
    -------
    dict of str to list
        Per provision (in the order of its first check with an allowance), its checks with
        an allowance whose status needs verification and is weaker than the provision's
        own, in order; a provision without such checks is left out. The console warnings
        (:func:`check_status_warnings`), page 1's verify flag and Section 5 of the report
        all read this.
    """
    by_code: dict[str, list[Any]] = {}
    for c in checks:
        if c.allowance is not None:
            by_code.setdefault(c.code, []).append(c)
    out: dict[str, list[Any]] = {}
    for code, group in by_code.items():
        own = statuses.get(code, group[0].status)
        weaker = [c for c in group if c.status != own and needs_verification(c.status)
                  and weakest(c.status, own) == c.status]
        if weaker:
            out[code] = weaker
    return out


def check_status_warnings(checks: Iterable[Check], provision_ids: Iterable[str],
                          codes_dirs: Iterable[str | Path] = ()) -> list[str]:
    """One "verify before signing" warning per provision whose compared checks rest on a
    weaker status than its own (:func:`weaker_status_checks`): :func:`provision_warnings`
    names the provision's own status only."""
    statuses = {p.id: p.status for p in resolve_provisions(provision_ids, codes_dirs)}
    out = []
    for code, weaker in weaker_status_checks(checks, statuses).items():
        worst = weakest(*(c.status for c in weaker))
        effects = list(dict.fromkeys(c.effect for c in weaker if c.status == worst))
        first = next(c for c in weaker if c.status == worst)
        why = f" ({first.reason})" if first.reason else ""
        out.append(f"{code}: the allowance of {', '.join(effects[:3])}"
                   + (f" and {len(effects) - 3} more" if len(effects) > 3 else "")
                   + f" is {worst}{why}: verify against the code text before signing")
    return out


def _compared_kinds(p: Provision, effect: str) -> tuple[str, ...]:
    """The load-effect kinds ``check.effect`` compares with provision ``p``."""
    if effect == "auto":
        return covered_kinds(p)
    return ("deflection", "moment") if effect == "both" else (effect,)


def provision_warnings(provision_ids: Iterable[str], codes_dirs: Iterable[str | Path] = (),
                       effect: str = "auto") -> list[str]:
    """Warnings a reader must see about the requested provisions themselves: superseded
    editions, values not confirmed in the code text ("verify before signing"), and
    effects a provision covers that ``effect`` (``check.effect``) leaves unchecked."""
    return [text for _, text in provision_warning_items(provision_ids, codes_dirs, effect)]


def provision_warning_items(provision_ids: Iterable[str], codes_dirs: Iterable[str | Path] = (),
                            effect: str = "auto") -> list[tuple[bool, str]]:
    """:func:`provision_warnings`, each with whether it is about the provision itself
    (True: a superseded edition, a value to verify, which the report says beside the
    provision's verdict) or about the analysis's choice (False: effects ``effect`` leaves
    unchecked)."""
    out = []
    for p in resolve_provisions(provision_ids, codes_dirs):
        left = _left_unchecked(p, effect)
        if left:
            out.append((False, f"{p.id} covers {', '.join(covered_kinds(p))}; check.effect = "
                        f"{effect!r} leaves its {', '.join(left)} unchecked (effect = 'auto' "
                        "checks every effect a provision covers)"))
        if p.superseded_by:
            out.append((True, f"{p.id} ({p.edition}) is superseded by {p.superseded_by}: check "
                        "that the superseded edition is the one the design is to be checked "
                        "against"))
        # (said of a local-effect provision under 'auto' too, which compares nothing: the
        # report flags every provision whose value is not confirmed, and the console agrees)
        if needs_verification(p.status):
            out.append((True, f"{p.id}: the value is {p.status}, not confirmed in the code "
                        "text: verify against the code text before signing"))
    return out


def _left_unchecked(p: Provision, effect: str) -> list[str]:
    """The load-effect kinds provision ``p`` covers that ``check.effect`` = ``effect`` does
    not compare it with (none under ``"auto"``). An included provision decides nothing and
    a local-effect one covers no global effect of the span: neither has any."""
    if p.scope != "global" or p.included:
        return []
    return [k for k in covered_kinds(p) if k not in _compared_kinds(p, effect)]


def _unchecked_reason(p: Provision, effect: str) -> str:
    """Why provision ``p`` cannot pass on the checks ``effect`` gives it (empty when every
    kind it covers is compared): :attr:`Check.unchecked`."""
    if p.scope == "global" and not p.included and not p.effects and effect != "auto":
        # (a provision file that states no effects: what it covers is unknown, so a
        # comparison by an explicit effect cannot show that its own were compared)
        return (f"its file states no load effects it covers, so check.effect = {effect!r} "
                "cannot show that they were compared")
    left = _left_unchecked(p, effect)
    if not left:
        return ""
    return (f"its {', '.join(left)} {'was' if len(left) == 1 else 'were'} not compared: "
            f"check.effect = {effect!r} compares "
            f"{' and '.join(_compared_kinds(p, effect))} only, and the provision covers "
            f"{', '.join(covered_kinds(p))} (effect = 'auto' compares every effect a "
            "provision covers)")


def effect_kind(name: str) -> str:
    """The kind of a load-effect name: ``"moment:support-2"`` -> ``"moment"``."""
    return name.split(":", 1)[0]


def row_effects(row: Any) -> dict[str, tuple[float, float | None]]:
    """Computed effects of a result row: name -> (DAF [-], error estimate [-] or None).

    Reads ``row.effects`` (a mapping name -> object with ``daf`` and optionally ``error``)
    when the row has it; otherwise the simply supported mid-span pair ``daf``/``daf_moment``
    (and ``row.error`` with the keys "daf"/"daf_moment").
    """
    effects = getattr(row, "effects", None)
    if effects:
        return {name: (float(e.daf), _opt(getattr(e, "error", None)))
                for name, e in effects.items()}
    err = getattr(row, "error", None) or {}
    return {"deflection:span-1": (float(row.daf), _opt(err.get("daf"))),
            "moment:span-1": (float(row.daf_moment), _opt(err.get("daf_moment")))}


def _opt(x: Any) -> float | None:
    return None if x is None else float(x)


def covered_kinds(p: Provision) -> tuple[str, ...]:
    """Load-effect kinds the provision's allowance applies to (its ``effects`` data)."""
    return tuple(p.effects)


def _selected(p: Provision, effect: str, computed: Sequence[str]) -> list[str]:
    kinds = _compared_kinds(p, effect)
    return [name for name in computed if effect_kind(name) in kinds]


def _invalid_reason(row: Any) -> str:
    if getattr(row, "lift_off", False):
        return ("a wheel lifts off (contact force minus the peak factor times sigma drops "
                "below zero): outside the linear model's validity")
    return ""


def run_checks(rows: Sequence[Any], *, f1_hz: float | None = None, span: float | None = None,
               n_axles: int | None = None, quantities: BridgeQuantities | None = None,
               provision_ids: Iterable[str], effect: str = "deflection",
               codes_dirs: Iterable[str | Path] = (), under_counted: str = "") -> list[Check]:
    """One check per provision x result row x compared effect, provision-major.

    Parameters
    ----------
    rows : sequence
        Results with ``.speed`` [m/s], ``.surface`` and either ``.effects`` (name ->
        ``.daf`` [-], ``.error`` [-]) or ``.daf``/``.daf_moment`` [-]; ``.lift_off`` (bool)
        marks a row outside the model's validity.
    f1_hz : float, optional
        Bridge fundamental frequency (a simply supported bridge, with ``span`` and
        ``n_axles``). [Hz]
    span : float, optional
        Span (a simply supported bridge). [m]
    n_axles : int, optional
        Axles of the vehicle (a simply supported bridge).
    quantities : BridgeQuantities, optional
        Instead of ``f1_hz``, ``span`` and ``n_axles``: every bridge quantity a provision
        may depend on (:class:`~vbicheck.quantities.BridgeQuantities`, continuous bridges).
    provision_ids : iterable of str
        Provision ids (``vbicheck codes list``); unknown ids raise ProvisionError.
    effect : str
        "auto" (the effects each provision covers), "deflection" (paper), "moment",
        or "both".
    codes_dirs : iterable of str or Path
        Extra folders of provision files.
    under_counted : str
        Why the DAFs of ``rows`` are only lower bounds (the analysis leaves out part of the
        roughness's random part, :func:`vbicheck.workflow.under_counted`), or "": then a
        check the DAF covers is not decided (incomplete, this reason); one it exceeds is.

    Returns
    -------
    list of Check
        One check per provision x result row x compared effect, provision-major.
    """
    if effect not in EFFECTS:
        raise InputError(f"check.effect: {effect!r} is not allowed; use one of "
                         f"{', '.join(repr(e) for e in EFFECTS)}")
    if quantities is None:
        if not (f1_hz is not None and math.isfinite(f1_hz) and f1_hz > 0):
            raise InputError(f"bridge fundamental frequency {f1_hz!r} Hz must be a positive "
                             "number")
        if not (span is not None and math.isfinite(span) and span > 0):
            raise InputError(f"bridge.span {span!r} m must be a positive number")
        quantities = BridgeQuantities.simple_span(f1_hz, span, n_axles)
    checks: list[Check] = []
    codes_dirs = tuple(codes_dirs)  # read twice below (a generator would be spent at once)
    for p in resolve_provisions(provision_ids, codes_dirs):
        allowances: dict[str, Allowance] = {}
        # a local-effect provision on the span's global effects (once per provision)
        local = _local_reason(p, effect, codes_dirs) if p.scope == "local" else None
        unchecked = _unchecked_reason(p, effect)
        for row in rows:
            computed = row_effects(row)
            invalid = _invalid_reason(row)
            for name in _selected(p, effect, list(computed)):
                if name not in allowances:
                    allowances[name] = evaluate(p, quantities, name)
                    if local is not None and effect == "auto":
                        allowances[name] = replace(allowances[name], value=None, x=None,
                                                   verdict="not applicable", reason=local)
                daf, error = computed[name]
                c = _check(p, allowances[name], row, name, daf, error, invalid,
                           _error_parts(row, name))
                c = _not_passed(c, under_counted, local)
                checks.append(replace(c, unchecked=unchecked) if unchecked else c)
    return checks


def _not_passed(c: Check, under_counted: str, local: str | None) -> Check:
    """``c`` incomplete where it cannot pass: a covered check whose DAF is a lower bound
    (``under_counted``); a covered or undecided check of a local-effect provision
    (``local``: why, when compared by an explicit effect; a refinement cannot make it
    pass, so its reason comes first). An exceeded one is decided."""
    if local is not None and c.verdict in (CheckVerdict.COVERED, CheckVerdict.INCOMPLETE):
        why = "; ".join(t for t in (local, under_counted if c.verdict == CheckVerdict.COVERED
                                    else c.reason) if t)
        return replace(c, verdict=CheckVerdict.INCOMPLETE, reason=why, undecided=False)
    if under_counted and c.verdict == CheckVerdict.COVERED:
        return replace(c, verdict=CheckVerdict.INCOMPLETE, reason=under_counted)
    return c


def _local_reason(p: Provision, effect: str, codes_dirs: Iterable[str | Path]) -> str:
    """Why local-effect provision ``p`` (deck, wheel, joint) decides nothing of a span's
    global effect: under ``effect = "auto"`` (not applicable) and under an explicit effect
    (compared as asked, never passed); it names the global-effect provisions of the same
    code and edition, and names no effect, so that a report lists it once."""
    use = global_use(p, codes_dirs)
    if effect == "auto":
        return (f"for local effects ({p.local_effects}), not for the global effects of a "
                "span that vbicheck computes: effect = 'auto' compares a provision only with "
                f"the effects it applies to; {use}")
    return (f"for local effects ({p.local_effects}): compared with a global effect of the "
            f"span as check.effect = {effect!r} asks, its margin is shown, but an allowance for "
            f"another element cannot pass this one; {use}")


def _error_parts(row: Any, name: str) -> tuple[float | None, float | None]:
    """The mode-truncation and time-step parts of effect ``name``'s error estimate in
    ``row`` (None where the row does not measure them). [-]"""
    e = (getattr(row, "effects", None) or {}).get(name)
    return _opt(getattr(e, "error_modes", None)), _opt(getattr(e, "error_step", None))


def _undecided(margin: float, error: float, parts: tuple[float | None, float | None]) -> str:
    """Why a check whose margin lies within its DAF's error estimate is not decided, with
    the estimate's parts: the mode truncation and the time step each measured alone and
    the coarse companion (grid, step and modes changed together); a part measured alone
    that makes more than half of the estimate is named as the one to refine first."""
    head = (f"the margin {margin:+.4f} is within the DAF's numerical error estimate "
            f"{error:.1e}")
    keys = "(bridge.modes, analysis.time_step, analysis.frequency_points)"
    modes, step = parts
    if modes is None and step is None:
        return f"{head}: refine the analysis {keys}"
    alone = [(x, label, key) for x, label, key in
             ((modes, "mode truncation", "bridge.modes"),
              (step, "time step", "analysis.time_step")) if x is not None]
    rest = max(error - sum(x for x, _, _ in alone), 0.0)
    listing = ", ".join(f"{label} {x:.1e}" for x, label, _ in alone)
    first = [key for x, _, key in alone if x > 0.5 * error]
    return (f"{head} ({listing}, coarse companion {rest:.1e}): refine the analysis {keys}"
            + (f", {first[0]} first" if first else ""))


def _check(p: Provision, a: Allowance, row: Any, name: str, daf: float,
           error: float | None, invalid: str,
           parts: tuple[float | None, float | None] = (None, None)) -> Check:
    reason = a.reason
    margin = None if a.value is None else a.value - daf
    undecided = False
    if a.value is None:
        verdict = CheckVerdict(a.verdict or CheckVerdict.NOT_APPLICABLE)
    elif invalid:
        verdict, reason = CheckVerdict.INVALID, invalid
    elif not math.isfinite(daf):
        # (nan compares false with everything: it read as exceeded, and governed or not by
        # its place among the rows)
        verdict = CheckVerdict.INCOMPLETE
        reason = f"the DAF is {daf!r}, not a number: nothing was compared"
    elif error is not None and not math.isfinite(error):
        # (a companion run that gave no number: the comparison's accuracy is unknown)
        verdict = CheckVerdict.INCOMPLETE
        reason = (f"the DAF's numerical error estimate is {error!r}, not a number: how close "
                  "the DAF is to the allowance within the analysis' accuracy is unknown")
    elif error is not None and margin is not None and abs(margin) <= error and error > TOLERANCE:
        verdict, undecided = CheckVerdict.INCOMPLETE, True
        reason = _undecided(margin, error, parts)
    else:
        verdict = CheckVerdict.COVERED if daf <= a.value + TOLERANCE else CheckVerdict.EXCEEDED
    return Check(
        code=p.id, citation=p.citation, status=a.status, effect=name, allowance=a.value,
        speed=float(row.speed), surface=row.surface, daf=daf, margin=margin, verdict=verdict,
        reason=reason, edition=p.edition, basis=a.basis, error=error, note=a.note,
        undecided=undecided)


@dataclass(frozen=True)
class Governing:
    """The governing check of one provision, and why other checks were left out.

    Attributes
    ----------
    code : str
        Provision id.
    check : Check or None
        The valid, decided check with the smallest margin; None when there is none.
    excluded : tuple of Check
        Checks not eligible to govern (invalid or incomplete rows; beside a governing check
        also those not applicable), in order.
    reason : str
        Why nothing governs (not applicable, included, only invalid rows ...).
    unchecked : str
        Why the provision cannot be covered: effects it covers that ``check.effect`` left
        uncompared (:attr:`Check.unchecked`), or "".
    """

    code: str
    check: Check | None
    excluded: tuple[Check, ...]
    reason: str = ""
    unchecked: str = ""

    @property
    def verdict(self) -> str:
        """The provision's verdict: "exceeded" when a valid check exceeds it; otherwise
        "incomplete" when some of its checks were excluded (invalid or undecided rows, or
        effects it gives no allowance for beside ones it does) or effects it covers were
        not compared (:attr:`unchecked`); otherwise the governing check's verdict, or the
        reason's state when nothing governs."""
        if self.check is not None:
            if self.check.verdict == CheckVerdict.EXCEEDED:
                return str(CheckVerdict.EXCEEDED)
            return str(CheckVerdict.INCOMPLETE if self.excluded or self.unchecked
                       else self.check.verdict)
        if any(c.verdict in (CheckVerdict.INVALID, CheckVerdict.INCOMPLETE)
               for c in self.excluded):
            return str(CheckVerdict.INCOMPLETE)
        return str(self.excluded[0].verdict) if self.excluded else ""

    @property
    def not_compared(self) -> tuple[Check, ...]:
        """The checks a reader is told were left out: beside a governing check every one
        excluded; without one the invalid or incomplete rows only (a provision that
        includes the amplification, or applies to none of the effects, keeps its first
        check in ``excluded`` for its verdict: no row of it was left out)."""
        if self.check is not None:
            return self.excluded
        return tuple(c for c in self.excluded
                     if c.verdict in (CheckVerdict.INVALID, CheckVerdict.INCOMPLETE))


def governing(checks: Iterable[Check]) -> dict[str, Governing]:
    """The governing check per provision (in the order provisions appear).

    Only valid, decided checks (covered or exceeded) may govern: rows outside the model's
    validity (lift-off) and undecided comparisons are listed in ``excluded``, never chosen.
    Among the eligible checks the one with the smallest margin governs (an exceeded check
    before any covered one).
    """
    by_code: dict[str, list[Check]] = {}
    for c in checks:
        by_code.setdefault(c.code, []).append(c)
    out: dict[str, Governing] = {}
    for code, group in by_code.items():
        eligible = [c for c in group if c.compared]
        if eligible:
            best = min(eligible, key=lambda c: (c.margin, -c.speed))
            # effects it covers but gives no allowance for on this bridge (an interior
            # support's shear without a rule for its length) were not compared either
            out[code] = Governing(code, best, tuple(c for c in group if c.verdict in (
                CheckVerdict.INVALID, CheckVerdict.INCOMPLETE, CheckVerdict.NOT_APPLICABLE)),
                unchecked=group[0].unchecked)
        else:
            excluded = tuple(c for c in group if c.verdict in (CheckVerdict.INVALID,
                                                                CheckVerdict.INCOMPLETE))
            first = group[0]
            # counted per verdict ("2 of 2 checks incomplete" counted a lift-off row too)
            reason = first.reason
            if excluded:
                counts = Counter(c.verdict for c in excluded)  # in the order of their first
                said = (f"{excluded[0].verdict}" if len(counts) == 1 else "excluded ("
                        + ", ".join(f"{n} {v}" for v, n in counts.items())
                        + f"); the first {excluded[0].verdict}")
                reason = (f"no valid comparison, {len(excluded)} of {len(group)} checks "
                          f"{said}: {excluded[0].reason}")
            out[code] = Governing(code, None, excluded or (first,), reason,
                                  unchecked=group[0].unchecked)
    return out


def incomplete_reasons(checks: Sequence[Check], requested: Sequence[str],
                       kmh: bool = False) -> list[str]:
    """Why the overall verdict cannot be "pass" although nothing failed (empty when it can);
    speeds [m/s] with km/h beside them when ``kmh`` (a case that gave ``speeds_kmh``)."""
    reasons: list[str] = []
    if not requested:
        reasons.append("no code provision was requested ([check] codes is empty): "
                       "nothing was compared")
    decided: set[str] = set()
    checked = governing(checks)
    for code, g in checked.items():
        if g.check is None:
            reasons.append(f"{code}: {g.reason}")
        else:
            decided.add(code)
        # effects it covers that check.effect left uncompared: never covered (a provision
        # an exceeded check fails is decided however they would come out)
        if g.unchecked and g.verdict != CheckVerdict.EXCEEDED:
            reasons.append(f"{code}: {g.unchecked}")
    # a requested provision with no check at all (an included one whose file names none of
    # the computed effects): nothing of it was compared
    reasons.extend(f"{code}: no check was made (it covers none of the effects computed)"
                   for code in dict.fromkeys(requested) if code not in checked)
    blind = [c for c in checks if c.verdict == CheckVerdict.COVERED and c.error is None]
    if blind:
        reasons.append(f"{len(blind)} covered check(s) without a numerical-error estimate "
                       "(analysis.error_estimate = false): how close the DAF is to the "
                       "allowance within the analysis' accuracy is unknown")
    # an effect the provision covers whose allowance it does not give for this bridge (an
    # interior support's shear without a rule for its length): not compared, so not passed
    for verdict in (CheckVerdict.INVALID, CheckVerdict.INCOMPLETE, CheckVerdict.NOT_APPLICABLE):
        # rows of provisions that were otherwise compared (the others are named above)
        bad = [c for c in checks if c.verdict == verdict and c.code in decided]
        if bad:
            # one named, as an example when there are more (a count beside one check read
            # as if all were that one's)
            codes = list(dict.fromkeys(c.code for c in bad))
            which = (": " if len(bad) == 1 else
                     f" ({len(codes)} provision(s): {', '.join(codes)}), for example ")
            reasons.append(f"{len(bad)} check(s) {verdict}{which}{bad[0].code} for "
                           f"{bad[0].effect} at {speed_text(bad[0].speed, kmh)} on "
                           f"'{bad[0].surface}' "
                           f"({bad[0].reason})")
    return reasons


def overall_verdict(checks: Iterable[Check], requested: Sequence[str] | None = None) -> str:
    """Overall verdict of a case: "fail", "incomplete" or "pass" (module docstring).

    ``requested`` are the provision ids the case asked for; when omitted they are the
    codes of ``checks`` (so an empty list of checks is "incomplete": nothing compared).
    """
    checks = list(checks)
    if requested is None:
        requested = list(dict.fromkeys(c.code for c in checks))
    if any(c.verdict == CheckVerdict.EXCEEDED for c in checks):
        return Verdict.FAIL
    return Verdict.INCOMPLETE if incomplete_reasons(checks, requested) else Verdict.PASS


__all__ = ["COMPARED", "EFFECTS", "TOLERANCE", "VERDICTS", "Check", "Governing",
           "covered_kinds", "effect_kind", "governing", "incomplete_reasons",
           "overall_verdict", "provision_warning_items", "provision_warnings",
           "resolve_provisions", "row_effects", "run_checks"]
