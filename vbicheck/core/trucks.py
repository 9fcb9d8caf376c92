"""Heavy vehicles: N-axle rigid trucks, tractor-semitrailers and walking-beam axle groups.

Every model is built from rigid bodies that bounce and pitch (plane model).
A body carries suspension units; a unit is one axle (a mass on its tyre) or a
walking-beam group (a beam of mass ``m_G`` and pitch inertia ``I_G`` pivoting
at the mean of its axle positions on one suspension, its tyres at
``y_G + e_j theta_G``). The equations of motion follow from the kinetic and
strain energies of these parts, with displacements downward positive and
measured from the unloaded position, rotations positive when a point ``e``
behind the reference moves down by ``e theta``:

* body b (mass m_b, pitch inertia I_b about its centre of mass at x_b):
  DOFs ``z_b`` and ``theta_b``; a point x on it moves ``z_b + (x - x_b) theta_b``;
* unit u on body b at x_u with suspension k_u, c_u: the spring stretches by
  ``z_u - z_b - (x_u - x_b) theta_b``;
* tyre j of unit u (axle at x_u + e_j): it deflects by ``z_u + e_j theta_u``
  minus the surface under it.

The tractor and its semitrailer are joined at the fifth wheel x_f by a pin
(equal vertical displacement, free relative pitch). The constraint
``z_2 = z_1 + (x_f - x_1) theta_1 - (x_f - x_2) theta_2`` is eliminated
exactly by the coordinate transformation ``y_full = L y``:
``M = L^T M_full L``, ``K = L^T K_full L``, ``f = L^T f_full``, ``T = T_full L``
(the standard treatment of a holonomic constraint; the same layout as the
articulated models of D. Cantero's VBI-2D, whose dependent DOF is the
trailer bounce). Static axle loads then come from the stiffness solution of
the whole articulated system, which is exact for statically indeterminate
layouts (three or more independent axles on one body).

Positions are in metres behind the vehicle's front axle; ``g`` is
:data:`~vbicheck.core.vehicle.GRAVITY`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import PhysicsError
from .vehicle import GRAVITY, Vehicle

#: Axles of a rigid truck and of each body of a tractor-semitrailer.
RIGID_AXLES = (2, 6)
TRACTOR_AXLES = (2, 3)
TRAILER_AXLES = (1, 3)
PER_AXLE = ("axle_masses", "suspension_stiffness", "suspension_damping", "tyre_stiffness",
            "tyre_damping")


def _finite(where: str, value: float, low: float | None = 0.0, strict: bool = True) -> float:
    value = float(value)
    ok = np.isfinite(value) and (low is None or (value > low if strict else value >= low))
    if not ok:
        rule = "a finite number" if low is None else (
            f"a finite number {'>' if strict else '>='} {low:g}")
        raise PhysicsError(f"{where}: {value!r} must be {rule}")
    return value


@dataclass(frozen=True)
class Body:
    """One rigid body of a truck with its axles, validated.

    Attributes (positions in the body's own frame: metres behind its front
    axle for a rigid truck or tractor, behind its front end for a trailer):
    mass [kg], inertia [kg m^2], cg [m], axles (positions) [m], axle_masses
    [kg], ks [N/m], cs [N s/m], kt [N/m], ct [N s/m], groups (axles per unit,
    front first), group_inertia (one per unit of two or more axles) [kg m^2],
    fifth_wheel [m] or None, where (the key prefix for messages).
    """

    mass: float
    inertia: float
    cg: float
    axles: tuple[float, ...]
    axle_masses: tuple[float, ...]
    ks: tuple[float, ...]
    cs: tuple[float, ...]
    kt: tuple[float, ...]
    ct: tuple[float, ...]
    groups: tuple[int, ...]
    group_inertia: tuple[float, ...]
    fifth_wheel: float | None
    where: str


def body(
    body_mass: float,
    pitch_inertia: float,
    cg_distance: float,
    axle_positions: Sequence[float],
    axle_masses: Sequence[float],
    suspension_stiffness: Sequence[float],
    suspension_damping: Sequence[float],
    tyre_stiffness: Sequence[float],
    tyre_damping: Sequence[float],
    groups: Sequence[int] | None = None,
    group_inertia: Sequence[float] | None = None,
    fifth_wheel: float | None = None,
    *,
    where: str = "vehicle",
    role: str = "rigid",
) -> Body:
    """Validate one body's keys (units as in :class:`Body`) and return it.

    ``role``: "rigid" (a rigid truck: 2 to 6 axles, the first at 0), "tractor"
    (2 or 3 axles, the first at 0, a fifth wheel between the steer and the last
    axle) or "trailer" (1 to 3 axles behind its front end, the kingpin ahead of
    them). ``where`` prefixes the key in messages ("" for none).

    Raises :class:`~vbicheck.errors.PhysicsError` naming the key: list lengths
    that differ from ``axle_positions`` (both lengths named), positions not
    increasing, groups that do not add up to the axles, a fifth wheel outside the body.
    """

    def key(name: str) -> str:
        return f"{where}.{name}" if where else name

    axle_count = {"rigid": RIGID_AXLES, "tractor": TRACTOR_AXLES, "trailer": TRAILER_AXLES}[role]
    first_at_zero = role != "trailer"
    pos = tuple(float(x) for x in axle_positions)
    lo, hi = axle_count
    if not lo <= len(pos) <= hi:
        raise PhysicsError(f"{key('axle_positions')}: {len(pos)} axles: give {lo} to {hi}")
    for i, x in enumerate(pos):
        _finite(key(f"axle_positions[{i}]"), x, None)
    if first_at_zero and pos[0] != 0.0:
        raise PhysicsError(f"{key('axle_positions[0]')}: {pos[0]:g}: must be 0 (positions are "
                           "measured behind the front axle) [m]")
    if not first_at_zero and pos[0] < 0.0:
        raise PhysicsError(f"{key('axle_positions[0]')}: {pos[0]:g}: must be >= 0 (positions "
                           "are measured behind the trailer's front end) [m]")
    for i in range(1, len(pos)):
        if not pos[i] > pos[i - 1]:
            raise PhysicsError(f"{key(f'axle_positions[{i}]')}: {pos[i]:g}: must be greater than "
                               f"axle_positions[{i - 1}] = {pos[i - 1]:g} (front first, "
                               "increasing) [m]")
    lists = {}
    for name, values, strict in zip(PER_AXLE, (axle_masses, suspension_stiffness,
                                              suspension_damping, tyre_stiffness, tyre_damping),
                                   (True, True, False, True, False), strict=True):
        vals = tuple(values)
        if len(vals) != len(pos):
            raise PhysicsError(f"{key(name)}: {len(vals)} values but axle_positions has "
                               f"{len(pos)}: give one value per axle")
        lists[name] = tuple(_finite(key(f"{name}[{i}]"), v, 0.0, strict)
                           for i, v in enumerate(vals))
    grp = tuple(int(n) for n in groups) if groups is not None else (1,) * len(pos)
    if any(n < 1 for n in grp) or sum(grp) != len(pos):
        raise PhysicsError(f"{key('groups')}: {list(grp)}: the axles of each group, front first, "
                           f"must be >= 1 and add up to the {len(pos)} axles")
    multi = [k for k, n in enumerate(grp) if n > 1]
    if group_inertia is None:
        gi = tuple(_derived_group_inertia(pos, lists["axle_masses"], grp, k) for k in multi)
    else:
        gi = tuple(group_inertia)
        if len(gi) != len(multi):
            raise PhysicsError(f"{key('group_inertia')}: {len(gi)} values but groups has "
                               f"{len(multi)} group(s) of two or more axles: give one per group")
        gi = tuple(_finite(key(f"group_inertia[{i}]"), v, 0.0)
                   for i, v in enumerate(gi))
    fw = None
    if fifth_wheel is not None:
        if role == "rigid":
            raise PhysicsError(f"{key('fifth_wheel')}: a rigid truck has no fifth wheel")
        fw = _finite(key("fifth_wheel"), fifth_wheel, None)
    elif role != "rigid":
        raise PhysicsError(f"{key('fifth_wheel')}: required key is missing [m]")
    if role == "tractor" and not 0.0 < fw <= pos[-1]:
        raise PhysicsError(f"{key('fifth_wheel')}: {fw:g}: outside the tractor; must be > 0 "
                           f"and <= its last axle at {pos[-1]:g} m behind the steer axle [m]")
    if role == "trailer" and not 0.0 <= fw < pos[0]:
        raise PhysicsError(f"{key('fifth_wheel')}: {fw:g}: outside the trailer; the kingpin "
                           f"must be >= 0 (its front end) and ahead of its first axle at "
                           f"{pos[0]:g} m [m]")
    return Body(mass=_finite(key("body_mass"), body_mass),
                inertia=_finite(key("pitch_inertia"), pitch_inertia),
                cg=_finite(key("cg_distance"), cg_distance, None),
                axles=pos, axle_masses=lists["axle_masses"],
                ks=lists["suspension_stiffness"], cs=lists["suspension_damping"],
                kt=lists["tyre_stiffness"], ct=lists["tyre_damping"], groups=grp,
                group_inertia=gi, fifth_wheel=fw, where=where)


def _units(groups: Sequence[int]) -> list[list[int]]:
    """Axle indices of each suspension unit."""
    out, k = [], 0
    for n in groups:
        out.append(list(range(k, k + n)))
        k += n
    return out


def _derived_group_inertia(pos, masses, groups, k) -> float:
    """Pitch inertia of a walking beam when none is given: its axle masses at their
    distances from the pivot, ``sum m_j e_j^2``. [kg m^2]"""
    idx = _units(groups)[k]
    x = np.asarray(pos)[idx]
    return float(np.sum(np.asarray(masses)[idx] * (x - x.mean()) ** 2))


@dataclass
class _Assembly:
    """Full-coordinate matrices of a set of bodies (before any constraint)."""

    names: list[str]
    mass: list[float]
    k: np.ndarray
    c: np.ndarray
    t: np.ndarray
    f: np.ndarray
    offsets: list[float]
    kt: list[float]
    ct: list[float]
    contact_dofs: list[int]


def _assemble(bodies: Sequence[tuple[Body, float, str]]) -> tuple[_Assembly, list[int]]:
    """Matrices of the bodies, each placed at ``shift`` (its frame's origin behind the
    vehicle's front axle). Returns the assembly and each body's z DOF index."""
    names: list[str] = []
    mass: list[float] = []
    body_dofs = []
    for b, _, label in bodies:
        body_dofs.append(len(names))
        names += [f"{label} bounce", f"{label} pitch"]
        mass += [b.mass, b.inertia]
    springs = []  # (unit z dof, body index, lever, ks, cs)
    tyres = []  # (unit z dof, theta dof or -1, e, x, kt, ct)
    for bi, (b, shift, label) in enumerate(bodies):
        for u, idx in enumerate(_units(b.groups)):
            x = np.asarray(b.axles)[idx]
            centre = float(x.mean())
            z = len(names)
            m_u = float(sum(b.axle_masses[j] for j in idx))
            tag = f"{label} axle {idx[0] + 1}" if len(idx) == 1 else \
                f"{label} group {idx[0] + 1}-{idx[-1] + 1}"
            names.append(tag if len(idx) == 1 else f"{tag} bounce")
            mass.append(m_u)
            th = -1
            if len(idx) > 1:
                th = len(names)
                names.append(f"{tag} pitch")
                mass.append(b.group_inertia[sum(1 for n in b.groups[:u] if n > 1)])
            springs.append((z, bi, centre - b.cg, sum(b.ks[j] for j in idx),
                            sum(b.cs[j] for j in idx)))
            for j, xj in zip(idx, x, strict=True):
                tyres.append((z, th, float(xj - centre), float(xj + shift), b.kt[j], b.ct[j]))
    n = len(names)
    k = np.zeros((n, n))
    c = np.zeros((n, n))
    for z, bi, lever, ks, cs in springs:
        a = np.zeros(n)
        a[z] = 1.0
        a[body_dofs[bi]] = -1.0
        a[body_dofs[bi] + 1] = -lever
        k += ks * np.outer(a, a)
        c += cs * np.outer(a, a)
    t = np.zeros((len(tyres), n))
    for j, (z, th, e, *_rest) in enumerate(tyres):
        t[j, z] = 1.0
        if th >= 0:
            t[j, th] = e
    f = np.zeros(n)
    for i, name in enumerate(names):
        if not name.endswith("pitch"):
            f[i] = mass[i] * GRAVITY
    asm = _Assembly(names=names, mass=mass, k=k, c=c, t=t, f=f,
                    offsets=[ty[3] for ty in tyres], kt=[ty[4] for ty in tyres],
                    ct=[ty[5] for ty in tyres], contact_dofs=[ty[0] for ty in tyres])
    return asm, body_dofs


def _vehicle(model: str, asm: _Assembly, lmat: np.ndarray, names: list[str],
             labels: Sequence[str], parameters: dict) -> Vehicle:
    """Reduce the assembly by ``y_full = L y`` and wrap it as a :class:`Vehicle`."""
    m = lmat.T @ np.diag(asm.mass) @ lmat
    t = asm.t @ lmat
    cdofs = tuple(int(np.flatnonzero(row)[0]) for row in t)
    point = np.zeros(len(asm.names))
    point[0] = 1.0  # centre of mass of the first (front) body
    offs = np.asarray(asm.offsets)
    return Vehicle(model=model, mass=m, damping=lmat.T @ asm.c @ lmat,
                   stiffness=lmat.T @ asm.k @ lmat, gravity_loads=lmat.T @ asm.f,
                   contact_dofs=cdofs, tyre_stiffness=tuple(asm.kt),
                   tyre_damping=tuple(asm.ct), axle_offsets=tuple(float(x) for x in offs - offs[0]),
                   body_point=point @ lmat, dof_names=tuple(names), parameters=parameters,
                   contact=t, axle_labels=tuple(labels))


def rigid_truck(
    body_mass: float,
    pitch_inertia: float,
    cg_distance: float,
    axle_positions: Sequence[float],
    axle_masses: Sequence[float],
    suspension_stiffness: Sequence[float],
    suspension_damping: Sequence[float],
    tyre_stiffness: Sequence[float],
    tyre_damping: Sequence[float],
    groups: Sequence[int] | None = None,
    group_inertia: Sequence[float] | None = None,
) -> Vehicle:
    """Rigid truck with 2 to 6 axles: a bouncing and pitching body on one suspension per
    axle (or per walking-beam group), each axle a mass on its tyre.

    Parameters
    ----------
    body_mass : float
        Sprung mass. [kg]
    pitch_inertia : float
        Pitch inertia of the body about its centre of mass. [kg m^2]
    cg_distance : float
        Centre of mass behind the front axle. [m]
    axle_positions : sequence of float
        Axles behind the front axle, first 0, increasing. [m]
    axle_masses, suspension_stiffness, suspension_damping, tyre_stiffness, tyre_damping
        One value per axle, front first. [kg], [N/m], [N s/m], [N/m], [N s/m]
    groups : sequence of int, optional
        Axles per suspension unit, front first (default: every axle on its own);
        a unit of two or more axles is a walking beam on one suspension (the
        axles' suspension values add) pivoting at the mean of its axle positions.
    group_inertia : sequence of float, optional
        Pitch inertia of each walking beam. [kg m^2] Default ``sum m_j e_j^2``.

    DOFs: body bounce (at the centre of mass) and pitch, then each unit's
    bounce (and pitch for a group). With two axles this is the half car of
    :func:`~vbicheck.core.vehicle.half_car` in other coordinates.
    """
    b = body(body_mass, pitch_inertia, cg_distance, axle_positions, axle_masses,
             suspension_stiffness, suspension_damping, tyre_stiffness, tyre_damping,
             groups, group_inertia, where="vehicle")
    asm, _ = _assemble([(b, 0.0, "body")])
    n = len(asm.names)
    names = ["body bounce", "body pitch"] + [s.replace("body ", "", 1) for s in asm.names[2:]]
    labels = ["front"] + [f"axle {j + 1}" for j in range(1, len(b.axles))]
    if len(b.axles) == 2:
        labels = ["front", "rear"]
    params = {"body_mass": b.mass, "pitch_inertia": b.inertia, "cg_distance": b.cg,
              "axle_positions": list(b.axles), "axle_masses": list(b.axle_masses),
              "suspension_stiffness": list(b.ks), "suspension_damping": list(b.cs),
              "tyre_stiffness": list(b.kt), "tyre_damping": list(b.ct)}
    if groups is not None:
        params["groups"] = list(b.groups)
        params["group_inertia"] = list(b.group_inertia)
    return _vehicle("rigid-truck", asm, np.eye(n), names, labels, params)


def tractor_semitrailer(tractor: dict, trailer: dict) -> Vehicle:
    """Tractor and semitrailer: two bouncing and pitching bodies pinned at the fifth wheel.

    Parameters
    ----------
    tractor : dict
        The keys of :func:`body` for the tractor: ``body_mass`` [kg],
        ``pitch_inertia`` [kg m^2], ``cg_distance`` and ``fifth_wheel`` [m behind
        the steer axle], ``axle_positions`` [m behind the steer axle, first 0]:
        a steer axle and a single or tandem drive group (2 or 3 axles), the
        per-axle lists, optional ``groups`` / ``group_inertia``.
    trailer : dict
        The same keys for the semitrailer, positions [m behind the trailer's
        front end]: ``fifth_wheel`` is the kingpin, ahead of the trailer's
        axles (1 to 3: single, tandem or tridem).

    DOFs: tractor bounce and pitch, trailer pitch (the trailer bounce is
    eliminated by the pin), then each unit. The fifth wheel must lie between
    the steer axle and the tractor's last axle.
    """
    a = body(**tractor, where="vehicle.tractor", role="tractor")
    b = body(**trailer, where="vehicle.trailer", role="trailer")
    assert a.fifth_wheel is not None and b.fifth_wheel is not None  # checked by body()
    shift = a.fifth_wheel - b.fifth_wheel  # trailer frame origin behind the steer axle
    asm, (z1, z2) = _assemble([(a, 0.0, "tractor"), (b, shift, "trailer")])
    n = len(asm.names)
    xf, x1, x2 = a.fifth_wheel, a.cg, b.cg + shift
    keep = [i for i in range(n) if i != z2]
    lmat = np.zeros((n, n - 1))
    for col, i in enumerate(keep):
        lmat[i, col] = 1.0
    # z2 = z1 + (xf - x1) theta1 - (xf - x2) theta2
    lmat[z2, keep.index(z1)] = 1.0
    lmat[z2, keep.index(z1 + 1)] = xf - x1
    lmat[z2, keep.index(z2 + 1)] = -(xf - x2)
    names = [asm.names[i] for i in keep]
    labels = ["steer"] + (["drive"] if len(a.axles) == 2 else ["drive 1", "drive 2"]) + (
        ["trailer"] if len(b.axles) == 1 else [f"trailer {j + 1}" for j in range(len(b.axles))])

    def keys(p: Body) -> dict:
        out = {"body_mass": p.mass, "pitch_inertia": p.inertia, "cg_distance": p.cg,
               "fifth_wheel": p.fifth_wheel, "axle_positions": list(p.axles),
               "axle_masses": list(p.axle_masses), "suspension_stiffness": list(p.ks),
               "suspension_damping": list(p.cs), "tyre_stiffness": list(p.kt),
               "tyre_damping": list(p.ct)}
        if any(g > 1 for g in p.groups):
            out["groups"] = list(p.groups)
            out["group_inertia"] = list(p.group_inertia)
        return out

    return _vehicle("tractor-semitrailer", asm, lmat, names, labels,
                    {"tractor": keys(a), "trailer": keys(b)})
