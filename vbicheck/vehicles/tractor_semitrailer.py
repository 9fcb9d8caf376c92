"""``model = "tractor-semitrailer"``: tractor and semitrailer pinned at the fifth wheel."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from ..core import trucks
from ..core.vehicle import Vehicle
from .bodies import BodyKeys, length_factor, scaled_body
from .fields import Position, Preset, Strict

NAME = "tractor-semitrailer"
TITLE = "Five-axle tractor-semitrailer"
SPACING_RULE = ("axle spacing = steer to last trailer axle; every position of both bodies "
                "scales with it and the pitch inertias with its square, which keeps the "
                "vehicle frequencies and static axle loads")


class TractorTable(BodyKeys):
    """The tractor: a steer axle and a single or tandem drive group (2 or 3 axles)."""

    role = "tractor"
    fifth_wheel: Position = Field(
        description="Fifth wheel behind the steer axle, at most at the last axle [m]")


class TrailerTable(BodyKeys):
    """The semitrailer: 1 to 3 axles; positions behind its front end."""

    role = "trailer"
    cg_distance: Position = Field(description="Centre of mass behind the trailer's front end [m]")
    axle_positions: list[Position] = Field(
        description="Axles behind the trailer's front end, increasing [m]")
    fifth_wheel: Position = Field(
        description="Kingpin behind the trailer's front end, ahead of its axles [m]")


class TractorSemitrailerModel(Strict):
    model: Literal["tractor-semitrailer"]
    preset: Preset = Field(None, description="Library vehicle this table starts from")
    tractor: TractorTable
    trailer: TrailerTable


Table = TractorSemitrailerModel


def build(table: Table) -> Vehicle:
    """Core vehicle of the table."""
    return trucks.tractor_semitrailer(table.tractor.body_keys(), table.trailer.body_keys())


def with_axle_spacing(vehicle: Vehicle, spacing: float) -> Vehicle:
    """The vehicle stretched to a steer-to-last-axle length ``spacing`` [m]."""
    f = length_factor(vehicle, spacing)
    p = vehicle.parameters
    return trucks.tractor_semitrailer(scaled_body(p["tractor"], f), scaled_body(p["trailer"], f))


def bodies(vehicle: Vehicle) -> list[dict]:
    """The body outlines for a sketch: name, front and rear end [m behind the steer axle];
    the trailer's front end is its kingpin setback ahead of the fifth wheel."""
    a, b = vehicle.parameters["tractor"], vehicle.parameters["trailer"]
    shift = a["fifth_wheel"] - b["fifth_wheel"]
    return [{"name": "tractor", "front": 0.0, "rear": float(a["axle_positions"][-1]),
             "fifth_wheel": float(a["fifth_wheel"])},
            {"name": "trailer", "front": float(shift),
             "rear": float(shift + b["axle_positions"][-1])}]


TEMPLATE = '''\
[vehicle]                      # tractor-semitrailer: two bouncing and pitching bodies pinned
model = "tractor-semitrailer"  # at the fifth wheel. Values: VBI-2D 2A3 truck (library id
                               # "cantero-2a3"; `vbicheck vehicles show cantero-2a3`)

[vehicle.tractor]              # steer axle + single or tandem drive (2 or 3 axles)
body_mass = 4500.0             # kg
pitch_inertia = 4604.0         # kg m^2, about the centre of mass
cg_distance = 0.5              # m behind the steer axle
fifth_wheel = 2.65             # m behind the steer axle (at most at the last axle)
axle_positions = [0.0, 3.0]    # m behind the steer axle
axle_masses = [700.0, 1100.0]            # kg, one per axle
suspension_stiffness = [4.0e5, 1.0e6]    # N/m
suspension_damping = [1.0e3, 1.0e3]      # N s/m
tyre_stiffness = [1.75e6, 3.5e6]         # N/m
tyre_damping = [1.0e4, 1.0e4]            # N s/m

[vehicle.trailer]              # 1 to 3 axles; positions behind the trailer's front end
body_mass = 31450.0            # kg
pitch_inertia = 16302.0        # kg m^2
fifth_wheel = 0.0              # kingpin behind the trailer's front end
cg_distance = 6.15             # m
axle_positions = [7.95, 9.05, 10.15]     # m, a tridem
axle_masses = [750.0, 750.0, 750.0]
suspension_stiffness = [7.5e5, 7.5e5, 7.5e5]
suspension_damping = [1.0e3, 1.0e3, 1.0e3]
tyre_stiffness = [3.5e6, 3.5e6, 3.5e6]
tyre_damping = [1.0e4, 1.0e4, 1.0e4]
# groups = [3]                 # the tridem as one walking beam on one suspension
# group_inertia = [200.0]      # kg m^2
'''
