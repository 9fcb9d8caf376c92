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

#: Plausible static tyre deflection, static axle load / tyre stiffness [m]. The library's
#: vehicles deflect 7-50 mm, the paper's idealised axles 5.45 mm (a truck tyre of 1e6 N/m
#: under 25 kN would give 2.5 cm; no tyre survey was read here); 1 mm to 0.5 m is five
#: times below and ten times above them. A tyre stiffness in kN/m gives metres (the
#: paper's half car: 5.4 m), a mass in tonnes over an N/m tyre micrometres.
TYRE_DEFLECTION_RANGE = (1e-3, 0.5)

#: Plausible static deflection of a sprung mass's one spring, m g / stiffness [m]. The
#: sprung mass stands on the road on that spring (tyre and suspension in series), so its
#: static deflection is g / omega^2 of its bounce: the template 27.6 mm (3 Hz), the
#: library's VBI-2D mass 35.4 mm (body bounce of road vehicles is commonly quoted at
#: 1-4 Hz, 15-250 mm; not read here in a source). 1 mm (15.8 Hz) to 0.5 m (0.70 Hz, 14
#: times the library's) holds them; a stiffness in kN/m gives
#: metres (the template: 27.6 m), a mass in t over an N/m spring micrometres.
SPRUNG_DEFLECTION_RANGE = (1e-3, 0.5)

#: Least distance between neighbouring axles of one body [m]: the half-car schema's least
#: ``axle_spacing`` and the sweep's ``MIN_AXLE_SPACING`` (0.1 m). The library's closest
#: axles are 1.1 m apart (the VBI-2D trailer tridem), eleven times more; axles a few
#: centimetres apart are positions typed in the wrong unit or spacings typed as positions.
MIN_AXLE_GAP = 0.1

#: Plausible pitch radius of gyration sqrt(pitch_inertia / body_mass) of a body, relative
#: to its length L (half car: axle_spacing; rigid truck and tractor: front to last axle;
#: trailer: kingpin to last axle). A uniform beam over its axles has 0.29 L; the shipped
#: vehicles lie between 0.071 L (the VBI-2D tractor-semitrailer's trailer, cantero-2a3)
#: and 1.0 L (the paper's idealised half car, 144 000 kg m^2 over 36 t and 2 m). An
#: inertia in t m^2 divides the radius by 31.6 (the paper's: 0.032 L, the rigid-truck
#: template's 0.012 L), a body mass in t with the inertia in kg m^2 multiplies it by 31.6
#: (the paper's 31.6 L, the template's 11.5 L). 0.04 L is 1.8 times below the lowest
#: shipped body and 7 times below a uniform beam, 2 L twice the paper's idealised body.
#: (No published survey of real bodies' radii was read: the band rests on the shipped,
#: published vehicles and on the unit slips it must catch.) The bounds are relative, so
#: a sweep's scaled half car (pitch inertia times (S / S0)^2) keeps its ratio.
GYRATION_RANGE = (0.04, 2.0)

#: Plausible walking-beam ``group_inertia`` relative to its axle masses at their distances
#: from the pivot, ``sum m_j e_j^2`` (the default when none is given) [-]. The shipped
#: groups have 0.11 (cantero-2a3-g113's tridem, 200 kg m^2 over 1815), 0.13-0.14
#: (veqmon2d-3a3) and 0.22 (the rigid-truck template's suggestion, 200 over 930); an
#: inertia in t m^2 is a thousandth of it. 0.01 is eleven times below the least; 100
#: leaves room for a heavy beam of its own.
GROUP_INERTIA_RANGE = (0.01, 100.0)


@dataclass(frozen=True)
class Part:
    """One body's keys: ``where`` the key prefix ("vehicle", "vehicle.trailer",
    "vehicles[1]"), ``params`` its keys as given, ``axles`` the indices of its axles in
    the whole vehicle (front first), ``model`` its model."""

    where: str
    params: dict
    axles: tuple[int, ...]
    model: str


def convoy_tables(case: Case) -> list[dict]:
    """The case file's ``[[vehicles]]`` tables as given (a table that is not one: empty),
    in order; none for a case with one ``[vehicle]``."""
    doc = case.document.get("vehicles") if isinstance(case.document, dict) else None
    if not isinstance(doc, list):
        return []
    return [t if isinstance(t, dict) else {} for t in doc]


