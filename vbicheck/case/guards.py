"""Checks of a case beyond the schema: plausibility and provision ids (the cost guard is
:mod:`vbicheck.case.cost`).

Also used by ``vbicheck sweep`` on the cases it derives. Each check raises
one :class:`~vbicheck.errors.CaseFileError` line naming the field most
likely at fault and the fix.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np

from ..core import bridge as bm
from ..core import vehicle as vm
from ..core.amplification import statics
from ..core.settings import FAST_MODE_PHASE, resolve
from ..core.vehicle import Vehicle
from ..errors import CaseFileError
from ..limits import (
    BRIDGE_FREQUENCY_RANGE,
    MAX_DEFLECTION_RATIO,
    MAX_MASS_RATIO,
    MIN_STATIONARY_DAMPING_RATIO,
    VEHICLE_FREQUENCY_RANGE,
)
from ..vehicles.registry import blame
from .messages import meant, one_line, show
from .objects import Case
from .vehicle_guards import check_vehicle

# ---------------------------------------------------------------------------
# Plausibility
# ---------------------------------------------------------------------------


def check_plausible(case: Case) -> None:
    """Refuse what no real bridge and vehicle are, or what breaks the model's assumptions.

    In turn: natural frequencies no real bridge or vehicle has (a unit slip: EI in
    MN m^2, a mass in tonnes, a stiffness in kN/m), the vehicle's keys, gross mass, static
    axle loads and tyre deflections judged first (:func:`.vehicle_guards.check_vehicle`,
    so that the key named is the one at fault); a static deflection beyond
    :data:`~vbicheck.limits.MAX_DEFLECTION_RATIO` of the span or a vehicle heavier than
    :data:`~vbicheck.limits.MAX_MASS_RATIO` times the span (:func:`check_statics`); an
    undamped vehicle asked to start in its stationary state (:func:`check_damping`);
    a resolution whose error estimate would compare a run with itself
    (:func:`check_resolution`).

    Raises :class:`CaseFileError` naming the field most likely at fault.
    """
    check_frequencies(case)
    check_statics(case)
    check_damping(case)
    check_resolution(case)


def check_frequencies(case: Case) -> None:
    """Refuse a bridge or vehicle whose natural frequencies no real one has."""
    with np.errstate(all="ignore"):
        f1 = float(bm.natural_frequencies(case.bridge, 1)[0]) / (2 * np.pi)
    lo, hi = BRIDGE_FREQUENCY_RANGE
    if not lo <= f1 <= hi:
        b = case.bridge
        raise CaseFileError(case.source, one_line(
            f"bridge.flexural_rigidity: {show(b.flexural_rigidity)}: with span "
            f"{show(b.span)} m and mass_per_length {show(b.mass_per_length)} kg/m the "
            f"fundamental frequency is {f1:.3g} Hz, outside {lo:g}..{hi:g} Hz of real "
            "bridges; give EI in N m^2 and the mass in kg/m (e.g. 1.275e11 and 12000)"))
    check_vehicle(case)  # each key, the gross mass, axle loads, tyre deflections first
    v = case.vehicle
    if v.n_dof == 0:
        return
    try:
        with np.errstate(all="ignore"):
            fv = vm.natural_frequencies(v) / (2 * np.pi)
    except (np.linalg.LinAlgError, ValueError):
        fv = np.array([np.nan])
    lo, hi = VEHICLE_FREQUENCY_RANGE
    if np.all(np.isfinite(fv)) and fv.min() >= lo and fv.max() <= hi:
        return
    value = None
    if not np.all(np.isfinite(fv)):
        where, what = "vehicle", "has no finite natural frequencies"
    elif fv.min() < lo:
        where, value = blame(v, "soft")
        what = f"gives a vehicle frequency of {fv.min():.3g} Hz"
    else:
        where, value = blame(v, "stiff")
        what = f"gives a vehicle frequency of {fv.max():.3g} Hz"
    shown = f"{show(value)}: " if value is not None else ""
    raise CaseFileError(case.source, one_line(
        f"{where}: {shown}{what}, outside {lo:g}..{hi:g} Hz of road vehicles; give masses "
        "in kg, stiffnesses in N/m and the pitch inertia in kg m^2"))


def check_statics(case: Case) -> None:
    """Refuse a static deflection or a vehicle-to-bridge mass ratio far outside bridges.

    * static mid-span deflection under the vehicle's static axle loads at most
      ``MAX_DEFLECTION_RATIO x span`` (L/50; the reason is stated with the limit in
      :mod:`vbicheck.limits`): the model is linear, small-deflection beam theory;
    * vehicle mass (static axle loads / g) at most ``MAX_MASS_RATIO`` (2) times the mass
      of the span ``mass_per_length x span``.
    """
    b, v = case.bridge, case.vehicle
    with np.errstate(all="ignore"):
        ref = statics(b, v)
    for k, span in enumerate(b.spans, start=1):  # each span's mid-span against its length
        deflection = ref.effects.get(f"deflection:span-{k}", ref.deflection if k == 1 else 0.0)
        limit = MAX_DEFLECTION_RATIO * span
        if not deflection <= limit:  # also for nan
            what = ("mid-span deflection" if b.n_spans == 1
                    else f"deflection at mid-span of span {k} ({span:g} m)")
            raise CaseFileError(case.source, one_line(
                f"bridge.flexural_rigidity: {show(b.flexural_rigidity)}: the static {what} "
                f"under the vehicle is {deflection:.3g} m "
                f"({100 * deflection / span:.3g} % of the span), "
                f"beyond span/{1 / MAX_DEFLECTION_RATIO:g} = {limit:.3g} m: road bridges "
                "deflect less than span/300 and the model's small-deflection beam theory ends "
                "long before; give EI in N m^2 (e.g. 1.275e11 for a 40 m span)"))
    vehicle_mass = float(sum(ref.axle_loads)) / vm.GRAVITY
    span_mass = float(np.dot(b.masses, b.spans))
    ratio = vehicle_mass / span_mass
    if not ratio <= MAX_MASS_RATIO:
        raise CaseFileError(case.source, one_line(
            f"bridge.mass_per_length: {show(b.mass_per_length)}: the span weighs "
            f"{span_mass / 1e3:.3g} t and the vehicle {vehicle_mass / 1e3:.3g} t, a mass ratio "
            f"of {ratio:.3g}, far outside road bridges (at most {MAX_MASS_RATIO:g}; the "
            "paper's Example 2 has 0.083); give the mass per length in kg/m, not t/m"))


def vehicle_damping_ratios(v: Vehicle) -> np.ndarray:
    """Modal damping ratios of the vehicle standing on a rigid road, ascending. [-]
    (:func:`vbicheck.core.vehicle.damping_ratios`)"""
    return vm.damping_ratios(v)


def check_damping(case: Case) -> None:
    """Refuse an undamped vehicle asked to start in its stationary random state.

    ``start = "stationary"`` takes the vehicle's steady response on the approach
    road; a vehicle mode damped less than
    :data:`~vbicheck.limits.MIN_STATIONARY_DAMPING_RATIO` (0.1 % of critical) has
    none worth the name (undamped: none at all). The fix is named: the dampers'
    values, or ``start = "rest"`` (the paper's start from rest on the approach).
    """
    v = case.vehicle
    if case.settings.start != "stationary" or v.n_dof == 0:
        return
    zeta = vehicle_damping_ratios(v)
    if zeta.size and zeta.min() >= MIN_STATIONARY_DAMPING_RATIO:
        return
    if v.model == "convoy":
        # the member whose mode is the least damped, keyed as the case file has it (the
        # convoy's own key was "vehicles[].tyre_damping", a sprung mass's its "damping")
        k = min(range(len(v.members)), key=lambda i: _least_damping(v.members[i]))
        where, value = blame(v.members[k], undamped_dampers(v.members[k]), f"vehicles[{k}]")
    else:
        one = "vehicles" in case.document  # a convoy of one is its only vehicle
        where, value = blame(v, undamped_dampers(v), "vehicles[0]" if one else "vehicle")
    shown = f"{show(value)}: " if value is not None else ""
    # (round-off of an undamped mode, 3.3e-16 %, is none at all)
    least = (f"{100 * zeta.min():.2g} %" if zeta.size and zeta.min() > 1e-9 else "0 %")
    raise CaseFileError(case.source, one_line(
        f"{where}: {shown}a vehicle mode is damped {least} of critical (at least "
        f"{100 * MIN_STATIONARY_DAMPING_RATIO:g} % needed): an undamped vehicle has no "
        "stationary random response for start = \"stationary\"; give the dampers' values "
        "or set [analysis] start = \"rest\""))


def _least_damping(v: Vehicle) -> float:
    """The damping ratio of a vehicle's least-damped rigid-road mode (inf without one)."""
    zeta = vehicle_damping_ratios(v)
    return float(zeta.min()) if zeta.size else float("inf")


def undamped_dampers(v: Vehicle) -> str:
    """Which dampers leave the vehicle's least-damped mode undamped: "damper" (the
    suspension's) or "tyre-damper" (the tyres').

    For each undamped rigid-road mode ``phi`` the strain energy splits between the
    suspension springs (``phi K_s phi``) and the tyres (``sum kt_j (T_j phi)^2``), the
    dissipation likewise between the dampers (``C_s``, ``ct_j``). In the mode with the
    least modal damping the dampers to blame are those of the springs that do more of
    its springing than its damping: the tyres when their share of the strain energy
    exceeds their share of the dissipation (when nothing dissipates, when they hold more
    than half the strain energy; a walking beam's pitch, which only its tyres spring).
    """
    w, shapes = vm.mode_shapes(v)
    if w.size == 0:
        return "damper"
    t = vm.contact_matrix(v)
    kt, ct = np.asarray(v.tyre_stiffness), np.asarray(v.tyre_damping)
    zetas, tyre = [], []
    for k in range(w.size):
        phi = shapes[:, k]
        u = (t @ phi) ** 2
        es, et = float(phi @ v.stiffness @ phi), float(kt @ u)
        ds, dt = float(phi @ v.damping @ phi), float(ct @ u)
        mass = float(phi @ v.mass @ phi)
        zetas.append((ds + dt) / (2 * max(w[k], 1e-300) * mass) if mass > 0 else 0.0)
        e_share = et / (es + et) if es + et > 0 else 0.0
        d_share = dt / (ds + dt) if ds + dt > 0 else 0.5
        tyre.append(e_share > d_share)
    return "tyre-damper" if tyre[int(np.argmin(zetas))] else "damper"


def check_resolution(case: Case) -> None:
    """Refuse a time step at which the error estimate's companion run is no coarser.

    The companion (:meth:`~vbicheck.core.settings.Resolution.coarsened`) takes 1.5 times
    the step but never more than the highest mode's limit ``0.95 pi / omega_N``; a step
    at or above that limit gives the same run and an error estimate of zero. A given
    ``time_step`` may therefore be at most the largest the default would choose,
    ``FAST_MODE_PHASE / omega_N`` (:data:`~vbicheck.core.settings.FAST_MODE_PHASE`), which
    leaves the companion at least 1.19 times coarser. (Frequency points below
    :data:`~vbicheck.limits.FEWEST_FREQUENCY_POINTS` are refused by the schema.)
    """
    dt = case.settings.time_step
    if dt is None:
        return
    with np.errstate(all="ignore"):
        res = resolve(case.bridge, case.vehicle, case.roughness, np.asarray(case.speeds),
                      case.settings)
        w_fast = float(bm.natural_frequencies(case.bridge, res.modes)[-1])
    cap = FAST_MODE_PHASE / w_fast
    if dt <= cap * (1 + 1e-12):
        return
    raise CaseFileError(case.source, one_line(
        f"analysis.time_step: {show(dt)}: above {cap:.3g} s, the largest step for bridge mode "
        f"{res.modes} ({w_fast / (2 * np.pi):.3g} Hz): beyond it the frozen-matrix steps "
        "lose that mode's phase and the error estimate's coarser run would be the same "
        f"run; use at most {cap:.3g} s or leave time_step out"))


# ---------------------------------------------------------------------------
# Provision ids
# ---------------------------------------------------------------------------


def check_codes(case: Case, codes_dirs: Iterable[str | Path] = ()) -> None:
    """Every id in ``[check].codes`` names a provision (shipped or in ``codes_dirs``)."""
    if not case.check.codes:
        return
    dirs = tuple(codes_dirs)
    if dirs:
        from ..provisions import load_provisions

        known = load_provisions(dirs)  # a broken provision file: ProvisionError
    else:
        # the shipped files only, by name: a command that checks no provision (info) does
        # not pay for validating every provision file
        from ..resources import shipped_provision_files

        known = shipped_provision_files()
    for i, pid in enumerate(case.check.codes):
        if pid not in known:
            raise CaseFileError(case.source, one_line(
                f"check.codes[{i}]: {pid!r}: not a provision id{meant(pid, known)}; use one of "
                f"{', '.join(known)} (`vbicheck codes list`)"))
