"""The design-check report (HTML and PDF) of one case result.

``write_report(result, pdf=..., html=..., date=...)`` is what ``vbicheck run
--report/--html`` calls. The pipeline, each step in its own module:

1. :mod:`.figures` draws the figures from the stored histories (inline SVG);
2. :mod:`.context` turns the result into a plain, rounded, labelled dict (pure);
3. :mod:`.render` fills the strict, autoescaped templates and, for the PDF,
   runs WeasyPrint with a fetcher that refuses every external resource.

Nothing here recomputes the analysis.
"""

from __future__ import annotations

import gc
import platform
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, replace
from importlib import metadata
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from ..results import CaseResult
    from .records import ProvisionCurve, ProvisionInfo

__all__ = ["ReportFiles", "build_report_context", "library_versions", "write_report",
           "write_validation_report"]

#: Libraries whose versions the audit trail lists (in this order).
LIBRARIES = ("numpy", "scipy", "pandas", "pydantic", "msgspec", "typer", "jinja2",
             "matplotlib", "weasyprint", "pydyf")

#: Frequency axis of the code-allowance figure. [Hz]
ALLOWANCE_MIN_HZ = 0.5
ALLOWANCE_MAX_HZ = 20.0
ALLOWANCE_POINTS = 391


@dataclass(frozen=True)
class ReportFiles:
    """What :func:`write_report` wrote: paths, PDF page count, refused URLs, renderer warnings."""

    pdf: Path | None
    html: Path | None
    pages: int | None
    refused: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()


def library_versions() -> dict[str, str]:
    """Versions of Python and the libraries in play: a loaded module's own ``__version__``
    (free), else the package metadata (no import; scanning it costs tens of ms)."""
    out = {"python": platform.python_version()}
    for name in LIBRARIES:
        version = getattr(sys.modules.get(name), "__version__", None)
        if isinstance(version, str) and version:
            out[name] = version
            continue
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def _provisions(result: CaseResult) -> tuple[list[ProvisionInfo], list[ProvisionCurve]]:
    """Metadata and allowance curves of the case's provisions (from :mod:`vbicheck.provisions`).

    Provisions come from the shipped ``codes/`` and the result's ``--codes-dir``
    folders; one that cannot be loaded is listed with the id alone and drawn
    without a curve.
    """
    from ..errors import VbiCheckError
    from .records import ProvisionCurve, ProvisionInfo

    ids = list(result.case.check.codes)
    try:
        from .. import provisions as pv
    except ImportError:
        return [ProvisionInfo(id=i) for i in ids], []
    f1 = result.bridge_frequencies[0]
    top = max(ALLOWANCE_MAX_HZ, float(np.ceil(1.25 * f1)))
    freqs = np.linspace(ALLOWANCE_MIN_HZ, top, ALLOWANCE_POINTS)
    infos: list[ProvisionInfo] = []
    curves: list[ProvisionCurve] = []
    for pid in ids:
        try:
            prov = pv.get_provision(pid, result.codes_dirs)
        except (VbiCheckError, LookupError):
            infos.append(ProvisionInfo(id=pid))
            continue
        infos.append(_provision_info(pid, prov, result.codes_dirs))
        try:
            values = np.asarray(pv.allowance_curve(prov, freqs, span=result.case.bridge.span,
                                                   n_axles=result.case.vehicle.n_axles),
                                dtype=float)
        except (VbiCheckError, ValueError, TypeError):
            continue
        if values.shape == freqs.shape and np.isfinite(values).any():
            curves.append(ProvisionCurve(pid, infos[-1].name, freqs, values))
    names = [c.label for c in curves]  # a name used twice (two load models of one edition)
    curves = [replace(c, label=f"{c.label} ({c.code})") if names.count(c.label) > 1 else c
              for c in curves]
    return infos, curves


