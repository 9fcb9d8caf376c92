"""Vehicle tables of the case schema: read from the vehicle registry.

Every vehicle model lives in its own module of :mod:`vbicheck.vehicles` (schema,
construction, template, labels, sweep rule); :mod:`vbicheck.vehicles.registry`
collects them. The rest of the schema names only :data:`VehicleModel` (one
``[vehicle]`` table) and :data:`ConvoyMember` (one ``[[vehicles]]`` member).
"""

from __future__ import annotations

from ..vehicles import half_car, quarter_car, sprung_mass
from ..vehicles.library import expand_document
from ..vehicles.registry import (
    MEMBER_SCHEMAS,
    PAIR_FIELDS,
    VEHICLE_MODELS,
    VEHICLE_SCHEMAS,
    ConvoyMember,
    VehicleModel,
    build_convoy,
    build_vehicle,
)

#: The tables of the first three models under their names before the registry.
SprungMassModel = sprung_mass.Table
QuarterCarModel = quarter_car.Table
HalfCarModel = half_car.Table

__all__ = ["MEMBER_SCHEMAS", "PAIR_FIELDS", "VEHICLE_MODELS", "VEHICLE_SCHEMAS", "ConvoyMember",
           "HalfCarModel", "QuarterCarModel", "SprungMassModel", "VehicleModel", "build_convoy",
           "build_vehicle", "expand_document"]
