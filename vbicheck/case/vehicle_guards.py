"""Plausibility of a case's vehicle, key by key, before its natural frequencies are judged.

:func:`check_vehicle` runs, for every vehicle model (sprung mass, quarter car, half car,
rigid truck, tractor-semitrailer, every member of a convoy, presets, which are the same
tables): each mass and stiffness against a band no real road vehicle leaves
(:data:`KEY_RANGES`); the gross mass (:data:`MIN_GROSS_MASS`); every static axle load
positive, i.e. the centre of gravity inside the range its axles can carry (the range is
computed and printed); and each tyre's static deflection under its axle load
(:data:`TYRE_DEFLECTION_RANGE`). The frequency check in :mod:`.guards` then blames what
is left. Each refusal is one :class:`~vbicheck.errors.CaseFileError` line naming the
dotted case-file key (``vehicle.tyre_stiffness[1]``, ``vehicle.trailer.cg_distance``,
``vehicles[2].axle_masses[0]``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core import trucks
from ..core import vehicle as vm
from ..errors import CaseFileError
from .messages import one_line, show
from .objects import Case

#: Plausible band of each per-axle (or per-vehicle) key, in SI [kg] or [N/m], with the
#: reason. Each is about ten times wider, on the side a unit slip goes, than the real
#: vehicles it covers, and holds every example, test case, ``init`` template and library
#: vehicle (measured with this module's test: the lightest axle there 200 kg, tyres
#: 1.6e6..7.2e7 N/m, suspensions 4e5..1.8e7 N/m). Typical values are those of the
#: vehicle-dynamics textbooks (T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE
#: 1992; J. Y. Wong, Theory of Ground Vehicles, Wiley):
#:
#: * ``axle_masses`` (``axle_mass``) >= 4 kg: the lightest real axle, a small car's two
#:   wheels with tyres, hubs and brakes, weighs some 40 kg or more; an axle typed in
#:   tonnes (0.7 for 700 kg) falls below a tenth of it;
#: * ``tyre_stiffness`` 1e4..1e9 N/m: a passenger-car tyre is of the order of 2e5 N/m, a
#:   truck tyre 1e6 N/m, a dual-tyred axle a few 1e6 N/m; the paper's idealised axles
#:   have 3.6e7 and 7.2e7 N/m. 1e4 is a twentieth of a car tyre (a truck's tyres typed in
#:   kN/m give 1e3..4e3), 1e9 is 14 times the paper's stiffest;
#: * ``suspension_stiffness`` (and a sprung mass's ``stiffness``) 1e3..1e9 N/m: a car's
#:   softest road springs are of the order of 1.5e4 N/m per wheel, a truck axle's
#:   2e5..2e6 N/m, the paper's 9e6..1.8e7 N/m.
KEY_RANGES: dict[str, tuple[float, float, str]] = {
    "axle_masses": (4.0, np.inf, "kg"),
    "axle_mass": (4.0, np.inf, "kg"),
    "tyre_stiffness": (1e4, 1e9, "N/m"),
    "suspension_stiffness": (1e3, 1e9, "N/m"),
    "stiffness": (1e3, 1e9, "N/m"),
}

#: Least gross mass of a vehicle (body plus axles) [kg]. A motorcycle weighs some
#: 150-250 kg, a small passenger car about 1000 kg, the lightest vehicle shipped
#: (vehicles/vbi2d-sprung-mass-5750.toml) 5750 kg, the paper's 40 000 kg. A vehicle
#: typed in tonnes (36 for 36 000 kg, with kN/m and kN s/m) falls below it by far; its
#: frequencies and tyre deflections are those of the real one, so only its mass can
#: show the slip.
MIN_GROSS_MASS = 100.0

#: Plausible static tyre deflection, static axle load / tyre stiffness [m]. Real tyres
#: deflect about 1-5 cm under their rated load (a truck tyre of 1e6 N/m under 25 kN:
#: 2.5 cm; the library's vehicles 7-50 mm; the paper's idealised axles 5.45 mm); 1 mm to
#: 0.5 m is ten times wider on either side. A tyre stiffness in kN/m gives metres (the
#: paper's half car: 5.4 m), a mass in tonnes over an N/m tyre micrometres.
TYRE_DEFLECTION_RANGE = (1e-3, 0.5)


@dataclass(frozen=True)
class Part:
    """One body's keys: ``where`` the key prefix ("vehicle", "vehicle.trailer",
    "vehicles[1]"), ``params`` its keys as given, ``axles`` the indices of its axles in
    the whole vehicle (front first), ``model`` its model."""

    where: str
    params: dict
    axles: tuple[int, ...]
    model: str


def _member_tables(case: Case, n: int) -> list[int]:
    """Index of the ``[[vehicles]]`` table of each of the ``n`` convoy members (a table
    with ``repeat`` gives several); ``-1`` where the document does not tell."""
    doc = case.document.get("vehicles") if isinstance(case.document, dict) else None
    out: list[int] = []
    if isinstance(doc, list):
        for k, table in enumerate(doc):
            rep = table.get("repeat", 1) if isinstance(table, dict) else 1
            out += [k] * (rep if isinstance(rep, int) and rep > 0 else 1)
    return out if len(out) == n else [-1] * n


def parts(case: Case) -> list[Part]:
    """The bodies of the case's vehicle with their key prefixes (:class:`Part`)."""
    v = case.vehicle
    members = v.members if v.model == "convoy" else (v,)
    tables = (_member_tables(case, len(members)) if v.model == "convoy" else [0])
    out: list[Part] = []
    first = 0
    for member, k in zip(members, tables, strict=True):
        prefix = "vehicle" if v.model != "convoy" else (
            f"vehicles[{k}]" if k >= 0 else "vehicles[]")
        p = member.parameters
        if member.model == "tractor-semitrailer":
            n1 = len(p["tractor"]["axle_positions"])
            out.append(Part(f"{prefix}.tractor", p["tractor"],
                            tuple(range(first, first + n1)), "tractor"))
            out.append(Part(f"{prefix}.trailer", p["trailer"],
                            tuple(range(first + n1, first + member.n_axles)), "trailer"))
        else:
            out.append(Part(prefix, p, tuple(range(first, first + member.n_axles)),
                            member.model))
        first += member.n_axles
    return out


