"""Measured road profiles: ISO 8608 displacement PSD, power-law fit, class and IRI.

Conventions (those of :mod:`.surface`, stated once): the estimate is the
**one-sided** displacement PSD ``Gd(n)`` per cycles/m [m^3 = m^2/(cycles/m)],
``n = 1/lambda``, with ``var z = int Gd dn`` over n > 0; per rad/m it is
``G(Omega) = Gd(n) / (2 pi)`` at ``Omega = 2 pi n``, since
``Gd dn = G dOmega``. The ISO 8608 fit is ``Gd(n) = Gd(n0) (n/n0)^-w`` with
``n0 = 0.1`` cycles/m.

Estimator: the profile is prewhitened (its slope, less the mean slope, which
is the linear detrend), Welch's averaged, Hann-windowed periodogram of the
slope (``scipy.signal.welch``, 50 % overlap, segments at least two of the
band's longest wavelengths) is divided by the difference filter's gain, and
the lines are grouped into 1/12-octave bands.
Each narrow-band line is ``G chi2_nu / nu`` with Welch's equivalent degrees of
freedom ``nu`` (Welch 1967, from the window's overlap correlation); only every
second line is used, since adjacent Hann lines are correlated (power
correlation 4/9; two lines apart 1/36). A band averaging m such lines has
``nu_b = m nu``; ``ln G_b`` then has mean ``ln G + psi(nu_b/2) - ln(nu_b/2)``
and variance ``psi'(nu_b/2)`` (log chi-square), which gives a weighted
log-log regression with a known error variance and so a confidence interval
for ``ln Gd(n0)`` and w from the chi-square degrees of freedom alone. The
interval is widened by the Birge ratio ``sqrt(chi2/dof)`` of the fit when the
scatter about the line exceeds what sampling explains (a profile that is not a
power law).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .surface import (
    BRIDGE_CLASSES,
    ISO_CLASSES_GD,
    ISO_REFERENCE_N0,
    Tabulated,
    iso_to_angular,
)

#: ISO 8608 classification band [cycles/m] (0.011 ... 2.83, lambda 91 m ... 0.35 m)
ISO_BAND = (0.011, 2.83)
#: Welch segments cover at least this many of the band's longest wavelengths [-]
WAVELENGTHS_PER_SEGMENT = 2.0
#: Largest RMS slope of a detrended profile that is taken as a road [-]; a
#: profile in mm read as m is a thousand times steeper.
MAX_RMS_SLOPE = 2.0


@dataclass(frozen=True, eq=False)
class Profile:
    """One longitudinal profile, uniformly sampled, one or more wheel paths.

    Attributes
    ----------
    elevation : numpy.ndarray
        Elevations, shape (n_channels, n_samples). [m]
    spacing : float
        Sample interval. [m]
    start : float
        Distance of the first sample. [m]
    channels : tuple of str
        One name per channel (e.g. "left", "right"). [-]
    source : str
        File name, for messages. [-]
    """

    elevation: np.ndarray
    spacing: float
    start: float = 0.0
    channels: tuple[str, ...] = ("elevation",)
    source: str = "profile"

    def __post_init__(self) -> None:
        z = np.atleast_2d(np.asarray(self.elevation, dtype=float))
        object.__setattr__(self, "elevation", z)
        if not (np.isfinite(self.spacing) and self.spacing > 0):
            raise InputError(f"{self.source}: sample interval {self.spacing!r} m must be > 0")
        if len(self.channels) != z.shape[0]:
            raise InputError(f"{self.source}: {z.shape[0]} channels but {len(self.channels)} names")
        if z.shape[1] < 8:
            raise InputError(f"{self.source}: {z.shape[1]} samples; a profile needs at least 8")
        bad = np.argwhere(~np.isfinite(z))
        if bad.size:
            c, i = bad[0]
            raise InputError(
                f"{self.source}: {self.channels[c]} at x = {self.distance[i]:g} m is not a "
                "number; fill or cut the drop-outs before the analysis"
            )

    @property
    def distance(self) -> np.ndarray:
        """Distance of every sample. [m]"""
        return self.start + self.spacing * np.arange(self.elevation.shape[1])

    @property
    def length(self) -> float:
        """Length covered, first to last sample. [m]"""
        return self.spacing * (self.elevation.shape[1] - 1)


@dataclass(frozen=True, eq=False)
class Spectrum:
    """Welch estimate of one channel's one-sided displacement PSD.

    Attributes
    ----------
    frequency : numpy.ndarray
        Spatial frequency n. [cycles/m]
    gd : numpy.ndarray
        Gd(n). [m^3 per cycles/m]
    dof : float
        Equivalent chi-square degrees of freedom of each line. [-]
    segment_length : float
        Segment length. [m]
    segments : int
        Number of segments averaged. [-]
    """

    frequency: np.ndarray
    gd: np.ndarray
    dof: float
    segment_length: float
    segments: int

    @property
    def omega(self) -> np.ndarray:
        """Angular spatial frequency ``2 pi n``. [rad/m]"""
        return 2.0 * np.pi * self.frequency

    @property
    def g_omega(self) -> np.ndarray:
        """The same PSD per rad/m, ``Gd(n) / (2 pi)``. [m^3 per rad/m]"""
        return self.gd / (2.0 * np.pi)


def check_band(band: tuple[float, float], spacing: float, length: float, source: str,
               name: str = "band") -> None:
    """Raise unless the profile resolves ``band``: its highest frequency below Nyquist
    ``1/(2 spacing)`` and its length at least :data:`WAVELENGTHS_PER_SEGMENT` of the
    longest wavelength ``1/band[0]`` [m].

    Parameters
    ----------
    band : tuple of float
        Band to resolve. [cycles/m]
    spacing : float
        Sample interval. [m]
    length : float
        Profile length. [m]
    source : str
        File name, for messages.
    name : str
        The band as the user gave it (``surface.profile_band``, ``--band``), for messages.
    """
    lo, hi = band
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
        raise InputError(f"{name}: [{lo!r}, {hi!r}] cycles/m must be [low, high] with "
                         "0 < low < high")
    nyq = 0.5 / spacing
    if hi > nyq * (1 + 1e-9):
        raise InputError(
            f"{name}: {hi:g} cycles/m is above the Nyquist frequency {nyq:g} cycles/m of the "
            f"{spacing:g} m sample interval of {source}; lower its upper end"
        )
    need = WAVELENGTHS_PER_SEGMENT / lo
    if length < need * (1 - 1e-9):
        raise InputError(
            f"{source}: profile is {length:g} m long, too short for the lowest wavelength "
            f"{1 / lo:.4g} m of {name} (needs at least {need:.4g} m, "
            f"{WAVELENGTHS_PER_SEGMENT:g} wavelengths); raise its lower end or measure a "
            "longer profile"
        )


def welch_dof(n_segments: int, nperseg: int) -> float:
    """Equivalent chi-square degrees of freedom of a 50 %-overlap Hann Welch estimate.

    ``nu = 2 K / (1 + 2 sum_l (1 - l/K) rho_l)`` with ``rho_l`` the squared
    normalised overlap correlation of the window at lag ``l D`` (Welch 1967,
    IEEE Trans. Audio Electroacoust. 15(2), eq. for the variance of the
    averaged periodogram). [-]
    """
    from scipy.signal import get_window

    w = get_window("hann", nperseg)
    step = nperseg - nperseg // 2
    den = float(np.sum(w * w))
    acc = 0.0
    for lag in range(1, n_segments):
        shift = lag * step
        if shift >= nperseg:
            break
        rho = (float(np.sum(w[:-shift] * w[shift:])) / den) ** 2
        acc += (1.0 - lag / n_segments) * rho
    return 2.0 * n_segments / (1.0 + 2.0 * acc)


def estimate_psd(z: np.ndarray, spacing: float, band: tuple[float, float] = ISO_BAND) -> Spectrum:
    """ISO 8608 displacement PSD of one profile channel ``z`` sampled at ``spacing``.

    Prewhitened: the slope ``(z[i+1] - z[i]) / spacing`` less its mean (the
    profile's linear trend) goes through Welch (``scipy.signal.welch``: Hann
    segments of the smallest length holding :data:`WAVELENGTHS_PER_SEGMENT`
    wavelengths of ``band[0]`` [cycles/m] (at least 8 samples, at most the
    whole profile), 50 % overlap, each segment's mean
    removed, one-sided density, so ``sum G dn = var``), and the result is
    divided by the difference filter's gain ``(2 sin(pi n spacing) / spacing)^2``.
    The slope PSD of a road is nearly white (``w = 2``), so the window's
    leakage, which biases the lowest lines of a raw ``n^-2`` spectrum by +20 %,
    is gone.

    Parameters
    ----------
    z : numpy.ndarray
        Elevations of one channel. [m]
    spacing : float
        Sample interval. [m]
    band : tuple of float
        Band; ``band[0]`` sets the Welch segment length. [cycles/m]

    Returns
    -------
    Spectrum
        The Welch estimate.
    """
    from scipy.signal import welch

    z = np.asarray(z, dtype=float)
    nper = int(np.ceil(WAVELENGTHS_PER_SEGMENT / band[0] / spacing - 1e-9))
    nper = min(max(nper, 8), z.size - 1)
    slope = np.diff(z) / spacing
    n, gs = welch(
        slope - slope.mean(), fs=1.0 / spacing, window="hann", nperseg=nper,
        noverlap=nper // 2, detrend="constant", scaling="density", return_onesided=True,
    )
    # undo the prewhitening difference: |H(n)|^2 = (2 sin(pi n dx) / dx)^2
    h2 = (2.0 * np.sin(np.pi * n * spacing) / spacing) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.where(n > 0, gs / h2, 0.0)
    step = nper - nper // 2
    k = 1 + (slope.size - nper) // step
    return Spectrum(n, g, welch_dof(k, nper), nper * spacing, k)


@dataclass(frozen=True)
class Fit:
    """Power-law fit ``Gd(n) = Gd(n0) (n/n0)^-w`` over a band, with its uncertainty.

    Attributes
    ----------
    gd_n0 : float
        Fitted ``Gd(n0)``, n0 = 0.1 cycles/m. [m^3 per cycles/m]
    waviness : float
        Fitted w. [-]
    band : tuple of float
        Fit band. [cycles/m]
    se_log_gd, se_waviness : float
        Standard errors of ``ln Gd(n0)`` and of w (sampling, times the Birge
        ratio when that exceeds 1). [-]
    correlation : float
        Correlation of the estimates of ``ln Gd(n0)`` and w. [-]
    reduced_chi2 : float
        Scatter about the line relative to sampling (about 1 for a power law). [-]
    bands : int
        Number of 1/12-octave bands in the regression. [-]
    """

    gd_n0: float
    waviness: float
    band: tuple[float, float]
    se_log_gd: float
    se_waviness: float
    correlation: float
    reduced_chi2: float
    bands: int

    def interval(self, level: float = 0.95) -> tuple[float, float]:
        """Two-sided confidence interval of ``Gd(n0)`` at ``level`` (normal in ``ln Gd``). [m^3]"""
        from scipy.stats import norm

        q = float(norm.ppf(0.5 + 0.5 * level))
        return (
            self.gd_n0 * float(np.exp(-q * self.se_log_gd)),
            self.gd_n0 * float(np.exp(q * self.se_log_gd)),
        )

    def waviness_interval(self, level: float = 0.95) -> tuple[float, float]:
        """Two-sided confidence interval of w at ``level``. [-]"""
        from scipy.stats import norm

        q = float(norm.ppf(0.5 + 0.5 * level))
        return (self.waviness - q * self.se_waviness, self.waviness + q * self.se_waviness)

    @property
    def sd_omega0(self) -> float:
        """The fitted line's ``Sd(Omega0 = 1 rad/m)`` per rad/m. [m^3]"""
        return iso_to_angular(self.gd_n0, self.waviness)

    def gd(self, n: np.ndarray) -> np.ndarray:
        """The fitted line at ``n`` [cycles/m]. [m^3 per cycles/m]"""
        return self.gd_n0 * (np.asarray(n, dtype=float) / ISO_REFERENCE_N0) ** (-self.waviness)


