"""The check: does each code's dynamic allowance cover the computed DAF?

For every speed x surface result and every provision of the case, the
allowance is evaluated for this bridge (fundamental frequency, span, number
of vehicle axles) and compared with the computed DAF (the mid-span deflection
DAF by default, as the paper does; the mid-span moment DAF with
``effect="moment"``; both with ``effect="both"``).

Verdicts: ``covered`` (DAF <= allowance), ``exceeded``, ``not applicable``
(the bridge lies outside the provision's valid range, or a variable the
provision needs is not part of the case; the reason is given, nothing is
extrapolated) and ``included`` (the code includes the amplification in its
load model and gives no separate factor).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Protocol

from .errors import InputError, ProvisionError
from .provisions import Provision, evaluate, load_provisions, unknown_id_message
from .quantities import BridgeQuantities

EFFECTS = ("deflection", "moment", "both")
VERDICTS = ("covered", "exceeded", "not applicable", "included")

# Allowances and DAFs are compared to this absolute tolerance, so that a DAF equal to the
# allowance in its printed digits is not "exceeded" by floating-point round-off
# (1 + 33/100 is 1.3300000000000001 in binary). It is far below any modelling accuracy.
TOLERANCE = 1e-9


class _Row(Protocol):
    speed: float
    surface: str
    daf: float
    daf_moment: float


@dataclass(frozen=True)
class Check:
    """One provision against one computed DAF.

    Attributes
    ----------
    code: provision id, e.g. "aashto-lrfd"
    citation: title, edition, clause and table of the provision
    status: confirmation status of the provision at this bridge
        ("confirmed" | "secondary source" | "unconfirmed")
    effect: which computed DAF is compared ("deflection" | "moment")
    allowance: the code's DAF (1 + increment, or the factor) for this bridge [-];
        None when not applicable or included
    speed [m/s]; surface (label)
    daf: the computed DAF compared [-]
    margin: allowance - daf [-]; None without an allowance
    verdict: "covered" | "exceeded" | "not applicable" | "included"
    reason: why not applicable / included, or a note
    edition: edition of the code
    basis: the bridge quantity the allowance was evaluated at (e.g. "f0 = 3.2 Hz")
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

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: code, citation, allowance, speed, surface, daf, verdict and the rest."""
        d = asdict(self)
        order = ("code", "citation", "allowance", "speed", "surface", "daf", "verdict",
                 "margin", "effect", "status", "edition", "basis", "reason")
        return {k: d[k] for k in order}


def resolve_provisions(provision_ids: Iterable[str], codes_dirs: Iterable[str | Path] = ()
                       ) -> list[Provision]:
    """The provisions named by ``provision_ids``, in order (an unknown id lists the valid)."""
    ids = list(provision_ids)
    if not ids:
        return []
    known = load_provisions(codes_dirs)
    out = []
    for pid in ids:
        if pid not in known:
            raise ProvisionError("check.codes: " + unknown_id_message(pid, known))
        out.append(known[pid])
    return out


def run_checks(rows: Sequence[_Row], *, f1_hz: float, span: float, n_axles: int,
               provision_ids: Iterable[str], effect: str = "deflection",
               codes_dirs: Iterable[str | Path] = ()) -> list[Check]:
    """One check per provision x result row (x effect), provision-major.

    Parameters
    ----------
    rows: results with ``.speed`` [m/s], ``.surface``, ``.daf`` and ``.daf_moment`` [-]
    f1_hz: bridge fundamental frequency [Hz]; span [m]; n_axles: axles of the vehicle
    provision_ids: provision ids (``vbicheck codes list``); unknown ids raise ProvisionError
    effect: "deflection" (paper), "moment", or "both" (one check per effect)
    codes_dirs: extra folders of provision files
    """
    if effect not in EFFECTS:
        raise InputError(f"check.effect: {effect!r} is not allowed; use one of "
                         f"{', '.join(repr(e) for e in EFFECTS)}")
    if not (math.isfinite(f1_hz) and f1_hz > 0):
        raise InputError(f"bridge fundamental frequency {f1_hz!r} Hz must be a positive number")
    if not (math.isfinite(span) and span > 0):
        raise InputError(f"bridge.span {span!r} m must be a positive number")
    effects = ("deflection", "moment") if effect == "both" else (effect,)
    checks: list[Check] = []
    quantities = BridgeQuantities.simple_span(f1_hz, span, n_axles)
    for p in resolve_provisions(provision_ids, codes_dirs):
        allowances = {eff: evaluate(p, quantities, f"{eff}:span-1") for eff in effects}
        for row in rows:
            for eff in effects:
                a = allowances[eff]
                daf = float(row.daf if eff == "deflection" else row.daf_moment)
                if a.value is None:
                    verdict, margin = a.verdict or "not applicable", None
                else:
                    margin = a.value - daf
                    verdict = "covered" if daf <= a.value + TOLERANCE else "exceeded"
                checks.append(Check(
                    code=p.id, citation=p.citation, status=a.status, effect=eff,
                    allowance=a.value, speed=float(row.speed), surface=row.surface, daf=daf,
                    margin=margin, verdict=verdict, reason=a.reason, edition=p.edition,
                    basis=a.basis))
    return checks


def overall_verdict(checks: Iterable[Check]) -> str:
    """ "pass" when every applicable check is covered ("not applicable" and "included"
    do not fail), else "fail"."""
    return "fail" if any(c.verdict == "exceeded" for c in checks) else "pass"


__all__ = ["EFFECTS", "TOLERANCE", "VERDICTS", "Check", "overall_verdict",
           "resolve_provisions", "run_checks"]
