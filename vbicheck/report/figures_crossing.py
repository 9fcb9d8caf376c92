"""Report figures of the crossing histories: deflection, RMS deflection, axle forces.

Each function takes a :class:`~vbicheck.results.CaseResult`, plots its stored
histories (never recomputing the analysis) and returns a
:class:`matplotlib.figure.Figure` drawn in the report style of :mod:`.figures`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure

from ..core.coupled import axle_force_name
from .bridge_context import spans_of, supports_of
from .figures import (
    LINESTYLES,
    MAX_POINTS,
    PALETTE,
    REPORT_SIZE,
    _frame,
    _new_figure,
    _side_legend,
    _style,
)
from .numbers import speed_label
from .records import speeds_in_kmh

if TYPE_CHECKING:  # pragma: no cover
    from ..results import CaseResult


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


def _along(result: CaseResult) -> tuple[float, tuple[float, ...]]:
    """How positions are drawn: divided by the span L on a simply supported bridge (the
    paper's x / L, no support lines), in metres from the left end on a continuous one,
    with its supports [m] to mark (the inner ones and both ends)."""
    if len(spans_of(result)) > 1:
        return 1.0, supports_of(result)
    return float(result.case.bridge.span), ()


def _mark_supports(ax, supports: tuple[float, ...]) -> None:
    """Dotted vertical lines at the supports of a continuous bridge, numbered at the top."""
    for k, x in enumerate(supports, start=1):
        ax.axvline(x, color="#777777", linewidth=0.7, linestyle=":", zorder=1.8)
        ax.text(x, 1.0, f"S{k}", transform=ax.get_xaxis_transform(), ha="center",
                va="bottom", fontsize=6.2, color="#555555")


def fig_deterministic_deflection(result: CaseResult) -> Figure:
    """Deterministic mid-span deflection / delta_st against front-axle position / L (simply
    supported) or front-axle position along the bridge [m] with the supports marked
    (continuous), per speed."""
    scale, supports = _along(result)
    dst = result.statics.deflection
    with _style():
        fig = _new_figure()
        ax = fig.add_subplot()
        for k, v in enumerate(_speed_order(result)):
            cr = result.crossings[v]
            i = _thin(cr.time.size, cr.deflection)
            ax.plot(cr.front[i] / scale, cr.deflection[i] / dst, color=PALETTE[k % len(PALETTE)],
                    linestyle=LINESTYLES[k % len(LINESTYLES)],
                    label=speed_label(v, speeds_in_kmh(result.case)))
        ax.axhline(1.0, color="#777777", linewidth=0.7, linestyle=":")
        _mark_supports(ax, supports)
        ax.set_xlabel("front-axle position along the bridge x [m]" if supports
                      else "front-axle position x / L [-]")
        ax.set_ylabel("deflection / δst [-]")
        handles, labels = ax.get_legend_handles_labels()
        right = _frame(fig, legend=labels, legend_title="speed", titles=bool(supports))
        _side_legend(fig, handles, labels, right, "speed")
    return fig


def fig_rms_deflection(result: CaseResult) -> Figure | None:
    """RMS mid-span deflection / delta_st along the crossing: one panel per speed, one line per
    rough surface."""
    rough = _random_surfaces(result)
    if not rough:
        return None
    scale, supports = _along(result)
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
            idx = _thin(cr.time.size, cr.variance_of("deflection:span-1"))
            for k, label, sd in rough:
                # its own spectrum shape
                var = result.crossing_for(v, label).variance_of("deflection:span-1")
                ax.plot(cr.front[idx] / scale, _sigma(var[idx], sd) / dst,
                        color=PALETTE[k % len(PALETTE)], label=label)
            _mark_supports(ax, supports)
            ax.set_title(speed_label(v, speeds_in_kmh(result.case)), pad=9 if supports else 6)
            if i + cols >= n:  # no panel below: label the axis
                ax.set_xlabel("x [m]" if supports else "x / L [-]")
                ax.xaxis.set_tick_params(labelbottom=True)
            if i % cols == 0:
                ax.set_ylabel("σ deflection / δst [-]")
        for j in range(n, rows * cols):
            axes[j // cols][j % cols].set_visible(False)
        handles, labels = axes[0][0].get_legend_handles_labels()
        right = _frame(fig, legend=labels, legend_title="surface", titles=True)
        _side_legend(fig, handles, labels, right, "surface", center=True)
    return fig


def _axle_title(j: int, n: int, load: float) -> str:
    """``axle 1 (front), 196 kN``: every panel names its axle and static load [N]."""
    where = " (front)" if j == 0 and n > 1 else " (rear)" if j == n - 1 and n > 1 else ""
    return f"axle {j + 1}{where}, {load / 1e3:.0f} kN"


def axle_grid(n_axles: int) -> tuple[int, int]:
    """(rows, columns) of the axle-force panels: two columns up to eight axles, more beyond
    so that at most four rows fit the page (a nine-axle convoy's fifth row ran over the
    footer)."""
    cols = min(n_axles, max(2, math.ceil(n_axles / 4)))
    return math.ceil(n_axles / cols), cols


def fig_axle_forces(result: CaseResult) -> Figure:
    """Axle forces / static load along the crossing at the highest speed: the deterministic
    force and the bounds deterministic ± peak_factor·σ for every rough surface; one panel
    per axle (two columns up to 8 axles, more beyond: at most four rows), each with its title,
    tick labels and the zero line below which a wheel loses contact."""
    scale, supports = _along(result)
    length = supports_of(result)[-1]
    v = _speed_order(result)[-1]
    cr = result.crossings[v]
    kappa = result.case.settings.peak_factor
    rough = _random_surfaces(result)
    offsets = result.case.vehicle.axle_offsets
    with _style():
        na = cr.n_axles
        rows, cols = axle_grid(na)
        fig = _new_figure((REPORT_SIZE[0], (2.3 if rows == 1 else 1.95) * rows + 0.35))
        axes = fig.subplots(rows, cols, squeeze=False, sharey=True)
        for j in range(na):
            ax = axes[j // cols][j % cols]
            p0 = result.statics.axle_loads[j]
            on = cr.on_span[j]
            det_full = np.where(on, cr.axle_forces[j], np.nan)
            sig_max = (_sigma(cr.variance_of(axle_force_name(j)), max(sd for _, _, sd in rough))
                       if rough else np.zeros_like(det_full))
            idx = _thin(cr.time.size, det_full + kappa * sig_max, det_full - kappa * sig_max,
                        det_full)
            xa = (cr.front[idx] - offsets[j]) / scale
            det = det_full[idx] / p0
            for k, label, sd in rough:
                sig = _sigma(result.crossing_for(v, label).variance_of(axle_force_name(j))[idx],
                             sd) / p0
                color = PALETTE[k % len(PALETTE)]
                ax.plot(xa, det + kappa * sig, color=color, linewidth=1.0,
                        label=f"± {kappa:g}σ, {label}")
                ax.plot(xa, det - kappa * sig, color=color, linewidth=0.8, linestyle="--")
            ax.plot(xa, det, color="#000000", linewidth=1.5, label="deterministic")
            ax.axhline(1.0, color="#777777", linewidth=0.7, linestyle=":")
            ax.axhline(0.0, color="#b3261e", linewidth=0.7, linestyle="-",
                       label="zero: contact lost below")
            if supports:  # the whole bridge, in metres, supports marked
                _mark_supports(ax, supports)
                ax.set_title(_axle_title(j, na, p0), pad=9)
                ax.set_xlim(0.0, length)
            else:
                ax.set_title(_axle_title(j, na, p0))
                ax.set_xlim(0.0, 1.0)
                ax.set_xticks([0.0, 0.5, 1.0], ["0", "0.5", "1"])
                ax.set_xticks([0.25, 0.75], minor=True)
            if j + cols >= na:  # no panel below
                ax.set_xlabel("axle position x [m]" if supports else "axle position / L [-]")
            if j % cols == 0:
                ax.set_ylabel("force / static [-]")
        for j in range(na, rows * cols):
            axes[j // cols][j % cols].set_visible(False)
        handles, labels = axes[0][0].get_legend_handles_labels()
        first = ["deterministic"]
        order = [labels.index(x) for x in first] + [i for i, lab in enumerate(labels)
                                                    if lab not in first]
        labels = [labels[i] for i in order]
        right = _frame(fig, legend=labels, titles=True)
        fig.subplots_adjust(wspace=0.14 if cols <= 2 else 0.3)  # room for three titles
        _side_legend(fig, [handles[i] for i in order], labels, right, center=True)
    return fig
