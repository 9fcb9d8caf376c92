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
import math
import re
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import matplotlib
import numpy as np
from matplotlib.figure import Figure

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
           titles: bool = False, xlabel_rows: int = 1) -> float:
    """Set the figure margins in inches (room for tick labels, axis labels, panel titles and
    a legend column on the right); returns the right edge of the axes (figure fraction)."""
    w, h = fig.get_size_inches()
    right_in = 0.12 + (_legend_width(legend, legend_title) if legend is not None else 0.0)
    rows = max(1, len({ax.get_subplotspec().rowspan.start for ax in fig.axes
                       if ax.get_subplotspec() is not None}))
    top_in = 0.30 if titles else 0.12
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


def sweep_figure(frame: pd.DataFrame, x: str, y: str, group: str, *, xlabel: str, ylabel: str,
                 title: str = "") -> Figure:
    """One line per value of ``group``: ``y`` against ``x`` (the paper's Fig. 11).

    Parameters
    ----------
    frame: tidy table with at least the columns ``x``, ``y`` and ``group``.
    x, y: column names of the abscissa and the ordinate (numeric).
    group: column whose distinct values give one line each, in order of first appearance.
    xlabel, ylabel: axis labels, with the unit (for example ``"speed [m/s]"``).
    title: optional title above the axes.

    Returns a :class:`matplotlib.figure.Figure` (not attached to ``pyplot``);
    write it with :func:`save_figure`. Non-finite ``y`` values leave gaps.
    """
    for col in (x, y, group):
        if col not in frame.columns:
            raise InputError(f"sweep_figure: no column {col!r} in the table; "
                             f"columns are {', '.join(map(str, frame.columns))}")
    if frame.empty:
        raise InputError("sweep_figure: the table is empty; nothing to plot")
    with _style():
        fig = _new_figure()
        ax = fig.add_subplot()
        groups = list(dict.fromkeys(frame[group].tolist()))
        for k, g in enumerate(groups):
            sub = frame[frame[group] == g].sort_values(x, kind="mergesort")
            xs = np.asarray(sub[x], dtype=float)
            ys = np.asarray(sub[y], dtype=float)
            ax.plot(xs, ys, color=PALETTE[k % len(PALETTE)], marker=MARKERS[k % len(MARKERS)],
                    linestyle=LINESTYLES[(k // len(PALETTE)) % len(LINESTYLES)], label=str(g))
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        if title:
            ax.set_title(title)
        labels = [str(g) for g in groups]
        show = len(groups) > 1 or labels[0] != ""
        right = _frame(fig, legend=labels if show else None, legend_title=str(group),
                       titles=bool(title))
        if show:
            handles, texts = ax.get_legend_handles_labels()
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


def figure_svg(fig: Figure, *, inline: bool = True, prefix: str = "") -> str:
    """The figure as SVG text, byte-reproducible.

    With ``inline`` the XML prologue and DOCTYPE are dropped so that the text
    can be placed in an HTML document; ``prefix`` is put in front of every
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


def _sigma(variance_row: np.ndarray, coefficient: float) -> np.ndarray:
    """Standard deviation from a variance per unit roughness coefficient."""
    return np.sqrt(np.clip(variance_row, 0.0, None) * coefficient)


def _thin(n: int, *series: np.ndarray) -> np.ndarray:
    """Indices of at most about :data:`MAX_POINTS` samples out of ``n``, evenly spread, plus
    the largest and smallest sample of each series, so that no plotted extreme is lost."""
    if n <= MAX_POINTS:
        return np.arange(n)
    keep = [np.unique(np.linspace(0, n - 1, MAX_POINTS).round().astype(int))]
    for y in series:
        y = np.asarray(y, dtype=float)
        if y.size == n and np.isfinite(y).any():
            keep.append(np.array([np.nanargmax(y), np.nanargmin(y)]))
    return np.unique(np.concatenate(keep))


def _random_surfaces(result: CaseResult) -> list[tuple[int, str, float]]:
    return [(k, s.label, s.coefficient) for k, s in enumerate(result.case.surfaces)
            if s.coefficient > 0]


def _governing_surface(result: CaseResult) -> tuple[str, float] | None:
    """The roughest surface of the case (largest coefficient), or None if all are smooth."""
    rough = _random_surfaces(result)
    if not rough:
        return None
    _, label, sd = max(rough, key=lambda t: (t[2], -t[0]))
    return label, sd


def _speed_order(result: CaseResult) -> list[float]:
    return sorted(result.crossings)


def fig_deterministic_deflection(result: CaseResult) -> Figure:
    """Deterministic mid-span deflection / delta_st against front-axle position / L, per speed."""
    span = result.case.bridge.span
    dst = result.statics.deflection
    with _style():
        fig = _new_figure()
        ax = fig.add_subplot()
        for k, v in enumerate(_speed_order(result)):
            cr = result.crossings[v]
            i = _thin(cr.time.size, cr.deflection)
            ax.plot(cr.front[i] / span, cr.deflection[i] / dst, color=PALETTE[k % len(PALETTE)],
                    linestyle=LINESTYLES[k % len(LINESTYLES)], label=f"{v:.4g} m/s")
        ax.axhline(1.0, color="#777777", linewidth=0.7, linestyle=":")
        ax.set_xlabel("front-axle position x / L [-]")
        ax.set_ylabel("deflection / δst [-]")
        handles, labels = ax.get_legend_handles_labels()
        right = _frame(fig, legend=labels, legend_title="speed")
        _side_legend(fig, handles, labels, right, "speed")
    return fig


def fig_rms_deflection(result: CaseResult) -> Figure | None:
    """RMS mid-span deflection / delta_st along the crossing: one panel per speed, one line per
    rough surface."""
    rough = _random_surfaces(result)
    if not rough:
        return None
    span = result.case.bridge.span
    dst = result.statics.deflection
    speeds = _speed_order(result)
    with _style():
        n = len(speeds)
        cols = min(n, 3)
        rows = math.ceil(n / cols)
        fig = _new_figure((REPORT_SIZE[0], 2.0 * rows + 0.6))
        axes = fig.subplots(rows, cols, squeeze=False, sharey=True, sharex=True)
        for i, v in enumerate(speeds):
            ax = axes[i // cols][i % cols]
            cr = result.crossings[v]
            idx = _thin(cr.time.size, cr.variance[0])
            for k, label, sd in rough:
                var = result.crossing_for(v, label).variance  # its own spectrum shape
                ax.plot(cr.front[idx] / span, _sigma(var[0][idx], sd) / dst,
                        color=PALETTE[k % len(PALETTE)], label=label)
            ax.set_title(f"{v:.4g} m/s")
            if i + cols >= n:  # no panel below: label the axis
                ax.set_xlabel("x / L [-]")
                ax.xaxis.set_tick_params(labelbottom=True)
            if i % cols == 0:
                ax.set_ylabel("σ deflection / δst [-]")
        for j in range(n, rows * cols):
            axes[j // cols][j % cols].set_visible(False)
        handles, labels = axes[0][0].get_legend_handles_labels()
        right = _frame(fig, legend=labels, legend_title="surface", titles=True)
        _side_legend(fig, handles, labels, right, "surface", center=True)
    return fig


def fig_axle_forces(result: CaseResult) -> Figure:
    """Axle forces / static load along the crossing at the highest speed: the deterministic
    force and the bounds deterministic ± peak_factor·σ for every rough surface; one panel
    per axle."""
    span = result.case.bridge.span
    v = _speed_order(result)[-1]
    cr = result.crossings[v]
    kappa = result.case.settings.peak_factor
    rough = _random_surfaces(result)
    offsets = result.case.vehicle.axle_offsets
    with _style():
        na = cr.n_axles
        cols = min(na, 2)
        rows = math.ceil(na / cols)
        fig = _new_figure((REPORT_SIZE[0], 2.4 * rows + 0.3))
        axes = fig.subplots(rows, cols, squeeze=False, sharey=True)
        for j in range(na):
            ax = axes[j // cols][j % cols]
            p0 = result.statics.axle_loads[j]
            on = cr.on_span[j]
            det_full = np.where(on, cr.axle_forces[j], np.nan)
            sig_max = (_sigma(cr.variance[2 + j], max(sd for _, _, sd in rough))
                       if rough else np.zeros_like(det_full))
            idx = _thin(cr.time.size, det_full + kappa * sig_max, det_full - kappa * sig_max,
                        det_full)
            xa = (cr.front[idx] - offsets[j]) / span
            det = det_full[idx] / p0
            for k, label, sd in rough:
                sig = _sigma(result.crossing_for(v, label).variance[2 + j][idx], sd) / p0
                color = PALETTE[k % len(PALETTE)]
                ax.plot(xa, det + kappa * sig, color=color, linewidth=1.0,
                        label=f"± {kappa:g}σ, {label}")
                ax.plot(xa, det - kappa * sig, color=color, linewidth=0.8, linestyle="--")
            ax.plot(xa, det, color="#000000", linewidth=1.5, label="deterministic")
            ax.axhline(1.0, color="#777777", linewidth=0.7, linestyle=":")
            ax.set_title(f"axle {j + 1}" + (" (front)" if j == 0 and na > 1 else ""))
            ax.set_xlabel("axle position on the span / L [-]")
            ax.set_xlim(0.0, 1.0)
            if j % cols == 0:
                ax.set_ylabel("axle force / static [-]")
        for j in range(na, rows * cols):
            axes[j // cols][j % cols].set_visible(False)
        handles, labels = axes[0][0].get_legend_handles_labels()
        order = [labels.index("deterministic")] + [i for i, lab in enumerate(labels)
                                                   if lab != "deterministic"]
        labels = [labels[i] for i in order]
        right = _frame(fig, legend=labels, titles=True)
        _side_legend(fig, [handles[i] for i in order], labels, right, center=True)
    return fig


def fig_daf_speed(result: CaseResult) -> Figure:
    """DAF (deflection) against speed, one line per surface class, via :func:`sweep_figure`."""
    import pandas as pd

    frame = pd.DataFrame({"speed": [r.speed for r in result.rows],
                          "surface": [r.surface for r in result.rows],
                          "daf": [r.daf for r in result.rows]})
    return sweep_figure(frame, "speed", "daf", "surface", xlabel="speed [m/s]",
                        ylabel="DAF, mid-span deflection [-]")


AllowanceCurve = Callable[[Any, np.ndarray], np.ndarray]


def fig_code_allowances(result: CaseResult, curves: Sequence[tuple[str, np.ndarray, np.ndarray]],
                        ) -> Figure:
    """Code allowances against bridge fundamental frequency with this bridge's DAFs (Fig. 17).

    ``curves``: (label, frequencies [Hz], allowance [-]) per provision; NaN
    outside a provision's valid range leaves a gap. This bridge's largest DAF
    per surface class (over the speeds) is placed at its fundamental frequency.
    """
    f1 = result.bridge_frequencies[0]
    with _style():
        fig = _new_figure((REPORT_SIZE[0], 3.3))
        ax = fig.add_subplot()
        for k, (label, f, a) in enumerate(curves):
            ax.plot(f, a, color=PALETTE[k % len(PALETTE)],
                    linestyle=LINESTYLES[k % len(LINESTYLES)], linewidth=1.6, label=label)
        surfaces = list(dict.fromkeys(r.surface for r in result.rows))
        points = [(max(r.daf for r in result.rows if r.surface == name), name)
                  for name in surfaces]
        for k, (daf, _name) in enumerate(points):
            ax.plot([f1], [daf], linestyle="none", marker=MARKERS[k % len(MARKERS)],
                    color="#222222", markerfacecolor="white" if k % 2 else "#222222",
                    markersize=5.0, label="this bridge" if k == 0 else None, zorder=5)
        ax.axvline(f1, color="#999999", linewidth=0.7, linestyle=":")
        ax.set_xlabel("bridge fundamental frequency f1 [Hz]")
        ax.set_ylabel("DAF [-]")
        # class names beside the markers, nudged apart so that close DAFs stay legible
        lo, hi = ax.get_ylim()
        gap = 0.055 * (hi - lo)
        placed: list[float] = []
        for daf, name in sorted(points):
            y = max([daf] + [p + gap for p in placed[-1:]])
            placed.append(y)
            ax.annotate(f"{name} {daf:.2f}", xy=(f1, y), xytext=(6, 0),
                        textcoords="offset points", fontsize=6.8, color="#222222",
                        ha="left", va="center", annotation_clip=False)
        top = max(placed[-1] + gap, hi) if placed else hi
        ax.set_ylim(lo, top)
        handles, labels = ax.get_legend_handles_labels()
        ncols = min(len(labels), 4)
        legend_rows = math.ceil(len(labels) / ncols) if labels else 0
        _frame(fig, xlabel_rows=1 + legend_rows)
        if labels:
            fig.legend(handles, labels, loc="lower center", ncols=ncols,
                       bbox_to_anchor=(0.5, 0.01), bbox_transform=fig.transFigure,
                       borderaxespad=0.0)
    return fig


def report_figures(result: CaseResult, curves: Sequence[tuple[str, np.ndarray, np.ndarray]] = (),
                   ) -> list[RenderedFigure]:
    """The report's figures as inline SVG, in report order, each with its caption key
    (the keys and their order are :func:`vbicheck.report.context.figure_keys`)."""
    from .context import FIGURE_KEYS, figure_keys

    builders: dict[str, Callable[[], Figure | None]] = {
        "deterministic_deflection": lambda: fig_deterministic_deflection(result),
        "rms_deflection": lambda: fig_rms_deflection(result),
        "axle_forces": lambda: fig_axle_forces(result),
        "daf_speed": lambda: fig_daf_speed(result),
        "code_allowances": lambda: fig_code_allowances(result, curves),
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
