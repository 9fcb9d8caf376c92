"""The vehicle models, one module each, and what the rest of vbicheck asks of them.

A model module holds its ``NAME``, ``TITLE`` (of the ``init`` template), the
case-file table ``Table`` (pydantic, ``model`` as the discriminator),
``build(table)`` (the core :class:`~vbicheck.core.vehicle.Vehicle`), the
``TEMPLATE`` text of its ``[vehicle]`` table, ``with_axle_spacing(vehicle, S)``
(the sweep's rule, ``SPACING_RULE``; None for a one-axle model) and
``bodies(vehicle)`` (the outline a sketch draws). The case schema's union, the
JSON Schema, the spelling hints, ``vbicheck init --vehicle MODEL``, the sweep and
the report read them from here; adding a model is one module plus its entry in
:data:`MODULES`.

Convoys (``[[vehicles]]``) are members of the same tables with ``gap`` [m, the
clear distance from the rear axle of the vehicle ahead to the member's front
axle] and ``repeat`` (copies of the member, each ``gap`` behind the one ahead).
"""

from __future__ import annotations

from types import ModuleType
from typing import Annotated, Any, Union

import numpy as np
from pydantic import Field, create_model

from ..core import vehicle as vm
from ..core.vehicle import Vehicle
from ..errors import InputError
from . import half_car, quarter_car, rigid_truck, sprung_mass, templates, tractor_semitrailer
from .fields import MAX_AXLE_SPACING

#: Every model module, by its ``model`` value (the order of the messages' "use one of").
MODULES: dict[str, ModuleType] = {m.NAME: m for m in (
    sprung_mass, quarter_car, half_car, rigid_truck, tractor_semitrailer)}
VEHICLE_MODELS = tuple(MODULES)
#: Every vehicle table, by its ``model`` value.
VEHICLE_SCHEMAS = {name: m.Table for name, m in MODULES.items()}
#: The ``[vehicle]`` table: one of the models, chosen by its ``model`` key.
VehicleModel = Annotated[Union[tuple(VEHICLE_SCHEMAS.values())],  # noqa: UP007
                         Field(discriminator="model")]
#: Keys that hold one value per axle of a two-axle model (front, rear).
PAIR_FIELDS = half_car.PAIR_FIELDS

Gap = Annotated[float, Field(gt=0.0, le=10 * MAX_AXLE_SPACING, allow_inf_nan=False)]
Repeat = Annotated[int, Field(ge=1, le=20)]


def _member(table: type) -> type:
    return create_model(
        table.__name__.removesuffix("Model") + "InConvoy",
        __base__=table,
        gap=(Gap | None, Field(None, description="Clear distance from the rear axle of the "
                                                 "vehicle ahead to this one's front axle [m]")),
        repeat=(Repeat, Field(1, description="Copies of this vehicle, each gap behind the "
                                             "one ahead")))


#: The tables of ``[[vehicles]]`` members (a vehicle table plus ``gap`` and ``repeat``).
MEMBER_SCHEMAS = {name: _member(t) for name, t in VEHICLE_SCHEMAS.items()}
ConvoyMember = Annotated[Union[tuple(MEMBER_SCHEMAS.values())],  # noqa: UP007
                         Field(discriminator="model")]


def module(name: str) -> ModuleType:
    """The module of model ``name``; an :class:`InputError` naming the models otherwise."""
    return MODULES[templates.check_model(name)]


def build_vehicle(table: Any) -> Vehicle:
    """Core vehicle from a validated vehicle table."""
    return MODULES[table.model].build(table)


def build_convoy(members: list[Any]) -> Vehicle:
    """One core vehicle (:func:`vbicheck.core.vehicle.convoy`) from validated
    ``[[vehicles]]`` members, front first. Raises :class:`InputError` for a missing
    or superfluous gap."""
    vehicles: list[Vehicle] = []
    gaps: list[float] = []
    for i, m in enumerate(members):
        if i == 0 and m.gap is not None and m.repeat == 1:
            raise InputError(f"vehicles[0].gap: {m.gap:g}: the lead vehicle has no vehicle "
                             "ahead; give gap from the second vehicle on, or with repeat > 1 "
                             "for the distance between its copies [m]")
        if m.gap is None and (i > 0 or m.repeat > 1):
            between = (f" (with repeat = {m.repeat}, between the lead vehicle's copies)"
                       if i == 0 else "")
            raise InputError(f"vehicles[{i}].gap: required key is missing: the clear distance "
                             "from the rear axle of the vehicle ahead to this one's front "
                             f"axle [m]{between}")
        v = build_vehicle(m)
        for _ in range(m.repeat):
            if vehicles:
                gaps.append(float(m.gap))
            vehicles.append(v)
    return vm.convoy(vehicles, gaps)


