"""Building blocks of the vehicle tables: the strict base model and the bounded numbers.

Kept free of the case schema (which imports the registry), so that the two can be
imported in either order.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

from ..limits import MAX_AXLE_SPACING

__all__ = ["MAX_AXLE_SPACING"]


class Strict(BaseModel):
    """Base of every case-file table: unknown keys rejected, frozen, and strict (no strings
    or booleans as numbers, no floats as counts; TOML integers are accepted where a real
    number is expected)."""

    # a validator is built when a model first validates: a case uses one vehicle model of
    # the library's five (`vbicheck info` 25-35 ms faster in an interleaved A/B run)
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, defer_build=True)


# Physical values within bounds no road vehicle leaves (they keep the numerics finite; a
# unit slip inside them is caught by the frequency check of the case's plausibility guard)
Mass = Annotated[float, Field(ge=1.0, le=1e6, allow_inf_nan=False)]  # kg
AxleMass = Annotated[float, Field(ge=1.0, le=1e5, allow_inf_nan=False)]  # kg
Inertia = Annotated[float, Field(ge=1.0, le=1e8, allow_inf_nan=False)]  # kg m^2
Stiffness = Annotated[float, Field(ge=1.0, le=1e10, allow_inf_nan=False)]  # N/m
Damping = Annotated[float, Field(ge=0.0, le=1e9, allow_inf_nan=False)]  # N s/m
Position = Annotated[float, Field(ge=-MAX_AXLE_SPACING, le=MAX_AXLE_SPACING,
                                  allow_inf_nan=False)]  # m
GroupInertia = Annotated[float, Field(gt=0.0, le=1e6, allow_inf_nan=False)]  # kg m^2

#: One value per axle. Lengths are checked against ``axle_positions`` by the model (a
#: message naming both lengths), not here.
AxleMasses = list[AxleMass]
Stiffnesses = list[Stiffness]
Dampings = list[Damping]
Positions = list[Position]
Groups = list[Annotated[int, Field(ge=1, le=3)]]
GroupInertias = list[GroupInertia]
#: Keys of a vehicle table that are not the model's parameters (the discriminator, the
#: preset it started from, and a convoy member's place).
NOT_PARAMETERS = frozenset({"model", "preset", "gap", "repeat"})
#: The library model a table started from (`vbicheck vehicles list`).
Preset = Annotated[str, Field(max_length=100)] | None
