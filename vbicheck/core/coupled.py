"""The coupled vehicle-bridge system as a time-varying linear state-space model.

The paper's Eqs. (11)-(12), written for any :class:`~vbicheck.core.vehicle.Vehicle`.
State ``s = [q, y, dq/dt, dy/dt]``: bridge modal coordinates (N) and vehicle
DOFs (n_v), downward positive, vehicle DOFs measured from the unloaded
position (so gravity is a constant load and the static state is the start).

With ``Phi`` (n_axles x N) the mode shapes under the axles, ``Phi'`` their
slopes, ``T`` the contact matrix, ``Kt``/``Ct`` the tyre springs/dampers and
``u = Kt r + v Ct r'`` the roughness input of each axle (``r`` the profile
under it, downward positive):

    q'' + (X + Mn Phi^T Ct Phi) q' + (W2 + Mn Phi^T Kt Phi + v Mn Phi^T Ct Phi') q
        - Mn Phi^T Kt T y - Mn Phi^T Ct T y' = Mn Phi^T P0 - Mn Phi^T u
    Mv y'' + (Cv + T^T Ct T) y' + (Kv + T^T Kt T) y - T^T Kt Phi q
        - T^T Ct Phi q' - v T^T Ct Phi' q = f_g + T^T u

The contact force on the bridge (compression positive) is
``P = P0 + Kt (T y - Phi q) + Ct (T y' - Phi q' - v Phi' q) - u``.

Every load effect of the bridge (a deflection, moment, shear or reaction, see
:mod:`.bridge.effects`) is the modal sum plus the exact quasi-static contribution
of the truncated modes ("mode acceleration"): with ``g_e(x)`` the exact influence
line and ``c_e`` the effect per unit modal coordinate,
``o_e = c_e q + sum_j P_j [g_e(x_j) - sum_i c_ei phi_i(x_j) Mn_i / w_i^2]``.
The modal sum alone converges like 1/N^3 for a deflection and 1/N for a moment
(not at all for a shear or reaction); the corrected form converges like the
dynamic part only.

Outputs are rows of one matrix, addressed by name (:attr:`System.outputs`):
the effects, ``force:axle-J`` (contact force of axle J, front first) and
``acceleration:body`` (body centre-of-mass acceleration).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bridge import Effect, ModalBridge
from .vehicle import Vehicle, contact_matrix

#: name of the body-acceleration output
BODY_ACCELERATION = "acceleration:body"


def axle_force_name(j: int) -> str:
    """Output name of the contact force of axle ``j`` (0-based, front first)."""
    return f"force:axle-{j + 1}"


def output_names(effects: tuple[Effect, ...], n_axles: int) -> tuple[str, ...]:
    """Names of the output rows, in row order: the first two effects, the axle forces,
    the body acceleration, then the other effects (so that row 0 is the deflection and
    row 1 the moment of span 1, as before the outputs had names)."""
    head = tuple(e.name for e in effects[:2])
    axles = tuple(axle_force_name(j) for j in range(n_axles))
    return head + axles + (BODY_ACCELERATION,) + tuple(e.name for e in effects[2:])


@dataclass(frozen=True, eq=False)
class System:
    """Constant parts of the coupled system for one bridge, vehicle and speed."""

    bridge: ModalBridge
    vehicle: Vehicle
    speed: float
    modes: int
    effects: tuple[Effect, ...]
    outputs: tuple[str, ...]  # name of each output row
    omega: np.ndarray  # bridge circular frequencies [rad/s]
    zeta: np.ndarray  # bridge damping ratios [-]
    mn: np.ndarray  # inverse modal mass of each mode [1/kg]
    minv_v: np.ndarray  # inverse vehicle mass matrix
    contact: np.ndarray  # T
    kt: np.ndarray  # tyre stiffness per axle [N/m]
    ct: np.ndarray  # tyre damping per axle [N s/m]
    offsets: np.ndarray  # axle offsets behind the front axle [m]
    p0: np.ndarray  # constant axle loads (moving-force model) [N]
    c_effects: np.ndarray  # (n_effects, modes) effect per unit modal coordinate
    effect_rows: np.ndarray  # output row of each effect

    @property
    def n_bridge(self) -> int:
        return self.modes

    @property
    def n_vehicle(self) -> int:
        return self.vehicle.n_dof

    @property
    def n_config(self) -> int:
        return self.modes + self.vehicle.n_dof

    @property
    def n_state(self) -> int:
        return 2 * self.n_config

    @property
    def n_axles(self) -> int:
        return self.vehicle.n_axles

    @property
    def n_outputs(self) -> int:
        return len(self.outputs)

    def row(self, name: str) -> int:
        """Output row of ``name``."""
        return self.outputs.index(name)

    @property
    def axle_rows(self) -> np.ndarray:
        """Output rows of the axle forces, front first."""
        return np.array([self.row(axle_force_name(j)) for j in range(self.n_axles)], dtype=int)


def build_system(
    bridge: ModalBridge,
    vehicle: Vehicle,
    speed: float,
    modes: int,
    effects: tuple[Effect, ...] | None = None,
) -> System:
    """Collect the constant matrices of the coupled system.

    Parameters
    ----------
    bridge : ModalBridge
        The bridge.
    vehicle : Vehicle
        The vehicle.
    speed : float
        Vehicle speed. [m/s]
    modes : int
        Number of bridge modes.
    effects : tuple of Effect, optional
        The load effects to output (default: the bridge's default effects).
    """
    effects = tuple(effects) if effects is not None else bridge.effects()
    names = output_names(effects, vehicle.n_axles)
    nv = vehicle.n_dof
    minv = np.linalg.inv(vehicle.mass) if nv else np.zeros((0, 0))
    p0 = np.asarray(
        vehicle.fixed_loads if vehicle.fixed_loads is not None else np.zeros(vehicle.n_axles),
        dtype=float,
    )
    return System(
        bridge=bridge,
        vehicle=vehicle,
        speed=float(speed),
        modes=modes,
        effects=effects,
        outputs=names,
        omega=bridge.frequencies(modes),
        zeta=bridge.damping_ratios(modes),
        mn=bridge.modal_mass_inverse(modes),
        minv_v=minv,
        contact=contact_matrix(vehicle),
        kt=np.asarray(vehicle.tyre_stiffness, dtype=float),
        ct=np.asarray(vehicle.tyre_damping, dtype=float),
        offsets=np.asarray(vehicle.axle_offsets, dtype=float),
        p0=p0,
        c_effects=np.array([bridge.coefficients(e, modes) for e in effects]).reshape(
            len(effects), modes
        ),
        effect_rows=np.array([names.index(e.name) for e in effects], dtype=int),
    )


def axle_positions(system: System, front: np.ndarray) -> np.ndarray:
    """Axle positions (..., n_axles) for front-axle positions ``front`` [m]."""
    return np.asarray(front, dtype=float)[..., None] - system.offsets


def state_matrices(system: System, front: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """System matrix A, roughness input B_u and deterministic load b_d at front positions.

    Shapes: A (k, n, n), B_u (k, n, n_axles), b_d (k, n) for ``front`` of shape (k,).
    """
    s = system
    front = np.atleast_1d(np.asarray(front, dtype=float))
    k = front.size
    N, nv, nc = s.modes, s.n_vehicle, s.n_config
    x = axle_positions(s, front)
    phi = s.bridge.shapes(x, N)  # (k, na, N)
    dphi = s.bridge.slopes(x, N)
    v = s.speed
    mn = s.mn[:, None]
    T = s.contact
    kt, ct = s.kt, s.ct
    phiT_kt = np.swapaxes(phi, 1, 2) * kt  # (k, N, na)
    phiT_ct = np.swapaxes(phi, 1, 2) * ct

    K = np.zeros((k, nc, nc))
    C = np.zeros((k, nc, nc))
    K[:, :N, :N] = np.diag(s.omega**2) + mn * (phiT_kt @ phi + v * phiT_ct @ dphi)
    C[:, :N, :N] = np.diag(2 * s.zeta * s.omega) + mn * (phiT_ct @ phi)
    if nv:
        K[:, :N, N:] = -mn * phiT_kt @ T
        C[:, :N, N:] = -mn * phiT_ct @ T
        K[:, N:, :], C[:, N:, :] = _vehicle_rows(s, phi, dphi)

    n = 2 * nc
    A = np.zeros((k, n, n))
    A[:, :nc, nc:] = np.eye(nc)
    A[:, nc:, :nc] = -K
    A[:, nc:, nc:] = -C

    Bu = np.zeros((k, n, s.n_axles))
    Bu[:, nc : nc + N, :] = -mn * np.swapaxes(phi, 1, 2)
    if nv:
        Bu[:, nc + N :, :] = s.minv_v @ T.T

    bd = np.zeros((k, n))
    bd[:, nc : nc + N] = s.mn * (np.swapaxes(phi, 1, 2) @ s.p0)
    if nv:
        bd[:, nc + N :] = s.minv_v @ s.vehicle.gravity_loads
    return A, Bu, bd


def _vehicle_rows(s: System, phi: np.ndarray, dphi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The vehicle's rows of the stiffness and damping of the coupled system, times Mv^-1,
    shapes (k, n_v, n_config) for the mode shapes ``phi`` and slopes ``dphi`` (k, n_axles,
    N) under the axles: the vehicle accelerations are ``-Kr [q; y] - Cr [q'; y'] +
    Mv^-1 (T^T u + f_g)``. [1/s^2], [1/s]"""
    N, T, kt, ct = s.modes, s.contact, s.kt, s.ct
    k = phi.shape[0]
    Kr = np.empty((k, s.n_vehicle, s.n_config))
    Cr = np.empty((k, s.n_vehicle, s.n_config))
    Kr[:, :, :N] = -(T.T * kt) @ phi - s.speed * (T.T * ct) @ dphi
    Cr[:, :, :N] = -(T.T * ct) @ phi
    Kr[:, :, N:] = s.vehicle.stiffness + T.T @ np.diag(kt) @ T
    Cr[:, :, N:] = s.vehicle.damping + T.T @ np.diag(ct) @ T
    return s.minv_v @ Kr, s.minv_v @ Cr


def _contact_rows(s: System, phi: np.ndarray, dphi: np.ndarray) -> np.ndarray:
    """``CP`` (k, n_axles, n_state) of the contact forces ``P = CP s + FP u + P0`` for the
    mode shapes ``phi`` and slopes ``dphi`` (k, n_axles, N) under the axles. [N per unit]"""
    N, nc = s.modes, s.n_config
    CP = np.zeros((phi.shape[0], s.n_axles, 2 * nc))
    CP[:, :, :N] = -(s.kt[:, None] * phi) - s.speed * (s.ct[:, None] * dphi)
    CP[:, :, nc : nc + N] = -(s.ct[:, None] * phi)
    if s.n_vehicle:
        CP[:, :, N:nc] = s.kt[:, None] * s.contact
        CP[:, :, nc + N :] = s.ct[:, None] * s.contact
    return CP


@dataclass(frozen=True)
class Geometry:
    """What the outputs need of the bridge under the axles at k front positions: mode
    shapes and slopes (k, n_axles, N) and the residual (quasi-static) flexibility of the
    truncated modes (k, n_axles, n_effects), each effect's exact influence minus its modal
    sum. ``geometry[::m]`` is that of every m-th position."""

    phi: np.ndarray
    dphi: np.ndarray
    residual: np.ndarray

    def __getitem__(self, index) -> Geometry:
        return Geometry(self.phi[index], self.dphi[index], self.residual[index])


def geometry(system: System, front: np.ndarray) -> Geometry:
    """:class:`Geometry` at front-axle positions ``front`` (k,) [m]."""
    s = system
    x = axle_positions(s, np.atleast_1d(np.asarray(front, dtype=float)))
    phi = s.bridge.shapes(x, s.modes)
    q_static = s.mn * phi / s.omega**2  # (k, na, N) modal coordinate per unit force
    residual = s.bridge.influences(s.effects, x) - q_static @ s.c_effects.T
    return Geometry(phi, s.bridge.slopes(x, s.modes), residual)


def output_matrices(
    system: System, front: np.ndarray, geo: Geometry | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Outputs ``o = C s + F u + o0`` at front positions [m] (``geo`` their
    :func:`geometry`, when computed already).

    Rows as named in ``system.outputs``: the effects [m, N m or N], the contact force
    of each axle [N], the body centre-of-mass acceleration [m/s^2]. Shapes
    C (k, n_out, n), F (k, n_out, n_axles), o0 (k, n_out).
    """
    s = system
    geo = geo if geo is not None else geometry(s, front)
    phi, dphi, res = geo.phi, geo.dphi, geo.residual  # res (k, na, n_eff)
    k = phi.shape[0]
    N, nv, nc, na = s.modes, s.n_vehicle, s.n_config, s.n_axles
    n = 2 * nc

    # contact forces P = CP s + FP u + P0
    CP = _contact_rows(s, phi, dphi)
    FP = -np.broadcast_to(np.eye(na), (k, na, na)) if nv else np.zeros((k, na, na))
    P0 = np.broadcast_to(s.p0, (k, na))

    n_out = s.n_outputs
    C = np.zeros((k, n_out, n))
    F = np.zeros((k, n_out, na))
    o0 = np.zeros((k, n_out))
    rows = s.effect_rows
    res_t = np.swapaxes(res, 1, 2)  # (k, n_eff, na)
    Ce = np.matmul(res_t, CP)
    Ce[:, :, :N] += s.c_effects
    C[:, rows, :] = Ce
    F[:, rows, :] = np.matmul(res_t, FP)
    o0[:, rows] = np.matmul(res_t, P0[:, :, None])[:, :, 0]
    axles = s.axle_rows
    C[:, axles, :] = CP
    F[:, axles, :] = FP
    o0[:, axles] = P0
    body = s.row(BODY_ACCELERATION)
    if nv:
        # the vehicle rows of A, B_u and b_d (state_matrices) along the body point: the
        # vehicle's accelerations are Mv^-1 (f_g - Kv y - Cv y' - T^T (CP s + FP u))
        w = s.vehicle.body_point @ s.minv_v
        C[:, body, :] = -np.matmul(w @ s.contact.T, CP)
        C[:, body, N:nc] -= w @ s.vehicle.stiffness
        C[:, body, nc + N:] -= w @ s.vehicle.damping
        F[:, body, :] = w @ s.contact.T
        o0[:, body] = w @ s.vehicle.gravity_loads
    return C, F, o0


def deterministic_outputs(system: System, front: np.ndarray, states: np.ndarray,
                          geo: Geometry | None = None) -> np.ndarray:
    """The outputs ``C s + o0`` of :func:`output_matrices` for ``states`` (k, n_state) at
    front positions ``front`` (k,) [m] (``geo`` their :func:`geometry`, when computed
    already), without building C (the deterministic part has no roughness input): the
    contact forces ``P``, each effect's modal sum plus its residual flexibility times
    ``P``, the body acceleration. Shape (n_out, k), units as there."""
    s = system
    geo = geo if geo is not None else geometry(s, front)
    phi, dphi = geo.phi, geo.dphi
    N, nv, nc = s.modes, s.n_vehicle, s.n_config
    P = np.einsum("kan,kn->ka", _contact_rows(s, phi, dphi), states) + s.p0
    out = np.zeros((phi.shape[0], s.n_outputs))
    out[:, s.effect_rows] = (states[:, :N] @ s.c_effects.T
                             + np.einsum("kae,ka->ke", geo.residual, P))
    out[:, s.axle_rows] = P
    if nv:
        # Mv^-1 (f_g - Kv y - Cv y' - T^T (P - P0)): the tyre forces are the contact
        # forces' dynamic part (the vehicle rows of state_matrices, without forming them)
        v = s.vehicle
        force = (v.gravity_loads - states[:, N:nc] @ v.stiffness.T
                 - states[:, nc + N:] @ v.damping.T - (P - s.p0) @ s.contact)
        out[:, s.row(BODY_ACCELERATION)] = force @ (v.body_point @ s.minv_v)
    return out.T


def initial_deterministic_state(system: System) -> np.ndarray:
    """Vehicle in static equilibrium on the rigid road, bridge at rest."""
    from .vehicle import static_state

    z = np.zeros(system.n_state)
    z[system.modes : system.n_config] = static_state(system.vehicle)
    return z
