"""Review of many submissions: one verdict per case file, one bad submission never
stops the others (:func:`review`)."""

from __future__ import annotations

import dataclasses
import glob
import os
import stat
import time
import traceback
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from ..case import parse_case
from ..errors import CaseFileError, RenderError, VbiCheckError
from ..safeio import (
    UnreadableFileError,
    check_writable_folder,
    display_path,
    read_capped,
    shown_name,
    staged,
    write_atomic,
)
from ..verdicts import CheckVerdict, Verdict
from .outcome import ERROR, GoverningCheck, Outcome, ReviewResult
from .runner import Progress, check_workers, run_many
from .submissions import Submission, collect_submissions, read_submission, safe_stem

if TYPE_CHECKING:  # pragma: no cover
    from ..compare import Check
    from ..results import CaseResult

#: check verdicts that are a valid comparison with an allowance
_COMPARED = (CheckVerdict.COVERED, CheckVerdict.EXCEEDED)  # = compare.COMPARED


@dataclass(frozen=True)
class ReviewOptions:
    """What every submission of a review shares."""

    codes_dirs: tuple[str, ...] = ()
    reports_dir: str | None = None
    date: str | None = None
    #: the reports folder's record (report stem, submission name) as the review began
    owners: tuple[tuple[str, str], ...] = ()


def _governing(checks: Sequence[Check]) -> Check | None:
    rated = [c for c in checks if c.allowance is not None and c.margin is not None
             and c.verdict in _COMPARED]
    return min(rated, key=lambda c: c.margin) if rated else None


def incomplete_reasons(result: CaseResult) -> list[str]:
    """Why a result has no valid comparison for some requested provision, one phrase per
    provision (:func:`vbicheck.compare.incomplete_reasons`, the rule of the verdict)."""
    from ..compare import incomplete_reasons as reasons

    return reasons(result.checks, tuple(result.case.check.codes),
                   kmh=result.case.speeds_in_kmh)


def outcome_of(sub: Submission, result: CaseResult) -> Outcome:
    """The outcome of a computed submission.

    Its status is the result's overall verdict (:class:`vbicheck.verdicts.Verdict`),
    and never "pass" without a valid comparison: a result that says "pass" while no
    check compared a DAF with an allowance is "incomplete".
    """
    checks = result.checks
    gov = _governing(checks)
    exceeded = tuple(GoverningCheck.from_check(c) for c in checks
                     if c.verdict == CheckVerdict.EXCEEDED)
    # every effect checked (every effect when nothing was): a support's shear may exceed the
    # mid-span DAFs (the governing DAF was above "the largest", a tester's finding)
    checked = {c.effect for c in checks}
    dafs = [max((e.daf for name, e in r.effects.items() if not checked or name in checked),
                default=r.daf) for r in result.rows]
    # a row with lift-off is outside the model's validity: never the governing DAF
    valid = [d for d, r in zip(dafs, result.rows, strict=True) if not r.lift_off]
    governing = GoverningCheck.from_check(gov) if gov is not None else None
    status = str(result.verdict)
    if status == Verdict.PASS and (gov is None or incomplete_reasons(result)):
        status = Verdict.INCOMPLETE  # no PASS without a valid comparison
    if status == Verdict.FAIL:
        worst = exceeded[0] if governing is None or governing.verdict != "exceeded" else governing
        message = worst.describe() if exceeded else "failed"
        if len(exceeded) > 1:
            message += f"; {len(exceeded)} of {len(checks)} checks exceeded"
    reasons: list[str] = []
    if status == Verdict.INCOMPLETE:
        reasons = incomplete_reasons(result) or ["no valid comparison with an allowance"]
        message = "incomplete: " + "; ".join(reasons)
    elif status != Verdict.FAIL:
        message = ""
    return Outcome(submission=sub, status=status, message=message, title=result.case.title,
                   case_sha256=result.case.sha256, governing=governing,
                   max_daf=float(max(dafs)) if dafs else None,
                   max_valid_daf=float(max(valid)) if valid else None, n_checks=len(checks),
                   exceeded=exceeded, reasons=tuple(reasons), warnings=tuple(result.warnings))