def _member_tables(case: Case, n: int) -> list[int]:
    """Index of the ``[[vehicles]]`` table of each of the ``n`` convoy members (a table
    with ``repeat`` gives several); ``-1`` where the document does not tell."""
    out: list[int] = []
    for k, table in enumerate(convoy_tables(case)):
        rep = table.get("repeat", 1)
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
    _check_convoy_gaps(case)
    for part in ps:
        _check_gross_mass(case, part)
    for part in ps:
        _check_ranges(case, part)
    for part in ps:
        _check_axle_gaps(case, part)
        _check_sprung_deflection(case, part)
        _check_gyration(case, part)
        _check_group_inertia(case, part)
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


def _check_axle_gaps(case: Case, part: Part) -> None:
    """Neighbouring axles of one body at least :data:`MIN_AXLE_GAP` apart."""
    pos = part.params.get("axle_positions")
    if not isinstance(pos, list | tuple):
        return
    for i in range(1, len(pos)):
        gap = float(pos[i]) - float(pos[i - 1])
        if 0 < gap < MIN_AXLE_GAP:  # not increasing: the core's message
            raise CaseFileError(case.source, one_line(
                f"{part.where}.axle_positions[{i}]: {show(pos[i])}: {_length(gap)} behind "
                f"axle_positions[{i - 1}] = {show(pos[i - 1])}, closer than any road "
                f"vehicle's axles (at least {MIN_AXLE_GAP:g} m apart; the library's closest "
                "1.1 m); give the positions in m behind the front axle, not the "
                "spacings"))


def _check_convoy_gaps(case: Case) -> None:
    """A convoy member's ``gap`` (rear axle of the vehicle ahead to its front axle) at least
    :data:`MIN_AXLE_GAP`, as neighbouring axles of one body: two vehicles' axles are further
    apart than that by their tyres and overhangs."""
    for k, table in enumerate(convoy_tables(case)):
        gap = table.get("gap")
        if isinstance(gap, int | float) and not isinstance(gap, bool) and 0 < gap < MIN_AXLE_GAP:
            # the lead table's gap (with repeat) is between its own copies
            ahead = "the copy ahead" if k == 0 else "the vehicle ahead"
            raise CaseFileError(case.source, one_line(
                f"vehicles[{k}].gap: {show(gap)}: {_length(float(gap))} from the rear axle of "
                f"{ahead} to this one's front axle, closer than any two axles of road "
                f"vehicles (at least {MIN_AXLE_GAP:g} m apart; the library's closest axles "
                "1.1 m, and between two vehicles their overhangs add to that); give the gap "
                "in m"))


def _check_sprung_deflection(case: Case, part: Part) -> None:
    """A sprung mass's static deflection m g / k within :data:`SPRUNG_DEFLECTION_RANGE`."""
    p = part.params
    if part.model != "sprung-mass" or not {"mass", "stiffness"} <= set(p):
        return
    m, k = float(p["mass"]), float(p["stiffness"])
    if not (m > 0 and k > 0):
        return
    d = m * vm.GRAVITY / k
    lo, hi = SPRUNG_DEFLECTION_RANGE
    if lo <= d <= hi:
        return
    hint = ("give the stiffness in N/m, not kN/m" if d > hi else
            "give the mass in kg, not t, and the stiffness in N/m")
    def hz(deflection: float) -> float:  # the bounce of a mass on a spring deflected so
        return float(np.sqrt(vm.GRAVITY / deflection) / (2 * np.pi))

    raise CaseFileError(case.source, one_line(
        f"{part.where}.stiffness: {show(k)}: under the mass of {m:.4g} kg the spring "
        f"deflects {_length(d)} ({hz(d):.3g} Hz), outside {lo * 1e3:g} mm..{hi * 1e2:g} cm "
        f"(about {hz(lo):.3g}..{hz(hi):.2g} Hz) of a vehicle standing on its tyres and "
        f"suspension (the library's 35.4 mm); {hint}"))


def body_length(part: Part) -> float | None:
    """The length the body's pitch inertia is judged against [m]: a half car's
    ``axle_spacing``, a rigid truck's or tractor's front to last axle, a trailer's
    kingpin to last axle; None for a body without pitch."""
    p = part.params
    if "pitch_inertia" not in p:
        return None
    if "axle_spacing" in p:
        return float(p["axle_spacing"])
    pos = p.get("axle_positions")
    if not isinstance(pos, list | tuple) or not pos:
        return None
    front = float(p["fifth_wheel"]) if part.model == "trailer" else float(pos[0])
    return float(pos[-1]) - front


