"""Checks of a case beyond the schema: plausibility, cost and provision ids.

Also used by ``vbicheck sweep`` on the cases it derives. Each check raises
one :class:`~vbicheck.errors.CaseFileError` line naming the field most
likely at fault and the fix.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..core import bridge as bm
from ..core import vehicle as vm
from ..core.amplification import statics
from ..core.bridge import ModalBridge as Bridge
from ..core.crossing import time_grid
from ..core.settings import FAST_MODE_PHASE, AnalysisSettings, quadrature_size, resolve
from ..core.surface import Roughness
from ..core.vehicle import Vehicle
from ..errors import CaseFileError
from ..limits import (
    BRIDGE_FREQUENCY_RANGE,
    MAX_DEFLECTION_RATIO,
    MAX_ESTIMATED_BYTES,
    MAX_ESTIMATED_SECONDS,
    MAX_MASS_RATIO,
    MIN_STATIONARY_DAMPING_RATIO,
    VEHICLE_FREQUENCY_RANGE,
)
from .messages import one_line, show
from .objects import Case

# ---------------------------------------------------------------------------
# Plausibility
# ---------------------------------------------------------------------------


def check_plausible(case: Case) -> None:
    """Refuse what no real bridge and vehicle are, or what breaks the model's assumptions.

    In turn: natural frequencies no real bridge or vehicle has (a unit slip: EI in
    MN m^2, a mass in tonnes, a stiffness in kN/m); a static deflection beyond
    :data:`~vbicheck.limits.MAX_DEFLECTION_RATIO` of the span or a vehicle heavier than
    :data:`~vbicheck.limits.MAX_MASS_RATIO` times the span (:func:`check_statics`); an
    undamped vehicle asked to start in its stationary state (:func:`check_damping`);
    a resolution whose error estimate would compare a run with itself
    (:func:`check_resolution`).

    Raises :class:`CaseFileError` naming the field most likely at fault.
    """
    check_frequencies(case)
    check_statics(case)
    check_damping(case)
    check_resolution(case)


def check_frequencies(case: Case) -> None:
    """Refuse a bridge or vehicle whose natural frequencies no real one has."""
    with np.errstate(all="ignore"):
        f1 = float(bm.natural_frequencies(case.bridge, 1)[0]) / (2 * np.pi)
    lo, hi = BRIDGE_FREQUENCY_RANGE
    if not lo <= f1 <= hi:
        b = case.bridge
        raise CaseFileError(case.source, one_line(
            f"bridge.flexural_rigidity: {show(b.flexural_rigidity)}: with span "
            f"{show(b.span)} m and mass_per_length {show(b.mass_per_length)} kg/m the "
            f"fundamental frequency is {f1:.3g} Hz, outside {lo:g}..{hi:g} Hz of real "
            "bridges; give EI in N m^2 and the mass in kg/m (e.g. 1.275e11 and 12000)"))
    v = case.vehicle
    if v.n_dof == 0:
        return
    try:
        with np.errstate(all="ignore"):
            fv = vm.natural_frequencies(v) / (2 * np.pi)
    except (np.linalg.LinAlgError, ValueError):
        fv = np.array([np.nan])
    lo, hi = VEHICLE_FREQUENCY_RANGE
    if np.all(np.isfinite(fv)) and fv.min() >= lo and fv.max() <= hi:
        return
    sprung = v.model == "sprung-mass"
    if not np.all(np.isfinite(fv)):
        where, what = "vehicle", "has no finite natural frequencies"
    elif fv.min() < lo:
        where = "vehicle.stiffness" if sprung else "vehicle.suspension_stiffness"
        what = f"gives a vehicle frequency of {fv.min():.3g} Hz"
    else:
        where = "vehicle.stiffness" if sprung else "vehicle.tyre_stiffness"
        what = f"gives a vehicle frequency of {fv.max():.3g} Hz"
    value = v.parameters.get(where.split(".")[-1]) if "." in where else None
    shown = f"{show(value)}: " if value is not None else ""
    raise CaseFileError(case.source, one_line(
        f"{where}: {shown}{what}, outside {lo:g}..{hi:g} Hz of road vehicles; give masses "
        "in kg, stiffnesses in N/m and the pitch inertia in kg m^2"))


def check_statics(case: Case) -> None:
    """Refuse a static deflection or a vehicle-to-bridge mass ratio far outside bridges.

    * static mid-span deflection under the vehicle's static axle loads at most
      ``MAX_DEFLECTION_RATIO x span`` (L/50; the reason is stated with the limit in
      :mod:`vbicheck.limits`): the model is linear, small-deflection beam theory;
    * vehicle mass (static axle loads / g) at most ``MAX_MASS_RATIO`` (2) times the mass
      of the span ``mass_per_length x span``.
    """
    b, v = case.bridge, case.vehicle
    with np.errstate(all="ignore"):
        ref = statics(b, v)
    limit = MAX_DEFLECTION_RATIO * b.span
    if not ref.deflection <= limit:  # also for nan
        raise CaseFileError(case.source, one_line(
            f"bridge.flexural_rigidity: {show(b.flexural_rigidity)}: the static mid-span "
            f"deflection under the vehicle is {ref.deflection:.3g} m "
            f"({100 * ref.deflection / b.span:.3g} % of the span), "
            f"beyond span/{1 / MAX_DEFLECTION_RATIO:g} = {limit:.3g} m: road bridges deflect "
            "less than span/300 and the model's small-deflection beam theory ends long "
            "before; give EI in N m^2 (e.g. 1.275e11 for a 40 m span)"))
    vehicle_mass = float(sum(ref.axle_loads)) / vm.GRAVITY
    span_mass = float(np.dot(b.masses, b.spans))
    ratio = vehicle_mass / span_mass
    if not ratio <= MAX_MASS_RATIO:
        raise CaseFileError(case.source, one_line(
            f"bridge.mass_per_length: {show(b.mass_per_length)}: the span weighs "
            f"{span_mass / 1e3:.3g} t and the vehicle {vehicle_mass / 1e3:.3g} t, a mass ratio "
            f"of {ratio:.3g}, far outside road bridges (at most {MAX_MASS_RATIO:g}; the "
            "paper's Example 2 has 0.083); give the mass per length in kg/m, not t/m"))


def _damper_field(v: Vehicle) -> str:
    return "vehicle.damping" if v.model == "sprung-mass" else "vehicle.suspension_damping"


def vehicle_damping_ratios(v: Vehicle) -> np.ndarray:
    """Modal damping ratios of the vehicle standing on a rigid road, one per mode. [-]

    From the eigenvalues ``lam`` of the first-order system with the rigid-road
    damping and stiffness (:func:`~vbicheck.core.vehicle.rigid_road_matrices`):
    ``zeta = -Re(lam) / |lam|`` (1 for an overdamped mode's real eigenvalues).
    """
    if v.n_dof == 0:
        return np.zeros(0)
    c, k = vm.rigid_road_matrices(v)
    n = v.n_dof
    with np.errstate(all="ignore"):
        minv = np.linalg.inv(v.mass)
        a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])
        lam = np.linalg.eigvals(a)
        zeta = np.abs(np.clip(-lam.real / np.abs(lam), 0.0, 1.0))  # rounding: -1e-16, -0
    return np.sort(zeta[np.isfinite(zeta)])


def check_damping(case: Case) -> None:
    """Refuse an undamped vehicle asked to start in its stationary random state.

    ``start = "stationary"`` takes the vehicle's steady response on the approach
    road; a vehicle mode damped less than
    :data:`~vbicheck.limits.MIN_STATIONARY_DAMPING_RATIO` (0.1 % of critical) has
    none worth the name (undamped: none at all). The fix is named: the dampers'
    values, or ``start = "rest"`` (the paper's start from rest on the approach).
    """
    v = case.vehicle
    if case.settings.start != "stationary" or v.n_dof == 0:
        return
    zeta = vehicle_damping_ratios(v)
    if zeta.size and zeta.min() >= MIN_STATIONARY_DAMPING_RATIO:
        return
    where = _damper_field(v)
    value = v.parameters.get(where.split(".")[-1])
    shown = f"{show(value)}: " if value is not None else ""
    least = f"{100 * zeta.min():.2g} %" if zeta.size else "0 %"
    raise CaseFileError(case.source, one_line(
        f"{where}: {shown}a vehicle mode is damped {least} of critical (at least "
        f"{100 * MIN_STATIONARY_DAMPING_RATIO:g} % needed): an undamped vehicle has no "
        "stationary random response for start = \"stationary\"; give the dampers' values "
        "or set [analysis] start = \"rest\""))


def check_resolution(case: Case) -> None:
    """Refuse a time step at which the error estimate's companion run is no coarser.

    The companion (:meth:`~vbicheck.core.settings.Resolution.coarsened`) takes 1.5 times
    the step but never more than the highest mode's limit ``0.95 pi / omega_N``; a step
    at or above that limit gives the same run and an error estimate of zero. A given
    ``time_step`` may therefore be at most the largest the default would choose,
    ``FAST_MODE_PHASE / omega_N`` (:data:`~vbicheck.core.settings.FAST_MODE_PHASE`), which
    leaves the companion at least 1.19 times coarser. (Frequency points below
    :data:`~vbicheck.limits.FEWEST_FREQUENCY_POINTS` are refused by the schema.)
    """
    dt = case.settings.time_step
    if dt is None:
        return
    with np.errstate(all="ignore"):
        res = resolve(case.bridge, case.vehicle, case.roughness, np.asarray(case.speeds),
                      case.settings)
        w_fast = float(bm.natural_frequencies(case.bridge, res.modes)[-1])
    cap = FAST_MODE_PHASE / w_fast
    if dt <= cap * (1 + 1e-12):
        return
    raise CaseFileError(case.source, one_line(
        f"analysis.time_step: {show(dt)}: above {cap:.3g} s, the largest step for bridge mode "
        f"{res.modes} ({w_fast / (2 * np.pi):.3g} Hz): beyond it the frozen-matrix steps "
        "lose that mode's phase and the error estimate's coarser run would be the same "
        f"run; use at most {cap:.3g} s or leave time_step out"))


# ---------------------------------------------------------------------------
# Cost
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class CostEstimate:
    """Size of an analysis, estimated before it runs.

    Attributes
    ----------
    steps: time steps of each speed's crossing (the finest run)
    frequency_points: spatial-frequency quadrature nodes
    inputs: roughness inputs per node (1 same-track, n_axles independent)
    states: size of the coupled state vector
    modes: bridge modes
    seconds: estimated run time on a typical 2020s core, error estimate included [s]
    memory: estimated peak memory of the largest crossing [bytes]
    """

    steps: tuple[int, ...]
    frequency_points: int
    inputs: int
    states: int
    modes: int
    seconds: float
    memory: float

    @property
    def total_steps(self) -> int:
        return int(sum(self.steps))


#: Calibrated on the paper's Example 2 (tests/test_case_loading.py shows the order of
#: magnitude): per step x state^3 (eigen-decomposition) and per step x node x input x
#: state^2 (random part), in seconds; bytes per step x state^2 held at once.
_SECONDS_PER_EIG = 30e-9
_SECONDS_PER_RANDOM = 3e-9
_BYTES_PER_STEP_STATE2 = 64.0
#: Up to this many steps the count is that of the core's grid itself
#: (:func:`~vbicheck.core.crossing.time_grid`, a few MB at most); beyond it, an upper bound.
GRID_COUNT_LIMIT = 200_000
#: What "too many to count" is reported as.
_HUGE = 10**15


def step_count(bridge: Bridge, vehicle: Vehicle, speed: float, dt: float) -> int:
    """Number of steps of :func:`~vbicheck.core.crossing.time_grid`.

    Parameters
    ----------
    bridge, vehicle : Bridge, Vehicle
        The crossing.
    speed : float
        Vehicle speed. [m/s]
    dt : float
        Largest time step. [s]

    Returns
    -------
    int
        The core grid's own step count when it has at most :data:`GRID_COUNT_LIMIT`
        steps; otherwise the bound ``ceil(T / dt) + events`` (the crossing lasts
        ``T = (length + vehicle length) / speed`` and each of the at most
        ``(n_spans + 1) n_axles`` gaps between axle events adds at most one step),
        which never builds the grid and exceeds the count by at most that number.
        ``10**15`` when not finite.
    """
    offsets = np.asarray(vehicle.axle_offsets, dtype=float)
    with np.errstate(all="ignore"):
        duration = float((offsets.max() + bridge.length) / speed)
        bound = duration / dt + (bridge.n_spans + 1) * offsets.size
    if not math.isfinite(bound) or bound > _HUGE:
        return _HUGE
    if bound <= GRID_COUNT_LIMIT:
        return int(time_grid(bridge, vehicle, speed, dt).size - 1)
    return int(math.ceil(bound))


def estimate_cost(bridge: Bridge, vehicle: Vehicle, roughness: Roughness,
                  speeds: Sequence[float], settings: AnalysisSettings,
                  random: bool = True) -> CostEstimate:
    """Estimate the time steps, quadrature nodes, run time and memory of an analysis.

    Uses :func:`~vbicheck.core.settings.resolve` (the resolution the analysis
    will use), counts the steps of :func:`~vbicheck.core.crossing.time_grid`
    at every speed (:func:`step_count`) and the nodes of the spatial-frequency
    grid (:func:`~vbicheck.core.settings.quadrature_size`).
    """
    with np.errstate(all="ignore"):
        res = resolve(bridge, vehicle, roughness, np.asarray(speeds, dtype=float), settings)
    states = 2 * (res.modes + vehicle.n_dof)
    same_track = settings.axle_roughness == "same-track"
    inputs = 1 if same_track else max(1, vehicle.n_axles)
    nodes = quadrature_size(res.band, res.frequency_points,
                            vehicle.length if same_track else 0.0)
    if not random or vehicle.n_dof == 0:
        nodes = 0
    steps = tuple(step_count(bridge, vehicle, float(v), res.time_step) for v in speeds)
    per_step = _SECONDS_PER_EIG * states**3 + _SECONDS_PER_RANDOM * nodes * inputs * states**2
    seconds = per_step * sum(steps)
    if settings.error_estimate:  # coarse companion: half the steps and nodes, fewer modes
        seconds *= 1.3
    memory = _BYTES_PER_STEP_STATE2 * max(steps) * states**2
    return CostEstimate(steps=steps, frequency_points=int(nodes), inputs=inputs,
                        states=states, modes=res.modes, seconds=float(seconds),
                        memory=float(memory))


def duration_text(seconds: float) -> str:
    """A duration for a message: ``"40 s"``, ``"12 min"``, ``"2.5 h"``, ``"3 days"``."""
    if not seconds < 1e9:
        return "longer than anyone can wait"
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    if seconds < 2 * 86400:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 86400:.0f} days"


def check_cost(case: Case, *, max_seconds: float = MAX_ESTIMATED_SECONDS,
               max_memory: float = MAX_ESTIMATED_BYTES) -> CostEstimate:
    """Refuse a case that would run for hours or exhaust the memory.

    The message names the setting most responsible and how to shrink it.
    """
    need_random = any(s.coefficient > 0 for s in case.surfaces)
    est = estimate_cost(case.bridge, case.vehicle, case.roughness, case.speeds, case.settings,
                        random=need_random)
    # one run per spectrum shape (a measured or tabulated PSD has its own random part)
    est = replace(est, seconds=est.seconds * len(case.spectrum_shapes()))
    if est.seconds <= max_seconds and est.memory <= max_memory:  # False for nan
        return est
    default = resolve(case.bridge, case.vehicle, case.roughness, np.asarray(case.speeds),
                      AnalysisSettings(axle_roughness=case.settings.axle_roughness))
    st = case.settings
    slowest = min(case.speeds)
    if st.time_step is not None and st.time_step < 0.5 * default.time_step:
        where, value = "analysis.time_step", show(st.time_step)
        fix = f"use a larger time_step or leave it out (default {default.time_step:.2g} s)"
    elif st.frequency_points is not None and st.frequency_points > 2 * default.frequency_points:
        where, value = "analysis.frequency_points", show(st.frequency_points)
        fix = (f"use fewer frequency_points or leave it out (default "
               f"{default.frequency_points})")
    elif est.modes > 20:
        where, value = "bridge.modes", str(est.modes)
        fix = "use fewer modes (mid-span results converge with 5 to 10)"
    elif slowest < 2.0:
        where, value = "analysis.speeds", f"{slowest:g} m/s"
        fix = "a crawling vehicle needs very many steps; use speeds of 2 m/s or more"
    elif len(case.speeds) > 20:
        where, value = "analysis.speeds", f"{len(case.speeds)} speeds"
        fix = "use fewer speeds (or `vbicheck sweep` over a coarser grid)"
    else:
        where, value = "analysis", "this case"
        fix = "use fewer speeds, surfaces, modes or frequency points"
    size = (f"{len(case.speeds)} speed(s), {est.total_steps} time steps in all, "
            f"{est.frequency_points} frequency points, {est.modes} modes")
    need = f"about {duration_text(est.seconds)}"
    if est.memory > max_memory:
        need += f" and {est.memory / 1e9:.0f} GB of memory"
    raise CaseFileError(case.source, one_line(
        f"{where}: {value}: {size} would take {need} (at most {duration_text(max_seconds)} "
        f"and {max_memory / 1e9:.0f} GB); {fix}"))


# ---------------------------------------------------------------------------
# Provision ids
# ---------------------------------------------------------------------------


def check_codes(case: Case, codes_dirs: Iterable[str | Path] = ()) -> None:
    """Every id in ``[check].codes`` names a provision (shipped or in ``codes_dirs``)."""
    if not case.check.codes:
        return
    from ..provisions import load_provisions

    known = load_provisions(tuple(codes_dirs))  # a broken provision file: ProvisionError
    for i, pid in enumerate(case.check.codes):
        if pid not in known:
            hint = ""
            alias = pid.strip().lower().replace(" ", "-").replace("_", "-")
            if alias in known:
                hint = f" (did you mean {alias!r}?)"
            raise CaseFileError(case.source, one_line(
                f"check.codes[{i}]: {pid!r}: not a provision id{hint}; use one of "
                f"{', '.join(known)} (`vbicheck codes list`)"))