def check_vehicle(case: Case) -> None:
    """Refuse a vehicle no real one is, naming the key most likely at fault (module doc).

    Moving forces (no DOFs) are left to the schema.
    """
    v = case.vehicle
    if v.n_dof == 0:
        return
    ps = parts(case)
    for part in ps:
        _check_gross_mass(case, part)
    for part in ps:
        _check_ranges(case, part)
    with np.errstate(all="ignore"):
        loads = vm.static_axle_loads(v)
    _check_axle_loads(case, ps, loads)
    for part in ps:
        _check_tyre_deflection(case, ps, part, loads)


def _values(value) -> list[tuple[str, float]]:
    if isinstance(value, list | tuple):
        return [(f"[{i}]", float(x)) for i, x in enumerate(value)]
    return [("", float(value))]


def _check_ranges(case: Case, part: Part) -> None:
    for key, (lo, hi, unit) in KEY_RANGES.items():
        if key not in part.params:
            continue
        for index, x in _values(part.params[key]):
            if x <= 0 or lo <= x <= hi:  # zero and negatives: the schema's and core's
                continue
            side = f"below {lo:g}" if x < lo else f"above {hi:g}"
            hint = ("give it in kg, not t" if unit == "kg" else
                    "give it in N/m, not kN/m" if x < lo else "give it in N/m")
            raise CaseFileError(case.source, one_line(
                f"{part.where}.{key}{index}: {show(x)}: {side} {unit}, outside "
                f"{lo:g}..{hi:g} {unit} of road vehicles; {hint}"
                if np.isfinite(hi) else
                f"{part.where}.{key}{index}: {show(x)}: lighter than any road vehicle's "
                f"axle (at least {lo:g} {unit}); {hint}"))


