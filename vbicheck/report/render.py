"""Templates to HTML and PDF: a strict Jinja environment and a sandboxed WeasyPrint.

* Jinja: ``StrictUndefined`` (a missing context key is an error, never an
  empty cell) and autoescape everywhere (every string from a case file is
  text, never markup). Templates come only from the packaged ``templates/``.
* WeasyPrint: a :class:`RestrictedFetcher` answers every URL the renderer
  asks for. It serves only what vbicheck registered itself and refuses
  everything else (``file://``, ``http(s)://``, ``data:``...), so a hostile
  case file cannot pull a local file or a network resource into a report.
  The stylesheet and the figures are inlined, so a normal report fetches
  nothing at all.
* Dates: the date printed (and stored in the PDF metadata) is ``--date``, else
  ``SOURCE_DATE_EPOCH``, else today; with a fixed date the PDF is
  byte-reproducible.
* :func:`render_html` never imports WeasyPrint, so HTML output works on a
  machine without Pango; :func:`render_pdf` says what is missing when
  WeasyPrint cannot load.
"""

from __future__ import annotations

import datetime as _dt
import logging
import os
import re
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any

import jinja2
from markupsafe import Markup

from ..errors import InputError, RenderError
from ..resources import templates_dir

REPORT_TEMPLATE = "report.html.j2"
VALIDATION_TEMPLATE = "validation.html.j2"
STYLESHEET = "report.css"
#: URL scheme of the resources vbicheck itself serves to WeasyPrint.
SCHEME = "vbicheck-resource"

_DATE = re.compile(r"^\d{4}-\d{2}-\d{2}$")
#: where the command line keeps a ``SOURCE_DATE_EPOCH`` that is not a whole number (it
#: is taken out of the environment: libraries fail on it), so that a report it would
#: date is refused (:func:`resolve_date`) while nothing else depends on it
INVALID_EPOCH = "VBICHECK_INVALID_SOURCE_DATE_EPOCH"


# ---------------------------------------------------------------------------
# Dates
# ---------------------------------------------------------------------------


def resolve_date(date: str | None = None, environ: Mapping[str, str] | None = None,
                 today: _dt.date | None = None) -> str:
    """The date to print, ``YYYY-MM-DD``: ``date`` if given, else ``SOURCE_DATE_EPOCH``
    (seconds since 1970, UTC) if set, else today."""
    env = os.environ if environ is None else environ
    if date is not None:
        text = str(date).strip()
        try:
            if not _DATE.match(text):
                raise ValueError
            return _dt.date.fromisoformat(text).isoformat()
        except ValueError:
            raise InputError(f"--date: {date!r} is not a date; use YYYY-MM-DD, "
                             "for example 2024-05-31") from None
    epoch = env.get("SOURCE_DATE_EPOCH") or env.get(INVALID_EPOCH)
    if epoch is not None and epoch.strip():
        try:
            seconds = int(epoch.strip())
            return _dt.datetime.fromtimestamp(seconds, tz=_dt.UTC).date().isoformat()
        except (ValueError, OverflowError, OSError):
            raise InputError(f"SOURCE_DATE_EPOCH: {epoch!r} is not a whole number of seconds "
                             "since 1970-01-01 UTC; unset it or use --date YYYY-MM-DD") from None
    return (today or _dt.date.today()).isoformat()


# ---------------------------------------------------------------------------
# Jinja
# ---------------------------------------------------------------------------

_ENV: jinja2.Environment | None = None
#: Set to ``0`` to compile the templates in every process (no bytecode cache).
CACHE_SWITCH = "VBICHECK_TEMPLATE_CACHE"


class _QuietBytecodeCache(jinja2.FileSystemBytecodeCache):
    """Jinja's bytecode cache in its private per-user folder of the temp directory, which
    never fails a report: a cache that cannot be read or written is simply not used."""

    def load_bytecode(self, bucket: Any) -> None:
        try:
            super().load_bytecode(bucket)
        except Exception:  # noqa: BLE001 - a damaged cache file: compile instead
            bucket.reset()

    def dump_bytecode(self, bucket: Any) -> None:
        try:
            super().dump_bytecode(bucket)
        except OSError:
            pass


