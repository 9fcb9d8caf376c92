"""``model = "rigid-truck"``: a bouncing and pitching body on 2 to 6 axles."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from ..core import trucks
from ..core.vehicle import Vehicle
from .bodies import BodyKeys, length_factor, scaled_body
from .fields import Preset

NAME = "rigid-truck"
TITLE = "Three-axle rigid truck"
SPACING_RULE = ("axle spacing = front to last axle; every position (axles, centre of mass) "
                "scales with it and the pitch inertias with its square, which keeps the "
                "vehicle frequencies and static axle loads")


class RigidTruckModel(BodyKeys):
    model: Literal["rigid-truck"]
    preset: Preset = Field(None, description="Library vehicle this table starts from")


Table = RigidTruckModel


def build(table: Table) -> Vehicle:
    """Core vehicle of the table."""
    return trucks.rigid_truck(**table.body_keys())


def with_axle_spacing(vehicle: Vehicle, spacing: float) -> Vehicle:
    """The truck stretched to a front-to-last-axle length ``spacing`` [m] (see SPACING_RULE)."""
    return trucks.rigid_truck(**scaled_body(vehicle.parameters,
                                            length_factor(vehicle, spacing)))


def bodies(vehicle: Vehicle) -> list[dict]:
    """The body outline for a sketch: name, front and rear end [m behind the front axle]."""
    return [{"name": "body", "front": 0.0, "rear": vehicle.length}]


TEMPLATE = '''\
[vehicle]                      # rigid truck: a bouncing and pitching body on 2 to 6 axles
model = "rigid-truck"          # illustrative three-axle values (steer + tandem), not a
                               # published truck: `vbicheck vehicles list` has cited ones
body_mass = 20000.0            # kg
pitch_inertia = 80000.0        # kg m^2, about the centre of mass
cg_distance = 3.6              # m behind the front axle
axle_positions = [0.0, 4.2, 5.5]                 # m behind the front axle, increasing
axle_masses = [700.0, 1100.0, 1100.0]            # kg, one per axle, front first
suspension_stiffness = [4.0e5, 1.0e6, 1.0e6]     # N/m
suspension_damping = [1.0e4, 2.0e4, 2.0e4]       # N s/m
tyre_stiffness = [1.75e6, 3.5e6, 3.5e6]          # N/m
tyre_damping = [0.0, 0.0, 0.0]                   # N s/m
# groups = [1, 2]              # axles per suspension unit: [1, 2] makes the tandem a
# group_inertia = [200.0]      # walking beam on one suspension, its pitch inertia in kg m^2
'''