def _provision_info(pid: str, prov: Any, codes_dirs: Sequence[Path] = ()) -> ProvisionInfo:
    """Audit-trail metadata of a :class:`vbicheck.provisions.Provision` (read with getattr:
    fields a provision file does not state are left empty)."""
    from .records import ProvisionInfo

    source = getattr(prov, "source", None)
    transcribed = getattr(source, "transcribed_from", "") if source is not None else ""
    applies = getattr(prov, "applies_to", None)
    effects = tuple(str(getattr(e, "value", e)) for e in (getattr(prov, "effects", None) or ()))
    load_model = getattr(prov, "load_model", None) or getattr(applies, "load_model", "") or ""
    return ProvisionInfo(
        id=pid, code=getattr(prov, "code", ""), edition=getattr(prov, "edition", ""),
        clause=getattr(prov, "clause", ""), status=getattr(prov, "status", ""),
        source=transcribed, citation=getattr(prov, "citation", ""),
        table=getattr(prov, "table", "") or "", effects=effects,
        scope=str(getattr(prov, "scope", "") or ""), load_model=str(load_model),
        load_effect=str(getattr(applies, "load_effect", "") or ""),
        superseded_by=_superseded_name(getattr(prov, "superseded_by", None), codes_dirs),
        checked_in_code_text=bool(getattr(source, "checked_in_code_text", False)))


def _superseded_name(superseded: Any, codes_dirs: Sequence[Path]) -> str:
    """The name of the edition that replaced a provision: the id's code and edition when it
    is a known provision (``AS 5100.2 (2017), as5100.2-2017``), else the text as given."""
    if not superseded:
        return ""
    text = str(superseded)
    try:
        from .. import provisions as pv
        from ..errors import VbiCheckError

        try:
            newer = pv.get_provision(text, codes_dirs)
        except (VbiCheckError, LookupError):
            return text
    except ImportError:  # pragma: no cover
        return text
    from .records import ProvisionInfo

    code, edition = getattr(newer, "code", ""), getattr(newer, "edition", "")
    return f"{ProvisionInfo(id=text, code=code, edition=edition).name} ({text})" if code else text


def build_report_context(result: CaseResult, *, date: str | None = None,
                         figures: Sequence[tuple[str, str]] | None = None) -> dict[str, Any]:
    """The full template context of ``result`` (what :func:`write_report` renders).

    ``figures``: (key, SVG) pairs already drawn; default: draw them here.
    """
    from .render import resolve_date

    day = resolve_date(date)
    infos, curves = _provisions(result)
    if figures is None:
        from .figures import report_figures

        figures = [(f.key, f.svg) for f in report_figures(result, curves)]
    return _context(result, day, infos, figures)


def report_properties(result: CaseResult) -> dict[str, Any]:
    """The derived properties the report prints, from the result itself: bridge frequencies
    [Hz] and damping [-] of the modes used, vehicle frequencies [Hz], mode shapes and
    degrees of freedom, axle offsets [m], frequency ratio [-]. The same values as
    :func:`vbicheck.properties.case_properties`, without recomputing the static references
    the result already holds."""
    from ..core import bridge as bm
    from ..properties import vehicle_modes

    c = result.case
    return {
        "bridge": {"frequencies_hz": list(result.bridge_frequencies),
                   "damping_ratios": bm.damping_ratios(c.bridge,
                                                       result.resolution.modes).tolist()},
        "vehicle": vehicle_modes(c.vehicle),
        "frequency_ratio": result.frequency_ratio,
    }


def _context(result: CaseResult, day: str, infos: list[ProvisionInfo],
             figures: Sequence[tuple[str, str]]) -> dict[str, Any]:
    from .context import FigureInput, ReportEnvironment, build_context

    env = ReportEnvironment(date=day, versions=library_versions())
    return build_context(result, report_properties(result), environment=env,
                         provisions=infos, figures=[FigureInput(k, svg) for k, svg in figures])