#: prefix of the warning an outcome carries when a report could not be written
REPORT_NOT_WRITTEN = "report not written"


def _write_reports(result: CaseResult, sub: Submission, opts: ReviewOptions
                   ) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Write the HTML (and PDF) report, each through a temporary file and a rename."""
    from ..report import write_report

    html, pdf = _report_paths(Path(opts.reports_dir or "."), sub)
    try:
        with staged(html, "report") as tmp_html, staged(pdf, "report") as tmp_pdf:
            write_report(result, pdf=tmp_pdf, html=tmp_html, date=opts.date)
        return (str(html), str(pdf)), ()
    except RenderError as exc:
        note = f"PDF report not written: {' '.join(str(exc).split())}"
    with staged(html, "report") as tmp_html:
        write_report(result, html=tmp_html, date=opts.date)
    return (str(html),), (note,)


def _report_paths(folder: Path, sub: Submission | str) -> tuple[Path, Path]:
    """The HTML and PDF report files of ``sub`` (or of a report stem) in ``folder``."""
    stem = sub if isinstance(sub, str) else sub.report_stem
    return folder / f"{stem}.html", folder / f"{stem}.pdf"


def _unlink_report(path: Path) -> str:
    """Remove a report file (or a symlink in its place; a folder of that name is left, and
    writing the report then fails): "" when done or absent, else why it was not."""
    try:
        if not stat.S_ISDIR(path.lstat().st_mode):
            path.unlink()
    except FileNotFoundError:
        pass
    except OSError as exc:
        return exc.strerror or str(exc)
    return ""


def _remove_earlier_reports(sub: Submission, opts: ReviewOptions) -> tuple[str, ...]:
    """Remove the reports an earlier review wrote under this submission's names: one that
    is not written again (the case is now invalid, or its PDF fails) must not stand in the
    folder as this review's. A report the folder's record gives to another submission that
    still exists (of another review into the same folder) is not this one's to remove.
    Returns the warnings of files that could not be removed (as reports not written:
    ``review`` then exits 2)."""
    owner = dict(opts.owners).get(sub.report_stem)
    if owner is not None and owner != _key(sub) and os.path.lexists(owner):
        return ()
    notes = []
    for path in _report_paths(Path(opts.reports_dir or "."), sub):
        why = _unlink_report(path)
        if why:
            notes.append(f"{REPORT_NOT_WRITTEN}: {display_path(path)}: the earlier report "
                         f"could not be removed ({why})")
    return tuple(notes)


#: the reports folder's record of whose reports it holds (report stem -> the submission's
#: absolute path, :func:`_key`)
MANIFEST = ".vbicheck-reports.json"
#: the largest record read [bytes] (a stem and a name per report)
MAX_MANIFEST_BYTES = 4 * 1024 * 1024


def _key(sub: Submission) -> str:
    """A submission as the reports record names it: its absolute path (the same however
    the path was typed and from whatever folder; a symlink is its own entry)."""
    return os.path.abspath(sub.path)


def _manifest(folder: Path) -> dict[str, str]:
    """The stems an earlier review wrote into ``folder`` and their submissions' paths
    ({} when there is no record, or one that is not a small regular file of JSON)."""
    import json

    try:
        data = json.loads(read_capped(folder / MANIFEST, MAX_MANIFEST_BYTES,
                                      "reports record").decode("utf-8"))
    except (UnreadableFileError, OSError, ValueError):
        return {}
    reports = data.get("reports") if isinstance(data, dict) else None
    return {k: v for k, v in reports.items() if isinstance(k, str) and isinstance(v, str)
            and k == safe_stem(k)} if isinstance(reports, dict) else {}  # no path in it


def _remove_renamed_reports(folder: Path, subs: Sequence[Submission],
                            record: dict[str, str]) -> None:
    """Remove the reports an earlier review wrote for these submissions under another
    name (a report name takes ``-2`` when another submission's name makes the same one, so
    it changes when that one comes or goes): a report of an earlier review never stands
    for a submission reviewed now (its own names are removed by each worker)."""
    stems = {_key(s): s.report_stem for s in subs}
    for stem, key in record.items():
        if stems.get(key, stem) != stem:
            for path in _report_paths(folder, stem):
                _unlink_report(path)


def _record_reports(folder: Path, subs: Sequence[Submission], outcomes: Sequence[Outcome],
                    record: dict[str, str]) -> None:
    """Record whose reports ``folder`` holds: this review's, and those of an earlier
    review's submissions that are not in this one (still there, named in the note)."""
    import json

    reviewed = {_key(s) for s in subs}
    kept = {stem: key for stem, key in record.items() if key not in reviewed
            and any(p.exists() for p in _report_paths(folder, stem))}
    kept.update({o.submission.report_stem: _key(o.submission) for o in outcomes
                 if o.reports})
    try:
        if not stat.S_ISREG((folder / MANIFEST).lstat().st_mode):
            return  # not written into a FIFO, a device or through a symlink: no record
    except FileNotFoundError:
        pass
    except OSError:  # pragma: no cover - the folder was checked writable before
        return
    try:
        write_atomic(folder / MANIFEST, json.dumps({"reports": dict(sorted(kept.items()))},
                                                   indent=1) + "\n", "reports folder")
    except VbiCheckError:  # the record only helps the next review; the reports are written
        pass


