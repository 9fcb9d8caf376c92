"""Checks of a case beyond the schema: plausibility, cost and provision ids.

Also used by ``vbicheck sweep`` on the cases it derives. Each check raises
one :class:`~vbicheck.errors.CaseFileError` line naming the field most
likely at fault and the fix.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core import bridge as bm
from ..core import vehicle as vm
from ..core.bridge import Bridge
from ..core.crossing import time_grid
from ..core.settings import AnalysisSettings, quadrature_size, resolve
from ..core.surface import Roughness
from ..core.vehicle import Vehicle
from ..errors import CaseFileError
from ..limits import (
    BRIDGE_FREQUENCY_RANGE,
    MAX_ESTIMATED_BYTES,
    MAX_ESTIMATED_SECONDS,
    VEHICLE_FREQUENCY_RANGE,
)
from .messages import one_line, show
from .objects import Case

# ---------------------------------------------------------------------------
# Plausibility
# ---------------------------------------------------------------------------


def check_plausible(case: Case) -> None:
    """Refuse a bridge or vehicle whose natural frequencies no real one has (a unit slip:
    EI in MN m^2, a mass in tonnes, a stiffness in kN/m).

    Raises :class:`CaseFileError` naming the field most likely at fault.
    """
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
        ``T = (span + vehicle length) / speed`` and each of the at most ``2 n_axles``
        gaps between axle events adds at most one step), which never builds the grid
        and exceeds the count by at most ``2 n_axles``. ``10**15`` when not finite.
    """
    offsets = np.asarray(vehicle.axle_offsets, dtype=float)
    with np.errstate(all="ignore"):
        duration = float((offsets.max() + bridge.span) / speed)
        bound = duration / dt + 2 * offsets.size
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
