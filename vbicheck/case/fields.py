"""Building blocks of the case schema: the strict base model and the bounded numbers."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field

from .messages import show


class Strict(BaseModel):
    """Base of every case-file table: unknown keys rejected, frozen, and strict (no strings
    or booleans as numbers, no floats as counts; TOML integers are accepted where a real
    number is expected)."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]
# Physical values within bounds no road vehicle or bridge leaves (they keep the numerics
# finite; a unit slip inside them is caught by the frequency checks of check_plausible)
Mass = Annotated[float, Field(ge=1.0, le=1e6, allow_inf_nan=False)]  # kg
AxleMass = Annotated[float, Field(ge=1.0, le=1e5, allow_inf_nan=False)]  # kg
Inertia = Annotated[float, Field(ge=1.0, le=1e8, allow_inf_nan=False)]  # kg m^2
Stiffness = Annotated[float, Field(ge=1.0, le=1e10, allow_inf_nan=False)]  # N/m
Damping = Annotated[float, Field(ge=0.0, le=1e9, allow_inf_nan=False)]  # N s/m
Ratio = Annotated[float, Field(ge=0, lt=1, allow_inf_nan=False)]


def no_duplicates(values: Sequence[Any], what: str) -> None:
    """Raise ``ValueError("[i]: VALUE: appears twice ...")`` at the first repeated value."""
    seen: set = set()
    for i, v in enumerate(values):
        if v in seen:
            raise ValueError(f"[{i}]: {show(v)}: appears twice; give each {what} once")
        seen.add(v)
