"""One crossing: deterministic response and evolutionary spectral (random) response.

Both parts integrate the time-varying system of :mod:`.coupled` with the same
exponential integrator. Over each step ``[t_n, t_n + h]`` the system matrix
is frozen at the midpoint, ``A_m = V diag(lam) V^-1``; the homogeneous part is
propagated exactly, ``E = V exp(lam h) V^-1``, and so is a harmonic input
``b exp(i w t)``:

    s(t_n + h) = E s(t_n) + V [psi(lam, w) * (V^-1 b)] exp(i w t_n),
    psi = (exp(i w h) - exp(lam h)) / (i w - lam).

The error comes only from the time variation of A over a step (second order
in h). Step boundaries fall on the instants an axle passes a support (enters,
leaves, or crosses an interior support), where the tyre-damper term ``v Ct Phi'``
jumps.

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

How it is computed (:func:`_random_part`): the eigensystems, propagators and harmonic
forcing are exact at knots and cubic in between (:mod:`.knots`); each state is carried
without its fast phase, ``s~ = exp(-i Omega x) s``, which steps as
``s~' = exp(-i Omega dx) (E s~ + g)`` with ``g`` the forcing without its phase (the exact
rotation of each distinct step length), so that the outputs ``|C s + F u| = |C s~ + F D|``
need no phase; the inputs ride below the state in the block buffer, so one real product
``[C F] [s~; D]`` gives a block's outputs.
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from dataclasses import dataclass, field

import numpy as np

from ..errors import PhysicsError
from . import coupled, knots
from .bridge import ModalBridge
from .linalg import one_blas_thread, sorted_unique, unique_groups
from .model import Model
from .propagation import _direct_gain, _eigensystem, _harmonic_gain, _phi1_scaled  # noqa: F401
from .settings import AnalysisSettings, Resolution, panel_subset
from .surface import Roughness, psd
from .vehicle import Vehicle

#: Largest condition number of an eigenvector basis accepted before the
#: step falls back to a direct (matrix exponential and solve) computation.
MAX_EIGENBASIS_CONDITION = 1e8
#: nodes per block of outputs (the states of a block are kept for one product with the
#: output matrices; small enough to stay in the processor's cache)
BLOCK = 8
#: knots whose forcing is computed at a time (:class:`_KnotForcing`)
KNOT_CHUNK = 32
#: distinct step lengths whose rotation of the states is held as a whole (states x cases)
#: array (:func:`_rotation_arrays`): the most frequent ones, which take nearly every step
ROTATION_ARRAYS = 2
#: (states x cases) complex arrays the random part holds at once: a block of states, the
#: knots' forcing and the rotations (``vbicheck.case.cost`` bounds the memory with it)
RANDOM_WORKSPACE = BLOCK + 1 + KNOT_CHUNK + knots.ORDER + ROTATION_ARRAYS


@dataclass(frozen=True, eq=False)
class Crossing:
    """Histories of one crossing at one speed, random part per unit roughness coefficient.

    Outputs are read by name (:meth:`history`, :meth:`variance_of`): every load
    effect of the model (``deflection:span-1``, ``moment:support-2``, ... in its
    design sense, m, N m or N), ``force:axle-J`` [N] and ``acceleration:body``
    [m/s^2]; ``outputs`` lists them in row order. ``variance`` is per unit
    ``Sd(Omega0)`` (multiply by Sd [m^3] for a class), so every class and peak
    factor is post-processing.

    Attributes
    ----------
    speed : float
        Vehicle speed. [m/s]
    time : numpy.ndarray
        Time, 0 when the front axle enters. [s]
    front : numpy.ndarray
        Front-axle position. [m]
    deterministic : numpy.ndarray
        Deterministic history of every output, one row per entry of ``outputs``.
    variance : numpy.ndarray
        Variance history of every output per unit ``Sd(Omega0)``, one row per entry of
        ``outputs``. [unit^2 / m^3]
    on_span : numpy.ndarray
        Shape (n_axles, n_t), bool: axle on the bridge.
    resolution : Resolution
        Numerical settings used.
    n_axles : int
        Number of axles.
    axle_roughness : str
        "same-track" or "independent" (module docstring).
    start : str
        Start of the random part (``settings.start``, module docstring).
    outputs : tuple of str
        Output names in row order.
    events : numpy.ndarray
        Indices of the samples at which an axle is over a support: shears and
        reactions jump there.
    variance_subset : numpy.ndarray or None
        When asked (``crossing(..., subset=k)``): the variance from every k-th quadrature
        panel with k times its weights, as the run at ``panel_stride = k`` integrates it
        (the mode-truncation companion of the error estimate compares with it).
        [unit^2 / m^3]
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
    outputs: tuple[str, ...] = ()
    events: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    variance_subset: np.ndarray | None = None

    def row(self, name: str) -> int:
        """Row of the output ``name`` in ``deterministic`` and ``variance``."""
        try:
            return self.outputs.index(name)
        except ValueError:
            raise KeyError(f"no output {name!r}; outputs are {', '.join(self.outputs)}") from None

    def history(self, name: str) -> np.ndarray:
        """Deterministic history of the output ``name`` (m, N m, N or m/s^2)."""
        return self.deterministic[self.row(name)]

    def variance_of(self, name: str) -> np.ndarray:
        """Variance history of ``name`` per unit roughness coefficient ([unit]^2 / m^3)."""
        return self.variance[self.row(name)]

    def sigma(self, name: str, coefficient: float) -> np.ndarray:
        """RMS history of ``name`` for roughness coefficient ``Sd(Omega0)`` [m^3]."""
        return np.sqrt(np.clip(self.variance_of(name), 0.0, None) * coefficient)

    @property
    def deflection(self) -> np.ndarray:
        """Deterministic mid-span deflection of span 1, downward positive. [m]"""
        return self.history("deflection:span-1")

    @property
    def moment(self) -> np.ndarray:
        """Deterministic mid-span sagging moment of span 1. [N m]"""
        return self.history("moment:span-1")

    @property
    def axle_forces(self) -> np.ndarray:
        """Deterministic contact force of each axle, (n_axles, n_t). [N]"""
        return np.stack([self.history(coupled.axle_force_name(j)) for j in range(self.n_axles)])

    @property
    def body_acceleration(self) -> np.ndarray:
        """Deterministic body acceleration. [m/s^2]"""
        return self.history(coupled.BODY_ACCELERATION)


