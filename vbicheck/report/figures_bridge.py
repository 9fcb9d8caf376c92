"""Report figures of a bridge with named load effects: elevation, mode shapes, DAF per effect.

Drawn only for a result with the load-effect section
(:func:`.bridge_context.has_effect_section`): the elevation with its supports and the
sections where effects are taken, the shapes of the modes the analysis used (from the
bridge model, ``bridge.shapes(x, modes)``), and the DAF of every effect against speed.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure

from .bridge_context import effect_names, effect_position, spans_of, supports_of
from .figures import LINESTYLES, MARKERS, PALETTE, REPORT_SIZE, _frame, _new_figure, _style
from .labels import MAX_SHAPES
from .numbers import general
from .records import roughest_valid_surface, speeds_in_kmh

if TYPE_CHECKING:  # pragma: no cover
    from ..results import CaseResult



_KINDS = ("deflection", "moment", "shear", "reaction")
_KIND_TEXT = {"deflection": "deflection", "moment": "bending moment", "shear": "shear",
              "reaction": "reaction"}


def _short(name: str) -> str:
    """A compact effect label for a figure: ``M S2`` (support 2), ``δ 1`` (span 1), ``V S1``,
    ``R S3``, ``M x=12.5``."""
    kind, _, place = name.partition(":")
    sym = {"deflection": "δ", "moment": "M", "shear": "V", "reaction": "R"}.get(kind, kind)
    if place.startswith("span-"):
        return f"{sym} span {place[5:]}"
    if place.startswith("support-"):
        return f"{sym} S{place[8:]}"
    return f"{sym} {place}" if place else sym


def fig_bridge_elevation(result: CaseResult) -> Figure:
    """The bridge in elevation: the beam, a triangle per support (numbered 1 ... n+1), each
    span's length, and a tick with its label at every section where an effect is taken."""
    supports = supports_of(result)
    spans = spans_of(result)
    length = supports[-1]
    names = effect_names(result)
    with _style():
        fig = _new_figure((REPORT_SIZE[0], 1.7))
        ax = fig.add_subplot()
        ax.plot([0.0, length], [0.0, 0.0], color="#222222", linewidth=2.4,
                solid_capstyle="butt")
        for k, x in enumerate(supports, start=1):
            ax.plot([x], [-0.05], marker="^", markersize=9, color="#555555", linestyle="none")
            ax.text(x, -0.2, f"support {k}", ha="center", va="top", fontsize=6.8)
        for j, s in enumerate(spans):
            mid = 0.5 * (supports[j] + supports[j + 1])
            ax.text(mid, -0.2, f"span {j + 1}: {general(s, 4)} m", ha="center", va="top",
                    fontsize=7.2, color="#0b3d63")
        places: dict[float, list[str]] = {}
        for name in names:
            x = effect_position(name, supports)
            if x is not None:
                places.setdefault(round(x, 6), []).append(_short(name))
        for x, labels in sorted(places.items()):
            ax.plot([x, x], [0.03, 0.16], color="#D55E00", linewidth=1.0)
            ax.text(x, 0.19, "\n".join(labels), ha="center", va="bottom", fontsize=6.2,
                    color="#8c3a00", linespacing=1.05)
        ax.set_xlim(-0.03 * length, 1.03 * length)
        n_lines = max((len(v) for v in places.values()), default=1)
        ax.set_ylim(-0.45, 0.3 + 0.13 * n_lines)
        ax.set_axis_off()
        fig.subplots_adjust(left=0.02, right=0.98, bottom=0.02, top=0.98)
    return fig


def _shapes(result: CaseResult, x: np.ndarray, modes: int) -> np.ndarray | None:
    bridge = result.case.bridge
    shapes = getattr(bridge, "shapes", None)
    if shapes is None:
        return None
    return np.asarray(shapes(x, modes), dtype=float)


