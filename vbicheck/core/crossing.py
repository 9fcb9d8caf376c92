"""One crossing: deterministic response and evolutionary spectral (random) response.

Both parts integrate the time-varying system of :mod:`.coupled` with the same
exponential integrator. Over each step ``[t_n, t_n + h]`` the system matrix
is frozen at the midpoint, ``A_m = V diag(lam) V^-1``; the homogeneous part is
propagated exactly, ``E = V exp(lam h) V^-1``, and so is a harmonic input
``b exp(i w t)``:

    s(t_n + h) = E s(t_n) + V [psi(lam, w) * (V^-1 b)] exp(i w t_n),
    psi = (exp(i w h) - exp(lam h)) / (i w - lam).

The error comes only from the time variation of A over a step (second order
in h). Step boundaries fall on the instants an axle enters or leaves the span,
where the tyre-damper term ``v Ct Phi'`` jumps.

Random part (the paper's Section 3.3): for each spatial frequency Omega the
complex response to the roughness ``r(x) = exp(i Omega x)`` is integrated
(all Omega together, one matrix product per step); with the one-sided PSD
``G(Omega)`` the variance of any output ``o`` is ``int G(Omega) |o(t, Omega)|^2 dOmega``.
For "same-track" axles one input vector carries the phases
``exp(-i Omega d_j)``; for "independent" axles each axle is its own input and
the variances add. The start is either the exact stationary response of the
vehicle on the rigid approach, ``(i w I - A_0)^-1 B_0 D``, or the response
from rest ``approach_length`` before the entrance (the paper), both exact
because the approach system is constant.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import PhysicsError
from . import coupled
from .bridge import Bridge
from .settings import AnalysisSettings, Resolution, analysis_grid
from .surface import Roughness, psd
from .vehicle import Vehicle

#: Largest condition number of an eigenvector basis accepted before the
#: step falls back to a direct (matrix exponential and solve) computation.
MAX_EIGENBASIS_CONDITION = 1e8
_BLOCK = 96  # steps per block (bounds memory: block x states x inputs complex)


@dataclass(frozen=True, eq=False)
class Crossing:
    """Histories of one crossing at one speed, random part per unit roughness coefficient.

    Outputs (rows of ``deterministic`` and ``variance``): 0 mid-span deflection
    [m], 1 mid-span moment [N m], 2.. contact force of each axle [N], last the
    body acceleration [m/s^2]. ``variance`` is per unit ``Sd(Omega0)``
    (multiply by Sd [m^3] for a class), so every class and peak factor is
    post-processing.

    Attributes: speed [m/s], time [s] (0 when the front axle enters), front
    (front-axle position) [m], on_span (n_axles, n_t) bool, resolution.
    """

    speed: float
    time: np.ndarray
    front: np.ndarray
    deterministic: np.ndarray
    variance: np.ndarray
    on_span: np.ndarray
    resolution: Resolution
    n_axles: int
    axle_roughness: str
    start: str

    @property
    def deflection(self) -> np.ndarray:
        """Deterministic mid-span deflection, downward positive. [m]"""
        return self.deterministic[coupled.DEFLECTION]

    @property
    def moment(self) -> np.ndarray:
        """Deterministic mid-span sagging moment. [N m]"""
        return self.deterministic[coupled.MOMENT]

    @property
    def axle_forces(self) -> np.ndarray:
        """Deterministic contact force of each axle, (n_axles, n_t). [N]"""
        return self.deterministic[2 : 2 + self.n_axles]

    @property
    def body_acceleration(self) -> np.ndarray:
        """Deterministic body acceleration. [m/s^2]"""
        return self.deterministic[-1]


def time_grid(bridge: Bridge, vehicle: Vehicle, speed: float, max_step: float) -> np.ndarray:
    """Time nodes from the front axle's entrance until the last axle leaves. [s]

    Every instant an axle enters or leaves the span is a node; between them
    the step is uniform and at most ``max_step``.
    """
    offsets = np.asarray(vehicle.axle_offsets, dtype=float)
    events = np.unique(np.concatenate([offsets, offsets + bridge.span]) / speed)
    events = events[events >= 0.0]
    if events[0] > 0:
        events = np.concatenate([[0.0], events])
    pieces = [events[:1]]
    for a, b in zip(events[:-1], events[1:], strict=True):
        m = max(1, int(np.ceil((b - a) / max_step - 1e-9)))
        pieces.append(np.linspace(a, b, m + 1)[1:])
    return np.concatenate(pieces)


def _phi1_scaled(z: np.ndarray) -> np.ndarray:
    """``(exp(z) - 1) / z`` computed without cancellation near 0 (small arrays)."""
    z = np.asarray(z, dtype=complex)
    out = np.empty_like(z)
    small = np.abs(z) < 0.25
    zs = z[~small]
    out[~small] = (np.exp(zs) - 1.0) / zs
    zz = z[small]
    term = np.ones_like(zz)
    acc = np.ones_like(zz)
    for k in range(2, 14):
        term = term * zz / k
        acc = acc + term
    out[small] = acc
    return out


#: below this |(i w - lam) h| the difference quotient in psi loses digits
_CANCELLATION = 1e-4


def _harmonic_gain(lam: np.ndarray, iw: np.ndarray, h) -> np.ndarray:
    """``psi = int_0^h exp(lam (h - t)) exp(i w t) dt`` for lam (..., n, 1), iw (..., 1, k).

    ``(exp(i w h) - exp(lam h)) / (i w - lam)``; only where ``|Re lam| h`` is
    tiny (an undamped mode) can ``i w - lam`` vanish, and there the series is used.
    """
    el = np.exp(lam * h)
    ew = np.exp(iw * h)
    d = iw - lam
    with np.errstate(divide="ignore", invalid="ignore"):
        psi = (ew - el) / d
    rows = np.abs(lam.real * h) < _CANCELLATION
    if np.any(rows):
        zh = d * h
        near = np.broadcast_to(rows, psi.shape) & (np.abs(zh) < 0.25)
        if np.any(near):
            elb = np.broadcast_to(el, psi.shape)[near]
            hb = np.broadcast_to(h, psi.shape)[near]
            psi[near] = elb * hb * _phi1_scaled(zh[near])
    return psi


def _eigensystem(A: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues, eigenvectors, inverse eigenvectors and condition estimate of each A."""
    lam, V = np.linalg.eig(A)
    Vinv = np.linalg.inv(V)
    cond = np.linalg.norm(V, axis=(1, 2)) * np.linalg.norm(Vinv, axis=(1, 2))
    return lam, V, Vinv, cond


