"""Every figure vbicheck draws: the only module of the project that uses matplotlib.

Figures are built on :class:`matplotlib.figure.Figure` objects directly (no
``pyplot``, no global figure manager) and rendered with the Agg/SVG canvases,
so that importing this module never changes the caller's backend. Output is
byte-reproducible: a fixed style (independent of the user's ``matplotlibrc``),
a fixed ``svg.hashsalt`` and no date in the SVG metadata.

Two kinds of users:

* :func:`sweep_figure` and :func:`save_figure` draw the paper's Fig. 11-style
  plots (one line per group against a swept parameter) from a tidy
  :class:`pandas.DataFrame` (``vbicheck sweep`` and the report);
* :func:`report_figures` draws the figures of the design-check report as
  inline SVG strings from a :class:`~vbicheck.results.CaseResult`. It plots the
  stored histories and never recomputes the analysis.
"""

from __future__ import annotations

import io
import re
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from ..errors import InputError, RenderError

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from ..results import CaseResult

#: Salt of the SVG element ids (a fixed value keeps the SVG byte-reproducible).
HASHSALT = "vbicheck"

#: The report's style, applied on top of Matplotlib's defaults (never the user's rc file).
STYLE: dict[str, Any] = {
    # DejaVu Sans ships with Matplotlib (same metrics everywhere); browsers without it fall
    # back to another sans-serif font for the SVG text
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans", "Arial", "Helvetica"],
    "font.size": 8.5,
    "axes.titlesize": 9.0,
    "axes.labelsize": 8.5,
    "legend.fontsize": 7.5,
    "xtick.labelsize": 7.5,
    "ytick.labelsize": 7.5,
    "axes.grid": True,
    "grid.color": "#d0d0d0",
    "grid.linewidth": 0.5,
    "axes.linewidth": 0.7,
    "lines.linewidth": 1.3,
    "lines.markersize": 4.5,
    "legend.frameon": False,
    "svg.fonttype": "none",
    "svg.hashsalt": HASHSALT,
    "svg.image_inline": True,
    "path.simplify": True,
    "path.simplify_threshold": 0.25,
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "savefig.bbox": None,
}

#: Colour-blind-safe palette (Okabe-Ito), in the order groups appear.
PALETTE = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
           "#F0E442")
MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
LINESTYLES = ("-", "--", "-.", ":")

#: Default size of a report figure (inches): fits the 17 cm text width of an A4 page.
REPORT_SIZE = (6.3, 2.9)
#: Most points drawn per history line (the extremes are always kept).
MAX_POINTS = 500


@contextmanager
def _style() -> Iterator[None]:
    """Matplotlib's defaults plus :data:`STYLE`, restored on exit."""
    with matplotlib.rc_context():
        matplotlib.rcdefaults()
        matplotlib.rcParams.update(STYLE)
        yield


def _new_figure(size: tuple[float, float] = REPORT_SIZE) -> Figure:
    """A figure with a fixed layout (margins set by :func:`_frame`; faster than a layout
    engine and the same on every machine)."""
    return Figure(figsize=size, layout=None)


#: Width of one legend character and the legend's fixed part (inches, 7.5 pt DejaVu Sans).
_LEGEND_CHAR = 0.058
_LEGEND_PAD = 0.55


def _legend_width(labels: Sequence[str], title: str = "") -> float:
    longest = max([len(str(t)) for t in labels] + [len(title) - 3, 6])
    return min(2.6, _LEGEND_PAD + _LEGEND_CHAR * longest)


def _frame(fig: Figure, *, legend: Sequence[str] | None = None, legend_title: str = "",
           titles: bool = False, xlabel_rows: int = 1, top_axis: bool = False) -> float:
    """Set the figure margins in inches (room for tick labels, axis labels, panel titles, a
    labelled axis along the top (``top_axis``) and a legend column on the right); returns
    the right edge of the axes (figure fraction)."""
    w, h = fig.get_size_inches()
    right_in = 0.12 + (_legend_width(legend, legend_title) if legend is not None else 0.0)
    rows = max(1, len({ax.get_subplotspec().rowspan.start for ax in fig.axes
                       if ax.get_subplotspec() is not None}))
    # a top axis's tick labels and label need 0.45 in (0.30 cut its label at the edge)
    top_in = 0.48 if top_axis else 0.30 if titles else 0.12
    bottom_in = 0.20 + 0.22 * xlabel_rows
    gap_in = (0.28 if titles else 0.08) + 0.22  # panel title and the tick labels below
    axes_in = (h - top_in - bottom_in - (rows - 1) * gap_in) / rows
    fig.subplots_adjust(left=0.70 / w, right=1.0 - right_in / w, bottom=bottom_in / h,
                        top=1.0 - top_in / h, wspace=0.10,
                        hspace=gap_in / axes_in if rows > 1 else 0.2)
    return 1.0 - right_in / w


