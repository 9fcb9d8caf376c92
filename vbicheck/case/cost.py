"""The cost guard: time steps, quadrature nodes, run time and memory of a case, estimated
before it runs and refused beyond :data:`~vbicheck.limits.MAX_ESTIMATED_SECONDS` and
:data:`~vbicheck.limits.MAX_ESTIMATED_BYTES`.

The sizes are the core's own: the steps of
:func:`~vbicheck.core.crossing.time_grid` (:func:`step_count`), the nodes of
the spatial-frequency grid (:func:`~vbicheck.core.settings.quadrature_size`),
the state size and modes of :func:`~vbicheck.core.settings.resolve`, for the
run and for its companions (:func:`~vbicheck.core.settings.companions`).
Nothing is built: an absurd case is counted as cheaply as a small one.

Calibration (``benchmarks/bench_cost_guard.py`` prints estimate against measurement;
``--fit`` refits). Peak memory of one crossing, measured with :mod:`tracemalloc` on
seven sizes (14 to 38 states, 200 to 2200 steps, 64 to 368 roughness cases), is
``120 k n^2 + 85 B n c`` bytes (k steps, n states, c = nodes x inputs, B = 96 steps
per block of the random part) within 0.90 to 1.24; with 35 % added, the estimate of a
whole analysis (both runs and the histories they keep) was 1.19 to 1.8 times the
measured peak. Refitted (``--fit``) when the core began to compute the slowly varying
parts at knots only (:mod:`vbicheck.core.knots`): ``73 k n^2 + 57 B n c`` within 0.92
to 1.19. The time constants are less certain: the 2-core runner was shared by
other jobs while they were fitted and wall times of the same run varied up to tenfold.
The random part's 2e-8 s per step x state^2 x case is the lowest of every fit and
agrees with the issue-14 measurement that found the former 3e-9 6.7 times too low;
time is printed by the benchmark, never asserted by a test.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from ..core import coupled
from ..core.bridge import ModalBridge as Bridge
from ..core.crossing import RANDOM_WORKSPACE, _substeps, time_grid
from ..core.model import Model
from ..core.settings import (
    AnalysisSettings,
    Resolution,
    companions,
    quadrature_size,
    resolve,
)
from ..core.surface import Roughness
from ..core.vehicle import Vehicle
from ..errors import CaseFileError
from ..limits import MAX_ESTIMATED_BYTES, MAX_ESTIMATED_SECONDS
from .messages import one_line, show
from .objects import Case
from .vehicle_guards import convoy_tables


@dataclass(frozen=True)
class CostEstimate:
    """Size of an analysis, estimated before it runs.

    Attributes
    ----------
    steps : tuple of int
        Time steps of each speed's crossing (the finest run).
    frequency_points : int
        Spatial-frequency quadrature nodes.
    inputs : int
        Roughness inputs per node (1 same-track, n_axles independent).
    states : int
        Size of the coupled state vector.
    modes : int
        Bridge modes.
    seconds : float
        Estimated run time on one core, error estimate included. [s]
    memory : float
        Estimated peak memory of the analysis (the largest crossing and every
        crossing's stored histories). [bytes]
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


#: Seconds per step x state^3 (the eigen-decomposition of every step's matrix) and per
#: step x state^2 x roughness case (the random part), fitted by
#: ``benchmarks/bench_cost_guard.py`` on this project's 2-core runner.
SECONDS_PER_EIG = 3.0e-8
SECONDS_PER_RANDOM = 2.0e-8
#: Bytes per step x state^2 (per-step matrices) and per block step x state x case (the
#: random part, which holds one block of steps at a time), from the tracemalloc fit above.
BYTES_PER_STEP_STATE2 = 73.0
BYTES_PER_BLOCK_STATE_CASE = 57.0
#: Margin on the memory fit (its largest underestimate was 0.90; 1.35 keeps every measured
#: analysis at least 1.19 and at most 1.8 times below its estimate).
MEMORY_MARGIN = 1.35
#: Steps' worth of (states x cases) arrays the random part holds at once
#: (``vbicheck.core.crossing``).
BLOCK = RANDOM_WORKSPACE
#: Up to this many steps the count is that of the core's grid itself
#: (:func:`~vbicheck.core.crossing.time_grid`, a few MB at most); beyond it, an upper bound.
GRID_COUNT_LIMIT = 200_000
#: What "too many to count" is reported as.
HUGE = 10**15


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
    if not math.isfinite(bound) or bound > HUGE:
        return HUGE
    if bound <= GRID_COUNT_LIMIT:
        return int(time_grid(bridge, vehicle, speed, dt).size - 1)
    return int(math.ceil(bound))


def output_substeps(model: Model, resolution: Resolution, speed: float) -> tuple[int, int]:
    """Output samples per step and number of outputs of a crossing, from the core's own
    coupled system (:func:`~vbicheck.core.coupled.build_system`, small matrices only) and
    its rule for the samples, with the resolution's largest step. [-]"""
    system = coupled.build_system(model.bridge, model.vehicle, speed, resolution.modes,
                                  model.effects)
    return int(_substeps(system, np.array([resolution.time_step]))), int(system.n_outputs)


@dataclass(frozen=True)
class _Run:
    seconds: float
    peak: float  # bytes while the crossing runs
    stored: float  # bytes of its histories kept afterwards


def _run_cost(model: Model, res: Resolution, speed: float, cases: int,
              sub: int, n_out: int) -> tuple[int, _Run]:
    bridge, vehicle = model.bridge, model.vehicle
    k = step_count(bridge, vehicle, speed, res.time_step)
    n = 2 * (res.modes + vehicle.n_dof)
    seconds = k * (SECONDS_PER_EIG * n**3 + SECONDS_PER_RANDOM * n**2 * cases)
    peak = MEMORY_MARGIN * (BYTES_PER_STEP_STATE2 * k * n**2
                            + BYTES_PER_BLOCK_STATE_CASE * min(BLOCK, k + 1) * n * cases)
    # histories of every output and their variances, time and position (8 bytes each),
    # on-span flags (1 byte per axle)
    stored = (k * sub + 1) * ((2 * n_out + 2) * 8 + vehicle.n_axles)
    return k, _Run(float(seconds), float(peak), float(stored))


def estimate_cost(bridge: Bridge, vehicle: Vehicle, roughness: Roughness,
                  speeds: Sequence[float], settings: AnalysisSettings,
                  random: bool = True) -> CostEstimate:
    """Estimate the time steps, quadrature nodes, run time and memory of an analysis.

    Uses :func:`~vbicheck.core.settings.resolve` (the resolution the analysis
    will use) and, when ``settings.error_estimate``, its companions
    (:func:`~vbicheck.core.settings.companions`); counts the
    steps of :func:`~vbicheck.core.crossing.time_grid` at every speed
    (:func:`step_count`) and the nodes of the spatial-frequency grid
    (:func:`~vbicheck.core.settings.quadrature_size`). ``random=False``: no random part
    (no surface is rough). Memory: the largest crossing while it runs plus the
    histories every crossing keeps (all speeds, both runs).
    """
    with np.errstate(all="ignore"):
        res = resolve(bridge, vehicle, roughness, np.asarray(speeds, dtype=float), settings)
    same_track = settings.axle_roughness == "same-track"
    inputs = 1 if same_track else max(1, vehicle.n_axles)
    offset = vehicle.length if same_track else 0.0
    # the workflow's companion runs (vbicheck.core.settings.companions)
    runs = [res, *(r for _, r in companions(res, bridge))] if settings.error_estimate else [res]
    random = random and vehicle.n_dof > 0
    nodes = [_subset_size(quadrature_size(r.band, r.frequency_points, offset,
                                          dense=r.dense_bands), r.panel_stride)
             if random else 0 for r in runs]
    model = Model(bridge, vehicle, roughness, settings)
    with np.errstate(all="ignore"):
        shape = [output_substeps(model, r, float(max(speeds))) for r in runs]
    steps: list[int] = []
    seconds = peak = stored = 0.0
    for v in speeds:
        for r, m, (sub, n_out) in zip(runs, nodes, shape, strict=True):
            k, run = _run_cost(model, r, float(v), m * inputs, sub, n_out)
            if r is res:
                steps.append(k)
            seconds += run.seconds
            peak = max(peak, run.peak)
            stored += run.stored
    return CostEstimate(steps=tuple(steps), frequency_points=int(nodes[0]), inputs=inputs,
                        states=2 * (res.modes + vehicle.n_dof), modes=res.modes,
                        seconds=float(seconds), memory=float(peak + stored))


def _subset_size(nodes: int, stride: int, order: int = 4) -> int:
    """Nodes left of ``nodes`` (``order`` per panel) on every ``stride``-th panel."""
    return -(-(nodes // order) // max(stride, 1)) * order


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


def _memory_text(nbytes: float) -> str:
    if not nbytes < 1e18:
        return "more memory than any machine has"
    return f"{nbytes / 1e9:.3g} GB of memory"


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
        # named as the case file gives the speeds (a tester's finding: speeds_kmh = [0.3]
        # was blamed on analysis.speeds, 0.0833333 m/s)
        where, value = (("analysis.speeds_kmh", f"{slowest * 3.6:g} km/h")
                        if case.speeds_in_kmh else ("analysis.speeds", f"{slowest:g} m/s"))
        fix = ("a crawling vehicle needs very many steps; use speeds of 2 m/s (7.2 km/h) "
               "or more")
    elif len(case.speeds) > 20:
        where = "analysis.speeds_kmh" if case.speeds_in_kmh else "analysis.speeds"
        value = f"{len(case.speeds)} speeds"
        fix = "use fewer speeds (or `vbicheck sweep` over a coarser grid)"
    elif case.vehicle.model == "convoy" and len(case.vehicle.members) > 2:
        where, value = "vehicles", f"{len(case.vehicle.members)} vehicles"
        repeated = any(t.get("repeat", 1) != 1 for t in convoy_tables(case))
        fix = ("a convoy's length multiplies its states, its steps and, with same-track "
               "axles, its frequency points: use fewer vehicles"
               + (" (a smaller repeat)" if repeated else "") + " or fewer speeds")
    else:
        where, value = "analysis", "this case"
        fix = "use fewer speeds, surfaces, modes or frequency points"
    size = (f"{len(case.speeds)} speed(s), {est.total_steps} time steps in all, "
            f"{est.frequency_points} frequency points, {est.modes} modes")
    need = f"about {duration_text(est.seconds)}"
    if est.memory > max_memory:
        need += f" and {_memory_text(est.memory)}"
    raise CaseFileError(case.source, one_line(
        f"{where}: {value}: {size} would take {need} (at most {duration_text(max_seconds)} "
        f"and {max_memory / 1e9:.3g} GB); {fix}"))


# ---------------------------------------------------------------------------
# The Monte Carlo ensemble of ``vbicheck verify``
# ---------------------------------------------------------------------------

#: Seconds of the ensemble per RK4 step, whatever the ensemble size (the Python loop and
#: the block's matrices), and per step x sample: a constant (the RK4 stages' element-wise
#: work), per axle x frequency node (the profile synthesis at the step's two stage
#: positions: 2 axles x nodes) and per state^2 (the four stages' products: 4 states^2).
#: Calibrated on five cases (``verify`` of a sprung mass on a 40 m span,
#: examples/example-1-defaults.toml, example-2-defaults.toml, paper-example-2.toml and
#: continuous/three-span-half-car.toml: 8 to 24 states, 1790 to 15779 steps, 208 to 232
#: nodes; N = 10 and 250, one core of the shared 2-core runner). Measured 6.4e-5 to 9.9e-5
#: s per step and 3.6e-7 to 7.7e-7 s per step x sample (the same sizes, Example 2 in two
#: settings, differed 1.6 times: the other jobs on the runner); the constants below
#: overestimate every measurement 1.7 to 2.8 times. Printed against measurement by hand,
#: never asserted in a timed test.
ENSEMBLE_SECONDS_PER_STEP = 2.0e-4
ENSEMBLE_SECONDS_PER_STEP_SAMPLE = 8.0e-7
ENSEMBLE_SECONDS_PER_NODE = 3.0e-10
ENSEMBLE_SECONDS_PER_STATE2 = 2.0e-10


@dataclass(frozen=True)
class EnsembleCost:
    """Size and estimated run time of a Monte Carlo ensemble (``vbicheck verify``).

    Attributes
    ----------
    steps : int
        RK4 steps of every sample's crossing (run-in included).
    frequency_points : int
        Cosines of every sample's profile.
    axles : int
        Profiles synthesised per stage (one per axle).
    states : int
        Size of the coupled state vector.
    """

    steps: int
    frequency_points: int
    axles: int
    states: int

    def seconds(self, n_samples: int) -> float:
        """Estimated run time of ``n_samples`` samples on one core. [s]"""
        per_sample = (ENSEMBLE_SECONDS_PER_STEP_SAMPLE
                      + ENSEMBLE_SECONDS_PER_NODE * 2 * self.axles * self.frequency_points
                      + ENSEMBLE_SECONDS_PER_STATE2 * 4 * self.states**2)
        return float(self.steps * (ENSEMBLE_SECONDS_PER_STEP + n_samples * per_sample))

    def largest_ensemble(self, max_seconds: float = MAX_ESTIMATED_SECONDS) -> int:
        """Largest ensemble whose estimate is within ``max_seconds`` (0 if none). [-]"""
        per_sample = self.seconds(1) - self.seconds(0)
        room = max_seconds - self.seconds(0)
        if not (per_sample > 0 and room > 0):
            return 0
        return int(room // per_sample)


def ensemble_cost(case: Case, speed: float | None = None) -> EnsembleCost:
    """Steps, nodes, axles and states of the ensemble :func:`vbicheck.verify_case` runs at
    ``speed`` (default the case's highest), counted with the rules of
    :func:`vbicheck.core.montecarlo.model_ensemble` (its step resolves the highest
    frequency in play; its run-in lets the slowest vehicle mode decay); nothing is
    integrated (two small eigenvalue problems)."""
    from ..core.montecarlo import ensemble_step
    from ..core.settings import analysis_grid

    v = float(speed if speed is not None else max(case.speeds))
    model = Model(case.bridge, case.vehicle, case.roughness, case.settings)
    with np.errstate(all="ignore"):
        res = model.resolve([v])
        system = coupled.build_system(model.bridge, model.vehicle, v, res.modes,
                                      model.effects)
        omega, _ = analysis_grid(res, model.vehicle, case.settings.axle_roughness)
        h, run_in = ensemble_step(model, system, res, omega)
        bound = (model.bridge.length + run_in) / v / h
    steps = int(math.ceil(bound)) if math.isfinite(bound) and bound < HUGE else HUGE
    return EnsembleCost(steps=steps, frequency_points=int(omega.size),
                        axles=int(system.n_axles), states=int(system.n_state))


def check_ensemble_cost(case: Case, n_samples: int, speed: float | None = None, *,
                        option: str = "--monte-carlo",
                        max_seconds: float = MAX_ESTIMATED_SECONDS) -> EnsembleCost:
    """Refuse an ensemble estimated to run longer than :data:`MAX_ESTIMATED_SECONDS` (the
    limit of a case): ``InputError`` naming ``option``, the estimate and the largest
    ensemble allowed."""
    from ..errors import InputError

    cost = ensemble_cost(case, speed)
    seconds = cost.seconds(n_samples)
    if seconds <= max_seconds:  # False for nan
        return cost
    largest = cost.largest_ensemble(max_seconds)
    allowed = (f"at most {largest} samples fit in {duration_text(max_seconds)}"
               if largest >= 1 else "not even one sample fits in "
               f"{duration_text(max_seconds)}; use a faster speed or a smaller case")
    raise InputError(one_line(
        f"{option} {n_samples}: about {duration_text(seconds)} of computing "
        f"({cost.steps} RK4 steps x {cost.states} states x {cost.frequency_points} "
        f"frequency points per sample; at most {duration_text(max_seconds)}); {allowed}"))