def _input_cases(
    system: coupled.System,
    omega: np.ndarray,
    weights: np.ndarray,
    waviness: float,
    axle_roughness: str,
):
    """Roughness input vectors D (n_axles, n_cases), spatial frequency and weight per case."""
    v = system.speed
    gain = system.kt[:, None] + 1j * omega[None, :] * v * system.ct[:, None]  # (na, nO)
    qw = psd(omega, 1.0, waviness) * weights
    if axle_roughness == "same-track" or system.n_axles == 1:
        D = gain * np.exp(-1j * omega[None, :] * system.offsets[:, None])
        return D, omega, qw
    na = system.n_axles
    D = np.zeros((na, na * omega.size), dtype=complex)
    for j in range(na):
        D[j, j * omega.size : (j + 1) * omega.size] = gain[j]
    # each axle's own profile is referred to its own position: the phase
    # exp(-i Omega d_j) is a constant per case and drops out of |o|^2
    return D, np.tile(omega, na), np.tile(qw, na)


def analyse_crossing(
    bridge: Bridge,
    vehicle: Vehicle,
    roughness: Roughness,
    speed: float,
    settings: AnalysisSettings,
    resolution: Resolution,
    random: bool = True,
) -> Crossing:
    """Deterministic and random response of one crossing at ``speed`` [m/s].

    ``random=False`` skips the random part (variance zero).
    """
    if not (np.isfinite(speed) and speed > 0):
        raise PhysicsError(f"analysis.speeds: {speed!r} must be a finite speed > 0 m/s")
    system = coupled.build_system(bridge, vehicle, speed, resolution.modes)
    t = time_grid(bridge, vehicle, speed, resolution.time_step)
    front = speed * t
    h = np.diff(t)
    A, Bu, bd = coupled.state_matrices(system, speed * (t[:-1] + 0.5 * h))
    lam, V, Vinv, cond = _eigensystem(A)
    bad = cond > MAX_EIGENBASIS_CONDITION
    E = np.real((V * np.exp(lam * h[:, None])[:, None, :]) @ Vinv)
    if np.any(bad):
        from scipy.linalg import expm

        for n in np.flatnonzero(bad):
            E[n] = expm(A[n] * h[n])

    # deterministic part: constant (gravity) load over each step
    modal_load = np.einsum("kij,kj->ki", Vinv, bd)
    gd = np.real(
        np.einsum("kij,kj->ki", V, h[:, None] * _phi1_scaled(lam * h[:, None]) * modal_load)
    )
    for n in np.flatnonzero(bad):
        gd[n] = _direct_gain(A[n], h[n], np.zeros(1), bd[n][:, None])[:, 0].real
    Cn, Fn, o0 = coupled.output_matrices(system, front, *coupled.state_matrices(system, front))
    s = coupled.initial_deterministic_state(system)
    states = np.empty((t.size, system.n_state))
    states[0] = s
    for n in range(h.size):
        s = E[n] @ s + gd[n]
        states[n + 1] = s

    variance = np.zeros((system.n_outputs, t.size))
    if random and vehicle.n_dof > 0:
        variance = _random_part(
            system,
            roughness,
            settings,
            resolution,
            t,
            front,
            h,
            A,
            Bu,
            lam,
            V,
            Vinv,
            bad,
            E,
            Cn,
            Fn,
        )

    # Deterministic outputs are sampled finer than the step (dense output of
    # the same frozen-matrix solution) so that the peaks of the higher
    # symmetric modes in the moment are not missed; the variance, which
    # varies slowly, is interpolated onto the same grid.
    sub = _substeps(system, h)
    if sub > 1 and not np.any(bad):
        tau = h[:, None] * (np.arange(1, sub) / sub)[None, :]  # (steps, sub-1)
        y = np.einsum("kij,kj->ki", Vinv, states[:-1])
        g = np.einsum("kij,kj->ki", Vinv, bd)
        lt = lam[:, None, :] * tau[:, :, None]  # (steps, sub-1, n)
        inner = np.exp(lt) * y[:, None, :] + tau[:, :, None] * _phi1_scaled(lt) * g[:, None, :]
        dense = np.real(np.einsum("kij,ksj->ksi", V, inner))  # (steps, sub-1, n)
        t_fine = np.concatenate([(t[:-1, None] + tau), t[1:, None]], axis=1).ravel()
        t_fine = np.concatenate([t[:1], t_fine])
        st_fine = np.concatenate([dense, states[1:, None, :]], axis=1).reshape(-1, system.n_state)
        st_fine = np.concatenate([states[:1], st_fine])
        f_fine = speed * t_fine
        Cf, _, of = coupled.output_matrices(system, f_fine, *coupled.state_matrices(system, f_fine))
        det = np.einsum("kon,kn->ok", Cf, st_fine) + of.T
        variance = np.stack([np.interp(t_fine, t, row) for row in variance])
        t, front = t_fine, f_fine
    else:
        det = np.einsum("kon,kn->ok", Cn, states) + o0.T
    x = front[None, :] - system.offsets[:, None]
    return Crossing(
        speed=float(speed),
        time=t,
        front=front,
        deterministic=det,
        variance=variance,
        on_span=(x >= 0) & (x <= bridge.span),
        resolution=resolution,
        n_axles=system.n_axles,
        axle_roughness=settings.axle_roughness,
        start=settings.start,
    )