def event_positions(bridge: ModalBridge, vehicle: Vehicle) -> np.ndarray:
    """Front-axle positions [m] at which some axle passes a support (sorted, >= 0)."""
    offsets = np.asarray(vehicle.axle_offsets, dtype=float)
    events = sorted_unique(offsets[:, None] + bridge.supports[None, :])
    return events[events >= 0.0]


def time_grid(bridge: ModalBridge, vehicle: Vehicle, speed: float, max_step: float) -> np.ndarray:
    """Time nodes from the front axle's entrance until the last axle leaves.

    Every instant an axle passes a support is a node; between them the step is
    uniform and at most ``max_step``.

    Parameters
    ----------
    bridge : ModalBridge
        The bridge.
    vehicle : Vehicle
        The vehicle.
    speed : float
        Vehicle speed. [m/s]
    max_step : float
        Largest step. [s]

    Returns
    -------
    numpy.ndarray
        Time nodes. [s]
    """
    events = sorted_unique(event_positions(bridge, vehicle) / speed)
    if events[0] > 0:
        events = np.concatenate([[0.0], events])
    pieces = [events[:1]]
    for a, b in zip(events[:-1], events[1:], strict=True):
        m = max(1, int(np.ceil((b - a) / max_step - 1e-9)))
        pieces.append(np.linspace(a, b, m + 1)[1:])
    return np.concatenate(pieces)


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
    bridge: ModalBridge,
    vehicle: Vehicle,
    roughness: Roughness,
    speed: float,
    settings: AnalysisSettings,
    resolution: Resolution,
    random: bool = True,
) -> Crossing:
    """:func:`crossing` of ``Model(bridge, vehicle, roughness, settings)`` at ``speed``.

    Parameters
    ----------
    bridge : ModalBridge
        The bridge.
    vehicle : Vehicle
        The vehicle.
    roughness : Roughness
        The road roughness.
    speed : float
        Vehicle speed. [m/s]
    settings : AnalysisSettings
        Analysis settings.
    resolution : Resolution
        Numerical resolution.
    random : bool
        False skips the random part (variance zero).
    """
    return crossing(Model(bridge, vehicle, roughness, settings), speed, resolution, random)