def _bytecode_cache() -> jinja2.BytecodeCache | None:
    """The compiled report template is kept between processes (compiling it costs about
    0.1 s per ``vbicheck run --report``); Jinja checks the template source before reusing
    it. None when switched off or when no safe private folder can be had."""
    if os.environ.get(CACHE_SWITCH, "1").strip() == "0":
        return None
    try:
        return _QuietBytecodeCache(pattern=f"__vbicheck_{_options_tag()}_%s.cache")
    except (OSError, RuntimeError):
        return None


#: a unit written with a slash, with the number before it: "22.22 m/s", "rad/m"
_SLASHED_UNIT = re.compile(r"(?:\d[\d.]*\s)?[A-Za-z]+(?:/[A-Za-z]+)+")


def units_nowrap(text: Any) -> Markup:
    """``text`` escaped, each unit written with a slash (with its number) kept on one line:
    a line may break after a slash, and a caption broke "22.22 m/" from "s)"."""
    escaped = str(Markup.escape(text))
    return Markup(_SLASHED_UNIT.sub(lambda m: f'<span class="nowrap">{m.group(0)}</span>',
                                    escaped))


#: characters of a case-file key between two break opportunities at most (a part longer
#: than the input tables' key column, 30 characters of its type, would overflow it)
KEY_CHUNK = 24


def key_breaks(key: Any) -> Markup:
    """A case-file key escaped, with a break opportunity (``<wbr>``) after each dot and
    every :data:`KEY_CHUNK` characters of a longer part. ``<wbr>`` adds no character to the
    text copied from the PDF, and lays out at the cost of text (each part as an
    inline-block cost about a tenth of the report's layout)."""
    from ..safeio import console_text

    def chunks(part: str) -> str:
        return "<wbr>".join(str(Markup.escape(part[i:i + KEY_CHUNK]))
                            for i in range(0, max(len(part), 1), KEY_CHUNK))

    return Markup(".<wbr>".join(chunks(p) for p in console_text(str(key)).split(".")))


#: the templates' own filters
FILTERS: dict[str, Callable[[Any], Any]] = {"units_nowrap": units_nowrap,
                                            "key_breaks": key_breaks}


def environment() -> jinja2.Environment:
    """The strict Jinja environment over the packaged templates (cached)."""
    global _ENV
    if _ENV is None:
        _ENV = jinja2.Environment(
            loader=jinja2.FileSystemLoader(str(templates_dir())),
            bytecode_cache=_bytecode_cache(),
            auto_reload=False,
            **_options(),
        )
        _ENV.filters.update(FILTERS)
    return _ENV


def _options() -> dict[str, Any]:
    """The options the templates are compiled with."""
    return {"autoescape": True, "undefined": jinja2.StrictUndefined, "trim_blocks": True,
            "lstrip_blocks": True, "keep_trailing_newline": True, "finalize": _printable}


def _options_tag() -> str:
    """A short fingerprint of :func:`_options` for the bytecode cache's file names: Jinja
    keys its cache by the template's name and source only, so a template compiled with
    other options (before ``finalize`` was added) would otherwise be reused."""
    import hashlib

    text = repr(sorted((k, getattr(v, "__qualname__", v)) for k, v in _options().items()))
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def _printable(value: Any) -> Any:
    """Every text a template prints without escape sequences and control characters (a
    case title's ESC bytes were kept in the HTML; the PDF and the console drop them);
    vbicheck's own markup (the stylesheet, the figures) is passed as it is."""
    if isinstance(value, str) and not isinstance(value, Markup):
        from ..safeio import console_text

        return console_text(value)
    return value


def stylesheet() -> Markup:
    """The report stylesheet, inlined into every document (vbicheck's own file)."""
    return Markup((templates_dir() / STYLESHEET).read_text(encoding="utf-8"))


def render_template(name: str, context: Mapping[str, Any]) -> str:
    """Render one packaged template with ``context`` (plus the stylesheet as ``css``)."""
    try:
        template = environment().get_template(name)
        return template.render(**context, css=stylesheet())
    except jinja2.UndefinedError as exc:  # a bug in vbicheck: keep it loud but one line
        raise RenderError(f"template {name}: {exc.message}") from None
    except jinja2.TemplateNotFound:
        raise RenderError(f"template {name} is missing from {templates_dir()}; "
                          "the installation is incomplete") from None


def render_html(context: Mapping[str, Any]) -> str:
    """The design-check report as one self-contained HTML document."""
    return render_template(REPORT_TEMPLATE, context)


# ---------------------------------------------------------------------------
# WeasyPrint
# ---------------------------------------------------------------------------


class _Refused(ValueError):
    pass


