"""Review of many submissions: one verdict per case file, one bad submission never
stops the others (:func:`review`)."""

from __future__ import annotations

import dataclasses
import math
import re
import time
import traceback
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import __version__
from ..case import load_case
from ..errors import CaseFileError, InputError, RenderError, VbiCheckError
from .runner import Progress, check_workers, run_many

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from ..compare import Check
    from ..results import CaseResult

@dataclass(frozen=True)
class Submission:
    """One case file to review.

    name: as the user sees it (the path given, or found in a folder given);
    report_stem: a file-name-safe stem for its reports, unique in the review.
    """

    path: str
    name: str
    report_stem: str


@dataclass(frozen=True)
class GoverningCheck:
    """The check with the smallest margin (allowance - DAF) of a submission."""

    code: str
    citation: str
    effect: str
    speed: float
    surface: str
    daf: float
    allowance: float
    margin: float
    verdict: str

    @classmethod
    def from_check(cls, c: Check) -> GoverningCheck:
        return cls(code=c.code, citation=c.citation, effect=c.effect, speed=float(c.speed),
                   surface=c.surface, daf=float(c.daf), allowance=float(c.allowance),
                   margin=float(c.margin), verdict=c.verdict)

    def describe(self) -> str:
        """One line, e.g. ``aashto-lrfd exceeded at 35 m/s (126 km/h) on 'good': DAF 1.414 >
        allowance 1.330 by 0.084 (6.3 %)``."""
        rel = -self.margin / self.allowance * 100
        where = (f"at {self.speed:g} m/s ({self.speed * 3.6:.0f} km/h) on {self.surface!r}"
                 + ("" if self.effect == "deflection" else f" ({self.effect} DAF)"))
        if self.verdict == "exceeded":
            return (f"{self.code} exceeded {where}: DAF {self.daf:.3f} > allowance "
                    f"{self.allowance:.3f} by {-self.margin:.3f} ({rel:.1f} %)")
        return (f"{self.code} covers {where}: DAF {self.daf:.3f} <= allowance "
                f"{self.allowance:.3f}, margin {self.margin:.3f}")

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class Outcome:
    """The review of one submission.

    status: "pass" | "fail" | "error"; message: "" on a pass, the governing
    exceedance on a fail, the one-line reason on an error; governing: the
    check with the smallest margin; max_daf: the largest DAF computed (of
    the effect checked); exceeded: every exceeded check; seconds: wall time.
    """

    submission: Submission
    status: str
    message: str = ""
    title: str = ""
    case_sha256: str = ""
    governing: GoverningCheck | None = None
    max_daf: float | None = None
    n_checks: int = 0
    exceeded: tuple[GoverningCheck, ...] = ()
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
        """"pass", "fail" or "invalid" (the submission could not be reviewed)."""
        return {"pass": "pass", "fail": "fail"}.get(self.status, "invalid")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (no timings, so that every way of running gives the same)."""
        return {
            "submission": self.name, "path": self.submission.path, "title": self.title,
            "verdict": self.verdict, "message": self.message,
            "case_sha256": self.case_sha256 or None,
            "governing_daf": self.governing.daf if self.governing else self.max_daf,
            "governing": self.governing.to_dict() if self.governing else None,
            "max_daf": self.max_daf, "checks": self.n_checks,
            "exceeded": [c.to_dict() for c in self.exceeded],
            "warnings": list(self.warnings), "reports": list(self.reports),
            "error_type": self.error_type or None,
        }


@dataclass(frozen=True)
class ReviewOptions:
    """What every submission of a review shares."""

    codes_dirs: tuple[str, ...] = ()
    reports_dir: str | None = None
    date: str | None = None


@dataclass(frozen=True)
class ReviewResult:
    """Every outcome of a review, in the order the submissions were given."""

    outcomes: tuple[Outcome, ...]
    workers: int = 1
    scheduler: str | None = None
    seconds: float = 0.0
    notes: tuple[str, ...] = ()

    def count(self, verdict: str) -> int:
        return sum(o.verdict == verdict for o in self.outcomes)

    @property
    def verdict(self) -> str:
        """"pass" when every submission passes, else "fail"."""
        return "pass" if all(o.verdict == "pass" for o in self.outcomes) else "fail"

    @property
    def exit_code(self) -> int:
        return 0 if self.verdict == "pass" else 1

    @property
    def throughput(self) -> float:
        """Submissions per minute (wall time of the whole review)."""
        return 60.0 * len(self.outcomes) / self.seconds if self.seconds > 0 else math.inf

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "vbicheck_version": __version__,
            "submissions": [o.to_dict() for o in self.outcomes],
            "total": len(self.outcomes), "passed": self.count("pass"),
            "failed": self.count("fail"), "invalid": self.count("invalid"),
            "verdict": self.verdict,
        }

    def summary_frame(self) -> pd.DataFrame:
        """One row per submission: verdict, governing DAF and check, margin, message."""
        import pandas as pd

        rows = []
        for o in self.outcomes:
            g = o.governing
            rows.append({
                "submission": o.name, "title": o.title, "verdict": o.verdict,
                "governing_daf": g.daf if g else o.max_daf,
                "governing_check": g.code if g else None,
                "governing_effect": g.effect if g else None,
                "governing_speed": g.speed if g else None,
                "governing_surface": g.surface if g else None,
                "governing_allowance": g.allowance if g else None,
                "governing_margin": g.margin if g else None,
                "checks": o.n_checks if o.status != "error" else None,
                "exceeded": len(o.exceeded) if o.status != "error" else None,
                "message": o.message, "case_sha256": o.case_sha256 or None,
            })
        frame = pd.DataFrame.from_records(rows, columns=[
            "submission", "title", "verdict", "governing_daf", "governing_check",
            "governing_effect", "governing_speed", "governing_surface", "governing_allowance",
            "governing_margin", "checks", "exceeded", "message", "case_sha256"])
        return frame.astype({"checks": "Int64", "exceeded": "Int64"})


_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")
_RESERVED = {"con", "prn", "aux", "nul", *(f"com{i}" for i in range(1, 10)),
             *(f"lpt{i}" for i in range(1, 10))}


def safe_stem(name: str, limit: int = 80) -> str:
    """A file-name stem made from a submission name: letters, digits, ``.``, ``_``, ``-``.

    ``"north/Bridge A (rev 2).toml"`` -> ``"north-Bridge-A-rev-2"``.
    """
    text = re.sub(r"\.toml$", "", name.replace("\\", "/"), flags=re.I)
    text = _UNSAFE.sub("-", text.replace("/", "-")).strip("-.")
    text = re.sub(r"-{2,}", "-", text)[:limit].strip("-.")
    if not text:
        text = "submission"
    if text.split(".")[0].lower() in _RESERVED:
        text = "_" + text
    return text


def collect_submissions(paths: Iterable[str | Path]) -> list[Submission]:
    """The case files named by ``paths``: files as given, folders searched for ``*.toml``
    (recursively, sorted, hidden folders skipped). A path that does not exist is kept
    (it becomes an invalid submission); a folder without case files is an error."""
    found: list[tuple[str, str]] = []  # (path, name relative to the argument)
    seen: set[Path] = set()
    given = list(paths)
    if not given:
        raise InputError("review: no submissions given; name case files or folders of them")
    for arg in given:
        p = Path(arg)
        if p.is_dir():
            files = sorted(f for f in p.rglob("*.toml") if f.is_file()
                           and not any(part.startswith(".") for part in f.relative_to(p).parts))
            if not files:
                raise InputError(f"{arg}: no *.toml case files in this folder")
            for f in files:
                found.append((str(f), f.relative_to(p).as_posix()))
        else:
            found.append((str(p), p.name))
    subs: list[Submission] = []
    stems: set[str] = set()
    for path, rel in found:
        key = Path(path).resolve()
        if key in seen:
            continue
        seen.add(key)
        stem = base = safe_stem(rel)
        k = 2
        while stem.lower() in stems:
            stem = f"{base}-{k}"
            k += 1
        stems.add(stem.lower())
        subs.append(Submission(path=path, name=Path(path).as_posix(), report_stem=stem))
    return subs


def _governing(checks: Sequence[Check]) -> Check | None:
    rated = [c for c in checks if c.allowance is not None and c.margin is not None]
    return min(rated, key=lambda c: c.margin) if rated else None


def outcome_of(sub: Submission, result: CaseResult) -> Outcome:
    """The outcome of a computed submission."""
    checks = result.checks
    gov = _governing(checks)
    exceeded = tuple(GoverningCheck.from_check(c) for c in checks if c.verdict == "exceeded")
    effect = result.case.check.effect
    dafs = [r.daf_moment if effect == "moment" else
            (max(r.daf, r.daf_moment) if effect == "both" else r.daf) for r in result.rows]
    governing = GoverningCheck.from_check(gov) if gov is not None else None
    status = result.verdict
    if status == "fail":
        worst = exceeded[0] if governing is None or governing.verdict != "exceeded" else governing
        message = worst.describe()
        if len(exceeded) > 1:
            message += f"; {len(exceeded)} of {len(checks)} checks exceeded"
    else:
        message = ""
    return Outcome(submission=sub, status=status, message=message, title=result.case.title,
                   case_sha256=result.case.sha256, governing=governing,
                   max_daf=float(max(dafs)) if dafs else None, n_checks=len(checks),
                   exceeded=exceeded, warnings=tuple(result.warnings))


def _write_reports(result: CaseResult, sub: Submission, opts: ReviewOptions
                   ) -> tuple[tuple[str, ...], tuple[str, ...]]:
    from ..report import write_report

    folder = Path(opts.reports_dir or ".")
    html = folder / f"{sub.report_stem}.html"
    pdf = folder / f"{sub.report_stem}.pdf"
    notes: list[str] = []
    try:
        write_report(result, pdf=pdf, html=html, date=opts.date)
        return (str(html), str(pdf)), ()
    except RenderError as exc:
        notes.append(f"PDF report not written: {' '.join(str(exc).split())}")
    write_report(result, html=html, date=opts.date)
    return (str(html),), tuple(notes)


def review_one(sub: Submission, opts: ReviewOptions = ReviewOptions()) -> Outcome:
    """Review one submission. Never raises: every problem becomes an "error" outcome
    (an unexpected exception, a bug, keeps its traceback in the outcome)."""
    from ..workflow import run_case

    t0 = time.perf_counter()
    try:
        case = load_case(sub.path, codes_dirs=opts.codes_dirs)
        result = run_case(case, codes_dirs=opts.codes_dirs)
        out = outcome_of(sub, result)
        if opts.reports_dir is not None:
            try:
                paths, notes = _write_reports(result, sub, opts)
            except VbiCheckError as exc:
                paths, notes = (), (f"report not written: {' '.join(str(exc).split())}",)
            out = dataclasses.replace(out, reports=paths, warnings=out.warnings + notes)
    except VbiCheckError as exc:
        text = " ".join(str(exc).split())
        if not isinstance(exc, CaseFileError):
            text = f"{sub.name}: {text}"
        out = Outcome(submission=sub, status="error", message=text,
                      error_type=type(exc).__name__)
    except Exception as exc:  # a bug: keep going with the others, keep the traceback
        out = Outcome(submission=sub, status="error",
                      message=f"{sub.name}: internal error ({type(exc).__name__}: "
                              f"{' '.join(str(exc).split())[:200]}); please report it",
                      error_type=type(exc).__name__, traceback=traceback.format_exc())
    return dataclasses.replace(out, seconds=time.perf_counter() - t0)


def _review_task(task: tuple[Submission, ReviewOptions]) -> Outcome:
    return review_one(*task)


def review(paths: Iterable[str | Path], *, codes_dirs: Iterable[str | Path] = (),
           reports_dir: str | Path | None = None, date: str | None = None, workers: int = 1,
           scheduler: str | None = None, progress: Progress | None = None) -> ReviewResult:
    """Review every submission under ``paths`` and return the outcomes in order.

    ``reports_dir``: write an HTML (and, when WeasyPrint works, a PDF) report
    per reviewed submission there, named from the submission. ``workers``:
    local processes; ``scheduler``: a Dask distributed scheduler address.
    """
    check_workers(workers)
    subs = collect_submissions(paths)
    dirs = tuple(str(d) for d in codes_dirs)
    if dirs:  # a broken --codes-dir is a usage error, not every submission's
        from ..provisions import load_provisions

        load_provisions(dirs)
    if reports_dir is not None:
        rd = Path(reports_dir)
        try:
            rd.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"{reports_dir}: cannot create the reports folder "
                             f"({exc.strerror})") from None
    opts = ReviewOptions(codes_dirs=dirs, reports_dir=None if reports_dir is None
                         else str(reports_dir), date=date)
    t0 = time.perf_counter()
    outcomes = run_many(_review_task, [(s, opts) for s in subs], workers=workers,
                        scheduler=scheduler, progress=progress, stage="review")
    return ReviewResult(outcomes=tuple(outcomes), workers=workers, scheduler=scheduler,
                        seconds=time.perf_counter() - t0)