def _others_in(folder: Path, subs: Sequence[Submission], known: dict[str, str]
               ) -> tuple[str, ...]:
    """A note naming the report-like files (``*.html``, ``*.pdf``) in ``folder`` that are
    no submission's of this review (left by an earlier review of other submissions?)."""
    ours = {p.name for s in subs for p in _report_paths(folder, s)}
    try:
        others = sorted(e.name for e in os.scandir(folder)
                        if e.name.endswith((".html", ".pdf")) and e.name not in ours
                        and not e.name.startswith("."))
    except OSError:  # pragma: no cover - the folder was checked writable before
        return ()
    if not others:
        return ()
    # (names from the folder and the record: shown escaped, one console line)
    shown = [shown_name(f"{n} ({known[n.rsplit('.', 1)[0]]})" if n.rsplit(".", 1)[0] in known
                        else n) for n in others[:5]]
    more = f" and {len(others) - 5} more" if len(others) > 5 else ""
    return (f"{display_path(folder)} also holds {len(others)} report file(s) this review "
            f"did not write (of an earlier review?): {', '.join(shown)}{more}",)


def _error(sub: Submission, exc: VbiCheckError) -> Outcome:
    text = " ".join(str(exc).split())
    if not isinstance(exc, CaseFileError):
        text = f"{sub.name}: {text}"
    return Outcome(submission=sub, status=ERROR, message=text, error_type=type(exc).__name__)


def review_one(sub: Submission, opts: ReviewOptions = ReviewOptions()) -> Outcome:
    """Review one submission. Never raises: every problem becomes an "error" outcome
    (an unexpected exception, a bug, keeps its traceback in the outcome)."""
    from ..workflow import run_case

    t0 = time.perf_counter()
    stale = () if opts.reports_dir is None else _remove_earlier_reports(sub, opts)
    try:
        raw = read_submission(sub)
        case = parse_case(raw, sub.name, codes_dirs=opts.codes_dirs)
        result = run_case(case, codes_dirs=opts.codes_dirs)
        out = outcome_of(sub, result)
        if opts.reports_dir is not None:
            try:
                paths, notes = _write_reports(result, sub, opts)
            except VbiCheckError as exc:
                paths, notes = (), (f"{REPORT_NOT_WRITTEN}: {' '.join(str(exc).split())}",)
            out = dataclasses.replace(out, reports=paths, warnings=out.warnings + notes)
    except VbiCheckError as exc:
        out = _error(sub, exc)
    except Exception as exc:  # a bug: keep going with the others, keep the traceback
        out = Outcome(submission=sub, status=ERROR,
                      message=f"{sub.name}: internal error ({type(exc).__name__}: "
                              f"{' '.join(str(exc).split())[:200]}); please report it",
                      error_type=type(exc).__name__, traceback=traceback.format_exc())
    return dataclasses.replace(out, seconds=time.perf_counter() - t0,
                               warnings=out.warnings + stale)