def _check_gross_mass(case: Case, part: Part) -> None:
    p = part.params
    key = "mass" if part.model == "sprung-mass" else "body_mass"
    if key not in p:
        return
    axles = p.get("axle_masses", p.get("axle_mass", 0.0))
    total = float(p[key]) + float(np.sum(axles))
    if total >= MIN_GROSS_MASS:
        return
    what = "the vehicle" if part.model != "trailer" else "the trailer"
    raise CaseFileError(case.source, one_line(
        f"{part.where}.{key}: {show(p[key])}: {what} weighs {total:.3g} kg with its axles, "
        f"lighter than any road vehicle (at least {MIN_GROSS_MASS:g} kg); give masses in "
        "kg, not t, stiffnesses in N/m, dampings in N s/m and the pitch inertia in kg m^2"))


def _rebuild(case: Case, part: Part, cg: float) -> np.ndarray | None:
    """The part's axle loads [N] with its ``cg_distance`` moved to ``cg`` [m] (None for a
    model without one), by rebuilding the member with the core factories."""
    v = case.vehicle
    members = v.members if v.model == "convoy" else (v,)
    first = 0
    for member in members:
        span = tuple(range(first, first + member.n_axles))
        first += member.n_axles
        if not set(part.axles) <= set(span):
            continue
        p = member.parameters
        if member.model == "rigid-truck":
            built = trucks.rigid_truck(**{**p, "cg_distance": cg})
        elif member.model == "tractor-semitrailer":
            tractor, trailer = dict(p["tractor"]), dict(p["trailer"])
            (tractor if part.model == "tractor" else trailer)["cg_distance"] = cg
            built = trucks.tractor_semitrailer(tractor, trailer)
        else:
            return None
        return vm.static_axle_loads(built)
    return None


def cg_range(case: Case, part: Part) -> tuple[float, float] | None:
    """The open interval of ``cg_distance`` [m] over which every axle of the member
    carries a positive static load, the rest as given; None for a model without
    ``cg_distance``. The axle loads are linear in the centre of gravity's position (a
    rigid body's weight moved along it, every other load fixed), so two rebuilds give
    them exactly."""
    if "cg_distance" not in part.params:
        return None
    x0 = float(part.params["cg_distance"])
    with np.errstate(all="ignore"):
        p0, p1 = _rebuild(case, part, x0), _rebuild(case, part, x0 + 1.0)
    if p0 is None or p1 is None:
        return None
    lo, hi = -np.inf, np.inf
    for a, b in zip(p0, p1 - p0, strict=True):  # load = a + b (x - x0) > 0
        if b > 0:
            lo = max(lo, x0 - a / b)
        elif b < 0:
            hi = min(hi, x0 - a / b)
        elif a <= 0:
            return (np.nan, np.nan)
    return lo, hi


def _check_axle_loads(case: Case, ps: list[Part], loads: np.ndarray) -> None:
    """Every static axle load > 0; else blame the first ``cg_distance`` outside the range
    that keeps them so (a trailer's centre of gravity loads the tractor's axles too)."""
    if np.all(loads > 0):
        return
    labels = case.vehicle.labels
    for part in ps:
        interval = cg_range(case, part)
        if interval is None:
            continue
        lo, hi = interval
        x = float(part.params["cg_distance"])
        if lo < x < hi or not lo < hi:
            continue
        member = [j for q in ps if _member_of(q) == _member_of(part) for j in q.axles]
        j = member[int(np.argmin(loads[member]))]
        frame = "its front end" if part.model == "trailer" else "the front axle"
        raise CaseFileError(case.source, one_line(
            f"{part.where}.cg_distance: {show(x)}: axle '{labels[j]}' carries "
            f"{loads[j] / 1e3:.4g} kN, a negative static axle load; the centre of gravity "
            f"must lie strictly between {lo:.4g} and {hi:.4g} m behind {frame} so that "
            "every axle carries a positive load"))
    j = int(np.argmin(loads))
    where = next((p.where for p in ps if j in p.axles), "vehicle")
    raise CaseFileError(case.source, one_line(
        f"{where}: axle '{labels[j]}' carries {loads[j] / 1e3:.4g} kN, a static axle load "
        "that is not positive; place the centre of gravity within the axles and give "
        "masses in kg"))