def crossing(model: Model, speed: float, resolution: Resolution, random: bool = True,
             subset: int = 0) -> Crossing:
    """Deterministic and random response of one crossing of ``model`` at ``speed``.

    Parameters
    ----------
    model : Model
        Bridge, vehicle, roughness and settings.
    speed : float
        Vehicle speed. [m/s]
    resolution : Resolution
        Numerical resolution.
    random : bool
        ``random=False`` skips the random part (variance zero).
    subset : int
        k > 1 also integrates the variance over every k-th panel
        (:attr:`Crossing.variance_subset`).

    Returns
    -------
    Crossing
        Histories of the crossing.
    """
    if not (np.isfinite(speed) and speed > 0):
        raise PhysicsError(f"analysis.speeds: {speed!r} must be a finite speed > 0 m/s")
    with one_blas_thread():
        return _crossing(model, speed, resolution, random, subset)


def _crossing(model: Model, speed: float, resolution: Resolution, random: bool,
              subset: int) -> Crossing:
    bridge, vehicle, roughness, settings = (
        model.bridge, model.vehicle, model.roughness, model.settings
    )
    system = coupled.build_system(bridge, vehicle, speed, resolution.modes, model.effects)
    t = time_grid(bridge, vehicle, speed, resolution.time_step)
    front = speed * t
    h = np.diff(t)
    event_t = sorted_unique(event_positions(bridge, vehicle) / speed)
    # the slowly varying parts exactly at the knots, interpolated at the other steps
    kp = knots.plan(t, event_t, speed, resolution.knot_spacing / speed)
    A, Bu, bd = coupled.state_matrices(system, kp.x)
    lam, V, Vinv, cond = _eigensystem(A)
    bad = cond > MAX_EIGENBASIS_CONDITION
    hk = kp.h
    Ek = np.real((V * np.exp(lam * hk[:, None])[:, None, :]) @ Vinv)
    # deterministic part: constant (gravity) load over each step
    gdk = np.real(np.einsum(
        "kij,kj->ki", V,
        hk[:, None] * _phi1_scaled(lam * hk[:, None]) * np.einsum("kij,kj->ki", Vinv, bd)))
    if np.any(bad):
        from scipy.linalg import expm

        for n in np.flatnonzero(bad):
            Ek[n] = expm(A[n] * hk[n])
            gdk[n] = _direct_gain(A[n], hk[n], np.zeros(1), bd[n][:, None])[:, 0].real
    E = kp.interpolate(Ek)
    gd = kp.interpolate(gdk)
    # Deterministic outputs are sampled finer than the step (dense output of
    # the same frozen-matrix solution) so that the peaks of the higher modes
    # in the moments are not missed; the variance, which varies slowly, is
    # interpolated onto the same grid. The random part needs the output matrices at
    # the nodes only; the deterministic outputs are formed without them.
    sub = _substeps(system, h)
    dense_output = sub > 1 and not np.any(bad)
    if dense_output:
        frac = np.arange(1, sub) / sub
        tau = h[:, None] * frac[None, :]
        t_fine = np.concatenate([(t[:-1, None] + tau), t[1:, None]], axis=1).ravel()
        t_fine = np.concatenate([t[:1], t_fine])
        f_fine = speed * t_fine
        geo_fine = coupled.geometry(system, f_fine)
        geo = geo_fine[::sub]  # the nodes are every sub-th fine position
    else:
        geo = coupled.geometry(system, front)
    Cn, Fn, _ = coupled.output_matrices(system, front, geo)
    s = coupled.initial_deterministic_state(system)
    states = np.empty((t.size, system.n_state))
    states[0] = s
    for n in range(h.size):
        s = E[n] @ s + gd[n]
        states[n + 1] = s

    variance = np.zeros((system.n_outputs, t.size))
    variance_subset = variance if subset > 1 else None
    if random and vehicle.n_dof > 0:
        variance, variance_subset = _random_part(
            system, roughness, settings, model.analysis_grid(resolution), t, front, kp,
            (A, Bu, lam, V, Vinv, bad), E, Cn, Fn, subset)

    if dense_output:
        lt = lam[:, None, :] * (hk[:, None] * frac[None, :])[:, :, None]  # (knots, sub-1, n)
        VinvB = np.einsum("kij,kj->ki", Vinv, bd)
        Et = np.real((V[:, None, :, :] * np.exp(lt)[:, :, None, :]) @ Vinv[:, None, :, :])
        gt = np.real(V[:, None, :, :] @ ((hk[:, None, None] * frac[None, :, None])
                                         * _phi1_scaled(lt) * VinvB[:, None, :])[..., None])[..., 0]
        dense = np.empty((h.size, sub - 1, system.n_state))
        for c0 in range(0, h.size, 512):
            c = slice(c0, min(c0 + 512, h.size))
            Ei = kp.interpolate(Et, c)
            dense[c] = (Ei @ states[:-1][c][:, None, :, None])[..., 0] + kp.interpolate(gt, c)
        st_fine = np.concatenate([dense, states[1:, None, :]], axis=1).reshape(-1, system.n_state)
        st_fine = np.concatenate([states[:1], st_fine])
        det = coupled.deterministic_outputs(system, f_fine, st_fine, geo_fine)
        on_nodes, variance = variance, np.stack([np.interp(t_fine, t, row) for row in variance])
        if variance_subset is not None:  # the same array without a random part
            variance_subset = variance if variance_subset is on_nodes else np.stack(
                [np.interp(t_fine, t, row) for row in variance_subset])
        t, front = t_fine, f_fine
    else:
        det = coupled.deterministic_outputs(system, front, states, geo)
    x = front[None, :] - system.offsets[:, None]
    k = np.clip(np.searchsorted(t, event_t), 0, t.size - 1)
    events = k[np.abs(t[k] - event_t) <= 1e-9 * max(float(t[-1]), 1e-12)]
    return Crossing(
        speed=float(speed),
        time=t,
        front=front,
        deterministic=det,
        variance=variance,
        variance_subset=variance_subset,
        on_span=(x >= 0) & (x <= bridge.length),
        resolution=resolution,
        n_axles=system.n_axles,
        axle_roughness=settings.axle_roughness,
        start=settings.start,
        outputs=system.outputs,
        events=events,
    )