@contextmanager
def _no_cyclic_gc() -> Iterator[None]:
    """Pause Python's cyclic garbage collector while a report renders.

    Laying out a PDF allocates hundreds of thousands of short-lived objects,
    which trigger repeated full collections over the whole heap (numpy,
    WeasyPrint, the result); reference counting frees them anyway. Pausing the
    collector makes the report about a sixth faster; it is restored after.
    """
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def write_report(result: CaseResult, *, pdf: str | Path | None = None,
                 html: str | Path | None = None, date: str | None = None) -> ReportFiles:
    """Write the design-check report of ``result`` as PDF and/or HTML.

    ``date`` (``YYYY-MM-DD``) is printed and stored in the PDF metadata;
    default ``SOURCE_DATE_EPOCH``, else today. With a fixed date the same
    result gives a byte-identical PDF. HTML output does not need WeasyPrint;
    the PDF raises :class:`~vbicheck.errors.RenderError` (one line) when
    WeasyPrint or Pango is missing.

    The figures are drawn in a forked child process while the PDF is laid
    out (:mod:`.parallel`), where that is safe; the bytes are the same. The
    cyclic garbage collector is paused meanwhile (:func:`_no_cyclic_gc`).
    """
    with _no_cyclic_gc():
        return _write_report(result, pdf=pdf, html=html, date=date)


def _write_report(result: CaseResult, *, pdf: str | Path | None = None,
                  html: str | Path | None = None, date: str | None = None) -> ReportFiles:
    """:func:`write_report` with the collector paused."""
    from .context import figure_keys
    from .parallel import FigureJob
    from .render import pdf_html, render_html, render_pdf, resolve_date, write_bytes

    if pdf is None and html is None:
        return ReportFiles(pdf=None, html=None, pages=None)
    day = resolve_date(date)
    if pdf is not None:  # figures drawn in a child while WeasyPrint loads and lays out
        from .render import _load_weasyprint

        infos, curves = _provisions(result)
        job = FigureJob(result, curves)
        try:
            _load_weasyprint()
            keys = figure_keys(result, has_curves=bool(curves))
            outline = _context(result, day, infos, [(k, "") for k in keys])
            text, fetcher = pdf_html(outline, svg=job.svg)
            out = render_pdf(text, fetcher=fetcher, date=day)
        finally:
            job.close()
        pdf_path = write_bytes(pdf, out.data)
        figures = job.figures()
    else:
        infos, curves = _provisions(result)
        figures = FigureJob(result, curves, fork=False).figures()
        pdf_path, out = None, None
    html_path = None
    if html is not None:
        context = _context(result, day, infos, figures)
        html_path = write_bytes(html, render_html(context).encode("utf-8"))
    if out is None:
        return ReportFiles(pdf=None, html=html_path, pages=None)
    return ReportFiles(pdf=pdf_path, html=html_path, pages=out.pages, refused=out.refused,
                       warnings=out.warnings)


def write_validation_report(items: Any, *, pdf: str | Path | None = None,
                            html: str | Path | None = None, date: str | None = None,
                            quick: bool = False) -> ReportFiles:
    """Write the validation report (``vbicheck validate --report/--html``) of
    :func:`vbicheck.validation.run_validation` items; same rules as :func:`write_report`."""
    with _no_cyclic_gc():
        return _write_validation_report(items, pdf=pdf, html=html, date=date, quick=quick)


def _write_validation_report(items: Any, *, pdf: str | Path | None, html: str | Path | None,
                             date: str | None, quick: bool) -> ReportFiles:
    from .context import ReportEnvironment, build_validation_context
    from .render import (
        VALIDATION_TEMPLATE,
        RestrictedFetcher,
        render_pdf,
        render_template,
        resolve_date,
        write_bytes,
    )

    if pdf is None and html is None:
        return ReportFiles(pdf=None, html=None, pages=None)
    if pdf is not None:
        from .render import _load_weasyprint

        _load_weasyprint()
    env = ReportEnvironment(date=resolve_date(date), versions=library_versions())
    context = build_validation_context(list(items), environment=env, quick=quick)
    text = render_template(VALIDATION_TEMPLATE, context)
    html_path = write_bytes(html, text.encode("utf-8")) if html is not None else None
    if pdf is None:
        return ReportFiles(pdf=None, html=html_path, pages=None)
    out = render_pdf(text, fetcher=RestrictedFetcher(), date=context["date"])
    return ReportFiles(pdf=write_bytes(pdf, out.data), html=html_path, pages=out.pages,
                       refused=out.refused, warnings=out.warnings)
