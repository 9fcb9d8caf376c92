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


def class_coefficient(name: str, value: str = "upper", waviness: float = 2.0) -> float:
    """Roughness coefficient ``Sd(Omega0)`` of a named class. [m^3]

    ``value`` picks the class's "upper" limit (the paper), its geometric
    "mean" (the ISO convention) or its "lower" limit. ``smooth`` is 0.
    """
    if value not in CLASS_VALUES:
        raise InputError(f"surface.class_value: {value!r} is not one of {', '.join(CLASS_VALUES)}")
    if name == "smooth":
        return 0.0
    if name in BRIDGE_CLASSES:
        lo, hi = BRIDGE_CLASSES[name]
    elif name in ISO_CLASSES_GD:
        lo, hi = (iso_to_angular(v, waviness) for v in ISO_CLASSES_GD[name])
    else:
        raise InputError(
            f"surface.classes: {name!r} is not a known class; "
            f"use one of {', '.join(known_classes())}"
        )
    return {"upper": hi, "lower": lo, "mean": float(np.sqrt(lo * hi))}[value]


@dataclass(frozen=True)
class Roughness:
    """Shape of the roughness PSD shared by every surface class of a case.

    Attributes
    ----------
    band:
        (lowest, highest) angular spatial frequency of the PSD. [rad/m]
    waviness:
        Exponent w of ``(Omega/Omega0)^-w``. [-]
    """

    band: tuple[float, float] = (0.06, 18.0)
    waviness: float = 2.0

    def __post_init__(self) -> None:
        lo, hi = self.band
        if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
            raise InputError(
                f"surface.band: {list(self.band)!r} must be [low, high] with 0 < low < high"
            )
        if not (np.isfinite(self.waviness) and 0 < self.waviness < 10):
            raise InputError(f"surface.waviness: {self.waviness!r} must be in (0, 10)")


def psd(omega: np.ndarray, coefficient: float, waviness: float = 2.0) -> np.ndarray:
    """One-sided roughness PSD ``G(Omega)`` [m^3 = m^2/(rad/m)] at ``omega`` [rad/m]."""
    omega = np.asarray(omega, dtype=float)
    return coefficient * (omega / REFERENCE_FREQUENCY) ** (-waviness)


def profile_variance(coefficient: float, roughness: Roughness) -> float:
    """Variance of the band-limited profile, ``int G dOmega`` over the band. [m^2]"""
    lo, hi = roughness.band
    w = roughness.waviness
    if abs(w - 1.0) < 1e-12:
        return coefficient * np.log(hi / lo)
    return coefficient * (hi ** (1 - w) - lo ** (1 - w)) / (1 - w)


def sample_profiles(
    x: np.ndarray,
    omega: np.ndarray,
    weights: np.ndarray,
    waviness: float,
    n_samples: int,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray]:
    """Random profiles with unit coefficient as sums of cosines with random phases.

    ``r(x) = sum_k sqrt(2 G(Omega_k) dOmega_k) cos(Omega_k x + theta_k)``, theta
    uniform on [0, 2 pi). Returns the profile [m] and its slope [-], shape
    ``x.shape + (n_samples,)``; scale by ``sqrt(Sd)`` for a class.
    ``omega`` [rad/m] and ``weights`` [rad/m] are the quadrature of the band.
    """
    amp = np.sqrt(2.0 * psd(omega, 1.0, waviness) * weights)
    theta = rng.uniform(0.0, 2.0 * np.pi, size=(omega.size, n_samples))
    a_cos = amp[:, None] * np.cos(theta)
    a_sin = amp[:, None] * np.sin(theta)
    xf = np.asarray(x, dtype=float).reshape(-1)
    phase = np.outer(xf, omega)
    c, s = np.cos(phase), np.sin(phase)
    r = c @ a_cos - s @ a_sin
    dr = -(s * omega) @ a_cos - (c * omega) @ a_sin
    shape = np.shape(x) + (n_samples,)
    return r.reshape(shape), dr.reshape(shape)
