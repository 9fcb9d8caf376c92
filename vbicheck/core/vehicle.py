"""Linear vehicle models as mass / damping / stiffness matrices plus contact points.

Every model is a :class:`Vehicle`: matrices over its degrees of freedom
(vertical displacements and rotations, downward positive, measured from the
unloaded position), the DOF each tyre acts on, the tyre spring and damper,
the axle offsets behind the front axle and the gravity loads. The solver
sees nothing else, so a three-axle truck or a tractor-semitrailer is one more
factory function (:mod:`.trucks`), and a convoy (:func:`convoy`) is one
block-diagonal vehicle. A model with no DOFs is a set of constant moving forces.

``g`` is 9.81 m/s^2 throughout (the paper's value: 196.2 kN per axle).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import PhysicsError

GRAVITY = 9.81  # [m/s^2]


@dataclass(frozen=True, eq=False)
class Vehicle:
    """A linear vehicle.

    Attributes
    ----------
    model : str
        Model name ("sprung-mass", "quarter-car", "half-car", "moving-force", ...).
    mass, damping, stiffness : numpy.ndarray
        Matrices over the vehicle DOFs, suspension only (tyres excluded).
        [kg or kg*m^2], [N*s/m], [N/m]
    gravity_loads : numpy.ndarray
        Generalised gravity force on each DOF, downward positive. [N]
    contact_dofs : tuple of int
        For each axle, front first, the DOF its tyre acts on.
    tyre_stiffness, tyre_damping : tuple of float
        Tyre spring and damper of each axle (between ``contact_dofs[j]`` and
        the surface under axle j). [N/m], [N*s/m]
    axle_offsets : tuple of float
        Distance of each axle behind the front axle (first is 0). [m]
    body_point : numpy.ndarray
        Coefficients giving the body's centre-of-mass displacement from the
        DOFs (for body acceleration). [-]
    dof_names : tuple of str
        A label per DOF.
    fixed_loads : tuple of float or None
        For a moving-force model (no DOFs): the constant axle loads. [N]
    parameters : dict
        The model's inputs as given (for reports and sweeps).
    contact : numpy.ndarray or None
        Optional contact matrix T (n_axles x n_dof): tyre j deflects by
        ``T[j] @ y``. Needed where a tyre follows more than one DOF (a
        walking-beam axle group: ``y_G + e_j theta_G``); without it T picks
        ``contact_dofs``. [-] or [m]
    axle_labels : tuple of str
        A name per axle, front first, for reports (default "axle 1", ...).
    members : tuple of Vehicle
        For a convoy: the vehicles it joins, front first (their front axles at
        ``parameters["starts"]``).
    """

    model: str
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    gravity_loads: np.ndarray
    contact_dofs: tuple[int, ...]
    tyre_stiffness: tuple[float, ...]
    tyre_damping: tuple[float, ...]
    axle_offsets: tuple[float, ...]
    body_point: np.ndarray
    dof_names: tuple[str, ...]
    fixed_loads: tuple[float, ...] | None = None
    parameters: dict = field(default_factory=dict)
    contact: np.ndarray | None = None
    axle_labels: tuple[str, ...] = ()
    members: tuple[Vehicle, ...] = ()

    @property
    def n_dof(self) -> int:
        """Number of vehicle degrees of freedom."""
        return int(self.mass.shape[0])

    @property
    def n_axles(self) -> int:
        """Number of axles (contact points)."""
        return len(self.axle_offsets)

    @property
    def labels(self) -> tuple[str, ...]:
        """A name per axle, front first."""
        if len(self.axle_labels) == self.n_axles:
            return self.axle_labels
        return tuple(f"axle {j + 1}" for j in range(self.n_axles))

    @property
    def length(self) -> float:
        """Distance from the front to the last axle. [m]"""
        return float(max(self.axle_offsets))


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not (np.isfinite(value) and value > 0):
        raise PhysicsError(f"vehicle.{name}: {value!r} must be a finite number > 0")
    return value


def _non_negative(name: str, value: float) -> float:
    value = float(value)
    if not (np.isfinite(value) and value >= 0):
        raise PhysicsError(f"vehicle.{name}: {value!r} must be a finite number >= 0")
    return value


def sprung_mass(mass: float, stiffness: float, damping: float) -> Vehicle:
    """One mass on one spring-damper standing on the surface (1 DOF).

    Parameters
    ----------
    mass : float
        Mass. [kg]
    stiffness : float
        Spring stiffness. [N/m]
    damping : float
        Damper coefficient. [N*s/m]
    """
    m = _positive("mass", mass)
    k = _positive("stiffness", stiffness)
    c = _non_negative("damping", damping)
    return Vehicle(
        model="sprung-mass",
        mass=np.array([[m]]),
        damping=np.zeros((1, 1)),
        stiffness=np.zeros((1, 1)),
        gravity_loads=np.array([m * GRAVITY]),
        contact_dofs=(0,),
        tyre_stiffness=(k,),
        tyre_damping=(c,),
        axle_offsets=(0.0,),
        body_point=np.array([1.0]),
        dof_names=("mass",),
        axle_labels=("axle",),
        parameters={"mass": m, "stiffness": k, "damping": c},
    )


def quarter_car(
    body_mass: float,
    axle_mass: float,
    suspension_stiffness: float,
    suspension_damping: float,
    tyre_stiffness: float,
    tyre_damping: float,
) -> Vehicle:
    """Quarter car: body on a suspension, axle on a tyre (2 DOF: body, axle).

    Parameters
    ----------
    body_mass, axle_mass : float
        Masses. [kg]
    suspension_stiffness, tyre_stiffness : float
        Stiffnesses. [N/m]
    suspension_damping, tyre_damping : float
        Dampings. [N*s/m]
    """
    mb = _positive("body_mass", body_mass)
    ma = _positive("axle_mass", axle_mass)
    ks = _positive("suspension_stiffness", suspension_stiffness)
    cs = _non_negative("suspension_damping", suspension_damping)
    kt = _positive("tyre_stiffness", tyre_stiffness)
    ct = _non_negative("tyre_damping", tyre_damping)
    pair = np.array([[1.0, -1.0], [-1.0, 1.0]])
    return Vehicle(
        model="quarter-car",
        mass=np.diag([mb, ma]),
        damping=cs * pair,
        stiffness=ks * pair,
        gravity_loads=np.array([mb, ma]) * GRAVITY,
        contact_dofs=(1,),
        tyre_stiffness=(kt,),
        tyre_damping=(ct,),
        axle_offsets=(0.0,),
        body_point=np.array([1.0, 0.0]),
        dof_names=("body", "axle"),
        axle_labels=("axle",),
        parameters={
            "body_mass": mb,
            "axle_mass": ma,
            "suspension_stiffness": ks,
            "suspension_damping": cs,
            "tyre_stiffness": kt,
            "tyre_damping": ct,
        },
    )


def _pair(name: str, values: Sequence[float], check) -> tuple[float, float]:
    vals = tuple(values)
    if len(vals) != 2:
        raise PhysicsError(f"vehicle.{name}: {list(vals)!r} must have 2 values (front, rear)")
    return tuple(check(f"{name}[{i}]", v) for i, v in enumerate(vals))  # type: ignore[return-value]


def half_car(
    body_mass: float,
    pitch_inertia: float,
    axle_spacing: float,
    cg_position: float,
    axle_masses: Sequence[float],
    suspension_stiffness: Sequence[float],
    suspension_damping: Sequence[float],
    tyre_stiffness: Sequence[float],
    tyre_damping: Sequence[float],
) -> Vehicle:
    """Two-axle half car (4 DOF), the paper's Fig. 1 with the corrected Eq. (2).

    DOFs: body displacement above the front and the rear axle (y1, y2), front
    and rear axle displacement (y3, y4). With the centre of mass a1*S behind
    the front axle (``cg_position`` = a1, a2 = 1 - a1) the body mass matrix is
    ``[[m a2^2 + I/S^2, m a1 a2 - I/S^2], [m a1 a2 - I/S^2, m a1^2 + I/S^2]]``
    (method notes, Section 2).

    Parameters
    ----------
    body_mass : float
        Body mass. [kg]
    pitch_inertia : float
        Pitch inertia. [kg*m^2]
    axle_spacing : float
        Axle spacing S. [m]
    cg_position : float
        a1: centre of mass a1*S behind the front axle. [-]
    axle_masses : sequence of float
        Axle masses, front then rear. [kg]
    suspension_stiffness, tyre_stiffness : sequence of float
        Stiffnesses, front then rear. [N/m]
    suspension_damping, tyre_damping : sequence of float
        Dampings, front then rear. [N*s/m]
    """
    m = _positive("body_mass", body_mass)
    inertia = _positive("pitch_inertia", pitch_inertia)
    s = _positive("axle_spacing", axle_spacing)
    a1 = float(cg_position)
    if not (np.isfinite(a1) and 0.0 <= a1 <= 1.0):
        raise PhysicsError(f"vehicle.cg_position: {cg_position!r} must be in [0, 1]")
    a2 = 1.0 - a1
    m1, m2 = _pair("axle_masses", axle_masses, _positive)
    ks = _pair("suspension_stiffness", suspension_stiffness, _positive)
    cs = _pair("suspension_damping", suspension_damping, _non_negative)
    kt = _pair("tyre_stiffness", tyre_stiffness, _positive)
    ct = _pair("tyre_damping", tyre_damping, _non_negative)
    j = inertia / s**2
    mass = np.zeros((4, 4))
    mass[:2, :2] = [[m * a2**2 + j, m * a1 * a2 - j], [m * a1 * a2 - j, m * a1**2 + j]]
    mass[2, 2], mass[3, 3] = m1, m2

    def coupling(v: tuple[float, float]) -> np.ndarray:
        out = np.zeros((4, 4))
        for i in range(2):
            out[np.ix_([i, i + 2], [i, i + 2])] += v[i] * np.array([[1.0, -1.0], [-1.0, 1.0]])
        return out

    return Vehicle(
        model="half-car",
        mass=mass,
        damping=coupling(cs),
        stiffness=coupling(ks),
        gravity_loads=np.array([m * a2, m * a1, m1, m2]) * GRAVITY,
        contact_dofs=(2, 3),
        tyre_stiffness=kt,
        tyre_damping=ct,
        axle_offsets=(0.0, s),
        body_point=np.array([a2, a1, 0.0, 0.0]),
        dof_names=("body front", "body rear", "front axle", "rear axle"),
        axle_labels=("front", "rear"),
        parameters={
            "body_mass": m,
            "pitch_inertia": inertia,
            "axle_spacing": s,
            "cg_position": a1,
            "axle_masses": [m1, m2],
            "suspension_stiffness": list(ks),
            "suspension_damping": list(cs),
            "tyre_stiffness": list(kt),
            "tyre_damping": list(ct),
        },
    )


def moving_forces(loads: Sequence[float], offsets: Sequence[float] | None = None) -> Vehicle:
    """Constant forces moving with the vehicle (no vehicle dynamics, no roughness input).

    Parameters
    ----------
    loads : sequence of float
        Loads, front first. [N]
    offsets : sequence of float, optional
        Offsets behind the front axle. [m]
    """
    loads_t = tuple(_positive(f"loads[{i}]", p) for i, p in enumerate(loads))
    offsets_t = tuple(float(d) for d in (offsets if offsets is not None else [0.0] * len(loads_t)))
    if len(offsets_t) != len(loads_t):
        raise PhysicsError("vehicle.offsets: one offset per load is needed")
    empty = np.zeros((0, 0))
    return Vehicle(
        model="moving-force",
        mass=empty,
        damping=empty,
        stiffness=empty,
        gravity_loads=np.zeros(0),
        contact_dofs=tuple(-1 for _ in loads_t),
        tyre_stiffness=tuple(0.0 for _ in loads_t),
        tyre_damping=tuple(0.0 for _ in loads_t),
        axle_offsets=offsets_t,
        body_point=np.zeros(0),
        dof_names=(),
        fixed_loads=loads_t,
        parameters={"loads": list(loads_t), "offsets": list(offsets_t)},
    )


def contact_matrix(vehicle: Vehicle) -> np.ndarray:
    """Matrix T (n_axles x n_dof): tyre j deflects by ``T[j] @ y``. [-]"""
    if vehicle.contact is not None:
        return np.array(vehicle.contact, dtype=float)
    t = np.zeros((vehicle.n_axles, vehicle.n_dof))
    for j, dof in enumerate(vehicle.contact_dofs):
        if dof >= 0:
            t[j, dof] = 1.0
    return t


def rigid_road_matrices(vehicle: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    """Damping and stiffness of the vehicle standing on a rigid road (tyres included)."""
    t = contact_matrix(vehicle)
    kt = np.diag(vehicle.tyre_stiffness)
    ct = np.diag(vehicle.tyre_damping)
    return vehicle.damping + t.T @ ct @ t, vehicle.stiffness + t.T @ kt @ t


def static_state(vehicle: Vehicle) -> np.ndarray:
    """Static equilibrium displacements on a rigid, level road. [m or rad]"""
    if vehicle.n_dof == 0:
        return np.zeros(0)
    _, k = rigid_road_matrices(vehicle)
    return np.linalg.solve(k, vehicle.gravity_loads)


def static_axle_loads(vehicle: Vehicle) -> np.ndarray:
    """Static axle loads on a rigid level road, front first. [N]"""
    if vehicle.fixed_loads is not None:
        return np.asarray(vehicle.fixed_loads, dtype=float)
    y = static_state(vehicle)
    return np.asarray(vehicle.tyre_stiffness) * (contact_matrix(vehicle) @ y)


def natural_frequencies(vehicle: Vehicle) -> np.ndarray:
    """Undamped natural frequencies on a rigid road, ascending. [rad/s]"""
    if vehicle.n_dof == 0:
        return np.zeros(0)
    _, k = rigid_road_matrices(vehicle)
    from .linalg import eigh

    w2 = eigh(k, vehicle.mass, eigvals_only=True)
    return np.sqrt(np.clip(w2, 0.0, None))


def mode_shapes(vehicle: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    """Undamped modes on a rigid road: (frequencies [rad/s], shapes as columns, max-normalised)."""
    if vehicle.n_dof == 0:
        return np.zeros(0), np.zeros((0, 0))
    _, k = rigid_road_matrices(vehicle)
    from .linalg import eigh

    w2, v = eigh(k, vehicle.mass)
    v = v / np.abs(v).max(axis=0)
    return np.sqrt(np.clip(w2, 0.0, None)), v


def _rigid_road_eigenvalues(vehicle: Vehicle) -> np.ndarray:
    """Eigenvalues of the first-order system of the vehicle on a rigid road, with the
    rigid-road damping and stiffness (:func:`rigid_road_matrices`). [1/s]"""
    c, k = rigid_road_matrices(vehicle)
    n = vehicle.n_dof
    with np.errstate(all="ignore"):
        minv = np.linalg.inv(vehicle.mass)
        a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])
        return np.linalg.eigvals(a)


def damping_ratios(vehicle: Vehicle) -> np.ndarray:
    """Modal damping ratios of the vehicle standing on a rigid road, ascending. [-]

    From the eigenvalues ``lam`` of the first-order rigid-road system
    (:func:`_rigid_road_eigenvalues`): ``zeta = -Re(lam) / |lam|`` (1 for an overdamped
    mode's real eigenvalues).
    """
    if vehicle.n_dof == 0:
        return np.zeros(0)
    lam = _rigid_road_eigenvalues(vehicle)
    with np.errstate(all="ignore"):
        zeta = np.abs(np.clip(-lam.real / np.abs(lam), 0.0, 1.0))  # rounding: -1e-16, -0
    return np.sort(zeta[np.isfinite(zeta)])


def modal_damping(vehicle: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    """Undamped natural frequency [rad/s] and damping ratio [-] of each oscillating mode
    of the vehicle on a rigid road, by frequency.

    From the complex eigenvalues ``lam = -zeta w +/- i w sqrt(1 - zeta^2)`` of the
    first-order rigid-road system (:func:`_rigid_road_eigenvalues`): ``w = |lam|``,
    ``zeta = -Re(lam) / |lam|``, one per conjugate pair; overdamped modes (real
    eigenvalues) do not oscillate and are left out.
    """
    if vehicle.n_dof == 0:
        return np.zeros(0), np.zeros(0)
    lam = _rigid_road_eigenvalues(vehicle)
    lam = lam[np.isfinite(lam) & (lam.imag > 0)]
    w = np.abs(lam)
    order = np.argsort(w)
    return w[order], np.clip(-lam.real[order] / w[order], 0.0, 1.0)


def heave_shape(vehicle: Vehicle) -> np.ndarray:
    """The vehicle's static displacement when the road under every tyre rises by 1 m (a
    rigid heave of every body that stands on tyres; per DOF, m or rad): the solution of
    ``K y = T' k_t 1`` with the rigid-road stiffness ``K`` (:func:`rigid_road_matrices`);
    least squares where ``K`` is singular (a part on no tyre has no static position)."""
    _, k = rigid_road_matrices(vehicle)
    t = contact_matrix(vehicle)
    lift = t.T @ np.asarray(vehicle.tyre_stiffness, dtype=float)
    y, *_ = np.linalg.lstsq(k, lift, rcond=None)
    return y


def heave_shares(vehicle: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    """Per mode (:func:`mode_shapes` order): its share of a heave of the whole vehicle, the
    effective mass ``(phi' M h)^2 / (phi' M phi)`` over ``h' M h`` with ``h`` the
    :func:`heave_shape` (the shares add up to 1), and whether its kinetic energy lies mostly
    (> 50 %) in the body DOFs (those without tyre contact; a sprung mass: its one mode).
    Returns ``(shares [-], in_body [bool])``; empty without modes (a moving force)."""
    w, shapes = mode_shapes(vehicle)
    if w.size == 0:
        return np.zeros(0), np.zeros(0, dtype=bool)
    m = np.asarray(vehicle.mass, dtype=float)
    energy = np.einsum("ik,ij,jk->k", shapes, m, shapes)
    touched = np.any(contact_matrix(vehicle) != 0.0, axis=0)
    body = np.flatnonzero(~touched)
    if body.size == 0 or body.size == vehicle.n_dof:  # a sprung mass: its DOF is the body
        in_body = np.ones(w.size, dtype=bool)
    else:
        sb = shapes[body]
        in_body = np.einsum("ik,ij,jk->k", sb, m[np.ix_(body, body)], sb) > 0.5 * energy
    h = heave_shape(vehicle)
    mh = m @ h
    return (shapes.T @ mh) ** 2 / energy / float(h @ mh), in_body


def body_mode(vehicle: Vehicle) -> int | None:
    """Index (in :func:`mode_shapes` order) of the body-bounce mode on a rigid road: of the
    modes whose kinetic energy lies mostly in the bodies, the one of the largest share of a
    heave of the whole vehicle (:func:`heave_shares`), the mode a uniform vertical road
    motion excites most. The paper's half car: its 20 rad/s bounce (94 % of the heave); a
    tractor-semitrailer: the first mode, tractor and trailer heaving together (1.4 Hz, 79 %
    for ``cantero-2a3``), not the highest of its body modes, a tractor pitch at 5.2 Hz,
    which the rule before December 2026 took. The energy filter keeps an axle-hop mode
    out, which can carry more of the heave when an axle is heavier than its body (a
    quarter car with a 1 t body on a 1.5 t axle). Where bounce and pitch are strongly
    coupled, two modes can share the heave about equally (the report and ``info`` then
    name both). None without modes (a moving force) or when no mode is mostly in the
    bodies."""
    return bounce_index(*heave_shares(vehicle))


def bounce_index(shares: np.ndarray, in_body: np.ndarray) -> int | None:
    """:func:`body_mode` from :func:`heave_shares`'s result (for a caller that has it): the
    mode mostly in the bodies with the largest share of a heave, None without one."""
    if not np.any(in_body):
        return None
    return int(np.argmax(np.where(in_body, shares, -np.inf)))


def bounce_frequency(vehicle: Vehicle) -> float:
    """Body-bounce frequency on a rigid road, the frequency of :func:`body_mode` (0 when
    there is none). It is the numerator of the paper's vehicle-to-bridge frequency ratio
    (Section 5.2: 20 rad/s = 3.18 Hz for Example 2's half car). [rad/s]"""
    k = body_mode(vehicle)
    return 0.0 if k is None else float(mode_shapes(vehicle)[0][k])


def convoy(vehicles: Sequence[Vehicle], gaps: Sequence[float]) -> Vehicle:
    """Several vehicles at one speed as one block-diagonal :class:`Vehicle`.

    Parameters
    ----------
    vehicles : sequence of Vehicle
        Front first. Either all dynamic or all moving-force models.
    gaps : sequence of float
        One per following vehicle: the clear distance from the rear axle of
        the vehicle ahead to the front axle of this one. [m] (> 0)

    The vehicles do not interact except through the bridge, so the matrices
    are block-diagonal; axle offsets are measured behind the lead vehicle's
    front axle, DOF names and axle labels are prefixed "1: ", "2: ", ...
    The body acceleration output is the lead vehicle's.
    """
    vs = list(vehicles)
    gs = [float(g) for g in gaps]
    if not vs:
        raise PhysicsError("vehicles: give at least one vehicle")
    if len(gs) != len(vs) - 1:
        raise PhysicsError(f"vehicles.gap: {len(gs)} gaps for {len(vs)} vehicles: give one gap "
                           "per vehicle after the first")
    for i, g in enumerate(gs):
        if not (np.isfinite(g) and g > 0):
            raise PhysicsError(f"vehicles[{i + 1}].gap: {g!r} must be a finite number > 0 [m]")
    if len(vs) == 1:
        return vs[0]
    starts = [0.0]
    for v, g in zip(vs[:-1], gs, strict=True):
        starts.append(starts[-1] + v.length + g)
    offsets = tuple(float(s + d) for v, s in zip(vs, starts, strict=True)
                    for d in v.axle_offsets)
    labels = tuple(f"{i + 1}: {lab}" for i, v in enumerate(vs) for lab in v.labels)
    params = {"vehicles": [{"model": v.model, **v.parameters} for v in vs], "gaps": gs,
              "starts": starts}
    fixed = [v.fixed_loads is not None for v in vs]
    if all(fixed):
        loads = tuple(p for v in vs for p in v.fixed_loads)  # type: ignore[union-attr]
        out = moving_forces(loads, offsets)
        return Vehicle(**{**out.__dict__, "model": "convoy", "parameters": params,
                          "axle_labels": labels, "members": tuple(vs)})
    if any(fixed):
        raise PhysicsError("vehicles: a convoy cannot mix moving forces with vehicle models")
    from .linalg import block_diag

    shift = np.cumsum([0] + [v.n_dof for v in vs[:-1]])
    point = np.zeros(sum(v.n_dof for v in vs))
    point[: vs[0].n_dof] = vs[0].body_point
    return Vehicle(
        model="convoy",
        mass=block_diag(*[v.mass for v in vs]),
        damping=block_diag(*[v.damping for v in vs]),
        stiffness=block_diag(*[v.stiffness for v in vs]),
        gravity_loads=np.concatenate([v.gravity_loads for v in vs]),
        contact_dofs=tuple(int(d + s) for v, s in zip(vs, shift, strict=True)
                           for d in v.contact_dofs),
        tyre_stiffness=tuple(k for v in vs for k in v.tyre_stiffness),
        tyre_damping=tuple(c for v in vs for c in v.tyre_damping),
        axle_offsets=offsets,
        body_point=point,
        dof_names=tuple(f"{i + 1}: {n}" for i, v in enumerate(vs) for n in v.dof_names),
        parameters=params,
        contact=block_diag(*[contact_matrix(v) for v in vs]),
        axle_labels=labels,
        members=tuple(vs),
    )
