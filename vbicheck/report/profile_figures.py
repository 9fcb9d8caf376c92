"""The PSD figure of ``vbicheck surface classify --plot`` (the CLI imports it; the report may).

Uses the report's figure style and writer (:mod:`vbicheck.report.figures`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..core.profile import smoothed_psd
from ..profiles.classify import LEVEL, Classification, class_bands


def psd_figure(result: Classification):
    """Narrow-band and 1/12-octave PSD of every channel, the fitted line with its
    confidence band, and the ISO 8608 class limits (w = 2)."""
    from .figures import PALETTE, _new_figure, _style

    with _style():
        fig = _new_figure((6.3, 4.2))
        ax = fig.add_subplot(1, 1, 1)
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
        ax.set_title(f"{result.profile.source}: displacement PSD (Welch, "
                     f"{result.channels[0].spectrum.segment_length:.0f} m Hann segments)",
                     fontsize=9)
        ax.legend(loc="lower left", fontsize=7)
        fig.subplots_adjust(left=0.11, right=0.955, top=0.93, bottom=0.12)
    return fig


def write_psd_plot(result: Classification, path: str | Path) -> Path:
    """Draw :func:`psd_figure` into ``path`` (.png or .svg)."""
    from .figures import save_figure

    return save_figure(psd_figure(result), path)