#: a mode whose coefficient in every deflection and moment output is below this
#: fraction of the largest does not show in them (an antisymmetric mode at mid-span)
_SILENT_MODE = 1e-9


def _substeps(system: coupled.System, h: np.ndarray) -> int:
    """Output samples per step: the highest bridge mode that shows in a deflection or
    moment output at <= 0.5 rad per sample (shears and reactions share the grid)."""
    kinds = [i for i, e in enumerate(system.effects) if e.kind in ("deflection", "moment")]
    c = np.abs(system.c_effects[kinds]) if kinds else np.ones((1, system.modes))
    shows = np.any(c > _SILENT_MODE * c.max(axis=1, keepdims=True), axis=0)
    w = float(system.omega[np.flatnonzero(shows)[-1]]) if np.any(shows) else float(system.omega[0])
    return int(min(16, max(1, np.ceil(w * float(h.max()) / 0.5))))


def _random_part(system, roughness, settings, grid, t, front, kp, eigen, E, Cn, Fn,
                 subset=0):
    """Variance history of every output per unit roughness coefficient (n_out, n_t), and
    (``subset`` k > 1) the same from every k-th panel with k times its weights, or None.
    ``grid``: the analysis's quadrature, (nodes [rad/m], weights [rad/m])."""
    A, Bu, lam, V, Vinv, bad = eigen
    omega_grid, weights = grid
    D, omega, qw = _input_cases(
        system, omega_grid, weights, roughness.shape_model, settings.axle_roughness
    )
    iw = 1j * omega * system.speed  # temporal circular frequency of each case
    n_state, n_cases = system.n_state, omega.size

    # start of the random part: exact on the constant approach system
    A0, B0, _ = coupled.state_matrices(system, np.array([-1.0 - system.vehicle.length]))
    lam0, V0, Vinv0, cond0 = _eigensystem(A0)
    # an ill-conditioned (near-defective) approach system, e.g. a critically damped
    # vehicle, is solved directly like the steps (MAX_EIGENBASIS_CONDITION)
    direct0 = bool(cond0[0] > MAX_EIGENBASIS_CONDITION)
    W0 = (Vinv0[0] @ B0[0]) @ D  # (n, cases)
    if settings.start == "stationary":
        if direct0:
            M = iw[:, None, None] * np.eye(n_state) - A0[0]
            s = np.linalg.solve(M, (B0[0] @ D).T[:, :, None])[:, :, 0].T
        else:
            s = V0[0] @ (W0 / (iw[None, :] - lam0[0][:, None]))
    else:
        ta = settings.approach_length / system.speed
        x_start = -settings.approach_length
        if ta == 0:
            s = np.zeros((n_state, n_cases), dtype=complex)
        else:
            if direct0:
                s = _direct_gain(A0[0], ta, iw, B0[0] @ D)
            else:
                s = V0[0] @ (_harmonic_gain(lam0[0][:, None], iw[None, :], ta) * W0)
            s = s * np.exp(1j * omega * x_start)[None, :]
    s = np.ascontiguousarray(s)

    # outputs that are the same linear function of the state and input (the shear at an
    # end support is its reaction) are computed once
    rows, first = _distinct_rows(Cn, Fn)
    # the inputs ride below the state in each block (rows n_state: of the buffer), so that
    # one product [C F] [s; u] gives the outputs (a separate complex F u with its two or so
    # columns cost half the C product)
    CF = np.concatenate([Cn[:, rows], Fn[:, rows]], axis=2)
    # weights of the interleaved real and imaginary parts (and of the panel subset)
    qw2 = np.repeat(qw, 2)[:, None]
    if subset > 1:
        w_sub = panel_subset(np.arange(weights.size), weights, subset)
        keep = np.zeros(weights.size)
        keep[w_sub[0]] = subset
        qs = _input_cases(system, omega_grid, weights * keep, roughness.shape_model,
                          settings.axle_roughness)[2]
        qw2 = np.concatenate([qw2, np.repeat(qs, 2)[:, None]], axis=1)
    var_u = np.empty((qw2.shape[1], rows.size, t.size))
    n_steps = t.size - 1
    # The state is carried without the fast roughness phase: s~ = exp(-i Omega x) s
    # (columnwise), which steps as s~' = exp(-i Omega dx) (E s~ + g) with g the forcing
    # without its phase, and the outputs |C s + F u| = |C s~ + F D| need no phase at all.
    # Rows n_state: of the buffer hold the constant inputs D below the state.
    block_buf = np.empty((BLOCK + 1, n_state + D.shape[0], n_cases), dtype=complex)
    block_buf[0, :n_state] = s * np.exp(-1j * omega * front[0])[None, :]
    block_buf[:, n_state:] = D
    out_buf = np.empty((BLOCK, rows.size, 2 * n_cases))
    rotation, which = _step_rotations(front, omega)
    back = _rotation_arrays(np.conj(rotation), which, n_state)
    length_of = which.tolist()  # each step's distinct length, as a list for the loop
    knot_forcing = _KnotForcing(kp, A, Bu, lam, V, Vinv, bad, D, iw)
    g_buf = np.empty((BLOCK, n_state, n_cases), dtype=complex)
    g_buf_r = g_buf.reshape(BLOCK, -1).view(np.float64)
    # the states of the block's slots (complex, and as real rows for the products) and the
    # forcing's, as views made once: the step loop below runs once per step and case run
    slot = [block_buf[i, :n_state] for i in range(BLOCK + 1)]
    slot_r = [x.view(np.float64) for x in slot]
    forcing = list(g_buf)
    # the steps where the four knots change (a run of steps between two shares them)
    changes = (np.flatnonzero(np.diff(kp.base)) + 1).tolist()
    for b0 in range(0, t.size, BLOCK):
        b1 = min(b0 + BLOCK, t.size)
        nb = b1 - b0
        # steps b0 .. s1 - 1 give the nodes b0 + 1 .. s1 (s1 = b1: the next block's start)
        s1 = min(b1, n_steps)
        block = block_buf[: nb + 1]
        block_r = block.view(np.float64)
        if s1 > b0:
            # the forcing of the block's steps from their four knots each (one product per
            # run of steps that share them)
            gr, k0 = knot_forcing.window(b0, s1 - 1)
            cuts = [0, *(c - b0 for c in changes[bisect_right(changes, b0):
                                                   bisect_left(changes, s1)]), s1 - b0]
            for a, b in zip(cuts[:-1], cuts[1:], strict=True):
                j = int(kp.base[b0 + a]) - k0
                np.matmul(kp.weights[b0 + a : b0 + b], gr[j : j + knots.ORDER],
                          out=g_buf_r[a:b])
        for i in range(s1 - b0):
            n = b0 + i
            np.matmul(E[n], slot_r[i], out=slot_r[i + 1])
            state = slot[i + 1]
            state += forcing[i]
            state *= back[length_of[n]]
        outr = np.matmul(CF[b0:b1], block_r[:nb], out=out_buf[:nb])  # real [C F], [s~; D]
        outr *= outr
        var_u[:, :, b0:b1] = (outr @ qw2).transpose(2, 1, 0)  # (weights, rows, nodes)
        block_buf[0, :n_state] = block_buf[nb, :n_state]
    return var_u[0][first], (var_u[1][first] if subset > 1 else None)


