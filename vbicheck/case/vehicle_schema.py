"""Vehicle tables of the case schema and their core vehicles.

Everything a vehicle model needs in a case file lives here (one class per
model, discriminated by ``model``); the rest of the schema names only
:data:`VehicleModel`. A new model is a class here, a member of the union and
an entry of :data:`VEHICLE_SCHEMAS` and of the factory in :func:`build_vehicle`.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from ..core import vehicle as vm
from ..core.vehicle import Vehicle
from ..limits import MAX_AXLE_SPACING
from .fields import AxleMass, Damping, Inertia, Mass, Stiffness, Strict

AxleMassPair = Annotated[list[AxleMass], Field(min_length=2, max_length=2)]
StiffnessPair = Annotated[list[Stiffness], Field(min_length=2, max_length=2)]
DampingPair = Annotated[list[Damping], Field(min_length=2, max_length=2)]


class SprungMassModel(Strict):
    model: Literal["sprung-mass"]
    mass: Mass = Field(description="[kg]")
    stiffness: Stiffness = Field(description="[N/m]")
    damping: Damping = Field(description="[N s/m]")


class QuarterCarModel(Strict):
    model: Literal["quarter-car"]
    body_mass: Mass = Field(description="[kg]")
    axle_mass: AxleMass = Field(description="[kg]")
    suspension_stiffness: Stiffness = Field(description="[N/m]")
    suspension_damping: Damping = Field(description="[N s/m]")
    tyre_stiffness: Stiffness = Field(description="[N/m]")
    tyre_damping: Damping = Field(description="[N s/m]")


class HalfCarModel(Strict):
    model: Literal["half-car"]
    body_mass: Mass = Field(description="[kg]")
    pitch_inertia: Inertia = Field(description="[kg m^2]")
    axle_spacing: Annotated[float, Field(ge=0.1, le=MAX_AXLE_SPACING, allow_inf_nan=False)] = (
        Field(description="[m]"))
    cg_position: Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)] = Field(
        0.5, description="a1 = distance of the centre of mass behind the front axle / axle_spacing")
    axle_masses: AxleMassPair = Field(description="[kg], front then rear")
    suspension_stiffness: StiffnessPair = Field(description="[N/m]")
    suspension_damping: DampingPair = Field(description="[N s/m]")
    tyre_stiffness: StiffnessPair = Field(description="[N/m]")
    tyre_damping: DampingPair = Field(description="[N s/m]")


#: Every vehicle table, by its ``model`` value (the order of the messages' "use one of").
VEHICLE_SCHEMAS: dict[str, type[Strict]] = {
    "sprung-mass": SprungMassModel, "quarter-car": QuarterCarModel, "half-car": HalfCarModel,
}
VEHICLE_MODELS = tuple(VEHICLE_SCHEMAS)
#: The ``[vehicle]`` table: one of the models, chosen by its ``model`` key.
VehicleModel = Annotated[SprungMassModel | QuarterCarModel | HalfCarModel,
                         Field(discriminator="model")]
#: Keys that hold one value per axle of a two-axle model (front, rear).
PAIR_FIELDS = ("axle_masses", "suspension_stiffness", "suspension_damping", "tyre_stiffness",
               "tyre_damping")


def build_vehicle(v: SprungMassModel | QuarterCarModel | HalfCarModel) -> Vehicle:
    """Core vehicle from its validated case-file table."""
    params = v.model_dump(exclude={"model"})
    factory = {"sprung-mass": vm.sprung_mass, "quarter-car": vm.quarter_car,
               "half-car": vm.half_car}[v.model]
    return factory(**params)
