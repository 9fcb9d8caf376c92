"""Analysis options and the accuracy settings derived from the physics."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import InputError
from ..limits import FEWEST_FREQUENCY_POINTS, MAX_FREQUENCY_POINTS, MAX_MODES
from . import vehicle as vm
from .bridge import ModalBridge
from .linalg import sorted_unique
from .surface import Roughness
from .vehicle import Vehicle

AXLE_ROUGHNESS = ("same-track", "independent")
STARTS = ("stationary", "rest")


@dataclass(frozen=True)
class AnalysisSettings:
    """What the user chooses (the case file's ``[analysis]`` table).

    Attributes
    ----------
    peak_factor : float
        DAF uses ``deterministic + peak_factor * sigma`` (in each effect's sense). [-]
    axle_roughness : str
        "same-track" (the rear axle sees the front axle's profile delayed by
        its offset) or "independent" (statistically independent profiles, the paper).
    start : str
        "stationary" (vehicle already in steady random motion at the entrance)
        or "rest" (random part from rest ``approach_length`` before the bridge).
    approach_length : float
        Run-up length for ``start = "rest"``. [m]
    time_step : float or None
        Largest integration step, or None for the physics-based default. [s]
    frequency_points : int or None
        Number of spatial-frequency points over the band, or None. [-]
    error_estimate : bool
        Also run the error-estimate companions (:meth:`Resolution.coarsened`,
        :meth:`Resolution.modes_companion`, :meth:`Resolution.step_companion`) and report
        their differences as the numerical error.
    sections : tuple of float
        User sections where deflection and moment are output as well, from the left
        end. [m]
    """

    peak_factor: float = 1.0
    axle_roughness: str = "same-track"
    start: str = "stationary"
    approach_length: float = 40.0
    time_step: float | None = None
    frequency_points: int | None = None
    error_estimate: bool = True
    sections: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "sections", tuple(float(x) for x in self.sections))
        if len(set(self.sections)) != len(self.sections):
            raise InputError(f"analysis.sections: {list(self.sections)!r} lists a section twice")
        if self.axle_roughness not in AXLE_ROUGHNESS:
            raise InputError(
                f"analysis.axle_roughness: {self.axle_roughness!r} is not one of "
                f"{', '.join(AXLE_ROUGHNESS)}"
            )
        if self.start not in STARTS:
            raise InputError(f"analysis.start: {self.start!r} is not one of {', '.join(STARTS)}")
        if not (np.isfinite(self.peak_factor) and 0 <= self.peak_factor <= 10):
            raise InputError(f"analysis.peak_factor: {self.peak_factor!r} must be in [0, 10]")
        if not (np.isfinite(self.approach_length) and 0 <= self.approach_length <= 1e4):
            raise InputError(
                f"analysis.approach_length: {self.approach_length!r} must be in [0, 10000] m"
            )
        if self.time_step is not None and not (
            np.isfinite(self.time_step) and 1e-6 <= self.time_step <= 0.1
        ):
            raise InputError(f"analysis.time_step: {self.time_step!r} must be in [1e-6, 0.1] s")
        lo, hi = FEWEST_FREQUENCY_POINTS, MAX_FREQUENCY_POINTS
        if self.frequency_points is not None and not (lo <= self.frequency_points <= hi):
            raise InputError(
                f"analysis.frequency_points: {self.frequency_points!r} must be in [{lo}, {hi}]"
            )


@dataclass(frozen=True)
class Resolution:
    """The numerical settings an analysis actually used (reported with every result).

    Attributes
    ----------
    modes : int
        Number of bridge modes.
    time_step : float
        Largest integration step. [s]
    frequency_points : int
        Log-spaced points of the spatial-frequency quadrature (for same-track axles
        panels wider than half a period of ``exp(-i Omega S)`` are split, which adds
        points at the top of the band).
    band : tuple of float
        Spatial-frequency band. [rad/m]
    knot_spacing : float
        Largest distance the vehicle travels between the steps at which the slowly
        varying parts (eigensystem, propagator, harmonic gains, forcing) are computed
        exactly; they are interpolated by cubics in between (:mod:`.knots`); 0 computes
        them at every step. A distance, not a time: they vary with the axles' positions,
        so a slower crossing needs no more of them per metre. [m]
    dense_bands : tuple of (float, float, float)
        Spatial-frequency intervals ``(Omega_lo [rad/m], Omega_hi [rad/m], ratio)`` where
        the grid is ``ratio`` times denser than ``frequency_points`` spread over the
        whole band: the resonances of lightly damped vehicle and bridge modes at the
        case's speeds (:func:`resonance_bands`). Empty: one log spacing over the band.
    panel_stride : int
        1: every quadrature panel; k > 1: every k-th panel with k times its weights (the
        cheap companion of :meth:`modes_companion`, compared with the same subset of the
        full run, :func:`analysis_grid`).
    """

    modes: int
    time_step: float
    frequency_points: int
    band: tuple[float, float]

    max_time_step: float = float("inf")
    knot_spacing: float = 0.0
    dense_bands: tuple[tuple[float, float, float], ...] = ()
    panel_stride: int = 1

    def coarsened(self) -> Resolution:
        """The companion run used for the error estimate: half the frequency
        points, 1.5 times the step (kept below the highest mode's limit,
        :data:`FAST_MODE_PHASE`) and the knot interval, and two modes fewer (on a
        simple span, one symmetric mode fewer).
        Its difference from this run is a conservative estimate of this run's error."""
        return replace(
            self,
            time_step=min(1.5 * self.time_step, self.max_time_step),
            knot_spacing=1.5 * self.knot_spacing,
            frequency_points=max(8, self.frequency_points // 2),
            modes=max(1, self.modes - 2),
        )

    def modes_companion(self, drop: int = 2) -> Resolution:
        """The companion that isolates the mode truncation: ``drop`` modes fewer (at least
        one mode left; the workflow drops one per span and at least two, so that a
        continuous bridge loses a whole group of its modes, :func:`companion_drop`), the
        same step, knots and grid, on every :data:`SUBSET_STRIDE`-th panel only; its
        difference from the same subset of this run is added to the coarse companion's, so
        that the sources cannot cancel in the estimate. Not run when the case fixes the
        number of modes."""
        return replace(self, modes=max(1, self.modes - drop), panel_stride=SUBSET_STRIDE)

    def more_modes_companion(self, add: int, fastest: float, wavenumber: float) -> Resolution:
        """The companion that measures the truncation from the other side: ``add`` modes
        more (the same number :meth:`modes_companion` drops), the same grid, on every
        :data:`SUBSET_STRIDE`-th panel only, the step cut where the highest of them, of
        circular frequency ``fastest`` [rad/s], would advance more than
        :data:`FAST_MODE_PHASE` per step (:meth:`step_for`), and the knots where its
        wavenumber ``wavenumber`` [rad/m] would advance more than :data:`KNOT_PHASE`
        between them (:meth:`knots_for`). On the run's knots its highest mode advanced up to 0.5 rad
        between them, and their error entered the truncation part: the 25 m span's end
        reaction came out 1.03 times above its estimate, 0.97 times on its own knots.
        Dropping modes measures what the last modes give, which for an effect can be
        little where the next ones give much (a support moment of the three-span example:
        2.4e-4 against an actual 4.5e-4; Example 2 at 20 and 30 m/s, 3.8e-4 against
        5.7e-4): :func:`companions` runs this one on every bridge."""
        return (replace(self, modes=self.modes + add, panel_stride=SUBSET_STRIDE)
                .step_for(fastest).knots_for(wavenumber))

    def step_for(self, fastest: float) -> Resolution:
        """This resolution with its step cut where its highest mode, of circular frequency
        ``fastest`` [rad/s], would advance more than :data:`FAST_MODE_PHASE` per step, and
        the cap of a longer step (:attr:`max_time_step`) that mode's, as :func:`resolve`
        sets them (for a resolution given modes more: a refinement, a companion)."""
        if not fastest > 0:
            return self
        step = min(self.time_step, FAST_MODE_PHASE / fastest)
        return replace(self, time_step=step,
                       max_time_step=max(step, min(self.max_time_step, 0.95 * math.pi / fastest)))

    def knots_for(self, wavenumber: float) -> Resolution:
        """This resolution with its knots closer where its highest mode, of wavenumber
        ``wavenumber`` [rad/m], would advance more than :data:`KNOT_PHASE` between them,
        as :func:`resolve` spaces them (for a resolution given modes more)."""
        if not wavenumber > 0:
            return self
        return replace(self, knot_spacing=min(self.knot_spacing, KNOT_PHASE / wavenumber))

    def step_companion(self) -> Resolution:
        """The companion that isolates the time step: 1.5 times the step (below the
        highest mode's limit, :data:`FAST_MODE_PHASE`) and the knot spacing, the same modes
        and grid, on every :data:`SUBSET_STRIDE`-th panel only; its difference from the same
        subset of this run is added to the estimate like the mode truncation's (on the
        three-span example the coarse companion's step, grid and mode changes cancelled
        for span moments, 3.5e-4 against an actual 1.4e-3)."""
        return replace(self, time_step=min(1.5 * self.time_step, self.max_time_step),
                       knot_spacing=1.5 * self.knot_spacing, panel_stride=SUBSET_STRIDE)

    def refined(self, *, add_modes: bool = True) -> Resolution:
        """The next finer analysis: twice the frequency points, the step and the knot
        interval divided by 1.5 and (``add_modes``) two modes more (the workflow then cuts
        the step for the highest of them, :meth:`step_for`), so that its
        :meth:`coarsened` companion is this one. Used when a check's margin lies within
        the error estimate (the verdict is not decided); ``add_modes=False`` when the
        case fixes the number of modes (then the truncation is part of the model, not of
        the numerical error)."""
        return replace(
            self,
            time_step=self.time_step / 1.5,
            knot_spacing=self.knot_spacing / 1.5,
            frequency_points=2 * self.frequency_points,
            modes=self.modes + 2 if add_modes else self.modes,
        )

    def to_dict(self) -> dict:
        return {
            "modes": self.modes,
            "time_step": self.time_step,
            "frequency_points": self.frequency_points,
            "band": list(self.band),
            "knot_spacing": self.knot_spacing,
            "dense_bands": [list(b) for b in self.dense_bands],
            **({"panel_stride": self.panel_stride} if self.panel_stride > 1 else {}),
        }


#: Default time step: the fastest *slow* motion in play (bridge mode 1 and the
#: passage of the highest mode's half wave under an axle) is sampled at
#: STEP_RESOLUTION rad per step, the vehicle modes below 4 x bridge mode 1 at
#: VEHICLE_STEP_RESOLUTION. The exponential integrator
#: is exact for the frozen system over a step, so faster modes need no small
#: step; the peaks of the histories are refined by parabolic interpolation.
STEP_RESOLUTION = 0.12
#: The frozen-matrix step approximates the slowly varying coupling as constant
#: over the step; for a mode whose phase advances close to 2 pi per step these
#: small errors add up in phase, so the highest bridge mode may advance at most
#: FAST_MODE_PHASE rad per step (tests/test_invariants.py,
#: test_results_converge_as_the_step_shrinks, shows the results converging under it).
FAST_MODE_PHASE = 2.5
#: Vehicle modes below 4 x bridge mode 1 are sampled at VEHICLE_STEP_RESOLUTION rad
#: per step: the integrator is exact for them over a frozen step, so they need the
#: fine sampling of the bridge's slow motion only for their peaks in the contact
#: forces, which the parabolic refinement takes at this phase to better than 1e-5
#: (benchmarks/bench_vehicles.py prints the effect on the five-axle truck).
VEHICLE_STEP_RESOLUTION = 0.24
#: Default knot spacing (:attr:`Resolution.knot_spacing`): the system matrix of a step
#: changes only as the mode shapes pass under the axles, so the knots follow that
#: motion at every speed: the highest mode's wavenumber times the distance between
#: knots is KNOT_PHASE rad. The cubic through four knots errs by at most KNOT_PHASE^4 / 24
#: = 3.4e-4 of the highest mode's share of the slowly varying part (end intervals; 0.56 of
#: that inside, :mod:`.knots`); the DAFs move by about 2e-5 against knots at every step
#: (tests/test_knots.py, which shows them converging as it shrinks; a vehicle's own
#: frequencies do not enter A(x)).
KNOT_PHASE = 0.3
#: The mode-truncation companion (:meth:`Resolution.modes_companion`) takes every
#: SUBSET_STRIDE-th quadrature panel: the truncation changes sigma smoothly with the
#: spatial frequency, so a quarter of the panels shows it at a quarter of the cost.
SUBSET_STRIDE = 4


def companions(res: Resolution, bridge: ModalBridge, *, coarse: bool = True
               ) -> list[tuple[str, Resolution]]:
    """The companion runs of the error estimate of an analysis at ``res`` on ``bridge``, by
    kind: ``coarse`` (:meth:`Resolution.coarsened`; left out with ``coarse=False``, when a
    refinement's companion is the run before), the mode truncation's and ``step``
    (:meth:`Resolution.step_companion`). The workflow runs them, the cost guard counts them.

    The mode truncation is measured from both sides, :func:`companion_drop` modes fewer
    (``modes``, :meth:`Resolution.modes_companion`) and as many more (``more``,
    :meth:`Resolution.more_modes_companion`), and the two differences are added
    (:func:`vbicheck.workflow._both`): neither the last modes kept nor the next ones bound
    what all the dropped modes give. A continuous bridge's modes come in groups of one per
    span that do not fall with the mode number (with modes fewer alone, 7 of the 300 DAFs
    of the three-span example were above their estimate, up to 1.87 times; with modes more
    alone, 24, up to 1.7 times). On a simple span, modes fewer alone (until December 22)
    held on Example 2 at 15, 25 and 35 m/s and the five-axle truck, but not on cases beside
    them: Example 2 at 20 and 30 m/s (4 DAFs, up to 1.48 times above their estimate of a
    refined run: the body-bounce deflection on the poor surface, 5.7e-4 against 3.8e-4) and
    on a 25 m span (2, up to 2.02 times: the end reaction on the smooth surface, where two
    modes fewer change nothing); with both sides, none of the 900 DAFs of 11 simple-span
    and 3 three-span cases lies above its estimate (at most 0.97 of it: the 25 m span's end
    reaction on the smooth surface at 35 m/s, 1.05 against 24 modes more instead of the
    tests' 12; tests/test_estimates_cases.py, docs/method.md section 5, "Cases beside the
    tests"). Neither runs when the bridge fixes
    its number of modes (the truncation is then part of the model), ``modes`` not where it
    would be the run itself, ``more`` not beyond :data:`~vbicheck.limits.MAX_MODES`."""
    out = [("coarse", res.coarsened())] if coarse else []
    if bridge.modes is None:
        drop = companion_drop(bridge.n_spans)
        fewer = res.modes_companion(drop)
        if fewer.modes < res.modes:
            out.append(("modes", fewer))
        if res.modes + drop <= MAX_MODES:
            fastest = float(bridge.frequencies(res.modes + drop)[-1])
            k_more = float(bridge.wavenumbers(res.modes + drop)[-1])
            out.append(("more", res.more_modes_companion(drop, fastest, k_more)))
    out.append(("step", res.step_companion()))
    return out


def companion_drop(n_spans: int) -> int:
    """Modes the mode-truncation companion drops: two (on a simple span one symmetric and
    one antisymmetric mode), one per span on a continuous bridge, whose modes come in
    groups of one per span (the three-span example: two modes fewer measured a fifth of
    span 1's moment truncation, three fewer half of it). [-]"""
    return max(2, int(n_spans))


#: Default frequency points per e-fold of the band (log spacing), and minimum.
POINTS_PER_EFOLD = 32
MIN_FREQUENCY_POINTS = 96
#: A vehicle mode of damping ratio zeta is a resonance peak of relative half-power
#: width 2 zeta in the spatial frequency seen by the tyres (Omega = omega / v): the
#: default grid takes at least RESONANCE_POINTS / zeta points per e-fold (four across
#: the half-power band: one four-point panel), at most MAX_POINTS_PER_EFOLD, over the
#: band the peak sweeps at the case's speeds (:func:`resonance_bands`). With two points
#: across it (1 / zeta, before December 22) the peak's quadrature error depended on where
#: the nodes fell and the error estimate's half grid did not see it: against 8 times the
#: points, DAF errors up to 5.5e-3 (a six-axle truck, 50 m span, 25 m/s; the estimate
#: said 2.6e-3), 1.5e-3 (a two-axle truck, 30 m, 15 m/s) and 6.0e-4 (Example 2); with four,
#: 5.1e-5, 3.2e-5 and 1.3e-5, for 20-80 % more nodes (docs/method.md, "Resonance bands").
#: The bridge's own modes take the same density (with 1.5 / zeta the three-span example's
#: interior reactions at 15 m/s fell outside their error estimate, up to 3 times).
RESONANCE_POINTS = 2.0
MAX_POINTS_PER_EFOLD = 400


def resolve(
    bridge: ModalBridge,
    vehicle: Vehicle,
    roughness: Roughness,
    speeds: np.ndarray,
    settings: AnalysisSettings,
) -> Resolution:
    """Choose modes, time step and frequency points from the physics.

    * modes: highest bridge frequency at least 2.5 x the vehicle's highest mode
      (the paper's 5 modes for Example 2; the same rule on a continuous bridge);
    * time step: see :data:`STEP_RESOLUTION` and :data:`VEHICLE_STEP_RESOLUTION`;
    * frequency points: :data:`POINTS_PER_EFOLD` per e-fold of the band, more where a
      lightly damped vehicle mode resonates at the case's speeds
      (:data:`RESONANCE_POINTS`, :func:`resonance_bands`) and where a bridge mode does.
    """
    wv = vm.natural_frequencies(vehicle)
    w_high = float(wv.max()) if wv.size else 0.0
    modes = bridge.default_modes(w_high)
    omega = bridge.frequencies(modes)
    w1 = float(omega[0])
    vmax = float(np.max(speeds))
    k_high = float(bridge.wavenumbers(modes)[-1])  # [rad/m]
    w_pass = k_high * vmax
    w_vehicle = float(wv[wv < 4 * w1].max()) if np.any(wv < 4 * w1) else 0.0
    w_slow = max(w1, w_pass, w_vehicle * STEP_RESOLUTION / VEHICLE_STEP_RESOLUTION)
    w_fast = float(omega[-1])
    dt_max = 0.95 * np.pi / w_fast
    dt = (
        settings.time_step
        if settings.time_step is not None
        else min(STEP_RESOLUTION / w_slow, FAST_MODE_PHASE / w_fast)
    )
    lo, hi = roughness.band
    npts = settings.frequency_points
    dense: tuple[tuple[float, float, float], ...] = ()
    if npts is None:
        npts = max(MIN_FREQUENCY_POINTS, int(np.ceil(POINTS_PER_EFOLD * np.log(hi / lo))))
        dense = resonance_bands(vehicle, speeds, (lo, hi), npts / np.log(hi / lo))
        dense = dense + _resonances(omega, bridge.damping_ratios(modes), speeds, (lo, hi),
                                    npts / np.log(hi / lo))
    return Resolution(
        modes=int(modes),
        time_step=float(dt),
        frequency_points=int(npts),
        band=(float(lo), float(hi)),
        max_time_step=float(max(dt, dt_max)),
        knot_spacing=float(KNOT_PHASE / k_high),
        dense_bands=dense,
    )


#: A resonance moves over [w / v_max, w / v_min] in the spatial frequency; its band
#: reaches RESONANCE_MARGIN + RESONANCE_WIDTHS * zeta e-folds beyond that, where the
#: peak's tails are coarse enough for the base spacing (1/32 e-fold resolves a
#: Lorentzian tail from about 3/32 from its centre on).
RESONANCE_MARGIN = 0.1
RESONANCE_WIDTHS = 5.0


def resonance_bands(
    vehicle: Vehicle, speeds: np.ndarray, band: tuple[float, float], base_per_efold: float
) -> tuple[tuple[float, float, float], ...]:
    """Dense bands of the default grid around the lightly damped vehicle resonances.

    A vehicle mode of damping ratio zeta is a peak of relative half-power width
    2 zeta in the spatial frequency its tyres see (``Omega = omega / v``); where
    ``RESONANCE_POINTS / zeta`` points per e-fold (at most
    :data:`MAX_POINTS_PER_EFOLD`) exceed ``base_per_efold``, the band it sweeps over
    the speeds gets that density. Returns ``(Omega_lo [rad/m], Omega_hi [rad/m],
    density / base_per_efold)`` per band, clipped to ``band`` (the paper's vehicles,
    3.4 % and more, have bands of up to 1.9 times the base density).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (its modes on a rigid road, :func:`~.vehicle.modal_damping`).
    speeds : numpy.ndarray
        The case's speeds. [m/s]
    band : tuple of float
        Spatial-frequency band of the PSD. [rad/m]
    base_per_efold : float
        Points per e-fold of the base grid. [-]
    """
    return _resonances(*vm.modal_damping(vehicle), speeds, band, base_per_efold)


def _resonances(ws, zetas, speeds, band, base_per_efold) -> tuple[tuple[float, float, float], ...]:
    """Dense bands of the modes of circular frequencies ``ws`` [rad/s] and damping
    ratios ``zetas`` [-] (:func:`resonance_bands`)."""
    lo, hi = band
    v = np.asarray(speeds, dtype=float)
    out = []
    for w, zeta in zip(ws, zetas, strict=True):
        per_efold = min(MAX_POINTS_PER_EFOLD, RESONANCE_POINTS / max(float(zeta), 1e-12))
        if per_efold <= base_per_efold or w <= 0:
            continue
        m = np.exp(RESONANCE_MARGIN + RESONANCE_WIDTHS * float(zeta))
        a, b = max(lo, w / v.max() / m), min(hi, w / v.min() * m)
        if a < b:
            out.append((float(a), float(b), float(per_efold / base_per_efold)))
    return tuple(out)


def _base_edges(
    band: tuple[float, float], points: int, order: int, dense=()
) -> np.ndarray:
    """Panel edges before the same-track split: log-spaced at ``points`` over the band,
    ``ratio`` times denser inside each of the ``dense`` bands (where they overlap, the
    densest)."""
    lo, hi = band
    if not dense:
        return np.geomspace(lo, hi, max(1, int(np.ceil(points / order))) + 1)
    u0, u1 = np.log(lo), np.log(hi)
    cuts = sorted_unique(np.clip(np.log(np.array(
        [lo, hi] + [x for a, b, _ in dense for x in (a, b)])), u0, u1))
    mid = 0.5 * (cuts[:-1] + cuts[1:])
    ratio = np.ones(mid.size)
    for a, b, r in dense:
        inside = (mid > np.log(a)) & (mid < np.log(b))
        ratio[inside] = np.maximum(ratio[inside], r)
    cum = np.concatenate([[0.0], np.cumsum(ratio * np.diff(cuts))]) * points / (u1 - u0)
    n_panels = max(1, int(np.ceil(cum[-1] / order)))
    edges = np.exp(np.interp(np.linspace(0.0, cum[-1], n_panels + 1), cum, cuts))
    edges[0], edges[-1] = lo, hi
    return edges


def panel_edges(
    band: tuple[float, float], points: int, longest_offset: float = 0.0, order: int = 4,
    dense=(),
) -> np.ndarray:
    """Edges of the quadrature panels over the band [rad/m]: ``ceil(points / order)``
    log-spaced panels (more in the ``dense`` bands, :attr:`Resolution.dense_bands`), each
    split so that none is wider than ``pi / longest_offset``, half a period of the
    ``exp(-i Omega S)`` factor of same-track axles."""
    edges = _base_edges(band, points, order, dense)
    if longest_offset <= 0:
        return edges
    cap = np.pi / longest_offset
    refined = [edges[:1]]
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        refined.append(np.linspace(a, b, int(np.ceil((b - a) / cap)) + 1)[1:])
    return np.concatenate(refined)


def quadrature_size(
    band: tuple[float, float], points: int, longest_offset: float = 0.0, order: int = 4,
    dense=(),
) -> int:
    """Number of nodes :func:`frequency_grid` would give, counted without building the
    split panels (the case loader's cost guard calls it for absurd inputs too)."""
    lo, hi = band
    if dense:
        widths = np.diff(_base_edges(band, points, order, dense))
    elif longest_offset <= 0:
        return max(1, int(np.ceil(points / order))) * order
    else:
        widths = np.diff(np.geomspace(lo, hi, max(1, int(np.ceil(points / order))) + 1))
    if longest_offset <= 0:
        return widths.size * order
    return int(np.sum(np.ceil(widths / (np.pi / longest_offset)))) * order


#: ``numpy.polynomial.legendre.leggauss(4)`` as numpy 2.4 gives it, bit for bit (the
#: weights are 3e-16 from the exact ones; tests/test_frequency_grid.py holds them within two
#: units in the last place of the installed numpy's): every analysis grid has four nodes per
#: panel, and ``numpy.polynomial`` costs each process (this one and the analysis's forked
#: child) about 6 ms to import. Read-only.
_GAUSS_4 = (
    np.array([-0.8611363115940526, -0.33998104358485626, 0.33998104358485626,
              0.8611363115940526]),
    np.array([0.34785484513745357, 0.6521451548625464, 0.6521451548625464,
              0.34785484513745357]),
)
for _a in _GAUSS_4:
    _a.flags.writeable = False


def _gauss_legendre(order: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights of the ``order``-point Gauss-Legendre rule on [-1, 1] [-]
    (read-only for four points)."""
    if order == 4:
        return _GAUSS_4
    return np.polynomial.legendre.leggauss(order)


def frequency_grid(
    band: tuple[float, float], points: int, longest_offset: float = 0.0, order: int = 4,
    dense=(),
) -> tuple[np.ndarray, np.ndarray]:
    """Quadrature nodes and weights over the band: Gauss-Legendre on the panels of
    :func:`panel_edges`. Returns ``(Omega [rad/m], weights [rad/m])``."""
    edges = panel_edges(band, points, longest_offset, order, dense)
    x, w = _gauss_legendre(order)
    a, b = edges[:-1, None], edges[1:, None]
    nodes = (0.5 * (b - a) * x + 0.5 * (a + b)).ravel()
    weights = (0.5 * (b - a) * w).ravel()
    return nodes, weights


def analysis_grid(
    resolution: Resolution, vehicle: Vehicle, axle_roughness: str
) -> tuple[np.ndarray, np.ndarray]:
    """The spatial-frequency quadrature of an analysis (spectral and Monte Carlo alike):
    panels narrowed for the phase of same-track axles only."""
    offset = vehicle.length if axle_roughness == "same-track" else 0.0
    nodes, weights = frequency_grid(resolution.band, resolution.frequency_points, offset,
                                    dense=resolution.dense_bands)
    return panel_subset(nodes, weights, resolution.panel_stride)


def grid_fields(resolution: Resolution) -> tuple:
    """What of ``resolution`` :func:`analysis_grid` reads besides the panel stride (runs
    that differ in the step or the modes only share their grid; a cache key)."""
    return (resolution.band, resolution.frequency_points, resolution.dense_bands)


def panel_subset(
    nodes: np.ndarray, weights: np.ndarray, stride: int, order: int = 4
) -> tuple[np.ndarray, np.ndarray]:
    """Every ``stride``-th panel of a grid from :func:`frequency_grid` (``order`` nodes per
    panel, in order), its weights times ``stride``; ``stride`` 1 returns the grid."""
    if stride <= 1:
        return nodes, weights
    keep = (np.arange(nodes.size) // order) % stride == 0
    return nodes[keep], weights[keep] * stride
