"""Simply supported Euler-Bernoulli beam in modal coordinates.

Mode shapes are ``phi_i(x) = sin(i*pi*x/L)`` for ``0 <= x <= L`` and zero off
the span (a wheel off the span stands on the rigid road). Downward deflection
and sagging moment are positive.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import PhysicsError


@dataclass(frozen=True)
class Bridge:
    """A simply supported beam.

    Attributes
    ----------
    span:
        Span length L. [m]
    mass_per_length:
        Mass per unit length m. [kg/m]
    flexural_rigidity:
        Bending stiffness EI. [N*m^2]
    damping_ratio:
        Modal damping ratio of every mode, or one ratio per mode (then its
        length fixes the number of modes). [-]
    modes:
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
        ratios = np.atleast_1d(np.asarray(self.damping_ratio, dtype=float))
        if not np.all(np.isfinite(ratios)) or np.any(ratios < 0) or np.any(ratios >= 1):
            raise PhysicsError(f"bridge.damping_ratio: {self.damping_ratio!r} must be in [0, 1)")
        if self.modes is not None and self.modes < 1:
            raise PhysicsError(f"bridge.modes: {self.modes!r} must be >= 1")
        if isinstance(self.damping_ratio, Sequence) and not isinstance(self.damping_ratio, str):
            object.__setattr__(self, "damping_ratio", tuple(float(r) for r in self.damping_ratio))
            if self.modes is not None and self.modes != len(self.damping_ratio):
                raise PhysicsError(
                    f"bridge.damping_ratio: {len(self.damping_ratio)} values given "
                    f"but bridge.modes = {self.modes}; give one ratio per mode"
                )


def modal_mass_inverse(bridge: Bridge) -> float:
    """Inverse modal mass ``M_n = 2 / (m L)`` of every sine mode. [1/kg]"""
    return 2.0 / (bridge.mass_per_length * bridge.span)


def natural_frequencies(bridge: Bridge, modes: int) -> np.ndarray:
    """Circular natural frequencies ``omega_i = (i pi / L)^2 sqrt(EI/m)``. [rad/s]"""
    i = np.arange(1, modes + 1, dtype=float)
    return (i * np.pi / bridge.span) ** 2 * np.sqrt(
        bridge.flexural_rigidity / bridge.mass_per_length
    )


def damping_ratios(bridge: Bridge, modes: int) -> np.ndarray:
    """Damping ratio of each of the first ``modes`` modes. [-]"""
    ratios = np.atleast_1d(np.asarray(bridge.damping_ratio, dtype=float))
    if ratios.size == 1:
        return np.full(modes, float(ratios[0]))
    if ratios.size < modes:
        raise PhysicsError(f"bridge.damping_ratio: {ratios.size} values given for {modes} modes")
    return ratios[:modes]


def default_modes(
    bridge: Bridge,
    highest_frequency: float,
    *,
    factor: float = 2.5,
    minimum: int = 3,
    maximum: int = 60,
) -> int:
    """Number of modes whose highest frequency exceeds ``factor * highest_frequency``.

    ``highest_frequency`` is the highest circular frequency the loads bring
    into play (the vehicle's highest mode). [rad/s]
    """
    if bridge.modes is not None:
        return bridge.modes
    if isinstance(bridge.damping_ratio, tuple):
        return len(bridge.damping_ratio)
    omega1 = natural_frequencies(bridge, 1)[0]
    target = factor * max(highest_frequency, omega1)
    n = int(np.ceil(np.sqrt(target / omega1)))
    return int(min(max(n, minimum), maximum))


def mode_shapes(bridge: Bridge, x: np.ndarray, modes: int) -> np.ndarray:
    """Mode shapes at positions ``x`` (zero off the span). Shape ``x.shape + (modes,)``. [-]"""
    x = np.asarray(x, dtype=float)
    i = np.arange(1, modes + 1, dtype=float)
    on = (x >= 0.0) & (x <= bridge.span)
    return np.where(on[..., None], np.sin(np.pi * x[..., None] * i / bridge.span), 0.0)