def fig_mode_shapes(result: CaseResult) -> Figure | None:
    """The shapes of the modes the analysis used (at most :data:`MAX_SHAPES`), each scaled to
    a largest magnitude of 1, with its natural frequency; supports as dotted lines."""
    supports = supports_of(result)
    length = supports[-1]
    modes = min(int(result.resolution.modes), MAX_SHAPES)
    x = np.linspace(0.0, length, 401)
    phi = _shapes(result, x, modes)
    if phi is None or phi.shape != (x.size, modes):
        return None
    freqs = list(result.bridge_frequencies)
    with _style():
        cols = 2 if modes > 1 else 1
        rows = math.ceil(modes / cols)
        fig = _new_figure((REPORT_SIZE[0], 0.95 * rows + 0.55))
        axes = fig.subplots(rows, cols, squeeze=False, sharex=True)
        for i in range(modes):
            ax = axes[i // cols][i % cols]
            y = phi[:, i]
            peak = float(np.max(np.abs(y))) or 1.0
            ax.plot(x, y / peak, color=PALETTE[i % 7], linewidth=1.2)  # not the pale yellow
            for s in supports:
                ax.axvline(s, color="#999999", linewidth=0.6, linestyle=":")
            ax.axhline(0.0, color="#777777", linewidth=0.5)
            f = f", {freqs[i]:.2f} Hz" if i < len(freqs) else ""
            ax.set_title(f"mode {i + 1}{f}", fontsize=7.5, pad=2)
            ax.set_ylim(-1.15, 1.15)
            ax.set_yticks([-1, 0, 1])
            if i + cols >= modes:
                ax.set_xlabel("x [m]")
                ax.xaxis.set_tick_params(labelbottom=True)
        for j in range(modes, rows * cols):
            axes[j // cols][j % cols].set_visible(False)
        _frame(fig, titles=True)
        fig.subplots_adjust(wspace=0.18)
    return fig


def fig_effect_daf_speed(result: CaseResult) -> Figure | None:
    """DAF of every effect against speed on the roughest class without lift-off: one panel
    per effect kind, one line per effect."""
    names = effect_names(result)
    if not names:
        return None
    surface = roughest_valid_surface(result)
    rows = sorted((r for r in result.rows if r.surface == surface), key=lambda r: r.speed)
    kinds = [k for k in _KINDS if any(n.startswith(k + ":") for n in names)]
    kmh = speeds_in_kmh(result.case)
    with _style():
        cols = min(len(kinds), 2)
        nrows = math.ceil(len(kinds) / cols)
        fig = _new_figure((REPORT_SIZE[0], 2.1 * nrows + 0.5))
        axes = fig.subplots(nrows, cols, squeeze=False, sharex=True)
        for i, kind in enumerate(kinds):
            ax = axes[i // cols][i % cols]
            mine = [n for n in names if n.startswith(kind + ":")]
            handles = []
            for k, name in enumerate(mine):
                xs = np.array([r.speed for r in rows])
                ys = np.array([float(r.effects[name].daf) for r in rows])
                line = ax.plot(xs, ys, color=PALETTE[k % len(PALETTE)],
                               linestyle=LINESTYLES[(k // len(PALETTE)) % len(LINESTYLES)],
                               marker=MARKERS[k % len(MARKERS)], markersize=3.5,
                               linewidth=1.1)[0]
                handles.append(line)
            ax.set_title(_KIND_TEXT[kind], fontsize=8, pad=2)
            labs = [_short(n) for n in mine]
            ax.legend(handles, labs, fontsize=6.5, ncols=1 if len(labs) <= 4 else 2,
                      loc="best", frameon=True, framealpha=0.85, edgecolor="#cccccc",
                      handlelength=1.6, borderpad=0.3, labelspacing=0.25)
            if i % cols == 0:
                ax.set_ylabel("DAF [-]")
            if i + cols >= len(kinds):
                ax.set_xlabel("speed [m/s]" + (" (×3.6 = km/h)" if kmh else ""))
                ax.xaxis.set_tick_params(labelbottom=True)
        for j in range(len(kinds), nrows * cols):
            axes[j // cols][j % cols].set_visible(False)
        _frame(fig, titles=True)  # (the caption names the surface class: a label in the
        fig.subplots_adjust(wspace=0.22)  # corner ran into the x-axis label, a tester saw)
    return fig


__all__ = ["MAX_SHAPES", "fig_bridge_elevation", "fig_effect_daf_speed", "fig_mode_shapes"]
