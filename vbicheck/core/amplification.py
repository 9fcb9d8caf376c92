"""DAF and DLC as the paper defines them (Eqs. 25-26), for every load effect, class and peak factor.

For each effect ``e`` (deflection, moment, shear or reaction at a section, see
:mod:`.bridge.effects`):
``DAF_e = max_t (deterministic_e + kappa * sigma_e) / static_e`` with the
deterministic history and ``static_e`` (the maximum over vehicle positions under the
static axle loads, from the exact influence line) both in the effect's design sense (a
hogging moment as hogging): the paper's ``|deterministic|`` for its mid-span
deflection, whose history has one sign, and never the opposite sense's extreme of an
effect whose history changes sign (a short end span's mid-span moment hogs under loads
on the next span; that sense is the effect of a user section there). ``daf`` and
``daf_moment`` are those of ``deflection:span-1`` and ``moment:span-1`` (the paper's
mid-span deflection and moment on a simple span).
``DLC_j = max_t (P_j + kappa * sigma_Pj) / P_st,j`` over the time axle j is on the
bridge. ``sigma`` scales with ``sqrt(Sd)``, so a
:class:`~vbicheck.core.crossing.Crossing` computed once per speed serves every
class and peak factor; a :class:`Histories` prepares it once for all of them (what does
not depend on Sd) and gives the DAFs alone where no more is needed (the companion runs
of the error estimate).

Maxima of sampled histories are refined by a parabola through the largest
sample and its neighbours.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from . import vehicle as vm
from .bridge import static_effect
from .coupled import BODY_ACCELERATION, axle_force_name
from .crossing import Crossing
from .model import Model

DEFLECTION, MOMENT = "deflection:span-1", "moment:span-1"


@dataclass(frozen=True)
class Statics:
    """Static reference values of a bridge and vehicle.

    Attributes
    ----------
    axle_loads : tuple of float
        Static axle loads, front first. [N]
    deflection, moment : float
        Maximum static mid-span deflection [m] and sagging moment [N m] of span 1.
    effects : dict
        Effect name -> maximum static value in its design sense (m, N m or N).
    units : dict
        Effect name -> SI unit.
    opposite : dict
        Effect name -> maximum static value in the opposite sense (a sagging moment's
        hogging extreme), for the effects of a continuous bridge whose opposite sense is
        the larger (none else; a simple span's effects have one sign under downward
        loads). [m, N m or N]
    """

    axle_loads: tuple[float, ...]
    deflection: float
    moment: float
    effects: dict[str, float] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)
    opposite: dict[str, float] = field(default_factory=dict)


def statics(model, vehicle=None) -> Statics:
    """Static axle loads and the static reference of every effect of ``model``.

    ``statics(bridge, vehicle)`` is accepted for the default effects of a bridge.
    """
    if vehicle is not None:
        model = Model(model, vehicle)
    loads = vm.static_axle_loads(model.vehicle)
    offsets = model.vehicle.axle_offsets
    values = {e.name: static_effect(model.bridge, e, loads, offsets) for e in model.effects}
    opposite = {}
    if model.bridge.n_spans > 1:
        for e in model.effects:
            other = static_effect(model.bridge, e.oriented(-(e.sense or 1.0)), loads, offsets)
            if other > values[e.name] * (1.0 + 1e-9):
                opposite[e.name] = float(other)
    return Statics(
        axle_loads=tuple(float(p) for p in loads),
        deflection=values[DEFLECTION],
        moment=values[MOMENT],
        effects=values,
        units={e.name: e.unit for e in model.effects},
        opposite=opposite,
    )


def peaks(
    values: np.ndarray, mask: np.ndarray | None = None, jumps: np.ndarray | None = None,
    jump_rows: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Maximum of each row of sampled histories ``values`` (rows, samples), refined by a
    parabola through the largest sample and its neighbours; returns (values, indices),
    one per row.

    ``mask`` (same shape): samples that count. ``jumps``: sample indices where a history
    may jump (no parabola across them), for the rows ``jump_rows`` (boolean, one per row;
    None: every row).
    """
    v = np.asarray(values, dtype=float)
    if mask is not None:
        v = np.where(mask, v, -np.inf)
    rows, n = v.shape
    k = np.argmax(v, axis=1)
    r = np.arange(rows)
    b = v[r, k]
    a = v[r, np.maximum(k - 1, 0)]
    c = v[r, np.minimum(k + 1, n - 1)]
    smooth = (k > 0) & (k < n - 1) & np.isfinite(a) & np.isfinite(c)
    if jumps is not None and np.size(jumps):
        near = np.any(np.abs(np.asarray(jumps)[None, :] - k[:, None]) <= 1, axis=1)
        smooth &= ~(near if jump_rows is None else near & np.asarray(jump_rows, dtype=bool))
    denom = a - 2 * b + c
    ok = smooth & (denom < 0)
    best = b.copy()
    # vertex of the parabola through (-1, a), (0, b), (1, c)
    best[ok] = b[ok] - (a[ok] - c[ok]) ** 2 / (8.0 * denom[ok])
    return best, k