def template(name: str) -> str:
    """The ``[vehicle]`` table of the ``init`` template of model ``name``
    (:func:`.templates.template`)."""
    return templates.template(name)


def title(name: str) -> str:
    """The ``init`` template's title for model ``name`` (:func:`.templates.title`)."""
    return templates.title(name)


def with_axle_spacing(vehicle: Vehicle, spacing: float) -> Vehicle:
    """The vehicle with front-to-last-axle length ``spacing`` [m], by its model's rule."""
    if vehicle.model == "convoy":
        raise InputError("axle spacings: the case has a convoy; axle spacing can be "
                         "varied for a single vehicle only")
    m = MODULES.get(vehicle.model)
    out = m.with_axle_spacing(vehicle, float(spacing)) if m is not None else None
    if out is None:
        raise InputError(f"axle spacings: the case's vehicle is a {vehicle.model} with one "
                         "axle; axle spacing can be varied for vehicles with two or more "
                         f"axles ({', '.join(n for n in VEHICLE_MODELS if n not in _ONE_AXLE)})")
    return out


_ONE_AXLE = ("sprung-mass", "quarter-car")


def spacing_rules() -> dict[str, str]:
    """How a sweep varies each model's axle spacing (for help texts and docs)."""
    return {name: m.SPACING_RULE for name, m in MODULES.items()}


#: The key a plausibility message blames, by what is wrong ("soft": a frequency too low,
#: "stiff": too high, "damper": a mode undamped that the suspension dampers should damp,
#: "tyre-damper": one the tyres' dampers should).
_BLAME = {"soft": "suspension_stiffness", "stiff": "tyre_stiffness",
          "damper": "suspension_damping", "tyre-damper": "tyre_damping"}
_BLAME_SPRUNG = {"soft": "stiffness", "stiff": "stiffness", "damper": "damping",
                 "tyre-damper": "damping"}


def blame(vehicle: Vehicle, what: str, table: str = "vehicle") -> tuple[str, object]:
    """The key (as a user reads it) and its value most likely at fault when the vehicle's
    frequencies or damping are implausible: ``what`` is "soft", "stiff", "damper" or
    "tyre-damper"; ``table`` the case file's table of the vehicle ("vehicles[1]" for a
    convoy's member)."""
    if vehicle.model == "sprung-mass":
        key = _BLAME_SPRUNG[what]
        return f"{table}.{key}", vehicle.parameters.get(key)
    key = _BLAME[what]
    if vehicle.model == "convoy":
        return f"vehicles[].{key}", None
    if vehicle.model == "tractor-semitrailer":
        return f"{table}.tractor.{key} or {table}.trailer.{key}", None
    return f"{table}.{key}", vehicle.parameters.get(key)


def axle_labels(vehicle: Vehicle) -> tuple[str, ...]:
    """A name per axle, front first ("steer", "drive 1", ...; "2: front" in a convoy)."""
    return vehicle.labels


def sketch(vehicle: Vehicle) -> dict:
    """What a vehicle sketch draws, front first, positions [m behind the front axle]:

    ``axles``: [{"label", "position", "static_load" [N]}], ``bodies``: [{"name",
    "front", "rear", optional "fifth_wheel"}] (one per body; a convoy's members are
    prefixed "1: ", "2: "), ``model``.
    """
    loads = vm.static_axle_loads(vehicle)
    axles = [{"label": lab, "position": float(x), "static_load": float(p)}
             for lab, x, p in zip(vehicle.labels, vehicle.axle_offsets, loads, strict=True)]
    if vehicle.model == "convoy":
        out = []
        for i, (member, start) in enumerate(zip(vehicle.members,
                                                vehicle.parameters["starts"], strict=True)):
            for b in _bodies(member):
                shifted = {k: (v + start if isinstance(v, float) else v) for k, v in b.items()}
                shifted["name"] = f"{i + 1}: {b['name']}"
                out.append(shifted)
        return {"model": vehicle.model, "axles": axles, "bodies": out}
    return {"model": vehicle.model, "axles": axles, "bodies": _bodies(vehicle)}


def _bodies(vehicle: Vehicle) -> list[dict]:
    m = MODULES.get(vehicle.model)
    if m is None:  # moving forces
        return [{"name": "loads", "front": 0.0, "rear": vehicle.length}]
    return m.bodies(vehicle)


def natural_frequencies_hz(vehicle: Vehicle) -> np.ndarray:
    """Undamped natural frequencies on a rigid road. [Hz]"""
    return vm.natural_frequencies(vehicle) / (2 * np.pi)