def _side_legend(fig: Figure, handles: Sequence[Any], labels: Sequence[str], right: float,
                 title: str = "", *, center: bool = False) -> None:
    """The legend in the column right of the axes (never over the data)."""
    y = 0.5 if center else fig.subplotpars.top
    fig.legend(handles, labels, title=title or None, loc="center left" if center else "upper left",
               bbox_to_anchor=(right + 0.04 / fig.get_size_inches()[0], y),
               bbox_transform=fig.transFigure, borderaxespad=0.0)


# ---------------------------------------------------------------------------
# Generic sweep plots (paper Fig. 11 style)
# ---------------------------------------------------------------------------


#: the legend entry of the hollow markers: result rows outside the model's validity
LIFT_OFF_LEGEND = "hollow: lift-off (invalid)"


def hollow_points(ax: Any, xs: Any, ys: Any, *, colour: str, marker: str) -> None:
    """Draw the points of rows with lift-off (outside the model's validity) hollow: shown,
    never presented as valid (the run report's and the sweep's figures)."""
    ax.plot(xs, ys, linestyle="none", marker=marker, color=colour, markerfacecolor="white",
            markeredgewidth=1.1)


def lift_off_handle() -> Any:
    """The legend handle that says hollow markers are lift-off rows (:data:`LIFT_OFF_LEGEND`)."""
    from matplotlib.lines import Line2D

    return Line2D([], [], color="#444444", marker="o", markerfacecolor="white",
                  linestyle="none", label=LIFT_OFF_LEGEND)