def peak(
    values: np.ndarray, mask: np.ndarray | None = None, jumps: np.ndarray | None = None
) -> tuple[float, int]:
    """Maximum of a sampled history, refined by a parabola; returns (value, index)
    (:func:`peaks` of one row).

    ``jumps``: sample indices where the history may jump (no parabola across them).
    """
    best, k = peaks(np.asarray(values, dtype=float)[None, :],
                    None if mask is None else np.asarray(mask)[None, :], jumps)
    return float(best[0]), int(k[0])


@dataclass(frozen=True)
class EffectResult:
    """Amplification of one load effect.

    Attributes
    ----------
    daf : float
        ``max_t (deterministic + kappa sigma) / static``, in the effect's sense. [-]
    static : float
        Static reference (maximum over positions, in the effect's sense). [m, N m or N]
    max_deterministic : float
        Maximum of the deterministic history in the effect's sense. [same unit]
    max_rms : float
        Maximum RMS (sigma) of the random part. [same unit]
    error : float or None
        Estimated numerical error (absolute) of ``daf``, when estimated. [-]
    error_modes : float or None
        The part of ``error`` that is the mode truncation measured alone (the two
        mode-truncation companions, modes fewer and modes more, their differences added),
        when they were run. [-]
    error_step : float or None
        The part of ``error`` that is the time step measured alone (the time-step
        companion), when it was run. [-]
    """

    daf: float
    static: float
    max_deterministic: float
    max_rms: float
    error: float | None = None
    error_modes: float | None = None
    error_step: float | None = None

    def to_dict(self) -> dict:
        d = {
            "daf": self.daf,
            "static": self.static,
            "max_deterministic": self.max_deterministic,
            "max_rms": self.max_rms,
        }
        if self.error is not None:
            d["error"] = self.error
        if self.error_modes is not None:
            d["error_modes"] = self.error_modes
        if self.error_step is not None:
            d["error_step"] = self.error_step
        return d