class _KnotForcing:
    """The forcing of every roughness frequency at the knots, ``int exp(A (h - t)) B_u D
    exp(i w t) dt`` over the knot's step (without the roughness phase at its start),
    computed for :data:`KNOT_CHUNK` knots at a time as the steps move on (the knots a
    step uses lie ahead of those of the step before), shape (knots, n_state, cases)."""

    def __init__(self, kp, A, Bu, lam, V, Vinv, bad, D, iw):
        self.kp, self.A, self.Bu, self.lam, self.V, self.Vinv = kp, A, Bu, lam, V, Vinv
        self.bad, self.D, self.iw = bad, D, iw
        self.k0, self.k1 = 0, 0
        self.g = np.empty((0, V.shape[1] * iw.size * 2))

    def window(self, first: int, last: int) -> tuple[np.ndarray, int]:
        """The forcing of the knots steps ``first`` to ``last`` use, as real rows (knots,
        2 n_state cases), and the index of its first knot."""
        base = int(self.kp.base[first])
        if (int(self.kp.base[last]) + knots.ORDER > self.k1 and self.k1 < self.kp.n_knots
                or base < self.k0):
            self._advance(base)
        return self.g, self.k0

    def _advance(self, base: int) -> None:
        k0 = base
        k1 = min(base + KNOT_CHUNK, self.kp.n_knots)
        g = np.zeros((k1 - k0 + knots.ORDER, self.V.shape[1], self.iw.size), dtype=complex)
        keep = max(0, self.k1 - k0)  # knots already computed
        if keep:
            g[:keep] = self.g[k0 - self.k0 : self.k1 - self.k0].view(np.complex128).reshape(
                keep, self.V.shape[1], self.iw.size)
        ks = np.arange(k0 + keep, k1)
        if ks.size:
            psi = _harmonic_gain(self.lam[ks][:, :, None], self.iw[None, None, :],
                                 self.kp.h[ks][:, None, None])
            psi *= (self.Vinv[ks] @ self.Bu[ks]) @ self.D
            np.matmul(self.V[ks], psi, out=g[keep : keep + ks.size])
            for i, n in enumerate(ks):
                if self.bad[n]:
                    g[keep + i] = _direct_gain(self.A[n], self.kp.h[n], self.iw,
                                               self.Bu[n] @ self.D)
        self.g = g.reshape(g.shape[0], -1).view(np.float64)
        self.k0, self.k1 = k0, k1