def _member_of(part: Part) -> str:
    """The key prefix of the vehicle a part belongs to (a tractor's and its trailer's
    are the same)."""
    if part.model in ("tractor", "trailer"):
        return part.where.rsplit(".", 1)[0]
    return part.where


def _check_unloaded_axle(case: Case, ps: list[Part], part: Part, j: int,
                         loads: np.ndarray) -> None:
    """An axle carrying under a tenth of its vehicle's mean axle load, with a centre of
    gravity that can move it: blame ``cg_distance`` (near an end of its range), not the
    tyre."""
    member = [i for q in ps if _member_of(q) == _member_of(part) for i in q.axles]
    mean = float(np.mean(loads[member]))
    if not loads[j] < 0.1 * mean:
        return
    best = None  # the centre of gravity nearest an end of its range, relative to its width
    for q in ps:
        interval = cg_range(case, q) if _member_of(q) == _member_of(part) else None
        if interval is None or not np.all(np.isfinite(interval)):
            continue
        lo, hi = interval
        x = float(q.params["cg_distance"])
        gap = min(abs(x - lo), abs(hi - x)) / (hi - lo)
        if best is None or gap < best[0]:
            best = (gap, q, lo, hi)
    if best is None:
        return
    _, q, lo, hi = best
    frame = "its front end" if q.model == "trailer" else "the front axle"
    raise CaseFileError(case.source, one_line(
        f"{q.where}.cg_distance: {show(q.params['cg_distance'])}: axle "
        f"'{case.vehicle.labels[j]}' carries only {loads[j] / 1e3:.4g} kN (the mean "
        f"axle {mean / 1e3:.4g} kN): the centre of gravity is near an end of "
        f"{lo:.4g}..{hi:.4g} m behind {frame}, the range that keeps every axle loaded; "
        "give its real position"))


def _check_tyre_deflection(case: Case, ps: list[Part], part: Part,
                           loads: np.ndarray) -> None:
    if part.model == "sprung-mass":  # its one spring is the whole vehicle's (frequency check)
        return
    lo, hi = TYRE_DEFLECTION_RANGE
    kt = case.vehicle.tyre_stiffness
    for i, j in enumerate(part.axles):
        d = loads[j] / kt[j]
        if lo <= d <= hi:
            continue
        if d < lo:
            _check_unloaded_axle(case, ps, part, j, loads)
        given = part.params["tyre_stiffness"]
        index = f"[{i}]" if isinstance(given, list | tuple) else ""
        hint = ("give the tyre stiffness in N/m, not kN/m" if d > hi else
                "give masses in kg, not t, and the tyre stiffness in N/m")
        raise CaseFileError(case.source, one_line(
            f"{part.where}.tyre_stiffness{index}: {show(kt[j])}: under its static axle load "
            f"of {loads[j] / 1e3:.4g} kN the tyre deflects {_length(d)}, outside "
            f"{lo * 1e3:g} mm..{hi * 1e2:g} cm of road vehicles (real tyres 1-5 cm); {hint}"))


def _length(d: float) -> str:
    return f"{d:.3g} m" if abs(d) >= 0.1 else f"{d * 1e3:.3g} mm"
