"""Seeded Monte Carlo cross-check of the random part in the time domain.

Independent of the spectral route: each sample is a real road profile drawn
from the same one-sided PSD (a sum of cosines with random phases,
:func:`vbicheck.core.surface.harmonic_profile`), fed through the same coupled
equations (:mod:`.coupled`) but integrated with the classical fourth-order
Runge-Kutta method at a step resolving the highest frequency in play. The
ensemble standard deviation converges to the spectral sigma(t); the relative
standard error of a standard deviation from N samples is about ``1/sqrt(2N)``.

A stationary start is reproduced by a run-in from rest long enough for the
vehicle's slowest mode to decay by ``exp(-RUN_IN_DECAY)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import PhysicsError
from . import coupled
from .bridge import ModalBridge
from .model import Model
from .settings import AnalysisSettings, Resolution, analysis_grid
from .surface import Roughness, harmonic_profile
from .vehicle import Vehicle

RUN_IN_DECAY = (
    6.0  # e-folds of the slowest vehicle mode for a stationary start (variance bias < 0.5 %)
)
RK4_PHASE = 0.8  # rad per RK4 step at the highest frequency in play (Simpson error ~ 1e-4)


@dataclass(frozen=True, eq=False)
class EnsembleResult:
    """Ensemble standard deviations of the random outputs at chosen front-axle positions.

    Attributes
    ----------
    positions : numpy.ndarray
        Front-axle positions. [m]
    sigma : numpy.ndarray
        Shape (n_outputs, n_positions), per unit roughness coefficient, rows named by
        ``outputs`` (as in :class:`~vbicheck.core.crossing.Crossing`; read them with
        :meth:`sigma_of`).
    n_samples : int
        Ensemble size.
    seed : int
        Seed of the ensemble.
    time_step : float
        Time step of the RK4 integration. [s]
    outputs : tuple of str
        Output names, one per row of ``sigma``.
    """

    positions: np.ndarray
    sigma: np.ndarray
    n_samples: int
    seed: int
    time_step: float
    outputs: tuple[str, ...] = ()

    def sigma_of(self, name: str) -> np.ndarray:
        """Ensemble sigma of output ``name`` at each position, per unit ``sqrt(Sd)``."""
        return self.sigma[self.outputs.index(name)]

    @property
    def relative_standard_error(self) -> float:
        """Relative standard error of each sigma, ``1/sqrt(2N)``. [-]"""
        return 1.0 / np.sqrt(2.0 * self.n_samples)


def ensemble(
    bridge: ModalBridge,
    vehicle: Vehicle,
    roughness: Roughness,
    speed: float,
    settings: AnalysisSettings,
    resolution: Resolution,
    positions: np.ndarray,
    n_samples: int,
    seed: int,
    chunk: int = 250,
    progress=None,
) -> EnsembleResult:
    """:func:`model_ensemble` of ``Model(bridge, vehicle, roughness, settings)``."""
    return model_ensemble(
        Model(bridge, vehicle, roughness, settings), speed, resolution, positions, n_samples,
        seed, chunk=chunk, progress=progress,
    )


def ensemble_step(model: Model, system: coupled.System, resolution: Resolution,
                  omega: np.ndarray) -> tuple[float, float]:
    """The RK4 step [s] of :func:`model_ensemble` (it resolves the highest frequency in
    play: the approach and mid-span systems' eigenvalues and the fastest roughness
    frequency ``omega`` [rad/m] seen at the system's speed, at most the resolution's step)
    and its run-in before the start [m] (the approach at a rest start; else long enough
    for the slowest vehicle mode to decay)."""
    v = system.speed
    w_max = v * float(omega.max()) if omega.size else 0.0
    for x in (-1.0 - model.vehicle.length, model.bridge.length / 2):
        a = coupled.state_matrices(system, np.array([x]))[0][0]
        w_max = max(w_max, float(np.abs(np.linalg.eigvals(a)).max()))
    h = min(RK4_PHASE / w_max, resolution.time_step) if w_max > 0 else resolution.time_step
    if model.settings.start == "rest":
        return h, model.settings.approach_length
    return h, RUN_IN_DECAY / slowest_vehicle_decay(model.vehicle) * v


def model_ensemble(
    model: Model,
    speed: float,
    resolution: Resolution,
    positions: np.ndarray,
    n_samples: int,
    seed: int,
    chunk: int = 250,
    progress=None,
) -> EnsembleResult:
    """Monte Carlo sigma of every output when the front axle is at ``positions``.

    Parameters
    ----------
    model : Model
        Bridge, vehicle, roughness and settings.
    speed : float
        Vehicle speed. [m/s]
    resolution : Resolution
        Numerical resolution.
    positions : numpy.ndarray
        Front-axle positions. [m]
    n_samples : int
        Ensemble size.
    seed : int
        Fixes the random phases (reported with the result).

    Raises
    ------
    PhysicsError
        No position is past the start of the run (the approach or run-in before the
        bridge): there would be nothing to integrate; no position or a non-finite one; an
        ensemble of fewer than one sample.
    """
    bridge, vehicle, roughness, settings = (
        model.bridge, model.vehicle, model.roughness, model.settings
    )
    system = coupled.build_system(bridge, vehicle, speed, resolution.modes, model.effects)
    v = system.speed
    omega, weights = analysis_grid(resolution, vehicle, settings.axle_roughness)
    amp = np.sqrt(2.0 * roughness.shape(omega) * weights)

    h_target, run_in = ensemble_step(model, system, resolution, omega)
    positions = np.asarray(positions, dtype=float).ravel()
    if positions.size == 0 or not np.all(np.isfinite(positions)):
        raise PhysicsError(f"positions: {positions.tolist()!r} must be one or more finite "
                           "front-axle positions [m]")
    if int(n_samples) != n_samples or n_samples < 1:
        raise PhysicsError(f"n_samples: {n_samples!r} must be a whole number of at least 1")
    t_end = float(positions.max()) / v
    t_start = -run_in / v
    if not t_end > t_start:
        # a run of no steps (or of a negative number): nothing to integrate
        raise PhysicsError(
            f"positions: largest {float(positions.max())!r} m must be past the start of the "
            f"run at {-run_in!r} m"
        )
    n_steps = int(np.ceil((t_end - t_start) / h_target))
    h = (t_end - t_start) / n_steps
    # each requested position is sampled at the nearest node of this grid
    t_nodes = t_start + h * np.arange(n_steps + 1)
    idx = np.clip(np.round((positions / v - t_start) / h).astype(int), 0, n_steps)
    t_nodes_at = t_start + h * idx

    rng = np.random.default_rng(seed)
    n_profiles = 1 if settings.axle_roughness == "same-track" else system.n_axles
    sums = np.zeros((system.n_outputs, positions.size))
    done = 0
    while done < n_samples:
        m = min(chunk, n_samples - done)
        theta = rng.uniform(0.0, 2.0 * np.pi, size=(n_profiles, omega.size, m))
        sums += _chunk(system, omega, amp, theta, t_nodes, h, idx, t_nodes_at)
        done += m
        if progress:
            progress(done, n_samples)
    sigma = np.sqrt(sums / n_samples)
    return EnsembleResult(
        positions=v * t_nodes_at,
        sigma=sigma,
        n_samples=int(n_samples),
        seed=int(seed),
        time_step=float(h),
        outputs=system.outputs,
    )


def slowest_vehicle_decay(vehicle: Vehicle) -> float:
    """Smallest decay rate ``-Re(lambda)`` of the vehicle on a rigid road. [1/s]"""
    from .vehicle import rigid_road_matrices

    c, k = rigid_road_matrices(vehicle)
    n = vehicle.n_dof
    minv = np.linalg.inv(vehicle.mass)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])
    rates = -np.linalg.eigvals(a).real
    rates = rates[rates > 0]
    return float(rates.min()) if rates.size else 1.0


_profile = harmonic_profile  # the one profile synthesis (core/surface.py)


def _inputs(system, x_front: np.ndarray, omega, ac, as_):
    """Roughness input u = Kt r + v Ct r' of every axle at front positions, (len(x), na, m)."""
    na = system.n_axles
    out = np.empty((x_front.size, na, ac.shape[-1]))
    for j in range(na):
        p = min(j, ac.shape[0] - 1)
        r, dr = _profile(x_front - system.offsets[j], omega, ac[p], as_[p])
        out[:, j, :] = system.kt[j] * r + system.speed * system.ct[j] * dr
    return out


