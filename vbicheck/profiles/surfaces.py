"""Measured profiles and PSD tables as surfaces of a case (``[surface] profiles``, ``psd``).

Each channel of each profile gives two surfaces: ``"<file>[:channel] fit"``, the
power law fitted with ``w`` fixed at the case's waviness (same shape as the
classes, so the same random run), and ``"<file>[:channel] psd"``, the measured
spectrum as a tabulated shape (its own random run). A PSD table gives one
tabulated surface. The case hash covers every referenced file.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..core.surface import Tabulated
from ..errors import InputError


@dataclass(frozen=True)
class SurfaceFile:
    """A file a case refers to: name as written, role ("profile" | "psd"), SHA-256."""

    name: str
    role: str
    sha256: str

    def to_dict(self) -> dict:
        return {"name": self.name, "role": self.role, "sha256": self.sha256}


@dataclass(frozen=True, eq=False)
class FileSurfaces:
    """What the referenced files add to a case.

    Attributes
    ----------
    surfaces : tuple of (str, float, Tabulated or None)
        (label, Sd(Omega0) [m^3], spectrum or None) per surface.
    files : tuple of SurfaceFile
        The referenced files.
    profiles : tuple of dict
        The classification record (JSON form) of each profile.
    """

    surfaces: tuple[tuple[str, float, Tabulated | None], ...] = ()
    files: tuple[SurfaceFile, ...] = ()
    profiles: tuple[dict, ...] = field(default_factory=tuple)


def referenced_path(name: str, base: Path) -> Path:
    """Where a file name of ``[surface] profiles`` / ``psd`` points: as given when
    absolute, else relative to ``base`` (the case file's folder)."""
    p = Path(name)
    return p if p.is_absolute() else base / p


def _resolve(name: str, base: Path, key: str) -> Path:
    import os

    from ..safeio import kind_of

    p = referenced_path(name, base)
    if not p.is_file():
        try:
            kind = kind_of(os.stat(p).st_mode)
            what = kind if kind.startswith("not ") else f"is {kind}, not a regular file"
        except OSError:
            what = "no such file"
        raise InputError(f"surface.{key}: {name!r}: {what} (paths are relative to the "
                         f"case file's folder, {base})")
    return p


def _read(key: str, reader, path: Path):
    """``reader(path)`` for the case key ``key`` ("surface.profiles[0]", "surface.psd"):
    its messages name the key and repeat nothing of the file's text
    (:func:`~vbicheck.profiles.io.not_quoting`)."""
    from .io import not_quoting

    try:
        with not_quoting():
            return reader(path)
    except InputError as exc:
        raise InputError(f"{key}: {exc}") from None


def _sha(path: Path) -> str:
    """SHA-256 of a file the reader has accepted (so within its size cap), streamed."""
    with path.open("rb") as f:
        return hashlib.file_digest(f, "sha256").hexdigest()


def file_surfaces(
    profiles: list[str] | None,
    psd: str | None,
    base: Path,
    band: tuple[float, float],
    waviness: float,
    profile_band: tuple[float, float] | None = None,
) -> FileSurfaces:
    """Surfaces from ``profiles`` and a ``psd`` table (file names relative to ``base``).

    Parameters
    ----------
    profiles : list of str or None
        Profile file names.
    psd : str or None
        PSD table file name.
    base : Path
        Folder the file names are relative to.
    band : tuple of float
        The analysis band. [rad/m]
    waviness : float
        The case's power-law exponent. [-]
    profile_band : tuple of float, optional
        The fit band of the profiles (ISO 8608's 0.011 ... 2.83 by default). [cycles/m]
    """
    if not profiles and psd is None:  # most cases: no reader, estimator or fit is loaded
        return FileSurfaces()
    from ..core.profile import ISO_BAND, fit_power_law, tabulated_spectrum
    from .classify import classify
    from .io import read_profile, read_psd_table

    fit_band = tuple(profile_band) if profile_band is not None else ISO_BAND
    surfaces: list[tuple[str, float, Tabulated | None]] = []
    files: list[SurfaceFile] = []
    records: list[dict] = []
    for i, name in enumerate(profiles or []):
        path = _resolve(name, base, f"profiles[{i}]")
        prof = _read(f"surface.profiles[{i}]", read_profile, path)  # capped in size
        files.append(SurfaceFile(name, "profile", _sha(path)))
        band_name = ("surface.profile_band" if profile_band is not None else
                     "the fit band (ISO 8608's 0.011 to 2.83 cycles/m unless "
                     "surface.profile_band is given)")
        try:
            result = classify(prof, fit_band, segment=100.0, band_name=band_name)
        except InputError as exc:  # named by its case key, as the reader's messages are
            raise InputError(f"surface.profiles[{i}]: {exc}") from None
        record = {"name": name, **result.to_dict()}
        records.append(record)
        for ch, rec in zip(result.channels, record["channels"], strict=True):
            tag = name if len(result.channels) == 1 else f"{name}:{ch.name}"
            fixed = fit_power_law(ch.spectrum, fit_band, waviness)
            rec["fixed_waviness_fit"] = {"waviness": waviness, "gd_n0": fixed.gd_n0,
                                         "gd_n0_se_log": fixed.se_log_gd,
                                         "sd_omega0": fixed.sd_omega0}
            surfaces.append((f"{tag} fit", fixed.sd_omega0, None))
            tab = tabulated_spectrum(ch.spectrum, ch.fit, band, f"{tag}")
            surfaces.append((f"{tag} psd", ch.fit.sd_omega0, tab))
    if psd is not None:
        path = _resolve(psd, base, "psd")
        omega, g = _read("surface.psd", read_psd_table, path)
        files.append(SurfaceFile(psd, "psd", _sha(path)))
        scale = float(np.exp(np.interp(0.0, np.log(omega), np.log(g))))
        if not (omega[0] <= 1.0 <= omega[-1]):  # 1 rad/m outside: log-log end slopes
            scale = float(Tabulated.from_psd(omega, g, 1.0, psd).shape(np.array([1.0]))[0])
        tab = Tabulated.from_psd(omega, g, scale, psd)
        tab.check_band(band)  # while the case is read: its name in front, before computing
        surfaces.append((f"{psd} psd", scale, tab))
    return FileSurfaces(tuple(surfaces), tuple(files), tuple(records))


def case_hash(case_sha256: str, files: tuple[SurfaceFile, ...]) -> str:
    """The case hash: with no referenced files the SHA-256 of the case file's bytes
    (``case_sha256``, hex); otherwise the SHA-256 of that hex digest followed by each
    file's name and SHA-256, one per line."""
    if not files:
        return case_sha256
    text = case_sha256 + "".join(f"\n{f.name}\n{f.sha256}" for f in files)
    return hashlib.sha256(text.encode()).hexdigest()