@dataclass(frozen=True)
class Amplification:
    """DAF, DLC and maxima of one crossing for one roughness coefficient.

    Attributes
    ----------
    daf, daf_moment : float
        DAF of ``deflection:span-1`` and ``moment:span-1``. [-]
    dlc : tuple of float
        One per axle, front first. [-]
    max_deterministic_deflection : float
        Maximum deterministic deflection of span 1. [m]
    max_deterministic_moment : float
        Maximum deterministic moment of span 1. [N m]
    max_rms_deflection : float
        Maximum RMS deflection of span 1. [m]
    max_rms_moment : float
        Maximum RMS moment of span 1. [N m]
    max_rms_axle_force : tuple of float
        Maximum RMS axle force, per axle. [N]
    max_rms_body_acceleration : float
        Maximum RMS body acceleration. [m/s^2]
    position_of_max_rms_deflection : float
        Front-axle position at the max RMS deflection. [m]
    min_contact_force : tuple of float
        Smallest ``P_j - kappa sigma_j`` on the bridge, per axle. [N]
    lift_off : bool
        True when any axle's ``P_j - kappa sigma_j`` drops below zero.
    effects : mapping of str to EffectResult
        Effect name -> :class:`EffectResult`, every effect of the model.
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
    effects: Mapping[str, EffectResult] = field(default_factory=dict)


def _clipped(variance: np.ndarray) -> np.ndarray:
    """``variance`` (a copy, changed in place) clipped at 0 (round-off can make it negative)."""
    return np.clip(variance, 0.0, None, out=variance)


def _sigma(variance: np.ndarray, coefficient: float) -> np.ndarray:
    """RMS ``sqrt(variance * coefficient)``, in one new array."""
    out = variance * coefficient
    return np.sqrt(out, out=out)


class Histories:
    """What the amplification of one crossing takes that does not depend on the roughness
    coefficient: the rows of every effect and axle, the variance per unit Sd clipped at 0,
    the maximum deterministic values; one per crossing serves every class and peak factor
    (:meth:`amplification`, and :meth:`dafs` and :meth:`dlc` alone for the companion runs
    of the error estimate, which need no more). ``crossing`` and ``ref`` as in
    :func:`amplification`.
    """

    def __init__(self, crossing: Crossing, ref: Statics):
        self.crossing, self.ref = crossing, ref
        self.names = list(ref.effects)
        rows = [crossing.row(name) for name in self.names]
        # in the effect's design sense (the histories' sign convention, e.g. a support's
        # hogging moment positive), as its static reference: never the opposite sense's
        # extreme, which a short end span's mid-span moment reaches under loads on the
        # next span
        self.det = crossing.deterministic[rows]
        self.var = _clipped(crossing.variance[rows])  # [unit^2 / m^3]
        self.static = np.array(list(ref.effects.values()), dtype=float)
        # shears and reactions jump as an axle passes a support
        jumpy = np.array([name.startswith(("shear:", "reaction:")) for name in self.names],
                         dtype=bool)
        self.jumps = {"jumps": crossing.events if np.any(jumpy) else None, "jump_rows": jumpy}

    @cached_property
    def _axles(self) -> tuple[np.ndarray, np.ndarray]:
        """The axles' deterministic force histories [N] and variance per unit Sd clipped at
        0 [N^2 / m^3] (only the analysis and the coarse companion take the DLC)."""
        c = self.crossing
        axles = [c.row(axle_force_name(j)) for j in range(c.n_axles)]
        return c.deterministic[axles], _clipped(c.variance[axles])

    def _daf_values(self, coefficient: float, kappa: float,
                    sig: np.ndarray | None = None) -> np.ndarray:
        """DAF of every effect (``names`` order); ``sig``: the effects' RMS histories when
        computed already. [-]"""
        # det + kappa sig, in one buffer (large histories: a new array per operation costs
        # more than the arithmetic)
        if sig is None:
            top = _sigma(self.var, coefficient)
            top *= kappa
        else:
            top = kappa * sig
        top += self.det
        return peaks(top, **self.jumps)[0] / self.static

    def dafs(self, coefficient: float, peak_factor: float) -> dict[str, float]:
        """Effect name -> DAF for roughness coefficient ``Sd(Omega0)`` [m^3] and peak
        factor kappa [-]: :attr:`EffectResult.daf` of :meth:`amplification`. [-]"""
        values = self._daf_values(coefficient, peak_factor)
        return {name: float(x) for name, x in zip(self.names, values, strict=True)}

    def dlc(self, coefficient: float, peak_factor: float,
            p_sig: np.ndarray | None = None) -> tuple[float, ...]:
        """DLC of every axle, front first (:attr:`Amplification.dlc`), for roughness
        coefficient ``Sd(Omega0)`` [m^3] and peak factor kappa [-]; ``p_sig``: the axles'
        RMS histories when computed already. [-]"""
        p_det, p_var = self._axles
        if p_sig is None:
            p_sig = _sigma(p_var, coefficient)
        top = peaks(p_det + peak_factor * p_sig, self.crossing.on_span)[0]
        return tuple(float(x) for x in top / np.asarray(self.ref.axle_loads))

    @cached_property
    def max_deterministic(self) -> np.ndarray:
        """Maximum deterministic value of every effect (``names`` order), in its sense."""
        return peaks(self.det, **self.jumps)[0]

    def amplification(self, coefficient: float, peak_factor: float) -> Amplification:
        """Amplification for roughness coefficient ``Sd(Omega0)`` [m^3] and peak factor
        kappa [-] (:func:`amplification`)."""
        crossing, kappa = self.crossing, peak_factor
        sig = _sigma(self.var, coefficient)
        rms, k_rms = peaks(sig, **self.jumps)
        top = self._daf_values(coefficient, kappa, sig)
        effects: dict[str, EffectResult] = {
            name: EffectResult(daf=float(top[i]), static=float(self.static[i]),
                               max_deterministic=float(self.max_deterministic[i]),
                               max_rms=float(rms[i]))
            for i, name in enumerate(self.names)
        }
        k_d = int(k_rms[self.names.index(DEFLECTION)])
        p_det, p_var = self._axles
        p_sig = _sigma(p_var, coefficient)
        on = crossing.on_span
        rms_p = [float(x) for x in peaks(p_sig, on)[0]]
        min_p = [float(-x) for x in peaks(-(p_det - kappa * p_sig), on)[0]]
        d, m = effects[DEFLECTION], effects[MOMENT]
        return Amplification(
            daf=d.daf,
            daf_moment=m.daf,
            dlc=self.dlc(coefficient, kappa, p_sig),
            max_deterministic_deflection=d.max_deterministic,
            max_deterministic_moment=m.max_deterministic,
            max_rms_deflection=d.max_rms,
            max_rms_moment=m.max_rms,
            max_rms_axle_force=tuple(rms_p),
            max_rms_body_acceleration=peak(crossing.sigma(BODY_ACCELERATION, coefficient))[0],
            position_of_max_rms_deflection=float(crossing.front[k_d]),
            min_contact_force=tuple(min_p),
            lift_off=any(p < 0.0 for p in min_p),  # a nan axle does not hide another
            effects=effects,
        )


def amplification(
    crossing: Crossing, ref: Statics, coefficient: float, peak_factor: float
) -> Amplification:
    """Amplification of ``crossing`` for roughness coefficient ``Sd(Omega0)``
    (:meth:`Histories.amplification`; a :class:`Histories` serves every class of one
    crossing).

    Parameters
    ----------
    crossing : Crossing
        Histories of one crossing (random part per unit Sd).
    ref : Statics
        Static reference values of the bridge and vehicle.
    coefficient : float
        Roughness coefficient Sd(Omega0). [m^3]
    peak_factor : float
        Peak factor kappa. [-]

    Returns
    -------
    Amplification
        DAF, DLC and maxima of the crossing.
    """
    return Histories(crossing, ref).amplification(coefficient, peak_factor)