def _review_task(task: tuple[Submission, ReviewOptions]) -> Outcome:
    return review_one(*task)


def _lost(task: tuple[Submission, ReviewOptions], reason: str) -> Outcome:
    """The outcome of a submission whose worker process died (twice) while reviewing it."""
    sub = task[0]
    return Outcome(submission=sub, status=ERROR, error_type="WorkerLost",
                   message=f"{sub.name}: not reviewed: {reason} while it was being analysed "
                           "(too large for the memory available?)")


def _remove_partial_reports(folder: Path, subs: Sequence[Submission]) -> None:
    """Remove the temporary files of reports a stopped worker was writing into ``folder``
    (``safeio.staged``'s ``.<name>.<random>.part``), for the submissions ``subs``."""
    for s in subs:
        for ext in ("html", "pdf"):
            for tmp in folder.glob(f".{glob.escape(f'{s.report_stem}.{ext}'[:40])}.*.part"):
                try:
                    tmp.unlink()
                except OSError:  # pragma: no cover - nothing more can be done
                    pass


def review(paths: Iterable[str | Path | Submission], *, codes_dirs: Iterable[str | Path] = (),
           reports_dir: str | Path | None = None, date: str | None = None, workers: int = 1,
           scheduler: str | None = None, progress: Progress | None = None,
           follow_symlinks: bool = False) -> ReviewResult:
    """Review every submission under ``paths`` and return the outcomes in order.

    ``paths``: case files and folders (see :func:`collect_submissions`), or the
    :class:`Submission` objects it returned. ``reports_dir``: write an HTML (and,
    when WeasyPrint works, a PDF) report per reviewed submission there, named from
    the submission. ``workers``: local processes; ``scheduler``: a Dask distributed
    scheduler address. A submission whose worker process is killed (as by the
    out-of-memory killer) is retried once in a fresh worker, then becomes an error
    entry; the others complete.
    """
    check_workers(workers)
    given = list(paths)
    if given and all(isinstance(p, Submission) for p in given):
        subs = list(given)
    else:
        subs = collect_submissions(given, follow_symlinks=follow_symlinks)  # type: ignore[arg-type]
    dirs = tuple(str(d) for d in codes_dirs)
    if dirs:  # a broken --codes-dir is a usage error, not every submission's
        from ..provisions import load_provisions

        load_provisions(dirs)
    if reports_dir is not None:
        check_writable_folder(reports_dir, "reports folder")
    if date is not None or reports_dir is not None:
        # a bad --date or SOURCE_DATE_EPOCH fails before anything is computed, and every
        # report carries the same date
        from ..report.render import resolve_date

        date = resolve_date(date)
    record = {} if reports_dir is None else _manifest(Path(reports_dir))
    opts = ReviewOptions(codes_dirs=dirs, reports_dir=None if reports_dir is None
                         else str(reports_dir), date=date, owners=tuple(record.items()))
    t0 = time.perf_counter()
    if reports_dir is not None:
        _remove_renamed_reports(Path(reports_dir), subs, record)
    try:
        outcomes = run_many(_review_task, [(s, opts) for s in subs], workers=workers,
                            scheduler=scheduler, progress=progress, stage="review",
                            on_lost=_lost)
    except BaseException:  # interrupted, terminated: no half-written report is left behind
        if reports_dir is not None:
            _remove_partial_reports(Path(reports_dir), subs)
        raise
    notes: tuple[str, ...] = ()
    if reports_dir is not None:
        notes = _others_in(Path(reports_dir), subs, record)
        _record_reports(Path(reports_dir), subs, outcomes, record)
    return ReviewResult(outcomes=tuple(outcomes), workers=workers, scheduler=scheduler,
                        seconds=time.perf_counter() - t0, notes=notes)


__all__ = ["REPORT_NOT_WRITTEN", "ReviewOptions", "incomplete_reasons", "outcome_of", "review",
           "review_one"]
