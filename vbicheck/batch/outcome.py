"""The result of a review: one :class:`Outcome` per submission and the
:class:`ReviewResult` of them all, as JSON, CSV rows and counts.

Statuses and verdicts use the words of :mod:`vbicheck.verdicts`: a submission passes
only when its overall verdict is ``pass``; ``fail`` (an allowance exceeded) and
``incomplete`` (a requested provision had no valid comparison) are not passed, and
neither is ``invalid`` (the submission could not be reviewed: status ``error``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from .. import __version__
from ..safeio import csv_text, display_path
from ..units import speed_text
from ..verdicts import Verdict
from .submissions import Submission

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from ..compare import Check

#: status of a submission that could not be reviewed; its verdict is "invalid"
ERROR = "error"
INVALID = "invalid"
#: columns of the CSV summary, in order
SUMMARY_COLUMNS = (
    "submission", "title", "verdict", "governing_daf", "governing_check", "governing_effect",
    "governing_speed", "governing_surface", "governing_allowance", "governing_margin",
    "checks", "exceeded", "message", "case_sha256")

@dataclass(frozen=True)
class GoverningCheck:
    """A compared check of a submission (the governing one, or an exceeded one), with the
    keys of ``run``'s ``checks[]``: its status (a secondary-source allowance must be
    verified), basis, numerical error [-] and notes."""

    code: str
    citation: str
    effect: str
    speed: float
    surface: str
    daf: float
    allowance: float
    margin: float
    verdict: str
    status: str = ""
    edition: str = ""
    basis: str = ""
    reason: str = ""
    error: float | None = None
    note: str = ""

    @classmethod
    def from_check(cls, c: Check) -> GoverningCheck:
        return cls(code=c.code, citation=c.citation, effect=c.effect, speed=float(c.speed),
                   surface=c.surface, daf=float(c.daf), allowance=float(c.allowance),
                   margin=float(c.margin), verdict=str(c.verdict), status=c.status,
                   edition=c.edition, basis=c.basis, reason=c.reason,
                   error=None if c.error is None else float(c.error), note=c.note)

    def describe(self) -> str:
        """One line, e.g. ``aashto-lrfd exceeded at 35 m/s (126 km/h) on 'good': DAF 1.414 >
        allowance 1.330 by 0.084 (6.3 %)``."""
        rel = -self.margin / self.allowance * 100
        where = (f"at {speed_text(self.speed, True)} on {self.surface!r}"
                 + ("" if self.effect == "deflection" else f" ({self.effect} DAF)"))
        if self.verdict == "exceeded":
            return (f"{self.code} exceeded {where}: DAF {self.daf:.3f} > allowance "
                    f"{self.allowance:.3f} by {-self.margin:.3f} ({rel:.1f} %)")
        return (f"{self.code} covers {where}: DAF {self.daf:.3f} <= allowance "
                f"{self.allowance:.3f}, margin {self.margin:.3f}")

    def to_dict(self) -> dict[str, Any]:
        """The keys of ``run``'s ``checks[]``, in its order."""
        d = dataclasses.asdict(self)
        from ..compare import CHECK_KEYS

        return {k: d[k] for k in CHECK_KEYS}