def _step_rotations(front: np.ndarray, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The roughness phase's rotation ``exp(i Omega dx)`` over each distinct step length
    ``dx`` of the front-axle positions ``front`` [m] (uniform between events: a handful),
    shape (n_distinct, cases), and which of them each step takes."""
    dx = np.diff(front)
    scale = max(float(np.abs(dx).max()), 1e-300) if dx.size else 1.0
    first, which = unique_groups(np.round(dx / scale, 12))
    return np.exp(1j * np.outer(dx[first], omega)), which


def _rotation_arrays(rows: np.ndarray, which: np.ndarray, n_state: int) -> list[np.ndarray]:
    """Each distinct step length's rotation of the states (``rows``: one row of cases per
    length, :func:`_step_rotations`), the :data:`ROTATION_ARRAYS` most frequent ones (by
    ``which``, the length each step takes) repeated to whole contiguous (``n_state``,
    cases) arrays, the others as their row. The same products either way: numpy
    multiplies a state by a whole array in one pass, by a row in one pass per state."""
    out = list(rows)
    counts = np.bincount(which, minlength=len(out))
    for d in np.argsort(-counts, kind="stable")[:ROTATION_ARRAYS]:
        out[d] = np.ascontiguousarray(np.broadcast_to(rows[d], (n_state, rows.shape[1])))
    return out


def _distinct_rows(C: np.ndarray, F: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows of the output matrices that differ, and for each output the distinct row it is
    (outputs compared bit for bit, by the bytes of their columns; only outputs that agree
    at a few probe steps are compared whole)."""
    n_out = C.shape[1]
    probe = sorted({round(k * (C.shape[0] - 1) / 15) for k in range(16)})
    seen: dict[bytes, list[int]] = {}  # the bytes at the probes -> distinct rows with them
    rows: list[int] = []
    first = np.empty(n_out, dtype=int)
    for o in range(n_out):
        alike = seen.setdefault(C[probe, o].tobytes() + F[probe, o].tobytes(), [])
        for r in alike:
            if _same_column(C, o, rows[r]) and _same_column(F, o, rows[r]):
                first[o] = r
                break
        else:
            alike.append(len(rows))
            first[o] = len(rows)
            rows.append(o)
    return np.array(rows, dtype=int), first


def _same_column(X: np.ndarray, a: int, b: int) -> bool:
    """Columns ``a`` and ``b`` of ``X`` (axis 1) are the same bytes."""
    return np.ascontiguousarray(X[:, a]).tobytes() == np.ascontiguousarray(X[:, b]).tobytes()