def _twelfth_octaves(n: np.ndarray, lo: float, hi: float):
    """1/12-octave band index of each frequency ``n`` [cycles/m] from ``lo``; the count
    of lines per band and the indices of the bands that hold any."""
    edges = np.exp(np.arange(np.log(lo), np.log(hi) + np.log(2) / 12, np.log(2) / 12))
    which = np.clip(np.searchsorted(edges, n, side="right") - 1, 0, edges.size - 1)
    counts = np.bincount(which)
    return which, counts, np.flatnonzero(counts)


#: a PSD below this everywhere in the band is round-off, no roughness [m^3]: a profile
#: read to 0.1 mm holds about 1e-10 m^3 of quantisation alone, the smoothest ISO class
#: 1e-6 (a 2 % grade with no roughness gave 2e-34)
ROUND_OFF_PSD = 1e-20


def fit_power_law(
    spec: Spectrum, band: tuple[float, float] = ISO_BAND, waviness: float | None = None
) -> Fit:
    """Weighted log-log fit of ``spec`` over ``band`` (see the module text).

    Parameters
    ----------
    spec : Spectrum
        The PSD estimate.
    band : tuple of float
        Fit band. [cycles/m]
    waviness : float, optional
        Fixes w (the ISO 8608 classification fit, and the analysis' power law) so that
        only ``Gd(n0)`` is fitted; its standard error is then 0. [-]

    Returns
    -------
    Fit
        The fit and its uncertainty.
    """
    from scipy.special import digamma, polygamma

    lo, hi = band
    idx = np.flatnonzero((spec.frequency >= lo * (1 - 1e-9)) & (spec.frequency <= hi * (1 + 1e-9)))
    idx = idx[(idx - idx[0]) % 2 == 0] if idx.size else idx
    if idx.size < 3:
        raise InputError(
            f"band: [{lo:g}, {hi:g}] cycles/m holds {idx.size} spectral lines; widen it"
        )
    n, g = spec.frequency[idx], spec.gd[idx]
    if np.any(g <= 0) or g.max() < ROUND_OFF_PSD:
        raise InputError("profile: the PSD is zero somewhere in the band, or round-off "
                         f"everywhere (below {ROUND_OFF_PSD:g} m^3): a flat, constant or "
                         "evenly inclined profile has no roughness to fit")
    which, counts, used = _twelfth_octaves(n, lo, hi)
    m = counts[used].astype(float)
    gb = np.bincount(which, weights=g)[used] / m
    nb = np.bincount(which, weights=n)[used] / m
    nu = m * spec.dof
    y = np.log(gb) - (digamma(nu / 2) - np.log(nu / 2))
    var = polygamma(1, nu / 2)
    W = 1.0 / var
    lx = np.log(nb / ISO_REFERENCE_N0)
    if waviness is None:
        X = np.column_stack([np.ones_like(nb), lx])
    else:
        X = np.ones((nb.size, 1))
        y = y + waviness * lx
    cov = np.linalg.inv(X.T @ (X * W[:, None]))
    beta = cov @ (X.T @ (W * y))
    resid = y - X @ beta
    dof_fit = max(1, used.size - X.shape[1])
    chi2 = float(np.sum(W * resid**2) / dof_fit)
    cov = cov * max(1.0, chi2)
    se = np.sqrt(np.diag(cov))
    if waviness is not None:
        beta = np.array([beta[0], -waviness])
        se = np.array([se[0], 0.0])
    corr = float(-cov[0, 1] / (se[0] * se[1])) if waviness is None else 0.0
    return Fit(
        gd_n0=float(np.exp(beta[0])),
        waviness=float(-beta[1]),
        band=(float(lo), float(hi)),
        se_log_gd=float(se[0]),
        se_waviness=float(se[1]),
        correlation=corr,
        reduced_chi2=chi2,
        bands=int(used.size),
    )


