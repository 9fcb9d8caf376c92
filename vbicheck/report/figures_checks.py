"""Report figures of the check: DAF against speed with the allowances, and the code allowances
against the bridge's fundamental frequency (the paper's Figs. 11 and 17).

No line hides another: where two allowance curves coincide (within about a
line width) they are drawn with interleaved dashes, each in its own colour;
every curve is named directly at the right edge, its label moved clear of the
others, and in the legend. Result rows outside the model's validity (lift-off)
are drawn hollow and named as such.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.legend_handler import HandlerTuple
from matplotlib.lines import Line2D

from .bridge_context import spans_of
from .figures import (
    LINESTYLES,
    MARKERS,
    PALETTE,
    REPORT_SIZE,
    _frame,
    _new_figure,
    _style,
    hollow_points,
    lift_off_handle,
)
from .records import speeds_in_kmh
from .verdict_context import compared_effect, effect_daf, effect_label

if TYPE_CHECKING:  # pragma: no cover
    from ..results import CaseResult

#: Colours of the provisions' allowances, the same in the DAF-against-speed figure (apart
#: from the surfaces' colours there) and the allowances figure (the third was a brown a
#: reader took for the second surface's orange)
ALLOWANCE_COLOURS = ("#000000", "#6b6b6b", "#762a83", "#01665e", "#8c510a", "#b2182b")
#: Two curves closer than this fraction of the y range are drawn as one, interleaved.
COINCIDENT = 0.012
#: Length of one dash of an interleaved pattern. [pt]
DASH = 4.0
#: Width of the bar of an allowance used at f1 (its legend entry shares it among the bars
#: drawn, one of each colour). [pt]
BAR_SIZE = 16.0
_LABEL_PT = 6.8


def coincidence(values: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """Where curves coincide: for every curve and point, the size of its group of coincident
    curves and its rank in that group.

    Parameters
    ----------
    values : ndarray, shape (n_curves, n_points)
        The curves on a common abscissa; NaN where a curve is not drawn.
    tol : float
        Two values closer than this coincide (in the curves' units).

    Returns
    -------
    size, rank : ndarray of int, shape (n_curves, n_points)
        ``size`` 1 where a curve is alone; ``rank`` 0 ... size-1 in curve order.
    """
    v = np.asarray(values, dtype=float)
    finite = np.isfinite(v)
    with np.errstate(invalid="ignore"):
        close = (np.abs(v[:, None, :] - v[None, :, :]) <= tol) & finite[:, None, :] \
            & finite[None, :, :]
    size = close.sum(axis=1)
    lower = np.tril(np.ones((v.shape[0], v.shape[0]), dtype=bool), k=-1)
    rank = (close & lower[:, :, None]).sum(axis=1)
    return size, rank


def _runs(mask_key: np.ndarray) -> list[tuple[int, int, int]]:
    """Runs of equal key (key -1 = not drawn): (start, stop, key), stop exclusive."""
    out = []
    start = 0
    for i in range(1, mask_key.size + 1):
        if i == mask_key.size or mask_key[i] != mask_key[start]:
            if mask_key[start] >= 0:
                out.append((start, i, int(mask_key[start])))
            start = i
    return out


def draw_curves(ax: Any, x: np.ndarray, curves: Sequence[tuple[str, np.ndarray]],
                colours: Sequence[str], *, linewidth: float = 1.6) -> list[Line2D]:
    """Draw curves on a common abscissa so that none hides another.

    A curve alone keeps its own line style; where ``m`` curves coincide each
    is drawn with dashes of :data:`DASH` points, gaps of ``(m - 1)`` dashes
    and an offset of its rank, so that their colours alternate along the
    shared line. Returns one legend handle per curve.
    """
    if not curves:
        return []
    values = np.vstack([np.asarray(a, dtype=float) for _, a in curves])
    finite = values[np.isfinite(values)]
    span = float(finite.max() - finite.min()) if finite.size else 1.0
    size, rank = coincidence(values, COINCIDENT * max(span, 0.3))
    handles = []
    for k, (label, a) in enumerate(curves):
        colour = colours[k % len(colours)]
        own = LINESTYLES[k % len(LINESTYLES)]
        key = np.where(np.isfinite(a), size[k] * 100 + rank[k], -1)
        for start, stop, code in _runs(key):
            m, r = divmod(code, 100)
            stop_incl = min(stop + 1, a.size) if m == 1 else stop  # join the next run
            style: Any = own if m == 1 else (r * DASH, (DASH, (m - 1) * DASH))
            ax.plot(x[start:stop_incl], a[start:stop_incl], color=colour, linestyle=style,
                    linewidth=linewidth, solid_capstyle="butt", dash_capstyle="butt")
        handles.append(Line2D([], [], color=colour, linestyle=own, linewidth=linewidth,
                              label=label))
    return handles


def label_right(ax: Any, items: Sequence[tuple[str, float, str]]) -> None:
    """Name curves at the right edge of the axes, outside the data, each label moved up or
    down just enough to clear the others. ``items``: (text, y at the right edge, colour)."""
    if not items:
        return
    lo, hi = ax.get_ylim()
    height_pt = ax.get_window_extent().height * 72.0 / ax.figure.dpi
    gap = (_LABEL_PT + 1.5) / max(height_pt, 1.0) * (hi - lo)
    order = sorted(range(len(items)), key=lambda i: items[i][1])
    ys = [items[i][1] for i in order]
    for j in range(1, len(ys)):  # push up
        ys[j] = max(ys[j], ys[j - 1] + gap)
    overflow = ys[-1] - (hi - gap / 2)
    if overflow > 0:  # then shift the stack down, never below the axes
        ys = [max(y - overflow, lo + gap / 2 + j * gap) for j, y in enumerate(ys)]
    transform = ax.get_yaxis_transform()
    for j, i in enumerate(order):
        text, _, colour = items[i]
        ax.text(1.01, ys[j], text, transform=transform, fontsize=_LABEL_PT, color=colour,
                ha="left", va="center", clip_on=False)


def _right_margin(labels: Sequence[str]) -> list[str]:
    """Labels padded for :func:`~.figures._frame`'s legend-column width estimate."""
    return [str(t) for t in labels] or [""]


def allowance_colour(result: CaseResult, code: str) -> str:
    """The colour of provision ``code`` in every figure: by its place among the case's
    codes, so that Figures 4-6 agree where one of them leaves a provision out (a
    local-effect provision has a curve over f1 but no allowance for the span's effect)."""
    codes = list(dict.fromkeys(result.case.check.codes))
    k = codes.index(code) if code in codes else len(codes)
    return ALLOWANCE_COLOURS[k % len(ALLOWANCE_COLOURS)]


def _allowances_by_code(result: CaseResult, effect: str) -> dict[str, list[tuple[float, float]]]:
    """(speed [m/s], allowance [-]) per provision with an allowance for ``effect``."""
    out: dict[str, dict[float, float]] = {}
    for ch in result.checks:
        if ch.allowance is not None and math.isfinite(ch.allowance) and ch.effect == effect:
            out.setdefault(ch.code, {}).setdefault(float(ch.speed), float(ch.allowance))
    return {code: sorted(v.items()) for code, v in out.items()}


def fig_daf_speed(result: CaseResult, names: dict[str, str] | None = None) -> Figure:
    """DAF of the governing effect (:func:`compared_effect`) against speed, one line per
    surface class, with every provision's allowance at this bridge; lift-off points hollow.
    ``names``: provision id -> name for the labels."""
    names = names or {}
    effect = compared_effect(result)
    kmh = speeds_in_kmh(result.case)
    with _style():
        fig = _new_figure((REPORT_SIZE[0], 3.2))
        ax = fig.add_subplot()
        surfaces = list(dict.fromkeys(r.surface for r in result.rows))
        handles: list[Any] = []
        any_lift = False
        for k, name in enumerate(surfaces):
            rows = sorted((r for r in result.rows if r.surface == name), key=lambda r: r.speed)
            xs = np.array([r.speed for r in rows])
            ys = np.array([effect_daf(r, effect) for r in rows])
            lift = np.array([bool(r.lift_off) for r in rows])
            colour = PALETTE[k % len(PALETTE)]
            marker = MARKERS[k % len(MARKERS)]
            ax.plot(xs, ys, color=colour, linewidth=1.3, linestyle="-")
            ax.plot(xs[~lift], ys[~lift], linestyle="none", marker=marker, color=colour)
            if lift.any():
                any_lift = True
                hollow_points(ax, xs[lift], ys[lift], colour=colour, marker=marker)
            handles.append(Line2D([], [], color=colour, marker=marker, label=name))
        allowances = _allowances_by_code(result, effect)
        speeds = sorted({float(r.speed) for r in result.rows})
        lo_v, hi_v = (speeds[0], speeds[-1]) if speeds else (0.0, 1.0)
        # at least +-15 % of the speed around one speed or speeds close together (0.04 m/s
        # each side zoomed the axis to 22.19-22.26 m/s, a tester's finding); never below 0
        pad = max(0.04 * (hi_v - lo_v), 0.15 * hi_v - 0.5 * (hi_v - lo_v), 0.5)
        x = np.linspace(max(lo_v - pad, 0.0), hi_v + pad, 200)
        lines = []
        for code, pairs in allowances.items():
            sv = np.array([p[0] for p in pairs])
            av = np.array([p[1] for p in pairs])
            lines.append((names.get(code, code), np.interp(x, sv, av)))
        colours = [allowance_colour(result, code) for code in allowances]
        draw_curves(ax, x, lines, colours, linewidth=1.1)
        ax.set_xlim(x[0], x[-1])
        ax.set_xlabel("speed [m/s]")
        ax.set_ylabel(f"DAF, {effect_label(effect, len(spans_of(result)))} [-]")
        if kmh:
            top = ax.secondary_xaxis("top", functions=(lambda v: v * 3.6, lambda k: k / 3.6))
            top.set_xlabel("speed [km/h]")
        labels = [f"allowance, {n}" for n, _ in lines]
        _frame(fig, legend=_right_margin(labels + surfaces), top_axis=kmh,
               xlabel_rows=1 + (1 if (handles or any_lift) else 0))
        label_right(ax, [(f"{n} {a[-1]:.2f}", float(a[-1]), colour)
                         for (n, a), colour in zip(lines, colours, strict=True)])
        if any_lift:
            handles.append(lift_off_handle())
        fig.legend(handles=handles, loc="lower center", ncols=min(len(handles), 6),
                   bbox_to_anchor=(0.5, 0.01), bbox_transform=fig.transFigure,
                   borderaxespad=0.0, title="surface class", title_fontsize=7.0)
        fig.subplots_adjust(bottom=fig.subplotpars.bottom + 0.05)
    return fig


#: how far apart Figure 5 draws the classes' markers about f1, as a fraction of its
#: frequency axis
MARK_DODGE = 0.012


def class_tops(result: CaseResult, surface: str, effect: str) -> list[tuple[float, bool]]:
    """The DAFs of ``effect`` Figure 5 marks for ``surface``: its largest over the valid
    rows, then (True) the largest over the rows with lift-off where that is larger (or the
    class has no valid row). [-]"""
    rows = [r for r in result.rows if r.surface == surface]
    valid = [effect_daf(r, effect) for r in rows if not r.lift_off]
    lifted = [effect_daf(r, effect) for r in rows if r.lift_off]
    out = [(max(valid), False)] if valid else []
    if lifted and (not valid or max(lifted) > max(valid)):
        out.append((max(lifted), True))
    return out


def fig_code_allowances(result: CaseResult, curves: Sequence[Any]) -> Figure:
    """Code allowances against bridge fundamental frequency with this bridge's DAFs (Fig. 17).

    ``curves``: :class:`~.records.ProvisionCurve` (code, label, frequencies [Hz],
    allowance [-]) per provision; NaN outside a provision's valid range leaves a gap. This
    bridge's largest valid DAF per surface class (over the speeds) is placed at its
    fundamental frequency f1, and hollow the larger DAF of a lift-off row where the class
    has one (only the lift-off value was drawn, and the valid row that governs a provision
    was missing: a tester's finding).
    """
    f1 = result.bridge_frequencies[0]
    effect = compared_effect(result)
    with _style():
        fig = _new_figure((REPORT_SIZE[0], 3.5))
        ax = fig.add_subplot()
        f = np.asarray(curves[0].frequencies, dtype=float) if curves else np.array([f1])
        lines = [(c.label, np.asarray(c.values, dtype=float)) for c in curves]
        colours = [allowance_colour(result, c.code) for c in curves]
        handles = draw_curves(ax, f, lines, colours)
        surfaces = list(dict.fromkeys(r.surface for r in result.rows))
        marks = []
        # the classes side by side about f1, a little apart, so that close DAFs stay visible
        # (poor 1.62 hid under average 1.64 on the three-span bridge)
        step = MARK_DODGE * float(np.ptp(f)) if f.size > 1 else 0.0
        for k, name in enumerate(surfaces):
            x = f1 + step * (k - (len(surfaces) - 1) / 2)
            for daf, lift in class_tops(result, name, effect):
                h = ax.plot([x], [daf], linestyle="none", marker=MARKERS[k % len(MARKERS)],
                            color="#888888" if lift else "#222222",
                            markerfacecolor="white" if lift else "#222222", markersize=5.0,
                            zorder=5)[0]
                marks.append((h, f"{name} {daf:.2f}" + (" (lift-off)" if lift else "")))
        # the allowance each provision's checks of this effect use, where it is not the
        # curve's value at f1 (a per-effect rule: JTG D60's f2 for a hogging moment, a
        # length-based rule on a continuous bridge): a bar of the provision's colour
        used = {c.code: c.allowance for c in result.checks
                if c.effect == effect and c.allowance is not None}
        bars = []
        for k, c in enumerate(curves):
            a = used.get(c.code)
            at_f1 = float(np.interp(f1, f, np.asarray(c.values, dtype=float)))
            if a is not None and not (np.isfinite(at_f1) and abs(a - at_f1) <= 1e-6):
                bars.append(ax.plot([f1], [a], linestyle="none", marker="_",
                                    markersize=BAR_SIZE,
                                    markeredgewidth=2.2,
                                    color=colours[k],
                                    zorder=4)[0])
        labels = [h.get_label() for h in handles]
        if bars:  # one legend entry: the bars drawn, each in its provision's colour
            size = BAR_SIZE if len(bars) == 1 else 0.8 * BAR_SIZE / len(bars)  # gaps between
            handles = handles + [tuple(
                Line2D([], [], linestyle="none", marker="_", markersize=size,
                       markeredgewidth=2.2, color=b.get_color()) for b in bars)]
            labels.append("allowance used")
        ax.axvline(f1, color="#999999", linewidth=0.7, linestyle=":")
        ax.set_xlim(f[0], f[-1])
        ax.set_xlabel("bridge fundamental frequency f1 [Hz]")
        ax.set_ylabel("DAF [-]")
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo, hi + 0.04 * (hi - lo))
        n_legend = len(handles) + len(marks)
        ncols = min(max(n_legend, 1), 4)
        legend_rows = math.ceil(n_legend / ncols) if n_legend else 0
        _frame(fig, legend=_right_margin([c.label + " 1.00" for c in curves]),
               xlabel_rows=1 + legend_rows)
        ends = []
        for k, (label, a) in enumerate(lines):
            finite = np.flatnonzero(np.isfinite(a))
            if finite.size:
                ends.append((label, float(a[finite[-1]]), colours[k]))
        label_right(ax, ends)
        ax.annotate(f"this bridge, f1 = {f1:.2f} Hz", xy=(f1, 1.0),
                    xycoords=("data", "axes fraction"), xytext=(3, -3),
                    textcoords="offset points", fontsize=6.5, color="#555555", ha="left",
                    va="top")
        fig.legend(handles=handles + [h for h, _ in marks],
                   labels=labels + [t for _, t in marks],
                   loc="lower center", ncols=ncols, bbox_to_anchor=(0.5, 0.01),
                   bbox_transform=fig.transFigure, borderaxespad=0.0,
                   handler_map={tuple: HandlerTuple(ndivide=None, pad=0.0)})
    return fig


__all__ = ["coincidence", "draw_curves", "fig_code_allowances", "fig_daf_speed",
           "label_right"]
