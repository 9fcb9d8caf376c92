"""The governing check of each provision and the overall verdict: pure functions over checks.

One home for the choice the console, ``review`` and the report all make:
which check governs a provision (the smallest margin among the *valid*
comparisons), which checks were excluded and why (a result row outside the
model's validity, e.g. a wheel lifting off), and the overall verdict.

Rules (issue 8):

* a check is *excluded* when its verdict is ``invalid`` or its result row is
  named in ``invalid`` (speed, surface -> reason, e.g. from
  :func:`invalid_rows`); excluded checks are listed, never governing;
* a provision is ``exceeded`` when a valid check exceeds its allowance,
  ``covered`` when it has valid checks and none exceeds, otherwise it has no
  valid comparison: ``included`` / ``not applicable`` when every check says so,
  else ``invalid``;
* overall ``fail`` when any provision is exceeded; otherwise ``incomplete``
  when no provision was checked, a provision has no valid comparison, or any
  check was excluded; otherwise ``pass``.

Nothing here imports numpy, the analysis or the report's templates.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..verdicts import CheckVerdict, Verdict

#: Reason given for a lift-off row (the linear contact model no longer holds).
LIFT_OFF_REASON = ("lift-off: a wheel would leave the surface (contact force minus the peak "
                   "factor times σ below zero), outside the linear model's validity")

#: A result row: its speed [m/s] and surface label.
RowKey = tuple[float, str]

_JUDGED = (CheckVerdict.COVERED, CheckVerdict.EXCEEDED)


def row_key(speed: float, surface: str) -> RowKey:
    """The key of a result row: the speed [m/s] rounded to 1e-9 m/s, and the surface label."""
    return (round(float(speed), 9), str(surface))


def invalid_rows(rows: Iterable[Any]) -> dict[RowKey, str]:
    """The result rows outside the model's validity, with the reason.

    Parameters
    ----------
    rows : iterable of result rows
        Each with ``speed`` [m/s], ``surface`` and the validity flag ``lift_off``.

    Returns
    -------
    dict
        :func:`row_key` -> reason, for every row with lift-off.
    """
    return {row_key(r.speed, r.surface): LIFT_OFF_REASON
            for r in rows if bool(getattr(r, "lift_off", False))}


@dataclass(frozen=True)
class Excluded:
    """A check left out of the choice of the governing row, and why."""

    check: Any
    reason: str


@dataclass(frozen=True)
class Governing:
    """What governs one provision.

    Attributes
    ----------
    code : str
        Provision id.
    verdict : str
        ``covered`` | ``exceeded`` (over the valid checks), or ``included`` |
        ``not applicable`` | ``invalid`` when no valid comparison exists.
    check : Check or None
        The governing check: smallest margin (allowance - DAF) among the valid
        covered/exceeded checks; None without a valid comparison.
    checks : tuple
        Every check of the provision, in the given order.
    excluded : tuple of Excluded
        Checks left out because their result row is invalid.
    effects : tuple of str
        The load effects compared (in order of first appearance).
    """

    code: str
    verdict: str
    check: Any
    checks: tuple[Any, ...]
    excluded: tuple[Excluded, ...]
    effects: tuple[str, ...]

    @property
    def judged(self) -> tuple[Any, ...]:
        """The valid checks with an allowance (covered or exceeded)."""
        gone = {id(e.check) for e in self.excluded}
        return tuple(c for c in self.checks if id(c) not in gone and c.verdict in _JUDGED)

    @property
    def n_exceeded(self) -> int:
        """How many valid checks exceed the allowance."""
        return sum(c.verdict == CheckVerdict.EXCEEDED for c in self.judged)

    @property
    def valid(self) -> bool:
        """True when the provision has at least one valid comparison."""
        return self.check is not None


def _margin(check: Any) -> float:
    m = getattr(check, "margin", None)
    if m is None:
        return float(check.allowance) - float(check.daf)
    return float(m)


def _exclusion(check: Any, invalid: Mapping[RowKey, str]) -> str | None:
    if check.verdict == CheckVerdict.INVALID:
        return getattr(check, "reason", "") or invalid.get(
            row_key(check.speed, check.surface), "outside the model's validity")
    return invalid.get(row_key(check.speed, check.surface))


def governing_checks(checks: Iterable[Any], *, invalid: Mapping[RowKey, str] | None = None
                     ) -> list[Governing]:
    """The governing check of every provision, among valid rows only.

    Parameters
    ----------
    checks : iterable of :class:`vbicheck.compare.Check`
        ``result.checks`` (code, effect, speed [m/s], surface, allowance [-],
        daf [-], margin [-], verdict, reason).
    invalid : mapping, optional
        :func:`row_key` -> reason of the result rows outside the model's
        validity (e.g. :func:`invalid_rows` of ``result.rows``); checks whose
        verdict is ``invalid`` are excluded in any case.

    Returns
    -------
    list of Governing
        One per provision, in order of first appearance.
    """
    bad = dict(invalid or {})
    groups: dict[str, list[Any]] = {}
    for ch in checks:
        groups.setdefault(ch.code, []).append(ch)
    out = []
    for code, mine in groups.items():
        excluded = []
        valid = []
        for ch in mine:
            why = _exclusion(ch, bad)
            if why is None:
                valid.append(ch)
            elif ch.verdict in _JUDGED or ch.verdict == CheckVerdict.INVALID:
                excluded.append(Excluded(ch, why))
            else:  # not applicable / included rows stay what they are
                valid.append(ch)
        judged = [c for c in valid if c.verdict in _JUDGED]
        gov = min(judged, key=_margin) if judged else None
        if any(c.verdict == CheckVerdict.EXCEEDED for c in judged):
            verdict = CheckVerdict.EXCEEDED
        elif judged:
            verdict = CheckVerdict.COVERED
        elif valid and all(c.verdict == CheckVerdict.INCLUDED for c in valid):
            verdict = CheckVerdict.INCLUDED
        elif valid and all(c.verdict == CheckVerdict.NOT_APPLICABLE for c in valid):
            verdict = CheckVerdict.NOT_APPLICABLE
        else:
            verdict = CheckVerdict.INVALID
        effects = tuple(dict.fromkeys(str(c.effect) for c in mine))
        out.append(Governing(code=code, verdict=str(verdict), check=gov, checks=tuple(mine),
                             excluded=tuple(excluded), effects=effects))
    return out


def overall_verdict(governing: Sequence[Governing]) -> str:
    """``fail`` | ``incomplete`` | ``pass`` of a case from :func:`governing_checks`.

    ``fail`` when a provision is exceeded by a valid check; otherwise
    ``incomplete`` when nothing was checked, a provision has no valid
    comparison, or a check was excluded; otherwise ``pass``.
    """
    if any(g.verdict == CheckVerdict.EXCEEDED for g in governing):
        return str(Verdict.FAIL)
    if not governing or any(not g.valid or g.excluded for g in governing):
        return str(Verdict.INCOMPLETE)
    return str(Verdict.PASS)


__all__ = ["LIFT_OFF_REASON", "Excluded", "Governing", "governing_checks", "invalid_rows",
           "overall_verdict", "row_key"]