def sweep_figure(frame: pd.DataFrame, x: str, y: str, group: str, *, xlabel: str, ylabel: str,
                 title: str = "", integer_x: bool = False,
                 invalid: str | None = None) -> Figure:
    """One line per value of ``group``: ``y`` against ``x`` (the paper's Fig. 11).

    Parameters
    ----------
    frame : pandas.DataFrame
        Tidy table with at least the columns ``x``, ``y`` and ``group``.
    x, y : str
        Column names of the abscissa and the ordinate (numeric).
    group : str
        Column whose distinct values give one line each, in order of first appearance.
    xlabel, ylabel : str
        Axis labels, with the unit (for example ``"speed [m/s]"``).
    title : str
        Optional title above the axes.
    integer_x : bool
        Ticks only at whole numbers of ``x`` (a count, such as the number of spans).
    invalid : str, optional
        Boolean column marking rows outside the model's validity (``lift_off``): their
        points are drawn hollow and the legend says so (:data:`LIFT_OFF_LEGEND`).

    Returns
    -------
    matplotlib.figure.Figure
        Not attached to ``pyplot``; write it with :func:`save_figure`. Non-finite
        ``y`` values leave gaps.
    """
    for col in (x, y, group) + ((invalid,) if invalid else ()):
        if col not in frame.columns:
            raise InputError(f"sweep_figure: no column {col!r} in the table; "
                             f"columns are {', '.join(map(str, frame.columns))}")
    if frame.empty:
        raise InputError("sweep_figure: the table is empty; nothing to plot")
    with _style():
        fig = _new_figure()
        ax = fig.add_subplot()
        groups = list(dict.fromkeys(frame[group].tolist()))
        any_lift = False
        for k, g in enumerate(groups):
            sub = frame[frame[group] == g].sort_values(x, kind="mergesort")
            xs = np.asarray(sub[x], dtype=float)
            ys = np.asarray(sub[y], dtype=float)
            lift = (np.asarray(sub[invalid], dtype=bool) if invalid
                    else np.zeros(len(xs), dtype=bool))
            colour, marker = PALETTE[k % len(PALETTE)], MARKERS[k % len(MARKERS)]
            ax.plot(xs, ys, color=colour, marker=marker,
                    markevery=[int(i) for i in np.flatnonzero(~lift)] if lift.any() else None,
                    linestyle=LINESTYLES[(k // len(PALETTE)) % len(LINESTYLES)], label=str(g))
            if lift.any():
                any_lift = True
                hollow_points(ax, xs[lift], ys[lift], colour=colour, marker=marker)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        if integer_x:
            ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        if title:
            ax.set_title(title)
        labels = [str(g) for g in groups] + ([LIFT_OFF_LEGEND] if any_lift else [])
        show = len(labels) > 1 or labels[0] != ""
        right = _frame(fig, legend=labels if show else None, legend_title=str(group),
                       titles=bool(title))
        if show:
            handles, texts = ax.get_legend_handles_labels()
            if any_lift:
                handles.append(lift_off_handle())
                texts.append(LIFT_OFF_LEGEND)
            _side_legend(fig, handles, texts, right, str(group))
    return fig


def save_figure(fig: Figure, path: str | Path) -> Path:
    """Write ``fig`` to ``path``; the format comes from the suffix (``.svg`` or ``.png``).

    SVG output is byte-reproducible (fixed hash salt, no date); PNG output
    carries no software or date metadata. Returns the path written.
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in (".svg", ".png"):
        raise InputError(f"{p}: figure format {suffix or '(none)'!r} is not supported; "
                         "use a .svg or .png file name")
    try:
        if suffix == ".svg":
            p.write_text(figure_svg(fig, inline=False), encoding="utf-8")
        else:
            with _style():
                fig.savefig(p, format="png", metadata={"Software": None})
    except OSError as exc:
        raise InputError(f"{p}: cannot write the figure ({exc.strerror})") from None
    return p


_XML_PROLOGUE = re.compile(r"^\s*<\?xml[^>]*\?>\s*(<!DOCTYPE[^>]*>\s*)?", re.S)
_METADATA = re.compile(r"\s*<metadata>.*?</metadata>", re.S)
_ID = re.compile(r'\bid="([^"]+)"')
_GROUP = re.compile(r'<g\b[^>]*/>|<g(\s+id="[^"]*")?\s*>|<g\b[^>]*>|</g>')


def _flatten_groups(text: str) -> str:
    """Drop the ``<g>`` wrappers that carry nothing but an id (matplotlib writes one per
    artist): the same drawing with a third of the elements, which a PDF renderer walks
    several times faster. Groups with a transform, clip path or style stay."""
    out = []
    stack: list[bool] = []  # per open group: was it dropped
    pos = 0
    for m in _GROUP.finditer(text):
        token = m.group(0)
        if token.endswith("/>"):  # an empty group: nothing to draw
            dropped = True
        elif token == "</g>":
            dropped = stack.pop() if stack else False
        else:
            dropped = m.group(0).startswith("<g") and (token == "<g>" or m.group(1) is not None)
            stack.append(dropped)
        out.append(text[pos:m.start()])
        if not dropped:
            out.append(token)
        pos = m.end()
    out.append(text[pos:])
    return "".join(out)


#: SVG presentation attributes that Matplotlib writes as ``style`` declarations.
_PRESENTATION = frozenset({
    "fill", "fill-opacity", "fill-rule", "stroke", "stroke-width", "stroke-linecap",
    "stroke-linejoin", "stroke-miterlimit", "stroke-dasharray", "stroke-dashoffset",
    "stroke-opacity", "opacity", "font-size", "font-family", "font-style", "font-weight",
    "text-anchor", "clip-rule"})
_STAR_RULE = re.compile(
    r'<style type="text/css">\*\{stroke-linejoin: ?(\w+); ?stroke-linecap: ?(\w+)\}</style>')
_TAG = re.compile(r"<(\w+)\b([^<>]*?)(/?)>")
_ATTR_NAME = re.compile(r'\s([\w:-]+)="')
_STYLE_ATTR = re.compile(r'\sstyle="([^"]*)"')
_NO_ROTATION = re.compile(r' transform="rotate\(-?0 [-\d.e ]+\)"')
_BETWEEN_TAGS = re.compile(r"(<text\b.*?</text>)|>\s+<", re.S)  # text elements kept whole


def _declarations(style: str) -> list[tuple[str, str]] | None:
    """``style="a: b; c: d"`` as (name, value) pairs; None when one is not a plain
    presentation attribute (then the style is left as it is)."""
    out = []
    for part in style.split(";"):
        if not part.strip():
            continue
        name, sep, value = part.partition(":")
        name, value = name.strip(), value.strip()
        if not sep or name not in _PRESENTATION or not value or '"' in value:
            return None
        out.append((name, value))
    return out


def _presentation_attributes(text: str) -> str:
    """The same drawing with Matplotlib's ``style`` declarations written as SVG
    presentation attributes and its one ``*{stroke-linejoin; stroke-linecap}`` rule as
    attributes of the root element (inherited by every element that sets neither).

    A PDF renderer then reads attributes instead of parsing a style sheet per element
    (WeasyPrint draws the figures about a tenth faster); a browser shows the same. The
    text is returned unchanged when anything does not fit this pattern: a declaration
    that is not a presentation attribute, an attribute given twice, or a group that
    sets the line join or cap (children would inherit it instead of the ``*`` rule).
    """
    star = _STAR_RULE.search(text)
    if star is None:
        return text
    failed = False

    def convert(m: re.Match[str]) -> str:
        nonlocal failed
        tag, attrs, close = m.group(1), m.group(2), m.group(3)
        style = _STYLE_ATTR.search(attrs)
        if style is None:
            return m.group(0)
        decls = _declarations(style.group(1))
        names = set(_ATTR_NAME.findall(attrs))
        if decls is None or any(n in names for n, _ in decls) or (
                tag == "g" and any(n in ("stroke-linejoin", "stroke-linecap") for n, _ in decls)):
            failed = True
            return m.group(0)
        new = "".join(f' {n}="{v}"' for n, v in decls)
        return f"<{tag}{attrs[:style.start()]}{new}{attrs[style.end():]}{close}>"

    out = _TAG.sub(convert, text)
    if failed or re.search(r"<g\b[^>]*stroke-line(join|cap)", out):
        return text
    out = out[:star.start()] + out[star.end():]
    root = f'<svg stroke-linejoin="{star.group(1)}" stroke-linecap="{star.group(2)}" '
    return out.replace("<svg ", root, 1)


def _lean(text: str) -> str:
    """The inline figure with less for a renderer to walk: presentation attributes
    (:func:`_presentation_attributes`), no whitespace between elements, no ``rotate(0)``
    transform on unrotated text, no empty ``<defs>``. The same drawing."""
    text = _presentation_attributes(text)
    text = _NO_ROTATION.sub("", text)
    text = _BETWEEN_TAGS.sub(lambda m: m.group(1) or "><", text)
    return text.replace("<defs></defs>", "")


def figure_svg(fig: Figure, *, inline: bool = True, prefix: str = "") -> str:
    """The figure as SVG text, byte-reproducible.

    With ``inline`` the XML prologue and DOCTYPE are dropped so that the text
    can be placed in an HTML document, the id-only groups are flattened
    (:func:`_flatten_groups`) and the rest is made lean for the PDF renderer
    (:func:`_lean`); ``prefix`` is put in front of every
    element id (and every reference to it) so that several figures in one
    document never share an id.
    """
    buf = io.StringIO()
    with _style():
        fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": "vbicheck"})
    text = buf.getvalue()
    if inline:
        text = _XML_PROLOGUE.sub("", text, count=1)
        text = _METADATA.sub("", text, count=1)
        text = _lean(_flatten_groups(text))
    if prefix:
        ids = sorted(set(_ID.findall(text)), key=len, reverse=True)
        if ids:
            alternation = "|".join(re.escape(i) for i in ids)
            text = re.sub(r'\bid="(' + alternation + r')"', lambda m: f'id="{prefix}{m[1]}"', text)
            text = re.sub(r"#(" + alternation + r')(?=["\)])', lambda m: f"#{prefix}{m[1]}", text)
    return text


# ---------------------------------------------------------------------------
# Report figures
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class RenderedFigure:
    """One report figure: its key (the caption lookup of the report context) and SVG text."""

    key: str
    svg: str


def report_figures(result: CaseResult, curves: Sequence[Any] = ()) -> list[RenderedFigure]:
    """The report's figures as inline SVG, in report order, each with its caption key
    (the keys and their order are :func:`vbicheck.report.context.figure_keys`).

    ``curves``: :class:`~.records.ProvisionCurve` of the checked provisions.
    """
    from . import figures_bridge as fb
    from . import figures_checks as fc
    from . import figures_crossing as fx
    from . import profile_figures as fp
    from .context import FIGURE_KEYS, figure_keys

    names = {c.code: c.label for c in curves}
    builders: dict[str, Callable[[], Figure | None]] = {
        "deterministic_deflection": lambda: fx.fig_deterministic_deflection(result),
        "rms_deflection": lambda: fx.fig_rms_deflection(result),
        "axle_forces": lambda: fx.fig_axle_forces(result),
        "daf_speed": lambda: fc.fig_daf_speed(result, names),
        "code_allowances": lambda: fc.fig_code_allowances(result, curves),
        "bridge_elevation": lambda: fb.fig_bridge_elevation(result),
        "mode_shapes": lambda: fb.fig_mode_shapes(result),
        "effect_daf_speed": lambda: fb.fig_effect_daf_speed(result),
        "surface_psd": lambda: fp.fig_surface_psd(result),
    }
    out: list[RenderedFigure] = []
    for key in figure_keys(result, has_curves=bool(curves)):
        try:
            fig = builders[key]()
        except (ValueError, KeyError, IndexError) as exc:  # pragma: no cover - defensive
            raise RenderError(f"figure {key!r} cannot be drawn: {exc}") from None
        if fig is None:  # pragma: no cover - figure_keys leaves these out
            continue
        n = FIGURE_KEYS.index(key) + 1
        out.append(RenderedFigure(key=key, svg=figure_svg(fig, prefix=f"f{n}-")))
    return out