@dataclass
class RestrictedFetcher:
    """URL fetcher that serves only registered resources and refuses everything else.

    ``resources`` maps ``vbicheck-resource:NAME`` URLs to ``(bytes, mime type)``.
    ``requested`` lists every URL WeasyPrint asked for, ``refused`` those it
    did not get (in order), so tests can prove that nothing was fetched.
    """

    resources: dict[str, tuple[bytes | Callable[[], bytes], str]] = field(default_factory=dict)
    requested: list[str] = field(default_factory=list)
    refused: list[str] = field(default_factory=list)
    served: list[str] = field(default_factory=list)
    _fail_on_errors: bool = False  # read by WeasyPrint >= 66

    def register(self, name: str, data: bytes | Callable[[], bytes], mime: str) -> str:
        """Serve ``data`` (bytes, or a function returning them when first asked for) under a
        ``vbicheck-resource:`` URL; returns that URL."""
        url = f"{SCHEME}:{name}"
        self.resources[url] = (data, mime)
        return url

    def __call__(self, url: str, *args: Any, **kwargs: Any) -> Any:
        self.requested.append(url)
        if url in self.resources:
            data, mime = self.resources[url]
            if callable(data):
                data = data()
                self.resources[url] = (data, mime)
            self.served.append(url)
            return _response(url, data, mime)
        self.refused.append(url)
        raise _Refused(f"vbicheck reports load no external resource (refused {url[:80]!r})")

    # WeasyPrint's URLFetcher interface
    def fetch(self, url: str, headers: Any = None) -> Any:
        return self(url)


def _response(url: str, data: bytes, mime: str) -> Any:
    try:
        from weasyprint.urls import URLFetcherResponse
    except ImportError:  # WeasyPrint < 66: a dict
        return {"string": data, "mime_type": mime, "redirected_url": url}
    return URLFetcherResponse(url, data, {"Content-Type": mime})


@contextmanager
def _no_library_search() -> Iterator[None]:
    """While WeasyPrint loads on Linux, answer ``ctypes.util.find_library`` with "not found".

    WeasyPrint tries several names for each system library (``libpango-1.0-0``,
    ``pango-1.0``, ..., ``libpango-1.0.so.0``); cffi answers every name that does
    not load at once with ``ctypes.util.find_library``, which on Linux runs
    ``ldconfig``, ``gcc`` and ``ld`` each time: some 50 subprocesses, a third of a
    second and more for nothing, since the list always ends with the library's
    soname, which the dynamic loader finds itself. Only in a single-threaded
    process (the function is global); :func:`_load_weasyprint` retries with the
    real search when the libraries cannot be loaded this way.
    """
    import sys
    import threading

    if not sys.platform.startswith("linux") or threading.active_count() != 1:
        yield
        return
    import ctypes.util

    real = ctypes.util.find_library
    ctypes.util.find_library = _not_found
    try:
        yield
    finally:
        ctypes.util.find_library = real


def _not_found(name: str) -> None:
    return None


def _load_weasyprint() -> Any:
    import sys

    if "weasyprint" not in sys.modules:
        try:
            with _no_library_search():
                import weasyprint
            return weasyprint
        except (ImportError, OSError):  # retried below with the real library search
            pass
    try:
        import weasyprint
    except ImportError as exc:
        raise RenderError(_missing("WeasyPrint is not installed", exc)) from None
    except OSError as exc:  # cannot load libpango / libgobject
        raise RenderError(_missing("WeasyPrint cannot load its system libraries "
                                   "(Pango, HarfBuzz, fontconfig)", exc)) from None
    return weasyprint


def _missing(what: str, exc: BaseException) -> str:
    detail = " ".join(str(exc).split())
    if len(detail) > 160:
        detail = detail[:157] + "..."
    return (f"PDF output needs WeasyPrint with Pango: {what} ({detail}); install them "
            "(pip install weasyprint; apt-get install libpango-1.0-0 libpangoft2-1.0-0) "
            "or write HTML with --html")


class _Collect(logging.Handler):
    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.messages: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.messages.append(record.getMessage())


@dataclass(frozen=True)
class PdfResult:
    """What a PDF rendering did: the bytes, the page count, the URLs refused, warnings."""

    data: bytes
    pages: int
    refused: tuple[str, ...]
    warnings: tuple[str, ...]


