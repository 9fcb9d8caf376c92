"""DAF and DLC as the paper defines them (Eqs. 25-26), for any class and peak factor.

``DAF = max_t (|deterministic mid-span deflection| + kappa * sigma) / delta_st``
with ``delta_st`` the maximum static mid-span deflection under the static axle
loads (Eq. 24 superposed, maximised over position); the same with the
mid-span moment for ``daf_moment``. ``DLC_j = max_t (P_j + kappa * sigma_Pj) / P_st,j``
over the time axle j is on the span. ``sigma`` scales with ``sqrt(Sd)``, so a
:class:`~vbicheck.core.crossing.Crossing` computed once per speed serves every
class and peak factor.

Maxima of sampled histories are refined by a parabola through the largest
sample and its neighbours.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import bridge as bm
from . import vehicle as vm
from .bridge import Bridge
from .crossing import Crossing
from .vehicle import Vehicle


@dataclass(frozen=True)
class Statics:
    """Static reference values of a bridge and vehicle.

    Attributes: axle_loads [N], deflection (max static mid-span) [m],
    moment (max static mid-span) [N m].
    """

    axle_loads: tuple[float, ...]
    deflection: float
    moment: float


def statics(bridge: Bridge, vehicle: Vehicle) -> Statics:
    """Static axle loads and the maximum static mid-span deflection and moment."""
    loads = vm.static_axle_loads(vehicle)
    offsets = vehicle.axle_offsets
    return Statics(
        axle_loads=tuple(float(p) for p in loads),
        deflection=bm.static_midspan_deflection(bridge, loads, offsets),
        moment=bm.static_midspan_moment(bridge, loads, offsets),
    )


def peak(values: np.ndarray, mask: np.ndarray | None = None) -> tuple[float, int]:
    """Maximum of a sampled history, refined by a parabola; returns (value, index)."""
    v = np.asarray(values, dtype=float)
    if mask is not None:
        v = np.where(mask, v, -np.inf)
    k = int(np.argmax(v))
    best = float(v[k])
    if 0 < k < v.size - 1 and np.isfinite(v[k - 1]) and np.isfinite(v[k + 1]):
        a, b, c = v[k - 1], v[k], v[k + 1]
        denom = a - 2 * b + c
        if denom < 0:
            best = float(b - 0.25 * (a - c) ** 2 / denom)
    return best, k


@dataclass(frozen=True)
class Amplification:
    """DAF, DLC and maxima of one crossing for one roughness coefficient.

    Attributes
    ----------
    daf, daf_moment: deflection and moment DAF [-]
    dlc: one per axle, front first [-]
    max_deterministic_deflection [m], max_deterministic_moment [N m]
    max_rms_deflection [m], max_rms_moment [N m], max_rms_axle_force per axle [N]
    max_rms_body_acceleration [m/s^2]
    position_of_max_rms_deflection: front-axle position at the max RMS deflection [m]
    min_contact_force: smallest ``P_j - kappa sigma_j`` on the span, per axle [N]
    lift_off: True when any axle's ``P_j - kappa sigma_j`` drops below zero
    """

    daf: float
    daf_moment: float
    dlc: tuple[float, ...]
    max_deterministic_deflection: float
    max_deterministic_moment: float
    max_rms_deflection: float
    max_rms_moment: float
    max_rms_axle_force: tuple[float, ...]
    max_rms_body_acceleration: float
    position_of_max_rms_deflection: float
    min_contact_force: tuple[float, ...]
    lift_off: bool


def amplification(
    crossing: Crossing, ref: Statics, coefficient: float, peak_factor: float
) -> Amplification:
    """Amplification of ``crossing`` for roughness coefficient ``Sd(Omega0)`` [m^3]."""
    sig = np.sqrt(np.clip(crossing.variance, 0.0, None) * coefficient)
    det = crossing.deterministic
    kappa = peak_factor
    daf = peak(np.abs(det[0]) + kappa * sig[0])[0] / ref.deflection
    daf_m = peak(np.abs(det[1]) + kappa * sig[1])[0] / ref.moment
    na = crossing.n_axles
    dlc, rms_p, min_p = [], [], []
    for j in range(na):
        on = crossing.on_span[j]
        dlc.append(peak(det[2 + j] + kappa * sig[2 + j], on)[0] / ref.axle_loads[j])
        rms_p.append(peak(sig[2 + j], on)[0])
        min_p.append(-peak(-(det[2 + j] - kappa * sig[2 + j]), on)[0])
    rms_d, k_d = peak(sig[0])
    return Amplification(
        daf=float(daf),
        daf_moment=float(daf_m),
        dlc=tuple(float(d) for d in dlc),
        max_deterministic_deflection=peak(np.abs(det[0]))[0],
        max_deterministic_moment=peak(np.abs(det[1]))[0],
        max_rms_deflection=rms_d,
        max_rms_moment=peak(sig[1])[0],
        max_rms_axle_force=tuple(rms_p),
        max_rms_body_acceleration=peak(sig[-1])[0],
        position_of_max_rms_deflection=float(crossing.front[k_d]),
        min_contact_force=tuple(min_p),
        lift_off=bool(min(min_p) < 0.0),
    )