def iso_class(gd_n0: float) -> str:
    """ISO 8608 class letter "A" ... "H" of ``Gd(n0)`` [m^3] (A open below, H open above)."""
    for name, (_, hi) in ISO_CLASSES_GD.items():
        if gd_n0 < hi:
            return name.removeprefix("iso-")
    return "H"


def bridge_class(sd_omega0: float) -> str:
    """The paper's Table 1 class of ``Sd(Omega0)`` [m^3]; "beyond-poor" above its last row.

    "very-good" is open below (the table gives it no lower limit)."""
    for name, (_, hi) in BRIDGE_CLASSES.items():
        if sd_omega0 <= hi:
            return name
    return "beyond-poor"


def check_plausible(profile: Profile, *, in_case: bool = False) -> None:
    """Raise when a channel's RMS slope after detrending exceeds :data:`MAX_RMS_SLOPE`.

    The usual cause is elevations in mm read as m. ``in_case``: the profile is a file a
    case file refers to (``[surface] profiles``): the message then names the channel by
    its number, not by the file's header text, and says to state the unit in the header
    (a case file has no unit option, unlike ``vbicheck surface classify``)."""
    from scipy.signal import detrend

    for k, (name, z) in enumerate(zip(profile.channels, profile.elevation, strict=True)):
        slope = np.diff(detrend(z, type="linear")) / profile.spacing
        rms = float(np.sqrt(np.mean(slope**2)))
        if rms > MAX_RMS_SLOPE:
            who = f"elevation column {k + 1}" if in_case else name
            fix = ("state the unit in the header, e.g. 'elevation [mm]' (a case file has no "
                   "unit option)" if in_case else
                   "state the unit in the header, e.g. 'elevation [mm]', or give the unit "
                   "option")
            raise InputError(
                f"{profile.source}: {who} has an RMS slope of {rms:.3g} (elevation per "
                f"distance), not a road (at most {MAX_RMS_SLOPE:g}); are the elevations in "
                f"mm? {fix}"
            )