def _chunk(system, omega, amp, theta, t_nodes, h, idx, t_at) -> np.ndarray:
    """Sum over the chunk's samples of the squared random outputs at the sample nodes."""
    v = system.speed
    ac = amp[None, :, None] * np.cos(theta)
    as_ = amp[None, :, None] * np.sin(theta)
    m = theta.shape[-1]
    s = np.zeros((system.n_state, m))
    want = {int(k): i for i, k in enumerate(idx)}
    result = np.zeros((system.n_outputs, idx.size))
    n_steps = t_nodes.size - 1
    block = 400
    for b0 in range(0, n_steps, block):
        b1 = min(b0 + block, n_steps)
        # stage times: t_n, t_n + h/2, t_n + h for n in [b0, b1)
        tt = t_nodes[b0] + 0.5 * h * np.arange(2 * (b1 - b0) + 1)
        xs = v * tt
        A, Bu, _ = coupled.state_matrices(system, xs)
        U = _inputs(system, xs, omega, ac, as_)
        if b0 == 0 and 0 in want:
            result[:, want[b0]] = _outputs_sq(system, xs[0], s, U[0])
        for i in range(b1 - b0):
            k0, k1, k2 = 2 * i, 2 * i + 1, 2 * i + 2
            f0 = A[k0] @ s + Bu[k0] @ U[k0]
            s1 = s + 0.5 * h * f0
            f1 = A[k1] @ s1 + Bu[k1] @ U[k1]
            s2 = s + 0.5 * h * f1
            f2 = A[k1] @ s2 + Bu[k1] @ U[k1]
            s3 = s + h * f2
            f3 = A[k2] @ s3 + Bu[k2] @ U[k2]
            s = s + (h / 6.0) * (f0 + 2.0 * f1 + 2.0 * f2 + f3)
            n = b0 + i + 1
            if n in want:
                result[:, want[n]] = _outputs_sq(system, xs[k2], s, U[k2])
    return result


def _outputs_sq(system, x_front: float, s: np.ndarray, u: np.ndarray) -> np.ndarray:
    x = np.array([x_front])
    C, F, _ = coupled.output_matrices(system, x)
    o = C[0] @ s + F[0] @ u
    return (o**2).sum(axis=1)