def _check_gyration(case: Case, part: Part) -> None:
    """Radius of gyration sqrt(I / m) within :data:`GYRATION_RANGE` of the body length;
    too large with a body lighter than its axles blames ``body_mass`` (in t)."""
    p, length = part.params, body_length(part)
    if length is None or not length > 0:
        return
    mass, inertia = float(p.get("body_mass", 0.0)), float(p["pitch_inertia"])
    if not (mass > 0 and inertia > 0):
        return
    r = float(np.sqrt(inertia / mass))
    lo, hi = GYRATION_RANGE
    if lo * length <= r <= hi * length:
        return
    axles = float(np.sum(p.get("axle_masses", 0.0)))
    what = {"half-car": "axle_spacing", "trailer": "kingpin to last axle"}.get(
        part.model, "front to last axle")
    band = (f"radius of gyration sqrt(pitch_inertia / body_mass) = {_length(r)}, "
            f"{r / length:.3g} times the body's length of {length:.4g} m ({what}), outside "
            f"{lo:g}..{hi:g} times it (a uniform beam 0.29)")
    if r > hi * length and mass < axles:
        raise CaseFileError(case.source, one_line(
            f"{part.where}.body_mass: {show(mass)}: lighter than its axles "
            f"({axles:.4g} kg) with pitch_inertia {show(inertia)} kg m^2: {band}; give the "
            "body mass in kg, not t"))
    hint = ("give it in kg m^2, not t m^2" if r < lo * length else
            "give it in kg m^2 about the body's centre of mass")
    raise CaseFileError(case.source, one_line(
        f"{part.where}.pitch_inertia: {show(inertia)}: with body_mass {show(mass)} kg the "
        f"{band}; {hint}"))


def _check_group_inertia(case: Case, part: Part) -> None:
    """Each walking beam's ``group_inertia`` within :data:`GROUP_INERTIA_RANGE` of its
    axle masses' ``sum m_j e_j^2`` about the pivot (the middle of its axles)."""
    p = part.params
    if not isinstance(p.get("group_inertia"), list | tuple) or "groups" not in p:
        return
    lo, hi = GROUP_INERTIA_RANGE
    pos, masses = np.asarray(p["axle_positions"], float), np.asarray(p["axle_masses"], float)
    first, k = 0, 0
    for n in p["groups"]:
        idx = list(range(first, first + int(n)))
        first += int(n)
        if n < 2:
            continue
        inertia = float(p["group_inertia"][k])
        x = pos[idx]
        ref = float(np.sum(masses[idx] * (x - x.mean()) ** 2))
        if inertia > 0 and ref > 0 and not lo <= inertia / ref <= hi:
            raise CaseFileError(case.source, one_line(
                f"{part.where}.group_inertia[{k}]: {show(inertia)}: {inertia / ref:.3g} "
                f"times the walking beam's axle masses at their distances from its pivot "
                f"(sum m e^2 = {ref:.4g} kg m^2, axle_positions[{idx[0]}..{idx[-1]}]), "
                f"outside {lo:g}..{hi:g} times it (the library's 0.11-0.22); give it in kg m^2, "
                "not t m^2, or leave it out for sum m e^2"))
        k += 1


def cg_key(part: Part) -> str | None:
    """The key placing the part's centre of gravity: ``cg_distance`` [m] (trucks),
    ``cg_position`` [-] (a half car's fraction of its axle spacing) or None."""
    return next((k for k in ("cg_distance", "cg_position") if k in part.params), None)


def _rebuild(case: Case, part: Part, cg: float) -> np.ndarray | None:
    """The part's axle loads [N] with its centre of gravity (:func:`cg_key`) moved to
    ``cg``, by rebuilding the member with the core factories (None for a model without
    one)."""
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
        elif member.model == "half-car":
            built = vm.half_car(**{**p, "cg_position": cg})
        elif member.model == "tractor-semitrailer":
            tractor, trailer = dict(p["tractor"]), dict(p["trailer"])
            (tractor if part.model == "tractor" else trailer)["cg_distance"] = cg
            built = trucks.tractor_semitrailer(tractor, trailer)
        else:
            return None
        return vm.static_axle_loads(built)
    return None


def cg_range(case: Case, part: Part) -> tuple[float, float] | None:
    """The open interval of the centre of gravity (:func:`cg_key`) over which every axle
    of the member carries a positive static load, the rest as given; None for a model
    without one. The axle loads are linear in the centre of gravity's position (a rigid
    body's weight moved along it, every other load fixed), so two rebuilds give them
    exactly (a half car's at its ends 0 and 1, the only positions it can be built at)."""
    key = cg_key(part)
    if key is None:
        return None
    x0 = 0.0 if key == "cg_position" else float(part.params[key])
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