@contextmanager
def _source_date(date: str | None) -> Iterator[None]:
    """``SOURCE_DATE_EPOCH`` = midnight UTC of ``date`` while the PDF is written.

    fontTools stamps the fonts it subsets with the current time unless
    ``SOURCE_DATE_EPOCH`` is set; pinning it to the report date is what makes
    the PDF byte-identical for a fixed date (however the date was given).
    """
    if date is None:
        yield
        return
    day = _dt.date.fromisoformat(date)
    epoch = int(_dt.datetime(day.year, day.month, day.day, tzinfo=_dt.UTC).timestamp())
    old = os.environ.get("SOURCE_DATE_EPOCH")
    os.environ["SOURCE_DATE_EPOCH"] = str(epoch)
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("SOURCE_DATE_EPOCH", None)
        else:
            os.environ["SOURCE_DATE_EPOCH"] = old


def render_pdf(html: str, *, fetcher: RestrictedFetcher | None = None,
               date: str | None = None) -> PdfResult:
    """Render self-contained report HTML to PDF bytes with the restricted fetcher.

    ``date`` (``YYYY-MM-DD``) pins every timestamp inside the PDF (see
    :func:`_source_date`). WeasyPrint's own warnings (a refused resource, an
    unsupported CSS property) are collected instead of printed.
    """
    weasyprint = _load_weasyprint()
    fetcher = fetcher if fetcher is not None else RestrictedFetcher()
    logger = logging.getLogger("weasyprint")
    handler = _Collect()
    old_propagate = logger.propagate
    logger.addHandler(handler)
    logger.propagate = False
    try:
        with _source_date(date):
            document = weasyprint.HTML(string=html, base_url=f"{SCHEME}:report.html",
                                       url_fetcher=fetcher).render()
            data = document.write_pdf()
    except RenderError:
        raise
    except Exception as exc:  # WeasyPrint failed on our own document: report it in one line
        raise RenderError(f"PDF rendering failed: {type(exc).__name__}: "
                          f"{' '.join(str(exc).split())[:200]}") from None
    finally:
        logger.removeHandler(handler)
        logger.propagate = old_propagate
    # a figure of our own not served, or served and not drawn (WeasyPrint only warns when it
    # cannot parse an image): never a PDF without it
    missing = [u for u in fetcher.resources if u not in fetcher.served
               or any(u in m for m in handler.messages)]
    if missing:
        detail = next((m for m in handler.messages if missing[0] in m), "")
        raise RenderError(f"PDF rendering failed: {missing[0].removeprefix(SCHEME + ':')} "
                          f"was not drawn{': ' + detail[:160] if detail else ''}")
    return PdfResult(data=data, pages=len(document.pages), refused=tuple(fetcher.refused),
                     warnings=tuple(handler.messages))


def _encoded(svg: Callable[[str], str], key: str) -> bytes:
    return svg(key).encode("utf-8")


def pdf_html(context: Mapping[str, Any], svg: Callable[[str], str] | None = None
             ) -> tuple[str, RestrictedFetcher]:
    """The report HTML for WeasyPrint and the fetcher that serves its figures.

    In the PDF the figures are ``<img>`` elements whose SVG the fetcher serves
    from memory (``vbicheck-resource:figure-N.svg``): WeasyPrint draws an SVG
    image several times faster than the same SVG inlined into the HTML tree.
    ``svg(key)``, when given, supplies a figure's SVG only when WeasyPrint asks
    for it (so the figures can still be drawing meanwhile); else the context's
    own SVG is served. Nothing else is served.
    """
    fetcher = RestrictedFetcher()
    figures = []
    for fig in context.get("figures", []):
        data: bytes | Callable[[], bytes]
        if svg is None:
            data = str(fig["svg"]).encode("utf-8")
        else:
            data = partial(_encoded, svg, fig["key"])
        url = fetcher.register(f"figure-{fig['number']}.svg", data, "image/svg+xml")
        figures.append({**fig, "src": url})
    return render_template(REPORT_TEMPLATE, {**context, "figures": figures}), fetcher


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write a report file; one-line error when the folder is missing or not writable."""
    p = Path(path)
    try:
        p.write_bytes(data)
    except FileNotFoundError:
        raise RenderError(f"{p}: the folder {p.parent} does not exist") from None
    except IsADirectoryError:
        raise RenderError(f"{p}: is a folder; give a file name") from None
    except OSError as exc:
        raise RenderError(f"{p}: cannot be written ({exc.strerror})") from None
    return p
