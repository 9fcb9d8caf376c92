"""Classification of a measured profile: PSD, fit, ISO 8608 and bridge class, IRI.

The one summary that ``vbicheck surface classify``, the case loader and the
report read; it computes nothing of its own beyond calling the core.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core import iri as iri_mod
from ..core.profile import (
    ISO_BAND,
    Fit,
    Profile,
    Spectrum,
    bridge_class,
    check_band,
    estimate_psd,
    fit_power_law,
    iso_class,
)
from ..errors import InputError

#: confidence level of the reported intervals [-]
LEVEL = 0.95


@dataclass(frozen=True, eq=False)
class ChannelResult:
    """Spectrum, fit, classes and IRI of one wheel path."""

    name: str
    spectrum: Spectrum
    fit: Fit
    iso_class: str
    bridge_class: str
    iri: iri_mod.IRIResult

    def to_dict(self) -> dict:
        f = self.fit
        lo, hi = f.interval(LEVEL)
        wlo, whi = f.waviness_interval(LEVEL)
        return {
            "channel": self.name,
            "gd_n0": f.gd_n0,
            "gd_n0_interval": [lo, hi],
            "gd_n0_se_log": f.se_log_gd,
            "waviness": f.waviness,
            "waviness_interval": [wlo, whi],
            "confidence": LEVEL,
            "sd_omega0": f.sd_omega0,
            "reduced_chi2": f.reduced_chi2,
            "iso_class": self.iso_class,
            "bridge_class": self.bridge_class,
            "iri": self.iri.overall,
            "iri_moving_average": self.iri.moving_average,
            "segments": [
                {"start": float(a), "end": float(b), "iri": float(v)}
                for a, b, v in zip(self.iri.starts, self.iri.ends, self.iri.values, strict=True)
            ],
            "welch": {
                "segment_length": self.spectrum.segment_length,
                "segments": self.spectrum.segments,
                "dof": self.spectrum.dof,
            },
        }


@dataclass(frozen=True, eq=False)
class Classification:
    """All channels of one profile file.

    Attributes
    ----------
    profile : Profile
        The profile.
    band : tuple of float
        Band of the fit. [cycles/m]
    segment : float or None
        Segment of the IRI table (None: one segment). [m]
    channels : tuple of ChannelResult
        One result per channel.
    """

    profile: Profile
    band: tuple[float, float]
    segment: float | None
    channels: tuple[ChannelResult, ...]

    def to_dict(self) -> dict:
        """JSON form; the first channel's figures also at the top level (interface.md 4)."""
        first = self.channels[0].to_dict()
        p = self.profile
        return {
            "file": p.source,
            "spacing": p.spacing,
            "length": p.length,
            "band": list(self.band),
            "n0": 0.1,
            **{k: v for k, v in first.items() if k != "channel"},
            "channels": [c.to_dict() for c in self.channels],
        }


def classify(
    profile: Profile,
    band: tuple[float, float] = ISO_BAND,
    segment: float | None = 100.0,
    moving_average: bool = True,
    band_name: str = "band",
) -> Classification:
    """Classify every channel of ``profile`` over ``band`` [cycles/m]; IRI per ``segment`` [m].
    ``band_name``: the band as the user gave it, for messages."""
    check_band(band, profile.spacing, profile.length, profile.source, band_name)
    out = []
    for name, z in zip(profile.channels, profile.elevation, strict=True):
        spec = estimate_psd(z, profile.spacing, band)
        try:
            fit = fit_power_law(spec, band)
        except InputError as exc:  # "profile: ..." names the file it is about
            text = str(exc)
            if profile.source and text.startswith("profile: "):
                where = profile.source if len(profile.channels) == 1 else \
                    f"{profile.source} ({name})"
                raise InputError(f"{where}: {text.removeprefix('profile: ')}") from None
            raise
        seg = segment if segment is not None and segment < profile.length else None
        r = iri_mod.iri(z, profile.spacing, seg, profile.start, moving_average)
        out.append(
            ChannelResult(name, spec, fit, iso_class(fit.gd_n0), bridge_class(fit.sd_omega0), r)
        )
    return Classification(profile, (float(band[0]), float(band[1])), segment, tuple(out))


def class_bands(n: np.ndarray) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """ISO 8608 class limits as lines over ``n`` (for the plot), at w = 2.

    Parameters
    ----------
    n : numpy.ndarray
        Spatial frequencies. [cycles/m]

    Returns
    -------
    list of (str, numpy.ndarray, numpy.ndarray)
        Per class: name, lower and upper ``Gd``. [m^3]
    """
    from ..core.surface import ISO_CLASSES_GD, ISO_REFERENCE_N0

    scale = (np.asarray(n) / ISO_REFERENCE_N0) ** -2.0
    return [(k.removeprefix("iso-"), lo * scale, hi * scale) for k, (lo, hi) in
            ISO_CLASSES_GD.items()]