def supports(part: Part) -> tuple[float, float]:
    """The body's end supports, in the units of its :func:`cg_key`: a half car 0 and 1
    (of axle_spacing), a rigid truck or tractor its first and last axle, a trailer its
    kingpin and last axle [m]."""
    p = part.params
    if cg_key(part) == "cg_position":
        return 0.0, 1.0
    pos = [float(x) for x in p["axle_positions"]]
    return (float(p["fifth_wheel"]) if part.model == "trailer" else pos[0]), pos[-1]


def allowed_cg(case: Case, part: Part) -> tuple[float, float] | None:
    """Where the centre of gravity may lie: strictly inside both :func:`cg_range` (every
    axle load positive) and the body's end supports (:func:`supports`). A centre of
    gravity at or beyond an end support leaves the far suspension carrying nothing of the
    body or pulling it down, in tension, which no vehicle standing on springs does (only
    the axle's own weight would keep that tyre loaded: the VBI-2D two-axle truck's loads
    stay positive from -0.43 to 5.43 m, its axles are at 0 and 5 m)."""
    interval = cg_range(case, part)
    if interval is None:
        return None
    front, rear = supports(part)
    return max(interval[0], front), min(interval[1], rear)


def _frame(part: Part) -> str:
    if cg_key(part) == "cg_position":
        return "(fractions of axle_spacing behind the front axle)"
    return "m behind " + ("its front end" if part.model == "trailer" else "the front axle")


def _check_axle_loads(case: Case, ps: list[Part], loads: np.ndarray) -> None:
    """The centre of gravity of each body within :func:`allowed_cg`, and every static
    axle load > 0; else blame the first centre of gravity outside its range (a trailer's
    centre of gravity loads the tractor's axles too)."""
    labels = case.vehicle.labels
    for part in ps:
        interval = allowed_cg(case, part)
        if interval is None:
            continue
        lo, hi = interval
        key = cg_key(part)
        x = float(part.params[key])
        if lo < x < hi or not lo < hi:
            continue
        member = [j for q in ps if _member_of(q) == _member_of(part) for j in q.axles]
        j = member[int(np.argmin(loads[member]))]
        front, rear = supports(part)
        if loads[j] <= 0:
            why = (f"axle '{labels[j]}' carries {loads[j] / 1e3:.4g} kN, a negative static "
                   "axle load")
        else:
            why = (f"the centre of gravity lies at or beyond an end of the body's supports "
                   f"({front:.4g} and {rear:.4g}), where a suspension carries nothing of "
                   "the body or holds it down in tension")
        raise CaseFileError(case.source, one_line(
            f"{part.where}.{key}: {show(x)}: {why}; the centre of gravity must lie strictly "
            f"between {lo:.4g} and {hi:.4g} {_frame(part)} so that every axle carries a "
            "positive load"))
    if np.all(loads > 0):
        return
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
    """A tyre deflecting too little on an axle that carries under a tenth of its
    vehicle's mean axle load, or whose tyre would deflect enough under that mean load
    (the stiffness is plausible, the load is not: the paper's half car with
    ``cg_position = 0.97`` leaves 30 kN on its front axle, 0.84 mm on its 3.6e7 N/m tyre,
    5.45 mm under the mean), with a centre of gravity that can move it: blame
    ``cg_distance`` or ``cg_position`` (near an end of its range), not the tyre."""
    member = [i for q in ps if _member_of(q) == _member_of(part) for i in q.axles]
    mean = float(np.mean(loads[member]))
    kt = float(case.vehicle.tyre_stiffness[j])
    if not (loads[j] < 0.1 * mean or mean / kt >= TYRE_DEFLECTION_RANGE[0]):
        return
    best = None  # the centre of gravity nearest an end of its range, relative to its width
    for q in ps:
        interval = allowed_cg(case, q) if _member_of(q) == _member_of(part) else None
        if interval is None or not np.all(np.isfinite(interval)) or not interval[0] < interval[1]:
            continue
        lo, hi = interval
        x = float(q.params[cg_key(q)])
        gap = min(abs(x - lo), abs(hi - x)) / (hi - lo)
        if best is None or gap < best[0]:
            best = (gap, q, lo, hi)
    if best is None:
        return
    _, q, lo, hi = best
    key = cg_key(q)
    raise CaseFileError(case.source, one_line(
        f"{q.where}.{key}: {show(q.params[key])}: axle "
        f"'{case.vehicle.labels[j]}' carries only {loads[j] / 1e3:.4g} kN (the mean "
        f"axle {mean / 1e3:.4g} kN): the centre of gravity is near an end of "
        f"{lo:.4g}..{hi:.4g} {_frame(q)}, the range that keeps every axle loaded; "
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