@dataclass(frozen=True)
class Outcome:
    """The review of one submission.

    Attributes
    ----------
    status : str
        "pass" | "fail" | "incomplete" | "error".
    message : str
        "" on a pass, the governing exceedance on a fail, the provisions without a
        valid comparison and why on an incomplete, the one-line reason on an error.
    governing : GoverningCheck or None
        The check with the smallest margin.
    max_daf : float or None
        The largest DAF computed (of every effect checked; of every effect when none was),
        rows with lift-off included. [-]
    max_valid_daf : float or None
        The same over the rows inside the model's validity (no lift-off); None when no row
        is valid. [-]
    exceeded : tuple of GoverningCheck
        Every exceeded check.
    reasons : tuple of str
        Why it is incomplete, one per provision.
    seconds : float
        Wall time. [s]
    """

    submission: Submission
    status: str
    message: str = ""
    title: str = ""
    case_sha256: str = ""
    governing: GoverningCheck | None = None
    max_daf: float | None = None
    max_valid_daf: float | None = None
    n_checks: int = 0
    exceeded: tuple[GoverningCheck, ...] = ()
    reasons: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    reports: tuple[str, ...] = ()
    error_type: str = ""
    traceback: str = ""
    seconds: float = 0.0

    @property
    def name(self) -> str:
        return self.submission.name

    @property
    def verdict(self) -> str:
        """"pass", "fail", "incomplete" or "invalid" (the submission could not be
        reviewed)."""
        return self.status if self.status in tuple(Verdict) else INVALID

    @property
    def passed(self) -> bool:
        return self.verdict == Verdict.PASS

    @property
    def governing_daf(self) -> float | None:
        """The governing check's DAF; without one, the largest DAF of the valid rows (a
        row with lift-off never governs); None when no row is valid. [-]"""
        return self.governing.daf if self.governing else self.max_valid_daf

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (no timings, so that every way of running gives the same)."""
        return {
            "submission": self.name, "path": display_path(self.submission.path),
            "title": self.title,
            "verdict": self.verdict, "message": self.message,
            "case_sha256": self.case_sha256 or None,
            "governing_daf": self.governing_daf,
            "governing": self.governing.to_dict() if self.governing else None,
            # (null for a submission not reviewed, as the CSV's empty cell: a tester's finding)
            "max_daf": self.max_daf,
            "checks": self.n_checks if self.status != ERROR else None,
            "exceeded": [c.to_dict() for c in self.exceeded],
            "incomplete_reasons": list(self.reasons),
            "warnings": list(self.warnings), "reports": list(self.reports),
            "error_type": self.error_type or None,
        }


@dataclass(frozen=True)
class ReviewResult:
    """Every outcome of a review, in the order the submissions were given; ``notes``: what
    the review says of the run as a whole (a reports folder holding reports it did not
    write)."""

    outcomes: tuple[Outcome, ...]
    workers: int = 1
    scheduler: str | None = None
    seconds: float = 0.0
    notes: tuple[str, ...] = ()

    def count(self, verdict: str) -> int:
        return sum(o.verdict == verdict for o in self.outcomes)

    @property
    def verdict(self) -> str:
        """"pass" when every submission passes, else "fail" (anything failed, incomplete
        or invalid is not passed)."""
        return Verdict.PASS if all(o.passed for o in self.outcomes) else Verdict.FAIL

    @property
    def exit_code(self) -> int:
        """0 when every submission passes, else 1."""
        return 0 if self.verdict == Verdict.PASS else 1

    def tally(self) -> str:
        """``"5 submission(s): 2 passed, 1 failed, 1 incomplete, 1 invalid"``."""
        return (f"{len(self.outcomes)} submission(s): {self.count(Verdict.PASS)} passed, "
                f"{self.count(Verdict.FAIL)} failed, {self.count(Verdict.INCOMPLETE)} "
                f"incomplete, {self.count(INVALID)} invalid")

    @property
    def throughput(self) -> float:
        """Submissions per minute (wall time of the whole review)."""
        return 60.0 * len(self.outcomes) / self.seconds if self.seconds > 0 else math.inf

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "vbicheck_version": __version__,
            "submissions": [o.to_dict() for o in self.outcomes],
            "total": len(self.outcomes), "passed": self.count(Verdict.PASS),
            "failed": self.count(Verdict.FAIL), "incomplete": self.count(Verdict.INCOMPLETE),
            "invalid": self.count(INVALID), "verdict": str(self.verdict),
            "notes": list(self.notes),
        }

    def summary_rows(self) -> list[dict[str, Any]]:
        """One dict per submission (keys :data:`SUMMARY_COLUMNS`): verdict, governing DAF
        and check, margin, message."""
        rows = []
        for o in self.outcomes:
            g = o.governing
            reviewed = o.status != ERROR
            rows.append({
                "submission": o.name, "title": o.title, "verdict": str(o.verdict),
                "governing_daf": o.governing_daf,
                "governing_check": g.code if g else None,
                "governing_effect": g.effect if g else None,
                "governing_speed": g.speed if g else None,
                "governing_surface": g.surface if g else None,
                "governing_allowance": g.allowance if g else None,
                "governing_margin": g.margin if g else None,
                "checks": o.n_checks if reviewed else None,
                "exceeded": len(o.exceeded) if reviewed else None,
                "message": o.message, "case_sha256": o.case_sha256 or None,
            })
        return rows

    def summary_csv(self) -> str:
        """The CSV summary (``review --summary``): :meth:`summary_rows`, text cells made
        safe for spreadsheets; no pandas needed."""
        return csv_text(SUMMARY_COLUMNS, self.summary_rows())

    def summary_frame(self) -> pd.DataFrame:
        """:meth:`summary_rows` as a pandas frame."""
        import pandas as pd

        frame = pd.DataFrame.from_records(self.summary_rows(), columns=list(SUMMARY_COLUMNS))
        return frame.astype({"checks": "Int64", "exceeded": "Int64"})


__all__ = ["ERROR", "INVALID", "SUMMARY_COLUMNS", "GoverningCheck", "Outcome", "ReviewResult"]
