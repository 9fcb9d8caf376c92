"""Batch work: review of many submissions and parametric sweeps (the paper's Section 5).

Library functions that return result objects; the CLI (:mod:`vbicheck.cli.batch`)
formats them. Both run their items in-process, in local processes
(``workers > 1``) or on a Dask distributed cluster (``scheduler``), with
identical results: every item is computed by the same pure function of its
input, and the results are put back in input order.

* :func:`review` runs every submission (a case file) through
  :func:`vbicheck.workflow.run_case` and gives one :class:`Outcome` each:
  "pass", "fail" (which code, speed and surface exceeded, by how much) or
  "error" (the one-line reason). One bad submission never stops the others.
* :func:`sweep` runs a case over a grid of speeds, spans (Section 5.2: the
  span sets the bridge frequency) and axle spacings (Section 5.3: the pitch
  inertia scales with S^2 so that the vehicle frequencies stay) and returns a
  tidy table.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
import time
import traceback
import uuid
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from . import __version__
from .case import Case, CheckSpec, check_cost, check_plausible, load_case
from .core import vehicle as vm
from .errors import CaseFileError, InputError, RenderError, VbiCheckError
from .limits import (
    MAX_AXLE_SPACING,
    MAX_GRID_POINTS,
    MAX_SPAN,
    MAX_SPEED,
    MAX_SPEEDS,
    MAX_SWEEP_SECONDS,
    MAX_WORKERS,
)
from .properties import bounce_frequency_hz, frequency_ratio

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from matplotlib.figure import Figure

    from .compare import Check
    from .results import CaseResult

T = TypeVar("T")
R = TypeVar("R")
#: progress(stage, done, total)
Progress = Callable[[str, int, int], None]



# ---------------------------------------------------------------------------
# Running many items: in-process, local processes or Dask
# ---------------------------------------------------------------------------


def check_workers(workers: int) -> int:
    """``workers`` as a count of local processes (1 = in this process)."""
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= MAX_WORKERS:
        raise InputError(f"--workers: {workers!r}: must be a whole number from 1 to {MAX_WORKERS}")
    return workers


def run_many(fn: Callable[[T], R], items: Sequence[T], *, workers: int = 1,
             scheduler: str | None = None, progress: Progress | None = None,
             stage: str = "items") -> list[R]:
    """``[fn(item) for item in items]``, in order, optionally in parallel.

    ``fn`` must be a module-level function (it is pickled by reference) that
    does not raise for a bad item. ``workers > 1`` uses a pool of local
    processes (started with "spawn", so that nothing of this process's state
    leaks into them); ``scheduler`` an existing Dask distributed scheduler
    (``tcp://host:8786``; needs the optional extra ``vbicheck[dask]``).
    """
    workers = check_workers(workers)
    items = list(items)
    total = len(items)
    if progress:
        progress(stage, 0, total)
    if scheduler is not None:
        return _run_dask(fn, items, scheduler, progress, stage)
    if workers == 1 or total <= 1:
        out = []
        for k, item in enumerate(items):
            out.append(fn(item))
            if progress:
                progress(stage, k + 1, total)
        return out
    import multiprocessing

    results: list[Any] = [None] * total
    ctx = multiprocessing.get_context("spawn")
    with _single_threaded_children(), ProcessPoolExecutor(
            max_workers=min(workers, total), mp_context=ctx) as pool:
        futures = {pool.submit(fn, item): k for k, item in enumerate(items)}
        for done, fut in enumerate(as_completed(futures), start=1):
            results[futures[fut]] = fut.result()
            if progress:
                progress(stage, done, total)
    return results


#: Thread-count variables of the BLAS libraries numpy and scipy may use.
_BLAS_THREADS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                 "BLIS_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")


@contextmanager
def _single_threaded_children() -> Iterator[None]:
    """One BLAS thread per worker process (unless the user set a count): N processes with
    a multi-threaded BLAS each oversubscribe the cores and run several times slower than
    one process. Spawned children read the environment when they start."""
    saved = {k: os.environ.get(k) for k in _BLAS_THREADS}
    for k, v in saved.items():
        if v is None:
            os.environ[k] = "1"
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)


def _probe(address: str, timeout: float = 5.0) -> None:
    """Fail fast (rather than after Dask's connect timeout) when nothing listens at a
    tcp:// address."""
    import socket

    m = re.match(r"^(?:tcp://)?\[?([^\[\]/]+?)\]?:(\d+)/?$", address.strip())
    if not m or address.strip().startswith(("inproc://", "tls://", "ucx://", "ws://", "wss://")):
        return
    try:
        with socket.create_connection((m.group(1), int(m.group(2))), timeout=timeout):
            pass
    except OSError as exc:
        raise InputError(f"--scheduler {address}: cannot connect to a Dask scheduler "
                         f"({exc.strerror or exc}); check the address or start one with "
                         "`dask scheduler`") from None


def _run_dask(fn: Callable[[T], R], items: list[T], address: str, progress: Progress | None,
              stage: str) -> list[R]:
    try:
        from distributed import Client
        from distributed import as_completed as dask_completed
    except ImportError:
        raise InputError(f"--scheduler {address}: Dask distributed is not installed; install "
                         "the optional extra: pip install 'vbicheck[dask]'") from None
    if not isinstance(address, str) or not address.strip():
        raise InputError(f"--scheduler: {address!r}: give the scheduler address, e.g. "
                         "tcp://10.0.0.5:8786")
    _probe(address)
    try:
        client = Client(address, timeout=20, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        detail = " ".join(str(exc).split())[:160]
        raise InputError(f"--scheduler {address}: cannot connect to a Dask scheduler "
                         f"({detail}); check the address or start one with `dask scheduler`"
                         ) from None
    tag = uuid.uuid4().hex[:12]
    try:
        futures = [client.submit(fn, item, key=f"vbicheck-{stage}-{tag}-{k}", pure=False)
                   for k, item in enumerate(items)]
        for done, _ in enumerate(dask_completed(futures, loop=client.loop), start=1):
            if progress:
                progress(stage, done, len(items))
        return list(client.gather(futures))
    finally:
        client.close()


# ---------------------------------------------------------------------------
# Review
# ---------------------------------------------------------------------------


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
    from .report import write_report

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
    from .workflow import run_case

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
        from .provisions import load_provisions

        load_provisions(dirs)
    if reports_dir is not None:
        rd = Path(reports_dir)
        try:
            rd.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"--reports {reports_dir}: cannot create the folder "
                             f"({exc.strerror})") from None
    opts = ReviewOptions(codes_dirs=dirs, reports_dir=None if reports_dir is None
                         else str(reports_dir), date=date)
    t0 = time.perf_counter()
    outcomes = run_many(_review_task, [(s, opts) for s in subs], workers=workers,
                        scheduler=scheduler, progress=progress, stage="review")
    return ReviewResult(outcomes=tuple(outcomes), workers=workers, scheduler=scheduler,
                        seconds=time.perf_counter() - t0)


# ---------------------------------------------------------------------------
# Sweep
# ---------------------------------------------------------------------------


def parse_values(text: str, option: str, *, unit: str, lower: float = 0.0,
                 upper: float = math.inf, limit: int = MAX_SPEEDS) -> tuple[float, ...]:
    """Values of a grid option: ``A:B:STEP`` (B included when on the grid) or ``v1,v2,...``.

    Every value must be finite and in ``(lower, upper]``; at most ``limit`` values.
    """
    raw = str(text).strip()
    if not raw:
        raise InputError(f"{option}: empty; give A:B:STEP or v1,v2,... [{unit}]")
    if ":" in raw:
        parts = raw.split(":")
        if len(parts) != 3:
            raise InputError(f"{option}: {raw!r}: give A:B:STEP, e.g. 15:35:5 [{unit}]")
        try:
            a, b, step = (float(p) for p in parts)
        except ValueError:
            raise InputError(f"{option}: {raw!r}: A, B and STEP must be numbers, e.g. "
                             f"15:35:5 [{unit}]") from None
        if not all(math.isfinite(x) for x in (a, b, step)):
            raise InputError(f"{option}: {raw!r}: A, B and STEP must be finite numbers")
        if step <= 0:
            raise InputError(f"{option}: {raw!r}: STEP {step:g} must be > 0")
        if b < a:
            raise InputError(f"{option}: {raw!r}: B {b:g} is below A {a:g}; give A <= B")
        count = math.floor((b - a) / step * (1 + 1e-12) + 1e-9) + 1
        if count > limit:
            raise InputError(f"{option}: {raw!r}: {count} values; at most {limit} (use a "
                             "larger STEP)")
        values = tuple(float(np.round(a + k * step, 10)) for k in range(count))
    else:
        try:
            values = tuple(float(p) for p in raw.split(",") if p.strip())
        except ValueError:
            raise InputError(f"{option}: {raw!r}: give numbers separated by commas, e.g. "
                             f"20,30,40 [{unit}]") from None
        if not values:
            raise InputError(f"{option}: {raw!r}: give at least one value [{unit}]")
        if len(values) > limit:
            raise InputError(f"{option}: {len(values)} values; at most {limit}")
        if len(set(values)) != len(values):
            dup = next(v for v in values if values.count(v) > 1)
            raise InputError(f"{option}: {dup:g} is given twice; give each value once")
    for v in values:
        if not (math.isfinite(v) and lower < v <= upper):
            raise InputError(f"{option}: {v:g}: must be > {lower:g} and <= {upper:g} [{unit}]")
    return values


@dataclass(frozen=True, eq=False)
class SweepPoint:
    """One grid point: the case with its span, axle spacing and one speed."""

    case: Case
    span: float
    axle_spacing: float
    speed: float
    n_spans: int = 1


@dataclass(frozen=True, eq=False)
class SweepResult:
    """A parametric study: the tidy table (one row per grid point x surface) and its grid.

    frame columns: speed [m/s], span [m], axle_spacing [m], f1 (bridge
    fundamental) [Hz], frequency_ratio (vehicle body bounce / f1, see
    :func:`body_bounce_frequency`) [-],
    length_ratio (axle spacing / span) [-], surface, roughness_coefficient
    [m^3], daf, daf_moment, dlc_1.. (front first) [-], the maxima of the
    summary table (SI), static_deflection [m], lift_off, error_daf.
    """

    case: Case
    speeds: tuple[float, ...]
    spans: tuple[float, ...]
    axle_spacings: tuple[float, ...]
    frame: pd.DataFrame
    seconds: float = 0.0

    @property
    def base_span(self) -> float:
        s = self.case.bridge.span
        return s if s in self.spans else self.spans[0]

    @property
    def base_axle_spacing(self) -> float:
        s = self.case.vehicle.length
        return s if s in self.axle_spacings else self.axle_spacings[0]

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "vbicheck_version": __version__, "case_sha256": self.case.sha256,
            "title": self.case.title, "speeds": list(self.speeds), "spans": list(self.spans),
            "axle_spacings": list(self.axle_spacings),
            "results": self.frame.to_dict(orient="records"),
        }


def vehicle_with_axle_spacing(case: Case, spacing: float) -> vm.Vehicle:
    """The case's half car with axle spacing ``spacing`` [m] and the pitch inertia scaled
    with ``(spacing / S0)^2`` (paper Section 5.3), which keeps the body mass matrix and so
    the vehicle frequencies unchanged."""
    v = case.vehicle
    if v.model != "half-car":
        raise InputError(f"--axle-spacings: the case's vehicle is a {v.model}; axle spacing "
                         "can be varied for the half-car only")
    p = dict(v.parameters)
    s0 = float(p["axle_spacing"])
    p["pitch_inertia"] = float(p["pitch_inertia"]) * (spacing / s0) ** 2
    p["axle_spacing"] = float(spacing)
    return vm.half_car(**p)


def sweep_grid(case: Case, speeds: Sequence[float], spans: Sequence[float] | None = None,
               axle_spacings: Sequence[float] | None = None,
               span_counts: Sequence[int] | None = None) -> list[SweepPoint]:
    """Validate the grid and build one case per point (checks plausibility and cost).

    A span value scales every span of a continuous bridge together (the longest takes
    the value); ``span_counts`` repeats the longest span that many times."""
    speeds = tuple(float(v) for v in speeds)
    spans = tuple(float(s) for s in spans) if spans else (case.bridge.span,)
    if axle_spacings:
        spacings = tuple(float(s) for s in axle_spacings)
        if case.vehicle.model != "half-car":
            vehicle_with_axle_spacing(case, spacings[0])  # raises the clear error
    else:
        spacings = (case.vehicle.length,)
    for opt, values, upper in (("--speeds", speeds, MAX_SPEED), ("--spans", spans, MAX_SPAN),
                               ("--axle-spacings", spacings if axle_spacings else (1.0,),
                                MAX_AXLE_SPACING)):
        if not values:
            raise InputError(f"{opt}: give at least one value")
        for v in values:
            if not (math.isfinite(v) and 0 < v <= upper):
                raise InputError(f"{opt}: {v:g}: must be > 0 and <= {upper:g}")
    bridges = ({int(k): case.bridge.with_span_count(k) for k in span_counts} if span_counts
               else {case.bridge.n_spans: case.bridge})
    n = len(speeds) * len(spans) * len(spacings) * len(bridges)
    if n > MAX_GRID_POINTS:
        raise InputError(f"sweep: {len(spans)} span(s) x {len(spacings)} axle spacing(s) x "
                         f"{len(speeds)} speed(s) = {n} grid points; at most "
                         f"{MAX_GRID_POINTS} (use a coarser grid)")
    vehicles = {s: (vehicle_with_axle_spacing(case, s) if axle_spacings else case.vehicle)
                for s in spacings}
    no_checks = CheckSpec(codes=(), effect=case.check.effect)
    points: list[SweepPoint] = []
    total_seconds = 0.0
    for count, span in ((k, sp) for k in bridges for sp in spans):
        bridge = bridges[count].with_span(span)
        for s in spacings:
            base = dataclasses.replace(case, bridge=bridge, vehicle=vehicles[s], speeds=speeds,
                                       check=no_checks,
                                       source=f"{case.source} (span {span:g} m, axle spacing "
                                              f"{s:g} m)")
            check_plausible(base)
            for v in speeds:
                pc = dataclasses.replace(base, speeds=(v,))
                est = check_cost(pc)
                total_seconds += est.seconds
                points.append(SweepPoint(case=pc, span=span, axle_spacing=s, speed=v,
                                         n_spans=count))
    if total_seconds > MAX_SWEEP_SECONDS:
        raise InputError(f"sweep: {n} grid points would take about "
                         f"{total_seconds / 3600:.1f} h of computing (at most "
                         f"{MAX_SWEEP_SECONDS / 3600:.0f} h); use a coarser grid")
    return points


def body_bounce_frequency(vehicle: vm.Vehicle) -> float:
    """The vehicle's body-bounce frequency on a rigid road [Hz] (see
    :func:`vbicheck.core.vehicle.bounce_frequency`)."""
    return bounce_frequency_hz(vehicle)


def _sweep_task(point: SweepPoint) -> dict[str, Any]:
    """Records of one grid point (all surfaces); raises nothing expected."""
    from .workflow import run_case

    result = run_case(point.case)
    f1 = result.bridge_frequencies[0]
    frame = result.summary_frame()
    records = []
    for rec in frame.to_dict(orient="records"):
        out = {"speed": point.speed, "span": point.span, "axle_spacing": point.axle_spacing,
               "n_spans": point.n_spans, "f1": f1,
               "frequency_ratio": frequency_ratio(point.case.bridge, point.case.vehicle),
               "length_ratio": point.axle_spacing / point.span}
        out.update({k: v for k, v in rec.items() if k != "speed"})
        out["static_deflection"] = result.statics.deflection
        records.append(out)
    return {"records": records, "vehicle_frequencies": list(result.vehicle_frequencies)}


def _sweep_task_safe(point: SweepPoint) -> dict[str, Any]:
    try:
        return _sweep_task(point)
    except VbiCheckError as exc:
        return {"error": f"{point.case.source}, speed {point.speed:g} m/s: "
                         f"{' '.join(str(exc).split())}"}


def sweep(case: Case, speeds: Sequence[float], spans: Sequence[float] | None = None,
          axle_spacings: Sequence[float] | None = None, *, workers: int = 1,
          scheduler: str | None = None, progress: Progress | None = None,
          span_counts: Sequence[int] | None = None) -> SweepResult:
    """Analyse ``case`` at every grid point (span x axle spacing x speed).

    Spans change the bridge frequency with m and EI kept (paper Section 5.2);
    axle spacings (half car only) keep the vehicle frequencies by scaling the
    pitch inertia with S^2 (Section 5.3). Each point is analysed on its own,
    so a point's values do not depend on the rest of the grid.
    """
    import pandas as pd

    t0 = time.perf_counter()
    points = sweep_grid(case, speeds, spans, axle_spacings, span_counts)
    outs = run_many(_sweep_task_safe, points, workers=workers, scheduler=scheduler,
                    progress=progress, stage="sweep")
    errors = [o["error"] for o in outs if "error" in o]
    if errors:
        raise InputError(errors[0] + (f" (and {len(errors) - 1} more grid points)"
                                      if len(errors) > 1 else ""))
    records = [r for o in outs for r in o["records"]]
    frame = pd.DataFrame.from_records(records)
    frame = frame.sort_values(["n_spans", "span", "axle_spacing", "speed"], kind="mergesort",
                              ignore_index=True)
    sp = tuple(dict.fromkeys(p.span for p in points))
    ax = tuple(dict.fromkeys(p.axle_spacing for p in points))
    return SweepResult(case=case, speeds=tuple(float(v) for v in speeds), spans=sp,
                       axle_spacings=ax, frame=frame, seconds=time.perf_counter() - t0)


def figure_surface(result: SweepResult, surface: str | None = None) -> str:
    """The surface the span and axle-spacing figures show: ``surface``, else "good"
    (the paper's), else the first rough one."""
    labels = list(dict.fromkeys(result.frame["surface"]))
    if surface is not None:
        if surface not in labels:
            raise InputError(f"--figure-surface: {surface!r} is not a surface of the case; "
                             f"use one of {', '.join(labels)}")
        return surface
    if "good" in labels:
        return "good"
    rough = result.frame[result.frame["roughness_coefficient"] > 0]["surface"]
    return str(rough.iloc[0]) if len(rough) else labels[0]


def sweep_figures(result: SweepResult, surface: str | None = None) -> dict[str, Figure]:
    """The paper's Section 5 figures from a sweep, by file stem.

    * ``daf-by-surface``, ``dlc-by-surface``: against speed, one line per surface class
      (Fig. 11/12), at the case's span and axle spacing;
    * ``daf-by-frequency-ratio``, ``dlc-by-frequency-ratio`` (more than one span): one
      line per span, labelled with the vehicle-to-bridge frequency ratio (Fig. 13/14);
    * ``daf-by-axle-spacing``, ``dlc-by-axle-spacing`` (more than one spacing): one line
      per axle spacing (Fig. 15/16).

    DLC is the front axle's (as in the paper).
    """
    from .report.figures import sweep_figure

    f = result.frame
    span0, s0 = result.base_span, result.base_axle_spacing
    surf = figure_surface(result, surface)
    out: dict[str, Figure] = {}
    base = f[(f["span"] == span0) & (f["axle_spacing"] == s0)]
    where = f"L = {span0:g} m" + (f", S = {s0:g} m" if result.case.vehicle.n_axles > 1 else "")
    dlc_label = "DLC, front axle [-]" if result.case.vehicle.n_axles > 1 else "DLC [-]"

    def pair(stem: str, frame, group: str, about: str) -> None:
        """The DAF and the DLC figure of one grouping (the paper draws them in pairs)."""
        for metric, column, ylabel in (("DAF", "daf", "DAF (mid-span deflection) [-]"),
                                       ("DLC", "dlc_1", dlc_label)):
            out[f"{metric.lower()}-by-{stem}"] = sweep_figure(
                frame, "speed", column, group, xlabel="speed [m/s]", ylabel=ylabel,
                title=f"{metric} for different {about}")

    pair("surface", base, "surface", f"surface conditions ({where})")
    if len(result.spans) > 1:
        sub = f[(f["axle_spacing"] == s0) & (f["surface"] == surf)].copy()
        sub["frequency ratio"] = [f"{r:.2f} (L = {L:g} m, f1 = {f1:.2f} Hz)" for r, L, f1 in
                                  zip(sub["frequency_ratio"], sub["span"], sub["f1"], strict=True)]
        sub = sub.sort_values(["frequency_ratio", "speed"], ascending=[False, True],
                              kind="mergesort")
        pair("frequency-ratio", sub, "frequency ratio",
             f"vehicle/bridge frequency ratios ({surf!r} surface)")
    if len(result.axle_spacings) > 1:
        sub = f[(f["span"] == span0) & (f["surface"] == surf)].copy()
        sub["axle spacing"] = [f"S = {s:g} m (S/L = {r:.2f})" for s, r in
                               zip(sub["axle_spacing"], sub["length_ratio"], strict=True)]
        pair("axle-spacing", sub, "axle spacing",
             f"axle spacings, L = {span0:g} m ({surf!r} surface)")
    return out


def write_sweep_figures(result: SweepResult, folder: str | Path, fmt: str = "svg",
                        surface: str | None = None) -> list[Path]:
    """Write :func:`sweep_figures` to ``folder`` as ``<stem>.svg`` or ``.png``."""
    from .report.figures import save_figure

    if fmt not in ("svg", "png"):
        raise InputError(f"--format: {fmt!r}: use svg or png")
    d = Path(folder)
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"--figures {folder}: cannot create the folder ({exc.strerror})"
                         ) from None
    return [save_figure(fig, d / f"{stem}.{fmt}")
            for stem, fig in sweep_figures(result, surface).items()]


__all__ = [
    "GoverningCheck", "Outcome", "ReviewOptions", "ReviewResult", "Submission", "SweepPoint",
    "SweepResult", "body_bounce_frequency", "collect_submissions", "figure_surface", "outcome_of",
    "parse_values", "review", "review_one", "run_many", "safe_stem", "sweep", "sweep_figures",
    "sweep_grid", "vehicle_with_axle_spacing", "write_sweep_figures",
]