def mode_slopes(bridge: Bridge, x: np.ndarray, modes: int) -> np.ndarray:
    """Slopes ``d phi_i / dx`` at ``x`` (zero off the span). [1/m]"""
    x = np.asarray(x, dtype=float)
    k = np.arange(1, modes + 1, dtype=float) * np.pi / bridge.span
    on = (x >= 0.0) & (x <= bridge.span)
    return np.where(on[..., None], k * np.cos(x[..., None] * k), 0.0)


def modal_curvature_moment(bridge: Bridge, x: float, modes: int) -> np.ndarray:
    """Sagging moment per unit modal coordinate, ``EI (i pi/L)^2 sin(i pi x/L)``. [N*m/m]"""
    k = np.arange(1, modes + 1, dtype=float) * np.pi / bridge.span
    return bridge.flexural_rigidity * k**2 * np.sin(k * x)


def midspan_deflection_influence(bridge: Bridge, x: np.ndarray) -> np.ndarray:
    """Exact static mid-span deflection per unit downward force at ``x``. [m/N]

    The paper's Eq. (24): for a load at distance ``b <= L/2`` from the nearer
    support, ``delta = b (3 L^2 - 4 b^2) / (48 EI)``; zero off the span.
    """
    x = np.asarray(x, dtype=float)
    L = bridge.span
    b = np.minimum(x, L - x)
    on = (x >= 0.0) & (x <= L)
    return np.where(on, b * (3.0 * L**2 - 4.0 * b**2) / (48.0 * bridge.flexural_rigidity), 0.0)


def midspan_moment_influence(bridge: Bridge, x: np.ndarray) -> np.ndarray:
    """Exact static mid-span bending moment per unit downward force at ``x``. [m]"""
    x = np.asarray(x, dtype=float)
    L = bridge.span
    b = np.minimum(x, L - x)
    on = (x >= 0.0) & (x <= L)
    return np.where(on, b / 2.0, 0.0)


def _max_static(
    bridge: Bridge, influence, loads: Sequence[float], offsets: Sequence[float]
) -> float:
    loads_a = np.asarray(loads, dtype=float)
    offsets_a = np.asarray(offsets, dtype=float)
    L = bridge.span
    # The maximum of a sum of piecewise-cubic influence lines lies at a kink
    # (an axle at mid-span or at a support) or at a stationary point; a fine
    # scan plus a bounded refinement finds it to round-off.
    front = np.linspace(0.0, L + offsets_a.max(), 4001)
    values = (influence(bridge, front[:, None] - offsets_a[None, :]) * loads_a).sum(axis=1)
    k = int(np.argmax(values))
    from scipy.optimize import minimize_scalar

    lo, hi = front[max(k - 1, 0)], front[min(k + 1, front.size - 1)]
    res = minimize_scalar(
        lambda s: -(influence(bridge, s - offsets_a) * loads_a).sum(),
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-10 * L},
    )
    candidates = [values[k], -res.fun]
    # kinks: each axle exactly at mid-span
    for d in offsets_a:
        candidates.append(float((influence(bridge, L / 2 + d - offsets_a) * loads_a).sum()))
    return float(max(candidates))


def static_midspan_deflection(
    bridge: Bridge, loads: Sequence[float], offsets: Sequence[float]
) -> float:
    """Maximum static mid-span deflection under axle ``loads`` [N] at ``offsets`` [m]
    behind the front axle, over all vehicle positions (Eq. 24 superposed). [m]"""
    return _max_static(bridge, midspan_deflection_influence, loads, offsets)


def static_midspan_moment(
    bridge: Bridge, loads: Sequence[float], offsets: Sequence[float]
) -> float:
    """Maximum static mid-span sagging moment under the axle loads over all positions. [N*m]"""
    return _max_static(bridge, midspan_moment_influence, loads, offsets)