def _substeps(system: coupled.System, h: np.ndarray) -> int:
    """Output samples per step: the highest symmetric bridge mode at <= 0.5 rad per sample."""
    sym = system.omega[::2]
    return int(min(16, max(1, np.ceil(float(sym[-1]) * float(h.max()) / 0.5))))


def _direct_gain(A: np.ndarray, h: float, iw: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``int_0^h expm(A (h-t)) b_k exp(i w_k t) dt`` for each column b_k and frequency w_k,
    by solves (the fallback for steps whose eigenbasis is ill-conditioned)."""
    from scipy.linalg import expm

    E = expm(A * h)
    n = A.shape[0]
    out = np.empty((n, iw.size), dtype=complex)
    for k, w in enumerate(iw):
        M = w * np.eye(n) - A
        if abs(w) < 1e-300:
            # (expm(Ah) - I) A^-1 b via the augmented exponential
            aug = np.zeros((n + 1, n + 1))
            aug[:n, :n] = A * h
            aug[:n, n] = b[:, k].real * h
            out[:, k] = expm(aug)[:n, n]
        else:
            out[:, k] = np.linalg.solve(M, (np.exp(w * h) * np.eye(n) - E) @ b[:, k])
    return out


def _random_part(
    system, roughness, settings, resolution, t, front, h, A, Bu, lam, V, Vinv, bad, E, Cn, Fn
) -> np.ndarray:
    omega_grid, weights = analysis_grid(resolution, system.vehicle, settings.axle_roughness)
    D, omega, qw = _input_cases(
        system, omega_grid, weights, roughness.shape_model, settings.axle_roughness
    )
    iw = 1j * omega * system.speed  # temporal circular frequency of each case
    n_state, n_cases = system.n_state, omega.size

    # start of the random part: exact on the constant approach system
    A0, B0, _ = coupled.state_matrices(system, np.array([-1.0 - system.vehicle.length]))
    lam0, V0, Vinv0, _ = _eigensystem(A0)
    W0 = (Vinv0[0] @ B0[0]) @ D  # (n, cases)
    if settings.start == "stationary":
        s = V0[0] @ (W0 / (iw[None, :] - lam0[0][:, None]))
    else:
        ta = settings.approach_length / system.speed
        x_start = -settings.approach_length
        if ta == 0:
            s = np.zeros((n_state, n_cases), dtype=complex)
        else:
            s = V0[0] @ (_harmonic_gain(lam0[0][:, None], iw[None, :], ta) * W0)
            s = s * np.exp(1j * omega * x_start)[None, :]
    s = np.ascontiguousarray(s)

    variance = np.empty((Cn.shape[1], t.size))
    FD = Fn @ D  # (k, n_out, cases) feed-through of the input
    n_steps = h.size
    for b0 in range(0, t.size, _BLOCK):
        b1 = min(b0 + _BLOCK, t.size)
        phase = np.exp(1j * np.outer(front[b0:b1], omega))  # (b, cases) roughness phase at nodes
        # forcing of steps b0 .. min(b1, n_steps) - 1
        steps = np.arange(b0, min(b1, n_steps))
        if steps.size:
            WD = (Vinv[steps] @ Bu[steps]) @ D  # (b, n, cases)
            psi = _harmonic_gain(lam[steps][:, :, None], iw[None, None, :], h[steps][:, None, None])
            psi *= WD
            forcing = V[steps] @ psi
            forcing *= phase[: steps.size, None, :]
            for i, n in enumerate(steps):
                if bad[n]:
                    forcing[i] = _direct_gain(A[n], h[n], iw, Bu[n] @ D) * phase[i][None, :]
        block = np.empty((b1 - b0, n_state, n_cases), dtype=complex)
        block_r = block.view(np.float64)
        for i, n in enumerate(range(b0, b1)):
            block[i] = s
            if n < n_steps:
                nxt = E[n] @ block_r[i]
                s = nxt.view(np.complex128)
                s += forcing[i]
        out = (Cn[b0:b1] @ block_r).view(np.complex128)  # real C times complex states
        out += FD[b0:b1] * phase[:, None, :]
        outr = out.view(np.float64)
        outr *= outr
        variance[:, b0:b1] = ((outr[..., 0::2] + outr[..., 1::2]) @ qw).T
    return variance
    return variance
