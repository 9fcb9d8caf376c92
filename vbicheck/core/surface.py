"""Road-surface roughness: one-sided PSD in angular spatial frequency.

Convention (the classic slip in random vibration, so stated everywhere):
``G(Omega) = Sd(Omega0) * (Omega / Omega0) ** -w`` is a **one-sided** PSD per
rad/m, ``Omega0 = 1 rad/m``; the profile variance is ``int G dOmega`` over the
band only. ``Sd`` is in m^3 (= m^2 / (rad/m)).

ISO 8608 tabulates ``Gd(n0)`` per cycles/m at ``n0 = 0.1`` cycles/m; in these
units ``G(Omega) = Gd(n) / (2 pi)`` with ``n = Omega / (2 pi)``, so
``Sd(Omega0) = Gd(n0) * (2 pi n0) ** w / (2 pi)``, which is
``Gd(n0) / 15.92`` for ``w = 2`` (ISO rounds this to /16).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError

REFERENCE_FREQUENCY = 1.0  # Omega0 [rad/m]
ISO_REFERENCE_N0 = 0.1  # n0 [cycles/m]

#: The paper's Table 1 (bridge surfaces after Honda et al.), Sd(Omega0) in m^3.
#: The paper gives no lower limit for "very good"; the factor-4 pattern of the
#: other classes is used (0.125e-6). "mean" is the geometric mean of the limits.
BRIDGE_CLASSES: dict[str, tuple[float, float]] = {
    "very-good": (0.125e-6, 0.5e-6),
    "good": (0.5e-6, 2.0e-6),
    "average": (2.0e-6, 8.0e-6),
    "poor": (8.0e-6, 32.0e-6),
}

#: ISO 8608 class limits of Gd(n0) per cycles/m, n0 = 0.1 cycles/m [m^3];
#: the open ends (A lower, H upper) follow the factor-4 pattern.
ISO_CLASSES_GD: dict[str, tuple[float, float]] = {
    f"iso-{c}": (8e-6 * 4.0**i, 32e-6 * 4.0**i) for i, c in enumerate("ABCDEFGH")
}

CLASS_VALUES = ("upper", "mean", "lower")


def iso_to_angular(gd_n0: float, waviness: float = 2.0) -> float:
    """ISO 8608 ``Gd(n0)`` [m^3, per cycles/m, n0 = 0.1] as ``Sd(Omega0 = 1 rad/m)`` [m^3]."""
    return float(gd_n0) * (2.0 * np.pi * ISO_REFERENCE_N0) ** waviness / (2.0 * np.pi)


def known_classes() -> tuple[str, ...]:
    """Every class name a case file may use."""
    return ("smooth", *BRIDGE_CLASSES, *ISO_CLASSES_GD)


def class_coefficient(name: str, value: str = "upper", waviness: float = 2.0, *,
                      keys: tuple[str, str] = ("surface.classes", "surface.class_value")
                      ) -> float:
    """Roughness coefficient ``Sd(Omega0)`` of a named class. [m^3]

    ``value`` picks the class's "upper" limit (the paper), its geometric
    "mean" (the ISO convention) or its "lower" limit. ``smooth`` is 0. An unknown name or
    value is an InputError naming ``keys`` (where they were given: the case file's keys,
    or a command's options).
    """
    if value not in CLASS_VALUES:
        raise InputError(f"{keys[1]}: {value!r} is not one of {', '.join(CLASS_VALUES)}")
    if name == "smooth":
        return 0.0
    if name in BRIDGE_CLASSES:
        lo, hi = BRIDGE_CLASSES[name]
    elif name in ISO_CLASSES_GD:
        lo, hi = (iso_to_angular(v, waviness) for v in ISO_CLASSES_GD[name])
    else:
        raise InputError(
            f"{keys[0]}: {name!r} is not a known class; "
            f"use one of {', '.join(known_classes())}"
        )
    return {"upper": hi, "lower": lo, "mean": float(np.sqrt(lo * hi))}[value]


@dataclass(frozen=True)
class PowerLaw:
    """Power-law spectrum shape ``(Omega/Omega0)^-w`` per unit ``Sd(Omega0)``.

    Attributes
    ----------
    waviness : float
        Exponent w. [-]
    """

    waviness: float = 2.0

    def shape(self, omega: np.ndarray) -> np.ndarray:
        """One-sided PSD per unit coefficient at ``omega`` [rad/m]. [-]"""
        return psd(omega, 1.0, float(self.waviness))

    def describe(self) -> str:
        return f"power law, w = {self.waviness:g}"


@dataclass(frozen=True)
class Tabulated:
    """A tabulated (not power-law) one-sided PSD, stored per unit coefficient.

    The table ``G(Omega_i) = scale * values[i]`` [m^3 per rad/m] is interpolated
    linearly in log-log (exact for a power law between nodes) and extended
    beyond its ends with the slope of its end segments; :meth:`check_band`
    refuses a band the table does not cover. ``scale`` is the coefficient a
    result row reports: the table's fitted ``Sd(Omega0)`` (or any positive
    reference), so that ``sigma = sqrt(scale * variance per unit coefficient)``.

    Attributes
    ----------
    omega : tuple of float
        Nodes, increasing. [rad/m]
    values : tuple of float
        PSD per unit coefficient at the nodes, > 0. [-]
    label : str
        Where the table came from (a file name). [-]
    dof : tuple of float
        Chi-square degrees of freedom of each node's value where the table is an estimate
        from a measured profile (``inf`` for a node of the fitted line); empty for a table
        given as it is. [-]
    """

    omega: tuple[float, ...]
    values: tuple[float, ...]
    label: str = "table"
    dof: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        om = np.asarray(self.omega, dtype=float)
        va = np.asarray(self.values, dtype=float)
        if om.ndim != 1 or om.size < 2 or om.shape != va.shape:
            raise InputError(f"{self.label}: a PSD table needs at least 2 rows of (frequency, psd)")
        if not (np.all(np.isfinite(om)) and np.all(np.isfinite(va))):
            raise InputError(f"{self.label}: the PSD table holds a value that is not a number")
        if not (om[0] > 0 and np.all(np.diff(om) > 0)):
            raise InputError(f"{self.label}: PSD frequencies must be > 0 and increasing")
        if not np.all(va > 0):
            raise InputError(f"{self.label}: PSD values must be > 0 (log-log interpolation)")
        if self.dof and len(self.dof) != om.size:
            raise ValueError(f"{self.label}: {len(self.dof)} degrees of freedom for "
                             f"{om.size} nodes")  # (vbicheck's own tables: a bug, not input)

    @classmethod
    def from_psd(cls, omega: np.ndarray, g: np.ndarray, scale: float, label: str) -> Tabulated:
        """Table of ``G(Omega)`` [m^3 per rad/m] at ``omega`` [rad/m] divided by ``scale`` [m^3]."""
        if not (np.isfinite(scale) and scale > 0):
            raise InputError(f"{label}: PSD reference coefficient {scale!r} must be > 0")
        vals = np.asarray(g, dtype=float) / scale
        return cls(tuple(map(float, omega)), tuple(map(float, vals)), label)

    def shape(self, omega: np.ndarray) -> np.ndarray:
        """PSD per unit coefficient at ``omega`` [rad/m], log-log interpolated. [-]"""
        lx = np.log(np.asarray(self.omega))
        ly = np.log(np.asarray(self.values))
        q = np.log(np.asarray(omega, dtype=float))
        out = np.interp(q, lx, ly)
        lo, hi = q < lx[0], q > lx[-1]
        out[lo] = ly[0] + (q[lo] - lx[0]) * (ly[1] - ly[0]) / (lx[1] - lx[0])
        out[hi] = ly[-1] + (q[hi] - lx[-1]) * (ly[-1] - ly[-2]) / (lx[-1] - lx[-2])
        return np.exp(out)

    def dof_at(self, omega: float) -> float:
        """The degrees of freedom of the table's estimate at ``omega`` [rad/m]: the fewer
        of the two nodes the interpolation takes there (the end node beyond the table);
        ``inf`` for a table given as it is. [-]"""
        if not self.dof:
            return float("inf")
        k = int(np.searchsorted(np.asarray(self.omega), omega))
        return float(min(self.dof[max(k - 1, 0)], self.dof[min(k, len(self.dof) - 1)]))

    def check_band(self, band: tuple[float, float]) -> None:
        """Raise unless the table covers ``band`` [rad/m] (0.1 % slack for rounding)."""
        lo, hi = band
        if lo < self.omega[0] * (1 - 1e-3) or hi > self.omega[-1] * (1 + 1e-3):
            raise InputError(
                f"surface.band: [{lo:g}, {hi:g}] rad/m is not inside the PSD table "
                f"{self.label} ([{self.omega[0]:.4g}, {self.omega[-1]:.4g}] rad/m); "
                "narrow the band or extend the table"
            )

    def describe(self) -> str:
        return f"tabulated ({self.label}, {len(self.omega)} points)"


Spectrum = PowerLaw | Tabulated


@dataclass(frozen=True)
class Roughness:
    """Shape of the roughness PSD shared by every surface class of a case.

    Attributes
    ----------
    band : tuple of float
        (lowest, highest) angular spatial frequency of the PSD. [rad/m]
    waviness : float
        Exponent w of ``(Omega/Omega0)^-w``. [-]
    spectrum : Tabulated or None
        A tabulated shape instead of the power law, or None. [-]
    """

    band: tuple[float, float] = (0.06, 18.0)
    waviness: float = 2.0
    spectrum: Tabulated | None = None

    def __post_init__(self) -> None:
        lo, hi = self.band
        if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
            raise InputError(
                f"surface.band: {list(self.band)!r} must be [low, high] with 0 < low < high"
            )
        if not (np.isfinite(self.waviness) and 0 < self.waviness < 10):
            raise InputError(f"surface.waviness: {self.waviness!r} must be in (0, 10)")
        if self.spectrum is not None:
            self.spectrum.check_band(self.band)


    @property
    def shape_model(self) -> Spectrum:
        """The spectrum shape (power law of ``waviness`` unless a table is given)."""
        return self.spectrum if self.spectrum is not None else PowerLaw(self.waviness)

    def shape(self, omega: np.ndarray) -> np.ndarray:
        """One-sided PSD per unit coefficient at ``omega`` [rad/m]; times Sd gives m^3. [-]"""
        return self.shape_model.shape(omega)


def psd(omega: np.ndarray, coefficient: float, waviness: float | Spectrum = 2.0) -> np.ndarray:
    """One-sided roughness PSD ``G(Omega)`` at ``omega``.

    Parameters
    ----------
    omega : numpy.ndarray
        Angular spatial frequencies. [rad/m]
    coefficient : float
        Roughness coefficient ``Sd(Omega0)``. [m^3]
    waviness : float or Spectrum
        The power-law exponent w [-] or a spectrum shape (:class:`PowerLaw`,
        :class:`Tabulated`).

    Returns
    -------
    numpy.ndarray
        ``G(Omega)``. [m^3 = m^2/(rad/m)]
    """
    omega = np.asarray(omega, dtype=float)
    if isinstance(waviness, PowerLaw | Tabulated):
        return coefficient * waviness.shape(omega)
    return coefficient * (omega / REFERENCE_FREQUENCY) ** (-waviness)


def profile_variance(coefficient: float, roughness: Roughness) -> float:
    """Variance of the band-limited profile, ``int G dOmega`` over the band. [m^2]"""
    lo, hi = roughness.band
    w = roughness.waviness
    if abs(w - 1.0) < 1e-12:
        return coefficient * np.log(hi / lo)
    return coefficient * (hi ** (1 - w) - lo ** (1 - w)) / (1 - w)


#: Period of a synthetic profile, at least GENERATOR_PERIOD [m] and
#: GENERATOR_PERIODS profile lengths: its cosines are spaced 1/period in
#: cycles/m, so that every spectral line the profile can resolve (1/length wide)
#: sums 64 random-phase components of fixed amplitude. With 16 the scatter of a
#: fitted Gd(n0) over seeds was 10-15 % above that of a Gaussian profile; with 64
#: it matches (tests/test_profile_recovery.py).
GENERATOR_PERIOD = 1000.0
GENERATOR_PERIODS = 64
_CHUNK = 2_000_000  # elements of the (positions x frequencies) blocks of harmonic_profile


def harmonic_profile(
    x: np.ndarray, omega: np.ndarray, a_cos: np.ndarray, a_sin: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Sum of cosines ``r(x) = sum_k a_cos[k] cos(Omega_k x) - a_sin[k] sin(Omega_k x)``.

    The one profile synthesis of vbicheck (Monte Carlo, :func:`sample_profiles`,
    :func:`synthetic_profile`), computed in blocks of positions so that memory stays
    bounded.

    Parameters
    ----------
    x : numpy.ndarray
        Positions, 1-D. [m]
    omega : numpy.ndarray
        Angular spatial frequencies, shape (K,). [rad/m]
    a_cos, a_sin : numpy.ndarray
        Amplitudes, shape (K, m). [m]

    Returns
    -------
    r, dr : numpy.ndarray
        The profiles [m] and their slopes [-], each (x.size, m).
    """
    xf = np.asarray(x, dtype=float).reshape(-1)
    m = a_cos.shape[-1]
    r = np.empty((xf.size, m))
    dr = np.empty((xf.size, m))
    step = max(1, _CHUNK // max(1, omega.size))
    for i0 in range(0, xf.size, step):
        ph = np.outer(xf[i0 : i0 + step], omega)
        c, s = np.cos(ph), np.sin(ph)
        r[i0 : i0 + step] = c @ a_cos - s @ a_sin
        dr[i0 : i0 + step] = -(s * omega) @ a_cos - (c * omega) @ a_sin
    return r, dr


def sample_profiles(
    x: np.ndarray,
    omega: np.ndarray,
    weights: np.ndarray,
    waviness: float | Spectrum,
    n_samples: int,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray]:
    """Random profiles with unit coefficient as sums of cosines with random phases.

    ``r(x) = sum_k sqrt(2 G(Omega_k) dOmega_k) cos(Omega_k x + theta_k)``, theta
    uniform on [0, 2 pi); scale by ``sqrt(Sd)`` for a class.

    Parameters
    ----------
    x : numpy.ndarray
        Positions. [m]
    omega : numpy.ndarray
        Quadrature nodes of the band. [rad/m]
    weights : numpy.ndarray
        Quadrature weights of the band. [rad/m]
    waviness : float or Spectrum
        The power-law exponent w [-] or a spectrum shape.
    n_samples : int
        Number of profiles.
    rng : numpy.random.Generator
        Source of the random phases.

    Returns
    -------
    r, dr : numpy.ndarray
        The profile [m] and its slope [-], shape ``x.shape + (n_samples,)``.
    """
    spec = waviness if isinstance(waviness, PowerLaw | Tabulated) else PowerLaw(waviness)
    amp = np.sqrt(2.0 * spec.shape(omega) * weights)
    theta = rng.uniform(0.0, 2.0 * np.pi, size=(omega.size, n_samples))
    r, dr = harmonic_profile(x, omega, amp[:, None] * np.cos(theta), amp[:, None] * np.sin(theta))
    shape = np.shape(x) + (n_samples,)
    return r.reshape(shape), dr.reshape(shape)


def synthetic_profile(
    length: float,
    spacing: float,
    coefficient: float,
    spectrum: Spectrum,
    band: tuple[float, float],
    seed: int,
) -> tuple[np.ndarray, np.ndarray]:
    """A seeded road profile with a known one-sided PSD ``coefficient * spectrum.shape``.

    The cosines of :func:`sample_profiles` (ISO 8608 harmonic superposition, the Monte
    Carlo's synthesis, random phases from ``seed``) sit at the midpoints of a
    uniform grid of width ``2 pi / P`` [rad/m] from the band's lower end, with
    ``P >= max(GENERATOR_PERIODS * length, GENERATOR_PERIOD)`` a whole number of
    samples; on that grid the same sum is evaluated exactly by one inverse FFT.

    Parameters
    ----------
    length : float
        Profile length. [m]
    spacing : float
        Sample spacing. [m]
    coefficient : float
        Roughness coefficient ``Sd(Omega0)``. [m^3]
    spectrum : Spectrum
        Spectrum shape.
    band : tuple of float
        (lowest, highest) angular spatial frequency, the highest at most the Nyquist
        frequency ``pi / spacing``. [rad/m]
    seed : int
        Seed of the random phases.

    Returns
    -------
    x : numpy.ndarray
        Distance from 0. [m]
    z : numpy.ndarray
        Elevation. [m]
    """
    from scipy.fft import ifft

    if not (np.isfinite(spacing) and spacing > 0 and np.isfinite(length) and length > spacing):
        raise InputError(
            f"length {length!r} m and spacing {spacing!r} m: need length > spacing > 0"
        )
    lo, hi = band
    if not (0 < lo < hi <= np.pi / spacing * (1 + 1e-9)):
        raise InputError(
            f"band [{lo:g}, {hi:g}] rad/m must satisfy 0 < low < high <= pi/spacing "
            f"= {np.pi / spacing:.4g} rad/m (Nyquist)"
        )
    if not (np.isfinite(coefficient) and coefficient >= 0):
        raise InputError(f"roughness coefficient {coefficient!r} must be >= 0")
    omega, weights, m = generator_grid(length, spacing, band)
    n = int(round(length / spacing)) + 1
    x = spacing * np.arange(n)
    rng = np.random.default_rng(seed)
    amp = np.sqrt(2.0 * psd(omega, 1.0, spectrum) * weights)
    theta = rng.uniform(0.0, 2.0 * np.pi, size=(omega.size, 1))[:, 0]  # as sample_profiles
    spec = np.zeros(m, dtype=complex)
    spec[: omega.size] = amp * np.exp(1j * theta)
    z = (np.exp(1j * omega[0] * x) * (m * ifft(spec)[:n])).real
    return x, np.sqrt(coefficient) * z


def generator_grid(
    length: float, spacing: float, band: tuple[float, float]
) -> tuple[np.ndarray, np.ndarray, int]:
    """Nodes [rad/m], weights [rad/m] and FFT length of :func:`synthetic_profile`."""
    from scipy.fft import next_fast_len

    period = max(GENERATOR_PERIODS * length, GENERATOR_PERIOD)
    m = next_fast_len(int(np.ceil(period / spacing)))
    d_omega = 2.0 * np.pi / (m * spacing)
    lo, hi = band
    k = max(1, int(round((hi - lo) / d_omega)))
    omega = lo + d_omega * (np.arange(k) + 0.5)
    return omega, np.full(k, d_omega), m
