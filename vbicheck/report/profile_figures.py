"""The PSD figure of measured profiles: ``vbicheck surface classify --plot`` (the CLI
imports :func:`write_psd_plot`) and the report's Surface section (:func:`fig_surface_psd`).

Uses the report's figure style and writer (:mod:`vbicheck.report.figures`).
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..core.profile import smoothed_psd
from ..profiles.classify import LEVEL, Classification, class_bands

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..results import CaseResult

#: Size of one PSD panel (inches): the report's text width.
PANEL_SIZE = (6.3, 4.2)


def _draw_psd(ax: Axes, result: Classification, title: str) -> None:
    """Narrow-band and 1/12-octave PSD of every channel of ``result``, the fitted line and
    the ISO 8608 class limits (w = 2), on ``ax``."""
    from .figures import PALETTE

    lo, hi = result.band
    n_plot = np.geomspace(lo, hi, 50)
    x_lab = hi * 1.5 * 1.04  # class letters just right of the axes, at their band's middle
    for name, g_lo, g_hi in class_bands(n_plot):
        ax.plot(n_plot, g_lo, color="#b0b0b0", lw=0.6, zorder=1)
        mid = np.sqrt(g_lo[-1] * g_hi[-1]) * (x_lab / n_plot[-1]) ** -2.0
        ax.text(x_lab, mid, name, fontsize=7, color="#808080", va="center", clip_on=False)
    for i, ch in enumerate(result.channels):
        c = PALETTE[i % len(PALETTE)]
        s = ch.spectrum
        sel = (s.frequency > 0) & (s.frequency <= hi * 1.5)
        ax.loglog(s.frequency[sel], s.gd[sel], color=c, lw=0.4, alpha=0.35, zorder=2)
        nb, gb = smoothed_psd(s, result.band)
        label = ch.name if len(result.channels) > 1 else "1/12-octave"
        ax.loglog(nb, gb, "o", ms=2.5, color=c, zorder=3, label=f"{label} estimate")
        f = ch.fit
        a, b = f.interval(LEVEL)
        who = f"{ch.name} " if len(result.channels) > 1 else ""
        ax.loglog(n_plot, f.gd(n_plot), color="black" if i == 0 else c, lw=1.2, zorder=4,
                  label=(f"{who}fit: Gd(n0) = {f.gd_n0 * 1e6:.3g}e-6 m^3 "
                         f"[{a * 1e6:.3g}, {b * 1e6:.3g}], w = {f.waviness:.2f}, "
                         f"ISO {ch.iso_class}, {ch.bridge_class}"))
    ax.axvline(0.1, color="#808080", lw=0.6, ls=":")
    ax.set_xlim(lo / 1.5, hi * 1.5)
    g_all = np.concatenate([ch.spectrum.gd[(ch.spectrum.frequency >= lo)
                                           & (ch.spectrum.frequency <= hi)]
                            for ch in result.channels])
    g_all = g_all[g_all > 0]
    ax.set_ylim(np.percentile(g_all, 0.5) / 3, g_all.max() * 3)
    ax.set_xlabel("spatial frequency n [cycles/m]  (n0 = 0.1 dotted; grey: ISO 8608 "
                  "class limits A-H, w = 2)")
    ax.set_ylabel("Gd(n) [m^3], one-sided")
    ax.set_title(f"{title}: displacement PSD (Welch, "
                 f"{result.channels[0].spectrum.segment_length:.0f} m Hann segments)",
                 fontsize=9)
    ax.legend(loc="lower left", fontsize=7)


def psd_figure(result: Classification):
    """Narrow-band and 1/12-octave PSD of every channel, the fitted line with its
    confidence band, and the ISO 8608 class limits (w = 2)."""
    from .figures import _new_figure, _style

    with _style():
        fig = _new_figure(PANEL_SIZE)
        _draw_psd(fig.add_subplot(1, 1, 1), result, result.profile.source)
        fig.subplots_adjust(left=0.11, right=0.955, top=0.93, bottom=0.12)
    return fig


def write_psd_plot(result: Classification, path: str | Path) -> Path:
    """Draw :func:`psd_figure` into ``path`` (.png or .svg)."""
    from .figures import save_figure

    return save_figure(psd_figure(result), path)


def profile_classifications(result: CaseResult) -> list[tuple[str, Classification | str]]:
    """The classification of every ``[surface] profiles`` file of ``result.case``, re-read
    for the spectrum the figure draws (the case keeps only the summary records).

    Each file is read only when its bytes still have the SHA-256 the analysis recorded, and
    classified over the recorded band, so the figure shows the spectrum behind the
    reported fit. Returns (name, classification) pairs, or (name, reason) for a file that
    is gone or has changed since the analysis.
    """
    from ..errors import VbiCheckError
    from ..profiles.classify import classify
    from ..profiles.io import read_profile

    c = result.case
    base = Path(c.source).parent if c.source and c.source != "<string>" else Path.cwd()
    hashes = {f.name: f.sha256 for f in c.surface_files if f.role == "profile"}
    out: list[tuple[str, Classification | str]] = []
    for record in c.profiles:
        name = str(record["name"])
        path = Path(name) if Path(name).is_absolute() else base / name
        try:
            data = path.read_bytes()
        except OSError:
            out.append((name, "the file cannot be read any more"))
            continue
        if hashlib.sha256(data).hexdigest() != hashes.get(name):
            out.append((name, "the file has changed since the analysis"))
            continue
        try:
            cls = classify(read_profile(path), tuple(record["band"]), segment=None)
        except VbiCheckError as exc:  # pragma: no cover - it was read once already
            out.append((name, str(exc)))
            continue
        out.append((name, cls))
    return out


def fig_surface_psd(result: CaseResult) -> Figure | None:
    """The report's PSD figure: one panel per profile file (:func:`_draw_psd`); a file that
    cannot be re-read unchanged gets a panel that says so. None without profiles."""
    from .figures import _new_figure, _style

    items = profile_classifications(result)
    if not items:
        return None
    w, h = PANEL_SIZE
    with _style():
        fig = _new_figure((w, h * len(items)))
        for k, (name, cls) in enumerate(items):
            ax = fig.add_subplot(len(items), 1, k + 1)
            if isinstance(cls, str):
                ax.set_axis_off()
                ax.text(0.5, 0.5, f"{name}: PSD not drawn: {cls}", ha="center", va="center",
                        transform=ax.transAxes)
                continue
            _draw_psd(ax, cls, name)
        fig.subplots_adjust(left=0.11, right=0.955, top=1 - 0.27 / fig.get_figheight(),
                            bottom=0.5 / fig.get_figheight(), hspace=0.32)
    return fig