def smoothed_psd(spec: Spectrum, band: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """ISO-style band smoothing: the mean of all lines in each 1/12-octave band inside
    ``band``; empty bands are left out.

    Parameters
    ----------
    spec : Spectrum
        The PSD estimate.
    band : tuple of float
        Band smoothed. [cycles/m]

    Returns
    -------
    frequency : numpy.ndarray
        Band frequency (mean of its lines). [cycles/m]
    gd : numpy.ndarray
        ``Gd``. [m^3 per cycles/m]
    """
    n, g, _ = _smoothed(spec, band)
    return n, g


def _smoothed(spec: Spectrum, band: tuple[float, float]
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`smoothed_psd` and the degrees of freedom of each band's mean: those of the
    every-second lines it holds (adjacent Hann lines are correlated, two apart hardly, as
    the fit takes them), at least one line's. [-]"""
    lo, hi = band
    sel = (spec.frequency >= lo * (1 - 1e-9)) & (spec.frequency <= hi * (1 + 1e-9))
    n, g = spec.frequency[sel], spec.gd[sel]
    which, cnt, used = _twelfth_octaves(n, lo, hi)
    dof = np.ceil(cnt[used] / 2.0) * spec.dof
    return (np.bincount(which, weights=n)[used] / cnt[used],
            np.bincount(which, weights=g)[used] / cnt[used], dof)


def tabulated_spectrum(
    spec: Spectrum, fit: Fit, band: tuple[float, float], label: str
) -> Tabulated:
    """The measured PSD as a spectrum shape over the analysis ``band``.

    Inside the fit band the 1/12-octave smoothed estimate (:func:`smoothed_psd`),
    outside it (wavelengths the profile cannot resolve) the fitted line; per
    unit of the fitted ``Sd(Omega0)`` (the coefficient its result rows report).

    Parameters
    ----------
    spec : Spectrum
        The PSD estimate.
    fit : Fit
        The power-law fit.
    band : tuple of float
        The analysis band. [rad/m]
    label : str
        Where the table came from (a file name).
    """
    lo, hi = band[0] / (2 * np.pi), band[1] / (2 * np.pi)
    n_s, g_s, dof_s = _smoothed(spec, fit.band)
    keep = g_s > 0
    n_s, g_s, dof_s = n_s[keep], g_s[keep], dof_s[keep]
    below = np.geomspace(lo, fit.band[0], 4)[:-1] if lo < n_s[0] else np.empty(0)
    above = np.geomspace(fit.band[1], hi, 4)[1:] if hi > n_s[-1] else np.empty(0)
    n = np.concatenate([below, n_s, above])
    g = np.concatenate([fit.gd(below), g_s, fit.gd(above)])
    # (the fitted line's nodes: its own interval, not one line's scatter)
    dof = np.concatenate([np.full(below.size, np.inf), dof_s, np.full(above.size, np.inf)])
    n, idx = np.unique(n, return_index=True)
    tab = Tabulated.from_psd(2 * np.pi * n, g[idx] / (2 * np.pi), fit.sd_omega0, label)
    return dataclasses.replace(tab, dof=tuple(map(float, dof[idx])))
