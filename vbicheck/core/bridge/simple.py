"""Simply supported Euler-Bernoulli beam: the closed forms.

Mode shapes ``phi_i(x) = sin(i pi x / L)`` for ``0 <= x <= L`` and zero off the
span (a wheel off the span stands on the rigid road), modal mass ``m L / 2``,
``omega_i = (i pi / L)^2 sqrt(EI / m)``. Downward deflection and sagging moment
are positive.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ...errors import PhysicsError
from .base import ModalBridge
from .effects import Effect


def check_damping(damping_ratio, modes: int | None) -> tuple[float, ...] | float:
    """Validate a damping ratio (one, or one per mode) against ``modes``; tuple-ify lists."""
    ratios = np.atleast_1d(np.asarray(damping_ratio, dtype=float))
    if not np.all(np.isfinite(ratios)) or np.any(ratios < 0) or np.any(ratios >= 1):
        raise PhysicsError(f"bridge.damping_ratio: {damping_ratio!r} must be in [0, 1)")
    if modes is not None and modes < 1:
        raise PhysicsError(f"bridge.modes: {modes!r} must be >= 1")
    if isinstance(damping_ratio, Sequence) and not isinstance(damping_ratio, str):
        out = tuple(float(r) for r in damping_ratio)
        if modes is not None and modes != len(out):
            raise PhysicsError(
                f"bridge.damping_ratio: {len(out)} values given "
                f"but bridge.modes = {modes}; give one ratio per mode"
            )
        return out
    return damping_ratio


@dataclass(frozen=True)
class Bridge(ModalBridge):
    """A simply supported beam.

    Attributes
    ----------
    span : float
        Span length L. [m]
    mass_per_length : float
        Mass per unit length m. [kg/m]
    flexural_rigidity : float
        Bending stiffness EI. [N*m^2]
    damping_ratio : float or tuple of float
        Modal damping ratio of every mode, or one ratio per mode (then its
        length fixes the number of modes). [-]
    modes : int or None
        Number of bending modes, or ``None`` to let the analysis choose it
        from the frequencies in play.
    """

    span: float
    mass_per_length: float
    flexural_rigidity: float
    damping_ratio: float | tuple[float, ...] = 0.02
    modes: int | None = None

    def __post_init__(self) -> None:
        for name in ("span", "mass_per_length", "flexural_rigidity"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise PhysicsError(f"bridge.{name}: {value!r} must be a finite number > 0")
        object.__setattr__(self, "damping_ratio", check_damping(self.damping_ratio, self.modes))

    @property
    def spans(self) -> tuple[float, ...]:
        return (float(self.span),)

    @property
    def rigidities(self) -> tuple[float, ...]:
        return (float(self.flexural_rigidity),)

    @property
    def masses(self) -> tuple[float, ...]:
        return (float(self.mass_per_length),)

    def frequencies(self, modes: int) -> np.ndarray:
        """``omega_i = (i pi / L)^2 sqrt(EI/m)``. [rad/s]"""
        i = np.arange(1, modes + 1, dtype=float)
        return (i * np.pi / self.span) ** 2 * np.sqrt(self.flexural_rigidity / self.mass_per_length)

    def modal_mass_inverse(self, modes: int) -> np.ndarray:
        """``2 / (m L)`` for every sine mode. [1/kg]"""
        return np.full(modes, 2.0 / (self.mass_per_length * self.span))

    def wavenumbers(self, modes: int) -> np.ndarray:
        """``i pi / L``. [rad/m]"""
        return np.arange(1, modes + 1, dtype=float) * np.pi / self.span

    def default_modes(self, highest_frequency: float, *, factor: float = 2.5,
                      minimum: int = 3, maximum: int = 60) -> int:
        """Number of modes whose highest frequency exceeds ``factor * highest_frequency``
        [rad/s] (``n = ceil(sqrt(target / omega_1))`` for sine modes)."""
        if self.modes is not None:
            return self.modes
        if isinstance(self.damping_ratio, tuple):
            return len(self.damping_ratio)
        omega1 = self.frequencies(1)[0]
        target = factor * max(highest_frequency, omega1)
        n = int(np.ceil(np.sqrt(target / omega1)))
        return int(min(max(n, minimum), maximum))

    def derivatives(self, x, modes: int, order: int, span: int | None = None) -> np.ndarray:
        """Derivatives of ``sin(k x)``, ``k = i pi / L``, zero off the span."""
        x = np.asarray(x, dtype=float)
        on = (x >= 0.0) & (x <= self.span)
        if order == 0:
            i = np.arange(1, modes + 1, dtype=float)
            value = np.sin(np.pi * x[..., None] * i / self.span)
        else:
            k = np.arange(1, modes + 1, dtype=float) * np.pi / self.span
            kx = x[..., None] * k
            # the derivatives of sin repeat every four orders: cos, -sin, -cos, sin (only the
            # one asked for is evaluated)
            turn = (order - 1) % 4
            sign = 1.0 if turn in (0, 3) else -1.0
            value = (np.sin(kx) if turn % 2 else np.cos(kx)) * (sign * k**order)
        return np.where(on[..., None], value, 0.0)

    def coefficients(self, effect: Effect, modes: int) -> np.ndarray:
        """Per unit modal coordinate; the moment as ``EI k^2 sin(k x)``."""
        if effect.kind == "moment":
            k = np.arange(1, modes + 1, dtype=float) * np.pi / self.span
            return (effect.sense or 1.0) * self.flexural_rigidity * k**2 * np.sin(k * effect.x)
        return super().coefficients(effect, modes)
